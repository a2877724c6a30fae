//! The model files in this folder, compiled by the `codegen` proc-macro.
//!
//! * [`Biped2`] — `biped2.model`, the seed's two-link biped (default `eps = 0.07`).
//! * [`Biped2Dim`] — `biped2_dim.model`, the same biped in SI units with
//!   `eps = I/(2*(I + m*l^2))` as a derived parameter.
//! * [`Compass`] — `compass.model`, the point-mass compass gait (derives dynamics and
//!   impact; not flat).
//! * [`SimplestWalker`] — `simplest_walker.model`, Garcia et al.'s simplest walker on a
//!   slope `gamma` (foot masses `m/M = 1e-6`), no input.
//! * [`CompassSlope`] — `compass_slope.model`, Goswami's compass gait on a slope `gamma`.
//!
//! * [`TorsoBiped`], [`KneedBiped`], [`Acrobot`], [`CounterweightBiped`] — the designs of
//!   issue 13: motors between bodies, five links, no contact (with elbow friction), and a
//!   flat biped of point masses with counterweights.
//! * [`SpringCompass`] — `spring_compass.model`, a compass biped with a spring-loaded hip
//!   (a torsion spring and a hardening potential between the legs) and a hip motor.
//! * [`TorsoCounterweight`] — `torso_counterweight.model`, the three-link design with a
//!   vector flat output (issue 21): its flatness class's `[φ, ÿ1]` compiled.
//!
//! ```
//! use model_dsl::runtime::Model;
//! let m = models::Biped2::default();
//! assert_eq!(m.parameters(), vec![("eps".to_string(), 0.07)]);
//! ```
#![warn(missing_docs)]

codegen::model!("biped2.model");
codegen::model!("compass.model");
codegen::model!("biped2_dim.model");
codegen::model!("simplest_walker.model");
codegen::model!("compass_slope.model");
codegen::model!("torso_biped.model");
codegen::model!("kneed_biped.model");
codegen::model!("acrobot.model");
codegen::model!("counterweight_biped.model");
codegen::model!("spring_compass.model");
codegen::model!("torso_counterweight.model");
