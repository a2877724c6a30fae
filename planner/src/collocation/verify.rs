//! Verification of a collocation gait, reading the same table as the NLP:
//! every `Check::Dense` row on a grid `dense_factor ×` finer than the
//! collocation grid, on the one interpolant ([`super::interp`]: `q` the
//! quintic through the nodes' `q, q̇, q̈`, `q̇` and `q̈` its derivatives, `u`
//! the scheme's polynomial) whose samples are also what is written; among
//! them the dynamics residual `D(q) q̈ + h(q, q̇) − B u` of every sample,
//! divided by the model's weight × leg length ([`Scales`]); every
//! `Check::Solution` row at the solution; the defects and the periodic
//! boundary condition by re-simulating the nonlinear dynamics under the
//! interpolated input over every interval from its planned start state
//! ([`super::shooting`], deviations of the scaled state `(q, τ q̇)`) and
//! mapping the last one's end through the derived impact map. A gait is
//! feasible only if all of it passes.
//!
//! The open-loop replay of the whole step ([`super::sim`]) is reported too;
//! it decides nothing when it leaves the plan, because an open-loop unstable
//! gait (a walker with knees and a torso) amplifies any local error by the
//! flow's `‖∂z(T)/∂z(0)‖` (a note says so). When it tracks the plan (scaled
//! deviation within `max(sim_tol, REPLAY_TRACKS)`), its early touch-downs are
//! failures.

use super::dynamics::Scales;
use super::interp::Interpolant;
use super::layout::Layout;
use super::nlp::CollocationNlp;
use super::settings::CollocationSettings;
use super::shooting::{self, ShootingReport};
use super::sim::{self, SimReport};
use super::table::{self, Check, PointState, Where};
use crate::verify::extreme;
use model_dsl::runtime::Model;
use serde::Serialize;
use solver::Nlp;

/// The open-loop replay of the whole step counts as tracking the plan (its
/// early touch-downs are then failures) within this scaled deviation, or
/// within `sim_tol` if that is larger.
pub const REPLAY_TRACKS: f64 = 1e-3;

/// One table row's verification.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RowCheck {
    /// Table name.
    pub name: &'static str,
    /// Report equation.
    pub equation: Option<&'static str>,
    /// How it was checked.
    pub check: Check,
    /// Worst bound violation (`≤ 0`: satisfied; for simulation rows the largest error).
    pub worst: f64,
    /// Tolerance.
    pub tol: f64,
    /// Passed.
    pub passed: bool,
    /// Whether some value sits on a bound (within `tol`): the row is active.
    pub active: bool,
}

/// One dense sample of the interpolant.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DenseSample {
    /// Time.
    pub t: f64,
    /// Coordinates.
    pub q: Vec<f64>,
    /// Velocities `dq/dt` of the interpolant.
    pub dq: Vec<f64>,
    /// Accelerations `d²q/dt²` of the interpolant (the dynamics' at the
    /// points; between them within the `dynamics_residual` row).
    pub ddq: Vec<f64>,
    /// Inputs.
    pub u: Vec<f64>,
    /// Contact point `[x, z]`.
    pub contact: [f64; 2],
    /// Ground reaction `[F_T, N]`.
    pub reaction: [f64; 2],
}

/// Measured numbers of a collocation gait.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CollocationMetrics {
    /// Step period `T`.
    pub period: f64,
    /// Feet-passing time `t_m`.
    pub t_mid: f64,
    /// Swing reversal time `t_r` (`0` without the reversal row).
    pub t_reversal: f64,
    /// Step length `L = −x_c(T)`.
    pub step_length: f64,
    /// Average speed `L/T`.
    pub speed: f64,
    /// `∫|u|² dt` on the dense grid (trapezoid rule).
    pub energy: f64,
    /// `energy / L`.
    pub cost_of_transport: f64,
    /// `max |u|`.
    pub max_u: f64,
    /// `min z_c` between the ends (dense).
    pub min_height: f64,
    /// `min N` (dense).
    pub min_normal: f64,
    /// `max |F_T|/N` (dense).
    pub required_friction: f64,
    /// Impact impulse `[I_T, I_N]`.
    pub impulse: [f64; 2],
    /// Trailing foot's vertical velocity after impact.
    pub lift_off_velocity: f64,
    /// Dense samples.
    pub dense_points: usize,
}

/// The outcome of verification.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CollocationVerification {
    /// Everything of the stage passed.
    pub passed: bool,
    /// Failed checks, one line each.
    pub failures: Vec<String>,
    /// Rows the settings ask for that this model does not get, and why (one line each).
    pub notes: Vec<String>,
    /// Per table row.
    pub rows: Vec<RowCheck>,
    /// The open-loop replay of the whole step from the start state.
    pub sim: SimReport,
    /// The re-simulation of every interval from its planned start (decides the
    /// `Check::Simulation` rows).
    pub shooting: ShootingReport,
    /// Measured numbers.
    pub metrics: CollocationMetrics,
    /// The model's units the dynamics residual and the re-simulated states are scaled by.
    pub scales: Scales,
}

/// Verify `x` as a gait of `stage` (rows with `from_stage ≤ stage`).
pub fn verify<M: Model>(
    model: &M,
    settings: &CollocationSettings,
    layout: Layout,
    stage: usize,
    x: &[f64],
) -> Result<(CollocationVerification, Vec<DenseSample>), String> {
    let n = layout.dof;
    let ip = Interpolant::new(model, layout, x)
        .ok_or_else(|| format!("singular mass matrix of `{}` on the solution", model.name()))?;
    let (period, t_mid, t_rev) = (ip.period(), ip.t_mid(), ip.t_rev());
    let declared = table::ModelRows::of(model);
    let tab = table::table(settings, &declared);
    let scales = Scales::of(
        model,
        &ip.start()[..n],
        &nlp_point(&layout, x, layout.last()),
    );
    let mut dense = Vec::new();
    let mut states = Vec::new();
    for t in ip.dense_times(settings.verify.factor) {
        let j = ip.jet(t);
        let p = PointState {
            q: j.q,
            dq: j.dq,
            u: j.u,
            ddq: j.ddq,
        };
        let c = model.swing_foot(&p.q);
        let f = model.ground_reaction(&p.q, &p.dq, &p.ddq);
        dense.push(DenseSample {
            t,
            q: p.q.clone(),
            dq: p.dq.clone(),
            ddq: p.ddq.clone(),
            u: p.u.clone(),
            contact: c,
            reaction: f,
        });
        states.push((t, p));
    }
    let nlp = CollocationNlp::new(model, settings, layout, stage, x.to_vec(), (vec![], vec![]));
    let mut g = vec![0.0; nlp.n_cons()];
    nlp.eval_g(x, &mut g).map_err(|e| e.0)?;
    let l_step = -model.swing_foot(&nlp_point(&layout, x, layout.last()))[0];
    let weights = scales.state(n);
    let sim = sim::simulate(model, &ip, 0.25 * l_step.abs(), &weights);
    let shots = shooting::shoot(model, &ip, layout.intervals, &weights);
    let near = |a: f64, b: f64| (a - b).abs() <= 1e-12 * period.max(1.0);
    let mut rows = Vec::new();
    let mut failures = Vec::new();
    for (i, spec) in tab.iter().enumerate() {
        if spec.from_stage > stage {
            continue;
        }
        // Where a dense row is worst.
        let mut worst_t = f64::NAN;
        let (worst, active) = match spec.check {
            Check::Dense => {
                let mut worst = f64::NEG_INFINITY;
                let mut slack = f64::INFINITY;
                let unit = match spec.func {
                    table::Func::DynamicsResidual => scales.force(),
                    _ => 1.0,
                };
                for (t, p) in &states {
                    let inside = match spec.at {
                        Where::Grid | Where::Dense => true,
                        Where::Interior => !near(*t, 0.0) && !near(*t, period),
                        Where::AfterPass => *t > t_mid && !near(*t, t_mid),
                        Where::BeforeReversal => *t <= t_rev || near(*t, t_rev),
                        Where::AfterReversal => *t >= t_rev || near(*t, t_rev),
                        _ => false,
                    };
                    if !inside {
                        continue;
                    }
                    let mut v = Vec::new();
                    spec.func
                        .eval_point(model, settings, p, &mut v)
                        .map_err(|e| e.0)?;
                    for (k, val) in v.iter().enumerate() {
                        let val = val / unit;
                        let (lo, hi) = table::bounds_of(spec, k);
                        let viol = (lo - val).max(val - hi);
                        let viol = if val.is_nan() { f64::INFINITY } else { viol };
                        if viol > worst {
                            worst = viol;
                            worst_t = *t;
                        }
                        slack = slack.min(-viol);
                    }
                }
                (worst, slack <= spec.tol)
            }
            Check::Solution => {
                let mut worst = f64::NEG_INFINITY;
                let mut slack = f64::INFINITY;
                for (r, info) in nlp.rows().iter().enumerate() {
                    if info.spec != i {
                        continue;
                    }
                    let (lo, hi) = table::bounds_of(spec, info.value);
                    let viol = (lo - g[r]).max(g[r] - hi);
                    worst = worst.max(viol);
                    slack = slack.min(-viol);
                }
                (worst, slack <= spec.tol)
            }
            Check::Simulation if spec.func == table::Func::Periodic => {
                (shots.periodicity_error, true)
            }
            Check::Simulation => (shots.max_deviation, true),
        };
        let passed = worst <= spec.tol;
        if !passed {
            failures.push(match (spec.check, spec.func) {
                (Check::Simulation, table::Func::Periodic) => format!(
                    "{}: periodicity of the last interval's re-simulation through the impact \
                     map {:.2e} (scaled state (q, τ q̇), τ = {:.3}; limit {:.0e})",
                    spec.name, shots.periodicity_error, scales.time, spec.tol
                ),
                (Check::Simulation, _) => format!(
                    "{}: per-interval re-simulation deviation {:.2e} (interval {}; scaled state \
                     (q, τ q̇), τ = {:.3}; limit {:.0e})",
                    spec.name, shots.max_deviation, shots.worst_interval, scales.time, spec.tol
                ),
                (_, table::Func::DynamicsResidual) => format!(
                    "{}: |D(q) q̈ + h(q, q̇) − B u| / (W ℓ) = {worst:.2e} at t = {worst_t:.4} on \
                     the written trajectory (W ℓ = {:.4e}; limit {:.0e}): the interpolant \
                     between the points misses the dynamics",
                    spec.name,
                    scales.force(),
                    spec.tol
                ),
                _ => format!(
                    "{}{}{}: violated by {worst:.3e} (tolerance {:.0e}, {:?})",
                    spec.name,
                    subject(model, spec.func),
                    spec.equation.map(|e| format!(" ({e})")).unwrap_or_default(),
                    spec.tol,
                    spec.check
                ),
            });
        }
        rows.push(RowCheck {
            name: spec.name,
            equation: spec.equation,
            check: spec.check,
            worst,
            tol: spec.tol,
            passed,
            active,
        });
    }
    if let Some(why) = &shots.stopped {
        failures.push(format!("re-simulation {why}"));
    }
    let mut notes = table::notes(settings, &declared, model.name());
    // The open-loop replay decides only while it tracks the plan.
    let tracks =
        sim.max_deviation <= settings.verify.sim_tol.max(REPLAY_TRACKS) && sim.stopped.is_none();
    if tracks && stage >= 1 && !sim.early_contacts.is_empty() {
        failures.push(format!(
            "re-simulated contact point touches down early at t = {:?}",
            sim.early_contacts
        ));
    }
    if !tracks {
        notes.push(format!(
            "the open-loop replay of the whole step leaves the plan (deviation {:.2e}, \
             |t_impact − T| {:.2e}, periodicity {:.2e}{}) while every interval re-simulated \
             from the plan stays within {:.2e}: the gait is open-loop unstable; it needs \
             feedback to be followed",
            sim.max_deviation,
            sim.period_error,
            sim.periodicity_error,
            sim.stopped
                .as_ref()
                .map(|w| format!(", {w}"))
                .unwrap_or_default(),
            shots.max_deviation
        ));
    }
    let energy: f64 = dense
        .windows(2)
        .map(|w| {
            let u2 = |s: &DenseSample| s.u.iter().map(|v| v * v).sum::<f64>();
            0.5 * (w[1].t - w[0].t) * (u2(&w[0]) + u2(&w[1]))
        })
        .sum();
    let wl = layout.point(layout.last());
    let pre = &x[wl..wl + layout.width()];
    let imp = model
        .impact(&pre[..n], &pre[n..2 * n])
        .map_err(|e| format!("impact map of `{}`: {e}", model.name()))?;
    let interior = |s: &&DenseSample| !near(s.t, 0.0) && !near(s.t, period);
    let metrics = CollocationMetrics {
        period,
        t_mid,
        t_reversal: t_rev,
        step_length: l_step,
        speed: l_step / period,
        energy,
        cost_of_transport: energy / l_step,
        max_u: extreme(dense.iter().flat_map(|s| s.u.iter().map(|v| v.abs())), true),
        min_height: extreme(dense.iter().filter(interior).map(|s| s.contact[1]), false),
        min_normal: extreme(dense.iter().map(|s| s.reaction[1]), false),
        required_friction: extreme(
            dense.iter().map(|s| s.reaction[0].abs() / s.reaction[1]),
            true,
        ),
        impulse: imp.impulse,
        lift_off_velocity: imp.trailing_foot_velocity[1],
        dense_points: dense.len(),
    };
    Ok((
        CollocationVerification {
            passed: failures.is_empty(),
            failures,
            notes,
            rows,
            sim,
            shooting: shots,
            metrics,
            scales,
        },
        dense,
    ))
}

/// ` q5 in [-2.5, 0]` for a joint limit (the coordinate and its box), else nothing.
fn subject<M: Model>(model: &M, f: table::Func) -> String {
    let (table::Func::JointLimit(i) | table::Func::JointLimitBetween(i)) = f else {
        return String::new();
    };
    let name = model.coordinates().get(i).cloned().unwrap_or_default();
    let b = model.joint_limits().into_iter().find(|l| l.0 == i);
    match b {
        Some((_, lo, hi)) => format!(" {name} in [{lo}, {hi}]"),
        None => format!(" {name}"),
    }
}

fn nlp_point(layout: &Layout, x: &[f64], p: usize) -> Vec<f64> {
    let w = layout.point(p);
    x[w..w + layout.dof].to_vec()
}
