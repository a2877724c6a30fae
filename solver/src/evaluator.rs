//! Scaled, counted evaluation of an [`Nlp`].
//!
//! Gradient-based scaling (IPOPT's `gradient-based`): at the start point the
//! objective is multiplied by `min(1, g_max / ||∇f||_∞)` and constraint `i` by
//! `min(1, g_max / ||∇g_i||_∞)`. Constraints with two infinite bounds are
//! dropped (they cannot be violated); `rows` maps kept rows to the original.

use std::time::{Duration, Instant};

use crate::matrix::{Coo, SymCoo};
use crate::nlp::Nlp;
use crate::problem::{EvalError, finite};
use crate::solution::Stats;

/// Scaled evaluations of the kept rows, as dense matrices.
pub(crate) struct Evaluator<'a> {
    nlp: &'a dyn Nlp,
    pub(crate) n: usize,
    /// Original index of each kept constraint row.
    pub(crate) rows: Vec<usize>,
    /// Pattern of the kept rows' Jacobian (kept row index, column) and the
    /// index of each entry in `jac`.
    jac_kept: Vec<(usize, usize)>,
    jac_src: Vec<usize>,
    hess: Vec<(usize, usize)>,
    pub(crate) obj_scale: f64,
    /// Scale of each kept row.
    pub(crate) row_scale: Vec<f64>,
    g_full: Vec<f64>,
    jac_vals: Vec<f64>,
    hess_vals: Vec<f64>,
    lam_full: Vec<f64>,
    pub(crate) stats: Stats,
}

impl<'a> Evaluator<'a> {
    /// Set up for `nlp`; `keep[i]` says whether original row `i` is kept.
    pub(crate) fn new(nlp: &'a dyn Nlp, keep: &[bool]) -> Result<Self, String> {
        let (n, m) = (nlp.n_vars(), nlp.n_cons());
        let jac = nlp.jacobian_structure();
        let hess = nlp.hessian_structure();
        if let Some(&(i, j)) = jac.iter().find(|&&(i, j)| i >= m || j >= n) {
            return Err(format!("Jacobian entry ({i}, {j}) outside {m}x{n}"));
        }
        if let Some(&(i, j)) = hess.iter().find(|&&(i, j)| i >= n || j > i) {
            return Err(format!(
                "Hessian entry ({i}, {j}) not in the lower triangle of {n}x{n}"
            ));
        }
        let rows: Vec<usize> = (0..m).filter(|&i| keep[i]).collect();
        let mut row_of = vec![None; m];
        for (k, &i) in rows.iter().enumerate() {
            row_of[i] = Some(k);
        }
        let (mut jac_kept, mut jac_src) = (Vec::new(), Vec::new());
        for (e, &(i, c)) in jac.iter().enumerate() {
            if let Some(k) = row_of[i] {
                jac_kept.push((k, c));
                jac_src.push(e);
            }
        }
        Ok(Self {
            nlp,
            n,
            jac_kept,
            jac_src,
            row_scale: vec![1.0; rows.len()],
            rows,
            jac_vals: vec![0.0; jac.len()],
            hess_vals: vec![0.0; hess.len()],
            hess,
            obj_scale: 1.0,
            g_full: vec![0.0; m],
            lam_full: vec![0.0; m],
            stats: Stats::default(),
        })
    }

    /// Number of kept rows.
    pub(crate) fn m(&self) -> usize {
        self.rows.len()
    }

    fn timed<T>(&mut self, f: impl FnOnce(&mut Self) -> T) -> T {
        let t = Instant::now();
        let r = f(self);
        self.stats.eval_time += t.elapsed();
        r
    }

    /// Choose the gradient-based scale factors at `x` (no-op when `g_max == 0`
    /// or a derivative cannot be evaluated there).
    pub(crate) fn compute_scaling(&mut self, x: &[f64], g_max: f64) {
        if g_max <= 0.0 {
            return;
        }
        let mut grad = vec![0.0; self.n];
        if self.grad_f(x, &mut grad).is_ok() {
            let nrm = grad.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            self.obj_scale = if nrm > g_max {
                (g_max / nrm).max(1e-8)
            } else {
                1.0
            };
        }
        if let Ok(j) = self.jac_g(x) {
            let amax = j.row_amax();
            for k in 0..self.m() {
                let nrm = amax[k] / self.row_scale[k];
                self.row_scale[k] = if nrm > g_max {
                    (g_max / nrm).max(1e-8)
                } else {
                    1.0
                };
            }
        }
    }

    /// Unscaled objective.
    pub(crate) fn f_unscaled(&mut self, x: &[f64]) -> Result<f64, EvalError> {
        self.stats.n_eval_f += 1;
        let v = self.timed(|s| s.nlp.eval_f(x))?;
        finite(&[v], "objective")?;
        Ok(v)
    }

    /// Scaled objective.
    pub(crate) fn f(&mut self, x: &[f64]) -> Result<f64, EvalError> {
        Ok(self.obj_scale * self.f_unscaled(x)?)
    }

    /// Scaled objective gradient.
    pub(crate) fn grad_f(&mut self, x: &[f64], grad: &mut [f64]) -> Result<(), EvalError> {
        self.stats.n_eval_grad_f += 1;
        self.timed(|s| s.nlp.eval_grad_f(x, grad))?;
        finite(grad, "objective gradient")?;
        grad.iter_mut().for_each(|v| *v *= self.obj_scale);
        Ok(())
    }

    /// All original constraints, unscaled (length `nlp.n_cons()`).
    pub(crate) fn g_unscaled(&mut self, x: &[f64]) -> Result<Vec<f64>, EvalError> {
        self.stats.n_eval_g += 1;
        let mut g = std::mem::take(&mut self.g_full);
        let r = self.timed(|s| s.nlp.eval_g(x, &mut g));
        let out = g.clone();
        self.g_full = g;
        r?;
        finite(&out, "constraints")?;
        Ok(out)
    }

    /// Scaled kept constraints.
    pub(crate) fn g(&mut self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        let full = self.g_unscaled(x)?;
        for (k, &i) in self.rows.iter().enumerate() {
            g[k] = self.row_scale[k] * full[i];
        }
        Ok(())
    }

    /// Pattern of the kept rows' Jacobian, `(kept row, column)`.
    pub(crate) fn jac_pattern(&self) -> &[(usize, usize)] {
        &self.jac_kept
    }

    /// Lower-triangle pattern of the Hessian of the Lagrangian.
    pub(crate) fn hess_pattern(&self) -> &[(usize, usize)] {
        &self.hess
    }

    /// Scaled Jacobian of the kept rows (`m x n`, triplets in
    /// [`Evaluator::jac_pattern`] order).
    pub(crate) fn jac_g(&mut self, x: &[f64]) -> Result<Coo, EvalError> {
        self.stats.n_eval_jac_g += 1;
        let mut vals = std::mem::take(&mut self.jac_vals);
        let r = self.timed(|s| s.nlp.eval_jac_g(x, &mut vals));
        self.jac_vals = vals;
        r?;
        finite(&self.jac_vals, "constraint Jacobian")?;
        let mut j = Coo::new(self.m(), self.n, &self.jac_kept);
        for (e, &src) in self.jac_src.iter().enumerate() {
            j.vals[e] = self.row_scale[j.rows[e]] * self.jac_vals[src];
        }
        Ok(j)
    }

    /// Scaled Hessian of `obj_factor f + Σ lam_k g_k` (lower triangle in
    /// [`Evaluator::hess_pattern`] order).
    pub(crate) fn hess(
        &mut self,
        x: &[f64],
        obj_factor: f64,
        lam: &[f64],
    ) -> Result<SymCoo, EvalError> {
        self.stats.n_eval_hess += 1;
        let mut lf = std::mem::take(&mut self.lam_full);
        for (k, &i) in self.rows.iter().enumerate() {
            lf[i] = self.row_scale[k] * lam[k];
        }
        let mut vals = std::mem::take(&mut self.hess_vals);
        let of = obj_factor * self.obj_scale;
        let r = self.timed(|s| s.nlp.eval_hess_lag(x, of, &lf, &mut vals));
        self.hess_vals = vals;
        self.lam_full = lf;
        r?;
        finite(&self.hess_vals, "Hessian of the Lagrangian")?;
        let mut h = SymCoo::new(self.n, &self.hess);
        h.lower.vals.copy_from_slice(&self.hess_vals);
        Ok(h)
    }

    /// Add linear-algebra time.
    pub(crate) fn add_linalg_time(&mut self, d: Duration) {
        self.stats.linalg_time += d;
    }
}
