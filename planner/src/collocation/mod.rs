//! Direct collocation of the periodic hybrid step, for any
//! [`Model`](model_dsl::runtime::Model) (any number of coordinates and inputs,
//! flat or not): states and inputs at the nodes (and, with Hermite–Simpson,
//! the midpoints), defect constraints on the derived dynamics, the impact
//! map with relabelling as the periodic boundary condition, the
//! pre-impact state on the switching surface with the contact ahead of the
//! stance foot, `T` bounded, objective `∫|u|² dt` (or per distance).
//!
//! ```text
//! layout ── x = [T, t_m, (q, q̇, u) per point]
//! table  ── one RowSpec per constraint ──▶ nlp (rows) and verify (checks)
//! plan   ── stage c0 (periodic step) ──▶ stage c1 (all rows), each verified
//! ```
//! Verification: the dense grid between the points on the interpolant,
//! re-simulation of the nonlinear dynamics with the interpolated inputs,
//! periodicity through the derived impact map.

pub mod dynamics;
pub mod guess;
pub mod interp;
pub mod layout;
pub mod nlp;
pub mod plan;
pub mod report;
pub mod settings;
pub mod shooting;
pub mod sim;
pub mod table;
pub mod verify;

pub use layout::{Layout, Scheme};
pub use nlp::CollocationNlp;
pub use plan::{
    CollocationError, CollocationPlan, CollocationStageResult, plan, plan_from, refine,
};
pub use settings::{
    COLLOCATION_MOVED, CollocationConstraints, CollocationGuess, CollocationObjective,
    CollocationSettings, CollocationSolver, CollocationVerify,
};
pub use table::{RowSpec, STAGES, table};
pub use verify::{CollocationVerification, DenseSample, RowCheck};
