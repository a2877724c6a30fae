//! Is a mass matrix regular? D(q) is the Hessian of the kinetic energy in q̇,
//! so it is symmetric positive semidefinite, and regular exactly when it is
//! positive definite. The check is a Cholesky factorisation with diagonal
//! pivoting of the *scaled* matrix `S D S`, `S = diag(D_ii)^(-1/2)` (unit
//! diagonal), with a relative pivot threshold.
//!
//! Why not the determinant: for an n-link chain `det D / Π D_ii` falls
//! geometrically with n (a regular 12-link chain is below 1e-10), so a
//! threshold on it calls long chains singular. The scaled pivots fall only
//! with the conditioning of D, and a coordinate that moves no mass of its own
//! gives a pivot at round-off level (≈ 1e-16), far below the threshold.

/// Smallest accepted pivot of the unit-diagonal matrix `S D S`.
pub const PIVOT_TOL: f64 = 1e-11;

/// The outcome of [`check_spd`].
#[derive(Debug, Clone, PartialEq)]
pub enum Regularity {
    /// Positive definite; the smallest scaled pivot.
    Regular {
        /// Smallest pivot of `S D S`.
        min_pivot: f64,
    },
    /// Not positive definite: the coordinates (indices) whose motion the
    /// others cannot give mass to — a zero diagonal, or the pivots left when
    /// the largest remaining one fell below [`PIVOT_TOL`].
    Singular {
        /// Indices of the dependent coordinates.
        coords: Vec<usize>,
        /// The largest pivot left at that point.
        pivot: f64,
    },
    /// An entry is not finite.
    NotFinite,
}

/// Scaled, diagonally pivoted Cholesky of the symmetric `n × n` matrix `a`
/// (row-major).
pub fn check_spd(a: &[f64], n: usize) -> Regularity {
    if a.len() != n * n || a.iter().any(|v| !v.is_finite()) {
        return Regularity::NotFinite;
    }
    let scale_ref = (0..n).map(|i| a[i * n + i].abs()).fold(0.0, f64::max);
    let zero: Vec<usize> = (0..n)
        .filter(|&i| a[i * n + i] <= 1e-14 * scale_ref)
        .collect();
    if !zero.is_empty() || scale_ref == 0.0 {
        let coords = if scale_ref == 0.0 {
            (0..n).collect()
        } else {
            zero
        };
        return Regularity::Singular { coords, pivot: 0.0 };
    }
    let s: Vec<f64> = (0..n).map(|i| 1.0 / a[i * n + i].sqrt()).collect();
    let mut m: Vec<f64> = (0..n * n).map(|k| a[k] * s[k / n] * s[k % n]).collect();
    let mut order: Vec<usize> = (0..n).collect();
    let mut min_pivot = f64::INFINITY;
    for k in 0..n {
        // The remaining diagonal's largest entry is the pivot.
        let (p, &best) = order[k..]
            .iter()
            .enumerate()
            .max_by(|x, y| m[*x.1 * n + *x.1].total_cmp(&m[*y.1 * n + *y.1]))
            .expect("k < n");
        let pivot = m[best * n + best];
        if pivot < PIVOT_TOL {
            let mut coords = order[k..].to_vec();
            coords.sort_unstable();
            return Regularity::Singular { coords, pivot };
        }
        min_pivot = min_pivot.min(pivot);
        order.swap(k, k + p);
        // Eliminate `best` from the remaining rows and columns.
        let col: Vec<f64> = order[k + 1..].iter().map(|&i| m[i * n + best]).collect();
        for (x, &i) in order[k + 1..].iter().enumerate() {
            for (y, &j) in order[k + 1..].iter().enumerate() {
                m[i * n + j] -= col[x] * col[y] / pivot;
            }
        }
    }
    Regularity::Regular { min_pivot }
}

/// What a [`Regularity::Singular`] means in the model's terms, for both the
/// derivation's and the run-time check's message.
pub fn dependent(names: &[String], coords: &[usize]) -> String {
    match coords {
        [one] => format!(
            "coordinate {} moves no mass or inertia of its own",
            names[*one]
        ),
        many => format!(
            "coordinates {} move no mass or inertia of their own (some combination of them \
             moves nothing)",
            many.iter()
                .map(|&i| names[i].as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// The run-time form of the check, on a model whose parameters may have been
/// changed since its file was checked (`--set`, a config's `[model]`, a
/// stage file): `D(q)` at five scattered configurations must be positive
/// definite at one of them. The error names the coordinates that move no
/// mass of their own, in the model's terms.
pub fn check_model<M: crate::runtime::Model>(m: &M) -> Result<(), String> {
    let n = m.dof();
    let names = m.coordinates();
    let mut last = None;
    for k in 0..5 {
        let q = super::probe_configuration(n, k);
        match check_spd(&m.mass_matrix::<f64>(&q), n) {
            Regularity::Regular { .. } => return Ok(()),
            Regularity::NotFinite => last = Some("it is not finite".to_string()),
            Regularity::Singular { coords, .. } => last = Some(dependent(&names, &coords)),
        }
    }
    Err(format!(
        "singular mass matrix of `{}`: {}",
        m.name(),
        last.unwrap_or_default()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// D of a planar chain of `n` links of length 1 hanging from a pin,
    /// relative angles `q`, a point mass `mass[k]` at the end of link k and
    /// rotational inertia `inertia[k]` about it: `D = Σ m_k J_kᵀ J_k + Σ I_k a_kᵀ a_k`,
    /// with `J_k` the Jacobian of mass k's position and `a_k` that of link
    /// k's absolute angle (built here from the kinematics, not derived).
    fn chain_mass_matrix(q: &[f64], mass: &[f64], inertia: &[f64]) -> Vec<f64> {
        let n = q.len();
        let mut d = vec![0.0; n * n];
        let abs: Vec<f64> = q
            .iter()
            .scan(0.0, |s, v| {
                *s += v;
                Some(*s)
            })
            .collect();
        for k in 0..n {
            // d(position of mass k)/dq_j = Σ_{l = j..=k} d/dθ_l, θ_l = Σ_{i ≤ l} q_i.
            let mut jx = vec![0.0; n];
            let mut jy = vec![0.0; n];
            for j in 0..=k {
                for a in &abs[j..=k] {
                    jx[j] += a.cos();
                    jy[j] -= a.sin();
                }
            }
            for i in 0..n {
                for j in 0..n {
                    d[i * n + j] += mass[k] * (jx[i] * jx[j] + jy[i] * jy[j]);
                    // Link k's absolute angle moves with q_0 … q_k.
                    if i <= k && j <= k {
                        d[i * n + j] += inertia[k];
                    }
                }
            }
        }
        d
    }

    fn probe(n: usize) -> Vec<f64> {
        (0..n).map(|i| 0.37 - 0.83 * i as f64).collect()
    }

    #[test]
    fn long_regular_chains_are_regular_though_their_determinant_ratio_is_tiny() {
        for n in [2, 5, 12, 16, 24] {
            let d = chain_mass_matrix(&probe(n), &vec![1.0; n], &vec![0.0; n]);
            let mut a = d.clone();
            let det = crate::numeric::det_f64(&mut a, n);
            let diag: f64 = (0..n).map(|i| d[i * n + i]).product();
            match check_spd(&d, n) {
                Regularity::Regular { min_pivot } => {
                    assert!(min_pivot > PIVOT_TOL, "n = {n}: {min_pivot}")
                }
                other => panic!("n = {n}: {other:?} (det/Π diag = {:e})", det / diag),
            }
            if n >= 12 {
                // The old test (det > 1e-10 Π D_ii) calls these singular.
                assert!(det.abs() < 1e-10 * diag, "n = {n}: {:e}", det / diag);
            }
        }
    }

    #[test]
    fn a_massless_link_is_singular_and_named() {
        // The last link of 12 carries nothing: its angle moves no mass.
        let n = 12;
        let mut mass = vec![1.0; n];
        mass[n - 1] = 0.0;
        let d = chain_mass_matrix(&probe(n), &mass, &vec![0.0; n]);
        assert_eq!(
            check_spd(&d, n),
            Regularity::Singular {
                coords: vec![n - 1],
                pivot: 0.0
            }
        );
        // A massless middle link with a point mass only at the tip: every
        // coordinate still moves the tip, but two coordinates cannot be
        // told apart by one point's two directions: rank 2 < 3.
        let d = chain_mass_matrix(&[0.3, -0.4, 0.5], &[0.0, 0.0, 1.0], &[0.0; 3]);
        match check_spd(&d, 3) {
            Regularity::Singular { coords, pivot } => {
                assert_eq!(coords.len(), 1, "{coords:?}");
                assert!(pivot < 1e-12, "{pivot}");
            }
            other => panic!("{other:?}"),
        }
        // With an inertia on the middle link it is regular again.
        let d = chain_mass_matrix(&[0.3, -0.4, 0.5], &[0.0, 0.0, 1.0], &[0.0, 0.1, 0.0]);
        assert!(matches!(check_spd(&d, 3), Regularity::Regular { .. }));
    }

    #[test]
    fn non_finite_and_zero_matrices() {
        assert_eq!(check_spd(&[f64::NAN], 1), Regularity::NotFinite);
        assert_eq!(
            check_spd(&[0.0; 4], 2),
            Regularity::Singular {
                coords: vec![0, 1],
                pivot: 0.0
            }
        );
        assert!(matches!(
            check_spd(&[1.0, 1.0, 1.0, 1.0], 2),
            Regularity::Singular { .. }
        ));
    }
}
