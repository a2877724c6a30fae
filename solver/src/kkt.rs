//! The primal-dual KKT system and the [`LinearSolver`] interface its
//! back-ends implement (dense: `linsolve_dense`, sparse: `linsolve_sparse`).
//!
//! Full system (`H_w = W + Σ`, `A = [J C]`, `C_{i,e} = coef_e`):
//! ```text
//! [ H_w + δw I_x   A^T  ] [dw]   = - [r_w]
//! [ A            -δc I_E] [dλ]       [r_λ]
//! ```
//! An elementary variable `e` has `h_e = Σ_e > 0` and appears only in its row,
//! so `de = -(r_e + coef_e dλ_i) / h_e`; eliminating it leaves the augmented
//! system over `(x, λ)`
//! ```text
//! [ W + Σ_x + δw I   J^T        ] [dx]   = - [r_x]
//! [ J               -D - δc I_E ] [dλ]       [q  ]
//! ```
//! with `D_i = Σ_e coef_e² / h_e` and `q_i = r_i - Σ_e coef_e r_e / h_e`
//! (rows `E` without elementary variables have `D_i = 0` and get `δc`).
//! Each eliminated `e` contributes one positive eigenvalue, so the full
//! inertia is right (`(n_w, m, 0)`) exactly when the augmented one is
//! `(n, m, 0)`. `δw` is added to the `x` block only: the eliminated blocks
//! are already definite. Back-ends factorise this system (or a further
//! reduction of it) and report the inertia of what they factorised along
//! with the inertia that is right for it.

use std::sync::Arc;

use crate::layout::Layout;
use crate::linsolve_dense::DenseLblt;
use crate::linsolve_sparse::{SparseLblt, SparseSymbolic};
use crate::matrix::{Coo, SymCoo, dense_lower};
use crate::options::{HessianApprox, LinearSolverChoice, Options};

/// Iterative-refinement steps at most.
const MAX_REFINE: usize = 3;

/// `auto` picks the sparse back-end from this many variables on ...
const AUTO_MIN_VARS: usize = 100;
/// ... when at most this fraction of the augmented lower triangle is stored.
const AUTO_MAX_DENSITY: f64 = 0.05;

/// `(positive, negative, zero)` eigenvalue counts.
pub(crate) type Inertia = (usize, usize, usize);

/// A symmetric-indefinite factorisation of the KKT system.
pub(crate) trait LinearSolver {
    /// Factorise the system with regularisation `δw`, `δc`; return the
    /// inertia of the matrix factorised and the inertia that is right for it.
    fn factor(&mut self, sys: &KktSystem, dw: f64, dc: f64) -> (Inertia, Inertia);
    /// Solve with the last factor for `(dw, dλ)` (lengths `n_w`, `m`) given
    /// `r_w`, `r_λ`; `None` if the factor is singular or the result is not
    /// finite.
    fn solve_once(&self, sys: &KktSystem, r_w: &[f64], r_l: &[f64])
    -> Option<(Vec<f64>, Vec<f64>)>;
}

/// One iterate's KKT data (everything but `δw`, `δc`).
pub(crate) struct KktSystem<'a> {
    pub(crate) lay: &'a Layout,
    /// `W`, the Hessian of the Lagrangian (x block).
    pub(crate) hess: &'a SymCoo,
    /// `Σ` over `w`.
    pub(crate) sigma: &'a [f64],
    pub(crate) jac: &'a Coo,
    /// `h_e` of each elementary variable.
    h_e: Vec<f64>,
    /// `D_i` of each row (0 for rows without elementary variables).
    pub(crate) d: Vec<f64>,
    /// Weight `ω_j` of `δw` on each primal diagonal entry (1: `δw I`).
    pub(crate) reg: Vec<f64>,
}

impl<'a> KktSystem<'a> {
    pub(crate) fn new(lay: &'a Layout, hess: &'a SymCoo, sigma: &'a [f64], jac: &'a Coo) -> Self {
        let n = lay.n;
        let h_e: Vec<f64> = sigma[n..].iter().map(|&s| s.max(1e-300)).collect();
        let mut d = vec![0.0; lay.m];
        for (k, &row) in lay.e_row.iter().enumerate() {
            d[row] += lay.e_coef[k] * lay.e_coef[k] / h_e[k];
        }
        Self {
            lay,
            hess,
            sigma,
            jac,
            h_e,
            d,
            reg: vec![1.0; n],
        }
    }

    /// Weigh `δw` by the magnitude of each diagonal entry of the condensed
    /// primal block `W + Σ + Jᵀ D⁻¹ J` (inequality rows only; equality rows
    /// stay in the augmented part), floored at `1e-8` of the largest
    /// ([`crate::Regularization::Scaled`]).
    pub(crate) fn with_scaled_regularization(mut self) -> Self {
        let n = self.lay.n;
        let mut diag: Vec<f64> = (0..n).map(|j| self.hess.diag[j] + self.sigma[j]).collect();
        let h = &self.hess.lower;
        for (k, (&i, &j)) in h.rows.iter().zip(&h.cols).enumerate() {
            if i == j {
                diag[j] += h.vals[k];
            }
        }
        for (k, (&i, &j)) in self.jac.rows.iter().zip(&self.jac.cols).enumerate() {
            if self.d[i] > 0.0 {
                let v = self.jac.vals[k];
                diag[j] += v * v / self.d[i];
            }
        }
        let big = diag.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if big.is_finite() && big > 0.0 {
            self.reg = diag.iter().map(|v| v.abs().max(1e-8 * big)).collect();
        }
        self
    }

    /// Right-hand side of the augmented system: `(r_x, q)`.
    pub(crate) fn reduced_rhs(&self, r_w: &[f64], r_l: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let (lay, n) = (self.lay, self.lay.n);
        let mut q = r_l.to_vec();
        for (k, &row) in lay.e_row.iter().enumerate() {
            q[row] -= lay.e_coef[k] * r_w[n + k] / self.h_e[k];
        }
        (r_w[..n].to_vec(), q)
    }

    /// Full `(dw, dλ)` from the augmented solution `(dx, dλ)`.
    pub(crate) fn expand(
        &self,
        dx: &[f64],
        dl: &[f64],
        r_w: &[f64],
        _q: &[f64],
    ) -> (Vec<f64>, Vec<f64>) {
        let (lay, n) = (self.lay, self.lay.n);
        let mut dw = vec![0.0; lay.nw()];
        dw[..n].copy_from_slice(dx);
        for (k, &row) in lay.e_row.iter().enumerate() {
            dw[n + k] = -(r_w[n + k] + lay.e_coef[k] * dl[row]) / self.h_e[k];
        }
        (dw, dl.to_vec())
    }

    /// Residual `K [dw; dλ] + [r_w; r_λ]` of the full regularised system.
    fn residual(&self, f: &Factor, r_w: &[f64], r_l: &[f64], dw: &[f64], dl: &[f64]) -> Vec<f64> {
        let (lay, n) = (self.lay, self.lay.n);
        let hx = self.hess.mul(&dw[..n]);
        let jtl = self.jac.tr_mul(dl);
        let jx = self.jac.mul(&dw[..n]);
        let mut res = r_w.to_vec();
        for j in 0..n {
            res[j] += hx[j] + (self.sigma[j] + f.dw * self.reg[j]) * dw[j] + jtl[j];
        }
        let mut res_l: Vec<f64> = (0..lay.m).map(|i| r_l[i] + jx[i]).collect();
        for (k, &row) in lay.e_row.iter().enumerate() {
            res[n + k] += self.h_e[k] * dw[n + k] + lay.e_coef[k] * dl[row];
            res_l[row] += lay.e_coef[k] * dw[n + k];
        }
        for i in 0..lay.m {
            if !lay.has_e[i] {
                res_l[i] -= f.dc * dl[i];
            }
        }
        res.extend(res_l);
        res
    }
}

/// A factorised KKT system.
pub(crate) struct Factor<'s> {
    sys: &'s KktSystem<'s>,
    solver: &'s dyn LinearSolver,
    dw: f64,
    dc: f64,
}

impl<'s> Factor<'s> {
    /// Factorise `sys` with `solver`; returns the factor, the inertia of
    /// what was factorised and the right one.
    pub(crate) fn new(
        sys: &'s KktSystem<'s>,
        solver: &'s mut dyn LinearSolver,
        dw: f64,
        dc: f64,
    ) -> (Self, Inertia, Inertia) {
        let (inertia, target) = solver.factor(sys, dw, dc);
        let f = Factor {
            sys,
            solver,
            dw,
            dc,
        };
        (f, inertia, target)
    }

    /// Wrap a solver that has just factorised `sys` with `δw`, `δc`.
    pub(crate) fn wrap(
        sys: &'s KktSystem<'s>,
        solver: &'s dyn LinearSolver,
        dw: f64,
        dc: f64,
    ) -> Self {
        Factor {
            sys,
            solver,
            dw,
            dc,
        }
    }

    /// Solve for `(dw, dλ)` given `r_w` (length `nw`) and `r_λ` (length `m`),
    /// with iterative refinement on the full (unreduced) system: reduced
    /// matrices carry `z/s` weights that grow like `1/μ`, and refinement
    /// recovers the accuracy the reduction costs. `None` if the factor is
    /// singular or the result not finite.
    pub(crate) fn solve(&self, r_w: &[f64], r_l: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
        let sys = self.sys;
        let nw = r_w.len();
        let (mut dw, mut dl) = self.solver.solve_once(sys, r_w, r_l)?;
        let size = r_w.iter().chain(r_l).fold(1.0f64, |a, v| a.max(v.abs()));
        let amax = |v: &[f64]| v.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let mut res = sys.residual(self, r_w, r_l, &dw, &dl);
        let mut err = amax(&res);
        for _ in 0..MAX_REFINE {
            if err <= 1e-12 * size {
                break;
            }
            let (cw, cl) = self.solver.solve_once(sys, &res[..nw], &res[nw..])?;
            let nw_: Vec<f64> = dw.iter().zip(&cw).map(|(a, b)| a + b).collect();
            let nl: Vec<f64> = dl.iter().zip(&cl).map(|(a, b)| a + b).collect();
            let res2 = sys.residual(self, r_w, r_l, &nw_, &nl);
            let err2 = amax(&res2);
            if err2.is_nan() || err2 >= 0.5 * err {
                break;
            }
            (dw, dl, res, err) = (nw_, nl, res2, err2);
        }
        Some((dw, dl))
    }
}

/// Which back-end a solve uses, and the sparse back-end's symbolic analysis
/// (done at most once per solve, shared by restoration).
pub(crate) struct Backend {
    sparse: bool,
    n: usize,
    m: usize,
    hess_pattern: Vec<(usize, usize)>,
    jac_pattern: Vec<(usize, usize)>,
    symbolic: Option<Arc<SparseSymbolic>>,
}

impl Backend {
    /// Decide for a problem with `n` variables, `m` kept rows and the given
    /// patterns (the Hessian pattern of the evaluator; L-BFGS uses a dense one).
    pub(crate) fn new(
        opt: &Options,
        n: usize,
        m: usize,
        hess_pattern: &[(usize, usize)],
        jac_pattern: &[(usize, usize)],
    ) -> Self {
        let hess_pattern = match opt.hessian {
            HessianApprox::Exact => hess_pattern.to_vec(),
            HessianApprox::LimitedMemory { .. } => dense_lower(n),
        };
        let dim = (n + m) as f64;
        let stored = (n + m + hess_pattern.len() + jac_pattern.len()) as f64;
        let sparse = match opt.linear_solver {
            LinearSolverChoice::Dense => false,
            LinearSolverChoice::Sparse => true,
            LinearSolverChoice::Auto => {
                n >= AUTO_MIN_VARS && stored <= AUTO_MAX_DENSITY * dim * (dim + 1.0) / 2.0
            }
        };
        Self {
            sparse,
            n,
            m,
            hess_pattern,
            jac_pattern: jac_pattern.to_vec(),
            symbolic: None,
        }
    }

    /// Whether the sparse back-end is in use.
    pub(crate) fn is_sparse(&self) -> bool {
        self.sparse
    }

    /// A zero Hessian with the pattern the back-end expects.
    pub(crate) fn zero_hessian(&self) -> SymCoo {
        SymCoo::new(self.n, &self.hess_pattern)
    }

    /// Bring an L-BFGS (dense) Hessian into the back-end's pattern.
    pub(crate) fn dense_hessian(&self, h: &nalgebra::DMatrix<f64>) -> SymCoo {
        SymCoo::from_dense(h)
    }

    /// A fresh solver (the sparse analysis is reused across calls). Falls
    /// back to the dense back-end if the sparse analysis fails.
    pub(crate) fn solver(&mut self) -> Box<dyn LinearSolver> {
        if self.sparse && self.symbolic.is_none() {
            match SparseSymbolic::new(self.n, self.m, &self.hess_pattern, &self.jac_pattern) {
                Some(s) => {
                    log::debug!(
                        "sparse KKT: dim {}, nnz {}, factor nnz {}",
                        self.n + self.m,
                        s.nnz(),
                        s.factor_nnz()
                    );
                    self.symbolic = Some(Arc::new(s));
                }
                None => {
                    log::debug!("sparse symbolic analysis failed: dense back-end");
                    self.sparse = false;
                }
            }
        }
        match &self.symbolic {
            Some(s) if self.sparse => Box::new(SparseLblt::new(Arc::clone(s))),
            _ => Box::new(DenseLblt::new()),
        }
    }
}

#[cfg(test)]
#[path = "kkt_tests.rs"]
mod tests;
