//! The flat transcription of a vector flat output (issue 21): models of the
//! checked flatness class with any number of coordinates (`models/README.md`,
//! "Flatness class"), planned through their flat output `y = (y1, y_k …)`.
//!
//! The decision variables are the period, the feet-passing time and one spline
//! per component ([`map`]); the model's flat inverse turns them into states and
//! inputs that satisfy the dynamics exactly; the collocation table's rows hold at
//! the points of a grid ([`nlp`]); and each stage is verified, on a finer grid, by
//! collocation's verification ([`mod@plan`]). The result is a
//! [`CollocationPlan`](crate::collocation::CollocationPlan)
//! whose stage vectors hold the flat
//! gait's points, so every command that takes a collocation gait takes it.
//!
//! Two-coordinate flat models (biped2, counterweight_biped) keep the structured
//! flat transcription of [`mod@crate::plan`].

pub mod map;
pub mod nlp;
pub mod plan;

pub use plan::plan;
#[cfg(test)]
mod tests;
