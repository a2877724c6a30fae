//! Clamped uniform quintic B-splines on normalised time `s ∈ [0, 1]`: the
//! alternative trajectory basis (`[basis] kind = "bspline"`).
//!
//! ```text
//! y(s) = Σ_i c_i B_i(s),   i = 0 … m + 4,   m = spline_segments
//! knots: 0 (×6), 1/m, 2/m, …, (m−1)/m, 1 (×6)
//! ```
//! Degree 5 gives `C⁴` (the flat inverse needs `y … y⁽⁴⁾`). Each `B_i` is
//! non-negative, they sum to one and at most six are non-zero at any `s`,
//! so a coefficient moves the curve only locally and by at most its own
//! change: the Jacobian of the trajectory with respect to `c` is banded and
//! O(1), unlike the seed family's global harmonics. The node data are not
//! built in (as the seed family's Hermite part does): they are equality rows
//! of the NLP (see `problem.rs`).
//!
//! Values and derivatives come from the Cox–de Boor recurrence in the form
//! of Piegl & Tiller, *The NURBS Book*, algorithm A2.3, generic over the
//! scalar because `s` may depend on decision variables (`s = s_r σ`, the
//! points around `s_m`). The knot differences are plain `f64`.

use crate::linalg;
use model_dsl::runtime::Scalar;

/// Polynomial degree of the basis.
pub const DEGREE: usize = 5;
/// Highest derivative evaluated (`y⁽⁴⁾`).
pub const MAX_DERIVATIVE: usize = 4;

const P: usize = DEGREE;
const ND: usize = MAX_DERIVATIVE;

/// The basis: clamped uniform knots for `segments` equal segments.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SplineBasis {
    segments: usize,
}

/// Values and `s`-derivatives of the basis functions that are non-zero at
/// one point: `d[k][j] = dᵏ/dsᵏ B_{first + j}(s)`, `j = 0 … 5`.
#[derive(Clone, Copy, Debug)]
pub struct LocalBasis<D> {
    /// Index of the first non-zero basis function.
    pub first: usize,
    /// `d[k][j]`, `k = 0 … 4`.
    pub d: [[D; P + 1]; ND + 1],
}

impl SplineBasis {
    /// `segments ≥ 1` equal segments on `[0, 1]`.
    pub fn new(segments: usize) -> Self {
        assert!(segments >= 1, "a spline needs at least one segment");
        Self { segments }
    }

    /// Number of segments `m`.
    pub fn segments(&self) -> usize {
        self.segments
    }

    /// Number of basis functions (coefficients), `m + 5`.
    pub fn len(&self) -> usize {
        self.segments + P
    }

    /// Never empty (at least 6 functions); for clippy's `len` convention.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Knot `i` of the clamped knot vector (`0 ≤ i ≤ m + 10`).
    pub fn knot(&self, i: usize) -> f64 {
        let m = self.segments as f64;
        (i.saturating_sub(P).min(self.segments)) as f64 / m
    }

    /// The knot span `[knot(i), knot(i + 1))` holding `s` (the last span
    /// for `s ≥ 1`, the first for `s < 0`).
    fn span(&self, s: f64) -> usize {
        let k = (s * self.segments as f64).floor();
        let k = if k.is_nan() {
            0
        } else {
            (k.max(0.0) as usize).min(self.segments - 1)
        };
        k + P
    }

    /// Values and derivatives up to order 4 of the six basis functions
    /// non-zero at `s` (the span is chosen from `s`'s real part).
    pub fn local<D: Scalar>(&self, s: D) -> LocalBasis<D> {
        let i = self.span(s.re());
        let zero = D::from(0.0);
        // ndu: upper triangle (incl. diagonal) the basis functions of each
        // degree, lower triangle the knot differences (f64, kept apart).
        let mut ndu = [[zero; P + 1]; P + 1];
        let mut kd = [[0.0f64; P + 1]; P + 1];
        let mut left = [zero; P + 1];
        let mut right = [zero; P + 1];
        ndu[0][0] = D::from(1.0);
        for j in 1..=P {
            left[j] = s - self.knot(i + 1 - j);
            right[j] = -s + self.knot(i + j);
            let mut saved = zero;
            for r in 0..j {
                // right[r+1] + left[j-r], without `s`.
                kd[j][r] = self.knot(i + r + 1) - self.knot(i + 1 + r - j);
                let temp = ndu[r][j - 1] * (1.0 / kd[j][r]);
                ndu[r][j] = saved + right[r + 1] * temp;
                saved = left[j - r] * temp;
            }
            ndu[j][j] = saved;
        }
        let mut d = [[zero; P + 1]; ND + 1];
        for (j, dj) in d[0].iter_mut().enumerate() {
            *dj = ndu[j][P];
        }
        // Derivatives: a[·][·] are knot-only (f64) coefficients.
        for r in 0..=P {
            let (mut s1, mut s2) = (0, 1);
            let mut a = [[0.0f64; P + 1]; 2];
            a[0][0] = 1.0;
            for k in 1..=ND {
                let mut acc = zero;
                let rk = r as isize - k as isize;
                let pk = P - k;
                if r >= k {
                    let rk = rk as usize;
                    a[s2][0] = a[s1][0] / kd[pk + 1][rk];
                    acc += ndu[rk][pk] * a[s2][0];
                }
                let j1 = if rk >= -1 { 1 } else { (-rk) as usize };
                let j2 = if r as isize - 1 <= pk as isize {
                    k - 1
                } else {
                    P - r
                };
                for j in j1..=j2 {
                    let idx = (rk + j as isize) as usize;
                    a[s2][j] = (a[s1][j] - a[s1][j - 1]) / kd[pk + 1][idx];
                    acc += ndu[idx][pk] * a[s2][j];
                }
                if r <= pk {
                    a[s2][k] = -a[s1][k - 1] / kd[pk + 1][r];
                    acc += ndu[r][pk] * a[s2][k];
                }
                d[k][r] = acc;
                std::mem::swap(&mut s1, &mut s2);
            }
        }
        let mut f = P as f64;
        for (k, dk) in d.iter_mut().enumerate().skip(1) {
            for v in dk.iter_mut() {
                *v *= f;
            }
            f *= (P - k) as f64;
        }
        LocalBasis { first: i - P, d }
    }

    /// `[y, y', y'', y''', y'''']` (`s`-derivatives) of `Σ c_i B_i` at `s`.
    pub fn eval<D: Scalar>(&self, c: &[D], s: D) -> [D; ND + 1] {
        let b = self.local(s);
        std::array::from_fn(|k| {
            let mut acc = D::from(0.0);
            for j in 0..=P {
                acc += c[b.first + j] * b.d[k][j];
            }
            acc
        })
    }

    /// Least-squares coefficients of the curve `f(s) = [y, y', …, y'''']`
    /// (`s`-derivatives): values and derivatives up to order 4 at 16 points
    /// per segment, order `k` weighted by `hᵏ`, `h = 1/m` the segment length
    /// (each basis function's `hᵏ`-scaled derivatives are O(1), so all orders
    /// count alike and the normal equations stay well conditioned), subject
    /// to `f`'s orders 0–3 holding exactly at each of `exact` (the node
    /// conditions; a KKT system). `None` if that system is singular (too
    /// few segments for the conditions).
    pub fn fit(&self, f: impl Fn(f64) -> [f64; ND + 1], exact: &[f64]) -> Option<Vec<f64>> {
        let n = self.len();
        let nk = n + 4 * exact.len();
        let pts = 16 * self.segments;
        let h = 1.0 / self.segments as f64;
        let weights: [f64; ND + 1] = std::array::from_fn(|k| h.powi(k as i32));
        // [AᵀA Cᵀ; C 0] [c; λ] = [Aᵀb; d], row-major nk × nk.
        let mut kkt = vec![0.0; nk * nk];
        let mut rhs = vec![0.0; nk];
        for j in 0..=pts {
            let s = j as f64 / pts as f64;
            let (b, t) = (self.local(s), f(s));
            for k in 0..=ND {
                let w2 = weights[k] * weights[k];
                for i in 0..=P {
                    let (gi, bi) = (b.first + i, b.d[k][i]);
                    rhs[gi] += w2 * bi * t[k];
                    for l in 0..=P {
                        kkt[gi * nk + b.first + l] += w2 * bi * b.d[k][l];
                    }
                }
            }
        }
        for (e, &s) in exact.iter().enumerate() {
            let (b, t) = (self.local(s), f(s));
            for k in 0..4 {
                let row = n + 4 * e + k;
                rhs[row] = t[k];
                for i in 0..=P {
                    let gi = b.first + i;
                    // Scaled by h^k like the least-squares rows.
                    kkt[row * nk + gi] = b.d[k][i] * weights[k];
                    kkt[gi * nk + row] = b.d[k][i] * weights[k];
                }
                rhs[row] *= weights[k];
            }
        }
        let mut sol = linalg::solve(nk, kkt, rhs)?;
        sol.truncate(n);
        Some(sol)
    }
}

/// One B-spline trajectory, ready to evaluate (the counterpart of
/// [`crate::seed_basis::SeedTrajectory`]).
#[derive(Clone, Debug)]
pub struct SplineTrajectory<D> {
    period: D,
    s_m: D,
    basis: SplineBasis,
    coef: Vec<D>,
}

impl<D: Scalar> SplineTrajectory<D> {
    /// From the period `T`, the mid time `t_m` (only reported: the node
    /// conditions are rows of the NLP) and the coefficients `c` of `basis`.
    pub fn new(period: D, t_m: D, basis: SplineBasis, c: &[D]) -> Self {
        assert_eq!(c.len(), basis.len(), "one coefficient per basis function");
        Self {
            period,
            s_m: t_m / period,
            basis,
            coef: c.to_vec(),
        }
    }

    /// Step period `T`.
    pub fn period(&self) -> D {
        self.period
    }

    /// Normalised mid time `s_m = t_m / T`.
    pub fn s_mid(&self) -> D {
        self.s_m
    }

    /// `[y, ẏ, ÿ, y⁽³⁾, y⁽⁴⁾]` (time derivatives) at normalised time `s`:
    /// `y⁽ᵏ⁾ = T⁻ᵏ dᵏy/dsᵏ`.
    pub fn eval(&self, s: D) -> [D; 5] {
        crate::jet::to_time(self.basis.eval(&self.coef, s), self.period)
    }
}

impl<D: Scalar> SplineTrajectory<D> {
    /// `∂y⁽ᵏ⁾/∂c_i` at `s` (time derivatives, `k = 0 … 4`) for every
    /// coefficient: the basis functions' own derivatives times `T⁻ᵏ`, zero
    /// outside the six functions non-zero at `s`.
    pub fn coefficient_jets(&self, s: D) -> Vec<[D; 5]> {
        let l = self.basis.local(s);
        let mut out = vec![[D::from(0.0); 5]; self.basis.len()];
        for j in 0..=P {
            out[l.first + j] = crate::jet::to_time(std::array::from_fn(|k| l.d[k][j]), self.period);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn partition_of_unity_and_local_support() {
        let b = SplineBasis::new(12);
        assert_eq!(b.len(), 17);
        for j in 0..=997 {
            let s = j as f64 / 997.0;
            let l = b.local(s);
            let sum: f64 = l.d[0].iter().sum();
            assert!((sum - 1.0).abs() < 1e-14, "s={s}: Σ B = {sum}");
            assert!(l.d[0].iter().all(|&v| v >= -1e-15), "s={s}: {:?}", l.d[0]);
            // The derivatives of a constant vanish.
            for k in 1..=ND {
                let dsum: f64 = l.d[k].iter().sum();
                let scale = 12f64.powi(k as i32);
                assert!(dsum.abs() < 1e-10 * scale, "s={s} k={k}: {dsum}");
            }
            assert!(l.first + P < b.len());
        }
        // Clamped: B_0(0) = 1 and B_last(1) = 1.
        assert!((b.local(0.0f64).d[0][0] - 1.0).abs() < 1e-15);
        assert!((b.local(1.0f64).d[0][P] - 1.0).abs() < 1e-15);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let b = SplineBasis::new(9);
        let c: Vec<f64> = (0..b.len())
            .map(|i| (0.7 * i as f64).sin() + 0.1 * i as f64)
            .collect();
        let h = 1e-6;
        // Points inside spans (the pieces are polynomials: central
        // differences are exact up to rounding away from the knots).
        for s in [0.013, 0.2, 0.37, 0.5001, 0.64, 0.81, 0.987] {
            let (lo, mid, hi) = (b.eval(&c, s - h), b.eval(&c, s), b.eval(&c, s + h));
            for k in 0..ND {
                let fd = (hi[k] - lo[k]) / (2.0 * h);
                assert!(
                    (fd - mid[k + 1]).abs() < 1e-5 * (1.0 + mid[k + 1].abs()),
                    "s={s} k={k}: {fd} vs {}",
                    mid[k + 1]
                );
            }
        }
    }

    #[test]
    fn quintic_polynomials_are_reproduced_exactly() {
        // p(s) = Σ a_k s^k, degree 5, lies in the spline space: the fit
        // must reproduce it (and its derivatives) to rounding.
        let a = [0.3, -1.2, 2.5, 0.7, -3.1, 1.9];
        let p = |s: f64| -> [f64; 5] {
            let mut d = [0.0; 5];
            for (k, dk) in d.iter_mut().enumerate() {
                for (n, &an) in a.iter().enumerate().skip(k) {
                    let fall: f64 = (n - k + 1..=n).map(|v| v as f64).product();
                    *dk += an * fall * s.powi((n - k) as i32);
                }
            }
            d
        };
        for m in [1, 3, 12] {
            let b = SplineBasis::new(m);
            let c = b.fit(p, &[]).unwrap();
            for j in 0..=200 {
                let s = j as f64 / 200.0;
                let (got, want) = (b.eval(&c, s), p(s));
                for k in 0..=ND {
                    assert!(
                        (got[k] - want[k]).abs() < 1e-9 * (1.0 + want[k].abs()),
                        "m={m} s={s} k={k}: {} vs {}",
                        got[k],
                        want[k]
                    );
                }
            }
        }
    }

    #[test]
    fn constrained_fit_meets_the_node_conditions() {
        // A curve outside the space: the fit is not exact, but orders 0–3
        // hold at the nodes to rounding.
        let f = |s: f64| {
            let w = 7.0;
            let (sn, cs) = (w * s).sin_cos();
            [sn, w * cs, -w * w * sn, -w.powi(3) * cs, w.powi(4) * sn]
        };
        let b = SplineBasis::new(14);
        let nodes = [0.0, 0.37, 1.0];
        let c = b.fit(f, &nodes).unwrap();
        for &s in &nodes {
            let (got, want) = (b.eval(&c, s), f(s));
            for k in 0..4 {
                let scale = 7f64.powi(k as i32);
                assert!((got[k] - want[k]).abs() < 1e-9 * scale, "s={s} k={k}");
            }
        }
        let off = (b.eval(&c, 0.2)[4] - f(0.2)[4]).abs();
        assert!(off > 1e-8, "not an interpolant everywhere: {off}");
    }

    #[test]
    fn a_sixth_degree_term_is_not_reproduced() {
        // The test above can fail: s⁶ is not in the space.
        let b = SplineBasis::new(4);
        let c = b
            .fit(
                |s| {
                    [
                        s.powi(6),
                        6.0 * s.powi(5),
                        30.0 * s.powi(4),
                        120.0 * s.powi(3),
                        360.0 * s * s,
                    ]
                },
                &[],
            )
            .unwrap();
        let err = (0..=100)
            .map(|j| {
                let s = j as f64 / 100.0;
                (b.eval(&c, s)[4] - 360.0 * s * s).abs()
            })
            .fold(0.0, f64::max);
        assert!(err > 1e-3, "{err}");
    }

    #[test]
    fn dual_numbers_carry_the_derivative_in_s() {
        use num_dual::Dual64;
        let b = SplineBasis::new(7);
        let c: Vec<Dual64> = (0..b.len())
            .map(|i| Dual64::from((1.3 * i as f64).cos()))
            .collect();
        let s = Dual64::new(0.42, 1.0);
        let y = b.eval(&c, s);
        for k in 0..ND {
            assert!(
                (y[k].eps - y[k + 1].re).abs() < 1e-12 * (1.0 + y[k + 1].re.abs()),
                "k={k}"
            );
        }
    }

    #[test]
    fn trajectory_gives_time_derivatives() {
        let b = SplineBasis::new(5);
        let c: Vec<f64> = (0..b.len()).map(|i| 0.1 * i as f64).collect();
        let tr = SplineTrajectory::new(2.0, 0.8, b, &c);
        assert!((tr.s_mid() - 0.4).abs() < 1e-15);
        let (y, ys) = (tr.eval(0.3), b.eval(&c, 0.3));
        for k in 0..5 {
            assert!((y[k] - ys[k] / 2f64.powi(k as i32)).abs() < 1e-14);
        }
    }
}
