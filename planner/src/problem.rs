//! The gait NLP of one stage, stated once generically over num-dual scalars
//! (`solver::Problem`).
//!
//! Grids are uniform in normalised time `s = t/T`: `grid + 1` points for
//! (40), (38), (36), the objective; (37) on the interior points; the swing
//! constraint (41 as meant) on a grid of its own that moves with `s_r`:
//! `s = s_r σ` (backward part) and `s = s_r + (1 − s_r) σ` (forward part),
//! so that `t_r` enters smoothly.
//!
//! With the B-spline basis (`[basis] kind = "bspline"`) the node data are not built
//! into the trajectory: the 12 conditions `y⁽ᵏ⁾ = node data`, `k = 0 … 3`
//! at `s = 0, s_m, 1` are equality rows ([`Row::Node`], every stage, right
//! after [`Row::MidFraction`]). `s_m = t_m/T` is a variable, so the middle
//! conditions move with it. The seed family has no such rows.

use crate::collocation::dynamics::contact_motion;
use crate::gait::{self, Basis, Gait};
use crate::sample_rows::{Out, RowFlags, SampleRows, Sink, Term, bounds as b};
use crate::settings::{Objective, PlanSettings};
use crate::stage::Stage;
use model_dsl::runtime::{Model, Scalar};
use num_dual::DualNum;
use solver::{EvalError, Problem};
use std::f64::consts::PI;

/// The bounds of [`Row::MidFraction`]: `t_m / T` inside `[0.15, 0.85]`
/// (every stage; verification checks the same bounds).
pub const MID_FRACTION: (f64, f64) = (0.15, 0.85);

/// What a constraint row is (for reports and the "active or satisfied" tests).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Row {
    /// `t_m / T` inside `[0.15, 0.85]`.
    MidFraction,
    /// `y⁽ᵏ⁾ = node data` at `s = 0, s_m, 1`, `k = 0 … 3` (B-spline basis only).
    Node,
    /// (40) at a grid point.
    YddBound,
    /// Fixed average speed `L/T`.
    Speed,
    /// (38) `q̇1 ≤ 0` at a grid point.
    StanceRate,
    /// (41) backward part `φ̇ ≤ 0`.
    SwingBack,
    /// (41) forward part `φ̇ ≥ 0`.
    SwingForward,
    /// (36) `N ≥ 0`.
    Normal,
    /// (37) `h ≥ 0`.
    Height,
    /// The feet passing at `t_m`: the contact point beside the stance foot,
    /// `x_c = 0` (with [`Row::PassTangent`], biped2's `q_m = (0, π)`; implies (39)).
    PassFoot,
    /// The feet passing: the contact point moves tangentially to the ground,
    /// `ż_c / v = 0` (`v` a constant speed scale, [`GaitProblem::pass_speed`]).
    PassTangent,
    /// The feet passing: the contact point moves forward, `−ẋ_c ≥ ℓ · margin`.
    PassForward,
    /// The feet passing: `z̈_c ≥ margin · (−ẋ_c)` (biped2: `2 q̇1 + q̇2 ≥ margin`).
    PassClearance,
    /// Normal impulse at impact ≥ 0.
    ImpactNormal,
    /// Trailing foot vertical velocity after impact ≥ 0.
    LiftOff,
    /// `|F_T| ≤ μ N` (two rows per point, impact included).
    Friction,
}

/// The NLP of one stage.
pub struct GaitProblem<'a, M: Model> {
    model: &'a M,
    settings: &'a PlanSettings,
    stage: Stage,
    x0: Vec<f64>,
    guess: Vec<f64>,
    rows: Vec<(Row, f64, f64)>,
    basis: Basis,
    proxy: [f64; 5],
    /// `ℓ`: half the contact point's reach (the pass rows' length scale).
    ell: f64,
    /// The tangency row's speed scale ([`Self::pass_speed`]).
    pass_speed: f64,
}

/// The linearisation `u ≈ Σ_k c_k y⁽ᵏ⁾` of the model's flat inverse at the
/// rest point `y = ẏ = … = 0` (first input): the stage-0 proxy of `u`,
/// finite where the inverse itself is not. For biped2 it is the report's
/// small-angle `u ≈ ÿ − (1 − ε) y⁽⁴⁾`. Zero where the inverse fails at rest.
pub fn input_proxy<M: Model>(model: &M) -> [f64; 5] {
    std::array::from_fn(|k| {
        let y: [num_dual::Dual64; 5] =
            std::array::from_fn(|i| num_dual::Dual64::new(0.0, if i == k { 1.0 } else { 0.0 }));
        model
            .flat_inverse(&y)
            .ok()
            .and_then(|p| p.u.first().map(|u| u.eps))
            .filter(|c| c.is_finite())
            .unwrap_or(0.0)
    })
}

/// The speed `v` of the tangency row `ż_c / v` ([`Row::PassTangent`]) for a
/// stage that starts with the contact point moving at `ẋ_c = vx` at `t_m`:
/// `|vx|`, at least `ℓ · margin` (and positive).
pub fn pass_speed(vx: f64, ell: f64, margin: f64) -> f64 {
    let floor = ell * margin;
    if vx.is_finite() {
        vx.abs().max(floor)
    } else {
        floor
    }
    .max(1e-9)
}

/// Simpson weights for `n` (even) intervals on `[0, 1]`.
pub fn simpson(n: usize) -> Vec<f64> {
    (0..=n)
        .map(|j| {
            let w = if j == 0 || j == n {
                1.0
            } else if j % 2 == 1 {
                4.0
            } else {
                2.0
            };
            w / (3.0 * n as f64)
        })
        .collect()
}

/// Step length `L = −x_c(q⁻)`: the contact point's distance ahead of the
/// stance foot at impact (`2 |sin q1⁻|` for biped2).
pub fn step_length<M: Model, D: Scalar>(model: &M, q_minus: &[D; 2]) -> D {
    -model.swing_foot(q_minus)[0]
}

impl<'a, M: Model> GaitProblem<'a, M> {
    /// The problem of `stage` starting at `x0`; `guess` is the report's
    /// guess (the feasibility stage's proximity target).
    pub fn new(
        model: &'a M,
        settings: &'a PlanSettings,
        stage: Stage,
        x0: Vec<f64>,
        guess: Vec<f64>,
    ) -> Result<Self, EvalError> {
        let basis = Basis::from_settings(settings);
        let mut p = Self {
            proxy: input_proxy(model),
            ell: 0.5 * crate::collocation::guess::reach(model),
            pass_speed: 1.0,
            basis,
            model,
            settings,
            stage,
            x0,
            guess,
            rows: Vec::new(),
        };
        let (q, dq) = gait::mid_state(&p.x0);
        let vx = contact_motion(model, &q, &dq).1[0];
        p.pass_speed = pass_speed(vx, p.ell, settings.constraints.pass_margin);
        let mut rows = Vec::new();
        let mut sink = Sink {
            values: Vec::new(),
            rows: Some(&mut rows),
        };
        // A dry run records the rows; values (possibly NaN) are discarded.
        let x0 = p.x0.clone();
        p.emit(&x0, &mut sink)?;
        p.rows = rows;
        Ok(p)
    }

    /// Relax the swing constraint (41 as meant) by `r ≥ 0`: `φ̇ ≥ −r` after
    /// `t_r`, `φ̇ ≤ r` before (a homotopy parameter; `0` is the constraint).
    pub fn relax_swing(&mut self, r: f64) {
        if !self.stage.swing() {
            return;
        }
        for row in &mut self.rows {
            match row.0 {
                Row::SwingForward => row.1 = -r,
                Row::SwingBack => row.2 = r,
                _ => {}
            }
        }
    }

    /// Relax the final stage's contact rows by `r ≥ 0` (homotopy parameter;
    /// `0` is the constraint): `h, N, impulse, lift-off ≥ −r`, and at `t_m`
    /// `|x_c| ≤ r`, `|ż_c / v| ≤ r`, `−ẋ_c ≥ ℓ · margin − r`,
    /// `z̈_c + margin · ẋ_c ≥ −r`.
    pub fn relax_contact(&mut self, r: f64) {
        if !self.stage.contact() {
            return;
        }
        for row in &mut self.rows {
            match row.0 {
                Row::Height
                | Row::Normal
                | Row::ImpactNormal
                | Row::LiftOff
                | Row::PassClearance => row.1 = -r,
                Row::PassFoot | Row::PassTangent => (row.1, row.2) = (-r, r),
                Row::PassForward => row.1 = self.ell * self.settings.constraints.pass_margin - r,
                _ => {}
            }
        }
    }

    /// The speed `v` of the tangency row `ż_c / v` ([`Row::PassTangent`]):
    /// the contact point's `|ẋ_c|` at `t_m` of the stage's start, at least
    /// `ℓ · pass_margin`.
    pub fn pass_speed(&self) -> f64 {
        self.pass_speed
    }

    /// The rows, in order.
    pub fn rows(&self) -> &[(Row, f64, f64)] {
        &self.rows
    }

    fn n_terms(&self) -> usize {
        self.basis.len()
    }

    pub(crate) fn decode<D: Scalar>(&self, x: &[D]) -> Result<Gait<D>, EvalError> {
        gait::decode(self.model, &self.basis, x).map_err(|e| EvalError(e.to_string()))
    }

    fn grid(&self) -> usize {
        self.settings.stages.grid
    }

    /// Which rows this stage imposes.
    pub(crate) fn flags(&self) -> RowFlags {
        RowFlags {
            forward_stance: self.stage.forward_stance(),
            swing: self.stage.swing(),
            contact: self.stage.contact(),
            friction: self.settings.constraints.friction,
            pin_mid: self.settings.stages.pin_mid_always,
        }
    }

    /// The model.
    pub(crate) fn model(&self) -> &M {
        self.model
    }

    /// The trajectory family.
    pub(crate) fn basis(&self) -> &Basis {
        &self.basis
    }

    /// Every row, in order, into `out`: rows of one flat-output sample
    /// through [`Out::rows`] (rows the stage does not impose are not
    /// evaluated, except on the dry run that records them), node rows
    /// through [`Out::node`], the rest (functions of the boundary
    /// variables) through [`Out::push`].
    pub(crate) fn emit<D: Scalar, O: Out<D>>(&self, x: &[D], out: &mut O) -> Result<(), EvalError> {
        let st = self.settings;
        let gait = self.decode(x)?;
        let tr = &gait.trajectory;
        let model = self.model;
        let flags = self.flags();
        let n = self.grid();
        // Stage 0 keeps twice the margin: the dense grid then stays inside.
        let lim = if self.stage == Stage::Feasibility {
            st.ydd_limit(2.0)
        } else {
            st.ydd_limit(1.0)
        };
        out.push(
            Row::MidFraction,
            x[gait::T_MID] / x[gait::PERIOD],
            MID_FRACTION.0,
            MID_FRACTION.1,
        );
        if self.basis.has_node_rows() {
            let at = [D::from(0.0), tr.s_mid(), D::from(1.0)];
            for (i, r) in gait.node_residuals().into_iter().enumerate() {
                out.node(r, at[i / 4], i % 4);
            }
        }
        let grid: Vec<O::Sample> = (0..=n)
            .map(|j| out.at(tr, D::from(j as f64 / n as f64)))
            .collect();
        for y in &grid {
            out.rows(model, &flags, SampleRows::YddBound { lim }, y)?;
        }
        if let Some(v) = st.constraints.speed {
            out.push(
                Row::Speed,
                step_length(self.model, &gait.pre.0) / x[gait::PERIOD],
                v,
                v,
            );
        }
        if self.stage == Stage::Feasibility {
            return Ok(());
        }
        for y in &grid {
            out.rows(model, &flags, SampleRows::StanceRate, y)?;
        }
        let s_r = x[gait::S_REV];
        let nb = (n / 3).max(4);
        for j in 1..=nb {
            let s = s_r * (j as f64 / nb as f64);
            out.rows_at(model, &flags, SampleRows::SwingBack, tr, s)?;
        }
        // Forward part: 2n + 1 points clustered at both ends (Chebyshev–Lobatto),
        // where retraction before impact hides between uniform points.
        for j in 0..=2 * n {
            let sigma = 0.5 * (1.0 - (PI * j as f64 / (2 * n) as f64).cos());
            let s = s_r + (-s_r + 1.0) * sigma;
            out.rows_at(model, &flags, SampleRows::SwingForward, tr, s)?;
        }
        for (j, y) in grid.iter().enumerate() {
            let interior = j > 0 && j < n;
            out.rows(model, &flags, SampleRows::Contact { interior }, y)?;
        }
        // h near the feet passing (h = O((t − t_m)²) there): n/2 extra points
        // within ±0.1 of s_m (moving with it), s_m itself excluded.
        let s_m = tr.s_mid();
        let nh = n / 4;
        for j in 1..=nh {
            for sign in [-1.0, 1.0] {
                let s = s_m + sign * 0.1 * (j as f64 / nh as f64);
                out.rows_at(model, &flags, SampleRows::Height, tr, s)?;
            }
        }
        let pass = SampleRows::PassClearance {
            margin: st.constraints.pass_margin,
        };
        const INF: f64 = f64::INFINITY;
        let ct = flags.contact;
        // The feet passing at `t_m`, on the contact point of the mid state
        // `(q_m, q̇_m)`: beside the stance foot, `x_c = 0`; moving
        // tangentially, `ż_c / v = 0`; forward, `−ẋ_c ≥ ℓ · margin`; and (a
        // sample row, it needs `q̈`) turning upward. For biped2 these hold
        // where the report's pins `q_m = (0, π)` and its pass row
        // `2 q̇1 + q̇2 ≥ margin` do: `x_c = 0` on `q2 = π`, where the path's
        // slope is `tan q1`; at `(0, π)`, `ẋ_c = −ℓ q̇2`,
        // `z̈_c = ℓ q̇2 (2 q̇1 + q̇2)`. `v` is the foot's speed at the stage's
        // start ([`Self::pass_speed`]): `ż_c` alone has a gradient that scales
        // with the speed (0.18 for biped2's gait), and with it the final stage
        // under num-dual derivatives ran to its iteration limit; the slope
        // `ż_c / (−ẋ_c)` itself lost a perturbation-suite point (ε = 0.2,
        // q1⁻ = −0.1 ended LocallyInfeasible), `ẋ_c` being small on the way.
        {
            let (q, dq) = gait::mid_state(x);
            let (p, v) = contact_motion(model, &q, &dq);
            let (lo, hi) = b(ct || flags.pin_mid, 0.0, 0.0);
            out.push(Row::PassFoot, p[0], lo, hi);
            out.push(Row::PassTangent, v[1] / self.pass_speed, lo, hi);
            let (lo, hi) = b(ct, self.ell * st.constraints.pass_margin, INF);
            out.push(Row::PassForward, -v[0], lo, hi);
        }
        out.rows_at(model, &flags, pass, tr, s_m)?;
        let imp = &gait.impact;
        let (lo, hi) = b(ct, 0.0, INF);
        out.push(Row::ImpactNormal, imp.impulse[1], lo, hi);
        out.push(Row::LiftOff, imp.trailing_foot_velocity[1], lo, hi);
        if let Some(mu) = st.constraints.friction {
            let (lo, hi) = b(ct, -INF, 0.0);
            out.push(Row::Friction, imp.impulse[0] - imp.impulse[1] * mu, lo, hi);
            out.push(Row::Friction, -imp.impulse[0] - imp.impulse[1] * mu, lo, hi);
        }
        Ok(())
    }

    /// The objective's integrand and its weights on the grid `s_j = j/n`:
    /// `f = factor · Σ_j w_j term(y(s_j)) + extra` (see [`Self::objective_outer`]).
    pub(crate) fn objective_terms_at(&self) -> (Term, Vec<f64>) {
        let n = self.grid();
        if !self.stage.has_objective() {
            return (Term::Proxy(self.proxy), simpson(n));
        }
        let w = match self.settings.stages.objective {
            Objective::SampleSum => vec![1.0; n + 1],
            _ => simpson(n),
        };
        (Term::InputSquared, w)
    }

    /// `(factor, extra)` of the objective `f = factor · acc + extra`, where
    /// `acc = Σ_j w_j term(y(s_j))` (see [`Self::objective_terms_at`]): the
    /// parts that depend on the boundary variables only.
    pub(crate) fn objective_outer<D: Scalar>(&self, x: &[D], gait: &Gait<D>) -> (D, D) {
        // s_r only matters with the swing constraint: keep it put elsewhere.
        let d = x[gait::S_REV] - self.x0[gait::S_REV];
        let reg = if self.stage.swing() {
            D::from(0.0)
        } else {
            d * d * 1e-6
        };
        if self.stage.has_objective() {
            let scale = self.settings.objective_factor();
            let factor = match self.settings.stages.objective {
                Objective::SampleSum => D::from(scale),
                Objective::Energy => x[gait::PERIOD] * scale,
                Objective::CostOfTransport => {
                    x[gait::PERIOD] * scale / step_length(self.model, &gait.pre.0)
                }
            };
            return (factor, reg);
        }
        // Feasibility: the linearised proxy of ∫u² (finite everywhere; for
        // biped2 u ≈ ÿ − (1 − ε) y⁽⁴⁾, see `input_proxy`) times T, plus a
        // pull towards the guess.
        let mut pull = reg;
        for (i, (&xi, &gi)) in x.iter().zip(&self.guess).enumerate().take(gait::FOURIER) {
            if i != gait::S_REV {
                let d = xi - gi;
                pull += d * d * 1e-3;
            }
        }
        (x[gait::PERIOD], pull)
    }

    /// The objective (see [`Self::objective_outer`]).
    fn objective_value<D: Scalar>(&self, x: &[D]) -> Result<D, EvalError> {
        let gait = self.decode(x)?;
        let (term, w) = self.objective_terms_at();
        let n = self.grid();
        let mut acc = D::from(0.0);
        for (j, wj) in w.iter().enumerate() {
            let y = gait.trajectory.eval(D::from(j as f64 / n as f64));
            acc += term.eval(self.model, &y)? * *wj;
        }
        let (factor, extra) = self.objective_outer(x, &gait);
        Ok(factor * acc + extra)
    }
}

impl<M: Model> Problem for GaitProblem<'_, M> {
    fn n_vars(&self) -> usize {
        gait::n_vars(self.n_terms())
    }
    fn n_cons(&self) -> usize {
        self.rows.len()
    }
    fn var_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let st = self.settings;
        let n = self.n_vars();
        let (mut lo, mut hi) = (vec![f64::NEG_INFINITY; n], vec![f64::INFINITY; n]);
        lo[gait::PERIOD] = st.constraints.period_min;
        hi[gait::PERIOD] = st.constraints.period_max;
        lo[gait::T_MID] = 0.05;
        hi[gait::T_MID] = st.constraints.period_max;
        lo[gait::Q1_MINUS] = st.constraints.q1_minus_min;
        hi[gait::Q1_MINUS] = st.constraints.q1_minus_max;
        if let Some(q) = st.constraints.q1_minus_fixed {
            // Fixed step length: a fixed variable (x_L = x_U), not an
            // equality row the solver could drift off in restoration.
            (lo[gait::Q1_MINUS], hi[gait::Q1_MINUS]) = (q, q);
        }
        lo[gait::Q1_MID] = -PI / 2.0;
        hi[gait::Q1_MID] = PI / 2.0;
        lo[gait::S_REV] = 0.02;
        hi[gait::S_REV] = 0.98;
        if self.stage.swing() && !st.stages.swing_reversal_free {
            // t_r fixed where the previous gait's swing turned forward.
            lo[gait::S_REV] = self.x0[gait::S_REV];
            hi[gait::S_REV] = self.x0[gait::S_REV];
        }
        for i in [
            gait::DQ1_MINUS,
            gait::DQ2_MINUS,
            gait::DQ1_MID,
            gait::DQ2_MID,
        ] {
            lo[i] = -st.constraints.rate_max;
            hi[i] = st.constraints.rate_max;
        }
        for i in gait::FOURIER..n {
            lo[i] = -st.constraints.coefficient_max;
            hi[i] = st.constraints.coefficient_max;
        }
        (lo, hi)
    }
    fn con_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (
            self.rows.iter().map(|r| r.1).collect(),
            self.rows.iter().map(|r| r.2).collect(),
        )
    }
    fn initial_point(&self) -> Vec<f64> {
        self.x0.clone()
    }
    fn objective<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D]) -> Result<D, EvalError> {
        self.objective_value(x)
    }
    fn constraints<D: DualNum<Primitive = f64> + Copy>(
        &self,
        x: &[D],
        g: &mut [D],
    ) -> Result<(), EvalError> {
        let mut sink = Sink {
            values: Vec::with_capacity(g.len()),
            rows: None,
        };
        self.emit(x, &mut sink)?;
        if sink.values.len() != g.len() {
            return Err(EvalError(format!(
                "{} constraint rows, expected {}",
                sink.values.len(),
                g.len()
            )));
        }
        g.copy_from_slice(&sink.values);
        Ok(())
    }
}
