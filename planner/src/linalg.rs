//! A dense linear solve generic over num-dual scalars (Gaussian elimination
//! with partial pivoting on the real parts), for the small systems of the
//! planner: the 6×6 impact system of the reference model.

use model_dsl::runtime::Scalar;

/// Solve `A x = b` for a row-major `n × n` matrix `a`. Returns `None` when a
/// pivot is (numerically) zero.
pub fn solve<D: Scalar>(n: usize, mut a: Vec<D>, mut b: Vec<D>) -> Option<Vec<D>> {
    debug_assert_eq!(a.len(), n * n);
    debug_assert_eq!(b.len(), n);
    let scale = a.iter().map(|v| v.re().abs()).fold(0.0, f64::max).max(1.0);
    for col in 0..n {
        let (piv, best) = (col..n)
            .map(|r| (r, a[r * n + col].re().abs()))
            .fold((col, -1.0), |acc, x| if x.1 > acc.1 { x } else { acc });
        if best.is_nan() || best <= 1e-14 * scale {
            return None;
        }
        if piv != col {
            for k in 0..n {
                a.swap(piv * n + k, col * n + k);
            }
            b.swap(piv, col);
        }
        let inv = a[col * n + col].recip();
        for r in col + 1..n {
            let f = a[r * n + col] * inv;
            if f.re() == 0.0 {
                continue;
            }
            for k in col..n {
                let v = a[col * n + k];
                a[r * n + k] -= f * v;
            }
            let v = b[col];
            b[r] -= f * v;
        }
    }
    let mut x = b;
    for r in (0..n).rev() {
        let mut s = x[r];
        for k in r + 1..n {
            s -= a[r * n + k] * x[k];
        }
        x[r] = s / a[r * n + r];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual64;

    #[test]
    fn solves_with_pivoting_and_propagates_derivatives() {
        // A(p) = [[0, 1], [2, p]], b = [1, 3]: x = [(3 - p)/2, 1]
        let p = Dual64::from(0.5).derivative();
        let a = vec![Dual64::from(0.0), Dual64::from(1.0), Dual64::from(2.0), p];
        let b = vec![Dual64::from(1.0), Dual64::from(3.0)];
        let x = solve(2, a, b).unwrap();
        assert!((x[0].re - 1.25).abs() < 1e-15);
        assert!((x[0].eps + 0.5).abs() < 1e-15);
        assert!((x[1].re - 1.0).abs() < 1e-15);
    }

    #[test]
    fn singular_is_none() {
        let a = vec![1.0, 2.0, 2.0, 4.0];
        assert!(solve(2, a, vec![1.0, 1.0]).is_none());
    }
}
