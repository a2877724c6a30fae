//! Validation of the statements the gait planner reads (kept apart from `validate.rs`
//! so that grammar extensions merge cleanly): `limit` boxes on coordinates and the
//! `swing_angle` with its rate `φ̇ = ∂φ/∂q · q̇`.

use super::{Kind, Validator};
use crate::expr::{Arena, Id};
use crate::model::ast::*;
use crate::model::diag::{Diagnostic, Span};
use std::collections::HashMap;

/// A coordinate's box `lo ≤ q ≤ hi` (ends: parameters only; `None` is infinite).
#[derive(Clone, Copy, Debug)]
pub struct ResolvedLimit {
    /// Index of the coordinate.
    pub coordinate: usize,
    /// Lower end (`None`: `-inf`).
    pub lo: Option<Id>,
    /// Upper end (`None`: `inf`).
    pub hi: Option<Id>,
    /// Where it was declared.
    pub span: Span,
}

/// The swing leg's absolute angle `φ(q)` and its rate `φ̇ = ∂φ/∂q · q̇`.
#[derive(Clone, Copy, Debug)]
pub struct ResolvedSwing {
    /// `φ(q)`.
    pub angle: Id,
    /// `φ̇(q, q̇)`.
    pub rate: Id,
    /// Where it was declared.
    pub span: Span,
}

/// Parameters and constant lets.
const CONSTS: [Kind; 2] = [Kind::Param, Kind::Let];
/// Everything a geometric expression may use.
const GEO: [Kind; 4] = [Kind::Coordinate, Kind::Param, Kind::Let, Kind::Shorthand];

impl Validator<'_> {
    /// The `limit`s: a known coordinate, at most one box each, `lo < hi` at the
    /// parameters' defaults.
    pub(super) fn limits(
        &self,
        arena: &mut Arena,
        m: &ModelFile,
        params: &[(String, f64)],
        names: &HashMap<String, Kind>,
        expand: &mut super::Expand<'_>,
    ) -> Result<Vec<ResolvedLimit>, Diagnostic> {
        let mut out: Vec<ResolvedLimit> = Vec::new();
        for l in &m.limits {
            let c = &l.coordinate;
            let coordinate = m
                .coordinates
                .iter()
                .position(|k| k.text == c.text)
                .ok_or_else(|| {
                    self.err(
                        c.span,
                        format!(
                            "unknown coordinate `{}` in `limit` (the coordinates are {})",
                            c.text,
                            m.coordinates
                                .iter()
                                .map(|c| c.text.as_str())
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    )
                })?;
            if out.iter().any(|o| o.coordinate == coordinate) {
                return Err(self.err(c.span, format!("`{}` has a `limit` already", c.text)));
            }
            let mut end = |e: &LimitEnd, which: &str| {
                self.limit_end(arena, e, which, &c.text, params, names, expand)
            };
            let (lo, a, _) = end(&l.lo, "lower")?;
            let (hi, b, hi_span) = end(&l.hi, "upper")?;
            if a >= b {
                return Err(self.err(
                    hi_span,
                    format!(
                        "`limit {}` is empty: the upper end {b} is not above the lower end {a}",
                        c.text
                    ),
                ));
            }
            out.push(ResolvedLimit {
                coordinate,
                lo,
                hi,
                span: l.span,
            });
        }
        Ok(out)
    }

    /// One end of `limit coordinate`: its expression (`None`: infinite), value at the
    /// defaults, and where.
    #[allow(clippy::too_many_arguments)]
    fn limit_end(
        &self,
        arena: &mut Arena,
        e: &LimitEnd,
        which: &str,
        coordinate: &str,
        params: &[(String, f64)],
        names: &HashMap<String, Kind>,
        expand: &mut super::Expand<'_>,
    ) -> Result<(Option<Id>, f64, Span), Diagnostic> {
        match e {
            LimitEnd::Infinite { negative, span } => {
                let inf = if *negative {
                    f64::NEG_INFINITY
                } else {
                    f64::INFINITY
                };
                Ok((None, inf, *span))
            }
            LimitEnd::Value(v) => {
                let what = "a limit (numbers, `pi`, parameters, `-inf`, `inf`)";
                let id = expand(arena, v, &CONSTS, what, names)?;
                let x = self.check_at_defaults(arena, id, params, v.span, |x| {
                    format!("the {which} end of `limit {coordinate}` = {x}")
                })?;
                Ok((Some(id), x, v.span))
            }
        }
    }

    /// The `swing_angle`: geometry that depends on some coordinate; its rate by the chain rule.
    pub(super) fn swing_angle(
        &self,
        arena: &mut Arena,
        m: &ModelFile,
        names: &HashMap<String, Kind>,
        expand: &mut super::Expand<'_>,
    ) -> Result<Option<ResolvedSwing>, Diagnostic> {
        let Some(s) = &m.swing_angle else {
            return Ok(None);
        };
        let angle = expand(arena, &s.value, &GEO, "the swing angle", names)?;
        let coords: Vec<String> = m.coordinates.iter().map(|c| c.text.clone()).collect();
        if crate::derive::calc::coord_deps(arena, angle, &coords).is_empty() {
            return Err(self.err(
                s.value.span,
                "the swing angle does not depend on the coordinates (it is the swing leg's \
                 absolute angle, e.g. `swing_angle q1 + q2 - pi`)",
            ));
        }
        let rate = crate::derive::calc::dt(arena, angle, &coords);
        Ok(Some(ResolvedSwing {
            angle,
            rate,
            span: Span::new(s.keyword.start, s.value.span.end),
        }))
    }
}

#[cfg(test)]
#[path = "validate_gait_tests.rs"]
mod tests;
