//! The generated `joint_limits`, `has_swing_angle` and `swing_angle` methods; a model
//! that declares neither `limit` nor `swing_angle` keeps the trait's defaults.

use super::{block, len_check};
use crate::derive::Derivation;
use std::fmt::Write;

/// Write the overrides of the `Model` impl for the declared `limit`s and `swing_angle`.
pub(super) fn gait_fns(w: &mut String, d: &Derivation) {
    let m = &d.mechanism;
    let n = m.coords.len();
    if !m.limits.is_empty() {
        let mut roots = Vec::new();
        let mut end = |e: Option<crate::expr::Id>, inf: &str| match e {
            Some(id) => {
                roots.push(id);
                format!("v[{}]", roots.len() - 1)
            }
            None => inf.to_string(),
        };
        let rows: Vec<String> = m
            .limits
            .iter()
            .map(|l| {
                let lo = end(l.lo, "f64::NEG_INFINITY");
                let hi = end(l.hi, "f64::INFINITY");
                format!("({}, {lo}, {hi})", l.coordinate)
            })
            .collect();
        let values = if roots.is_empty() {
            String::new()
        } else {
            format!(
                "type D = f64; let v: [D; {}] = {};",
                roots.len(),
                block(d, &roots)
            )
        };
        let _ = writeln!(
            w,
            "fn joint_limits(&self) -> Vec<(usize, f64, f64)> {{ {values} vec![{}] }}",
            rows.join(", ")
        );
    }
    if let Some(s) = &m.swing_angle {
        let _ = writeln!(w, "fn has_swing_angle(&self) -> bool {{ true }}");
        let _ = writeln!(
            w,
            "fn swing_angle<D: Scalar>(&self, q: &[D], dq: &[D]) -> Option<[D; 2]> {{ {} {} let v: [D; 2] = {}; Some(v) }}",
            len_check("q", n),
            len_check("dq", n),
            block(d, &[s.angle, s.rate])
        );
    }
}
