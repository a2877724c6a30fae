//! The flat output of the checked class ([`crate::derive::flat_class`], `models/README.md`
//! "Flatness class") at run time, for any number of coordinates: the vector output
//! `y = (y1, y_k …)`, `y1 = φ(q)`, `y_k = q_k`, its derivatives from a state, and the
//! state, accelerations and inputs back from the flat output's derivatives.
//!
//! A model supplies two functions of `q` alone ([`Model::flat_class_values`]):
//! `φ(q)` and `ÿ1(q) = −(∂V/∂q_u)/D_uu`. Everything here is written on them, generic
//! over the scalar, with the inner derivatives from nested num-dual numbers
//! (`Dual<D>` for a gradient along a direction, `Dual2<D>` for a second directional
//! derivative), so the outer derivatives (a planner's or a stride map's) are exact too.
//!
//! * Forward: `y1, ẏ1 = ∇φ·q̇, ÿ1(q), y1⁽³⁾ = ∇ÿ1·q̇`, and `y_k, ẏ_k`.
//! * Accelerations: `q̈_k = ÿ_k`; `(q̈_u, q̈_j)` from the two rows
//!   `∇φ·q̈ = ÿ1(q) − q̇ᵀ∇²φ q̇` (the unactuated equation of motion, which
//!   `φ̈ = ÿ1(q)` is) and `∇ÿ1·q̈ = y1⁽⁴⁾ − q̇ᵀ∇²ÿ1 q̇`.
//! * Inputs: `B u = D(q) q̈ + h(q, q̇)`, solved in least squares (`BᵀB u = Bᵀ(D q̈ + h)`;
//!   the unactuated row holds by the accelerations' first row).
//! * Back to the state: Newton on `(φ, ÿ1)(q) = (y1, ÿ1)` in `(q_u, q_j)` (the inverse
//!   is local: it starts from a nearby configuration the caller gives) in `f64`, then
//!   two Newton steps in the caller's scalar. At the `f64` root each step doubles the
//!   order to which the derivative parts are exact (implicit-function theorem), so
//!   first- and second-order duals come out exact. The velocities solve
//!   `J (q̇_u, q̇_j) = (ẏ1 − Σ_k ∂φ/∂q_k ẏ_k, y1⁽³⁾ − Σ_k ∂ÿ1/∂q_k ẏ_k)`,
//!   `J = ∂(φ, ÿ1)/∂(q_u, q_j)`: the inverse's domain is where `J` is regular.

use super::{FlatPoint, Model, ModelError, Scalar};
use crate::numeric::solve;
use num_dual::{Dual, Dual2};

/// Newton iterations (in `f64`) before the inverse gives up.
const MAX_NEWTON: usize = 50;

/// Which coordinates the flat output of the class is made of.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FlatClassOutput {
    /// The unactuated coordinate `q_u` (`q1` in the shipped models).
    pub unactuated: usize,
    /// The actuated coordinate `q_j` that `(y1, ÿ1)` fixes together with `q_u`.
    pub pair: usize,
    /// The other components: `y_k = q_k` for these coordinates, in order.
    pub others: Vec<usize>,
}

impl FlatClassOutput {
    /// Number of components of `y` (`y1` and one per other coordinate).
    pub fn components(&self) -> usize {
        1 + self.others.len()
    }
}

/// Whether `m`'s flat output is the class's vector one: `m` is in the class and
/// has no two-coordinate flat inverse of its own ([`Model::is_flat`]), so its flat
/// planning and tracking go through this module.
pub fn is_vector<M: Model>(m: &M) -> bool {
    !m.is_flat() && m.flat_class().is_some()
}

/// What a state `(q, q̇)` fixes of the flat output.
#[derive(Clone, Debug, PartialEq)]
pub struct StateJet<D> {
    /// `y1, ẏ1, ÿ1, y1⁽³⁾`.
    pub y1: [D; 4],
    /// `(y_k, ẏ_k)` per other component.
    pub others: Vec<[D; 2]>,
}

/// The flat output's derivatives at one time, as a planner's trajectory gives them.
#[derive(Clone, Debug, PartialEq)]
pub struct FlatJet<D> {
    /// `y1 … y1⁽⁴⁾`.
    pub y1: [D; 5],
    /// `y_k, ẏ_k, ÿ_k` per other component.
    pub others: Vec<[D; 3]>,
}

fn spec<M: Model>(m: &M) -> Result<FlatClassOutput, ModelError> {
    m.flat_class().ok_or_else(|| ModelError::NotFlat {
        model: m.name().to_string(),
        reason: "outside the checked flatness class (`flatwalk derive NAME --flatness` says why)"
            .into(),
    })
}

/// `(φ, ÿ1)` at `q` and their derivatives along `v`.
fn along<M: Model, D: Scalar>(m: &M, q: &[D], v: &[D]) -> Result<[[D; 2]; 2], ModelError> {
    let qs: Vec<Dual<D>> = q.iter().zip(v).map(|(a, b)| Dual::new(*a, *b)).collect();
    let r = m.flat_class_values(&qs)?;
    Ok([[r[0].re, r[0].eps], [r[1].re, r[1].eps]])
}

/// Second derivatives of `(φ, ÿ1)` along `v`: `vᵀ∇²φ v`, `vᵀ∇²ÿ1 v`.
fn curvature<M: Model, D: Scalar>(m: &M, q: &[D], v: &[D]) -> Result<[D; 2], ModelError> {
    let zero = D::from(0.0);
    let qs: Vec<Dual2<D>> = q
        .iter()
        .zip(v)
        .map(|(a, b)| Dual2::new(*a, *b, zero))
        .collect();
    let r = m.flat_class_values(&qs)?;
    Ok([r[0].v2, r[1].v2])
}

fn unit<D: Scalar>(n: usize, i: usize) -> Vec<D> {
    (0..n)
        .map(|k| D::from(if k == i { 1.0 } else { 0.0 }))
        .collect()
}

/// `J = ∂(φ, ÿ1)/∂(q_u, q_j)` (row-major) and the values `(φ, ÿ1)` at `q`.
fn pair_jacobian<M: Model, D: Scalar>(
    m: &M,
    f: &FlatClassOutput,
    q: &[D],
) -> Result<([D; 4], [D; 2]), ModelError> {
    let n = q.len();
    let a = along(m, q, &unit(n, f.unactuated))?;
    let b = along(m, q, &unit(n, f.pair))?;
    Ok(([a[0][1], b[0][1], a[1][1], b[1][1]], [a[0][0], a[1][0]]))
}

/// `J x = r` for the 2×2 `J`; an error naming the pair where `J` is singular.
fn solve2<M: Model, D: Scalar>(
    m: &M,
    f: &FlatClassOutput,
    j: [D; 4],
    r: [D; 2],
) -> Result<[D; 2], ModelError> {
    let (mut a, mut b) = (j.to_vec(), r.to_vec());
    let c = m.coordinates();
    solve(
        &mut a,
        &mut b,
        2,
        &format!(
            "flat inverse (∂(φ, ÿ1)/∂({}, {}), outside the inverse's domain)",
            c[f.unactuated], c[f.pair]
        ),
    )?;
    Ok([b[0], b[1]])
}

/// The flat output's derivatives that the state `(q, q̇)` fixes.
pub fn state_jet<M: Model, D: Scalar>(m: &M, q: &[D], dq: &[D]) -> Result<StateJet<D>, ModelError> {
    let f = spec(m)?;
    let v = along(m, q, dq)?;
    Ok(StateJet {
        y1: [v[0][0], v[0][1], v[1][0], v[1][1]],
        others: f.others.iter().map(|&k| [q[k], dq[k]]).collect(),
    })
}

/// The flat output's derivatives along a motion through `(q, q̇, q̈)`: the state's
/// ([`state_jet`]), `y1⁽⁴⁾ = ∇ÿ1·q̈ + q̇ᵀ∇²ÿ1 q̇` and `ÿ_k = q̈_k`.
pub fn motion_jet<M: Model, D: Scalar>(
    m: &M,
    q: &[D],
    dq: &[D],
    ddq: &[D],
) -> Result<FlatJet<D>, ModelError> {
    let f = spec(m)?;
    let s = state_jet(m, q, dq)?;
    let y4 = curvature(m, q, dq)?[1] + along(m, q, ddq)?[1][1];
    Ok(FlatJet {
        y1: [s.y1[0], s.y1[1], s.y1[2], s.y1[3], y4],
        others: f.others.iter().map(|&k| [q[k], dq[k], ddq[k]]).collect(),
    })
}

/// `q̈` at the state `(q, q̇)` for `y1⁽⁴⁾ = y1_4` and `ÿ_k = others_dd` (the other
/// components' second derivatives, in [`FlatClassOutput::others`]' order).
pub fn accelerations<M: Model, D: Scalar>(
    m: &M,
    q: &[D],
    dq: &[D],
    y1_4: D,
    others_dd: &[D],
) -> Result<Vec<D>, ModelError> {
    let f = spec(m)?;
    let n = q.len();
    let mut ddq = vec![D::from(0.0); n];
    for (&k, &v) in f.others.iter().zip(others_dd) {
        ddq[k] = v;
    }
    let (j, val) = pair_jacobian(m, &f, q)?;
    let known = along(m, q, &ddq)?;
    let curv = curvature(m, q, dq)?;
    let x = solve2(
        m,
        &f,
        j,
        [val[1] - curv[0] - known[0][1], y1_4 - curv[1] - known[1][1]],
    )?;
    ddq[f.unactuated] = x[0];
    ddq[f.pair] = x[1];
    Ok(ddq)
}

/// The inputs `u` with `B u = D(q) q̈ + h(q, q̇)` (least squares: `BᵀB u = Bᵀ(D q̈ + h)`).
pub fn inputs<M: Model, D: Scalar>(
    m: &M,
    q: &[D],
    dq: &[D],
    ddq: &[D],
) -> Result<Vec<D>, ModelError> {
    let n = q.len();
    let (d, h, b) = (m.mass_matrix(q), m.bias(q, dq), m.input_map());
    let nu = b.len() / n.max(1);
    let tau: Vec<D> = (0..n)
        .map(|i| (0..n).fold(h[i], |s, j| s + d[i * n + j] * ddq[j]))
        .collect();
    let mut btb = vec![D::from(0.0); nu * nu];
    let mut rhs = vec![D::from(0.0); nu];
    for a in 0..nu {
        for c in 0..nu {
            btb[a * nu + c] = D::from((0..n).map(|i| b[i * nu + a] * b[i * nu + c]).sum::<f64>());
        }
        rhs[a] = (0..n).fold(D::from(0.0), |s, i| s + tau[i] * b[i * nu + a]);
    }
    solve(
        &mut btb,
        &mut rhs,
        nu,
        "BᵀB (the input map's columns are dependent)",
    )?;
    Ok(rhs)
}

/// The state, accelerations and inputs of the flat jet `y`, the inverse started
/// from the configuration `start` (a nearby one: the previous sample's).
pub fn inverse<M: Model, D: Scalar>(
    m: &M,
    y: &FlatJet<D>,
    start: &[f64],
) -> Result<FlatPoint<D>, ModelError> {
    let f = spec(m)?;
    let n = m.dof();
    crate::numeric::check_len("start", start, n)?;
    crate::numeric::check_len("other flat components", &y.others, f.others.len())?;
    let (u, j) = (f.unactuated, f.pair);
    // The root in f64.
    let mut q0 = start.to_vec();
    for (&k, v) in f.others.iter().zip(&y.others) {
        q0[k] = v[0].re();
    }
    let target = [y.y1[0].re(), y.y1[2].re()];
    let scale = 1.0 + target[0].abs() + target[1].abs();
    let mut converged = false;
    for _ in 0..MAX_NEWTON {
        let (jm, val) = pair_jacobian(m, &f, &q0)?;
        let r = [val[0] - target[0], val[1] - target[1]];
        if r[0].abs().max(r[1].abs()) <= 1e-14 * scale {
            converged = true;
            break;
        }
        let s = solve2(m, &f, jm, r)?;
        q0[u] -= s[0];
        q0[j] -= s[1];
        if !(q0[u].is_finite() && q0[j].is_finite()) {
            break;
        }
        if s[0].abs().max(s[1].abs()) <= 1e-15 * (1.0 + q0[u].abs() + q0[j].abs()) {
            converged = true;
            break;
        }
    }
    if !converged {
        return Err(ModelError::Singular {
            what: format!(
                "flat inverse (no convergence from {start:?} for y1 = {}, ÿ1 = {}: outside the \
                 domain, or start nearer the state)",
                target[0], target[1]
            ),
        });
    }
    // Two Newton steps in D lift the root's derivative parts.
    let mut q: Vec<D> = q0.iter().map(|&v| D::from(v)).collect();
    for (&k, v) in f.others.iter().zip(&y.others) {
        q[k] = v[0];
    }
    for _ in 0..2 {
        let (jm, val) = pair_jacobian(m, &f, &q)?;
        let s = solve2(m, &f, jm, [val[0] - y.y1[0], val[1] - y.y1[2]])?;
        q[u] -= s[0];
        q[j] -= s[1];
    }
    let mut dq = vec![D::from(0.0); n];
    for (&k, v) in f.others.iter().zip(&y.others) {
        dq[k] = v[1];
    }
    let (jm, _) = pair_jacobian(m, &f, &q)?;
    let known = along(m, &q, &dq)?;
    let x = solve2(m, &f, jm, [y.y1[1] - known[0][1], y.y1[3] - known[1][1]])?;
    dq[u] = x[0];
    dq[j] = x[1];
    let others_dd: Vec<D> = y.others.iter().map(|v| v[2]).collect();
    let ddq = accelerations(m, &q, &dq, y.y1[4], &others_dd)?;
    let u_in = inputs(m, &q, &dq, &ddq)?;
    Ok(FlatPoint {
        q,
        dq,
        ddq,
        u: u_in,
    })
}

/// The largest `|ÿ1|` over a full turn of the unactuated coordinate, the others
/// at `q`: the (40)-type bound of the inverse's domain (`|ÿ1| < ÿ_max`) where `ÿ1`
/// depends on `q_u` alone, as in the class's shipped models.
pub fn ydd_max<M: Model>(m: &M, q: &[f64]) -> Result<f64, ModelError> {
    let f = spec(m)?;
    let mut qs = q.to_vec();
    let mut best = 0.0f64;
    for i in 0..=720 {
        qs[f.unactuated] = -std::f64::consts::PI + i as f64 * std::f64::consts::PI / 360.0;
        best = best.max(m.flat_class_values(&qs)?[1].abs());
    }
    Ok(best)
}
