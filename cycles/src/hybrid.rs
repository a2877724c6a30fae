//! The hybrid system: continuous phase `D(q) q̈ + h(q, q̇) = B u` integrated by the
//! classical fixed-step Runge–Kutta method (RK4, step `dt`), the event "swing foot
//! at height 0, going down, at least `min_ahead` ahead of the stance foot"
//! (ahead = towards −x, the walking direction of every model here), located
//! inside the last step by safeguarded Newton on the step length, then the
//! model's impact map with relabelling.
//!
//! The integrator is fixed-step on purpose: the stride map is then one fixed
//! sequence of arithmetic whose exact derivative num-dual computes (see
//! [`mod@crate::stride`]). The `dt` default (`2e−3` model time units) gives RK4 errors
//! far below the tolerances used here (checked against halved `dt` in the tests).

use crate::control::{Controller, Controllers};
use model_dsl::runtime::{Model, ModelError, Scalar};
use num_dual::Dual64;
use serde::Serialize;

/// Integrator and event settings.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HybridOptions {
    /// RK4 step (model time units).
    pub dt: f64,
    /// Give up on a step after this time without an impact.
    pub max_time: f64,
    /// The swing foot must be at least this far ahead of the stance foot for a
    /// ground crossing to count as the impact (the feet passing at mid-stance, where
    /// a point foot grazes the ground, is not one).
    pub min_ahead: f64,
    /// The walker has fallen when the stance leg's angle `|q1|` exceeds this.
    pub fall_angle: f64,
}

impl Default for HybridOptions {
    fn default() -> Self {
        Self {
            dt: 2e-3,
            max_time: 20.0,
            min_ahead: 1e-2,
            fall_angle: std::f64::consts::FRAC_PI_2,
        }
    }
}

/// Why a step could not be completed.
#[derive(Clone, Debug, PartialEq, thiserror::Error, Serialize)]
pub enum HybridError {
    /// A model evaluation failed (singular mass matrix or impact system, …).
    #[error("model: {0}")]
    Model(String),
    /// No impact within `max_time`.
    #[error("no impact within t = {0} after the last one")]
    NoImpact(f64),
    /// The stance leg fell past `fall_angle`.
    #[error("fell: q1 = {angle:.3} (|q1| = {:.3}) is past the fall angle at t = {t:.4} after the last impact", angle.abs())]
    Fell {
        /// Time since the last impact.
        t: f64,
        /// `q1` then (signed).
        angle: f64,
    },
    /// The state or the input became NaN/infinite: the flat inverse's domain
    /// (`|ÿ| < 1` for biped2) left, by the tracked state (flat tracking) or by the
    /// planned reference's continuation beyond `T` (open loop, a late impact).
    #[error("state or input not finite at t = {0:.4} after the last impact")]
    NonFinite(f64),
    /// Bad arguments.
    #[error("{0}")]
    Input(String),
}

impl From<ModelError> for HybridError {
    fn from(e: ModelError) -> Self {
        HybridError::Model(e.to_string())
    }
}

/// `ż = (q̇, q̈)` for `z = (q, q̇)`.
pub fn deriv<M: Model, D: Scalar>(
    model: &M,
    ctrl: &Controller<D>,
    t: D,
    z: &[D],
) -> Result<Vec<D>, HybridError> {
    let n = z.len() / 2;
    let (q, dq) = z.split_at(n);
    let u = ctrl.input(model, t, q, dq)?;
    let dm = model.mass_matrix(q);
    let h = model.bias(q, dq);
    let b = model.input_map();
    let nu = u.len();
    let rhs: Vec<D> = (0..n)
        .map(|i| {
            let mut r = -h[i];
            for (k, &uk) in u.iter().enumerate() {
                r += uk * b[i * nu + k];
            }
            r
        })
        .collect();
    let ddq = planner::linalg::solve(n, dm, rhs)
        .ok_or_else(|| HybridError::Model(format!("singular mass matrix at t = {:.4}", t.re())))?;
    Ok(dq.iter().copied().chain(ddq).collect())
}

fn axpy<D: Scalar>(z: &[D], h: D, k: &[D]) -> Vec<D> {
    z.iter().zip(k).map(|(&a, &b)| a + h * b).collect()
}

/// One classical RK4 step of length `h` from `(t, z)`.
pub fn rk4<M: Model, D: Scalar>(
    model: &M,
    ctrl: &Controller<D>,
    t: D,
    z: &[D],
    h: D,
) -> Result<Vec<D>, HybridError> {
    let half = h * 0.5;
    let k1 = deriv(model, ctrl, t, z)?;
    let k2 = deriv(model, ctrl, t + half, &axpy(z, half, &k1))?;
    let k3 = deriv(model, ctrl, t + half, &axpy(z, half, &k2))?;
    let k4 = deriv(model, ctrl, t + h, &axpy(z, h, &k3))?;
    Ok((0..z.len())
        .map(|i| z[i] + h / 6.0 * (k1[i] + (k2[i] + k3[i]) * 2.0 + k4[i]))
        .collect())
}

/// Swing-foot `[x, z]` of state `z`.
pub fn foot<M: Model, D: Scalar>(model: &M, z: &[D]) -> [D; 2] {
    model.swing_foot(&z[..z.len() / 2])
}

/// One continuous phase from a post-impact state, up to the impact event.
#[derive(Clone, Debug)]
pub struct Phase {
    /// Whole RK4 steps before the event step.
    pub n_full: usize,
    /// State after them (at `t = n_full · dt`).
    pub z_last: Vec<f64>,
    /// Length of the last, partial step (event at `n_full · dt + s`).
    pub s: f64,
    /// `∂ height(rk4(z_last, s)) / ∂s` at the event (nonzero: a transversal crossing).
    pub g_s: f64,
    /// Pre-impact state.
    pub pre: Vec<f64>,
    /// Time of the impact since the phase began.
    pub t_impact: f64,
}

/// States `(t, z)` along a phase.
pub type Path = Vec<(f64, Vec<f64>)>;

/// Integrate from `z0` until the impact event; the states on the way go into
/// `path` when given (also when the phase fails: up to the failure).
pub fn phase<M: Model>(
    model: &M,
    ctrls: &Controllers,
    z0: &[f64],
    opts: &HybridOptions,
    mut path: Option<&mut Path>,
) -> Result<Phase, HybridError> {
    if !(opts.dt > 0.0 && opts.max_time > 0.0 && opts.max_time / opts.dt <= 1e7) {
        return Err(HybridError::Input(format!(
            "dt = {} and max_time = {} must be positive, at most 1e7 steps",
            opts.dt, opts.max_time
        )));
    }
    if z0.len() != 2 * model.dof() {
        return Err(HybridError::Input(format!(
            "state has {} entries, model `{}` needs {}",
            z0.len(),
            model.name(),
            2 * model.dof()
        )));
    }
    let dt = opts.dt;
    let mut z = z0.to_vec();
    if let Some(p) = path.as_deref_mut() {
        p.push((0.0, z.clone()));
    }
    let max_k = (opts.max_time / dt).ceil() as usize;
    for k in 0..max_k {
        let t = k as f64 * dt;
        let zn = rk4(model, &ctrls.f, t, &z, dt)?;
        if zn.iter().any(|v| !v.is_finite()) {
            return Err(HybridError::NonFinite(t));
        }
        if zn[0].abs() > opts.fall_angle {
            return Err(HybridError::Fell {
                t: t + dt,
                angle: zn[0],
            });
        }
        let g0 = foot(model, &z)[1];
        let [x1, g1] = foot(model, &zn);
        if g0 > 0.0 && g1 <= 0.0 && x1 < -opts.min_ahead {
            let (s, g_s) = locate(model, ctrls, t, &z, dt, g0, g1)?;
            let pre = rk4(model, &ctrls.f, t, &z, s)?;
            if let Some(p) = path.as_deref_mut() {
                p.push((t + s, pre.clone()));
            }
            return Ok(Phase {
                n_full: k,
                z_last: z,
                s,
                g_s,
                pre,
                t_impact: t + s,
            });
        }
        z = zn;
        if let Some(p) = path.as_deref_mut() {
            p.push((t + dt, z.clone()));
        }
    }
    Err(HybridError::NoImpact(max_k as f64 * dt))
}

/// The event inside the step `(t, z) → +dt`: `s ∈ (0, dt]` with height 0,
/// safeguarded Newton (derivative in `s` by a dual number) inside the bracket.
fn locate<M: Model>(
    model: &M,
    ctrls: &Controllers,
    t: f64,
    z: &[f64],
    dt: f64,
    g0: f64,
    g1: f64,
) -> Result<(f64, f64), HybridError> {
    let zd: Vec<Dual64> = z.iter().map(|&v| Dual64::from(v)).collect();
    let eval = |s: f64| -> Result<(f64, f64), HybridError> {
        let zs = rk4(model, &ctrls.d, Dual64::from(t), &zd, Dual64::new(s, 1.0))?;
        let g = foot(model, &zs)[1];
        Ok((g.re, g.eps))
    };
    let (mut lo, mut hi) = (0.0, dt);
    // Secant start, then Newton; fall back to bisection outside the bracket.
    let mut s = dt * g0 / (g0 - g1);
    let (mut g, mut gs) = eval(s)?;
    for _ in 0..60 {
        if g > 0.0 {
            lo = s
        } else {
            hi = s
        }
        if g.abs() < 1e-16 || hi - lo < 1e-15 * dt {
            break;
        }
        let mut next = s - g / gs;
        if !(next > lo && next < hi && next.is_finite()) {
            next = 0.5 * (lo + hi);
        }
        s = next;
        (g, gs) = eval(s)?;
    }
    if gs >= 0.0 || !gs.is_finite() {
        return Err(HybridError::Model(format!(
            "the swing foot touches the ground tangentially at t = {:.4}",
            t + s
        )));
    }
    Ok((s, gs))
}

/// One step of a multi-step simulation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StepRecord {
    /// Step number (0 = the first).
    pub step: usize,
    /// Time from the previous impact to this one.
    pub duration: f64,
    /// State just before this step's impact.
    pub pre_impact: Vec<f64>,
    /// State just after it (relabelled): the next step's start.
    pub post_impact: Vec<f64>,
    /// Impulse on the landing foot `[tangential, normal]`.
    pub impulse: [f64; 2],
    /// Distance from the stance foot to the landing foot along the ground.
    pub step_length: f64,
}

/// A multi-step hybrid simulation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Simulation {
    /// Coordinate names (the state is `(q, q̇)` in this order).
    pub coordinates: Vec<String>,
    /// Initial post-impact state.
    pub initial: Vec<f64>,
    /// Completed steps.
    pub steps: Vec<StepRecord>,
    /// `(step, time since that step's start, state)` along the way.
    pub path: Vec<(usize, f64, Vec<f64>)>,
    /// Why it stopped before the requested number of steps (`None`: it did not).
    pub stopped: Option<HybridError>,
}

/// Simulate `steps` steps from the post-impact state `z0`, keeping every
/// `record_every`-th RK4 state of each step and its last state in
/// [`Simulation::path`] (`0`: no path).
pub fn simulate<M: Model>(
    model: &M,
    ctrls: &Controllers,
    z0: &[f64],
    steps: usize,
    opts: &HybridOptions,
    record_every: usize,
) -> Simulation {
    let n = model.dof();
    let mut sim = Simulation {
        coordinates: model.coordinates(),
        initial: z0.to_vec(),
        steps: Vec::new(),
        path: Vec::new(),
        stopped: None,
    };
    let mut z = z0.to_vec();
    for k in 0..steps {
        let mut path = Vec::new();
        let result = phase(
            model,
            ctrls,
            &z,
            opts,
            (record_every > 0).then_some(&mut path),
        );
        let last = path.len().saturating_sub(1);
        sim.path.extend(
            path.into_iter()
                .enumerate()
                .filter(|(i, _)| i % record_every.max(1) == 0 || *i == last)
                .map(|(_, (t, s))| (k, t, s)),
        );
        let ph = match result {
            Ok(p) => p,
            Err(e) => {
                sim.stopped = Some(e);
                break;
            }
        };
        let imp = match model.impact(&ph.pre[..n], &ph.pre[n..]) {
            Ok(i) => i,
            Err(e) => {
                sim.stopped = Some(e.into());
                break;
            }
        };
        let post: Vec<f64> = imp.q_plus.iter().chain(&imp.dq_plus).copied().collect();
        sim.steps.push(StepRecord {
            step: k,
            duration: ph.t_impact,
            step_length: foot(model, &ph.pre)[0].abs(),
            pre_impact: ph.pre,
            post_impact: post.clone(),
            impulse: imp.impulse,
        });
        z = post;
    }
    sim
}
