//! Exact derivatives of a [`Problem`] by forward-mode dual numbers.
//!
//! Gradient and Jacobian columns come from one `Dual64` sweep per variable;
//! each lower-triangle Hessian entry of the Lagrangian from one
//! `HyperDual64` sweep (seeds `e_i`, `e_j`). That is `n` and `n(n+1)/2`
//! evaluations: fine for the few dozen variables of a gait problem. With a
//! sparse [`Problem::jacobian_structure`], constraint sweeps are skipped for
//! pairs `(i, j)` that share no Jacobian row (their constraint curvature is
//! zero); the objective is treated as dense.

use num_dual::{Dual64, HyperDual64};

use crate::nlp::Nlp;
use crate::problem::{EvalError, Problem};

/// Wraps a [`Problem`] and implements [`Nlp`] with derivatives from num-dual.
#[derive(Clone, Debug)]
pub struct AutoDiff<P: Problem> {
    problem: P,
    jac: Vec<(usize, usize)>,
    /// For each lower-triangle pair `(i, j)` (row-major), whether some
    /// constraint depends on both `x_i` and `x_j`.
    con_pair: Vec<bool>,
}

impl<P: Problem> AutoDiff<P> {
    /// Wrap `problem`; its Jacobian structure is read once here.
    pub fn new(problem: P) -> Self {
        let (n, m) = (problem.n_vars(), problem.n_cons());
        let jac = problem
            .jacobian_structure()
            .unwrap_or_else(|| (0..m).flat_map(|i| (0..n).map(move |j| (i, j))).collect());
        let mut cols = vec![Vec::new(); m];
        for &(i, j) in &jac {
            if i < m && j < n {
                cols[i].push(j);
            }
        }
        let mut con_pair = vec![false; n * (n + 1) / 2];
        for c in &mut cols {
            c.sort_unstable();
            c.dedup();
            for (a, &i) in c.iter().enumerate() {
                for &j in &c[..=a] {
                    con_pair[i * (i + 1) / 2 + j] = true;
                }
            }
        }
        Self {
            problem,
            jac,
            con_pair,
        }
    }
    /// The wrapped problem.
    pub fn problem(&self) -> &P {
        &self.problem
    }
    /// Give the wrapped problem back.
    pub fn into_inner(self) -> P {
        self.problem
    }
}

fn check(v: f64, what: &str) -> Result<f64, EvalError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(EvalError(format!("{what} is not finite ({v})")))
    }
}

impl<P: Problem> Nlp for AutoDiff<P> {
    fn n_vars(&self) -> usize {
        self.problem.n_vars()
    }
    fn n_cons(&self) -> usize {
        self.problem.n_cons()
    }
    fn var_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        self.problem.var_bounds()
    }
    fn con_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        self.problem.con_bounds()
    }
    fn initial_point(&self) -> Vec<f64> {
        self.problem.initial_point()
    }
    fn eval_f(&self, x: &[f64]) -> Result<f64, EvalError> {
        check(self.problem.objective::<f64>(x)?, "objective")
    }
    fn eval_grad_f(&self, x: &[f64], grad: &mut [f64]) -> Result<(), EvalError> {
        let mut xd: Vec<Dual64> = x.iter().map(|&v| Dual64::new(v, 0.0)).collect();
        for j in 0..x.len() {
            xd[j].eps = 1.0;
            grad[j] = check(self.problem.objective(&xd)?.eps, "objective gradient")?;
            xd[j].eps = 0.0;
        }
        Ok(())
    }
    fn eval_g(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        self.problem.constraints::<f64>(x, g)?;
        for v in g.iter() {
            check(*v, "constraint")?;
        }
        Ok(())
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        self.jac.clone()
    }
    fn eval_jac_g(&self, x: &[f64], values: &mut [f64]) -> Result<(), EvalError> {
        let (n, m) = (x.len(), self.problem.n_cons());
        let mut xd: Vec<Dual64> = x.iter().map(|&v| Dual64::new(v, 0.0)).collect();
        let mut gd = vec![Dual64::new(0.0, 0.0); m];
        let mut dense = vec![0.0; n * m];
        for j in 0..n {
            xd[j].eps = 1.0;
            self.problem.constraints(&xd, &mut gd)?;
            xd[j].eps = 0.0;
            for (i, v) in gd.iter().enumerate() {
                dense[i * n + j] = v.eps;
            }
        }
        for (v, &(i, j)) in values.iter_mut().zip(&self.jac) {
            *v = check(dense[i * n + j], "constraint Jacobian")?;
        }
        Ok(())
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        let n = self.problem.n_vars();
        (0..n).flat_map(|i| (0..=i).map(move |j| (i, j))).collect()
    }
    fn eval_hess_lag(
        &self,
        x: &[f64],
        obj_factor: f64,
        lambda: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        let n = x.len();
        let zero = HyperDual64::new(0.0, 0.0, 0.0, 0.0);
        let mut xd: Vec<HyperDual64> = x
            .iter()
            .map(|&v| HyperDual64::new(v, 0.0, 0.0, 0.0))
            .collect();
        let mut gd = vec![zero; lambda.len()];
        let active = lambda.iter().any(|&l| l != 0.0);
        let mut k = 0;
        for i in 0..n {
            for j in 0..=i {
                xd[i].eps1 = 1.0;
                xd[j].eps2 = 1.0;
                let mut h = 0.0;
                if obj_factor != 0.0 {
                    h += obj_factor * self.problem.objective(&xd)?.eps1eps2;
                }
                if active && self.con_pair[k] {
                    self.problem.constraints(&xd, &mut gd)?;
                    h += gd
                        .iter()
                        .zip(lambda)
                        .map(|(g, l)| l * g.eps1eps2)
                        .sum::<f64>();
                }
                xd[i].eps1 = 0.0;
                xd[j].eps2 = 0.0;
                values[k] = check(h, "Hessian of the Lagrangian")?;
                k += 1;
            }
        }
        Ok(())
    }
}
