//! A semi-infinite test problem shaped like the planner's gait NLP: a few
//! dozen coefficients, thousands of nonlinear inequalities, and constraints
//! that cannot be evaluated in part of the box.
//!
//! `p(t) = Σ_j c_j T_j(t)` (Chebyshev basis) on `K` grid points `t_k`:
//! ```text
//! min  -mean_k w(t_k) p(t_k) + 1e-3 ‖c‖²
//! s.t. p(t_k)² + 0.01 p'(t_k)² <= 1          (K rows)
//!      ln(1.5 - p(t_k)) >= -5                (K rows; NaN when p >= 1.5)
//! ```

use num_dual::DualNum;
use solver::{EvalError, Problem};

/// The problem with `n` coefficients and `k` grid points.
#[derive(Clone, Debug)]
pub struct SemiInfinite {
    pub n: usize,
    /// `T_j(t_k)` and `T_j'(t_k)`, row-major `k x n`.
    basis: Vec<f64>,
    dbasis: Vec<f64>,
    weight: Vec<f64>,
}

impl SemiInfinite {
    pub fn new(n: usize, k: usize) -> Self {
        let mut basis = vec![0.0; k * n];
        let mut dbasis = vec![0.0; k * n];
        let mut weight = vec![0.0; k];
        for i in 0..k {
            let t = -1.0 + 2.0 * (i as f64 + 0.5) / k as f64;
            let (mut t0, mut t1) = (1.0, t);
            let (mut d0, mut d1) = (0.0, 1.0);
            for j in 0..n {
                let (tj, dj) = match j {
                    0 => (t0, d0),
                    1 => (t1, d1),
                    _ => {
                        let t2 = 2.0 * t * t1 - t0;
                        let d2 = 2.0 * t1 + 2.0 * t * d1 - d0;
                        (t0, t1, d0, d1) = (t1, t2, d1, d2);
                        (t2, d2)
                    }
                };
                basis[i * n + j] = tj;
                dbasis[i * n + j] = dj;
            }
            weight[i] = (3.0 * t).sin() + 0.5 * t;
        }
        Self {
            n,
            basis,
            dbasis,
            weight,
        }
    }

    fn k(&self) -> usize {
        self.weight.len()
    }

    fn p<D: DualNum<Primitive = f64> + Copy>(&self, c: &[D], i: usize) -> (D, D) {
        let row = &self.basis[i * self.n..(i + 1) * self.n];
        let drow = &self.dbasis[i * self.n..(i + 1) * self.n];
        let mut p = D::from(0.0);
        let mut dp = D::from(0.0);
        for j in 0..self.n {
            p += c[j] * row[j];
            dp += c[j] * drow[j];
        }
        (p, dp)
    }
}

impl Problem for SemiInfinite {
    fn n_vars(&self) -> usize {
        self.n
    }
    fn n_cons(&self) -> usize {
        2 * self.k()
    }
    fn var_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![-10.0; self.n], vec![10.0; self.n])
    }
    fn con_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let k = self.k();
        let mut l = vec![f64::NEG_INFINITY; k];
        l.extend(vec![-5.0; k]);
        let mut u = vec![1.0; k];
        u.extend(vec![f64::INFINITY; k]);
        (l, u)
    }
    fn initial_point(&self) -> Vec<f64> {
        vec![0.0; self.n]
    }
    fn objective<D: DualNum<Primitive = f64> + Copy>(&self, c: &[D]) -> Result<D, EvalError> {
        let mut f = D::from(0.0);
        for i in 0..self.k() {
            f -= self.p(c, i).0 * self.weight[i];
        }
        f /= self.k() as f64;
        for &cj in c {
            f += cj * cj * 1e-3;
        }
        Ok(f)
    }
    fn constraints<D: DualNum<Primitive = f64> + Copy>(
        &self,
        c: &[D],
        g: &mut [D],
    ) -> Result<(), EvalError> {
        let k = self.k();
        for i in 0..k {
            let (p, dp) = self.p(c, i);
            g[i] = p * p + dp * dp * 0.01;
            g[k + i] = (-p + 1.5).ln();
        }
        Ok(())
    }
}
