//! Truncated Taylor series of order 4 (value and four derivatives), the
//! arithmetic the flat output needs: `y⁽ᵏ⁾` for `k ≤ 4`, since biped2's flat
//! inverse uses `y … y⁽⁴⁾`.

use model_dsl::runtime::Scalar;

/// Taylor coefficients `[f, f', f''/2, f'''/6, f''''/24]` at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jet<D>(pub [D; 5]);

const FACT: [f64; 5] = [1.0, 1.0, 2.0, 6.0, 24.0];

impl<D: Scalar> Jet<D> {
    /// The constant `c`.
    pub fn constant(c: D) -> Self {
        let z = D::from(0.0);
        Jet([c, z, z, z, z])
    }
    /// The independent variable at `s` (`f(s) = s`).
    pub fn variable(s: D) -> Self {
        let z = D::from(0.0);
        Jet([s, D::from(1.0), z, z, z])
    }
    /// From derivatives `[f, f', f'', f''', f'''']`.
    pub fn from_derivatives(d: [D; 5]) -> Self {
        Jet(std::array::from_fn(|k| d[k] * (1.0 / FACT[k])))
    }
    /// Back to derivatives `[f, f', f'', f''', f'''']`.
    pub fn derivatives(&self) -> [D; 5] {
        std::array::from_fn(|k| self.0[k] * FACT[k])
    }
    /// Product (Cauchy product, truncated).
    pub fn mul(&self, o: &Self) -> Self {
        Jet(std::array::from_fn(|k| {
            let mut s = D::from(0.0);
            for i in 0..=k {
                s += self.0[i] * o.0[k - i];
            }
            s
        }))
    }
    /// Product with the linear jet `a + (s − s₀)`, i.e. `[a, 1, 0, 0, 0]`:
    /// `(f·g)_k = a f_k + f_{k−1}` (5 products instead of the 15 of [`Jet::mul`]).
    pub fn mul_linear(&self, a: D) -> Self {
        Jet(std::array::from_fn(|k| {
            let v = self.0[k] * a;
            if k == 0 { v } else { v + self.0[k - 1] }
        }))
    }
    /// Sum.
    pub fn add(&self, o: &Self) -> Self {
        Jet(std::array::from_fn(|k| self.0[k] + o.0[k]))
    }
    /// Scale by a scalar.
    pub fn scale(&self, c: D) -> Self {
        Jet(std::array::from_fn(|k| self.0[k] * c))
    }
}

/// Derivatives in normalised time `s = t/T` to derivatives in time:
/// `dᵏy/dtᵏ = T⁻ᵏ dᵏy/dsᵏ`.
pub fn to_time<D: Scalar>(d: [D; 5], period: D) -> [D; 5] {
    let inv = period.recip();
    let mut f = D::from(1.0);
    std::array::from_fn(|k| {
        let v = d[k] * f;
        f *= inv;
        v
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_product_is_the_full_product() {
        let f = Jet([0.3f64, -1.2, 0.7, 2.5, -0.4]);
        let a = -0.8f64;
        let want = f.mul(&Jet([a, 1.0, 0.0, 0.0, 0.0]));
        let got = f.mul_linear(a);
        for k in 0..5 {
            assert!((got.0[k] - want.0[k]).abs() < 1e-15, "k={k}");
        }
    }

    #[test]
    fn product_rule_matches_closed_form() {
        // f = s^2 (s - 1) at s = 0.3: f' = 3s^2 - 2s, f'' = 6s - 2, f''' = 6
        let s = Jet::<f64>::variable(0.3);
        let f = s.mul(&s).mul(&s.add(&Jet::constant(-1.0)));
        let d = f.derivatives();
        let want = [0.09 * -0.7, 0.27 - 0.6, 1.8 - 2.0, 6.0, 0.0];
        for k in 0..5 {
            assert!(
                (d[k] - want[k]).abs() < 1e-14,
                "k={k}: {} vs {}",
                d[k],
                want[k]
            );
        }
    }
}
