//! The primal-dual KKT system, reduced by eliminating elementary variables,
//! factorised by dense Bunch–Kaufman LBLᵀ (nalgebra), with its inertia.
//!
//! Full system (`H_w = W + Σ`, `A = [J C]`, `C_{i,e} = coef_e`):
//! ```text
//! [ H_w + δw I_x   A^T  ] [dw]   = - [r_w]
//! [ A            -δc I_E] [dλ]       [r_λ]
//! ```
//! An elementary variable `e` has `h_e = Σ_e > 0` and appears only in its row,
//! so `de = -(r_e + coef_e dλ_i) / h_e`; a row with such variables then has
//! `dλ_i = (J_i dx + q_i) / D_i`, `D_i = Σ_e 1/h_e > 0`,
//! `q_i = r_i - Σ_e coef_e r_e / h_e`. What remains is
//! ```text
//! [ W + Σ_x + δw I + Σ_i J_i^T J_i / D_i   J_E^T ] [dx ]   = - [r_x + Σ_i J_i^T q_i / D_i]
//! [ J_E                                   -δc I  ] [dλ_E]      [r_E]
//! ```
//! over the rows `E` without elementary variables (equalities). Each
//! eliminated pair `(e-block, row)` contributes one positive and one negative
//! eigenvalue to the full matrix, so the full inertia is right
//! (`(n_w, m, 0)`) exactly when the reduced one is `(n, |E|, 0)`. `δw` is
//! added to the `x` block only: the eliminated blocks are already definite.

use nalgebra::{DMatrix, DVector};

use crate::layout::Layout;

/// Iterative-refinement steps at most.
const MAX_REFINE: usize = 3;

/// Reduced KKT data for one iterate (everything but `δw`, `δc`).
pub(crate) struct Kkt<'a> {
    lay: &'a Layout,
    /// `W + Σ_x + Σ J_i^T J_i / D_i`.
    base: DMatrix<f64>,
    /// Jacobian rows of `E`.
    j_eq: DMatrix<f64>,
    eq_rows: Vec<usize>,
    /// `1 / D_i` for rows with elementary variables (0 otherwise).
    d_inv: Vec<f64>,
    /// `h_e` of each elementary variable.
    h_e: Vec<f64>,
    jac: &'a DMatrix<f64>,
    /// `W + Σ_x` (for residuals of the full system).
    w_sig: DMatrix<f64>,
}

/// A factorised reduced KKT matrix.
pub(crate) struct Factor<'a, 'k> {
    kkt: &'k Kkt<'a>,
    lblt: nalgebra::linalg::LBLT<f64, nalgebra::Dyn>,
    /// `(positive, negative, zero)` eigenvalue counts.
    pub(crate) inertia: (usize, usize, usize),
    dw: f64,
    dc: f64,
}

impl<'a> Kkt<'a> {
    /// Assemble from the Hessian block `w` (`n x n`), `sigma` (length `nw`)
    /// and the Jacobian.
    pub(crate) fn new(
        lay: &'a Layout,
        w: &DMatrix<f64>,
        sigma: &[f64],
        jac: &'a DMatrix<f64>,
    ) -> Self {
        let n = lay.n;
        let h_e: Vec<f64> = sigma[n..].iter().map(|&s| s.max(1e-300)).collect();
        let mut d = vec![0.0; lay.m];
        for (k, &row) in lay.e_row.iter().enumerate() {
            d[row] += lay.e_coef[k] * lay.e_coef[k] / h_e[k];
        }
        let d_inv: Vec<f64> = d
            .iter()
            .map(|&v| if v > 0.0 { 1.0 / v } else { 0.0 })
            .collect();
        let eq_rows: Vec<usize> = (0..lay.m).filter(|&i| !lay.has_e[i]).collect();
        let ineq: Vec<usize> = (0..lay.m).filter(|&i| lay.has_e[i]).collect();
        let mut base = w.clone();
        for j in 0..n {
            base[(j, j)] += sigma[j];
        }
        let w_sig = base.clone();
        if !ineq.is_empty() {
            let mut js = DMatrix::zeros(ineq.len(), n);
            for (k, &i) in ineq.iter().enumerate() {
                let s = d_inv[i].sqrt();
                for j in 0..n {
                    js[(k, j)] = s * jac[(i, j)];
                }
            }
            base.gemm_tr(1.0, &js, &js, 1.0);
        }
        let mut j_eq = DMatrix::zeros(eq_rows.len(), n);
        for (k, &i) in eq_rows.iter().enumerate() {
            j_eq.row_mut(k).copy_from(&jac.row(i));
        }
        Kkt {
            lay,
            base,
            j_eq,
            eq_rows,
            d_inv,
            h_e,
            jac,
            w_sig,
        }
    }

    /// Expected inertia `(n, |E|, 0)` of the reduced matrix.
    pub(crate) fn target(&self) -> (usize, usize, usize) {
        (self.lay.n, self.eq_rows.len(), 0)
    }

    /// Factorise with the given regularisation.
    pub(crate) fn factor(&self, dw: f64, dc: f64) -> Factor<'a, '_> {
        let (n, me) = (self.lay.n, self.eq_rows.len());
        let mut k = DMatrix::zeros(n + me, n + me);
        k.view_mut((0, 0), (n, n)).copy_from(&self.base);
        for j in 0..n {
            k[(j, j)] += dw;
        }
        k.view_mut((n, 0), (me, n)).copy_from(&self.j_eq);
        k.view_mut((0, n), (n, me))
            .copy_from(&self.j_eq.transpose());
        for i in 0..me {
            k[(n + i, n + i)] = -dc;
        }
        let scale = k.amax().max(1.0);
        let lblt = k.lblt();
        let inertia = inertia_of(&lblt.d(), scale);
        Factor {
            kkt: self,
            lblt,
            inertia,
            dw,
            dc,
        }
    }
}

/// Inertia of a block-diagonal `B` (1x1 and 2x2 blocks); pivots below
/// `1e-20 * scale` in magnitude count as zero.
fn inertia_of(d: &DMatrix<f64>, scale: f64) -> (usize, usize, usize) {
    let tiny = 1e-20 * scale;
    let (mut p, mut q, mut z) = (0, 0, 0);
    let n = d.nrows();
    let mut k = 0;
    while k < n {
        if k + 1 < n && d[(k + 1, k)] != 0.0 {
            let (a, b, c) = (d[(k, k)], d[(k + 1, k)], d[(k + 1, k + 1)]);
            let det = a * c - b * b;
            if det.abs() <= tiny * tiny {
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
            let a = d[(k, k)];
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

impl Factor<'_, '_> {
    /// Solve for `(dw, dλ)` given `r_w` (length `nw`) and `r_λ` (length `m`),
    /// with iterative refinement on the full (unreduced) system: the
    /// condensed matrix carries `z/s` weights that grow like `1/μ`, and
    /// refinement recovers the accuracy the reduction costs. `None` if the
    /// factor is singular or the result not finite.
    pub(crate) fn solve(&self, r_w: &[f64], r_l: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
        let (mut dw, mut dl) = self.solve_once(r_w, r_l)?;
        let size = r_w.iter().chain(r_l).fold(1.0f64, |a, v| a.max(v.abs()));
        let (mut res_w, mut res_l) = self.residual(r_w, r_l, &dw, &dl);
        let mut err = res_w
            .iter()
            .chain(&res_l)
            .fold(0.0f64, |a, v| a.max(v.abs()));
        for _ in 0..MAX_REFINE {
            if err <= 1e-12 * size {
                break;
            }
            let (cw, cl) = self.solve_once(&res_w, &res_l)?;
            let nw: Vec<f64> = dw.iter().zip(&cw).map(|(a, b)| a + b).collect();
            let nl: Vec<f64> = dl.iter().zip(&cl).map(|(a, b)| a + b).collect();
            let (rw2, rl2) = self.residual(r_w, r_l, &nw, &nl);
            let err2 = rw2.iter().chain(&rl2).fold(0.0f64, |a, v| a.max(v.abs()));
            if err2.is_nan() || err2 >= 0.5 * err {
                break;
            }
            (dw, dl, res_w, res_l, err) = (nw, nl, rw2, rl2, err2);
        }
        Some((dw, dl))
    }

    /// Residual `K [dw; dλ] + [r_w; r_λ]` of the full regularised system.
    fn residual(&self, r_w: &[f64], r_l: &[f64], dw: &[f64], dl: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let kkt = self.kkt;
        let lay = kkt.lay;
        let n = lay.n;
        let dx = DVector::from_column_slice(&dw[..n]);
        let dlv = DVector::from_column_slice(dl);
        let hx = &kkt.w_sig * &dx + kkt.jac.tr_mul(&dlv);
        let jx = kkt.jac * &dx;
        let mut res_w = r_w.to_vec();
        for j in 0..n {
            res_w[j] += hx[j] + self.dw * dw[j];
        }
        let mut res_l: Vec<f64> = (0..lay.m).map(|i| r_l[i] + jx[i]).collect();
        for (k, &row) in lay.e_row.iter().enumerate() {
            res_w[n + k] += kkt.h_e[k] * dw[n + k] + lay.e_coef[k] * dl[row];
            res_l[row] += lay.e_coef[k] * dw[n + k];
        }
        for &i in &kkt.eq_rows {
            res_l[i] -= self.dc * dl[i];
        }
        (res_w, res_l)
    }

    /// One solve with the factor (no refinement).
    fn solve_once(&self, r_w: &[f64], r_l: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
        let kkt = self.kkt;
        let lay = kkt.lay;
        let n = lay.n;
        let me = kkt.eq_rows.len();
        // q_i = r_i - Σ coef_e r_e / h_e.
        let mut q = r_l.to_vec();
        for (k, &row) in lay.e_row.iter().enumerate() {
            q[row] -= lay.e_coef[k] * r_w[n + k] / kkt.h_e[k];
        }
        let mut rhs = DVector::zeros(n + me);
        for j in 0..n {
            rhs[j] = -r_w[j];
        }
        for i in 0..lay.m {
            if kkt.d_inv[i] != 0.0 {
                let c = q[i] * kkt.d_inv[i];
                for j in 0..n {
                    rhs[j] -= kkt.jac[(i, j)] * c;
                }
            }
        }
        for (k, &i) in kkt.eq_rows.iter().enumerate() {
            rhs[n + k] = -r_l[i];
        }
        let sol = self.lblt.solve(&rhs)?;
        if sol.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let mut dw = vec![0.0; lay.nw()];
        dw[..n].copy_from_slice(&sol.as_slice()[..n]);
        let mut dl = vec![0.0; lay.m];
        for (k, &i) in kkt.eq_rows.iter().enumerate() {
            dl[i] = sol[n + k];
        }
        for i in 0..lay.m {
            if kkt.d_inv[i] != 0.0 {
                let jdx: f64 = (0..n).map(|j| kkt.jac[(i, j)] * dw[j]).sum();
                dl[i] = (jdx + q[i]) * kkt.d_inv[i];
            }
        }
        for (k, &row) in lay.e_row.iter().enumerate() {
            dw[n + k] = -(r_w[n + k] + lay.e_coef[k] * dl[row]) / kkt.h_e[k];
        }
        Some((dw, dl))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reduced solve must satisfy the full (unreduced) system.
    #[test]
    fn reduced_solve_satisfies_full_system() {
        // Row 0: equality with an extra e-var; row 1: inequality (slack) plus
        // an e-var; row 2: plain equality (kept in the reduced matrix).
        let mut lay = Layout::new(
            &[-1.0, -2.0],
            &[3.0, 4.0],
            &[0.5, 1.0, 0.0],
            &[0.5, 2.0, 0.0],
            0.0,
        );
        lay.push_e(0, -1.0, 1.0, 0.0, f64::INFINITY);
        lay.push_e(1, 1.0, 1.0, 0.0, f64::INFINITY);
        let (n, m, nw) = (2, 3, lay.nw());
        let w = DMatrix::from_row_slice(2, 2, &[2.0, 0.5, 0.5, -0.3]);
        let jac = DMatrix::from_row_slice(3, 2, &[1.0, 2.0, -1.0, 0.7, 0.3, 1.1]);
        let sigma = [0.4, 0.9, 1.5, 2.0, 0.7];
        let (dwr, dcr) = (0.1, 1e-3);
        let kkt = Kkt::new(&lay, &w, &sigma, &jac);
        let f = kkt.factor(dwr, dcr);
        let r_w = [0.3, -1.0, 0.2, 0.5, -0.4];
        let r_l = [1.0, -0.5, 0.25];
        let (dw, dl) = f.solve(&r_w, &r_l).unwrap();
        let mut res_w = r_w.to_vec();
        for j in 0..n {
            for k in 0..n {
                res_w[j] += w[(j, k)] * dw[k];
            }
            res_w[j] += (sigma[j] + dwr) * dw[j];
            for i in 0..m {
                res_w[j] += jac[(i, j)] * dl[i];
            }
        }
        for k in 0..nw - n {
            res_w[n + k] += sigma[n + k] * dw[n + k] + lay.e_coef[k] * dl[lay.e_row[k]];
        }
        let mut res_l = r_l.to_vec();
        for i in 0..m {
            for j in 0..n {
                res_l[i] += jac[(i, j)] * dw[j];
            }
        }
        res_l[2] -= dcr * dl[2];
        for k in 0..nw - n {
            res_l[lay.e_row[k]] += lay.e_coef[k] * dw[n + k];
        }
        for v in res_w.iter().chain(&res_l) {
            assert!(v.abs() < 1e-12, "{res_w:?} {res_l:?}");
        }
    }

    #[test]
    fn inertia_of_indefinite_blocks() {
        let d = DMatrix::from_row_slice(3, 3, &[2.0, 0.0, 0.0, 0.0, 1.0, 3.0, 0.0, 3.0, 1.0]);
        assert_eq!(inertia_of(&d, 1.0), (2, 1, 0));
        let d = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, 0.0]);
        assert_eq!(inertia_of(&d, 1.0), (0, 1, 1));
    }
}
