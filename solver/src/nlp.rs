//! The solver's view of a problem: values and user-supplied derivatives.

use crate::problem::EvalError;

/// A nonlinear program with derivatives, in `f64`.
///
/// ```text
/// minimise f(x)  subject to  g_L <= g(x) <= g_U,   x_L <= x <= x_U
/// ```
/// Derivatives are given in coordinate (triplet) form so that a sparse
/// linear-algebra path can use the same trait; the dense path sums
/// duplicate entries.
pub trait Nlp {
    /// Number of variables `n`.
    fn n_vars(&self) -> usize;
    /// Number of constraints `m`.
    fn n_cons(&self) -> usize;
    /// `(x_L, x_U)`, each of length `n`; infinite entries mean "no bound".
    fn var_bounds(&self) -> (Vec<f64>, Vec<f64>);
    /// `(g_L, g_U)`, each of length `m`; `g_L == g_U` is an equality.
    fn con_bounds(&self) -> (Vec<f64>, Vec<f64>);
    /// Starting point (length `n`).
    fn initial_point(&self) -> Vec<f64>;
    /// Objective value.
    fn eval_f(&self, x: &[f64]) -> Result<f64, EvalError>;
    /// Objective gradient, written into `grad` (length `n`).
    fn eval_grad_f(&self, x: &[f64], grad: &mut [f64]) -> Result<(), EvalError>;
    /// Constraint values, written into `g` (length `m`).
    fn eval_g(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError>;
    /// Nonzero pattern of the constraint Jacobian, `(row, col)` pairs.
    fn jacobian_structure(&self) -> Vec<(usize, usize)>;
    /// Jacobian values in the order of [`Nlp::jacobian_structure`].
    fn eval_jac_g(&self, x: &[f64], values: &mut [f64]) -> Result<(), EvalError>;
    /// Nonzero pattern of the lower triangle (`row >= col`) of the Hessian of
    /// the Lagrangian.
    fn hessian_structure(&self) -> Vec<(usize, usize)>;
    /// Values of `obj_factor * ∇²f(x) + Σ_i lambda_i ∇²g_i(x)` in the order of
    /// [`Nlp::hessian_structure`].
    fn eval_hess_lag(
        &self,
        x: &[f64],
        obj_factor: f64,
        lambda: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError>;
}

/// Lets a borrowed `?Sized` problem be used as `&dyn Nlp`.
pub(crate) struct NlpRef<'a, N: ?Sized>(pub(crate) &'a N);

impl<N: Nlp + ?Sized> Nlp for NlpRef<'_, N> {
    fn n_vars(&self) -> usize {
        self.0.n_vars()
    }
    fn n_cons(&self) -> usize {
        self.0.n_cons()
    }
    fn var_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        self.0.var_bounds()
    }
    fn con_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        self.0.con_bounds()
    }
    fn initial_point(&self) -> Vec<f64> {
        self.0.initial_point()
    }
    fn eval_f(&self, x: &[f64]) -> Result<f64, EvalError> {
        self.0.eval_f(x)
    }
    fn eval_grad_f(&self, x: &[f64], grad: &mut [f64]) -> Result<(), EvalError> {
        self.0.eval_grad_f(x, grad)
    }
    fn eval_g(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        self.0.eval_g(x, g)
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        self.0.jacobian_structure()
    }
    fn eval_jac_g(&self, x: &[f64], values: &mut [f64]) -> Result<(), EvalError> {
        self.0.eval_jac_g(x, values)
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        self.0.hessian_structure()
    }
    fn eval_hess_lag(
        &self,
        x: &[f64],
        obj_factor: f64,
        lambda: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        self.0.eval_hess_lag(x, obj_factor, lambda, values)
    }
}
