//! Verification of a planned step: every constraint of its stage on a grid
//! `verify_factor ×` finer than the optimiser's, plus a forward simulation.
//! A stage counts as feasible only if this passes.

use crate::collocation::guess::reach;
use crate::gait;
use crate::problem::{MID_FRACTION, step_length};
use crate::record::RowVerdict;
use crate::samples::{self, Sample};
use crate::settings::PlanSettings;
use crate::simulate::{self, SimOptions, SimResult};
use crate::stage::Stage;
use model_dsl::runtime::{Model, ModelError};
use num_dual::Dual2_64;
use serde::Serialize;

/// Simulation checks: deviation, period and periodicity errors must stay below this.
pub const SIM_TOL: f64 = 1e-5;

/// Measured quantities of one planned step (dense grid and simulation).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Metrics {
    /// Dense grid intervals.
    pub dense_intervals: usize,
    /// Step period.
    pub period: f64,
    /// Mid time.
    pub t_mid: f64,
    /// `t_m / T`.
    pub mid_fraction: f64,
    /// Step length `−x_c(q⁻)` (`2 |sin q1⁻|` for biped2).
    pub step_length: f64,
    /// Average speed `L/T`.
    pub speed: f64,
    /// Pre-impact configuration `q⁻` (`q2⁻` solved on the switching surface).
    pub q_minus: [f64; 2],
    /// `max |ÿ|`.
    pub max_ydd: f64,
    /// `min h` over the interior of the step.
    pub min_h: f64,
    /// `min N`.
    pub min_normal: f64,
    /// `max q̇1`.
    pub max_dq1: f64,
    /// Swing reversal time `t_r` (stages with the swing constraint; else `0`).
    pub t_reversal: f64,
    /// `min φ̇` on `[t_r, T]`.
    pub min_swing_rate: f64,
    /// `max φ̇` on `[0, t_r]`.
    pub max_back_rate: f64,
    /// Back-swing left: `φ(0) − min φ` over the step (radians).
    pub back_swing: f64,
    /// `q1` and `φ = q1 + q2 − π` at `t_m`.
    pub q_at_mid: [f64; 2],
    /// The contact point at `t_m` on the written trajectory, relative to the
    /// stance foot ([`contact_motion`]): position `[x_c, z_c]`, velocity
    /// `[ẋ_c, ż_c]`, acceleration `[ẍ_c, z̈_c]`. The feet pass at
    /// `x_c = z_c = 0`; forward is `ẋ_c < 0`.
    pub contact_at_mid: [[f64; 2]; 3],
    /// Leg length `ℓ`: half the contact point's reach
    /// ([`crate::collocation::guess::reach`]); the pass margin's length unit.
    pub leg_length: f64,
    /// `max |F_T| / N` over the step (required friction coefficient).
    pub required_friction: f64,
    /// Impact impulse `[tangential, normal]`.
    pub impulse: [f64; 2],
    /// `|impulse_T| / impulse_N`.
    pub impact_friction: f64,
    /// Vertical velocity of the trailing foot right after impact.
    pub lift_off_velocity: f64,
    /// Swing rate right after impact (= `q̇1⁻` by the trailing leg's momentum).
    pub swing_rate_after_impact: f64,
    /// `∫u² dt` on the dense grid.
    pub energy: f64,
    /// Cost of transport `∫u² dt / L`.
    pub cost_of_transport: f64,
    /// `max |u|`.
    pub max_u: f64,
    /// `max |y⁽ᵏ⁾ − node data|` over the 12 node conditions (`k = 0 … 3` at
    /// `0, t_m, T`): rounding for the seed family, the equality rows' residual
    /// for the B-spline basis.
    pub node_residual: f64,
    /// Simulation: max deviation from the plan.
    pub sim_max_deviation: f64,
    /// Simulation: `|t_impact − T|`.
    pub sim_period_error: f64,
    /// Simulation: periodicity error through the impact map.
    pub sim_periodicity_error: f64,
}

/// The outcome of verification.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Verification {
    /// All checks of the stage passed.
    pub passed: bool,
    /// The failed checks, one line each.
    pub failures: Vec<String>,
    /// Every check of the stage as a row (name, equation, worst, tolerance, verdict).
    pub rows: Vec<RowVerdict>,
    /// Measured numbers.
    pub metrics: Metrics,
}

/// The rows checked so far and the failed ones' messages.
#[derive(Default)]
struct Checks {
    rows: Vec<RowVerdict>,
    failures: Vec<String>,
}

impl Checks {
    /// Record `row`; if it failed, `what` says how.
    fn check(&mut self, row: RowVerdict, what: String) {
        if !row.passed {
            self.failures.push(what);
        }
        self.rows.push(row);
    }
}

fn dense_row(name: &str, eq: Option<&str>, worst: f64, tol: f64) -> RowVerdict {
    RowVerdict::new(name, eq, "dense", worst, tol)
}

fn solution_row(name: &str, eq: Option<&str>, worst: f64, tol: f64) -> RowVerdict {
    RowVerdict::new(name, eq, "solution", worst, tol)
}

/// A yes/no check as a row (worst `0` if it holds, `∞` if not).
fn yes_no(name: &str, eq: Option<&str>, check: &str, ok: bool) -> RowVerdict {
    RowVerdict::new(name, eq, check, if ok { 0.0 } else { f64::INFINITY }, 0.0)
}

/// Dense samples, simulation and verification of `x` as a `stage` gait:
/// the dense grid ([`samples::dense`]), the re-simulation, the
/// [`Metrics`] measured on both and the stage's checks of them.
pub fn verify<M: Model>(
    model: &M,
    settings: &PlanSettings,
    stage: Stage,
    x: &[f64],
) -> Result<(Vec<Sample>, SimResult, Verification), ModelError> {
    let n = settings.stages.grid * settings.verify.factor;
    let basis = gait::Basis::from_settings(settings);
    let (g, dense) = samples::dense(model, &basis, x, n)?;
    let sim = simulate::simulate(model, &g, &SimOptions::default())?;
    let mid = samples::sample_at(model, &g, g.trajectory.s_mid())?;
    let mut m = metrics(model, stage, x, n, &g, &dense, &sim);
    m.contact_at_mid = contact_motion(model, &mid);
    m.leg_length = 0.5 * reach(model);
    let mut checks = Checks::default();
    check_every_stage(settings, stage, x, &m, &dense, &sim, &mut checks);
    check_mid(settings, stage, &m, &mut checks);
    if stage.swing() {
        check_swing(settings, &m, &mut checks);
    }
    if stage.contact() {
        check_contact(settings, &m, &sim, &mut checks);
    }
    Ok((
        dense,
        sim,
        Verification {
            passed: checks.failures.is_empty(),
            failures: checks.failures,
            rows: checks.rows,
            metrics: m,
        },
    ))
}

/// The contact point's motion at the sample `s`: the model's
/// [`Model::swing_foot`] along `q, q̇, q̈` (second-order duals in time):
/// `[p, ṗ, p̈]`, each `[x, z]` relative to the stance foot.
pub fn contact_motion<M: Model>(model: &M, s: &Sample) -> [[f64; 2]; 3] {
    let q: Vec<Dual2_64> = (0..2)
        .map(|i| Dual2_64::new(s.q[i], s.dq[i], s.ddq[i]))
        .collect();
    let p = model.swing_foot(&q);
    [[p[0].re, p[1].re], [p[0].v1, p[1].v1], [p[0].v2, p[1].v2]]
}

/// The largest (`max`) or smallest value of `it`; NaN if any value is NaN
/// (so a NaN never passes a check; before the split a NaN followed by a
/// number was dropped), `∓∞` if `it` is empty.
pub(crate) fn extreme(it: impl Iterator<Item = f64>, max: bool) -> f64 {
    it.fold(
        if max {
            f64::NEG_INFINITY
        } else {
            f64::INFINITY
        },
        |a, v| {
            if a.is_nan() || v.is_nan() {
                f64::NAN
            } else if max {
                a.max(v)
            } else {
                a.min(v)
            }
        },
    )
}

fn max_of(it: impl Iterator<Item = f64>) -> f64 {
    extreme(it, true)
}

fn min_of(it: impl Iterator<Item = f64>) -> f64 {
    extreme(it, false)
}

/// What verification measures on the dense samples (`n` intervals), the
/// gait's impact and the re-simulation.
fn metrics<M: Model>(
    model: &M,
    stage: Stage,
    x: &[f64],
    n: usize,
    g: &gait::Gait<f64>,
    dense: &[Sample],
    sim: &SimResult,
) -> Metrics {
    let period = x[gait::PERIOD];
    let t_mid = x[gait::T_MID];
    let t_r = if stage.swing() {
        x[gait::S_REV] * period
    } else {
        0.0
    };
    let interior = |s: &&Sample| s.t > 1e-12 && s.t < period - 1e-12;
    let l = step_length(model, &g.pre.0);
    // Trapezoid rule on the dense grid.
    let energy: f64 = dense
        .windows(2)
        .map(|p| 0.5 * (p[1].t - p[0].t) * (p[0].u * p[0].u + p[1].u * p[1].u))
        .sum();
    let mid = dense
        .iter()
        .min_by(|a, b| (a.t - t_mid).abs().total_cmp(&(b.t - t_mid).abs()));
    let phi0 = dense.first().map(Sample::swing_angle).unwrap_or(f64::NAN);
    let imp = &g.impact;
    Metrics {
        dense_intervals: n,
        period,
        t_mid,
        mid_fraction: t_mid / period,
        step_length: l,
        speed: l / period,
        q_minus: g.pre.0,
        max_ydd: max_of(dense.iter().map(|s| s.y[2].abs())),
        min_h: min_of(dense.iter().filter(interior).map(|s| s.h)),
        min_normal: min_of(dense.iter().map(|s| s.normal)),
        max_dq1: max_of(dense.iter().map(|s| s.dq[0])),
        t_reversal: t_r,
        min_swing_rate: min_of(dense.iter().filter(|s| s.t >= t_r).map(Sample::swing_rate)),
        max_back_rate: max_of(dense.iter().filter(|s| s.t <= t_r).map(Sample::swing_rate)),
        back_swing: phi0 - min_of(dense.iter().map(Sample::swing_angle)),
        q_at_mid: mid
            .map(|s| [s.q[0], s.swing_angle()])
            .unwrap_or([f64::NAN; 2]),
        contact_at_mid: [[f64::NAN; 2]; 3],
        leg_length: f64::NAN,
        required_friction: max_of(dense.iter().map(|s| s.tangential.abs() / s.normal)),
        impulse: imp.impulse,
        impact_friction: imp.impulse[0].abs() / imp.impulse[1],
        lift_off_velocity: imp.trailing_foot_velocity[1],
        swing_rate_after_impact: imp.dq_plus[0] + imp.dq_plus[1],
        energy,
        cost_of_transport: energy / l,
        max_u: max_of(dense.iter().map(|s| s.u.abs())),
        node_residual: max_of(g.node_residuals().iter().map(|r| r.abs())),
        sim_max_deviation: sim.max_deviation,
        sim_period_error: sim.period_error,
        sim_periodicity_error: sim.periodicity_error,
    }
}

/// Checks of every stage: real states, (40), the node conditions, a fixed
/// step length or speed, the re-simulation (stages with an objective), (38)
/// where the stage imposes it.
fn check_every_stage(
    settings: &PlanSettings,
    stage: Stage,
    x: &[f64],
    m: &Metrics,
    dense: &[Sample],
    sim: &SimResult,
    checks: &mut Checks,
) {
    let (c, tol) = (&settings.constraints, settings.verify.tol);
    let finite = dense
        .iter()
        .all(|s| s.q.iter().chain(&s.dq).chain([&s.u]).all(|v| v.is_finite()));
    checks.check(
        yes_no("real_states", Some("40"), "dense", finite),
        "states are not real (|ÿ| outside the flat inverse's domain somewhere)".into(),
    );
    checks.check(
        dense_row(
            "ydd_bound",
            Some("40"),
            m.max_ydd - settings.ydd_limit(1.0),
            tol,
        ),
        format!(
            "(40) max|ÿ| = {:.6} > {:.6}",
            m.max_ydd,
            settings.ydd_limit(1.0)
        ),
    );
    checks.check(
        solution_row("node_conditions", None, m.node_residual, tol),
        format!(
            "node conditions: max |y⁽ᵏ⁾ − node data| = {:.3e} > {tol:.0e}",
            m.node_residual
        ),
    );
    if let Some(q) = c.q1_minus_fixed {
        let got = x[gait::Q1_MINUS];
        checks.check(
            solution_row("step_length", None, (got - q).abs(), tol),
            format!("step length: q1⁻ = {got:.6} ≠ {q}"),
        );
    }
    if let Some(v) = c.speed {
        checks.check(
            solution_row("speed", None, (m.speed - v).abs(), tol),
            format!("speed: L/T = {:.6} ≠ {v}", m.speed),
        );
    }
    if stage.has_objective() {
        let worst = m
            .sim_max_deviation
            .max(m.sim_period_error)
            .max(m.sim_periodicity_error);
        checks.check(
            RowVerdict::new("simulation", None, "simulation", worst, SIM_TOL).passing(
                m.sim_max_deviation <= SIM_TOL
                    && m.sim_period_error <= SIM_TOL
                    && m.sim_periodicity_error <= SIM_TOL,
            ),
            format!(
                "simulation: deviation {:.2e}, |t_impact − T| {:.2e}, periodicity {:.2e} (limit {SIM_TOL:.0e})",
                m.sim_max_deviation, m.sim_period_error, m.sim_periodicity_error
            ),
        );
    }
    if stage.forward_stance() {
        checks.check(
            dense_row("stance_rate", Some("38"), m.max_dq1, tol),
            format!("(38) max q̇1 = {:.3e} > 0", m.max_dq1),
        );
    }
    if let Some((t, why)) = &sim.stopped {
        checks.check(
            yes_no("simulation_complete", None, "simulation", false),
            format!("re-simulation stopped at t = {t:.4}: {why}"),
        );
    }
}

/// The mid-step rows on model quantities at `t_m`, the rows
/// [`crate::problem::Row`]s `Pass*` impose: `t_m / T` inside
/// [`MID_FRACTION`] (every stage); where the stage pins the feet passing (the
/// final stage, or every stage with `stages.pin_mid_always`) the contact point
/// beside the stance foot, `x_c = 0`, moving tangentially (its path's slope
/// `ż_c / (−ẋ_c) = 0`); in the
/// final stage `pass_forward` (`−ẋ_c ≥ ℓ · margin`) and `pass_clearance`
/// (`z̈_c / (−ẋ_c) ≥ margin`, so `h ≥ 0` on both sides of its double zero at
/// `t_m`).
///
/// For biped2 (legs `ℓ`) `x_c = 0` on a level path with the foot moving is `q_m = (0, π)`,
/// the report's pins, and there `ẋ_c = −ℓ q̇2`, `z̈_c = ℓ q̇2 (2 q̇1 + q̇2)`
/// (`∂z_c/∂q = 0`): `pass_clearance` is the report's pass row
/// `2 q̇1 + q̇2 ≥ margin`, which with (38) `q̇1 ≤ 0` implies `pass_forward`.
fn check_mid(settings: &PlanSettings, stage: Stage, m: &Metrics, checks: &mut Checks) {
    let (c, tol) = (&settings.constraints, settings.verify.tol);
    let (lo, hi) = MID_FRACTION;
    let f = m.mid_fraction;
    checks.check(
        solution_row("mid_fraction", None, (lo - f).max(f - hi), tol),
        format!("t_m/T = {f:.6} outside [{lo}, {hi}]"),
    );
    let [p, v, a] = m.contact_at_mid;
    if stage.contact() || settings.stages.pin_mid_always {
        checks.check(
            dense_row("pass_foot", Some("39"), p[0].abs(), tol),
            format!("contact point at t_m: x_c = {:.3e} ≠ 0", p[0]),
        );
        let slope = v[1] / -v[0];
        checks.check(
            dense_row("pass_tangent", Some("37"), slope.abs(), tol),
            format!("contact point at t_m: path slope ż_c/(−ẋ_c) = {slope:.3e} ≠ 0"),
        );
    }
    if stage.contact() {
        let need = m.leg_length * c.pass_margin;
        checks.check(
            dense_row("pass_forward", Some("37"), need + v[0], tol),
            format!(
                "contact point at t_m: −ẋ_c = {:.3e} < ℓ · margin = {need:.3e}",
                -v[0]
            ),
        );
        let turn = if -v[0] > 0.0 {
            a[1] / -v[0]
        } else {
            f64::NEG_INFINITY
        };
        checks.check(
            dense_row("pass_clearance", Some("37"), c.pass_margin - turn, tol),
            format!(
                "contact point at t_m: z̈_c/(−ẋ_c) = {turn:.3e} < margin {:.3e}",
                c.pass_margin
            ),
        );
    }
}

/// (41) as meant: the swing leg moves back until `t_r`, then forward.
fn check_swing(settings: &PlanSettings, m: &Metrics, checks: &mut Checks) {
    let tol = settings.verify.tol;
    checks.check(
        dense_row("swing_ahead", Some("41"), -m.min_swing_rate, tol),
        format!("(41) min φ̇ on [t_r, T] = {:.3e} < 0", m.min_swing_rate),
    );
    checks.check(
        dense_row("swing_back", Some("41"), m.max_back_rate, tol),
        format!("(41) max φ̇ on [0, t_r] = {:.3e} > 0", m.max_back_rate),
    );
}

/// The final stage's contact checks: no early touch-down, (36), (37), (39),
/// impact validity and friction.
fn check_contact(settings: &PlanSettings, m: &Metrics, sim: &SimResult, checks: &mut Checks) {
    let (c, tol) = (&settings.constraints, settings.verify.tol);
    checks.check(
        yes_no(
            "no_early_contact",
            None,
            "simulation",
            sim.early_contacts.is_empty(),
        ),
        format!(
            "simulated swing foot touches down early at t = {:?}",
            sim.early_contacts
        ),
    );
    checks.check(
        dense_row("normal_force", Some("36"), -m.min_normal, tol),
        format!("(36) min N = {:.3e} < 0", m.min_normal),
    );
    checks.check(
        dense_row("clearance", Some("37"), -m.min_h, tol),
        format!("(37) min h = {:.3e} < 0 (tolerance {tol:.0e})", m.min_h),
    );
    checks.check(
        solution_row(
            "mid_stance",
            Some("39"),
            m.q_at_mid[0].abs() - c.q1_mid_max,
            0.0,
        ),
        format!("(39) |q_m1| = {:.3e}", m.q_at_mid[0]),
    );
    checks.check(
        solution_row("impact_impulse", None, -m.impulse[1], 0.0).passing(m.impulse[1] > 0.0),
        format!("impact normal impulse {:.3e} ≤ 0", m.impulse[1]),
    );
    checks.check(
        solution_row("lift_off", None, -m.lift_off_velocity, tol),
        format!(
            "trailing foot does not lift off (ż = {:.3e})",
            m.lift_off_velocity
        ),
    );
    if let Some(mu) = c.friction {
        checks.check(
            solution_row(
                "friction",
                None,
                m.required_friction.max(m.impact_friction) - mu,
                tol,
            ),
            format!(
                "friction needs {:.3}/{:.3} > μ = {mu}",
                m.required_friction, m.impact_friction
            ),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extremes_propagate_nan_so_it_never_passes_a_check() {
        assert_eq!(max_of([1.0, -2.0, 3.0].into_iter()), 3.0);
        assert_eq!(min_of([1.0, -2.0, 3.0].into_iter()), -2.0);
        assert!(max_of([1.0, f64::NAN, 3.0].into_iter()).is_nan());
        assert!(min_of([f64::NAN, 1.0].into_iter()).is_nan());
        assert_eq!(max_of(std::iter::empty()), f64::NEG_INFINITY);
        assert_eq!(min_of(std::iter::empty()), f64::INFINITY);
    }

    fn sample(q: [f64; 2], dq: [f64; 2], ddq: [f64; 2]) -> Sample {
        Sample {
            t: 0.0,
            y: [0.0; 5],
            q,
            dq,
            ddq,
            u: 0.0,
            h: 0.0,
            foot_x: 0.0,
            normal: 0.0,
            tangential: 0.0,
            swing: [q[0] + q[1] - std::f64::consts::PI, dq[0] + dq[1]],
        }
    }

    #[test]
    fn contact_motion_is_the_swing_foot_differentiated_twice_along_the_motion() {
        // biped2: p = (sin q1 + sin θ, cos q1 + cos θ), θ = q1 + q2.
        let m = crate::ReferenceBiped2::default();
        let (q, dq, ddq) = ([0.3, 2.6], [-0.7, 1.9], [0.4, -2.2]);
        let th = q[0] + q[1];
        let (dth, ddth) = (dq[0] + dq[1], ddq[0] + ddq[1]);
        let [p, v, a] = contact_motion(&m, &sample(q, dq, ddq));
        let want = [
            [q[0].sin() + th.sin(), q[0].cos() + th.cos()],
            [
                q[0].cos() * dq[0] + th.cos() * dth,
                -q[0].sin() * dq[0] - th.sin() * dth,
            ],
            [
                q[0].cos() * ddq[0] - q[0].sin() * dq[0] * dq[0] + th.cos() * ddth
                    - th.sin() * dth * dth,
                -q[0].sin() * ddq[0]
                    - q[0].cos() * dq[0] * dq[0]
                    - th.sin() * ddth
                    - th.cos() * dth * dth,
            ],
        ];
        for (got, want) in [p, v, a].iter().zip(&want) {
            for k in 0..2 {
                assert!((got[k] - want[k]).abs() < 1e-12, "{got:?} vs {want:?}");
            }
        }
        // The feet passing, q = (0, π): ẋ_c = −q̇2 and z̈_c = q̇2 (2 q̇1 + q̇2)
        // whatever q̈ (the pass row `2 q̇1 + q̇2 ≥ margin` is z̈_c/(−ẋ_c)).
        let [p, v, a] = contact_motion(&m, &sample([0.0, std::f64::consts::PI], dq, ddq));
        assert!(p[0].abs() < 1e-15 && p[1].abs() < 1e-15, "{p:?}");
        assert!((v[0] + dq[1]).abs() < 1e-15 && v[1].abs() < 1e-15, "{v:?}");
        assert!(
            (a[1] - dq[1] * (2.0 * dq[0] + dq[1])).abs() < 1e-12,
            "{a:?}"
        );
    }
}
