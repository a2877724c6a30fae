//! Model-generic starting data: the pre-impact configuration on the
//! switching surface for a step length, the model's time scale, and the
//! straight-line initial guess from the relabelled post-impact
//! configuration to the pre-impact one.

use super::dynamics;
use super::layout::{Layout, PERIOD, T_MID, T_REV};
use model_dsl::runtime::Model;
use num_dual::Dual64;

/// Why no starting configuration exists.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GuessError {
    /// The contact point never reaches the ground ahead of the stance foot at this distance.
    #[error(
        "model `{model}`: no configuration puts the contact point on the ground {step} ahead of the stance foot (switching surface z_c = 0 with x_c = −{step} < 0 has no solution)"
    )]
    NoContactAhead {
        /// Model name.
        model: String,
        /// The step length asked for.
        step: f64,
    },
    /// The impact map is singular there.
    #[error(
        "model `{model}`: the impact map is singular at the pre-impact configuration: {reason}"
    )]
    SingularImpact {
        /// Model name.
        model: String,
        /// The model's message.
        reason: String,
    },
}

/// Contact point residual `p(q) − (−L, 0)` and its Jacobian in `(q₀, q₁)`
/// (other coordinates held).
fn residual<M: Model>(model: &M, q: &[f64], step: f64) -> ([f64; 2], [[f64; 2]; 2]) {
    let mut jac = [[0.0; 2]; 2];
    let mut val = [0.0; 2];
    #[allow(clippy::needless_range_loop)] // c is a column of both jac and the seed
    for c in 0..2 {
        let qd: Vec<Dual64> = q
            .iter()
            .enumerate()
            .map(|(i, &v)| Dual64::new(v, if i == c { 1.0 } else { 0.0 }))
            .collect();
        let p = model.swing_foot(&qd);
        val = [p[0].re + step, p[1].re];
        jac[0][c] = p[0].eps;
        jac[1][c] = p[1].eps;
    }
    (val, jac)
}

/// Largest distance of the contact point from the stance foot over a scan
/// of the first two coordinates (the others at 0).
pub fn reach<M: Model>(model: &M) -> f64 {
    let n = model.dof();
    let mut best: f64 = 0.0;
    for i in 0..48 {
        for j in 0..48 {
            let mut q = vec![0.0; n];
            q[0] = -std::f64::consts::PI + 2.0 * std::f64::consts::PI * i as f64 / 48.0;
            if n > 1 {
                q[1] = 2.0 * std::f64::consts::PI * j as f64 / 48.0;
            }
            let p = model.swing_foot(&q);
            best = best.max((p[0] * p[0] + p[1] * p[1]).sqrt());
        }
    }
    best
}

/// The pre-impact configuration with the contact point at `(−step, 0)`:
/// coordinates `q₂…` held at `rest`, `(q₀, q₁)` by Newton from every
/// point of a scan that lands there, keeping the solution of largest
/// potential energy (the walker upright, not folded under the ground).
pub fn pre_impact_configuration<M: Model>(
    model: &M,
    step: f64,
    rest: &[f64],
) -> Result<Vec<f64>, GuessError> {
    let n = model.dof();
    let none = || GuessError::NoContactAhead {
        model: model.name().to_string(),
        step,
    };
    if n < 2 || step.is_nan() || step <= 0.0 {
        return Err(none());
    }
    let mut best: Option<(f64, Vec<f64>)> = None;
    let m = 24;
    for i in 0..m {
        for j in 0..m {
            let mut q = vec![0.0; n];
            q[2..].copy_from_slice(&rest[..n - 2]);
            q[0] = -std::f64::consts::PI + 2.0 * std::f64::consts::PI * (i as f64 + 0.5) / m as f64;
            q[1] = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / m as f64;
            let mut ok = false;
            for _ in 0..30 {
                let (r, jm) = residual(model, &q, step);
                if r[0].abs().max(r[1].abs()) < 1e-13 {
                    ok = true;
                    break;
                }
                let det = jm[0][0] * jm[1][1] - jm[0][1] * jm[1][0];
                if det.abs() < 1e-12 {
                    break;
                }
                let d0 = (jm[1][1] * r[0] - jm[0][1] * r[1]) / det;
                let d1 = (jm[0][0] * r[1] - jm[1][0] * r[0]) / det;
                q[0] -= d0.clamp(-0.5, 0.5);
                q[1] -= d1.clamp(-0.5, 0.5);
            }
            if !ok {
                continue;
            }
            // Wrap into (−π, π] × (0, 2π] so mirror copies compare equal.
            let tau = 2.0 * std::f64::consts::PI;
            q[0] -= tau * ((q[0] + std::f64::consts::PI) / tau).floor();
            q[1] -= tau * (q[1] / tau).floor();
            let v = model.potential_energy(&q);
            if best.as_ref().is_none_or(|(bv, _)| v > *bv + 1e-12) {
                best = Some((v, q));
            }
        }
    }
    best.map(|b| b.1).ok_or_else(none)
}

/// The model's time scale `τ` at the mid-step configuration between `q⁺` and `q⁻`
/// (`1` if the first coordinate has no pendulum curvature).
pub fn time_scale<M: Model>(model: &M, q_plus: &[f64], q_minus: &[f64]) -> f64 {
    let mid: Vec<f64> = q_plus
        .iter()
        .zip(q_minus)
        .map(|(a, b)| 0.5 * (a + b))
        .collect();
    dynamics::time_scale(model, &mid).unwrap_or(1.0)
}

/// The guessed swing reversal time `t_r` as a fraction of the period (the
/// flat gaits reverse at 2–8 % of the step).
pub const REVERSAL_GUESS: f64 = 0.05;

/// The straight-line guess: `q` linear from `q⁺ = Δ_q(q⁻)` to `q⁻` over
/// `[0, period]`, `q̇` constant, `u = 0`, `t_m = period / 2` (and, with
/// the swing reversal, `t_r = REVERSAL_GUESS × period`).
pub fn straight_line<M: Model>(
    model: &M,
    layout: &Layout,
    q_minus: &[f64],
    period: f64,
) -> Result<Vec<f64>, GuessError> {
    let n = model.dof();
    let imp = model
        .impact(q_minus, &vec![0.0; n])
        .map_err(|e| GuessError::SingularImpact {
            model: model.name().to_string(),
            reason: e.to_string(),
        })?;
    let q_plus = imp.q_plus;
    let mut x = vec![0.0; layout.n_vars()];
    x[PERIOD] = period;
    x[T_MID] = 0.5 * period;
    if layout.reversal > 0 {
        x[T_REV] = REVERSAL_GUESS * period;
    }
    let (_, t_mid, t_rev) = layout.times(&x);
    for p in 0..layout.points() {
        let s = layout.time(p, period, t_mid, t_rev) / period;
        let w = layout.point(p);
        for i in 0..n {
            x[w + i] = q_plus[i] + s * (q_minus[i] - q_plus[i]);
            x[w + n + i] = (q_minus[i] - q_plus[i]) / period;
        }
    }
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn biped2_pre_impact_is_the_symmetric_configuration() {
        // Equal legs: foot at (−L, 0) with the hip up is q1 = −asin(L/2), q2 = π − 2 q1.
        let m = models::Biped2::default();
        let l = 2.0 * (std::f64::consts::PI / 9.0).sin();
        let q = pre_impact_configuration(&m, l, &[]).unwrap();
        let q1 = -std::f64::consts::PI / 9.0;
        assert!((q[0] - q1).abs() < 1e-10, "{q:?}");
        assert!(
            (q[1] - (std::f64::consts::PI - 2.0 * q1)).abs() < 1e-10,
            "{q:?}"
        );
    }

    #[test]
    fn too_long_a_step_is_a_clear_error() {
        let m = models::Compass::default();
        let e = pre_impact_configuration(&m, 2.5, &[]).unwrap_err();
        assert!(
            e.to_string().contains("compass") && e.to_string().contains("ahead"),
            "{e}"
        );
    }
}
