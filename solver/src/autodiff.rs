//! Exact derivatives of a [`Problem`] by forward-mode dual numbers.
//!
//! Gradient and Jacobian columns come from one `Dual64` sweep per variable;
//! each lower-triangle Hessian entry of the Lagrangian from one
//! `HyperDual64` sweep (seeds `e_i`, `e_j`). That is `n` and `n(n+1)/2`
//! evaluations: fine for the few dozen variables of a gait problem. With a
//! sparse [`Problem::jacobian_structure`], constraint sweeps are skipped for
//! pairs `(i, j)` that share no Jacobian row (their constraint curvature is
//! zero); the objective is treated as dense.
//!
//! Sweeps are independent, so large problems (sweeps × rows above
//! [`PARALLEL_MIN_WORK`]) spread them over threads
//! ([`AutoDiff::with_threads`]; default: the machine's cores). Results do not
//! depend on the thread count: each entry comes from the same sweep either way.

use num_dual::{Dual64, HyperDual64};

use std::ops::Range;

use crate::nlp::Nlp;
use crate::problem::{EvalError, Problem};

/// Below this many row evaluations (sweeps × (rows + 1)) the sweeps run on
/// the calling thread: spawning costs more than it saves.
pub const PARALLEL_MIN_WORK: usize = 4096;

/// Wraps a [`Problem`] and implements [`Nlp`] with derivatives from num-dual.
#[derive(Clone, Debug)]
pub struct AutoDiff<P: Problem> {
    problem: P,
    jac: Vec<(usize, usize)>,
    /// For each lower-triangle pair `(i, j)` (row-major), whether some
    /// constraint depends on both `x_i` and `x_j`.
    con_pair: Vec<bool>,
    /// Threads the sweeps may use (1 = serial).
    threads: usize,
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
        let threads = std::thread::available_parallelism().map_or(1, |k| k.get());
        Self {
            problem,
            jac,
            con_pair,
            threads,
        }
    }
    /// Use at most `threads` threads for the sweeps (`1`: all on the caller's).
    pub fn with_threads(mut self, threads: usize) -> Self {
        self.threads = threads.max(1);
        self
    }
    /// Run `sweep` over `0..items`, split into contiguous chunks on up to
    /// `threads` threads when the work is large; results in index order.
    fn sweeps<T: Send>(
        &self,
        items: usize,
        sweep: impl Fn(Range<usize>) -> Result<Vec<T>, EvalError> + Sync,
    ) -> Result<Vec<T>, EvalError> {
        let work = items.saturating_mul(self.problem.n_cons() + 1);
        let workers = if work < PARALLEL_MIN_WORK {
            1
        } else {
            self.threads.min(items)
        };
        if workers <= 1 {
            return sweep(0..items);
        }
        let chunk = items.div_ceil(workers);
        let sweep = &sweep;
        // The calling thread takes the first chunk; the others get a thread each.
        std::thread::scope(|scope| {
            let handles: Vec<_> = (chunk..items)
                .step_by(chunk)
                .map(|a| scope.spawn(move || sweep(a..items.min(a + chunk))))
                .collect();
            let mut out = sweep(0..chunk);
            for h in handles {
                // A panic in the user's problem is re-raised on this thread as is.
                let part = h.join().unwrap_or_else(|e| std::panic::resume_unwind(e));
                if let Ok(v) = out.as_mut() {
                    v.extend(part?);
                }
            }
            out
        })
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

impl<P: Problem + Sync> Nlp for AutoDiff<P> {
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
        let cols = self.sweeps(x.len(), |range| {
            let mut xd: Vec<Dual64> = x.iter().map(|&v| Dual64::new(v, 0.0)).collect();
            range
                .map(|j| {
                    xd[j].eps = 1.0;
                    let d = self.problem.objective(&xd)?.eps;
                    xd[j].eps = 0.0;
                    check(d, "objective gradient")
                })
                .collect()
        })?;
        grad.copy_from_slice(&cols);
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
        let m = self.problem.n_cons();
        let cols = self.sweeps(x.len(), |range| {
            let mut xd: Vec<Dual64> = x.iter().map(|&v| Dual64::new(v, 0.0)).collect();
            let mut gd = vec![Dual64::new(0.0, 0.0); m];
            range
                .map(|j| {
                    xd[j].eps = 1.0;
                    self.problem.constraints(&xd, &mut gd)?;
                    xd[j].eps = 0.0;
                    Ok(gd.iter().map(|v| v.eps).collect::<Vec<f64>>())
                })
                .collect()
        })?;
        for (v, &(i, j)) in values.iter_mut().zip(&self.jac) {
            *v = check(cols[j][i], "constraint Jacobian")?;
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
        let pairs: Vec<(usize, usize)> =
            (0..n).flat_map(|i| (0..=i).map(move |j| (i, j))).collect();
        let active = lambda.iter().any(|&l| l != 0.0);
        let h = self.sweeps(pairs.len(), |range| {
            let zero = HyperDual64::new(0.0, 0.0, 0.0, 0.0);
            let mut xd: Vec<HyperDual64> = x
                .iter()
                .map(|&v| HyperDual64::new(v, 0.0, 0.0, 0.0))
                .collect();
            let mut gd = vec![zero; lambda.len()];
            range
                .map(|k| {
                    let (i, j) = pairs[k];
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
                    check(h, "Hessian of the Lagrangian")
                })
                .collect()
        })?;
        values.copy_from_slice(&h);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::DualNum;

    /// `m` rows, each a nonlinear function of all `n` variables; row `k`
    /// fails (NaN-free error) when `x_0 > fail_above`.
    struct Wide {
        n: usize,
        m: usize,
        fail_above: f64,
    }

    impl Problem for Wide {
        fn n_vars(&self) -> usize {
            self.n
        }
        fn n_cons(&self) -> usize {
            self.m
        }
        fn var_bounds(&self) -> (Vec<f64>, Vec<f64>) {
            (vec![-10.0; self.n], vec![10.0; self.n])
        }
        fn con_bounds(&self) -> (Vec<f64>, Vec<f64>) {
            (vec![-1.0; self.m], vec![1.0; self.m])
        }
        fn initial_point(&self) -> Vec<f64> {
            (0..self.n).map(|i| 0.1 + 0.01 * i as f64).collect()
        }
        fn objective<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D]) -> Result<D, EvalError> {
            Ok(x.iter().fold(D::from(0.0), |a, &v| a + v * v.sin()))
        }
        fn constraints<D: DualNum<Primitive = f64> + Copy>(
            &self,
            x: &[D],
            g: &mut [D],
        ) -> Result<(), EvalError> {
            if x[0].re() > self.fail_above {
                return Err(EvalError("x0 out of range".into()));
            }
            for (k, gk) in g.iter_mut().enumerate() {
                let t = k as f64 / self.m as f64;
                *gk = x
                    .iter()
                    .enumerate()
                    .fold(D::from(0.0), |a, (i, &v)| a + (v * (t + i as f64)).cos());
            }
            Ok(())
        }
    }

    #[test]
    fn threaded_sweeps_give_the_serial_values_exactly() {
        let wide = || Wide {
            n: 20,
            m: 300,
            fail_above: f64::INFINITY,
        };
        const _: () = assert!(20 * 301 >= PARALLEL_MIN_WORK, "must cross the threshold");
        let (par, ser) = (
            AutoDiff::new(wide()).with_threads(3),
            AutoDiff::new(wide()).with_threads(1),
        );
        let x = par.initial_point();
        let (mut a, mut b) = (vec![0.0; 20], vec![0.0; 20]);
        par.eval_grad_f(&x, &mut a).unwrap();
        ser.eval_grad_f(&x, &mut b).unwrap();
        assert_eq!(a, b);
        let nz = par.jacobian_structure().len();
        let (mut a, mut b) = (vec![0.0; nz], vec![0.0; nz]);
        par.eval_jac_g(&x, &mut a).unwrap();
        ser.eval_jac_g(&x, &mut b).unwrap();
        assert_eq!(a, b);
        // Row k, column j: −(t_k + j) sin(x_j (t_k + j)).
        let (k, j) = (7, 13);
        let t = k as f64 / 300.0 + j as f64;
        assert!((a[k * 20 + j] + t * (x[j] * t).sin()).abs() < 1e-14);
        let lambda: Vec<f64> = (0..300).map(|k| (k % 5) as f64 - 2.0).collect();
        let (mut a, mut b) = (vec![0.0; 210], vec![0.0; 210]);
        par.eval_hess_lag(&x, 0.5, &lambda, &mut a).unwrap();
        ser.eval_hess_lag(&x, 0.5, &lambda, &mut b).unwrap();
        assert_eq!(a, b);
        assert!(a.iter().any(|&v| v != 0.0));
    }

    #[test]
    fn an_error_in_a_worker_is_returned() {
        let nlp = AutoDiff::new(Wide {
            n: 20,
            m: 300,
            fail_above: 0.0,
        })
        .with_threads(2);
        let x = nlp.initial_point();
        let mut jac = vec![0.0; nlp.jacobian_structure().len()];
        let err = nlp.eval_jac_g(&x, &mut jac).unwrap_err();
        assert!(err.0.contains("x0 out of range"), "{err}");
    }
}
