//! Multiple-shooting re-simulation of a collocation gait: the nonlinear dynamics
//! under the interpolated input, integrated over every interval from the *planned*
//! state at its start node (adaptive Dormand–Prince 5(4), the same tolerances as
//! [`super::sim`]), compared with the interpolant on the way and at the interval's
//! end; periodicity from the last interval's end through the derived impact map.
//!
//! This checks what the defects claim (the trajectory satisfies the dynamics) with
//! errors that are not amplified by the open-loop flow. A single open-loop replay
//! of the whole step ([`super::sim::simulate`]) multiplies every local error by the
//! flow's amplification, `‖∂z(T)/∂z(0)‖`, which is about 7.5e3 for the five-link
//! `kneed_biped` gait (`planner/examples/open_loop.rs`): no discretisation makes that
//! replay track an unstable gait without feedback.

use super::dynamics;
use super::interp::Interpolant;
use super::sim::weight;
use crate::dopri::dp_step;
use model_dsl::runtime::Model;
use serde::Serialize;

/// What the per-interval re-simulation found. Deviations are of the state
/// `z = (q, q̇)` weighted per component (`w`, the caller's scales: `1` for
/// `q`, the time scale `τ` for `q̇` in verification).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ShootingReport {
    /// `max_i w_i |z_sim,i(t) − z_plan,i(t)|` over every interval, each started on the plan.
    pub max_deviation: f64,
    /// The interval where it is largest.
    pub worst_interval: usize,
    /// `max_i w_i |Δ(z_sim(T)) − z(0)|_i`, `z_sim(T)` from the last interval.
    pub periodicity_error: f64,
    /// Why an integration stopped early, if one did.
    pub stopped: Option<String>,
}

/// Re-simulate every interval of `ip` (of `intervals` intervals) on `model`,
/// deviations weighted by `w` (`2n` values; a missing one is `1`).
pub fn shoot<M: Model>(model: &M, ip: &Interpolant, intervals: usize, w: &[f64]) -> ShootingReport {
    let n = model.dof();
    let f = |t: f64, z: &[f64]| -> Option<Vec<f64>> {
        let (_, u) = ip.eval(t);
        let ddq = dynamics::accelerations(model, &z[..n], &z[n..], &u)?;
        Some(z[n..].iter().copied().chain(ddq).collect())
    };
    let mut rep = ShootingReport {
        max_deviation: 0.0,
        worst_interval: 0,
        periodicity_error: f64::INFINITY,
        stopped: None,
    };
    let (rtol, atol) = (1e-10, 1e-12);
    let mut last = None;
    for k in 0..intervals {
        let (t0, len) = ip.interval(k);
        let end = t0 + len;
        let (mut t, mut z) = (t0, ip.eval(t0).0);
        let mut h = len / 4.0;
        let mut attempts = 0;
        while t < end && rep.stopped.is_none() {
            attempts += 1;
            if attempts > 20_000 || h < 1e-12 * len.max(1e-300) {
                rep.stopped = Some(format!(
                    "interval {k}: stopped at t = {t:.4}: step {h:.1e} or step budget"
                ));
                break;
            }
            h = h.min(end - t);
            let Some((zn, err)) = dp_step(&f, t, &z, h) else {
                h *= 0.25;
                continue;
            };
            let scale = atol + rtol * z.iter().chain(&zn).fold(0.0f64, |a, v| a.max(v.abs()));
            if !err.is_finite() || zn.iter().any(|v| !v.is_finite()) {
                h *= 0.25;
                continue;
            }
            if err > scale {
                h *= (0.9 * (scale / err).powf(0.2)).max(0.2);
                continue;
            }
            t = if end - t <= h { end } else { t + h };
            z = zn;
            let zp = ip.eval(t).0;
            let d = (0..2 * n)
                .map(|i| weight(w, i) * (z[i] - zp[i]).abs())
                .fold(0.0, f64::max);
            if d > rep.max_deviation {
                rep.max_deviation = d;
                rep.worst_interval = k;
            }
            h *= (0.9 * (scale / err.max(1e-300)).powf(0.2)).clamp(0.2, 5.0);
        }
        if k + 1 == intervals {
            last = Some(z);
        }
    }
    if rep.stopped.is_none()
        && let Some(zt) = last
        && let Ok(imp) = model.impact(&zt[..n], &zt[n..])
    {
        let z0 = ip.eval(0.0).0;
        rep.periodicity_error = imp
            .q_plus
            .iter()
            .chain(&imp.dq_plus)
            .zip(&z0)
            .enumerate()
            .map(|(i, (a, b))| weight(w, i) * (a - b).abs())
            .fold(0.0, f64::max);
    }
    rep
}
