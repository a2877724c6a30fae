//! Second-order check of a solution: is the KKT point a local minimiser?
//!
//! At `x` with multipliers `λ` (convention `∇f + Jᵀλ - z_L + z_U = 0`) the
//! active set is every bound and constraint row within `tol · max(1, |b|)`
//! of its bound. With `A` the active gradients (rows of `J`, unit vectors for
//! bounds) and `Z` an orthonormal basis of the null space of `A`, the reduced
//! Hessian is `Zᵀ W Z` with `W = ∇²f + Σ λ_i ∇²g_i`. Second-order sufficiency
//! holds when it is positive definite and every active multiplier is nonzero
//! (strict complementarity, so the critical cone is that null space); a
//! negative eigenvalue means a direction of negative curvature inside the
//! active constraints: a saddle point, not a minimiser.

use nalgebra::{DMatrix, SymmetricEigen};
use solver::{Nlp, Solution};

/// What [`analyse`] found at a solution.
#[derive(Debug)]
pub struct SecondOrder {
    /// Active bounds and rows, as text (`x3 >= 0`, `g2 <= 8`).
    pub active: Vec<String>,
    /// Active ones whose multiplier is below `1e-6` in magnitude
    /// (degenerate: the critical cone is larger than the null space).
    pub weak: Vec<String>,
    /// Eigenvalues of the reduced Hessian, ascending (empty when the
    /// active gradients span the whole space: a vertex).
    pub eigenvalues: Vec<f64>,
    /// Rank of the active gradients.
    pub rank: usize,
}

impl SecondOrder {
    /// Reduced Hessian positive definite (or a vertex) and no weakly active
    /// constraint: a strict local minimiser.
    pub fn is_strict_minimiser(&self) -> bool {
        self.weak.is_empty() && self.eigenvalues.iter().all(|&e| e > 1e-8)
    }
    /// Negative curvature inside the active constraints.
    pub fn is_saddle(&self) -> bool {
        self.eigenvalues.iter().any(|&e| e < -1e-8)
    }
    /// One line: classification, active set, eigenvalues.
    pub fn describe(&self) -> String {
        let kind = if self.is_saddle() {
            "SADDLE (negative reduced curvature)"
        } else if self.is_strict_minimiser() {
            "strict local minimiser"
        } else {
            "degenerate KKT point (weak activity or zero curvature)"
        };
        let eig: Vec<String> = self
            .eigenvalues
            .iter()
            .map(|e| format!("{e:.3e}"))
            .collect();
        format!(
            "{kind}; active [{}] (rank {}), weakly active [{}], reduced Hessian eigenvalues [{}]",
            self.active.join(", "),
            self.rank,
            self.weak.join(", "),
            eig.join(", ")
        )
    }
}

/// Classify the point `sol` of `nlp` (see the module docs); `tol` decides
/// activity (relative to `max(1, |bound|)`).
pub fn analyse(nlp: &dyn Nlp, sol: &Solution, tol: f64) -> SecondOrder {
    let (n, m) = (nlp.n_vars(), nlp.n_cons());
    let x = &sol.x;
    let (xl, xu) = nlp.var_bounds();
    let (gl, gu) = nlp.con_bounds();
    let mut g = vec![0.0; m];
    nlp.eval_g(x, &mut g).expect("g at the solution");
    let structure = nlp.jacobian_structure();
    let mut vals = vec![0.0; structure.len()];
    nlp.eval_jac_g(x, &mut vals).expect("J at the solution");
    let mut jac = DMatrix::<f64>::zeros(m, n);
    for (&(i, j), v) in structure.iter().zip(&vals) {
        jac[(i, j)] += v;
    }
    let near = |v: f64, b: f64| b.is_finite() && (v - b).abs() <= tol * b.abs().max(1.0);
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let (mut active, mut weak) = (Vec::new(), Vec::new());
    let mut push = |row: Vec<f64>, name: String, mult: f64, weak: &mut Vec<String>| {
        if mult.abs() < 1e-6 {
            weak.push(name.clone());
        }
        active.push(name);
        rows.push(row);
    };
    for j in 0..n {
        let unit = |j: usize| {
            (0..n)
                .map(|k| f64::from(u8::from(k == j)))
                .collect::<Vec<_>>()
        };
        if near(x[j], xl[j]) {
            push(
                unit(j),
                format!("x{} >= {}", j + 1, xl[j]),
                sol.z_l[j],
                &mut weak,
            );
        } else if near(x[j], xu[j]) {
            push(
                unit(j),
                format!("x{} <= {}", j + 1, xu[j]),
                sol.z_u[j],
                &mut weak,
            );
        }
    }
    for i in 0..m {
        let row: Vec<f64> = (0..n).map(|j| jac[(i, j)]).collect();
        if gl[i] == gu[i] {
            push(row, format!("g{} = {}", i + 1, gl[i]), 1.0, &mut weak);
        } else if near(g[i], gl[i]) {
            push(
                row,
                format!("g{} >= {}", i + 1, gl[i]),
                sol.lambda[i],
                &mut weak,
            );
        } else if near(g[i], gu[i]) {
            push(
                row,
                format!("g{} <= {}", i + 1, gu[i]),
                sol.lambda[i],
                &mut weak,
            );
        }
    }
    // Null space of A from the eigenvectors of AᵀA with (relatively) zero
    // eigenvalue.
    let a = DMatrix::from_fn(rows.len(), n, |r, c| rows[r][c]);
    let ata = a.transpose() * &a;
    let eig = SymmetricEigen::new(ata);
    let scale = eig.eigenvalues.iter().fold(1.0f64, |s, &e| s.max(e.abs()));
    let null: Vec<usize> = (0..n)
        .filter(|&k| eig.eigenvalues[k].abs() <= 1e-10 * scale)
        .collect();
    let rank = n - null.len();
    let z = DMatrix::from_fn(n, null.len(), |r, c| eig.eigenvectors[(r, null[c])]);
    let hs = nlp.hessian_structure();
    let mut hv = vec![0.0; hs.len()];
    nlp.eval_hess_lag(x, 1.0, &sol.lambda, &mut hv)
        .expect("Hessian at the solution");
    let mut w = DMatrix::<f64>::zeros(n, n);
    for (&(r, c), v) in hs.iter().zip(&hv) {
        w[(r, c)] += v;
        if r != c {
            w[(c, r)] += v;
        }
    }
    let reduced = z.transpose() * w * &z;
    let mut eigenvalues: Vec<f64> = if null.is_empty() {
        Vec::new()
    } else {
        SymmetricEigen::new(reduced)
            .eigenvalues
            .iter()
            .copied()
            .collect()
    };
    eigenvalues.sort_by(f64::total_cmp);
    SecondOrder {
        active,
        weak,
        eigenvalues,
        rank,
    }
}
