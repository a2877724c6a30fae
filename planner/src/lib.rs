//! Gait planning by differential flatness (issue 4): the seed report's
//! trajectory family, its staged NLP, and built-in verification.
//!
//! ```text
//! guess (report eqs 28, 29) ──▶ stage 0 feasibility (|ÿ| ≤ 1 − δ only)
//!   ──▶ stage 1 (34,35,40) ──▶ stage 2 +(38) ──▶ stage 3 +(41 as meant)
//!   ──▶ stage 4 all of (34)–(41)     each: solve ▶ dense grid ▶ simulate
//! ```
//! Everything is generic over [`model_dsl::runtime::Model`]; the
//! hand-derived [`ReferenceBiped2`] is an independent oracle for the derived
//! model.
#![warn(missing_docs)]

pub mod bspline;
pub mod collocation;
pub mod config;
mod dopri;
pub mod flatvec;
pub mod gait;
pub mod jet;
pub mod linalg;
pub mod plan;
pub mod problem;
pub mod record;
pub mod reference;
pub mod report;
mod sample_rows;
pub mod samples;
pub mod seed_basis;
pub mod settings;
pub mod simulate;
pub mod stage;
pub mod structured;
pub mod verify;

pub use bspline::{SplineBasis, SplineTrajectory};
pub use config::{PlanConfig, Transcription};
pub use gait::{Basis, Trajectory};
pub use plan::{PlanError, StageResult, plan};
pub use problem::{GaitProblem, Row};
pub use record::{GaitRecord, GaitTrajectory, ModelRef, ModelSource, RowVerdict, TrajectoryData};
pub use reference::ReferenceBiped2;
pub use samples::Sample;
pub use seed_basis::SeedTrajectory;
pub use settings::{
    BasisKind, BasisSettings, ConfigError, ConstraintSettings, Derivatives, Guess, Objective,
    PlanSettings, SettingsError, SolverSettings, StageSettings, VerifySettings,
};
pub use simulate::{SimOptions, SimResult, simulate};
pub use stage::Stage;
pub use verify::{Metrics, Verification, verify};
