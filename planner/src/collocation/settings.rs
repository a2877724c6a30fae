//! Settings of the collocation transcription (`[collocation]` in a plan config).

use super::layout::Scheme;
use crate::settings::SettingsError;
use serde::{Deserialize, Serialize};
use solver::{HessianApprox, LinearSolverChoice};

/// What the collocation NLP minimises.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CollocationObjective {
    /// `∫₀ᵀ |u|² dt` (Simpson on Hermite–Simpson intervals, trapezoid rule otherwise).
    Energy,
    /// `∫₀ᵀ |u|² dt / L`, `L` the step length (per distance walked).
    CostOfTransport,
}

/// All settings of a collocation plan. Times are in the model's time unit;
/// `None` for a period bound takes it from the model's time scale `τ`
/// (see `collocation::guess`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CollocationSettings {
    /// Hermite–Simpson (default) or trapezoid.
    pub scheme: Scheme,
    /// Intervals `N` (even; half before the feet pass, half after).
    pub intervals: usize,
    /// Step length `L` (the contact point's distance ahead of the stance
    /// foot at impact), fixed unless `free_step`; `None`: `0.15 ×` the
    /// contact point's reach (resolved by `collocation::plan`).
    pub step_length: Option<f64>,
    /// Leave the step length free (`L ≥ min_step`; `step_length` is then only the guess).
    pub free_step: bool,
    /// Lower bound on the step length when it is free.
    pub min_step: f64,
    /// Initial guess of the period (`None`: `2.5 τ`).
    pub period: Option<f64>,
    /// (34) lower bound on `T` (`None`: `0.2 τ`).
    pub period_min: Option<f64>,
    /// (34) upper bound on `T` (`None`: `4 τ`).
    pub period_max: Option<f64>,
    /// Objective.
    pub objective: CollocationObjective,
    /// Friction coefficient on the ground reaction and the impact impulse; `None`: not imposed.
    pub friction: Option<f64>,
    /// `−ẋ_c ≥ pass_margin` as the feet pass (the contact point moves forward through the stance foot).
    pub pass_margin: f64,
    /// (38) the first coordinate's rate `q̇₀ ≤ 0` at every point (for biped-like
    /// models whose first coordinate is the stance leg's angle).
    pub stance_rate: bool,
    /// The scuffing rows: (37) `z_c ≥ 0` between the ends and the mid-step
    /// pinning (`x_c = 0`, `ż_c = 0`, `−ẋ_c ≥ pass_margin` at `t_m`). Off
    /// only to compare with the flat transcription's stages 1–3, which have none.
    pub no_scuffing: bool,
    /// The contact point never moves backwards after the feet pass: `ẋ_c ≤ 0` on `[t_m, T]`.
    pub swing_forward: bool,
    /// (40) for a flat model: `|ÿ| ≤ 1 − ydd_margin` (`ÿ` from the state); `None`: not imposed.
    pub ydd_margin: Option<f64>,
    /// Box on every velocity variable.
    pub rate_max: f64,
    /// Box on every input (`None`: unbounded).
    pub input_max: Option<f64>,
    /// Mesh refinement: a converged stage whose rows hold at the points but
    /// not between them (dense rows, re-simulation) is solved again on a
    /// grid twice as fine, while the intervals stay ≤ `max_intervals`
    /// (below `2 × intervals`: no refinement).
    pub max_intervals: usize,
    /// Dense verification points per interval (between the nodes; ≥ 10).
    pub dense_factor: usize,
    /// Verification tolerance of the path and point rows (an active path
    /// row is violated between the points by the interpolant's `O(h⁴)`
    /// error: `1e-5` at the default grid, smaller on refined grids).
    pub verify_tol: f64,
    /// Re-simulation: max state deviation, `|t_impact − T|` and periodicity error.
    pub sim_tol: f64,
    /// Solver tolerance.
    pub tol: f64,
    /// Solver acceptable tolerance (≥ `tol`).
    pub acceptable_tol: f64,
    /// Solver iteration limit per stage.
    pub max_iter: usize,
    /// Hessian of the Lagrangian, `"exact"` or `"lbfgs"` (exact is cheap
    /// here: block-local sweeps).
    pub hessian: HessianApprox,
    /// Print the solver's iteration log on stdout.
    pub print: bool,
    /// KKT back-end: `"auto"`, `"dense"` or `"sparse"` (the solver's [`LinearSolverChoice`]).
    pub kkt: LinearSolverChoice,
}

impl Default for CollocationSettings {
    fn default() -> Self {
        Self {
            scheme: Scheme::HermiteSimpson,
            intervals: 20,
            step_length: None,
            free_step: false,
            min_step: 0.05,
            period: None,
            period_min: None,
            period_max: None,
            objective: CollocationObjective::Energy,
            friction: None,
            pass_margin: 0.02,
            stance_rate: false,
            no_scuffing: true,
            swing_forward: false,
            ydd_margin: None,
            rate_max: 20.0,
            input_max: None,
            max_intervals: 160,
            dense_factor: 20,
            verify_tol: 1e-5,
            sim_tol: 1e-3,
            tol: 1e-6,
            acceptable_tol: 1e-4,
            max_iter: 300,
            hessian: HessianApprox::Exact,
            print: false,
            kkt: LinearSolverChoice::Auto,
        }
    }
}

fn invalid(name: &'static str, reason: impl Into<String>) -> SettingsError {
    SettingsError::Invalid {
        name,
        reason: reason.into(),
    }
}

impl CollocationSettings {
    /// Check every value; the first problem found is returned.
    #[allow(clippy::neg_cmp_op_on_partial_ord)] // `!(a > b)` also rejects NaN
    pub fn validate(&self) -> Result<(), SettingsError> {
        if self.intervals < 4 || !self.intervals.is_multiple_of(2) || self.intervals > 400 {
            return Err(invalid(
                "collocation.intervals",
                format!("must be even, 4 ≤ N ≤ 400, got {}", self.intervals),
            ));
        }
        if self.max_intervals > 400 {
            return Err(invalid(
                "collocation.max_intervals",
                format!(
                    "must be ≤ 400 (the largest grid), got {}",
                    self.max_intervals
                ),
            ));
        }
        if let Some(l) = self.step_length
            && !(l > 0.0 && l.is_finite())
        {
            return Err(invalid(
                "collocation.step_length",
                format!("must be finite and > 0, got {l}"),
            ));
        }
        if !(self.min_step > 0.0 && self.min_step.is_finite()) {
            return Err(invalid(
                "collocation.min_step",
                format!("must be finite and > 0, got {}", self.min_step),
            ));
        }
        for (name, v) in [
            ("collocation.period", self.period),
            ("collocation.period_min", self.period_min),
            ("collocation.period_max", self.period_max),
        ] {
            if let Some(v) = v
                && !(v > 0.0 && v.is_finite())
            {
                return Err(invalid(name, format!("must be finite and > 0, got {v}")));
            }
        }
        if let (Some(a), Some(b)) = (self.period_min, self.period_max)
            && a > b
        {
            return Err(invalid(
                "collocation.period_max",
                format!("need period_min ≤ period_max, got {a} and {b}"),
            ));
        }
        if let Some(mu) = self.friction
            && !(mu > 0.0 && mu.is_finite())
        {
            return Err(invalid(
                "collocation.friction",
                format!("must be finite and > 0, got {mu}"),
            ));
        }
        if let Some(m) = self.ydd_margin
            && !(m > 0.0 && m < 1.0)
        {
            return Err(invalid("collocation.ydd_margin", "must lie in (0, 1)"));
        }
        if !(self.pass_margin >= 0.0 && self.pass_margin.is_finite()) {
            return Err(invalid(
                "collocation.pass_margin",
                format!("must be finite and ≥ 0, got {}", self.pass_margin),
            ));
        }
        if !(self.rate_max > 0.0 && self.rate_max.is_finite()) {
            return Err(invalid(
                "collocation.rate_max",
                format!("must be finite and > 0, got {}", self.rate_max),
            ));
        }
        if let Some(u) = self.input_max
            && !(u > 0.0 && u.is_finite())
        {
            return Err(invalid(
                "collocation.input_max",
                format!("must be finite and > 0, got {u}"),
            ));
        }
        if !(10..=100).contains(&self.dense_factor) {
            return Err(invalid(
                "collocation.dense_factor",
                format!(
                    "need 10 ≤ dense_factor ≤ 100 (≥ 10: the verification grid; ≤ 100: memory), got {}",
                    self.dense_factor
                ),
            ));
        }
        for (name, v) in [
            ("collocation.verify_tol", self.verify_tol),
            ("collocation.sim_tol", self.sim_tol),
            ("collocation.tol", self.tol),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(invalid(name, format!("must be finite and > 0, got {v}")));
            }
        }
        if !(self.acceptable_tol >= self.tol && self.acceptable_tol.is_finite()) {
            return Err(invalid(
                "collocation.acceptable_tol",
                format!(
                    "need tol ≤ acceptable_tol (finite), got {} (tol {})",
                    self.acceptable_tol, self.tol
                ),
            ));
        }
        if self.max_iter == 0 {
            return Err(invalid("collocation.max_iter", "must be ≥ 1"));
        }
        Ok(())
    }
}
