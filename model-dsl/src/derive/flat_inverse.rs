//! The flat output of the class ([`super::flat_class`]) evaluated at run time, for any
//! number of coordinates: the forward map from a state `(q, q̇)` to the flat output and
//! the derivatives it fixes, and its inverse by Newton's method on the 2×2 system
//! `φ(q) = y1`, `ÿ1(q) = −(∂V/∂q_u)(q)/D_uu` in the pair `(q_u, q_j)`.
//!
//! A state fixes `y1, ẏ1, ÿ1, y1⁽³⁾` (the first three from `q, q̇`; `y1⁽³⁾ = ∇ÿ1·q̇`
//! because `ÿ1` depends on `q` alone) and `y_k, ẏ_k` of every other output `y_k = q_k`.
//! Back: `q_k = y_k`; `(q_u, q_j)` from Newton (the domain of validity: the Jacobian
//! `J = ∂(φ, ÿ1)/∂(q_u, q_j)` regular along the way from the start given, which the
//! caller takes from a nearby state, e.g. the previous sample); then the velocities from
//! the linear system `J (q̇_u, q̇_j) = (ẏ1 − Σ_k ∂φ/∂q_k ẏ_k, y1⁽³⁾ − Σ_k ∂ÿ1/∂q_k ẏ_k)`.
//! The derivatives of the inverse with respect to the flat output follow from the
//! implicit-function theorem: `∂(q_u, q_j)/∂(y1, ÿ1) = J⁻¹` ([`FlatMap::jacobian`]).
//! Gradients are exact (num-dual), so the round trip is exact up to Newton's tolerance.
//!
//! Not built yet (issue 21, items 3–5): accelerations and inputs from `y1⁽⁴⁾` and `ÿ_k`,
//! the vector output in `Model::flat_inverse`, and its use in the planner.

use super::flat_class::FlatOutput;
use crate::expr::{Arena, Id};
use crate::model::Mechanism;
use num_dual::Dual64;

/// Newton iterations before the inverse gives up.
const MAX_NEWTON: usize = 50;

/// `J` (row-major 2×2), the values `(φ, ÿ1)`, and the gradients of `φ` and `ÿ1`.
type PairJacobian = ([f64; 4], [f64; 2], [Vec<f64>; 2]);

/// The flat output and the derivatives a state `(q, q̇)` fixes.
#[derive(Clone, Debug, PartialEq)]
pub struct FlatJet {
    /// `y1, ẏ1, ÿ1, y1⁽³⁾`.
    pub y1: [f64; 4],
    /// `(y_k, ẏ_k)` of each other output, in [`FlatOutput::others`]' order.
    pub others: Vec<[f64; 2]>,
}

/// The flat output of a model in the class, evaluable numerically.
pub struct FlatMap<'a> {
    arena: &'a Arena,
    mechanism: &'a Mechanism,
    out: &'a FlatOutput,
}

impl<'a> FlatMap<'a> {
    /// The map of `out` (found by [`super::Derivation::flat_class`] in `arena` for `mechanism`).
    pub fn new(arena: &'a Arena, mechanism: &'a Mechanism, out: &'a FlatOutput) -> Self {
        Self {
            arena,
            mechanism,
            out,
        }
    }

    fn n(&self) -> usize {
        self.mechanism.coords.len()
    }

    /// `e` at `q` (`D` a dual number: its derivatives along `q`'s).
    fn eval<D: crate::runtime::Scalar>(&self, e: Id, q: &[D]) -> Result<D, String> {
        let env = super::env_q(self.mechanism, q);
        self.arena.eval::<D>(e, &env).map_err(|e| e.to_string())
    }

    /// `e` and its gradient at `q`.
    fn value_and_gradient(&self, e: Id, q: &[f64]) -> Result<(f64, Vec<f64>), String> {
        let n = self.n();
        let mut g = Vec::with_capacity(n);
        let mut v = f64::NAN;
        for j in 0..n {
            let qd: Vec<Dual64> = (0..n)
                .map(|i| Dual64::new(q[i], if i == j { 1.0 } else { 0.0 }))
                .collect();
            let r = self.eval(e, &qd)?;
            v = r.re;
            g.push(r.eps);
        }
        Ok((v, g))
    }

    fn check_len(&self, what: &str, v: &[f64]) -> Result<(), String> {
        if v.len() == self.n() {
            Ok(())
        } else {
            Err(format!(
                "{what} has {} values; the model has {} coordinates",
                v.len(),
                self.n()
            ))
        }
    }

    /// The flat output and its derivatives at the state `(q, q̇)`.
    pub fn forward(&self, q: &[f64], dq: &[f64]) -> Result<FlatJet, String> {
        self.check_len("q", q)?;
        self.check_len("dq", dq)?;
        let dot = |g: &[f64]| g.iter().zip(dq).map(|(a, b)| a * b).sum::<f64>();
        let (phi, gphi) = self.value_and_gradient(self.out.phi, q)?;
        let (ydd, gydd) = self.value_and_gradient(self.out.ydd, q)?;
        Ok(FlatJet {
            y1: [phi, dot(&gphi), ydd, dot(&gydd)],
            others: self.out.others.iter().map(|&k| [q[k], dq[k]]).collect(),
        })
    }

    /// `J = ∂(φ, ÿ1)/∂(q_u, q_j)` at `q`, row-major, and the full gradients of `φ`, `ÿ1`.
    fn pair_jacobian(&self, q: &[f64]) -> Result<PairJacobian, String> {
        let (u, j) = (self.out.unactuated, self.out.pair);
        let (phi, gphi) = self.value_and_gradient(self.out.phi, q)?;
        let (ydd, gydd) = self.value_and_gradient(self.out.ydd, q)?;
        Ok((
            [gphi[u], gphi[j], gydd[u], gydd[j]],
            [phi, ydd],
            [gphi, gydd],
        ))
    }

    /// `∂(q_u, q_j)/∂(y1, ÿ1)` at `q` (implicit-function theorem: `J⁻¹`), row-major;
    /// an error where `J` is singular (outside the inverse's domain).
    pub fn jacobian(&self, q: &[f64]) -> Result<[f64; 4], String> {
        self.check_len("q", q)?;
        let (jm, _, _) = self.pair_jacobian(q)?;
        invert(jm).ok_or_else(|| self.singular(q, jm))
    }

    fn singular(&self, q: &[f64], jm: [f64; 4]) -> String {
        let c = &self.mechanism.coords;
        format!(
            "the flat inverse is singular at q = {q:?}: det ∂(φ, ÿ1)/∂({}, {}) = {:.3e}",
            c[self.out.unactuated],
            c[self.out.pair],
            jm[0] * jm[3] - jm[1] * jm[2]
        )
    }

    /// The state `(q, q̇)` of the flat jet `y`, by Newton from the configuration `start`
    /// (a nearby state: the inverse is local); an error naming the reason where Newton
    /// meets a singular Jacobian or does not converge.
    pub fn inverse(&self, y: &FlatJet, start: &[f64]) -> Result<(Vec<f64>, Vec<f64>), String> {
        self.check_len("start", start)?;
        let (u, j) = (self.out.unactuated, self.out.pair);
        if y.others.len() != self.out.others.len() {
            return Err(format!(
                "the flat jet has {} other outputs; the output has {}",
                y.others.len(),
                self.out.others.len()
            ));
        }
        let mut q = start.to_vec();
        for (&k, v) in self.out.others.iter().zip(&y.others) {
            q[k] = v[0];
        }
        let scale = 1.0 + y.y1[0].abs() + y.y1[2].abs();
        let mut converged = false;
        for _ in 0..MAX_NEWTON {
            let (jm, val, _) = self.pair_jacobian(&q)?;
            let r = [val[0] - y.y1[0], val[1] - y.y1[2]];
            if r[0].abs().max(r[1].abs()) <= 1e-14 * scale {
                converged = true;
                break;
            }
            let inv = invert(jm).ok_or_else(|| self.singular(&q, jm))?;
            let step = [inv[0] * r[0] + inv[1] * r[1], inv[2] * r[0] + inv[3] * r[1]];
            q[u] -= step[0];
            q[j] -= step[1];
            if step[0].abs().max(step[1].abs()) <= 1e-15 * (1.0 + q[u].abs() + q[j].abs()) {
                converged = true;
                break;
            }
        }
        if !converged || q.iter().any(|v| !v.is_finite()) {
            return Err(format!(
                "the flat inverse did not converge from {start:?} in {MAX_NEWTON} Newton steps \
                 (y1 = {}, ÿ1 = {}): start nearer the state, or the jet is outside the domain",
                y.y1[0], y.y1[2]
            ));
        }
        let (jm, _, [gphi, gydd]) = self.pair_jacobian(&q)?;
        let inv = invert(jm).ok_or_else(|| self.singular(&q, jm))?;
        let mut dq = vec![0.0; self.n()];
        for (&k, v) in self.out.others.iter().zip(&y.others) {
            dq[k] = v[1];
        }
        let known = |g: &[f64]| self.out.others.iter().map(|&k| g[k] * dq[k]).sum::<f64>();
        let b = [y.y1[1] - known(&gphi), y.y1[3] - known(&gydd)];
        dq[u] = inv[0] * b[0] + inv[1] * b[1];
        dq[j] = inv[2] * b[0] + inv[3] * b[1];
        Ok((q, dq))
    }
}

/// The inverse of a 2×2 matrix (row-major); `None` when it is singular to rounding.
fn invert(a: [f64; 4]) -> Option<[f64; 4]> {
    let det = a[0] * a[3] - a[1] * a[2];
    let size = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if !det.is_finite() || det.abs() <= 1e-13 * size * size {
        return None;
    }
    Some([a[3] / det, -a[1] / det, -a[2] / det, a[0] / det])
}
