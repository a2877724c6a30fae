//! An IPOPT-style interior-point filter line-search NLP solver
//! (Wächter & Biegler, Math. Prog. 106, 2006).
#![warn(missing_docs)]

pub mod problem;
pub use problem::{EvalError, Problem};
