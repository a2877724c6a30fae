//! How a user states a nonlinear program.
//!
//! ```text
//! minimise f(x)  subject to  g_L <= g(x) <= g_U,   x_L <= x <= x_U
//! ```
//! Equalities have `g_L == g_U`; infinite bounds are `f64::INFINITY` /
//! `f64::NEG_INFINITY`.
//!
//! Two ways in:
//! * [`Problem`]: write `f` and `g` once, generically over num-dual scalars;
//!   [`AutoDiff`](crate::AutoDiff) turns it into an [`Nlp`](crate::Nlp) with
//!   exact gradient, Jacobian and Hessian of the Lagrangian.
//! * [`Nlp`](crate::Nlp): supply your own derivatives.

use num_dual::DualNum;

/// A failed evaluation (the solver backs off, as IPOPT does on NaN/Inf).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("evaluation failed: {0}")]
pub struct EvalError(pub String);

/// `Ok` when every value is finite, else an error naming `what` and the
/// first non-finite value (how an evaluation reports NaN or Inf).
pub fn finite(values: &[f64], what: &str) -> Result<(), EvalError> {
    match values.iter().find(|x| !x.is_finite()) {
        Some(x) => Err(EvalError(format!("{what} is not finite ({x})"))),
        None => Ok(()),
    }
}

/// An NLP stated once, generic over the scalar type.
pub trait Problem {
    /// Number of variables.
    fn n_vars(&self) -> usize;
    /// Number of constraints `g`.
    fn n_cons(&self) -> usize;
    /// `(x_L, x_U)`.
    fn var_bounds(&self) -> (Vec<f64>, Vec<f64>);
    /// `(g_L, g_U)`.
    fn con_bounds(&self) -> (Vec<f64>, Vec<f64>);
    /// Starting point.
    fn initial_point(&self) -> Vec<f64>;
    /// Objective `f(x)`.
    fn objective<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D]) -> Result<D, EvalError>;
    /// Constraints `g(x)`, written into `g` (length `n_cons`).
    fn constraints<D: DualNum<Primitive = f64> + Copy>(
        &self,
        x: &[D],
        g: &mut [D],
    ) -> Result<(), EvalError>;
    /// Optional sparsity of the constraint Jacobian as `(row, col)` pairs;
    /// `None` means dense.
    fn jacobian_structure(&self) -> Option<Vec<(usize, usize)>> {
        None
    }
    /// Optional sparsity of the objective's Hessian as lower-triangle pairs
    /// `(i, j)`, `i >= j` (an upper pair is read as its mirror); `None`
    /// means dense. Together with [`Problem::jacobian_structure`] it lets
    /// [`AutoDiff`](crate::AutoDiff) colour the derivatives: both patterns
    /// must contain every entry that can be nonzero.
    fn objective_hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        None
    }
    /// Optional: the objective as a sum of this many terms,
    /// `f = Σ_t f_t(x)` (partial separability). `0` (the default) means the
    /// objective is one scalar. With terms, [`AutoDiff`](crate::AutoDiff)
    /// treats them like constraint rows, so a sum of local terms is
    /// differentiated in a few coloured sweeps instead of one per variable;
    /// `objective` must still return the same sum.
    fn n_objective_terms(&self) -> usize {
        0
    }
    /// The objective terms `f_t(x)`, written into `terms` (length
    /// [`Problem::n_objective_terms`]).
    fn objective_terms<D: DualNum<Primitive = f64> + Copy>(
        &self,
        _x: &[D],
        _terms: &mut [D],
    ) -> Result<(), EvalError> {
        Err(EvalError("objective_terms is not implemented".into()))
    }
    /// Sparsity of the objective terms as `(term, variable)` pairs; `None`
    /// means every term may depend on every variable.
    fn objective_terms_structure(&self) -> Option<Vec<(usize, usize)>> {
        None
    }
}
