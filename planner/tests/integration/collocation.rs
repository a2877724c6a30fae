//! Direct collocation on models that are not biped2 (issue 7): the compass
//! gait and a flat biped written here, verified end to end; the table's rows
//! satisfied and active as claimed; clear errors for models that cannot be
//! planned. Each plan is a 20-interval grid (about a second in release).

use model_dsl::Interpreted;
use model_dsl::runtime::Model;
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
    let v = &plan.stages[1].verification;
    let n = v.rows.iter().find(|r| r.name == "normal_reaction").unwrap();
    assert!(n.passed && !n.active && n.check == Check::Dense);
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
    // The trapezoid rule's O(h²) error: on 8 intervals biped2's step
    // converges but its re-simulation misses the tolerance; doubling the
    // grid (the interpolant carried over) removes it.
    let mut m = models::Biped2::default();
    m.set_parameter("eps", 0.07).expect("eps");
    let coarse = CollocationSettings {
        scheme: collocation::Scheme::Trapezoid,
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
    assert!(!last.verification.passed, "8 trapezoid intervals verified");
    assert!(
        last.verification
            .rows
            .iter()
            .any(|r| r.check == Check::Simulation && !r.passed)
    );
    assert_eq!((last.refinements, last.layout.intervals), (0, 8));
    let refined = CollocationSettings {
        max_intervals: 64,
        ..coarse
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
