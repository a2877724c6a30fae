//! The seed report's trajectory family (its eqs 31, 32), on normalised time
//! `s = t/T`:
//!
//! ```text
//! y(t) = y₁(s) + w(s) F(s),   w(s) = (s (s − s_m) (s − 1) / c)⁴,   c = 1/(12√3)
//! F(s) = Σ_{k<n_c} a_k cos(2πks) + Σ_{1≤k≤n_s} b_k sin(2πks)
//! ```
//! `y₁` is the degree-11 polynomial through `y, ẏ, ÿ, y⁽³⁾` at `s = 0`,
//! `s_m = t_m/T` and `1`, built in Newton form on confluent divided
//! differences (an exact Hermite interpolant, no Vandermonde matrix).
//! The report's multiplier `t⁴(t−t_m)⁴(t−T)⁴` is `T¹² c⁴ w(s)`, about 1e-5:
//! `w` is scaled to a maximum of 1 at `s_m = 1/2`, so the coefficients here are
//! the report's times `T¹² c⁴` (the same family, well scaled).

use crate::jet::Jet;
use model_dsl::runtime::Scalar;
use std::f64::consts::PI;

/// `1/(12√3)`: the maximum of `|s (s − ½)(s − 1)|` on `[0, 1]`.
pub const MULTIPLIER_SCALE: f64 = 0.048_112_522_432_468_82;

/// `y … y⁽³⁾` (time derivatives) at one node.
pub type NodeData<D> = [D; 4];

/// The Fourier part's shape: how many cosine and sine terms, and the scale of
/// each coefficient. Term `k`'s coefficient is multiplied by
/// `1 / max_s |d⁴/ds⁴ (w(s) b_k(s))|` (at `s_m = ½`), so that a unit
/// coefficient changes `y⁽⁴⁾` (and so `u`) by O(1/T⁴) whatever `k`: without
/// it the high harmonics are ~1e6 times more sensitive than the low ones.
#[derive(Clone, Debug, PartialEq)]
pub struct FourierBasis {
    /// Cosine terms `k = 0 … n_cos − 1`.
    pub n_cos: usize,
    /// Sine terms `k = 1 … n_sin`.
    pub n_sin: usize,
    /// Scale of every coefficient, cosines first.
    pub scales: Vec<f64>,
}

impl FourierBasis {
    /// `n_terms/2` cosines and the rest sines (the report's "5 sines and 5 cosines").
    pub fn new(n_terms: usize) -> Self {
        let (n_cos, n_sin) = (n_terms / 2, n_terms - n_terms / 2);
        let mut scales = Vec::with_capacity(n_terms);
        for i in 0..n_terms {
            let mut cos = vec![0.0; n_cos];
            let mut sin = vec![0.0; n_sin];
            if i < n_cos {
                cos[i] = 1.0
            } else {
                sin[i - n_cos] = 1.0
            }
            let tr = SeedTrajectory::raw(1.0, 0.5, [0.0; 4], [0.0; 4], [0.0; 4], cos, sin);
            let m = (0..=400)
                .map(|j| tr.eval(j as f64 / 400.0)[4].abs())
                .fold(0.0, f64::max);
            scales.push(if m > 0.0 { 1.0 / m } else { 1.0 });
        }
        Self {
            n_cos,
            n_sin,
            scales,
        }
    }

    /// Number of coefficients.
    pub fn len(&self) -> usize {
        self.scales.len()
    }

    /// Whether there are no terms.
    pub fn is_empty(&self) -> bool {
        self.scales.is_empty()
    }
}

/// One member of the seed family, ready to evaluate.
#[derive(Clone, Debug)]
pub struct SeedTrajectory<D> {
    period: D,
    s_m: D,
    nodes: [D; 12],
    newton: [D; 12],
    cos: Vec<D>,
    sin: Vec<D>,
    /// Scale of each coefficient (`cos` then `sin`): `σ_i` in `c_i σ_i φ_i`.
    scales: Vec<f64>,
}

impl<D: Scalar> SeedTrajectory<D> {
    /// Build from the period `T`, mid time `t_m`, the node data at `0`, `t_m`,
    /// `T`, and the scaled Fourier coefficients `c` of `basis`.
    pub fn new(
        period: D,
        t_m: D,
        start: NodeData<D>,
        mid: NodeData<D>,
        end: NodeData<D>,
        basis: &FourierBasis,
        c: &[D],
    ) -> Self {
        let scaled: Vec<D> = c.iter().zip(&basis.scales).map(|(&v, &s)| v * s).collect();
        let sin = scaled[basis.n_cos..].to_vec();
        let mut cos = scaled;
        cos.truncate(basis.n_cos);
        let mut t = Self::raw(period, t_m, start, mid, end, cos, sin);
        t.scales.clone_from(&basis.scales);
        t
    }

    /// Build with unscaled coefficients (`cos` for `k = 0..`, `sin` for `k = 1..`).
    pub fn raw(
        period: D,
        t_m: D,
        start: NodeData<D>,
        mid: NodeData<D>,
        end: NodeData<D>,
        cos: Vec<D>,
        sin: Vec<D>,
    ) -> Self {
        let s_m = t_m / period;
        let zero = D::from(0.0);
        let one = D::from(1.0);
        let at = [zero, s_m, one];
        // s-derivatives: d^k y/ds^k = T^k y^(k).
        let data: [[D; 4]; 3] = [start, mid, end].map(|d| {
            let mut tk = one;
            std::array::from_fn(|k| {
                let v = d[k] * tk;
                tk *= period;
                v
            })
        });
        let nodes: [D; 12] = std::array::from_fn(|i| at[i / 4]);
        let mut c: [D; 12] = std::array::from_fn(|i| data[i / 4][0]);
        let fact = [1.0, 1.0, 2.0, 6.0];
        for j in 1..12 {
            for i in (j..12).rev() {
                if i / 4 == (i - j) / 4 {
                    c[i] = data[i / 4][j] * (1.0 / fact[j]);
                } else {
                    c[i] = (c[i] - c[i - 1]) / (nodes[i] - nodes[i - j]);
                }
            }
        }
        Self {
            period,
            s_m,
            nodes,
            newton: c,
            scales: vec![1.0; cos.len() + sin.len()],
            cos,
            sin,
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

    /// The polynomial part `y₁` as a jet in `s` (Horner on the Newton form;
    /// each factor `s − node_i` is a linear jet).
    fn polynomial(&self, s: D) -> Jet<D> {
        let mut p = Jet::constant(self.newton[11]);
        for i in (0..11).rev() {
            p = p
                .mul_linear(s - self.nodes[i])
                .add(&Jet::constant(self.newton[i]));
        }
        p
    }

    /// The scaled multiplier `w(s)` as a jet.
    fn multiplier(&self, s: D) -> Jet<D> {
        let cubic = Jet::constant(D::from(1.0 / MULTIPLIER_SCALE))
            .mul_linear(s)
            .mul_linear(s - self.s_m)
            .mul_linear(s - 1.0);
        let sq = cubic.mul(&cubic);
        sq.mul(&sq)
    }

    /// The Fourier series `F(s)` as a jet. The harmonics come from one
    /// `sin_cos` by the angle-addition recurrence
    /// `(cos, sin)((k+1)θ) = (cos kθ cos θ − sin kθ sin θ, sin kθ cos θ + cos kθ sin θ)`,
    /// `θ = 2πs`, and term `k`'s jet is `[c, −ω s, −ω² c/2, ω³ s/6, ω⁴ c/24]`
    /// (cosine; sine alike) with `ω = 2πk`.
    fn fourier(&self, s: D) -> Jet<D> {
        let zero = D::from(0.0);
        let mut f = [zero; 5];
        let (s1, c1) = (s * (2.0 * PI)).sin_cos();
        let (mut sk, mut ck) = (zero, D::from(1.0));
        let n = self.cos.len().max(self.sin.len() + 1);
        for k in 0..n {
            let w = 2.0 * PI * k as f64;
            let wk = [1.0, w, w * w / 2.0, w.powi(3) / 6.0, w.powi(4) / 24.0];
            if let Some(&a) = self.cos.get(k) {
                let (ac, as_) = (a * ck, a * sk);
                f[0] += ac;
                f[1] -= as_ * wk[1];
                f[2] -= ac * wk[2];
                f[3] += as_ * wk[3];
                f[4] += ac * wk[4];
            }
            if let Some(&b) = k.checked_sub(1).and_then(|j| self.sin.get(j)) {
                let (bs, bc) = (b * sk, b * ck);
                f[0] += bs;
                f[1] += bc * wk[1];
                f[2] -= bs * wk[2];
                f[3] -= bc * wk[3];
                f[4] += bs * wk[4];
            }
            (sk, ck) = (sk * c1 + ck * s1, ck * c1 - sk * s1);
        }
        Jet(f)
    }

    /// `[y, ẏ, ÿ, y⁽³⁾, y⁽⁴⁾]` (time derivatives) at normalised time `s`.
    pub fn eval(&self, s: D) -> [D; 5] {
        let y = self
            .polynomial(s)
            .add(&self.multiplier(s).mul(&self.fourier(s)));
        self.to_time(y)
    }

    /// Same, of the polynomial `y₁` alone.
    pub fn eval_polynomial(&self, s: D) -> [D; 5] {
        self.to_time(self.polynomial(s))
    }

    fn to_time(&self, jet: Jet<D>) -> [D; 5] {
        crate::jet::to_time(jet.derivatives(), self.period)
    }
}

impl<D: Scalar> SeedTrajectory<D> {
    /// `∂y⁽ᵏ⁾/∂c_i` at `s` (time derivatives, `k = 0 … 4`) for each
    /// coefficient `c_i` of `basis`: the family is linear in its
    /// coefficients, `y = p(s) + m(s) Σ_i c_i σ_i φ_i(s)` (`σ_i` the
    /// basis scales), so these depend on `T`, `s_m` and `s` only.
    pub fn coefficient_jets(&self, s: D) -> Vec<[D; 5]> {
        let m = self.multiplier(s);
        let (s1, c1) = (s * (2.0 * PI)).sin_cos();
        let (mut sk, mut ck) = (D::from(0.0), D::from(1.0));
        let (n_cos, n_sin) = (self.cos.len(), self.sin.len());
        let mut cos = Vec::with_capacity(n_cos);
        let mut sin = Vec::with_capacity(n_sin);
        let n = n_cos.max(n_sin + 1);
        for k in 0..n {
            let w = 2.0 * PI * k as f64;
            let wk = [1.0, w, w * w / 2.0, w.powi(3) / 6.0, w.powi(4) / 24.0];
            if k < n_cos {
                cos.push(Jet([ck, -sk * wk[1], -ck * wk[2], sk * wk[3], ck * wk[4]]));
            }
            if k >= 1 && k - 1 < n_sin {
                sin.push(Jet([sk, ck * wk[1], -sk * wk[2], -ck * wk[3], sk * wk[4]]));
            }
            (sk, ck) = (sk * c1 + ck * s1, ck * c1 - sk * s1);
        }
        cos.iter()
            .chain(&sin)
            .zip(&self.scales)
            .map(|(phi, &scale)| self.to_time(m.mul(phi).scale(D::from(scale))))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> SeedTrajectory<f64> {
        SeedTrajectory::raw(
            2.0,
            0.8,
            [0.1, -0.3, 0.2, 0.05],
            [0.2, -0.2, -0.1, 0.3],
            [-0.15, 0.4, -0.3, -0.2],
            vec![0.3, -0.2, 0.1],
            vec![0.05, 0.4],
        )
    }

    #[test]
    fn interpolates_node_data_whatever_the_fourier_part() {
        let tr = sample();
        for (s, want) in [
            (0.0, [0.1, -0.3, 0.2, 0.05]),
            (0.4, [0.2, -0.2, -0.1, 0.3]),
            (1.0, [-0.15, 0.4, -0.3, -0.2]),
        ] {
            let got = tr.eval(s);
            for k in 0..4 {
                assert!(
                    (got[k] - want[k]).abs() < 1e-10,
                    "s={s} k={k}: {} vs {}",
                    got[k],
                    want[k]
                );
            }
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let tr = sample();
        let (s, h) = (0.63, 1e-5);
        let (a, b, c) = (tr.eval(s - h), tr.eval(s), tr.eval(s + h));
        for k in 0..4 {
            // d/dt = (1/T) d/ds
            let fd = (c[k] - a[k]) / (2.0 * h * 2.0);
            assert!(
                (fd - b[k + 1]).abs() < 1e-5 * (1.0 + b[k + 1].abs()),
                "k={k}: {fd} vs {}",
                b[k + 1]
            );
        }
    }

    #[test]
    fn coefficient_jets_are_the_derivatives_in_the_coefficients() {
        use num_dual::Dual64;
        let b = FourierBasis::new(9);
        let c: Vec<f64> = (0..9).map(|i| 0.3 * (i as f64 + 1.0).sin()).collect();
        let (start, mid, end) = (
            [0.1, -0.3, 0.2, 0.05],
            [0.2, -0.2, -0.1, 0.3],
            [-0.15, 0.4, -0.3, -0.2],
        );
        let lift = |d: [f64; 4]| d.map(Dual64::from_re);
        let tr = SeedTrajectory::new(2.0, 0.8, start, mid, end, &b, &c);
        for s in [0.0, 0.13, 0.4, 0.77, 1.0] {
            let jets = tr.coefficient_jets(s);
            assert_eq!(jets.len(), 9);
            for (i, jet) in jets.iter().enumerate() {
                let cd: Vec<Dual64> = c
                    .iter()
                    .enumerate()
                    .map(|(j, &v)| Dual64::new(v, if i == j { 1.0 } else { 0.0 }))
                    .collect();
                let td = SeedTrajectory::new(
                    Dual64::from_re(2.0),
                    Dual64::from_re(0.8),
                    lift(start),
                    lift(mid),
                    lift(end),
                    &b,
                    &cd,
                );
                let want = td.eval(Dual64::from_re(s));
                for k in 0..5 {
                    let e = want[k].eps;
                    assert!(
                        (jet[k] - e).abs() <= 1e-12 * (1.0 + e.abs()),
                        "s={s} i={i} k={k}: {} vs {e}",
                        jet[k]
                    );
                }
            }
        }
    }

    #[test]
    fn fourier_scales_equalise_the_fourth_derivative() {
        let b = FourierBasis::new(14);
        assert_eq!((b.n_cos, b.n_sin, b.len()), (7, 7, 14));
        // High harmonics get much smaller scales than low ones.
        assert!(b.scales[13] < 0.05 * b.scales[7], "{:?}", b.scales);
        for i in 0..14 {
            let mut c = vec![0.0; 14];
            c[i] = 1.0;
            let tr = SeedTrajectory::new(1.0, 0.5, [0.0; 4], [0.0; 4], [0.0; 4], &b, &c);
            let m = (0..=400)
                .map(|j| tr.eval(j as f64 / 400.0)[4].abs())
                .fold(0.0, f64::max);
            assert!((m - 1.0).abs() < 1e-9, "term {i}: {m}");
        }
    }

    #[test]
    fn fourier_recurrence_matches_direct_sums() {
        // 16 cosines, 15 sines: the recurrence runs to k = 15.
        let cos: Vec<f64> = (0..16).map(|k| 0.3 - 0.05 * k as f64).collect();
        let sin: Vec<f64> = (1..=15).map(|k| 0.1 + 0.02 * k as f64).collect();
        let tr = SeedTrajectory::raw(
            1.0,
            0.5,
            [0.0; 4],
            [0.0; 4],
            [0.0; 4],
            cos.clone(),
            sin.clone(),
        );
        for s in [0.0, 0.137, 0.5, 0.8711, 1.0] {
            let got = tr.fourier(s).derivatives();
            let mut want = [0.0; 5];
            for (k, a) in cos.iter().enumerate() {
                let w = 2.0 * PI * k as f64;
                let (sn, cs) = (w * s).sin_cos();
                let d = [cs, -w * sn, -w * w * cs, w.powi(3) * sn, w.powi(4) * cs];
                (0..5).for_each(|i| want[i] += a * d[i]);
            }
            for (j, b) in sin.iter().enumerate() {
                let w = 2.0 * PI * (j + 1) as f64;
                let (sn, cs) = (w * s).sin_cos();
                let d = [sn, w * cs, -w * w * sn, -w.powi(3) * cs, w.powi(4) * sn];
                (0..5).for_each(|i| want[i] += b * d[i]);
            }
            for i in 0..5 {
                let scale = (2.0 * PI * 15.0f64).powi(i as i32);
                assert!(
                    (got[i] - want[i]).abs() < 1e-12 * scale,
                    "s={s} d{i}: {} vs {}",
                    got[i],
                    want[i]
                );
            }
        }
    }

    #[test]
    fn multiplier_is_scaled_to_one() {
        let tr = SeedTrajectory::raw(1.0, 0.5, [0.0; 4], [0.0; 4], [0.0; 4], vec![1.0], vec![]);
        let s = 0.5 - 0.5 / 3f64.sqrt();
        assert!((tr.eval(s)[0] - 1.0).abs() < 1e-12);
    }
}
