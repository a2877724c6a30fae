//! Virtual constraints (the hybrid-zero-dynamics controller of Grizzle and
//! Westervelt), built from any planned gait.
//!
//! A phase `θ = cᵀq` (by default the first coordinate, the stance angle of the
//! models here) must be strictly monotone along the gait; the gait then
//! defines the actuated joints `Bᵀq` as functions of it,
//! `h_d(θ) = Bᵀq_d(t(θ))` with `t(θ)` the inverse of `θ_d(t) = cᵀq_d(t)`, and
//! exactly (no fit)
//! `h_d′ = Bᵀq̇_d / θ̇_d`, `h_d″ = (Bᵀq̈_d θ̇_d − Bᵀq̇_d θ̈_d) / θ̇_d³`.
//! The output `y = Bᵀq − h_d(θ)` has `ÿ = J q̈ − h_d″ θ̇²` with
//! `J = Bᵀ − h_d′ cᵀ`; input–output linearisation
//! `(J D⁻¹ B) u = v + J D⁻¹ h + h_d″ θ̇²`, `v = −k_p y − k_d ẏ`, drives it to
//! zero. On `y = ẏ = 0` (the zero dynamics) only `θ` moves, and the planned
//! orbit lies there and is hybrid invariant (its post-impact state is on it).
//!
//! With one degree of underactuation, the restricted Poincaré map of the zero
//! dynamics in `ζ = ½ p²`, `p = B⊥ D(q) q̇` the momentum conjugate to the
//! unactuated direction `B⊥` (`B⊥ B = 0`), is `ζ⁻ ↦ δ_zero² ζ⁻ − V_zero`, with
//! `δ_zero = B⊥ D(q⁺) Δ(q⁻) σ⁻ / (B⊥ D(q⁻) σ⁻)`, `σ = q̇_d / θ̇_d` and `Δ` the
//! impact map's velocity part. Its multiplier `δ_zero²` decides the gait's
//! stability under this controller as the gains grow. This holds when the
//! kinetic energy does not depend on the unactuated coordinate (an absolute
//! stance angle with the other coordinates relative, as in every shipped
//! biped); [`delta_zero_squared`] computes it by that formula.

use crate::control::JointGains;
use model_dsl::runtime::{Model, ModelError, Scalar};
use planner::collocation::interp::Jet;
use planner::linalg;
use planner::record::GaitTrajectory;

/// Why a gait cannot be turned into virtual constraints.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PhaseError {
    /// `θ` stops or turns along the gait.
    #[error(
        "the phase θ = {phase} is not monotone along the gait: θ̇ changes sign near t = {t:.4} \
         (of T = {period:.4}); virtual constraints need a phase that moves one way through \
         the step"
    )]
    NotMonotone {
        /// The phase as text.
        phase: String,
        /// Where it turns.
        t: f64,
        /// The period.
        period: f64,
    },
    /// A model evaluation failed.
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// The planned gait as virtual constraints `Bᵀq = h_d(θ)`.
#[derive(Clone, Debug)]
pub struct VirtualConstraints<D> {
    traj: GaitTrajectory<D>,
    c: Vec<f64>,
    /// `(t, θ_d(t))` on a grid over `[0, T]`, θ monotone.
    table: Vec<(f64, f64)>,
    gains: JointGains,
}

/// Samples of the phase table.
const SAMPLES: usize = 400;

fn dot<D: Scalar>(c: &[f64], v: &[D]) -> D {
    let mut acc = D::from(0.0);
    for (ci, vi) in c.iter().zip(v) {
        if *ci != 0.0 {
            acc += *vi * *ci;
        }
    }
    acc
}

/// The phase `cᵀq` as text (`q1`, `q1 + q2`, …).
pub fn phase_text<M: Model>(model: &M, c: &[f64]) -> String {
    let names = model.coordinates();
    let parts: Vec<String> = c
        .iter()
        .zip(&names)
        .filter(|(ci, _)| **ci != 0.0)
        .map(|(ci, n)| {
            if *ci == 1.0 {
                n.clone()
            } else {
                format!("{ci}·{n}")
            }
        })
        .collect();
    parts.join(" + ")
}

/// The default phase: the first coordinate.
pub fn default_phase<M: Model>(model: &M) -> Vec<f64> {
    let mut c = vec![0.0; model.dof()];
    if let Some(c0) = c.first_mut() {
        *c0 = 1.0;
    }
    c
}

impl<D: Scalar> VirtualConstraints<D> {
    /// From a planned trajectory, a phase `c` and gains; refused if `θ` is
    /// not strictly monotone along the gait.
    pub fn new<M: Model>(
        model: &M,
        traj: GaitTrajectory<D>,
        c: Vec<f64>,
        gains: JointGains,
    ) -> Result<Self, PhaseError> {
        let period = traj.period();
        let mut table = Vec::with_capacity(SAMPLES + 1);
        let mut sign = 0.0;
        for k in 0..=SAMPLES {
            let t = period * k as f64 / SAMPLES as f64;
            let j = traj.jet(model, D::from(t))?;
            let theta = dot(&c, &j.q).re();
            let rate = dot(&c, &j.dq).re();
            if sign == 0.0 {
                sign = rate.signum();
            }
            if rate == 0.0 || rate.signum() != sign || !rate.is_finite() {
                return Err(PhaseError::NotMonotone {
                    phase: phase_text(model, &c),
                    t,
                    period,
                });
            }
            table.push((t, theta));
        }
        Ok(Self {
            traj,
            c,
            table,
            gains,
        })
    }

    /// The phase's coefficients `c`.
    pub fn phase(&self) -> &[f64] {
        &self.c
    }

    /// The planned jet at the time where the plan's phase is `θ` (a dual
    /// `θ` carries `dt/dθ = 1/θ̇_d`).
    pub fn at_phase<M: Model>(&self, model: &M, theta: D) -> Result<Jet<D>, ModelError> {
        let th = theta.re();
        let (first, last) = (self.table[0], self.table[self.table.len() - 1]);
        let up = last.1 > first.1;
        // Bracket by bisection on the table (θ monotone), else start at an end.
        let k = self
            .table
            .partition_point(|&(_, v)| if up { v < th } else { v > th });
        let mut t = match k {
            0 => first.0,
            k if k >= self.table.len() => last.0,
            k => {
                let (a, b) = (self.table[k - 1], self.table[k]);
                a.0 + (b.0 - a.0) * (th - a.1) / (b.1 - a.1)
            }
        };
        let mut j = self.traj.jet(model, D::from(t))?;
        for _ in 0..4 {
            let (v, r) = (dot(&self.c, &j.q).re(), dot(&self.c, &j.dq).re());
            let step = (v - th) / r;
            t -= step;
            j = self.traj.jet(model, D::from(t))?;
            if step.abs() <= 1e-15 * (1.0 + t.abs()) {
                break;
            }
        }
        let (v, r) = (dot(&self.c, &j.q).re(), dot(&self.c, &j.dq).re());
        // One Newton step in D: the value stays, the derivative part is exact.
        self.traj.jet(model, (theta - v) / r + t)
    }

    /// The input at `(q, q̇)` (module docs).
    pub fn input<M: Model>(&self, model: &M, q: &[D], dq: &[D]) -> Result<Vec<D>, ModelError> {
        let n = q.len();
        let b = model.input_map();
        let nu = b.len() / n.max(1);
        let theta = dot(&self.c, q);
        let rate = dot(&self.c, dq);
        let d = self.at_phase(model, theta)?;
        let (thd, thdd) = (dot(&self.c, &d.dq), dot(&self.c, &d.ddq));
        let col = |j: usize| -> Vec<f64> { (0..n).map(|i| b[i * nu + j]).collect() };
        let singular = |what: &str| ModelError::Singular {
            what: format!("{what} of `{}` (virtual constraints)", model.name()),
        };
        let dm = model.mass_matrix(q);
        let h = model.bias(q, dq);
        let w = linalg::solve(n, dm.clone(), h).ok_or_else(|| singular("mass matrix"))?;
        let mut cols = Vec::with_capacity(nu);
        for j in 0..nu {
            let bj: Vec<D> = col(j).into_iter().map(D::from).collect();
            cols.push(linalg::solve(n, dm.clone(), bj).ok_or_else(|| singular("mass matrix"))?);
        }
        let mut a = vec![D::from(0.0); nu * nu];
        let mut rhs = Vec::with_capacity(nu);
        for i in 0..nu {
            let bi = col(i);
            let a_i = dot(&bi, &d.dq);
            let hp = a_i / thd;
            let hpp = (dot(&bi, &d.ddq) * thd - a_i * thdd) / (thd * thd * thd);
            // J_i = B_iᵀ − h′_i cᵀ applied to a vector.
            let jv = |v: &[D]| dot(&bi, v) - hp * dot(&self.c, v);
            let y = dot(&bi, q) - dot(&bi, &d.q);
            let dy = dot(&bi, dq) - hp * rate;
            for (k, cw) in cols.iter().enumerate() {
                a[i * nu + k] = jv(cw);
            }
            let v = -(y * self.gains.kp) - dy * self.gains.kd;
            rhs.push(v + jv(&w) + hpp * rate * rate);
        }
        linalg::solve(nu, a, rhs).ok_or_else(|| singular("decoupling matrix J D⁻¹ B"))
    }
}

/// The gait's `δ_zero²` for the phase `c` (module docs; one degree of
/// underactuation). `None` if the model has more than one unactuated direction.
pub fn delta_zero_squared<M: Model>(
    model: &M,
    traj: &GaitTrajectory<f64>,
    c: &[f64],
) -> Result<Option<f64>, ModelError> {
    let n = model.dof();
    let b = model.input_map();
    let nu = b.len() / n.max(1);
    if nu + 1 != n {
        return Ok(None);
    }
    let perp = left_null(&b, n, nu).ok_or_else(|| ModelError::Singular {
        what: format!("input map of `{}` (rank below {nu})", model.name()),
    })?;
    let pre = traj.jet(model, traj.period())?;
    let rate = dot(c, &pre.dq);
    let sigma: Vec<f64> = pre.dq.iter().map(|v| v / rate).collect();
    let imp = model.impact(&pre.q, &sigma)?;
    let momentum = |q: &[f64], v: &[f64]| {
        let dm = model.mass_matrix(q);
        (0..n)
            .map(|i| perp[i] * (0..n).map(|j| dm[i * n + j] * v[j]).sum::<f64>())
            .sum::<f64>()
    };
    let delta = momentum(&imp.q_plus, &imp.dq_plus) / momentum(&pre.q, &sigma);
    Ok(Some(delta * delta))
}

/// A unit vector `w` with `wᵀB = 0` (`B` is `n × nu`, rank `nu = n − 1`).
fn left_null(b: &[f64], n: usize, nu: usize) -> Option<Vec<f64>> {
    // Project each unit vector off the columns of B; keep the largest rest.
    let btb: Vec<f64> = (0..nu * nu)
        .map(|k| {
            (0..n)
                .map(|i| b[i * nu + k / nu] * b[i * nu + k % nu])
                .sum()
        })
        .collect();
    let mut best: Option<Vec<f64>> = None;
    for e in 0..n {
        let bte: Vec<f64> = (0..nu).map(|j| b[e * nu + j]).collect();
        let coef = linalg::solve(nu, btb.clone(), bte)?;
        let mut w: Vec<f64> = (0..n)
            .map(|i| -(0..nu).map(|j| b[i * nu + j] * coef[j]).sum::<f64>())
            .collect();
        w[e] += 1.0;
        let norm = w.iter().map(|v| v * v).sum::<f64>().sqrt();
        if best
            .as_ref()
            .is_none_or(|bw| norm > bw.iter().map(|v| v * v).sum::<f64>().sqrt())
        {
            best = Some(w);
        }
    }
    let w = best?;
    let norm = w.iter().map(|v| v * v).sum::<f64>().sqrt();
    (norm > 1e-9).then(|| w.iter().map(|v| v / norm).collect())
}
