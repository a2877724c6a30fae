//! Dense back-end: the condensed KKT system, factorised by nalgebra's
//! Bunch–Kaufman LBLᵀ.
//!
//! Starting from the augmented system of [`KktSystem`] (elementary
//! variables already eliminated), every row `i` with elementary variables has
//! a negative diagonal `-D_i` and is eliminated too:
//! `dλ_i = (J_i dx + q_i) / D_i`. What remains is
//! ```text
//! [ W + Σ_x + δw I + Σ_i J_i^T J_i / D_i   J_E^T ] [dx ]   = - [r_x + Σ_i J_i^T q_i / D_i]
//! [ J_E                                   -δc I  ] [dλ_E]      [q_E]
//! ```
//! over the rows `E` without elementary variables. Each eliminated row
//! contributes one negative eigenvalue, so the augmented inertia is
//! `(n, m, 0)` exactly when the condensed one is `(n, |E|, 0)`. For few
//! variables and many inequality rows (the gait problems: n ≈ 30, m ≈ 2000)
//! this is a small dense factorisation plus an `m n²` product.

use nalgebra::{DMatrix, DVector};

use crate::kkt::{Inertia, KktSystem, LinearSolver};

/// Inertia of a block-diagonal matrix of size `n` given its diagonal and
/// the sub-diagonal of its 2x2 blocks (`0` where a 1x1 block starts);
/// pivots below `1e-20 * scale` in magnitude count as zero.
pub(crate) fn block_inertia(
    n: usize,
    diag: impl Fn(usize) -> f64,
    sub: impl Fn(usize) -> f64,
    scale: f64,
) -> Inertia {
    let tiny = 1e-20 * scale;
    let (mut p, mut q, mut z) = (0, 0, 0);
    let mut k = 0;
    while k < n {
        if k + 1 < n && sub(k) != 0.0 {
            let (a, b, c) = (diag(k), sub(k), diag(k + 1));
            let det = a * c - b * b;
            if !det.is_finite() || det.abs() <= tiny * tiny {
                z += 1;
                if a + c > 0.0 { p += 1 } else { q += 1 }
            } else if det < 0.0 {
                p += 1;
                q += 1;
            } else if a + c > 0.0 {
                p += 2;
            } else {
                q += 2;
            }
            k += 2;
        } else {
            let a = diag(k);
            if !a.is_finite() || a.abs() <= tiny {
                z += 1;
            } else if a > 0.0 {
                p += 1;
            } else {
                q += 1;
            }
            k += 1;
        }
    }
    (p, q, z)
}

/// Condensed dense LBLᵀ.
pub(crate) struct DenseLblt {
    /// Dense Jacobian of the current system.
    jac: DMatrix<f64>,
    eq_rows: Vec<usize>,
    lblt: Option<nalgebra::linalg::LBLT<f64, nalgebra::Dyn>>,
    /// Symmetric equilibration `D` (the factor is of `D K D`).
    scale: Vec<f64>,
}

/// Scale the symmetric `k` to `D k D` in place (Ruiz's symmetric iteration,
/// `passes` times) and return `D`: a congruence, so the inertia is kept.
pub(crate) fn equilibrate_dense(k: &mut DMatrix<f64>, passes: usize) -> Vec<f64> {
    let dim = k.nrows();
    let mut scale = vec![1.0; dim];
    for _ in 0..passes {
        let d: Vec<f64> = (0..dim)
            .map(|i| {
                let r = k.row(i).amax();
                if r > 0.0 && r.is_finite() {
                    1.0 / r.sqrt()
                } else {
                    1.0
                }
            })
            .collect();
        for j in 0..dim {
            for i in 0..dim {
                k[(i, j)] *= d[i] * d[j];
            }
            scale[j] *= d[j];
        }
    }
    scale
}

impl DenseLblt {
    pub(crate) fn new() -> Self {
        Self {
            jac: DMatrix::zeros(0, 0),
            eq_rows: Vec::new(),
            lblt: None,
            scale: Vec::new(),
        }
    }
}

impl LinearSolver for DenseLblt {
    fn factor(&mut self, sys: &KktSystem, dw: f64, dc: f64) -> (Inertia, Inertia) {
        let (n, m) = (sys.lay.n, sys.lay.m);
        self.jac = sys.jac.to_dense();
        self.eq_rows = (0..m).filter(|&i| sys.d[i] == 0.0).collect();
        let me = self.eq_rows.len();
        let target = (n, me, 0);
        let mut base = sys.hess.to_dense();
        for j in 0..n {
            base[(j, j)] += sys.sigma[j] + dw * sys.reg[j];
        }
        let ineq: Vec<usize> = (0..m).filter(|&i| sys.d[i] > 0.0).collect();
        if !ineq.is_empty() {
            let mut js = DMatrix::zeros(ineq.len(), n);
            for (k, &i) in ineq.iter().enumerate() {
                let s = (1.0 / sys.d[i]).sqrt();
                for j in 0..n {
                    js[(k, j)] = s * self.jac[(i, j)];
                }
            }
            base.gemm_tr(1.0, &js, &js, 1.0);
        }
        let mut k = DMatrix::zeros(n + me, n + me);
        k.view_mut((0, 0), (n, n)).copy_from(&base);
        for (r, &i) in self.eq_rows.iter().enumerate() {
            for j in 0..n {
                k[(n + r, j)] = self.jac[(i, j)];
                k[(j, n + r)] = self.jac[(i, j)];
            }
            k[(n + r, n + r)] = -dc;
        }
        if k.iter().any(|v| !v.is_finite()) {
            self.lblt = None;
            return ((0, 0, n + me), target);
        }
        self.scale = equilibrate_dense(&mut k, 3);
        let scale = k.amax().max(1.0);
        let lblt = k.lblt();
        let d = lblt.d();
        let inertia = block_inertia(n + me, |i| d[(i, i)], |i| d[(i + 1, i)], scale);
        self.lblt = Some(lblt);
        (inertia, target)
    }

    fn solve_once(
        &self,
        sys: &KktSystem,
        r_w: &[f64],
        r_l: &[f64],
    ) -> Option<(Vec<f64>, Vec<f64>)> {
        let lblt = self.lblt.as_ref()?;
        let (n, m) = (sys.lay.n, sys.lay.m);
        let me = self.eq_rows.len();
        let (rx, q) = sys.reduced_rhs(r_w, r_l);
        let mut rhs = DVector::zeros(n + me);
        for j in 0..n {
            rhs[j] = -rx[j];
        }
        for i in 0..m {
            if sys.d[i] > 0.0 {
                let c = q[i] / sys.d[i];
                for j in 0..n {
                    rhs[j] -= self.jac[(i, j)] * c;
                }
            }
        }
        for (k, &i) in self.eq_rows.iter().enumerate() {
            rhs[n + k] = -q[i];
        }
        for (v, d) in rhs.iter_mut().zip(&self.scale) {
            *v *= d;
        }
        let mut sol = lblt.solve(&rhs)?;
        for (v, d) in sol.iter_mut().zip(&self.scale) {
            *v *= d;
        }
        if sol.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let dx = &sol.as_slice()[..n];
        let mut dl = vec![0.0; m];
        for (k, &i) in self.eq_rows.iter().enumerate() {
            dl[i] = sol[n + k];
        }
        for i in 0..m {
            if sys.d[i] > 0.0 {
                let jdx: f64 = (0..n).map(|j| self.jac[(i, j)] * dx[j]).sum();
                dl[i] = (jdx + q[i]) / sys.d[i];
            }
        }
        Some(sys.expand(dx, &dl, r_w, &q))
    }
}
