//! flatwalk's modelling half: the model language, the symbolic engine, the
//! derivations (Euler–Lagrange, impact map, contact quantities, flat inverse)
//! and the runtime [`runtime::Model`] trait.
#![warn(missing_docs)]

pub mod derive;
pub mod expr;
mod interp;
pub mod model;
pub mod numeric;
pub mod runtime;
pub mod rustgen;

pub use derive::Derivation;
pub use interp::Interpreted;
pub use model::Diagnostic;
/// Re-exported for generated code (`use ::model_dsl::num_dual::DualNum`).
pub use num_dual;

/// Source of `models/biped2.model`, the seed's biped and the default model.
pub const BIPED2_SOURCE: &str = include_str!("../../models/biped2.model");
/// Source of `models/compass.model`, the point-mass compass gait (not flat).
pub const COMPASS_SOURCE: &str = include_str!("../../models/compass.model");
