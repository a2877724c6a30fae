//! A discretised optimal-control chain of any length: a damped pendulum
//! `p'' = u - sin p - 0.1 p'` on `[0, T]`, trapezoidal collocation on `N`
//! intervals, from `(p, v) = (1, 0)` to rest at `p = 0`.
//!
//! Variables per node `k = 0..=N`: `(p_k, v_k, u_k)`, so `n = 3(N + 1)`.
//! Rows: `2N` collocation defects, 4 boundary equalities, and one nonlinear
//! path inequality `p_k² + v_k² <= 4` per node. Objective
//! `Σ_k h_k (u_k² + 1 - cos p_k)` (trapezoid weights), given both as one
//! scalar and as `N + 1` terms. Every row and term touches at most two
//! neighbouring nodes: the Jacobian and Hessian are banded.
#![allow(dead_code)]

use num_dual::DualNum;
use solver::{EvalError, Problem};

/// The chain with `intervals` intervals.
#[derive(Clone, Copy, Debug)]
pub struct Chain {
    pub intervals: usize,
    /// Declare the sparsity; `false` = dense.
    pub sparse: bool,
    /// With `sparse`: give the objective as terms (else declare its Hessian).
    pub terms: bool,
}

const T: f64 = 4.0;

impl Chain {
    fn h(&self) -> f64 {
        T / self.intervals as f64
    }
    fn weight(&self, k: usize) -> f64 {
        if k == 0 || k == self.intervals {
            0.5 * self.h()
        } else {
            self.h()
        }
    }
    fn rhs<D: DualNum<Primitive = f64> + Copy>(p: D, v: D, u: D) -> (D, D) {
        (v, u - p.sin() - v * 0.1)
    }
}

impl Problem for Chain {
    fn n_vars(&self) -> usize {
        3 * (self.intervals + 1)
    }
    fn n_cons(&self) -> usize {
        2 * self.intervals + 4 + self.intervals + 1
    }
    fn var_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let n = self.n_vars();
        let mut l = vec![f64::NEG_INFINITY; n];
        let mut u = vec![f64::INFINITY; n];
        for k in 0..=self.intervals {
            l[3 * k + 2] = -1.5;
            u[3 * k + 2] = 1.5;
        }
        (l, u)
    }
    fn con_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let nd = 2 * self.intervals;
        let mut l = vec![0.0; nd + 4];
        let mut u = vec![0.0; nd + 4];
        l[nd] = 1.0;
        u[nd] = 1.0;
        l.extend(vec![f64::NEG_INFINITY; self.intervals + 1]);
        u.extend(vec![4.0; self.intervals + 1]);
        (l, u)
    }
    fn initial_point(&self) -> Vec<f64> {
        (0..=self.intervals)
            .flat_map(|k| {
                let s = k as f64 / self.intervals as f64;
                [1.0 - s, 0.0, 0.0]
            })
            .collect()
    }
    fn objective<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D]) -> Result<D, EvalError> {
        let mut t = vec![D::from(0.0); self.intervals + 1];
        self.objective_terms(x, &mut t)?;
        Ok(t.into_iter().fold(D::from(0.0), |a, b| a + b))
    }
    fn constraints<D: DualNum<Primitive = f64> + Copy>(
        &self,
        x: &[D],
        g: &mut [D],
    ) -> Result<(), EvalError> {
        let (nn, h) = (self.intervals, self.h());
        for k in 0..nn {
            let (p0, v0, u0) = (x[3 * k], x[3 * k + 1], x[3 * k + 2]);
            let (p1, v1, u1) = (x[3 * k + 3], x[3 * k + 4], x[3 * k + 5]);
            let (f0p, f0v) = Self::rhs(p0, v0, u0);
            let (f1p, f1v) = Self::rhs(p1, v1, u1);
            g[2 * k] = p1 - p0 - (f0p + f1p) * (0.5 * h);
            g[2 * k + 1] = v1 - v0 - (f0v + f1v) * (0.5 * h);
        }
        let b = 2 * nn;
        g[b] = x[0];
        g[b + 1] = x[1];
        g[b + 2] = x[3 * nn];
        g[b + 3] = x[3 * nn + 1];
        for k in 0..=nn {
            g[b + 4 + k] = x[3 * k] * x[3 * k] + x[3 * k + 1] * x[3 * k + 1];
        }
        Ok(())
    }
    fn jacobian_structure(&self) -> Option<Vec<(usize, usize)>> {
        if !self.sparse {
            return None;
        }
        let nn = self.intervals;
        let mut s = Vec::new();
        for k in 0..nn {
            for r in [2 * k, 2 * k + 1] {
                s.extend((3 * k..3 * k + 6).map(|j| (r, j)));
            }
        }
        let b = 2 * nn;
        s.extend([(b, 0), (b + 1, 1), (b + 2, 3 * nn), (b + 3, 3 * nn + 1)]);
        for k in 0..=nn {
            s.extend([(b + 4 + k, 3 * k), (b + 4 + k, 3 * k + 1)]);
        }
        Some(s)
    }
    fn objective_hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        self.sparse.then(|| {
            (0..=self.intervals)
                .flat_map(|k| [(3 * k, 3 * k), (3 * k + 2, 3 * k + 2)])
                .collect()
        })
    }
    fn n_objective_terms(&self) -> usize {
        if self.sparse && self.terms {
            self.intervals + 1
        } else {
            0
        }
    }
    fn objective_terms<D: DualNum<Primitive = f64> + Copy>(
        &self,
        x: &[D],
        terms: &mut [D],
    ) -> Result<(), EvalError> {
        for k in 0..=self.intervals {
            let (p, u) = (x[3 * k], x[3 * k + 2]);
            terms[k] = (u * u - p.cos() + 1.0) * self.weight(k);
        }
        Ok(())
    }
    fn objective_terms_structure(&self) -> Option<Vec<(usize, usize)>> {
        Some(
            (0..=self.intervals)
                .flat_map(|k| [(k, 3 * k), (k, 3 * k + 2)])
                .collect(),
        )
    }
}
