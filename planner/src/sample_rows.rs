//! The gait NLP's rows that depend on the decision vector only through one
//! sample `y … y⁽⁴⁾` of the flat output (the grid rows: (40), (38), (41),
//! (36), (37), friction), the per-sample objective terms, and where rows
//! go ([`Out`]).
//!
//! Stating these rows as functions of the sample alone is what lets the
//! structured derivatives (`crate::structured`) chain a 5-input derivative
//! of the model's flat inverse through the trajectory's own derivatives,
//! instead of differentiating the whole NLP in every direction.

use crate::gait::Trajectory;
use crate::problem::Row;
use model_dsl::runtime::{Model, Scalar};
use num_dual::Dual2;
use solver::EvalError;

const INF: f64 = f64::INFINITY;

/// Which rows a stage imposes (a row a stage does not impose gets infinite
/// bounds, so stages 1–4 share one row set).
#[derive(Clone, Copy, Debug)]
pub(crate) struct RowFlags {
    /// (38) `q̇1 ≤ 0`.
    pub forward_stance: bool,
    /// (41 as meant).
    pub swing: bool,
    /// (36), (37), friction.
    pub contact: bool,
    /// Friction coefficient, when friction rows are wanted.
    pub friction: Option<f64>,
    /// The feet passing (`x_c = 0`, `ż_c = 0` at `t_m`) in a stage without
    /// the contact rows (`stages.pin_mid_always`).
    pub pin_mid: bool,
}

/// `(lo, hi)` when `on`, free otherwise.
pub(crate) fn bounds(on: bool, lo: f64, hi: f64) -> (f64, f64) {
    if on { (lo, hi) } else { (-INF, INF) }
}

/// A group of rows at one sample.
#[derive(Clone, Copy, Debug)]
pub(crate) enum SampleRows {
    /// (40) `|ÿ| ≤ lim`.
    YddBound {
        /// The bound.
        lim: f64,
    },
    /// (38) `q̇1 ≤ 0`.
    StanceRate,
    /// (41) backward part `φ̇ ≤ 0`.
    SwingBack,
    /// (41) forward part `φ̇ ≥ 0`.
    SwingForward,
    /// (36) `N ≥ 0`, friction, and (37) `h ≥ 0` when `interior`.
    Contact {
        /// Whether the height row is included (not at the step's ends).
        interior: bool,
    },
    /// (37) `h ≥ 0` alone.
    Height,
    /// The feet passing at `t_m`: the contact point turns upward,
    /// `z̈_c ≥ margin · (−ẋ_c)`, so that `h ≥ 0` on both sides of its double
    /// zero (biped2 at `q = (0, π)`: `2 q̇1 + q̇2 ≥ margin`). The only pass row
    /// that needs `q̈`, hence a sample row; the others are functions of the
    /// mid state (`problem.rs`, [`Row::PassFoot`]).
    PassClearance {
        /// `constraints.pass_margin`.
        margin: f64,
    },
}

impl SampleRows {
    /// Whether the stage imposes these rows (else their bounds are infinite
    /// and the solver drops them: their values are never read).
    pub(crate) fn imposed(self, flags: &RowFlags) -> bool {
        match self {
            SampleRows::YddBound { .. } => true,
            SampleRows::StanceRate => flags.forward_stance,
            SampleRows::SwingBack | SampleRows::SwingForward => flags.swing,
            SampleRows::Contact { .. } | SampleRows::Height => flags.contact,
            SampleRows::PassClearance { .. } => flags.contact,
        }
    }

    /// Number of rows of this group.
    pub(crate) fn len(self, flags: &RowFlags) -> usize {
        match self {
            SampleRows::Contact { interior } => {
                1 + 2 * usize::from(flags.friction.is_some()) + usize::from(interior)
            }
            _ => 1,
        }
    }

    /// Push this group's rows at the sample `y` (time derivatives).
    pub(crate) fn eval<M: Model, E: Scalar>(
        self,
        model: &M,
        flags: &RowFlags,
        y: &[E; 5],
        push: &mut impl FnMut(Row, E, f64, f64),
    ) -> Result<(), EvalError> {
        if let SampleRows::YddBound { lim } = self {
            push(Row::YddBound, y[2], -lim, lim);
            return Ok(());
        }
        let p = model
            .flat_inverse(y)
            .map_err(|e| EvalError(e.to_string()))?;
        match self {
            SampleRows::YddBound { .. } => unreachable!("handled above"),
            SampleRows::StanceRate => {
                let (lo, hi) = bounds(flags.forward_stance, -INF, 0.0);
                push(Row::StanceRate, p.dq[0], lo, hi);
            }
            SampleRows::SwingBack | SampleRows::SwingForward => {
                // φ̇ of the model's declared swing angle (biped2: q̇1 + q̇2).
                let [_, rate] = model.swing_angle(&p.q, &p.dq).ok_or_else(|| {
                    EvalError(format!(
                        "model `{}` declares no `swing_angle`: rows (41) need one",
                        model.name()
                    ))
                })?;
                let (row, lo, hi) = if matches!(self, SampleRows::SwingBack) {
                    let (lo, hi) = bounds(flags.swing, -INF, 0.0);
                    (Row::SwingBack, lo, hi)
                } else {
                    let (lo, hi) = bounds(flags.swing, 0.0, INF);
                    (Row::SwingForward, lo, hi)
                };
                push(row, rate, lo, hi);
            }
            SampleRows::Contact { interior } => {
                let f = model.ground_reaction(&p.q, &p.dq, &p.ddq);
                let (lo, hi) = bounds(flags.contact, 0.0, INF);
                push(Row::Normal, f[1], lo, hi);
                if let Some(mu) = flags.friction {
                    let (lo, hi) = bounds(flags.contact, -INF, 0.0);
                    push(Row::Friction, f[0] - f[1] * mu, lo, hi);
                    push(Row::Friction, -f[0] - f[1] * mu, lo, hi);
                }
                if interior {
                    let (lo, hi) = bounds(flags.contact, 0.0, INF);
                    push(Row::Height, model.swing_foot(&p.q)[1], lo, hi);
                }
            }
            SampleRows::Height => {
                let (lo, hi) = bounds(flags.contact, 0.0, INF);
                push(Row::Height, model.swing_foot(&p.q)[1], lo, hi);
            }
            SampleRows::PassClearance { margin } => {
                // One second-order pass along (q̇, q̈): `v1 = J q̇ = ṗ`,
                // `v2 = J q̈ + q̇ᵀ (∂²p/∂q²) q̇ = p̈`.
                let qt: Vec<Dual2<E>> = (0..p.q.len())
                    .map(|i| Dual2::new(p.q[i], p.dq[i], p.ddq[i]))
                    .collect();
                let [x, z] = model.swing_foot(&qt);
                let (lo, hi) = bounds(flags.contact, 0.0, INF);
                push(Row::PassClearance, z.v2 + x.v1 * margin, lo, hi);
            }
        }
        Ok(())
    }
}

/// The integrand of the objective at one sample.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Term {
    /// `u²` (the model's first input, from the flat inverse).
    InputSquared,
    /// `(Σ_k c_k y⁽ᵏ⁾)²`: the linearised proxy of `u²` (feasibility stage).
    Proxy([f64; 5]),
}

impl Term {
    /// The integrand at the sample `y`.
    pub(crate) fn eval<M: Model, E: Scalar>(self, model: &M, y: &[E; 5]) -> Result<E, EvalError> {
        match self {
            Term::InputSquared => {
                let p = model
                    .flat_inverse(y)
                    .map_err(|e| EvalError(e.to_string()))?;
                Ok(p.u[0] * p.u[0])
            }
            Term::Proxy(c) => {
                let u = y
                    .iter()
                    .zip(&c)
                    .fold(E::from(0.0), |a, (&yk, &ck)| a + yk * ck);
                Ok(u * u)
            }
        }
    }
}

/// Where the rows of one evaluation go, in order.
pub(crate) trait Out<D: Scalar> {
    /// What a flat-output sample is to this destination.
    type Sample;
    /// The sample of the trajectory `tr` at normalised time `s`.
    fn at(&mut self, tr: &Trajectory<D>, s: D) -> Self::Sample;
    /// A row computed from the decision vector directly.
    fn push(&mut self, row: Row, v: D, lo: f64, hi: f64);
    /// The rows `kind` at the sample `y`.
    fn sample<M: Model>(
        &mut self,
        model: &M,
        flags: &RowFlags,
        kind: SampleRows,
        y: &Self::Sample,
    ) -> Result<(), EvalError>;
    /// A node row `v = y⁽ᵏ⁾(s) − (node data, free of the coefficients)`.
    fn node(&mut self, v: D, s: D, k: usize);
    /// `n` rows the stage does not impose, left at zero (not evaluated).
    fn skip(&mut self, n: usize);
    /// Whether the rows `kind` are evaluated (by default: when imposed).
    fn wants(&self, kind: SampleRows, flags: &RowFlags) -> bool {
        kind.imposed(flags)
    }
    /// The rows `kind` at the sample `y`, or zeros when not wanted.
    fn rows<M: Model>(
        &mut self,
        model: &M,
        flags: &RowFlags,
        kind: SampleRows,
        y: &Self::Sample,
    ) -> Result<(), EvalError> {
        if self.wants(kind, flags) {
            self.sample(model, flags, kind, y)
        } else {
            self.skip(kind.len(flags));
            Ok(())
        }
    }
    /// The rows `kind` at normalised time `s` of `tr`, the sample evaluated
    /// only when the rows are wanted.
    fn rows_at<M: Model>(
        &mut self,
        model: &M,
        flags: &RowFlags,
        kind: SampleRows,
        tr: &Trajectory<D>,
        s: D,
    ) -> Result<(), EvalError> {
        if self.wants(kind, flags) {
            let y = self.at(tr, s);
            self.sample(model, flags, kind, &y)
        } else {
            self.skip(kind.len(flags));
            Ok(())
        }
    }
}

/// The plain destination: values in `D` (and, on the dry run, the rows).
pub(crate) struct Sink<'r, D> {
    /// Values, in row order.
    pub values: Vec<D>,
    /// Row kinds and bounds, recorded on the dry run.
    pub rows: Option<&'r mut Vec<(Row, f64, f64)>>,
}

impl<D: Scalar> Out<D> for Sink<'_, D> {
    type Sample = [D; 5];
    fn at(&mut self, tr: &Trajectory<D>, s: D) -> [D; 5] {
        tr.eval(s)
    }
    fn push(&mut self, row: Row, v: D, lo: f64, hi: f64) {
        self.values.push(v);
        if let Some(r) = self.rows.as_mut() {
            r.push((row, lo, hi));
        }
    }
    fn sample<M: Model>(
        &mut self,
        model: &M,
        flags: &RowFlags,
        kind: SampleRows,
        y: &[D; 5],
    ) -> Result<(), EvalError> {
        kind.eval(model, flags, y, &mut |row, v, lo, hi| {
            self.push(row, v, lo, hi)
        })
    }
    fn node(&mut self, v: D, _s: D, _k: usize) {
        self.push(Row::Node, v, 0.0, 0.0);
    }
    fn skip(&mut self, n: usize) {
        self.values.extend(std::iter::repeat_n(D::from(0.0), n));
    }
    fn wants(&self, kind: SampleRows, flags: &RowFlags) -> bool {
        // The dry run records every row and its bounds.
        self.rows.is_some() || kind.imposed(flags)
    }
}
