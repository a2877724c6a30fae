//! Typed planner settings: nested TOML tables by concern (serde, unknown
//! keys rejected at every level).
//!
//! ```toml
//! [basis]        # which trajectory family
//! [guess]        # the report's initial guess (eqs 28, 29)
//! [constraints]  # bounds and rows of the gait NLP
//! [stages]       # objective, grid and the continuation between stages
//! [solver]       # the interior-point solver
//! [verify]       # the independent verification
//! ```
//!
//! Every key is optional (defaults: [`PlanSettings::default`]); a key of
//! the old flat layout (`max_iter` at the top level) is an error naming
//! its new place (`solver.max_iter`). The full example config is in the
//! planner's README (and parsed by a test).

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

pub mod source;
pub mod units;
pub mod validate;

pub use source::{ConfigError, Location};

pub use solver::{HessianApprox, MuStrategy};
pub use validate::{
    DEFAULT_MAX_TIME, MAX_GRID, MAX_ITER_LIMIT, MAX_SOLVER_TOL, MAX_TIME_LIMIT, MAX_VERIFY_TOL,
    MIN_SPLINE_SEGMENTS,
};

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

/// `[basis]`: the trajectory family.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BasisSettings {
    /// Trajectory basis (`"fourier"`, the default, or `"bspline"`).
    pub kind: BasisKind,
    /// Number of Fourier terms (report: 10, then 14); `kind = "fourier"`.
    pub fourier_terms: usize,
    /// Number of B-spline segments `m` (`m + 5` coefficients); `kind =
    /// "bspline"`. At least [`MIN_SPLINE_SEGMENTS`]: the four conditions at
    /// `s_m` need two whole segments between `s_m` and either end for every
    /// `s_m` the `t_m/T ∈ [0.15, 0.85]` row allows.
    pub spline_segments: usize,
}

impl Default for BasisSettings {
    fn default() -> Self {
        Self {
            kind: BasisKind::Fourier,
            fourier_terms: 14,
            spline_segments: 16,
        }
    }
}

/// `[guess]`: the report's initial guess (its eqs 28, 29; states as `(q1, q̇1, q2, q̇2)`).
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

/// `[constraints]`: bounds and rows of the gait NLP.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ConstraintSettings {
    /// Lower bound on `T` (keeps the step away from zero).
    pub period_min: f64,
    /// (34): `T ≤ period_max`.
    pub period_max: f64,
    /// (35): `q1_minus_min ≤ q1⁻ ≤ q1_minus_max`.
    pub q1_minus_min: f64,
    /// See `q1_minus_min`.
    pub q1_minus_max: f64,
    /// Fix the step length by fixing `q1⁻` in the stages after the first
    /// (step length `L = 2 |sin q1⁻|`); `None` leaves it free.
    pub q1_minus_fixed: Option<f64>,
    /// Fix the average speed `L/T` in the stages after the first; `None` leaves it free.
    pub speed: Option<f64>,
    /// (40): `|ÿ| ≤ (1 − ydd_margin) ÿ_max` (the flat inverse is singular
    /// at the edge of its domain `|ÿ| < ÿ_max`).
    pub ydd_margin: f64,
    /// (40): the flat inverse's domain `|ÿ| < ydd_max` (in the model's
    /// units); `None`: from the model, the largest `|ÿ|` at rest over a
    /// full turn of each coordinate (`ÿ = −(∂V/∂q₁)/D₁₁` depends on one
    /// coordinate; biped2: 1). See [`PlanSettings::for_model`].
    pub ydd_max: Option<f64>,
    /// The unit of every time in `[guess]` and `[constraints]` (the period
    /// bounds and guess, `t_mid`; rates are per this unit), in the model's
    /// seconds; `None`: the flat output's time scale `τ = 1/sqrt(ydd_max)`
    /// (biped2: 1; `biped2_dim`: `sqrt((I + m l²)/(m g l))` = 0.319 s), so
    /// the defaults fit any units. `time_scale = 1` reads them as absolute.
    /// See [`PlanSettings::for_model`].
    pub time_scale: Option<f64>,
    /// (39): `|q_m1| ≤ q1_mid_max`.
    pub q1_mid_max: f64,
    /// Friction coefficient imposed in the final stage (ground and impact); `None`: only reported.
    pub friction: Option<f64>,
    /// Margin of `2 q̇1 + q̇2 ≥ margin` at `t_m` (h'' > 0 as the feet pass).
    pub pass_margin: f64,
    /// Box on the (scaled) Fourier coefficients, `|c_k| ≤ coefficient_max`
    /// (keeps the solver out of wild excursions; a unit coefficient moves
    /// `y⁽⁴⁾` by O(1/T⁴)). With `basis.kind = "bspline"` the same box on the
    /// (unscaled) B-spline coefficients, in the units of `y` (inactive in
    /// practice: the control polygon stays near the curve, `|y| < 1`).
    pub coefficient_max: f64,
    /// Box on the velocity variables `|q̇⁻|, |q̇_m| ≤ rate_max`.
    pub rate_max: f64,
}

impl Default for ConstraintSettings {
    fn default() -> Self {
        Self {
            period_min: 0.5,
            period_max: 3.0,
            q1_minus_min: -PI / 4.0,
            q1_minus_max: 0.0,
            q1_minus_fixed: Some(-0.1),
            speed: None,
            ydd_margin: 0.02,
            ydd_max: None,
            time_scale: None,
            q1_mid_max: 0.08,
            friction: None,
            pass_margin: 0.02,
            coefficient_max: 10.0,
            rate_max: 10.0,
        }
    }
}

/// `[stages]`: the objective, the optimiser's grid and how one stage leads
/// to the next.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StageSettings {
    /// Objective of stages 1 and later.
    pub objective: Objective,
    /// Constant factor on the objective of stages 1 and later (the solver's
    /// view only; reported objectives are unscaled).
    pub objective_scale: f64,
    /// The unit the solver measures the objective in (it sees
    /// `objective_scale × objective / energy_unit`); `None`: `(D₁₁ ÿ_max)² τ`,
    /// the largest gravity torque on the flat output squared times the time
    /// scale (biped2: 1), so an energy in any units starts near 1. See
    /// [`PlanSettings::for_model`].
    pub energy_unit: Option<f64>,
    /// Grid intervals of the optimiser (even; points = intervals + 1).
    pub grid: usize,
    /// Grid refinement: a stage that converges but fails verification
    /// (between the grid points or in re-simulation: every row holds at
    /// them) is solved again on a grid twice as fine while it stays ≤
    /// `max_grid` (below `2 × grid`: no refinement).
    pub max_grid: usize,
    /// Warm-started solves with the swing constraint relaxed (from the
    /// previous stage's violation down to zero) before stage 3 proper
    /// (`0`, the default: none; measured slower on the default gait).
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
}

impl Default for StageSettings {
    fn default() -> Self {
        Self {
            objective: Objective::Energy,
            objective_scale: 1.0,
            energy_unit: None,
            grid: 40,
            max_grid: 160,
            swing_homotopy: 0,
            contact_homotopy: 0,
            pin_mid_always: false,
            swing_reversal_free: true,
        }
    }
}

/// `[solver]`: the interior-point solver of every stage.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverSettings {
    /// Hessian of the Lagrangian: `"exact"` or `"lbfgs"` (the solver's
    /// [`HessianApprox`]; `{ lbfgs = { memory = N } }` sets the memory).
    pub hessian: HessianApprox,
    /// How the first derivatives are computed (same values up to rounding).
    pub derivatives: Derivatives,
    /// Iteration limit per stage.
    pub max_iter: usize,
    /// Wall-clock limit of each solve in seconds (a stage, its polish and
    /// each homotopy solve; the solver's `max_wall_time`): finite, `> 0`, at
    /// most [`MAX_TIME_LIMIT`]. A solve that reaches it ends with the
    /// status `MaxTime`; the run goes on to the next stage and exits 3 (not
    /// verified) unless the final stage is verified.
    pub max_time: f64,
    /// Tolerance (scaled KKT error for `Solved`).
    pub tol: f64,
    /// Tolerance for `SolvedToAcceptableLevel` (≥ `tol`).
    pub acceptable_tol: f64,
    /// Barrier-parameter rule in stages 0–3 (`"monotone"` or `"adaptive"`).
    pub barrier: MuStrategy,
    /// Barrier-parameter rule in the final stage.
    pub barrier_final: MuStrategy,
    /// Iteration limit of the exact-Hessian polish of a stage that stopped
    /// at its iteration limit (`0`: no polish).
    pub polish_iter: usize,
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            hessian: HessianApprox::LBFGS,
            derivatives: Derivatives::Structured,
            max_iter: 500,
            max_time: DEFAULT_MAX_TIME,
            tol: 1e-5,
            acceptable_tol: 1e-4,
            barrier: MuStrategy::Adaptive,
            barrier_final: MuStrategy::Monotone,
            polish_iter: 300,
        }
    }
}

/// `[verify]`: the verification of every stage.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VerifySettings {
    /// Tolerance on inequality constraints (absolute; at most [`MAX_VERIFY_TOL`]).
    pub tol: f64,
    /// Verification grid = `factor × stages.grid` intervals (10 … 100).
    pub factor: usize,
}

impl Default for VerifySettings {
    fn default() -> Self {
        Self {
            tol: 1e-6,
            factor: 20,
        }
    }
}

/// `seconds` (a validated `max_time`) as the solver's `max_wall_time`; a
/// value that is no duration (never after `validate()`) gives the default.
pub fn wall_time(seconds: f64) -> std::time::Duration {
    std::time::Duration::try_from_secs_f64(seconds)
        .unwrap_or(std::time::Duration::from_secs_f64(DEFAULT_MAX_TIME))
}

/// All settings of a plan, one table per concern.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlanSettings {
    /// `[basis]`.
    pub basis: BasisSettings,
    /// `[guess]`.
    pub guess: Guess,
    /// `[constraints]`.
    pub constraints: ConstraintSettings,
    /// `[stages]`.
    pub stages: StageSettings,
    /// `[solver]`.
    pub solver: SolverSettings,
    /// `[verify]`.
    pub verify: VerifySettings,
}

/// A setting that cannot work, with the reason.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SettingsError {
    /// The TOML text does not parse or has an unknown key.
    #[error("bad config: {0}")]
    Parse(String),
    /// A value out of its meaningful range.
    #[error("bad setting `{name}`: {reason}")]
    Invalid {
        /// The setting's full dotted path (`solver.tol`).
        name: &'static str,
        /// Why.
        reason: String,
    },
    /// Two settings that contradict each other (`period_min ≤ period_max`):
    /// shown as the error of the pair's `name`, which
    /// [`source::locate`] swaps for `other` when the config sets
    /// `other` and not `name` (so the error points at a line the user wrote).
    #[error("bad setting `{}`: {}", .0.name, .0.reason)]
    Conflict(Box<Conflict>),
    /// A key of the old flat layout.
    #[error(
        "bad config: `{old}` is now `{new}` (settings are nested tables by concern: write `{}` \
         under `[{}]`)",
        leaf(new),
        table(new)
    )]
    Moved {
        /// The key's dotted path as written (`grid`, `collocation.tol`).
        old: String,
        /// Its full dotted path now.
        new: &'static str,
    },
}

/// The two settings of a [`SettingsError::Conflict`].
#[derive(Clone, Debug, PartialEq)]
pub struct Conflict {
    /// The setting blamed (full dotted path).
    pub name: &'static str,
    /// The other setting of the pair.
    pub other: &'static str,
    /// Why.
    pub reason: String,
}

/// The last segment of a dotted path.
fn leaf(path: &str) -> &str {
    path.rsplit_once('.').map_or(path, |(_, l)| l)
}

/// A dotted path without its last segment.
fn table(path: &str) -> &str {
    path.rsplit_once('.').map_or("", |(t, _)| t)
}

/// Where each key of the old flat layout went: (old top-level key, full dotted path).
pub const MOVED: [(&str, &str); 33] = [
    ("basis", "basis.kind"),
    ("fourier_terms", "basis.fourier_terms"),
    ("spline_segments", "basis.spline_segments"),
    ("period_min", "constraints.period_min"),
    ("period_max", "constraints.period_max"),
    ("q1_minus_min", "constraints.q1_minus_min"),
    ("q1_minus_max", "constraints.q1_minus_max"),
    ("q1_minus_fixed", "constraints.q1_minus_fixed"),
    ("speed", "constraints.speed"),
    ("ydd_margin", "constraints.ydd_margin"),
    ("q1_mid_max", "constraints.q1_mid_max"),
    ("friction", "constraints.friction"),
    ("pass_margin", "constraints.pass_margin"),
    ("coefficient_max", "constraints.coefficient_max"),
    ("rate_max", "constraints.rate_max"),
    ("objective", "stages.objective"),
    ("objective_scale", "stages.objective_scale"),
    ("grid", "stages.grid"),
    ("swing_homotopy", "stages.swing_homotopy"),
    ("contact_homotopy", "stages.contact_homotopy"),
    ("pin_mid_always", "stages.pin_mid_always"),
    ("swing_reversal_free", "stages.swing_reversal_free"),
    ("hessian", "solver.hessian"),
    ("derivatives", "solver.derivatives"),
    ("max_iter", "solver.max_iter"),
    ("max_time", "solver.max_time"),
    ("tol", "solver.tol"),
    ("acceptable_tol", "solver.acceptable_tol"),
    ("barrier", "solver.barrier"),
    ("barrier_final", "solver.barrier_final"),
    ("polish_iter", "solver.polish_iter"),
    ("verify_tol", "verify.tol"),
    ("verify_factor", "verify.factor"),
];

/// The error for a top-level key of the old flat layout, if it is one
/// (`is_table`: its value is a table).
fn moved(key: &str, is_table: bool) -> Option<SettingsError> {
    // `basis` is a table now and was a string before.
    if key == "basis" && is_table {
        return None;
    }
    let (_, new) = MOVED.iter().find(|(old, _)| *old == key)?;
    Some(SettingsError::Moved {
        old: key.to_string(),
        new,
    })
}

impl PlanSettings {
    /// Parse TOML (every key optional, unknown keys rejected) and validate;
    /// an error points at its line and column ([`ConfigError`]).
    pub fn from_toml(text: &str) -> Result<Self, ConfigError> {
        let doc = source::parse(text)?;
        Self::from_document(doc, text)
    }

    /// [`PlanSettings::from_toml`] from the spanned document of `text`
    /// (holding the flat tables only). `eps` (a model parameter, no longer
    /// a plan setting) and the keys of the old flat layout are clear errors.
    pub(crate) fn from_document(
        doc: Spanned<DeTable<'_>>,
        text: &str,
    ) -> Result<Self, ConfigError> {
        let root = doc.get_ref().clone();
        if let Some(span) = source::key_span(&root, "eps") {
            let e = SettingsError::Invalid {
                name: "eps",
                reason: "eps is a model parameter, not a plan setting: use `--set eps=VALUE` \
                         or a `[model]` table (`eps = VALUE` under `[model]`)"
                    .into(),
            };
            return Err(ConfigError::at(e, text, Some(span)));
        }
        for (k, v) in &root {
            if let Some(e) = moved(k.get_ref(), v.get_ref().is_table()) {
                return Err(ConfigError::at(e, text, Some(k.span())));
            }
        }
        let span = doc.span();
        let value = Spanned::new(span, DeValue::Table(doc.into_inner()));
        let s: Self = source::deserialize(value, text, "")?;
        s.validate().map_err(|e| source::locate(e, text, &root))?;
        Ok(s)
    }
}

#[cfg(test)]
mod tests;
