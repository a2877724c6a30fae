//! A hand-derived biped2 (the seed's two-link biped), independent of the
//! model language: the test oracle for the derived `models::Biped2`.
//!
//! Nondimensional (seed eq 5): legs of length 1 with their centres of mass
//! at the hip, each of inertia `I = ε` about it, total mass `M = 1 − 2ε`,
//! gravity `g = 1/(1 − 2ε)` so that `M g = 1`.
//! * `D = [1 ε; ε ε]`, `D q̈ + [−sin q1; 0] = [0; 1] u`, `V = cos q1`.
//! * hip `= [sin q1, cos q1]`, swing foot `= hip + [sin(q1+q2), cos(q1+q2)]`.
//! * ground reaction `F = M (p̈_hip + [0, g])`.
//! * impact: the 6×6 floating-base system `D_e (q̇_e⁺ − q̇_e⁻) = Eᵀ F`,
//!   `E q̇_e⁺ = 0`, solved numerically, then relabelled
//!   `q1⁺ = q1 + q2 − π`, `q2⁺ = 2π − q2`, `q̇1⁺ = q̇1 + q̇2`, `q̇2⁺ = −q̇2`.
//! * flat output `y = q1 + ε q2`, `ÿ = sin q1`.

use crate::linalg;
use model_dsl::runtime::{FlatPoint, Impact, Model, ModelError, Scalar};
use std::f64::consts::PI;

/// The reference biped2 with its one parameter `eps` (ε).
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceBiped2 {
    /// ε = I / (2 (I + m l²)); the seed uses 0.07.
    pub eps: f64,
}

impl Default for ReferenceBiped2 {
    fn default() -> Self {
        Self { eps: 0.07 }
    }
}

fn arity(what: &str, expected: usize, got: usize) -> Result<(), ModelError> {
    if expected == got {
        Ok(())
    } else {
        Err(ModelError::Arity {
            what: what.into(),
            expected,
            got,
        })
    }
}

impl ReferenceBiped2 {
    fn total_mass(&self) -> f64 {
        1.0 - 2.0 * self.eps
    }
}

impl Model for ReferenceBiped2 {
    fn name(&self) -> &str {
        "biped2"
    }
    fn coordinates(&self) -> Vec<String> {
        vec!["q1".into(), "q2".into()]
    }
    fn inputs(&self) -> Vec<String> {
        vec!["u".into()]
    }
    fn parameters(&self) -> Vec<(String, f64)> {
        vec![("eps".into(), self.eps)]
    }
    fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), ModelError> {
        if name == "eps" {
            self.eps = value;
            Ok(())
        } else {
            Err(ModelError::UnknownParameter {
                model: "biped2".into(),
                name: name.into(),
            })
        }
    }
    fn mass_matrix<D: Scalar>(&self, _q: &[D]) -> Vec<D> {
        let e = D::from(self.eps);
        vec![D::from(1.0), e, e, e]
    }
    fn bias<D: Scalar>(&self, q: &[D], _dq: &[D]) -> Vec<D> {
        vec![-q[0].sin(), D::from(0.0)]
    }
    fn input_map(&self) -> Vec<f64> {
        vec![0.0, 1.0]
    }
    fn kinetic_energy<D: Scalar>(&self, _q: &[D], dq: &[D]) -> D {
        (dq[0] * dq[0] + dq[0] * dq[1] * (2.0 * self.eps) + dq[1] * dq[1] * self.eps) * 0.5
    }
    fn potential_energy<D: Scalar>(&self, q: &[D]) -> D {
        q[0].cos()
    }
    fn has_swing_angle(&self) -> bool {
        true
    }
    /// The swing leg from the downward vertical: `q1 + q2 − π`, rate `q̇1 + q̇2`.
    fn swing_angle<D: Scalar>(&self, q: &[D], dq: &[D]) -> Option<[D; 2]> {
        Some([q[0] + q[1] - std::f64::consts::PI, dq[0] + dq[1]])
    }
    fn swing_foot<D: Scalar>(&self, q: &[D]) -> [D; 2] {
        let a = q[0] + q[1];
        [q[0].sin() + a.sin(), q[0].cos() + a.cos()]
    }
    fn ground_reaction<D: Scalar>(&self, q: &[D], dq: &[D], ddq: &[D]) -> [D; 2] {
        let m = self.total_mass();
        let (s, c) = (q[0].sin(), q[0].cos());
        let w2 = dq[0] * dq[0];
        let ax = c * ddq[0] - s * w2;
        let az = -(s * ddq[0]) - c * w2;
        [ax * m, az * m + 1.0]
    }
    fn impact<D: Scalar>(&self, q: &[D], dq: &[D]) -> Result<Impact<D>, ModelError> {
        arity("q", 2, q.len())?;
        arity("dq", 2, dq.len())?;
        let m = self.total_mass();
        let e = self.eps;
        let z = D::from(0.0);
        let (s1, c1) = (q[0].sin(), q[0].cos());
        let a = q[0] + q[1];
        let (sa, ca) = (a.sin(), a.cos());
        // Floating base q_e = (q1, q2, zx, zz); D_e rows.
        let de = [
            [D::from(1.0), D::from(e), c1 * m, -(s1 * m)],
            [D::from(e), D::from(e), z, z],
            [c1 * m, z, D::from(m), z],
            [-(s1 * m), z, z, D::from(m)],
        ];
        // E = ∂(swing foot)/∂q_e, 2 × 4.
        let ej = [
            [c1 + ca, ca, D::from(1.0), z],
            [-(s1 + sa), -sa, z, D::from(1.0)],
        ];
        let n = 6;
        let mut k = vec![z; n * n];
        let mut rhs = vec![z; n];
        for r in 0..4 {
            for c in 0..4 {
                k[r * n + c] = de[r][c];
            }
            for c in 0..2 {
                k[r * n + 4 + c] = -ej[c][r];
                k[(4 + c) * n + r] = ej[c][r];
            }
            rhs[r] = de[r][0] * dq[0] + de[r][1] * dq[1];
        }
        let x = linalg::solve(n, k, rhs).ok_or(ModelError::Singular {
            what: "impact KKT".into(),
        })?;
        Ok(Impact {
            q_plus: vec![q[0] + q[1] - PI, -q[1] + 2.0 * PI],
            dq_plus: vec![x[0] + x[1], -x[1]],
            impulse: [x[4], x[5]],
            trailing_foot_velocity: [x[2], x[3]],
        })
    }
    fn is_flat(&self) -> bool {
        true
    }
    fn flat_output<D: Scalar>(&self, q: &[D]) -> Result<D, ModelError> {
        arity("q", 2, q.len())?;
        Ok(q[0] + q[1] * self.eps)
    }
    fn flat_derivatives<D: Scalar>(&self, q: &[D], dq: &[D]) -> Result<[D; 4], ModelError> {
        arity("q", 2, q.len())?;
        arity("dq", 2, dq.len())?;
        Ok([
            q[0] + q[1] * self.eps,
            dq[0] + dq[1] * self.eps,
            q[0].sin(),
            q[0].cos() * dq[0],
        ])
    }
    fn flat_inverse<D: Scalar>(&self, y: &[D; 5]) -> Result<FlatPoint<D>, ModelError> {
        let e = self.eps;
        let one_m = -(y[2] * y[2]) + 1.0;
        // sqrt of a negative number is NaN, as the trait asks.
        let root = one_m.sqrt();
        let q1 = y[2].asin();
        let dq1 = y[3] / root;
        let ddq1 = (y[4] + y[2] * y[3] * y[3] / one_m) / root;
        let q2 = (y[0] - q1) / e;
        let dq2 = (y[1] - dq1) / e;
        let ddq2 = (y[2] - ddq1) / e;
        let u = y[2] - ddq1 * (1.0 - e);
        Ok(FlatPoint {
            q: vec![q1, q2],
            dq: vec![dq1, dq2],
            ddq: vec![ddq1, ddq2],
            u: vec![u],
        })
    }
}
