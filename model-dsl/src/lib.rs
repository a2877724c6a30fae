//! flatwalk's modelling half: the model language, the symbolic engine, the
//! derivations (Euler–Lagrange, impact map, contact quantities, flat inverse)
//! and the runtime [`runtime::Model`] trait.
#![warn(missing_docs)]

pub mod runtime;
