//! Small dense linear algebra in generic scalar arithmetic, and the numeric assembly of
//! the impact map shared by the interpreter and the generated code.
//!
//! Solving in `D` arithmetic (Gaussian elimination, pivots chosen on the real part) is
//! exact for automatic differentiation: num-dual propagates derivatives through every
//! operation.

use crate::runtime::{Impact, ModelError, Scalar};

/// Determinant of an `n×n` row-major matrix (destroys `a`).
pub fn det_f64(a: &mut [f64], n: usize) -> f64 {
    let mut det = 1.0;
    for c in 0..n {
        let p = (c..n)
            .max_by(|&i, &j| a[i * n + c].abs().total_cmp(&a[j * n + c].abs()))
            .unwrap_or(c);
        if a[p * n + c] == 0.0 {
            return 0.0;
        }
        if p != c {
            for k in 0..n {
                a.swap(p * n + k, c * n + k);
            }
            det = -det;
        }
        det *= a[c * n + c];
        for r in c + 1..n {
            let f = a[r * n + c] / a[c * n + c];
            for k in c..n {
                a[r * n + k] -= f * a[c * n + k];
            }
        }
    }
    det
}

/// Solve `A x = b` in place (`b` becomes `x`); `A` is `n×n` row-major and is destroyed.
/// `what` names the system in the error when it is singular.
pub fn solve<D: Scalar>(a: &mut [D], b: &mut [D], n: usize, what: &str) -> Result<(), ModelError> {
    let scale = a.iter().map(|v| v.re().abs()).fold(0.0, f64::max);
    for c in 0..n {
        let p = (c..n)
            .max_by(|&i, &j| a[i * n + c].re().abs().total_cmp(&a[j * n + c].re().abs()))
            .unwrap_or(c);
        let piv = a[p * n + c].re().abs();
        if piv.is_nan() || piv <= 1e-13 * scale {
            return Err(ModelError::Singular {
                what: what.to_string(),
            });
        }
        if p != c {
            for k in 0..n {
                a.swap(p * n + k, c * n + k);
            }
            b.swap(p, c);
        }
        for r in c + 1..n {
            let f = a[r * n + c] / a[c * n + c];
            for k in c..n {
                let v = a[c * n + k];
                a[r * n + k] -= f * v;
            }
            let v = b[c];
            b[r] -= f * v;
        }
    }
    for c in (0..n).rev() {
        let mut s = b[c];
        for k in c + 1..n {
            s -= a[c * n + k] * b[k];
        }
        b[c] = s / a[c * n + c];
    }
    Ok(())
}

/// Check a slice length.
pub fn check_len<T>(what: &str, v: &[T], expected: usize) -> Result<(), ModelError> {
    if v.len() == expected {
        Ok(())
    } else {
        Err(ModelError::Arity {
            what: what.to_string(),
            expected,
            got: v.len(),
        })
    }
}

/// The impact map from its parts at a pre-impact state (see `derive::impact`):
/// `ext_mass` is `D_e(q)` ((n+2)², order `(q, z)`), `jac` the contact Jacobian (2×n),
/// `q_plus` the relabelled coordinates, `relabel_jac` `∂R/∂q` (n×n), `dq` the pre-impact
/// velocities.
pub fn impact_from_parts<D: Scalar>(
    n: usize,
    ext_mass: &[D],
    jac: &[D],
    q_plus: Vec<D>,
    relabel_jac: &[D],
    dq: &[D],
) -> Result<Impact<D>, ModelError> {
    let ne = n + 2;
    let zero = D::from(0.0);
    // T = [I; −J], (n+2)×n.
    let t = |r: usize, c: usize| -> D {
        if r < n {
            if r == c { D::from(1.0) } else { zero }
        } else {
            -jac[(r - n) * n + c]
        }
    };
    // D_e T, (n+2)×n.
    let mut det_ = vec![zero; ne * n];
    for r in 0..ne {
        for c in 0..n {
            let mut s = zero;
            for k in 0..ne {
                s += ext_mass[r * ne + k] * t(k, c);
            }
            det_[r * n + c] = s;
        }
    }
    // M_s = Tᵀ D_e T; rhs = Tᵀ D_e [q̇⁻; 0].
    let mut ms = vec![zero; n * n];
    let mut rhs = vec![zero; n];
    for i in 0..n {
        for c in 0..n {
            let mut s = zero;
            for k in 0..ne {
                s += t(k, i) * det_[k * n + c];
            }
            ms[i * n + c] = s;
        }
        let mut s = zero;
        for k in 0..ne {
            let mut dk = zero;
            for j in 0..n {
                dk += ext_mass[k * ne + j] * dq[j];
            }
            s += t(k, i) * dk;
        }
        rhs[i] = s;
    }
    solve(
        &mut ms,
        &mut rhs,
        n,
        "impact system (mass matrix pinned at the landing foot)",
    )?;
    let dqp = rhs;
    // Trailing (old stance) foot: ż⁺ = −J q̇⁺.
    let mut zdot = [zero; 2];
    for (k, zk) in zdot.iter_mut().enumerate() {
        for j in 0..n {
            *zk -= jac[k * n + j] * dqp[j];
        }
    }
    // F = (D_e (q̇_e⁺ − q̇_e⁻))_z.
    let mut jump = vec![zero; ne];
    for j in 0..n {
        jump[j] = dqp[j] - dq[j];
    }
    jump[n] = zdot[0];
    jump[n + 1] = zdot[1];
    let mut impulse = [zero; 2];
    for (k, fk) in impulse.iter_mut().enumerate() {
        for j in 0..ne {
            *fk += ext_mass[(n + k) * ne + j] * jump[j];
        }
    }
    let mut dq_plus = vec![zero; n];
    for i in 0..n {
        for j in 0..n {
            dq_plus[i] += relabel_jac[i * n + j] * dqp[j];
        }
    }
    Ok(Impact {
        q_plus,
        dq_plus,
        impulse,
        trailing_foot_velocity: zdot,
    })
}

/// The impact map in closed form (used by generated code when `det M_s` does not depend
/// on `q`): `dq⁺ = P dq⁻` (relabelled), impulse `Φ dq⁻`, trailing-foot velocity `Ψ dq⁻`;
/// `det` is `det M_s`, checked for singularity. `p` is `n×n`, `phi` and `psi` are `2×n`.
pub fn impact_closed_form<D: Scalar>(
    q_plus: Vec<D>,
    det: D,
    p: &[D],
    phi: &[D],
    psi: &[D],
    dq: &[D],
) -> Result<Impact<D>, ModelError> {
    let n = dq.len();
    if det.re() == 0.0 || !det.re().is_finite() {
        return Err(ModelError::Singular {
            what: "impact system (mass matrix pinned at the landing foot)".into(),
        });
    }
    let row = |m: &[D], i: usize| {
        let mut s = D::from(0.0);
        for j in 0..n {
            s += m[i * n + j] * dq[j];
        }
        s
    };
    Ok(Impact {
        q_plus,
        dq_plus: (0..n).map(|i| row(p, i)).collect(),
        impulse: [row(phi, 0), row(phi, 1)],
        trailing_foot_velocity: [row(psi, 0), row(psi, 1)],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual64;

    #[test]
    fn solve_with_pivoting_and_duals() {
        // [0 2; 1 1] x = [2; 3] needs a row swap; x = [2, 1].
        let mut a = vec![0.0, 2.0, 1.0, 1.0];
        let mut b = vec![2.0, 3.0];
        solve(&mut a, &mut b, 2, "t").unwrap();
        assert_eq!(b, vec![2.0, 1.0]);
        // d/dt of the solution of [t 1; 1 1] x = [1; 0] at t = 2: x = [1/(t-1), -1/(t-1)].
        let t = Dual64::from(2.0).derivative();
        let one = Dual64::from(1.0);
        let mut a = vec![t, one, one, one];
        let mut b = vec![one, Dual64::from(0.0)];
        solve(&mut a, &mut b, 2, "t").unwrap();
        assert!((b[0].re - 1.0).abs() < 1e-15 && (b[0].eps + 1.0).abs() < 1e-15);
        let mut s = vec![1.0, 2.0, 2.0, 4.0];
        let mut r = vec![1.0, 1.0];
        assert!(matches!(
            solve(&mut s, &mut r, 2, "t"),
            Err(ModelError::Singular { .. })
        ));
        assert_eq!(det_f64(&mut [1.0, 2.0, 3.0, 4.0], 2), -2.0);
    }
}
