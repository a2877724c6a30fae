//! Sparse back-end: the augmented KKT system over `(x, λ)`, factorised by
//! faer's supernodal Bunch–Kaufman LBLᵀ after an AMD fill-reducing ordering.
//!
//! With the elementary variables (slacks; restoration's `p`, `n`) eliminated
//! exactly (each sits on one row with a positive diagonal, so elimination
//! creates no fill), the matrix is
//! ```text
//! [ W + Σ_x + δw I   J^T          ]
//! [ J               -D - δc I_E   ]     D_i = Σ_{e in row i} coef_e² / h_e
//! ```
//! of size `n + m`, with `δc` on the rows without elementary variables. The
//! eliminated blocks are positive definite, so by Haynsworth's inertia
//! additivity the full system has the right inertia exactly when this one
//! has `(n, m, 0)`. Nothing is condensed into the `x` block, so the pattern is
//! that of `W` and `J`: banded problems stay banded.
//!
//! The pattern (every diagonal included) and its symbolic analysis depend
//! only on the Jacobian and Hessian patterns, so they are computed once per
//! solve ([`SparseSymbolic`]) and shared by every iteration and by
//! restoration (whose augmented matrix has the same pattern); each
//! factorisation is numeric only.

use std::sync::Arc;

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
    factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};

use crate::kkt::{Inertia, KktSystem, LinearSolver};

/// Pattern of the augmented matrix and its symbolic factorisation.
pub(crate) struct SparseSymbolic {
    n: usize,
    m: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    /// Slot of each Hessian (lower) triplet.
    hess_slot: Vec<usize>,
    /// Slot of each Jacobian triplet.
    jac_slot: Vec<usize>,
    /// Slot of each diagonal entry `0..n+m`.
    diag_slot: Vec<usize>,
    symbolic: SymbolicCholesky<usize>,
}

impl SparseSymbolic {
    /// Analyse the pattern; `None` if faer's symbolic analysis fails.
    pub(crate) fn new(
        n: usize,
        m: usize,
        hess: &[(usize, usize)],
        jac: &[(usize, usize)],
    ) -> Option<Self> {
        let dim = n + m;
        // Lower triangle, column-major: entry (row, col) with row >= col.
        let mut entries: Vec<(usize, usize)> = Vec::with_capacity(dim + hess.len() + jac.len());
        entries.extend((0..dim).map(|j| (j, j)));
        entries.extend(hess.iter().map(|&(i, j)| (i, j)));
        entries.extend(jac.iter().map(|&(r, c)| (n + r, c)));
        let mut sorted: Vec<(usize, usize)> = entries.iter().map(|&(r, c)| (c, r)).collect();
        sorted.sort_unstable();
        sorted.dedup();
        let mut col_ptr = vec![0usize; dim + 1];
        let mut row_idx = Vec::with_capacity(sorted.len());
        for &(c, r) in &sorted {
            col_ptr[c + 1] += 1;
            row_idx.push(r);
        }
        for c in 0..dim {
            col_ptr[c + 1] += col_ptr[c];
        }
        let slot = |r: usize, c: usize| -> usize {
            let lo = col_ptr[c];
            lo + row_idx[lo..col_ptr[c + 1]]
                .binary_search(&r)
                .expect("entry is in the pattern")
        };
        let diag_slot = (0..dim).map(|j| slot(j, j)).collect();
        let hess_slot = hess.iter().map(|&(i, j)| slot(i, j)).collect();
        let jac_slot = jac.iter().map(|&(r, c)| slot(n + r, c)).collect();
        let pattern = SymbolicSparseColMatRef::new_checked(dim, dim, &col_ptr, None, &row_idx);
        let symbolic = factorize_symbolic_cholesky(
            pattern,
            Side::Lower,
            SymmetricOrdering::Amd,
            CholeskySymbolicParams {
                // Bunch–Kaufman pivoting happens inside supernodes; the
                // simplicial variant would be an unpivoted LDLᵀ.
                supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
                ..Default::default()
            },
        )
        .ok()?;
        Some(Self {
            n,
            m,
            col_ptr,
            row_idx,
            hess_slot,
            jac_slot,
            diag_slot,
            symbolic,
        })
    }

    /// Stored entries of the lower triangle.
    pub(crate) fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// Stored entries of the factor `L`.
    pub(crate) fn factor_nnz(&self) -> usize {
        self.symbolic.len_val()
    }
}

/// Sparse LBLᵀ of the augmented KKT matrix.
pub(crate) struct SparseLblt {
    sym: Arc<SparseSymbolic>,
    values: Vec<f64>,
    l_values: Vec<f64>,
    subdiag: Vec<f64>,
    perm_fwd: Vec<usize>,
    perm_inv: Vec<usize>,
    /// Symmetric equilibration `D` (the factor is of `D K D`).
    scale: Vec<f64>,
    ok: bool,
}

/// Ruiz passes of the symmetric equilibration.
const EQUILIBRATION_PASSES: usize = 3;

impl SparseLblt {
    /// A solver for the analysed pattern.
    pub(crate) fn new(sym: Arc<SparseSymbolic>) -> Self {
        let dim = sym.n + sym.m;
        Self {
            values: vec![0.0; sym.nnz()],
            l_values: vec![0.0; sym.symbolic.len_val()],
            subdiag: vec![0.0; dim],
            perm_fwd: vec![0; dim],
            perm_inv: vec![0; dim],
            scale: vec![1.0; dim],
            ok: false,
            sym,
        }
    }

    /// Fill the numeric values of `K(δw, δc)`.
    fn assemble(&mut self, sys: &KktSystem, dw: f64, dc: f64) {
        let (sym, v) = (&*self.sym, &mut self.values);
        let n = sym.n;
        v.fill(0.0);
        let h = sys.hess;
        assert_eq!(h.lower.vals.len(), sym.hess_slot.len(), "Hessian pattern");
        for (k, &s) in sym.hess_slot.iter().enumerate() {
            v[s] += h.lower.vals[k];
        }
        for j in 0..n {
            v[sym.diag_slot[j]] += h.diag[j] + sys.sigma[j] + dw * sys.reg[j];
        }
        for (k, &s) in sym.jac_slot.iter().enumerate() {
            v[s] += sys.jac.vals[k];
        }
        for i in 0..sym.m {
            v[sym.diag_slot[n + i]] = if sys.d[i] > 0.0 { -sys.d[i] } else { -dc };
        }
        self.equilibrate();
    }

    /// Scale `K` to `D K D` with every row's largest entry near 1 (Ruiz's
    /// symmetric iteration). A congruence: the inertia is unchanged, and the
    /// pivots the in-supernode Bunch–Kaufman compares are of one magnitude
    /// even when `Σ ~ 1/μ` spreads the raw entries over many decades.
    fn equilibrate(&mut self) {
        let sym = &*self.sym;
        let dim = sym.n + sym.m;
        self.scale.fill(1.0);
        let mut rmax = vec![0.0f64; dim];
        for _ in 0..EQUILIBRATION_PASSES {
            rmax.fill(0.0);
            for c in 0..dim {
                for p in sym.col_ptr[c]..sym.col_ptr[c + 1] {
                    let (r, a) = (sym.row_idx[p], self.values[p].abs());
                    rmax[r] = rmax[r].max(a);
                    rmax[c] = rmax[c].max(a);
                }
            }
            for c in 0..dim {
                let d = if rmax[c] > 0.0 && rmax[c].is_finite() {
                    1.0 / rmax[c].sqrt()
                } else {
                    1.0
                };
                rmax[c] = d;
                self.scale[c] *= d;
            }
            for c in 0..dim {
                for p in sym.col_ptr[c]..sym.col_ptr[c + 1] {
                    self.values[p] *= rmax[sym.row_idx[p]] * rmax[c];
                }
            }
        }
    }

    /// Inertia from the block-diagonal factor (1x1 and 2x2 blocks).
    fn inertia(&self, scale: f64) -> Inertia {
        let SymbolicCholeskyRaw::Supernodal(s) = self.sym.symbolic.raw() else {
            unreachable!("the analysis forces the supernodal variant")
        };
        let mut diag = vec![0.0; self.subdiag.len()];
        for k in 0..s.n_supernodes() {
            let (start, end) = (s.supernode_begin()[k], s.supernode_end()[k]);
            let ncols = end - start;
            let nrows = s.nnz_per_super()[k] + ncols;
            let off = s.col_ptr_for_val()[k];
            for j in 0..ncols {
                diag[start + j] = self.l_values[off + j * nrows + j];
            }
        }
        crate::linsolve_dense::block_inertia(diag.len(), |k| diag[k], |k| self.subdiag[k], scale)
    }
}

impl LinearSolver for SparseLblt {
    fn factor(&mut self, sys: &KktSystem, dw: f64, dc: f64) -> (Inertia, Inertia) {
        let target = (self.sym.n, self.sym.m, 0);
        self.assemble(sys, dw, dc);
        let scale = self.values.iter().fold(1.0f64, |a, v| a.max(v.abs()));
        if self.values.iter().any(|v| !v.is_finite()) {
            self.ok = false;
            return ((0, 0, target.0 + target.1), target);
        }
        let sym = &*self.sym;
        let dim = sym.n + sym.m;
        let a = SparseColMatRef::new(
            SymbolicSparseColMatRef::new_checked(dim, dim, &sym.col_ptr, None, &sym.row_idx),
            &self.values,
        );
        let params = Default::default();
        let mut mem = MemBuffer::new(
            sym.symbolic
                .factorize_numeric_intranode_lblt_scratch::<f64>(Par::Seq, params),
        );
        sym.symbolic.factorize_numeric_intranode_lblt(
            &mut self.l_values,
            &mut self.subdiag,
            &mut self.perm_fwd,
            &mut self.perm_inv,
            a,
            Side::Lower,
            Par::Seq,
            MemStack::new(&mut mem),
            params,
        );
        let inertia = self.inertia(scale);
        self.ok = inertia.2 == 0;
        (inertia, target)
    }

    fn solve_once(
        &self,
        sys: &KktSystem,
        r_w: &[f64],
        r_l: &[f64],
    ) -> Option<(Vec<f64>, Vec<f64>)> {
        if !self.ok {
            return None;
        }
        let sym = &*self.sym;
        let (n, m) = (sym.n, sym.m);
        let (rhs_x, q) = sys.reduced_rhs(r_w, r_l);
        let mut rhs: Vec<f64> = rhs_x
            .iter()
            .chain(&q)
            .zip(&self.scale)
            .map(|(v, d)| -v * d)
            .collect();
        let lblt = faer::sparse::linalg::cholesky::IntranodeLbltRef::new(
            &sym.symbolic,
            &self.l_values,
            &self.subdiag,
            faer::perm::PermRef::new_checked(&self.perm_fwd, &self.perm_inv, n + m),
        );
        let mut mem = MemBuffer::new(sym.symbolic.solve_in_place_scratch::<f64>(1, Par::Seq));
        lblt.solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(&mut rhs, n + m, 1),
            Par::Seq,
            MemStack::new(&mut mem),
        );
        rhs.iter_mut().zip(&self.scale).for_each(|(v, d)| *v *= d);
        if rhs.iter().any(|v| !v.is_finite()) {
            return None;
        }
        Some(sys.expand(&rhs[..n], &rhs[n..], r_w, &q))
    }
}
