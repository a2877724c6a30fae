//! The swing-phase dynamics and contact kinematics of any [`Model`], in any
//! scalar: `q̈ = D(q)⁻¹ (B u − h(q, q̇))` and the contact point's velocity
//! `ṗ = (∂p/∂q) q̇` (a directional derivative through a nested dual number,
//! so it is exact in every scalar the solver uses).

use crate::linalg;
use model_dsl::runtime::{Model, Scalar};
use num_dual::Dual;
use serde::Serialize;

/// `q̈` from `D q̈ + h = B u`; `None` where `D` is singular.
pub fn accelerations<M: Model, D: Scalar>(model: &M, q: &[D], dq: &[D], u: &[D]) -> Option<Vec<D>> {
    let n = q.len();
    let (d, h) = model.mass_matrix_and_bias(q, dq);
    let b = model.input_map();
    let nu = u.len();
    let rhs: Vec<D> = (0..n)
        .map(|i| {
            let mut r = -h[i];
            for (j, &uj) in u.iter().enumerate() {
                let bij = b[i * nu + j];
                if bij != 0.0 {
                    r += uj * bij;
                }
            }
            r
        })
        .collect();
    linalg::solve(n, d, rhs)
}

/// Contact point position `[x, z]` and velocity `[ẋ, ż]`.
pub fn contact_motion<M: Model, D: Scalar>(model: &M, q: &[D], dq: &[D]) -> ([D; 2], [D; 2]) {
    let qd: Vec<Dual<D>> = q.iter().zip(dq).map(|(&a, &b)| Dual::new(a, b)).collect();
    let p = model.swing_foot(&qd);
    ([p[0].re, p[1].re], [p[0].eps, p[1].eps])
}

/// Smallest-period estimate of the model's fall: `τ = sqrt(D₀₀ / |∂²V/∂q₀²|)`
/// at `q` (the inverted-pendulum time scale of the first coordinate);
/// `None` if that curvature vanishes.
pub fn time_scale<M: Model>(model: &M, q: &[f64]) -> Option<f64> {
    let n = q.len();
    let mut qd: Vec<num_dual::HyperDual64> = q
        .iter()
        .map(|&v| num_dual::HyperDual64::new(v, 0.0, 0.0, 0.0))
        .collect();
    qd[0].eps1 = 1.0;
    qd[0].eps2 = 1.0;
    let vpp = model.potential_energy(&qd).eps1eps2;
    let d00 = model.mass_matrix(q)[0];
    let _ = n;
    (vpp.abs() > 1e-12 && d00 > 0.0).then(|| (d00 / vpp.abs()).sqrt())
}

/// The model's units that make verification dimensionless: the weight
/// `W = M g` (the static normal reaction, `N` at `q̇ = q̈ = 0`, which is the
/// total mass times gravity at any configuration), the leg length `ℓ` (half
/// the contact point's reach, [`super::guess::reach`]) and the time scale `τ`
/// ([`time_scale`] at the mid-step configuration). The dynamics residual is
/// divided by `W ℓ` (a torque for angular coordinates), a state's rates are
/// multiplied by `τ`. A scale that comes out non-positive or non-finite (a
/// model without gravity or contact) is `1`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Scales {
    /// `W = M g`.
    pub weight: f64,
    /// `ℓ`.
    pub length: f64,
    /// `τ`.
    pub time: f64,
}

impl Scales {
    /// The scales of `model` on a step from `q_plus` to `q_minus`.
    pub fn of<M: Model>(model: &M, q_plus: &[f64], q_minus: &[f64]) -> Self {
        let n = q_plus.len();
        let or_one = |v: f64| if v > 0.0 && v.is_finite() { v } else { 1.0 };
        let zero = vec![0.0; n];
        Self {
            weight: or_one(model.ground_reaction(q_plus, &zero, &zero)[1]),
            length: or_one(0.5 * super::guess::reach(model)),
            time: or_one(super::guess::time_scale(model, q_plus, q_minus)),
        }
    }

    /// `W ℓ`, the unit of the dynamics residual.
    pub fn force(&self) -> f64 {
        self.weight * self.length
    }

    /// Per state component `(q, q̇)` of `n` coordinates: `1` for `q`, `τ` for `q̇`.
    pub fn state(&self, n: usize) -> Vec<f64> {
        (0..2 * n)
            .map(|i| if i < n { 1.0 } else { self.time })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accelerations_satisfy_the_equations_of_motion() {
        let m = models::Compass::default();
        let (q, dq, u) = ([-0.2, 3.4], [-0.7, 1.1], [2.5]);
        let ddq = accelerations(&m, &q, &dq, &u).unwrap();
        let d = m.mass_matrix(&q);
        let h = m.bias(&q, &dq);
        let b = m.input_map();
        for i in 0..2 {
            let r = d[2 * i] * ddq[0] + d[2 * i + 1] * ddq[1] + h[i] - b[i] * u[0];
            assert!(r.abs() < 1e-12, "row {i}: {r}");
        }
    }

    #[test]
    fn contact_velocity_matches_finite_differences() {
        let m = models::Compass::default();
        let (q, dq) = ([-0.2f64, 3.4], [-0.7f64, 1.1]);
        let (p, v) = contact_motion(&m, &q, &dq);
        let e = 1e-6;
        let qp = [q[0] + e * dq[0], q[1] + e * dq[1]];
        let qm = [q[0] - e * dq[0], q[1] - e * dq[1]];
        let (a, b) = (m.swing_foot(&qp), m.swing_foot(&qm));
        for i in 0..2 {
            assert!((v[i] - (a[i] - b[i]) / (2.0 * e)).abs() < 1e-8);
        }
        assert_eq!(p, m.swing_foot(&q));
    }

    #[test]
    fn compass_scales_are_its_weight_and_leg_length() {
        // mh = 10, m = 5 per leg, g = 9.81, legs of length a + b = 1.
        let m = models::Compass::default();
        let s = Scales::of(&m, &[0.15, 2.84], &[-0.15, 3.44]);
        assert!((s.weight - 20.0 * 9.81).abs() < 1e-9, "{s:?}");
        assert!((s.length - 1.0).abs() < 1e-9, "{s:?}");
        assert!(s.time > 0.0 && s.time < 1.0, "{s:?}");
        assert_eq!(s.state(2), vec![1.0, 1.0, s.time, s.time]);
    }

    #[test]
    fn biped2_time_scale_is_one() {
        // Nondimensional biped2: D00 = 1, V = 2 m g cos q1 = cos q1 (2mg = 1).
        let tau = time_scale(&models::Biped2::default(), &[0.0, std::f64::consts::PI]).unwrap();
        assert!((tau - 1.0).abs() < 1e-12, "{tau}");
    }
}
