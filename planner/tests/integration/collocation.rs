//! Direct collocation on models that are not biped2 (issue 7): the compass
//! gait and a flat biped written here, verified end to end; the table's rows
//! satisfied and active as claimed; clear errors for models that cannot be
//! planned; the written trajectory is one interpolant (`q̇ = dq/dt`,
//! `q̈ = d²q/dt²`, checked by finite differences of the dense samples) that
//! satisfies the dynamics within the verification's bound, and a gait whose
//! trajectory does not is refused. Each plan starts on a 20-interval grid
//! (refined where verification needs it; a few seconds in release).

use model_dsl::Interpreted;
use model_dsl::runtime::Model;
use planner::collocation::verify::DenseSample;
use planner::collocation::{self, CollocationSettings, table::Check};

/// biped2's legs plus a point mass at the hip (flat; not in `models/`).
const HIPMASS: &str = "\
model hipmass
coordinates q1, q2
param eps = 0.07
param mh = 0.3
let m = 1/2 - eps
let g = (1 + mh)/(2*m + mh)
gravity g
point hip = [sin(q1), cos(q1)]
point foot = hip + [sin(q1 + q2), cos(q1 + q2)]
body stance_leg { mass = m, com = hip, inertia = eps, angle = q1 }
body swing_leg { mass = m, com = hip, inertia = eps, angle = q1 + q2 }
body hip_mass { mass = mh, com = hip }
input u on q2
contact foot
relabel q1 = q1 + q2 - pi, q2 = 2*pi - q2
flat y = q1 + eps/(1 + mh)*q2
";

/// Weights at `x` of the derivative of the Lagrange polynomial through `ts`.
fn lagrange_derivative(ts: &[f64], x: f64) -> Vec<f64> {
    (0..ts.len())
        .map(|i| {
            (0..ts.len())
                .filter(|&j| j != i)
                .map(|j| {
                    let others = (0..ts.len()).filter(|&l| l != i && l != j);
                    others.fold(1.0 / (ts[i] - ts[j]), |p, l| {
                        p * (x - ts[l]) / (ts[i] - ts[l])
                    })
                })
                .sum()
        })
        .collect()
}

/// `max |dq − d/dt q|` and `max |ddq − d/dt dq|` of dense samples of
/// `m` pieces per interval: the derivative of the degree-6 polynomial
/// through 7 neighbouring samples of the same interval (exact for the
/// quintic up to rounding, `O(δt⁶)` for any smooth trajectory).
fn derivative_mismatch(dense: &[DenseSample], m: usize) -> (f64, f64) {
    let (mut dq, mut ddq) = (0.0f64, 0.0f64);
    for k in 0..(dense.len() - 1) / m {
        let piece = &dense[k * m..=k * m + m];
        for a in 0..piece.len() {
            let lo = a.saturating_sub(3).min(piece.len() - 7);
            let near = &piece[lo..lo + 7];
            let ts: Vec<f64> = near.iter().map(|d| d.t).collect();
            let w = lagrange_derivative(&ts, piece[a].t);
            for i in 0..piece[a].q.len() {
                let d = |f: &dyn Fn(&DenseSample) -> f64| {
                    w.iter().zip(near).map(|(w, s)| w * f(s)).sum::<f64>()
                };
                dq = dq.max((d(&|s| s.q[i]) - piece[a].dq[i]).abs());
                ddq = ddq.max((d(&|s| s.dq[i]) - piece[a].ddq[i]).abs());
            }
        }
    }
    (dq, ddq)
}

#[test]
fn the_finite_difference_check_sees_a_rate_that_is_not_the_derivative() {
    // q = sin t, dq = cos t (consistent: the stencil's own error is
    // O(δt⁶) = 2e-9 here), then dq off by 1e-4 at one sample.
    let mut dense: Vec<DenseSample> = (0..=40)
        .map(|j| {
            let t = 0.05 * j as f64;
            DenseSample {
                t,
                q: vec![t.sin()],
                dq: vec![t.cos()],
                ddq: vec![-t.sin()],
                u: vec![],
                contact: [0.0; 2],
                reaction: [0.0; 2],
            }
        })
        .collect();
    let (a, b) = derivative_mismatch(&dense, 20);
    assert!(a < 1e-8 && b < 1e-8, "{a} {b}");
    dense[13].dq[0] += 1e-4;
    let (a, _) = derivative_mismatch(&dense, 20);
    assert!((a - 1e-4).abs() < 1e-8, "{a}");
}

fn check_plan<M: Model>(m: &M, s: &CollocationSettings) -> collocation::CollocationPlan {
    let plan = collocation::plan(m, s).expect("plan runs");
    let last = plan.stages.last().expect("stages");
    assert!(
        last.feasible(),
        "{}: {:?} {:?}",
        m.name(),
        last.status,
        last.verification.failures
    );
    let v = &last.verification;
    // Every row of the final stage holds; the equalities are active by definition.
    for r in &v.rows {
        assert!(r.passed, "{}: row {} worst {:e}", m.name(), r.name, r.worst);
        if matches!(
            r.name,
            "switching_surface" | "step_length" | "pass_foot" | "pass_rate"
        ) {
            assert!(r.active, "{}: equality {} not active", m.name(), r.name);
        }
    }
    // Independent checks: the dense trapezoid energy against the solver's
    // Simpson objective, the re-simulated impact against T, and the step.
    let mm = &v.metrics;
    assert!(
        (mm.energy - last.objective).abs() <= 1e-2 * last.objective,
        "energy {} vs objective {}",
        mm.energy,
        last.objective
    );
    assert!(
        v.sim.period_error < 1e-3 && v.sim.periodicity_error < 1e-3,
        "{:?}",
        v.sim
    );
    let want = collocation::plan::resolve(m, s)
        .constraints
        .step_length
        .unwrap();
    assert!((mm.step_length - want).abs() < 1e-8);
    assert!(mm.impulse[1] > 0.0 && mm.min_normal > 0.0);
    plan
}

#[test]
fn compass_gait_is_planned_and_verified_by_collocation() {
    let m = models::Compass::default();
    assert!(!m.is_flat());
    let plan = check_plan(&m, &CollocationSettings::default());
    // Normal reaction is far from its bound here: satisfied, not active.
    let last = &plan.stages[1];
    let v = &last.verification;
    let n = v.rows.iter().find(|r| r.name == "normal_reaction").unwrap();
    assert!(n.passed && !n.active && n.check == Check::Dense);
    // The written q̇ and q̈ are the derivatives of the written q, within
    // 1e-6 of the rate unit 1/τ (and of its square for q̈).
    let (dq, ddq) = derivative_mismatch(&last.dense, 20);
    let tau = v.scales.time;
    assert!(
        dq < 1e-6 / tau && ddq < 1e-6 / (tau * tau),
        "{dq:e} {ddq:e}"
    );
    // ... and satisfy the dynamics: D(q) q̈ + h − B u within 1e-5 W ℓ.
    let row = v
        .rows
        .iter()
        .find(|r| r.name == "dynamics_residual")
        .unwrap();
    assert!(
        row.passed && row.check == Check::Dense && row.worst <= 1e-5,
        "{row:?}"
    );
    assert!((v.scales.weight - 20.0 * 9.81).abs() < 1e-9 && (v.scales.length - 1.0).abs() < 1e-12);
    let worst = last
        .dense
        .iter()
        .map(|d| {
            let (mm, h) = (m.mass_matrix(&d.q), m.bias(&d.q, &d.dq));
            (0..2)
                .map(|i| {
                    (mm[2 * i] * d.ddq[0] + mm[2 * i + 1] * d.ddq[1] + h[i]
                        - m.input_map()[i] * d.u[0])
                        .abs()
                })
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    assert!((worst / v.scales.force() - row.worst).abs() < 1e-12 * (1.0 + row.worst));
    // A node's rate moved by 1e-4 keeps the interpolant C² and the dynamics
    // at the points, but not between them: refused, the row named.
    let s = collocation::plan::resolve(&m, &CollocationSettings::default());
    let mut x = last.x.clone();
    let l = last.layout;
    x[l.point(l.node(l.intervals / 4)) + 3] += 1e-4;
    let (bad, _) = collocation::verify::verify(&m, &s, l, 1, &x).unwrap();
    assert!(!bad.passed);
    assert!(
        bad.failures
            .iter()
            .any(|f| f.starts_with("dynamics_residual: |D(q) q̈ + h(q, q̇) − B u| / (W ℓ) = ")),
        "{:?}",
        bad.failures
    );
    assert_eq!(plan.coordinates, ["q1", "q2"]);
    let columns = collocation::report::csv_columns(&plan.coordinates, &plan.inputs);
    assert_eq!(
        columns.join(","),
        "t,q1,q2,dq1,dq2,ddq1,ddq2,u,contact_x,contact_z,F_T,N"
    );
    let d = &plan.stages[1].dense[3];
    let row = collocation::report::csv_row(d);
    assert_eq!(row.len(), columns.len());
    assert_eq!(
        (row[0], row[1], row[4], row[7], row[10]),
        (d.t, d.q[0], d.dq[1], d.u[0], d.reaction[0])
    );
}

#[test]
fn a_flat_biped_written_here_is_planned_and_verified() {
    let mut m = Interpreted::from_source("hipmass.model", HIPMASS).expect("derives");
    assert!(m.is_flat(), "the hip mass keeps the flat-output structure");
    m.set_parameter("mh", 0.5).unwrap();
    let mut s = CollocationSettings::default();
    s.constraints.ydd_margin = Some(0.02);
    s.constraints.stance_rate = true;
    let plan = check_plan(&m, &s);
    let names: Vec<_> = plan.stages[1]
        .verification
        .rows
        .iter()
        .map(|r| r.name)
        .collect();
    assert!(names.contains(&"ydd_bound") && names.contains(&"stance_rate"));
}

#[test]
fn models_that_cannot_be_planned_get_one_clear_error() {
    let no_input = HIPMASS.replace("input u on q2\n", "");
    let m = Interpreted::from_source("noinput.model", &no_input).expect("derives");
    let e = collocation::plan(&m, &CollocationSettings::default()).unwrap_err();
    let t = e.to_string();
    assert!(t.contains("hipmass") && t.contains("no input"), "{t}");
    // Legs of length 1: the foot cannot land 2.5 ahead.
    let m = models::Compass::default();
    let mut s = CollocationSettings::default();
    s.constraints.step_length = Some(2.5);
    let t = collocation::plan(&m, &s).unwrap_err().to_string();
    assert!(
        t.contains("compass") && t.contains("ahead of the stance foot"),
        "{t}"
    );
}

#[test]
fn the_stage_zero_proxy_is_the_linearised_flat_inverse() {
    // biped2 at rest: u ≈ ÿ − (1 − ε) y⁽⁴⁾ (the report's small-angle proxy).
    for eps in [0.05, 0.07, 0.2] {
        let mut m = models::Biped2::default();
        m.set_parameter("eps", eps).unwrap();
        let c = planner::problem::input_proxy(&m);
        let want = [0.0, 0.0, 1.0, 0.0, -(1.0 - eps)];
        for k in 0..5 {
            assert!((c[k] - want[k]).abs() < 1e-12, "eps {eps}: {c:?}");
        }
    }
}

#[test]
fn eps_in_a_plan_config_says_where_it_went() {
    let e = planner::PlanSettings::from_toml("eps = 0.1")
        .unwrap_err()
        .to_string();
    assert!(e.contains("--set eps=") && e.contains("[model]"), "{e}");
    let c = planner::PlanConfig::from_toml("[model]\neps = 0.1\n").unwrap();
    assert_eq!(c.model, vec![("eps".to_string(), 0.1)]);
}

#[test]
fn a_grid_too_coarse_for_the_verification_is_refined_until_it_passes() {
    // Hermite–Simpson on 8 intervals: biped2's step converges and its
    // re-simulation holds, but the written trajectory misses the dynamics
    // between the points (the quintic's O(h³) residual): refused with the
    // row named while refinement is capped; doubling the grid (the
    // interpolant carried over) removes it.
    let mut m = models::Biped2::default();
    m.set_parameter("eps", 0.07).expect("eps");
    let coarse = CollocationSettings {
        intervals: 8,
        max_intervals: 8,
        constraints: collocation::CollocationConstraints {
            step_length: Some(0.2),
            period_min: Some(0.5),
            period_max: Some(3.0),
            stance_rate: true,
            ydd_margin: Some(0.02),
            ..Default::default()
        },
        ..CollocationSettings::default()
    };
    let plan = collocation::plan(&m, &coarse).expect("plan runs");
    let last = plan.stages.last().expect("stages");
    assert!(last.status.is_success(), "{:?}", last.status);
    let v = &last.verification;
    assert!(!v.passed, "8 intervals verified");
    let failed: Vec<_> = v
        .rows
        .iter()
        .filter(|r| !r.passed)
        .map(|r| r.name)
        .collect();
    assert_eq!(failed, ["dynamics_residual"], "{:?}", v.failures);
    assert!(
        v.failures[0].starts_with("dynamics_residual: "),
        "{:?}",
        v.failures
    );
    assert_eq!((last.refinements, last.layout.intervals), (0, 8));
    let coarse_residual = v.rows.iter().find(|r| !r.passed).unwrap().worst;
    let refined = CollocationSettings {
        max_intervals: 64,
        ..coarse.clone()
    };
    let plan = collocation::plan(&m, &refined).expect("plan runs");
    let last = plan.stages.last().expect("stages");
    assert!(
        last.feasible(),
        "{:?} {:?}",
        last.status,
        last.verification.failures
    );
    let doublings: usize = plan.stages.iter().map(|r| r.refinements).sum();
    assert!(doublings >= 1);
    assert_eq!(last.layout.intervals, 8 << doublings);
    assert_eq!(plan.layout.intervals, last.layout.intervals);
    let row = |p: &collocation::CollocationPlan| {
        let v = &p.stages.last().unwrap().verification;
        v.rows
            .iter()
            .find(|r| r.name == "dynamics_residual")
            .unwrap()
            .worst
    };
    // O(h³): a doubling divides the residual by about 8 (at least 5).
    if doublings == 1 {
        assert!(
            coarse_residual / row(&plan) > 5.0,
            "{coarse_residual} {}",
            row(&plan)
        );
    }
    // The trapezoid's node data are only O(h³) consistent, so its residual
    // is O(h) (the reason it does not verify at any grid allowed): a doubling
    // divides it by about 2 (less than 3).
    let trapezoid = |n: usize| CollocationSettings {
        scheme: collocation::Scheme::Trapezoid,
        intervals: n,
        max_intervals: n,
        ..coarse.clone()
    };
    let (t8, t16) = (
        collocation::plan(&m, &trapezoid(8)).expect("plan runs"),
        collocation::plan(&m, &trapezoid(16)).expect("plan runs"),
    );
    assert!(!t16.stages[1].verification.passed);
    let ratio = row(&t8) / row(&t16);
    assert!((1.3..3.0).contains(&ratio), "{} {}", row(&t8), row(&t16));
}

#[test]
fn the_swing_reversal_rows_hold_where_they_claim() {
    // (41) as meant on biped2's straight-line start: φ = q1 + q2 − π runs
    // linearly from φ⁺ = −0.1 to φ⁻ = 0.1 (q1⁻ = −0.1), so φ̇ = 0.2/T > 0
    // everywhere: "back until t_r" fails by φ̇, "forward after t_r" holds.
    let m = models::Biped2::default();
    let mut s = CollocationSettings::default();
    s.constraints.step_length = Some(2.0 * 0.1f64.sin());
    s.constraints.swing_reversal = true;
    s.guess.period = Some(2.0);
    let s = collocation::plan::resolve(&m, &s);
    let (x, _) = collocation::plan::start(&m, &s).unwrap();
    let l = collocation::plan::layout(&m, &s);
    assert_eq!((l.reversal, l.head()), (2, 3));
    let (v, _) = collocation::verify::verify(&m, &s, l, 1, &x).unwrap();
    let row = |name: &str| v.rows.iter().find(|r| r.name == name).unwrap().clone();
    let back = row("swing_back");
    assert!(!back.passed, "{back:?}");
    assert!((back.worst - 0.2 / 2.0).abs() < 1e-6, "{back:?}");
    assert!(row("swing_ahead").passed);
    assert!(row("reversal_fraction").passed);
    // Stage c0 does not impose the swing rows yet.
    let (v0, _) = collocation::verify::verify(&m, &s, l, 0, &x).unwrap();
    assert!(v0.rows.iter().all(|r| r.name != "swing_back"));
    // Defined on two-coordinate bipeds only: a clear error otherwise.
    let torso = Interpreted::from_source(
        "torso_biped.model",
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../models/torso_biped.model"
        ))
        .unwrap(),
    )
    .unwrap();
    let e = collocation::plan(&torso, &s).unwrap_err().to_string();
    assert!(
        e.contains("swing_reversal") && e.contains("3 coordinates"),
        "{e}"
    );
}
