//! Settings of the collocation transcription (`[collocation]` in a plan
//! config), nested by concern like the flat transcription's
//! ([`crate::settings`]), with the same key names where the meaning is the
//! same:
//!
//! ```toml
//! [collocation]              # scheme, intervals, objective
//! [collocation.guess]        # the start (period)
//! [collocation.constraints]  # step length, period bounds, rows and boxes
//! [collocation.solver]       # the interior-point solver of every stage
//! [collocation.verify]       # the dense check and the re-simulation
//! ```
//!
//! Every key is optional, unknown keys are errors at every level, and a key
//! of the old flat `[collocation]` table (`tol`) is an error naming its new
//! place (`collocation.solver.tol`, see [`COLLOCATION_MOVED`]). To add a
//! setting, add a field to the table it belongs to (or a new table: a field
//! of [`CollocationSettings`] whose type has `Default` and
//! `#[serde(deny_unknown_fields, default)]`), its default, a check in
//! `validate.rs` and a line in the planner README's example config (a test
//! fails until it is there).

use super::layout::Scheme;
use serde::{Deserialize, Serialize};
use solver::{HessianApprox, LinearSolverChoice};

mod validate;

pub use validate::MAX_SIM_TOL;

/// What the collocation NLP minimises.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CollocationObjective {
    /// `∫₀ᵀ |u|² dt` (Simpson on Hermite–Simpson intervals, trapezoid rule otherwise).
    Energy,
    /// `∫₀ᵀ |u|² dt / L`, `L` the step length (per distance walked).
    CostOfTransport,
}

/// All settings of a collocation plan, one table per concern. Times are in
/// the model's time unit; `None` for a period bound takes it from the
/// model's time scale `τ` (see `collocation::guess`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CollocationSettings {
    /// Hermite–Simpson (default) or trapezoid.
    pub scheme: Scheme,
    /// Intervals `N` (even; half before the feet pass, half after).
    pub intervals: usize,
    /// Mesh refinement: a converged stage whose rows hold at the points but
    /// not between them (dense rows, the dynamics residual, re-simulation)
    /// is solved again on a grid `2^d` times as fine (`d ≥ 1` the doublings
    /// the failing errors' orders predict), while the intervals stay
    /// ≤ `max_intervals` (below `2 × intervals`: no refinement).
    pub max_intervals: usize,
    /// Objective.
    pub objective: CollocationObjective,
    /// Input-rate regularisation: `input_rate × ∫₀ᵀ |u̇|² dt` (a weight in
    /// the time unit squared, `≥ 0`; `0`: none) is added to the objective,
    /// `u̇` the derivative of each interval's input polynomial. It smooths
    /// the input where a constraint becomes active (a corner in the
    /// unregularised optimum, which the interpolants miss by `O(h)`).
    pub input_rate: f64,
    /// `[collocation.guess]`.
    pub guess: CollocationGuess,
    /// `[collocation.constraints]`.
    pub constraints: CollocationConstraints,
    /// `[collocation.solver]`.
    pub solver: CollocationSolver,
    /// `[collocation.verify]`.
    pub verify: CollocationVerify,
}

impl Default for CollocationSettings {
    fn default() -> Self {
        Self {
            scheme: Scheme::HermiteSimpson,
            intervals: 20,
            max_intervals: 160,
            objective: CollocationObjective::Energy,
            input_rate: 0.0,
            guess: CollocationGuess::default(),
            constraints: CollocationConstraints::default(),
            solver: CollocationSolver::default(),
            verify: CollocationVerify::default(),
        }
    }
}

/// `[collocation.guess]`: the straight-line start.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CollocationGuess {
    /// Initial guess of the period `T` (`None`: `2.5 τ`; clamped to the
    /// period bounds).
    pub period: Option<f64>,
}

/// `[collocation.constraints]`: the step, the period bounds, the optional
/// rows and the boxes on the variables.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CollocationConstraints {
    /// Step length `L` (the contact point's distance ahead of the stance
    /// foot at impact), fixed unless `free_step`; `None`: `0.15 ×` the
    /// contact point's reach (resolved by `collocation::plan`).
    pub step_length: Option<f64>,
    /// Leave the step length free (`L ≥ min_step`; `step_length` is then only the guess).
    pub free_step: bool,
    /// Lower bound on the step length when it is free.
    pub min_step: f64,
    /// (34) lower bound on `T` (`None`: `0.2 τ`).
    pub period_min: Option<f64>,
    /// (34) upper bound on `T` (`None`: `4 τ`).
    pub period_max: Option<f64>,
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
    /// The report's (41) as meant: the swing leg's absolute angle
    /// `φ = q₀ + q₁ − π` swings back, reverses once at a free time `t_r`
    /// (a node of its own, a third time variable), then forward:
    /// `φ̇ ≤ 0` on `[0, t_r]`, `φ̇ ≥ 0` on `[t_r, T]`. Two-coordinate models only.
    pub swing_reversal: bool,
    /// (40) for a flat model: `|ÿ| ≤ (1 − ydd_margin) ÿ_max` (`ÿ` from the
    /// state, `ÿ_max` the flat inverse's domain in the model's units, 1 for
    /// biped2); `None`: not imposed.
    pub ydd_margin: Option<f64>,
    /// Box on every velocity variable.
    pub rate_max: f64,
    /// Box on every input (`None`: unbounded).
    pub input_max: Option<f64>,
}

impl Default for CollocationConstraints {
    fn default() -> Self {
        Self {
            step_length: None,
            free_step: false,
            min_step: 0.05,
            period_min: None,
            period_max: None,
            friction: None,
            pass_margin: 0.02,
            stance_rate: false,
            no_scuffing: true,
            swing_forward: false,
            swing_reversal: false,
            ydd_margin: None,
            rate_max: 20.0,
            input_max: None,
        }
    }
}

/// `[collocation.solver]`: the interior-point solver of every stage.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CollocationSolver {
    /// Tolerance (scaled KKT error for `Solved`; at most
    /// [`crate::settings::MAX_SOLVER_TOL`]).
    pub tol: f64,
    /// Tolerance for `SolvedToAcceptableLevel` (`tol ≤ acceptable_tol ≤ MAX_SOLVER_TOL`).
    pub acceptable_tol: f64,
    /// Iteration limit per stage (at most [`crate::settings::MAX_ITER_LIMIT`]).
    pub max_iter: usize,
    /// Wall-clock limit of each stage's solve in seconds (the solver's
    /// `max_wall_time`): finite, `> 0`, at most
    /// [`crate::settings::MAX_TIME_LIMIT`]; default
    /// [`crate::settings::DEFAULT_MAX_TIME`]. A stage that reaches it ends
    /// with the status `MaxTime`.
    pub max_time: f64,
    /// Hessian of the Lagrangian, `"exact"` or `"lbfgs"` (exact is cheap
    /// here: block-local sweeps).
    pub hessian: HessianApprox,
    /// Print the solver's iteration log on stdout.
    pub print: bool,
    /// KKT back-end: `"sparse"` (the default: faster on every shipped model's
    /// plan, 2026-12-22: kneed 0.74×, torso 0.43×, compass 0.78× of `"auto"`,
    /// which picks dense below 5 % fill), `"auto"` or `"dense"` (the solver's
    /// [`LinearSolverChoice`]).
    pub kkt: LinearSolverChoice,
}

impl Default for CollocationSolver {
    fn default() -> Self {
        Self {
            tol: 1e-6,
            acceptable_tol: 1e-4,
            max_iter: 300,
            max_time: crate::settings::DEFAULT_MAX_TIME,
            hessian: HessianApprox::Exact,
            print: false,
            kkt: LinearSolverChoice::Sparse,
        }
    }
}

/// `[collocation.verify]`: the independent check of every stage.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CollocationVerify {
    /// Tolerance of the path and point rows (absolute; at most
    /// [`crate::settings::MAX_VERIFY_TOL`]) and of the `dynamics_residual`
    /// row (the residual of the equations of motion on every dense sample of
    /// the written trajectory, divided by the model's weight × leg length).
    /// An active path row is violated between the points by the
    /// interpolant's error, smaller on refined grids.
    pub tol: f64,
    /// Dense verification points per interval, between the nodes (10 … 100).
    pub factor: usize,
    /// Re-simulation of every interval from its planned start: max deviation
    /// of the scaled state `(q, τ q̇)` from the written trajectory, and the
    /// periodicity error (at most [`MAX_SIM_TOL`]). The default `1e-5` is
    /// `tol`: the re-simulated and the written trajectory agree as closely
    /// as the written one satisfies the dynamics.
    pub sim_tol: f64,
}

impl Default for CollocationVerify {
    fn default() -> Self {
        Self {
            tol: 1e-5,
            factor: 20,
            sim_tol: 1e-5,
        }
    }
}

/// Where each key of the old flat `[collocation]` table went: (old key,
/// full dotted path now).
pub const COLLOCATION_MOVED: [(&str, &str); 23] = [
    ("period", "collocation.guess.period"),
    ("step_length", "collocation.constraints.step_length"),
    ("free_step", "collocation.constraints.free_step"),
    ("min_step", "collocation.constraints.min_step"),
    ("period_min", "collocation.constraints.period_min"),
    ("period_max", "collocation.constraints.period_max"),
    ("friction", "collocation.constraints.friction"),
    ("pass_margin", "collocation.constraints.pass_margin"),
    ("stance_rate", "collocation.constraints.stance_rate"),
    ("no_scuffing", "collocation.constraints.no_scuffing"),
    ("swing_forward", "collocation.constraints.swing_forward"),
    ("ydd_margin", "collocation.constraints.ydd_margin"),
    ("rate_max", "collocation.constraints.rate_max"),
    ("input_max", "collocation.constraints.input_max"),
    ("tol", "collocation.solver.tol"),
    ("acceptable_tol", "collocation.solver.acceptable_tol"),
    ("max_iter", "collocation.solver.max_iter"),
    ("hessian", "collocation.solver.hessian"),
    ("print", "collocation.solver.print"),
    ("kkt", "collocation.solver.kkt"),
    ("verify_tol", "collocation.verify.tol"),
    ("dense_factor", "collocation.verify.factor"),
    ("sim_tol", "collocation.verify.sim_tol"),
];

#[cfg(test)]
mod tests;
