//! The baseline: any [`solver::Nlp`] handed to ripopt 0.8.2 through its
//! `NlpProblem` trait, with the same exact derivatives (the values, the
//! triplet patterns and the lower-triangle Hessian of the Lagrangian pass
//! through unchanged).

use ripopt::{NlpProblem, SolveResult, SolveStatus, SolverOptions};
use solver::Nlp;

/// A borrowed problem seen by ripopt.
pub struct Ripopt<'a>(pub &'a dyn Nlp);

/// Copy `v` into `out` when the lengths agree (ripopt sizes the buffers
/// from `num_variables` / `num_constraints`).
fn fill(out: &mut [f64], v: &[f64]) {
    let k = out.len().min(v.len());
    out[..k].copy_from_slice(&v[..k]);
}

impl NlpProblem for Ripopt<'_> {
    fn num_variables(&self) -> usize {
        self.0.n_vars()
    }
    fn num_constraints(&self) -> usize {
        self.0.n_cons()
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64]) {
        let (l, u) = self.0.var_bounds();
        fill(x_l, &l);
        fill(x_u, &u);
    }
    fn constraint_bounds(&self, g_l: &mut [f64], g_u: &mut [f64]) {
        let (l, u) = self.0.con_bounds();
        fill(g_l, &l);
        fill(g_u, &u);
    }
    fn initial_point(&self, x0: &mut [f64]) {
        fill(x0, &self.0.initial_point());
    }
    fn objective(&self, x: &[f64], _new_x: bool, obj: &mut f64) -> bool {
        match self.0.eval_f(x) {
            Ok(f) if f.is_finite() => {
                *obj = f;
                true
            }
            _ => false,
        }
    }
    fn gradient(&self, x: &[f64], _new_x: bool, grad: &mut [f64]) -> bool {
        self.0.eval_grad_f(x, grad).is_ok() && grad.iter().all(|v| v.is_finite())
    }
    fn constraints(&self, x: &[f64], _new_x: bool, g: &mut [f64]) -> bool {
        self.0.eval_g(x, g).is_ok() && g.iter().all(|v| v.is_finite())
    }
    fn jacobian_structure(&self) -> (Vec<usize>, Vec<usize>) {
        self.0.jacobian_structure().into_iter().unzip()
    }
    fn jacobian_values(&self, x: &[f64], _new_x: bool, vals: &mut [f64]) -> bool {
        self.0.eval_jac_g(x, vals).is_ok() && vals.iter().all(|v| v.is_finite())
    }
    fn hessian_structure(&self) -> (Vec<usize>, Vec<usize>) {
        self.0.hessian_structure().into_iter().unzip()
    }
    fn hessian_values(
        &self,
        x: &[f64],
        _new_x: bool,
        obj_factor: f64,
        lambda: &[f64],
        vals: &mut [f64],
    ) -> bool {
        self.0.eval_hess_lag(x, obj_factor, lambda, vals).is_ok()
            && vals.iter().all(|v| v.is_finite())
    }
}

/// ripopt's defaults (IPOPT's: tol 1e-8, 3000 iterations, ...), silent.
pub fn options() -> SolverOptions {
    SolverOptions {
        print_level: 0,
        ..SolverOptions::default()
    }
}

/// Solve `nlp` with ripopt.
pub fn solve(nlp: &dyn Nlp, opt: &SolverOptions) -> SolveResult {
    ripopt::solve(&Ripopt(nlp), opt)
}

/// ripopt's success statuses (`Optimal`, `Acceptable`).
pub fn is_success(s: SolveStatus) -> bool {
    matches!(s, SolveStatus::Optimal | SolveStatus::Acceptable)
}
