//! An IPOPT-style primal-dual interior-point filter line-search NLP solver
//! (Wächter & Biegler, Math. Prog. 106, 2006).
//!
//! Solves
//! ```text
//! minimise f(x)  subject to  g_L <= g(x) <= g_U,   x_L <= x <= x_U
//! ```
//! Write the problem once, generic over num-dual scalars ([`Problem`]), and
//! wrap it in [`AutoDiff`]; or implement [`Nlp`] with your own derivatives.
//!
//! ```
//! use num_dual::DualNum;
//! use solver::{solve, AutoDiff, EvalError, Options, Problem};
//!
//! /// Hock–Schittkowski 71.
//! struct Hs071;
//! impl Problem for Hs071 {
//!     fn n_vars(&self) -> usize { 4 }
//!     fn n_cons(&self) -> usize { 2 }
//!     fn var_bounds(&self) -> (Vec<f64>, Vec<f64>) { (vec![1.0; 4], vec![5.0; 4]) }
//!     fn con_bounds(&self) -> (Vec<f64>, Vec<f64>) {
//!         (vec![25.0, 40.0], vec![f64::INFINITY, 40.0])
//!     }
//!     fn initial_point(&self) -> Vec<f64> { vec![1.0, 5.0, 5.0, 1.0] }
//!     fn objective<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D]) -> Result<D, EvalError> {
//!         Ok(x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2])
//!     }
//!     fn constraints<D: DualNum<Primitive = f64> + Copy>(
//!         &self, x: &[D], g: &mut [D],
//!     ) -> Result<(), EvalError> {
//!         g[0] = x[0] * x[1] * x[2] * x[3];
//!         g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
//!         Ok(())
//!     }
//! }
//!
//! let nlp = AutoDiff::new(Hs071);
//! let first = solve(&nlp, &Options::default(), None);
//! assert!(first.status.is_success());
//! assert!((first.objective - 17.0140173).abs() < 1e-6);
//! // Chain a related solve from the previous primal-dual point.
//! let warm = first.warm_start();
//! let options = Options { mu_init: 1e-6, ..Options::default() };
//! let second = solve(&nlp, &options, Some(&warm));
//! assert!(second.status.is_success());
//! assert!(second.stats.iterations <= first.stats.iterations);
//! ```
#![warn(missing_docs)]
// Index loops over several parallel vectors read closer to the formulas.
#![allow(clippy::needless_range_loop)]

mod autodiff;
mod colour;
mod core;
mod driver;
mod evaluator;
mod filter;
mod inertia;
mod ipm;
mod kkt;
mod layout;
mod lbfgs;
mod linesearch;
mod linsolve_dense;
mod linsolve_sparse;
mod matrix;
mod mu;
mod multipliers;
mod nlp;
mod options;
pub mod problem;
mod resto_target;
mod restoration;
mod solution;
mod solve;
mod watchdog;
mod zstep;

pub use autodiff::AutoDiff;
pub use matrix::dense_lower;
pub use nlp::Nlp;
pub use options::{
    HessianApprox, LinearSolverChoice, MuStrategy, Options, OptionsError, Regularization,
};
pub use problem::{EvalError, Problem, finite};
pub use solution::{IterLog, Solution, Stats, Status, WarmStart};
pub use solve::solve;
