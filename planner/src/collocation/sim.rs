//! Re-simulation of a collocation gait: the nonlinear dynamics of any
//! model under the interpolated input `u(t)`, from the planned start state,
//! integrated by adaptive Dormand–Prince 5(4) until the contact point reaches
//! the ground ahead of the stance foot (located by bisection). Compared with
//! the interpolant on the way; periodicity through the derived impact map.

use super::dynamics;
use super::interp::Interpolant;
use crate::dopri::dp_step;
use model_dsl::runtime::Model;
use serde::Serialize;

/// What the re-simulation found. State deviations are weighted per
/// component (`w`, the caller's scales: `1` for `q`, `τ` for `q̇` in
/// verification).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SimReport {
    /// Time of the impact event (`None`: none before `1.5 T`).
    pub impact_time: Option<f64>,
    /// `max_i w_i |z_sim,i(t) − z_plan,i(t)|` over accepted steps up to `min(t_impact, T)`.
    pub max_deviation: f64,
    /// `|t_impact − T|`.
    pub period_error: f64,
    /// `max_i w_i |Δ(z_sim(t_impact)) − z(0)|_i`.
    pub periodicity_error: f64,
    /// Touch-downs ahead of the stance foot before `0.98 T`.
    pub early_contacts: Vec<f64>,
    /// Why the integration stopped early, if it did.
    pub stopped: Option<String>,
}

/// Re-simulate the step of `ip` on `model`; an impact counts only with the
/// contact point at least `ahead` in front of the stance foot; deviations
/// weighted by `w` (`2n` values; a missing one is `1`).
pub fn simulate<M: Model>(model: &M, ip: &Interpolant, ahead: f64, w: &[f64]) -> SimReport {
    let n = model.dof();
    let period = ip.period();
    let f = |t: f64, z: &[f64]| -> Option<Vec<f64>> {
        let (_, u) = ip.eval(t);
        let ddq = dynamics::accelerations(model, &z[..n], &z[n..], &u)?;
        Some(z[n..].iter().copied().chain(ddq).collect())
    };
    let event = |z: &[f64]| model.swing_foot(&z[..n]);
    let z0 = ip.eval(0.0).0;
    let (mut t, mut z, mut h) = (0.0, z0.clone(), period / 200.0);
    let mut rep = SimReport {
        impact_time: None,
        max_deviation: 0.0,
        period_error: f64::INFINITY,
        periodicity_error: f64::INFINITY,
        early_contacts: Vec::new(),
        stopped: None,
    };
    let mut pre: Option<Vec<f64>> = None;
    let (rtol, atol) = (1e-10, 1e-12);
    let mut attempts = 0;
    while t < 1.5 * period {
        attempts += 1;
        if attempts > 200_000 || h < 1e-12 * period {
            rep.stopped = Some(format!(
                "stopped at t = {t:.4}: step {h:.1e} or step budget"
            ));
            break;
        }
        h = h.min(period / 50.0);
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
        let (e0, e1) = (event(&z), event(&zn));
        if e0[1] > 0.0 && e1[1] <= 0.0 && e1[0] < -ahead {
            let (mut lo, mut hi) = (0.0, h);
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                match dp_step(&f, t, &z, mid) {
                    Some((zm, _)) if event(&zm)[1] > 0.0 => lo = mid,
                    _ => hi = mid,
                }
            }
            let zi = dp_step(&f, t, &z, hi).map(|r| r.0).unwrap_or(zn.clone());
            let ti = t + hi;
            if rep
                .impact_time
                .is_none_or(|old| (ti - period).abs() < (old - period).abs())
            {
                rep.impact_time = Some(ti);
                pre = Some(zi);
            }
            if ti < 0.98 * period {
                rep.early_contacts.push(ti);
            } else {
                break;
            }
        }
        t += h;
        z = zn;
        if t <= period {
            let zp = ip.eval(t).0;
            let d = (0..2 * n)
                .map(|i| weight(w, i) * (z[i] - zp[i]).abs())
                .fold(0.0, f64::max);
            rep.max_deviation = rep.max_deviation.max(d);
        }
        h *= (0.9 * (scale / err.max(1e-300)).powf(0.2)).clamp(0.2, 5.0);
    }
    if let (Some(ti), Some(zi)) = (rep.impact_time, pre)
        && let Ok(imp) = model.impact(&zi[..n], &zi[n..])
    {
        rep.period_error = (ti - period).abs();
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

/// Weight `i` of `w`, `1` where `w` has none.
pub(super) fn weight(w: &[f64], i: usize) -> f64 {
    w.get(i).copied().unwrap_or(1.0)
}
