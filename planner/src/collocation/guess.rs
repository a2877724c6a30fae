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
        "model `{model}`: no configuration puts the contact point on the ground {step} ahead of the stance foot (switching surface z_c = 0 with x_c = −{step} < 0 has no solution{found}){hint}"
    )]
    NoContactAhead {
        /// Model name.
        model: String,
        /// The step length asked for.
        step: f64,
        /// What the projection reached (empty when it was not tried).
        found: String,
        /// What to do about it (empty when nothing applies).
        hint: String,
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

/// Contact point residual `r(q) = p(q) − (−L, 0)` and its `2 × n` Jacobian
/// in all coordinates (one dual sweep per coordinate).
fn residual<M: Model>(model: &M, q: &[f64], step: f64) -> ([f64; 2], [Vec<f64>; 2]) {
    let n = q.len();
    let mut jac = [vec![0.0; n], vec![0.0; n]];
    let mut val = [0.0; 2];
    #[allow(clippy::needless_range_loop)] // c is a column of both jac and the seed
    for c in 0..n {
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

/// `Jᵀ (J Jᵀ)⁻¹ v` for a `2 × n` `J`: the minimum-norm `d` with `J d = v`
/// (`None` when the rows of `J` are numerically dependent).
fn min_norm_solve(jac: &[Vec<f64>; 2], v: [f64; 2]) -> Option<Vec<f64>> {
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let (a, b, c) = (
        dot(&jac[0], &jac[0]),
        dot(&jac[0], &jac[1]),
        dot(&jac[1], &jac[1]),
    );
    let det = a * c - b * b;
    // Relative to the rows' lengths: a rank-one J (a straight chain along the
    // ground normal) has det ≈ 0 at any scale.
    if det.is_nan() || det <= 1e-12 * (a * c).max(1e-300) {
        return None;
    }
    let m0 = (c * v[0] - b * v[1]) / det;
    let m1 = (a * v[1] - b * v[0]) / det;
    Some(
        (0..jac[0].len())
            .map(|i| jac[0][i] * m0 + jac[1][i] * m1)
            .collect(),
    )
}

/// Largest change of one coordinate in one Gauss–Newton step (radians).
pub const STEP_LIMIT: f64 = 0.5;

/// Result of [`project`]: the configuration and its residual `|r|∞`.
#[derive(Clone, Debug)]
pub struct Projection {
    /// The last iterate.
    pub q: Vec<f64>,
    /// `max(|x_c + L|, |z_c|)` there.
    pub residual: f64,
    /// Whether it is on the surface (`|r|∞ < 1e-12`).
    pub converged: bool,
}

/// The configuration on the switching surface `x_c(q) = −step, z_c(q) = 0`
/// closest to `q0` by a minimum-norm Gauss–Newton over all coordinates:
/// each iterate is `q0 + Jᵀμ` with `J` the contact Jacobian linearised at the
/// last iterate, `μ` such that the linearised residual vanishes (the first
/// step is `Δq = −Jᵀ(JJᵀ)⁻¹ r(q0)`; its fixed points are on the surface with
/// `q − q0` normal to it, the first-order condition of the least distance).
/// Each step is scaled so that no coordinate moves more than [`STEP_LIMIT`];
/// a last few plain steps `−Jᵀ(JJᵀ)⁻¹ r` polish the residual. With two
/// coordinates this is Newton's method on `r`.
pub fn project<M: Model>(model: &M, step: f64, q0: &[f64]) -> Projection {
    project_holding(model, step, q0, &[])
}

/// [`project`] with the coordinates `held` kept at their values in `q0`
/// (their columns of the contact Jacobian taken as zero).
pub fn project_holding<M: Model>(model: &M, step: f64, q0: &[f64], held: &[usize]) -> Projection {
    let mut q = q0.to_vec();
    let limit = |d: &mut [f64]| {
        let big = d.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        if big > STEP_LIMIT {
            d.iter_mut().for_each(|x| *x *= STEP_LIMIT / big);
        }
    };
    let mut res = f64::INFINITY;
    let norm = |r: [f64; 2]| r[0].abs().max(r[1].abs());
    for it in 0..80 {
        let (r, mut jm) = residual(model, &q, step);
        for &i in held {
            jm[0][i] = 0.0;
            jm[1][i] = 0.0;
        }
        res = norm(r);
        if !res.is_finite() {
            break;
        }
        // Past the distance iteration (or once it stalls on the surface): plain steps.
        let plain = it >= 60;
        let rhs = if plain {
            r
        } else {
            // r + J (q0 − q): the linearised residual at q0.
            let mut v = r;
            for (k, row) in jm.iter().enumerate() {
                v[k] += row
                    .iter()
                    .zip(q0)
                    .zip(&q)
                    .map(|((j, a), b)| j * (a - b))
                    .sum::<f64>();
            }
            v
        };
        let Some(mut d) = min_norm_solve(&jm, rhs) else {
            break;
        };
        // Step from q: plain is −d; distance is (q0 − d) − q.
        let mut dq: Vec<f64> = if plain {
            d.iter().map(|x| -x).collect()
        } else {
            d.iter_mut()
                .zip(q0)
                .zip(&q)
                .map(|((x, a), b)| a - *x - b)
                .collect()
        };
        let size = dq.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        if res < 1e-13 && (plain || size < 1e-12) {
            break;
        }
        limit(&mut dq);
        q.iter_mut().zip(&dq).for_each(|(a, b)| *a += b);
    }
    let (r, _) = residual(model, &q, step);
    let res_now = norm(r);
    if res_now.is_finite() {
        res = res_now;
    }
    Projection {
        converged: res < 1e-12,
        q,
        residual: res,
    }
}

/// [`project`] inside the model's joint limits ([`Model::joint_limits`]): `q0`
/// clamped into its boxes, then projected; a coordinate the projection carries
/// out of its box is held at the bound it crossed and the projection repeated
/// (at most once per limited coordinate).
pub fn project_within_limits<M: Model>(model: &M, step: f64, q0: &[f64]) -> Projection {
    let limits: Vec<(usize, f64, f64)> = model
        .joint_limits()
        .into_iter()
        .filter(|l| l.0 < q0.len())
        .collect();
    let mut q0 = q0.to_vec();
    for &(i, lo, hi) in &limits {
        q0[i] = q0[i].clamp(lo, hi);
    }
    let mut held = Vec::new();
    loop {
        let p = project_holding(model, step, &q0, &held);
        let out: Vec<(usize, f64, f64)> = limits
            .iter()
            .copied()
            .filter(|&(i, lo, hi)| !held.contains(&i) && !(lo..=hi).contains(&p.q[i]))
            .collect();
        if !p.converged || out.is_empty() {
            return p;
        }
        for (i, lo, hi) in out {
            q0[i] = p.q[i].clamp(lo, hi);
            held.push(i);
        }
    }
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

/// The pre-impact configuration with the contact point at `(−step, 0)`.
///
/// With a declared [`Model::nominal_pose`] `q₀`: the surface point closest to
/// `q₀` ([`project`], a minimum-norm Gauss–Newton over all coordinates),
/// inside the joint limits ([`project_within_limits`]).
/// Without one (or if that projection fails): [`project`] from every point of
/// a scan of `(q₀, q₁)` (the other coordinates at the pose's values, 0
/// without one), keeping the solution of largest potential energy (the
/// walker upright, not folded under the ground) — for two-coordinate
/// models, Newton's method from the scan as before.
pub fn pre_impact_configuration<M: Model>(model: &M, step: f64) -> Result<Vec<f64>, GuessError> {
    let n = model.dof();
    let pose = model.nominal_pose().filter(|p| p.len() == n);
    let declared = pose.is_some();
    let none = |found: String| GuessError::NoContactAhead {
        model: model.name().to_string(),
        step,
        found,
        hint: if declared || n <= 2 {
            String::new()
        } else {
            format!(
                "; the projection starts from q = 0 and scattered (q₀, q₁) with the other {} \
                 coordinates at 0: declare a `pose` near a pre-impact stance in the model file \
                 (`pose q1 = …, q4 = …`)",
                n - 2
            )
        },
    };
    if n < 2 || step.is_nan() || step <= 0.0 {
        return Err(none(String::new()));
    }
    let q0 = pose.unwrap_or_else(|| vec![0.0; n]);
    let mut closest = f64::INFINITY;
    if declared {
        let p = project_within_limits(model, step, &q0);
        if p.converged {
            return Ok(p.q);
        }
        closest = p.residual;
    }
    let mut best: Option<(f64, Vec<f64>)> = None;
    let m = 24;
    for i in 0..m {
        for j in 0..m {
            let mut q = q0.clone();
            q[0] = -std::f64::consts::PI + 2.0 * std::f64::consts::PI * (i as f64 + 0.5) / m as f64;
            q[1] = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / m as f64;
            let p = project_within_limits(model, step, &q);
            closest = closest.min(p.residual);
            if !p.converged {
                continue;
            }
            let mut q = p.q;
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
    best.map(|b| b.1).ok_or_else(|| {
        none(if closest.is_finite() {
            format!(
                "; Gauss–Newton over all {n} coordinates reached |r|∞ = {closest:.3e} at best{}",
                if declared {
                    " from the declared `pose` and scattered starts"
                } else {
                    ""
                }
            )
        } else {
            String::new()
        })
    })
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
    use std::f64::consts::PI;

    #[test]
    fn biped2_pre_impact_is_the_symmetric_configuration() {
        // Equal legs: foot at (−L, 0) with the hip up is q1 = −asin(L/2), q2 = π − 2 q1.
        let m = models::Biped2::default();
        let l = 2.0 * (std::f64::consts::PI / 9.0).sin();
        let q = pre_impact_configuration(&m, l).unwrap();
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
        let e = pre_impact_configuration(&m, 2.5).unwrap_err();
        assert!(
            e.to_string().contains("compass") && e.to_string().contains("ahead"),
            "{e}"
        );
    }

    /// Today's (before `pose`) pre-impact configuration: Newton in `(q₀, q₁)`
    /// from a scan, the others at 0, the most upright solution.
    fn legacy<M: Model>(model: &M, step: f64) -> Option<Vec<f64>> {
        let n = model.dof();
        // The old method's Newton used the first two columns of the Jacobian.
        let res = |q: &[f64]| {
            let (val, jac) = residual(model, q, step);
            (val, [[jac[0][0], jac[0][1]], [jac[1][0], jac[1][1]]])
        };
        let mut best: Option<(f64, Vec<f64>)> = None;
        let m = 24;
        for i in 0..m {
            for j in 0..m {
                let mut q = vec![0.0; n];
                q[0] = -PI + 2.0 * PI * (i as f64 + 0.5) / m as f64;
                q[1] = 2.0 * PI * (j as f64 + 0.5) / m as f64;
                let mut ok = false;
                for _ in 0..30 {
                    let (r, jm) = res(&q);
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
                q[0] -= 2.0 * PI * ((q[0] + PI) / (2.0 * PI)).floor();
                q[1] -= 2.0 * PI * (q[1] / (2.0 * PI)).floor();
                let v = model.potential_energy(&q);
                if best.as_ref().is_none_or(|(bv, _)| v > *bv + 1e-12) {
                    best = Some((v, q));
                }
            }
        }
        best.map(|b| b.1)
    }

    fn same_as_legacy<M: Model>(m: &M) {
        for f in [0.05, 0.15, 0.3, 0.5] {
            let step = f * reach(m);
            let old = legacy(m, step).unwrap();
            let new = pre_impact_configuration(m, step).unwrap();
            let d = old
                .iter()
                .zip(&new)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(d < 1e-10, "{} step {step}: {old:?} vs {new:?}", m.name());
        }
    }

    #[test]
    fn two_coordinate_models_keep_their_pre_impact_configuration() {
        same_as_legacy(&models::Biped2::default());
        same_as_legacy(&models::Compass::default());
        same_as_legacy(&models::Biped2Dim::default());
        same_as_legacy(&models::SpringCompass::default());
        same_as_legacy(&models::CompassSlope::default());
    }

    fn kneed() -> model_dsl::Interpreted {
        model_dsl::Interpreted::from_file(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../models/kneed_biped.model"
        ))
        .unwrap()
    }

    fn dist(a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y) * (x - y))
            .sum::<f64>()
            .sqrt()
    }

    /// `v` with its component in the row space of `jac` removed (a tangent of the surface).
    fn tangent(jac: &[Vec<f64>; 2], v: &[f64]) -> Vec<f64> {
        let jv = [
            jac[0].iter().zip(v).map(|(a, b)| a * b).sum::<f64>(),
            jac[1].iter().zip(v).map(|(a, b)| a * b).sum::<f64>(),
        ];
        let n = min_norm_solve(jac, jv).unwrap();
        v.iter().zip(&n).map(|(a, b)| a - b).collect()
    }

    #[test]
    fn kneed_biped_pre_impact_is_the_surface_point_closest_to_its_pose() {
        let m = kneed();
        let compiled = models::KneedBiped::default();
        let q0 = m.nominal_pose().expect("kneed_biped declares a pose");
        let q0c = compiled
            .nominal_pose()
            .expect("the compiled model has it too");
        assert!(dist(&q0, &q0c) < 1e-15, "{q0:?} vs {q0c:?}");
        let step = 0.15 * reach(&m);
        assert!((step - 0.24).abs() < 1e-9, "{step}");
        let free = project(&m, step, &q0);
        assert!(free.converged);
        let q = free.q;
        let (r, jac) = residual(&m, &q, step);
        assert!(r[0].abs().max(r[1].abs()) < 1e-10, "{r:?}");
        let d0 = dist(&q, &q0);
        assert!(d0 > 1e-3, "the pose itself is not on the surface: {q:?}");
        // The correction is normal to the surface: no tangent component.
        let diff: Vec<f64> = q.iter().zip(&q0).map(|(a, b)| a - b).collect();
        let t = tangent(&jac, &diff);
        assert!(t.iter().all(|x| x.abs() < 1e-9), "{t:?}");
        // Any other surface point nearby is farther from the pose.
        for k in 0..q.len() {
            for eps in [0.02, -0.02, 0.2, -0.2] {
                let mut e = vec![0.0; q.len()];
                e[k] = 1.0;
                let t = tangent(&jac, &e);
                let start: Vec<f64> = q.iter().zip(&t).map(|(a, b)| a + eps * b).collect();
                let other = project(&m, step, &start);
                assert!(other.converged, "{start:?}");
                assert!(
                    dist(&other.q, &q0) >= d0 - 1e-12,
                    "{:?} is closer to the pose than {q:?}",
                    other.q
                );
            }
        }
        // The example of the issue is on the surface too, and farther.
        let example = [-0.15, 0.0, 0.0, PI + 0.3, 0.0];
        let ex = project(&m, step, &example);
        assert!(ex.converged && dist(&ex.q, &q0) >= d0, "{:?}", ex.q);
        // Unconstrained, the closest point bends a knee backwards; the planner's
        // pose holds it at its limit and is on the surface, inside every box.
        let limits = m.joint_limits();
        assert!(
            limits.iter().any(|&(i, lo, hi)| !(lo..=hi).contains(&q[i])),
            "{q:?}"
        );
        let within = pre_impact_configuration(&m, step).unwrap();
        let (r, _) = residual(&m, &within, step);
        assert!(r[0].abs().max(r[1].abs()) < 1e-10, "{r:?}");
        for &(i, lo, hi) in &limits {
            assert!((lo..=hi).contains(&within[i]), "{within:?}");
        }
        assert!(dist(&within, &q0) >= d0 - 1e-12);
        // Compiled and interpreted agree.
        let qc = pre_impact_configuration(&compiled, step).unwrap();
        assert!(dist(&within, &qc) < 1e-12, "{within:?} vs {qc:?}");
    }

    #[test]
    fn an_unreachable_step_names_the_model_step_and_residual() {
        let m = kneed();
        let e = pre_impact_configuration(&m, 2.5).unwrap_err().to_string();
        assert!(
            e.contains("kneed_biped") && e.contains("2.5") && e.contains("|r|∞ = "),
            "{e}"
        );
        // Without a `pose`, the error says to declare one.
        let src = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../models/kneed_biped.model"
        ))
        .unwrap();
        let unposed: String = src
            .lines()
            .filter(|l| !l.starts_with("pose"))
            .collect::<Vec<_>>()
            .join("\n");
        let m = model_dsl::Interpreted::from_source("k.model", &unposed).unwrap();
        assert_eq!(m.nominal_pose(), None);
        let e = pre_impact_configuration(&m, 2.5).unwrap_err().to_string();
        assert!(e.contains("declare a `pose`"), "{e}");
    }
}
