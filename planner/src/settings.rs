//! Typed planner settings (TOML via serde, unknown keys rejected).

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// What the optimiser minimises.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// `∫₀ᵀ u² dt` (Simpson on the optimiser's grid).
    Energy,
    /// The report's `uᵀu` over the grid samples.
    SampleSum,
    /// `∫₀ᵀ u² dt / L`, `L` the step length (per distance walked).
    CostOfTransport,
}

/// Which trajectory family the planner optimises over.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BasisKind {
    /// The seed report's `y₁ + w F` (Hermite part and Fourier series,
    /// `fourier_terms` coefficients; node data built in).
    Fourier,
    /// Clamped uniform quintic B-splines, `spline_segments` segments
    /// (`spline_segments + 5` coefficients; node data as 12 equality rows).
    Bspline,
}

/// Which Hessian the solver uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Hessian {
    /// Exact, from num-dual (`n(n+1)/2` hyper-dual sweeps per iteration).
    Exact,
    /// Limited-memory BFGS (first derivatives only; cheap iterations).
    Lbfgs,
}

/// How the solver's first derivatives of the flat transcription are computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Derivatives {
    /// Chained through one flat-output sample (`planner::structured`):
    /// a 5-direction sweep of the model per sample, a 10-direction sweep of
    /// the trajectory and the basis jets for the coefficients.
    Structured,
    /// One num-dual sweep of the whole NLP per variable (`solver::AutoDiff`).
    Autodiff,
}

/// Barrier-parameter rule of the solver.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Barrier {
    /// Fiacco–McCormick (monotone decrease).
    Monotone,
    /// Adaptive (centrality rule, monotone fallback).
    Adaptive,
}

/// The report's initial guess (its eqs 28, 29; states as `(q1, q̇1, q2, q̇2)`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Guess {
    /// Step period `T`.
    pub period: f64,
    /// Mid time `t_m`.
    pub t_mid: f64,
    /// Pre-impact state `q⁻`.
    pub q_minus: [f64; 4],
    /// Mid state `q_m`.
    pub q_mid: [f64; 4],
}

impl Default for Guess {
    fn default() -> Self {
        Self {
            period: 2.0,
            t_mid: 1.0,
            q_minus: [-PI / 9.0, -0.4, 11.0 * PI / 9.0, 0.2],
            q_mid: [-PI / 36.0, -0.12, 17.0 * PI / 18.0, 0.15],
        }
    }
}

/// All settings of a plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlanSettings {
    /// Trajectory basis (`"fourier"`, the default, or `"bspline"`).
    pub basis: BasisKind,
    /// Number of Fourier terms (report: 10, then 14); `basis = "fourier"`.
    pub fourier_terms: usize,
    /// Number of B-spline segments `m` (`m + 5` coefficients); `basis =
    /// "bspline"`. At least [`MIN_SPLINE_SEGMENTS`]: the four conditions at
    /// `s_m` need two whole segments between `s_m` and either end for every
    /// `s_m` the `t_m/T ∈ [0.15, 0.85]` row allows.
    pub spline_segments: usize,
    /// Initial guess.
    pub guess: Guess,
    /// (34): `T ≤ period_max`.
    pub period_max: f64,
    /// Lower bound on `T` (keeps the step away from zero).
    pub period_min: f64,
    /// (35): `q1_minus_min ≤ q1⁻ ≤ q1_minus_max`.
    pub q1_minus_min: f64,
    /// See `q1_minus_min`.
    pub q1_minus_max: f64,
    /// Fix the step length by fixing `q1⁻` in the stages after the first
    /// (step length `L = 2 |sin q1⁻|`); `None` leaves it free.
    pub q1_minus_fixed: Option<f64>,
    /// Fix the average speed `L/T` in the stages after the first; `None` leaves it free.
    pub speed: Option<f64>,
    /// (40): `|ÿ| ≤ 1 − ydd_margin` (the flat inverse is singular at 1).
    pub ydd_margin: f64,
    /// (39): `|q_m1| ≤ q1_mid_max`.
    pub q1_mid_max: f64,
    /// Objective of stages 1 and later.
    pub objective: Objective,
    /// Grid intervals of the optimiser (even; points = intervals + 1).
    pub grid: usize,
    /// Verification grid = `verify_factor × grid` intervals (≥ 10).
    pub verify_factor: usize,
    /// Friction coefficient imposed in the final stage (ground and impact); `None`: only reported.
    pub friction: Option<f64>,
    /// Warm-started solves with the swing constraint relaxed (from the
    /// previous stage's violation down to zero) before stage 3 proper
    /// (`0`, the default: none; measured slower on the default gait, see
    /// the README's Planning section).
    pub swing_homotopy: usize,
    /// Warm-started solves with the final stage's contact rows relaxed
    /// (from the previous stage's violation down to zero) before it proper
    /// (`0`, the default: none).
    pub contact_homotopy: usize,
    /// Pin the mid state's angles to `q_m = (0, π)` (the feet passing) in
    /// every stage, not only in the final one (the guess's `q_m` angles are
    /// then replaced; its velocities are kept).
    pub pin_mid_always: bool,
    /// Whether the swing-reversal time `t_r` is a decision variable (else it
    /// stays where the previous stage's swing first turned forward).
    pub swing_reversal_free: bool,
    /// Hessian of the Lagrangian used by the solver.
    pub hessian: Hessian,
    /// How the first derivatives are computed (same values up to rounding).
    pub derivatives: Derivatives,
    /// Solver iteration limit per stage.
    pub max_iter: usize,
    /// Solver tolerance (scaled KKT error for `Solved`).
    pub tol: f64,
    /// Solver tolerance for `SolvedToAcceptableLevel` (≥ `tol`).
    pub acceptable_tol: f64,
    /// Verification tolerance on inequality constraints (absolute).
    pub verify_tol: f64,
    /// Box on the (scaled) Fourier coefficients, `|c_k| ≤ coefficient_max`
    /// (keeps the solver out of wild excursions; a unit coefficient moves
    /// `y⁽⁴⁾` by O(1/T⁴)). With `basis = "bspline"` the same box on the
    /// (unscaled) B-spline coefficients, in the units of `y` (inactive in
    /// practice: the control polygon stays near the curve, `|y| < 1`).
    pub coefficient_max: f64,
    /// Box on the velocity variables `|q̇⁻|, |q̇_m| ≤ rate_max`.
    pub rate_max: f64,
    /// Margin of `2 q̇1 + q̇2 ≥ margin` at `t_m` (h'' > 0 as the feet pass).
    pub pass_margin: f64,
    /// Constant factor on the objective of stages 1 and later (the solver's
    /// view only; reported objectives are unscaled).
    pub objective_scale: f64,
    /// Barrier-parameter rule of the solver in stages 0–3.
    pub barrier: Barrier,
    /// Barrier-parameter rule of the solver in the final stage.
    pub barrier_final: Barrier,
    /// Iteration limit of the exact-Hessian polish of a stage that stopped
    /// at its iteration limit (`0`: no polish).
    pub polish_iter: usize,
}

impl Default for PlanSettings {
    fn default() -> Self {
        Self {
            basis: BasisKind::Fourier,
            fourier_terms: 14,
            spline_segments: 16,
            guess: Guess::default(),
            period_max: 3.0,
            period_min: 0.5,
            q1_minus_min: -PI / 4.0,
            q1_minus_max: 0.0,
            q1_minus_fixed: Some(-0.1),
            speed: None,
            ydd_margin: 0.02,
            q1_mid_max: 0.08,
            objective: Objective::Energy,
            grid: 40,
            verify_factor: 20,
            friction: None,
            max_iter: 500,
            hessian: Hessian::Lbfgs,
            derivatives: Derivatives::Structured,
            swing_homotopy: 0,
            swing_reversal_free: true,
            contact_homotopy: 0,
            pin_mid_always: false,
            tol: 1e-5,
            acceptable_tol: 1e-4,
            verify_tol: 1e-6,
            pass_margin: 0.02,
            coefficient_max: 10.0,
            rate_max: 10.0,
            objective_scale: 1.0,
            barrier: Barrier::Adaptive,
            barrier_final: Barrier::Monotone,
            polish_iter: 150,
        }
    }
}

/// Fewest B-spline segments `m`: with `0.15 ≤ s_m ≤ 0.85`, `0.15 m ≥ 2`.
/// (Fewer leave the four `s_m` conditions only three free coefficients
/// when `s_m` lies within two segments of an end, where the end conditions
/// fix four: no spline then meets the node data.)
pub const MIN_SPLINE_SEGMENTS: usize = 14;

/// Loosest verification tolerance accepted: "verified" must never depend on
/// a user making the checks lax (absolute, in the constraints' units).
pub const MAX_VERIFY_TOL: f64 = 1e-4;
/// Loosest solver tolerance accepted (`tol`, `acceptable_tol`).
pub const MAX_SOLVER_TOL: f64 = 1e-2;
/// Largest optimiser grid (intervals); a plan's cost grows with it.
pub const MAX_GRID: usize = 400;
/// Largest per-stage iteration limit.
pub const MAX_ITER_LIMIT: usize = 20_000;

/// A setting that cannot work, with the reason.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SettingsError {
    /// The TOML text does not parse or has an unknown key.
    #[error("bad config: {0}")]
    Parse(String),
    /// A value out of its meaningful range.
    #[error("bad setting `{name}`: {reason}")]
    Invalid {
        /// Setting name.
        name: &'static str,
        /// Why.
        reason: String,
    },
}

fn invalid(name: &'static str, reason: impl Into<String>) -> SettingsError {
    SettingsError::Invalid {
        name,
        reason: reason.into(),
    }
}

impl PlanSettings {
    /// Every floating-point setting must be a finite number.
    fn check_finite(&self) -> Result<(), SettingsError> {
        let g = &self.guess;
        let mut named: Vec<(&'static str, f64)> = vec![
            ("guess.period", g.period),
            ("guess.t_mid", g.t_mid),
            ("period_max", self.period_max),
            ("period_min", self.period_min),
            ("q1_minus_min", self.q1_minus_min),
            ("q1_minus_max", self.q1_minus_max),
            ("ydd_margin", self.ydd_margin),
            ("q1_mid_max", self.q1_mid_max),
            ("tol", self.tol),
            ("acceptable_tol", self.acceptable_tol),
            ("verify_tol", self.verify_tol),
            ("coefficient_max", self.coefficient_max),
            ("rate_max", self.rate_max),
            ("pass_margin", self.pass_margin),
            ("objective_scale", self.objective_scale),
        ];
        named.extend(self.q1_minus_fixed.map(|v| ("q1_minus_fixed", v)));
        named.extend(self.speed.map(|v| ("speed", v)));
        named.extend(self.friction.map(|v| ("friction", v)));
        const Q_MINUS: [&str; 4] = [
            "guess.q_minus[0]",
            "guess.q_minus[1]",
            "guess.q_minus[2]",
            "guess.q_minus[3]",
        ];
        const Q_MID: [&str; 4] = [
            "guess.q_mid[0]",
            "guess.q_mid[1]",
            "guess.q_mid[2]",
            "guess.q_mid[3]",
        ];
        named.extend(Q_MINUS.iter().zip(g.q_minus).map(|(n, v)| (*n, v)));
        named.extend(Q_MID.iter().zip(g.q_mid).map(|(n, v)| (*n, v)));
        match named.into_iter().find(|(_, v)| !v.is_finite()) {
            Some((name, v)) => Err(invalid(name, format!("must be a finite number, got {v}"))),
            None => Ok(()),
        }
    }

    /// Parse TOML (every key optional, unknown keys rejected) and validate.
    pub fn from_toml(text: &str) -> Result<Self, SettingsError> {
        let table: toml::Table =
            toml::from_str(text).map_err(|e| SettingsError::Parse(e.to_string()))?;
        Self::from_table(table)
    }

    /// [`PlanSettings::from_toml`] from a parsed table. `eps` (a model
    /// parameter, no longer a plan setting) is a clear error.
    pub fn from_table(table: toml::Table) -> Result<Self, SettingsError> {
        if table.contains_key("eps") {
            return Err(invalid(
                "eps",
                "eps is a model parameter, not a plan setting: use `--set eps=VALUE` \
                 or a `[model]` table (`eps = VALUE` under `[model]`)",
            ));
        }
        let s: Self = toml::Value::Table(table)
            .try_into()
            .map_err(|e: toml::de::Error| SettingsError::Parse(e.to_string()))?;
        s.validate()?;
        Ok(s)
    }

    /// Check every value; the first problem found is returned.
    // `!(a > b)` on purpose: it also rejects NaN.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    pub fn validate(&self) -> Result<(), SettingsError> {
        let g = &self.guess;
        self.check_finite()?;
        if self.fourier_terms > 60 {
            return Err(invalid("fourier_terms", "at most 60"));
        }
        if self.spline_segments < MIN_SPLINE_SEGMENTS || self.spline_segments > 200 {
            return Err(invalid(
                "spline_segments",
                format!(
                    "need {MIN_SPLINE_SEGMENTS} ≤ spline_segments ≤ 200, got {} (the four \
                     conditions at s_m need two whole segments to either end for every \
                     t_m/T in [0.15, 0.85])",
                    self.spline_segments
                ),
            ));
        }
        if !(self.period_min > 0.0) {
            return Err(invalid(
                "period_min",
                format!("must be > 0, got {}", self.period_min),
            ));
        }
        if !(self.period_max >= self.period_min) {
            return Err(invalid(
                "period_max",
                format!(
                    "need period_min ≤ period_max, got {} and {}",
                    self.period_min, self.period_max
                ),
            ));
        }
        if !(g.period >= self.period_min && g.period <= self.period_max) {
            return Err(invalid(
                "guess.period",
                format!(
                    "need period_min ≤ T ≤ period_max ({} … {}), got {}",
                    self.period_min, self.period_max, g.period
                ),
            ));
        }
        if !(g.t_mid > 0.0 && g.t_mid < g.period) {
            return Err(invalid("guess.t_mid", "need 0 < t_mid < period"));
        }
        if !(self.q1_minus_min < self.q1_minus_max)
            || self.q1_minus_min < -PI / 2.0
            || self.q1_minus_max > PI / 2.0
        {
            return Err(invalid(
                "q1_minus_min",
                "need -π/2 ≤ q1_minus_min < q1_minus_max ≤ π/2",
            ));
        }
        if let Some(q) = self.q1_minus_fixed
            && (!(q >= self.q1_minus_min && q <= self.q1_minus_max) || q == 0.0)
        {
            return Err(invalid(
                "q1_minus_fixed",
                format!("{q} is outside [q1_minus_min, q1_minus_max] or zero (no step)"),
            ));
        }
        if let Some(v) = self.speed
            && !(v > 0.0)
        {
            return Err(invalid("speed", "must be > 0"));
        }
        if !(self.ydd_margin > 0.0 && self.ydd_margin < 1.0) {
            return Err(invalid("ydd_margin", "must lie in (0, 1)"));
        }
        if !(self.q1_mid_max > 0.0) {
            return Err(invalid("q1_mid_max", "must be > 0"));
        }
        if self.grid < 8 || !self.grid.is_multiple_of(2) || self.grid > MAX_GRID {
            return Err(invalid(
                "grid",
                format!("must be even, 8 ≤ grid ≤ {MAX_GRID} (cost grows with the grid)"),
            ));
        }
        if self.verify_factor < 10 || self.verify_factor > 100 {
            return Err(invalid(
                "verify_factor",
                "need 10 ≤ verify_factor ≤ 100 (≥ 10: the verification grid; ≤ 100: memory)",
            ));
        }
        if let Some(mu) = self.friction
            && !(mu > 0.0)
        {
            return Err(invalid("friction", "must be > 0"));
        }
        if self.max_iter == 0 || self.max_iter > MAX_ITER_LIMIT {
            return Err(invalid(
                "max_iter",
                format!(
                    "need 1 ≤ max_iter ≤ {MAX_ITER_LIMIT}, got {}",
                    self.max_iter
                ),
            ));
        }
        if !(self.tol > 0.0 && self.tol <= MAX_SOLVER_TOL) {
            return Err(invalid(
                "tol",
                format!("need 0 < tol ≤ {MAX_SOLVER_TOL:e}, got {}", self.tol),
            ));
        }
        if !(self.verify_tol > 0.0 && self.verify_tol <= MAX_VERIFY_TOL) {
            return Err(invalid(
                "verify_tol",
                format!(
                    "need 0 < verify_tol ≤ {MAX_VERIFY_TOL:e}, got {} (a looser check could call an infeasible gait verified)",
                    self.verify_tol
                ),
            ));
        }
        if !(self.pass_margin >= 0.0 && self.pass_margin.is_finite()) {
            return Err(invalid("pass_margin", "must be finite and ≥ 0"));
        }
        if !(self.acceptable_tol >= self.tol && self.acceptable_tol <= MAX_SOLVER_TOL) {
            return Err(invalid(
                "acceptable_tol",
                format!("need tol ≤ acceptable_tol ≤ {MAX_SOLVER_TOL:e}"),
            ));
        }
        if !(self.objective_scale > 0.0 && self.objective_scale.is_finite()) {
            return Err(invalid("objective_scale", "must be finite and > 0"));
        }
        if !(self.coefficient_max > 0.0 && self.coefficient_max.is_finite()) {
            return Err(invalid("coefficient_max", "must be finite and > 0"));
        }
        if !(self.rate_max > 0.0 && self.rate_max.is_finite()) {
            return Err(invalid("rate_max", "must be finite and > 0"));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_valid_and_round_trips() {
        let s = PlanSettings::default();
        s.validate().unwrap();
        let text = toml::to_string(&s).unwrap();
        assert_eq!(PlanSettings::from_toml(&text).unwrap(), s);
    }

    #[test]
    fn bad_configs_are_clear_errors() {
        let e = PlanSettings::from_toml("nonsense_key = 3").unwrap_err();
        assert!(e.to_string().contains("nonsense_key"), "{e}");
        let e = PlanSettings::from_toml("[guess]\nperiod = -1.0").unwrap_err();
        assert!(e.to_string().contains("guess.period"), "{e}");
        let e = PlanSettings::from_toml("period_min = 2.0\nperiod_max = 1.0").unwrap_err();
        assert!(e.to_string().contains("period_max"), "{e}");
        let e = PlanSettings::from_toml("period_min = -1.0").unwrap_err();
        assert!(e.to_string().contains("`period_min`"), "{e}");
        let e = PlanSettings::from_toml("tol = 0.0").unwrap_err();
        assert!(e.to_string().contains("`tol`"), "{e}");
        let e = PlanSettings::from_toml("rate_max = -1.0").unwrap_err();
        assert!(e.to_string().contains("`rate_max`"), "{e}");
        let e = PlanSettings::from_toml("q1_minus_min = 0.3\nq1_minus_max = 0.1").unwrap_err();
        assert!(e.to_string().contains("q1_minus_min"), "{e}");
        let e = PlanSettings::from_toml("objective_scale = 0.0").unwrap_err();
        assert!(e.to_string().contains("objective_scale"), "{e}");
        let e = PlanSettings::from_toml("barrier = \"fast\"").unwrap_err();
        assert!(e.to_string().contains("fast"), "{e}");
        let e = PlanSettings::from_toml("basis = \"chebyshev\"").unwrap_err();
        assert!(e.to_string().contains("chebyshev"), "{e}");
    }

    #[test]
    fn checks_cannot_be_made_lax_and_numbers_must_be_finite() {
        // The adversarial config that once printed "feasible (verified)" on
        // a stage violating its own rows.
        let e = PlanSettings::from_toml("verify_tol = inf\ntol = 1e3\nacceptable_tol = 1e3")
            .unwrap_err();
        assert!(
            e.to_string().contains("`tol`") || e.to_string().contains("`verify_tol`"),
            "{e}"
        );
        let e = PlanSettings::from_toml("verify_tol = 1e-2").unwrap_err();
        assert!(e.to_string().contains("`verify_tol`"), "{e}");
        for (text, name) in [
            ("[guess]\nperiod = nan", "guess.period"),
            (
                "[guess]\nq_minus = [0.1, inf, 3.0, 0.0]",
                "guess.q_minus[1]",
            ),
            ("tol = nan", "tol"),
            ("speed = inf", "speed"),
            ("verify_tol = nan", "verify_tol"),
        ] {
            let e = PlanSettings::from_toml(text).unwrap_err();
            assert!(e.to_string().contains(&format!("`{name}`")), "{text}: {e}");
            assert!(e.to_string().contains("finite"), "{text}: {e}");
        }
        let e = PlanSettings::from_toml("[guess]\nperiod = 1e-300\nt_mid = 1e-301").unwrap_err();
        assert!(e.to_string().contains("guess"), "{e}");
        let e = PlanSettings::from_toml("grid = 2000").unwrap_err();
        assert!(e.to_string().contains("`grid`"), "{e}");
        let e = PlanSettings::from_toml("verify_factor = 100000").unwrap_err();
        assert!(e.to_string().contains("`verify_factor`"), "{e}");
        let e = PlanSettings::from_toml("max_iter = 18446744073709551615").unwrap_err();
        assert!(e.to_string().contains("max_iter"), "{e}");
    }

    #[test]
    fn too_few_spline_segments_are_a_clear_error() {
        for m in [0, 2, MIN_SPLINE_SEGMENTS - 1] {
            let text = format!("basis = \"bspline\"\nspline_segments = {m}");
            let e = PlanSettings::from_toml(&text).unwrap_err();
            assert!(
                matches!(
                    e,
                    SettingsError::Invalid {
                        name: "spline_segments",
                        ..
                    }
                ),
                "{e}"
            );
            assert!(e.to_string().contains("spline_segments"), "{e}");
        }
        let s = PlanSettings::from_toml("basis = \"bspline\"\nspline_segments = 14").unwrap();
        assert_eq!((s.basis, s.spline_segments), (BasisKind::Bspline, 14));
    }
}
