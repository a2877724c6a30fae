//! Limit cycles of walking models (issue 10).
//!
//! ```text
//! post-impact x⁺ ──continuous phase (RK4, fixed step, controller u)──▶ swing foot
//!   reaches the ground ahead of the stance foot (event located exactly)
//!   ──impact map + relabel (Model::impact)──▶ next post-impact state P(x⁺)
//! ```
//! * [`hybrid`]: the continuous phase and the multi-step hybrid simulation.
//! * [`mod@stride`]: the stride map `P` and its exact Jacobian (num-dual through the very
//!   same fixed-step integrator; the event time by the implicit-function correction).
//! * [`shooting`]: Newton's method on `P(x) − x`, with an honest status.
//! * [`floquet`]: the multipliers, eigenvalues of `P`'s Jacobian restricted to the
//!   post-impact surface.
//! * [`control`]: the controllers (none, open-loop planned input, flat tracking, joint
//!   tracking, virtual constraints).
//! * [`virtual_constraints`]: the planned gait as virtual constraints of a phase, and its
//!   `δ_zero²`.
//! * [`gait`]: a planned gait read from a planner stage (`stageK.json`).
//! * [`search`]: a passive cycle with no guess (a grid of post-impact starts built
//!   from the model, walked passively, Newton from the best; continuation in the slope).
//! * [`planned`]: a planned gait's multipliers open loop and under flat tracking, as a
//!   plan or a sweep reports them.
//!
//! Everything returns typed `Serialize` results; nothing here writes files.
#![warn(missing_docs)]

pub mod control;
pub mod floquet;
pub mod gait;
pub mod hybrid;
pub mod planned;
pub mod search;
pub mod shooting;
pub mod stride;
pub mod virtual_constraints;

pub use control::{ControlError, Controller, ControllerKind, Controllers, Gains, JointGains};
pub use floquet::multipliers;
pub use gait::PlannedGait;
pub use hybrid::{HybridError, HybridOptions, Simulation, simulate};
pub use planned::{Complex, StageFloquet, StageStability, Summary};
pub use search::{FoundBy, GridSummary, Search, SearchOptions, search_limit_cycle};
pub use shooting::{LimitCycle, ShootingOptions, Status, find_limit_cycle};
pub use stride::{Stride, StrideJacobian, stride, stride_jacobian};
pub use virtual_constraints::{PhaseError, VirtualConstraints, delta_zero_squared};
