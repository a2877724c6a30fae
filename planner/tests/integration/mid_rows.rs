//! The mid-step rows of the flat transcription checked by verification on
//! model quantities: `mid_fraction` (`t_m/T ∈ [0.15, 0.85]`, every stage),
//! `pass_foot` and `pass_tangent` (`x_c(t_m) = 0`, `ż_c(t_m) = 0` where the
//! feet passing is pinned; biped2's `q_m = (0, π)`), `pass_forward` and
//! `pass_clearance` (the final stage's; biped2's `2 q̇1 + q̇2 ≥ margin`), and
//! the NLP's rows of the same names against them.
//! One default plan (release mode: a few seconds) is shared by the tests.

use planner::gait::{DQ1_MID, DQ2_MID, PERIOD, Q1_MID, Q2_MID, T_MID};
use planner::problem::{GaitProblem, Row};
use planner::verify::{Verification, verify};
use planner::{PlanSettings, Stage, StageResult};
use std::f64::consts::PI;
use std::sync::OnceLock;

const MID_ROWS: [&str; 5] = [
    "mid_fraction",
    "pass_foot",
    "pass_tangent",
    "pass_forward",
    "pass_clearance",
];

fn model() -> models::Biped2 {
    models::Biped2::default()
}

/// The default plan on biped2, every stage.
fn default_plan() -> &'static [StageResult] {
    static PLAN: OnceLock<Vec<StageResult>> = OnceLock::new();
    PLAN.get_or_init(|| planner::plan(&model(), &PlanSettings::default(), &Stage::ALL).unwrap())
}

fn names(v: &Verification) -> Vec<&str> {
    v.rows
        .iter()
        .map(|r| r.name.as_str())
        .filter(|n| MID_ROWS.contains(n))
        .collect()
}

fn row<'a>(v: &'a Verification, name: &str) -> &'a planner::RowVerdict {
    v.rows
        .iter()
        .find(|r| r.name == name)
        .unwrap_or_else(|| panic!("no row `{name}` in {:?}", v.rows))
}

/// Verify the final stage's solution with `edit` applied.
fn verify_final_with(edit: impl Fn(&mut Vec<f64>)) -> Verification {
    let s = PlanSettings::default();
    let mut x = default_plan()[4].x.clone();
    edit(&mut x);
    verify(&model(), &s, Stage::Final, &x).unwrap().2
}

#[test]
fn the_default_stages_verify_the_mid_rows_they_impose() {
    let res = default_plan();
    assert_eq!(res.len(), 5);
    for r in res {
        let v = &r.verification;
        let want: &[&str] = if r.stage.contact() {
            &MID_ROWS
        } else {
            &MID_ROWS[..1]
        };
        assert_eq!(names(v), want, "stage {}", r.stage.index());
        for n in want {
            let row = row(v, n);
            assert!(row.passed, "stage {}: {row:?}", r.stage.index());
        }
    }
    let final_ = &res[4];
    assert!(
        final_.verification.passed,
        "{:?}",
        final_.verification.failures
    );
    let m = &final_.verification.metrics;
    assert!(
        (m.mid_fraction - final_.x[T_MID] / final_.x[PERIOD]).abs() < 1e-15,
        "{m:?}"
    );
    // biped2 (ℓ = 1) at q = (0, π): ẋ_c = −q̇2, z̈_c = q̇2 (2 q̇1 + q̇2).
    assert!((m.leg_length - 1.0).abs() < 1e-9, "{}", m.leg_length);
    let [p, v, a] = m.contact_at_mid;
    let (dq1, dq2) = (final_.x[DQ1_MID], final_.x[DQ2_MID]);
    assert!(p[0].abs() < 1e-9 && p[1].abs() < 1e-9, "{p:?}");
    assert!((v[0] + dq2).abs() < 1e-6, "ẋ_c = {}, q̇2 = {dq2}", v[0]);
    assert!(
        (a[1] - dq2 * (2.0 * dq1 + dq2)).abs() < 1e-6,
        "z̈_c = {}, q̇2 (2 q̇1 + q̇2) = {}",
        a[1],
        dq2 * (2.0 * dq1 + dq2)
    );
    let margin = PlanSettings::default().constraints.pass_margin;
    assert!(2.0 * dq1 + dq2 >= margin - 1e-8 && -v[0] >= margin);
}

#[test]
fn a_mid_time_at_nine_tenths_of_the_period_fails_mid_fraction() {
    let v = verify_final_with(|x| x[T_MID] = 0.9 * x[PERIOD]);
    let r = row(&v, "mid_fraction");
    assert!(!r.passed && (r.worst - 0.05).abs() < 1e-12, "{r:?}");
    assert!(!v.passed);
    assert!(
        v.failures.iter().any(|f| f.contains("t_m/T = 0.9")),
        "{:?}",
        v.failures
    );
}

#[test]
fn a_contact_point_beside_the_stance_foot_at_mid_time_fails_pass_foot() {
    // q2 = π + 0.05 at t_m: the swing foot sin(0.05) behind the stance foot.
    let v = verify_final_with(|x| x[Q2_MID] = PI + 0.05);
    let r = row(&v, "pass_foot");
    assert!(!r.passed && (r.worst - 0.05f64.sin()).abs() < 1e-9, "{r:?}");
    assert!(!v.passed);
}

#[test]
fn a_swing_foot_that_does_not_move_forward_at_mid_time_fails_pass_forward() {
    // q̇2 = 0 at t_m: ẋ_c = 0.
    let v = verify_final_with(|x| x[DQ2_MID] = 0.0);
    let r = row(&v, "pass_forward");
    assert!(!r.passed, "{r:?}");
    assert!(!row(&v, "pass_clearance").passed);
}

#[test]
fn a_pass_rate_below_the_margin_fails_pass_clearance_only() {
    // 2 q̇1 + q̇2 = margin / 2 at t_m: the foot still moves forward (q̇2 > 0).
    let margin = PlanSettings::default().constraints.pass_margin;
    let v = verify_final_with(|x| x[DQ2_MID] = 0.5 * margin - 2.0 * x[DQ1_MID]);
    let r = row(&v, "pass_clearance");
    assert!(!r.passed && (r.worst - 0.5 * margin).abs() < 1e-6, "{r:?}");
    assert!(row(&v, "pass_forward").passed);
}

#[test]
fn a_pinned_mid_state_in_every_stage_adds_pass_foot_to_the_first_stage() {
    let x = &default_plan()[4].x;
    let mut s = PlanSettings::default();
    let unpinned = verify(&model(), &s, Stage::First, x).unwrap().2;
    assert_eq!(names(&unpinned), ["mid_fraction"]);
    s.stages.pin_mid_always = true;
    let pinned = verify(&model(), &s, Stage::First, x).unwrap().2;
    assert_eq!(
        names(&pinned),
        ["mid_fraction", "pass_foot", "pass_tangent"]
    );
    assert!(row(&pinned, "pass_foot").passed && row(&pinned, "pass_tangent").passed);
}

#[test]
fn a_stance_leg_off_the_vertical_at_mid_time_fails_pass_tangent_only() {
    // q_m = (0.05, π): the swing leg folded onto the stance leg, so the
    // swing foot is still at the stance foot (x_c = 0), but the stance leg
    // leans and the foot moves along it: ż_c = sin(q1) q̇2, ẋ_c = −cos(q1) q̇2,
    // a path slope of tan(q1).
    let v = verify_final_with(|x| x[Q1_MID] = 0.05);
    assert!(row(&v, "pass_foot").passed, "{:?}", row(&v, "pass_foot"));
    let r = row(&v, "pass_tangent");
    assert!(!r.passed && (r.worst - 0.05f64.tan()).abs() < 1e-6, "{r:?}");
    assert!(!v.passed);
}

#[test]
fn the_nlp_pass_rows_are_the_verified_contact_point_quantities() {
    // The rows the solver imposes at t_m and the rows verification checks on
    // the written trajectory are one statement: at the final gait, each NLP
    // row equals its verification quantity, and both hold.
    let s = PlanSettings::default();
    let x = default_plan()[4].x.clone();
    let m = model();
    let p = GaitProblem::new(&m, &s, Stage::Final, x.clone(), x.clone()).unwrap();
    let mut g = vec![0.0; p.rows().len()];
    solver::Problem::constraints(&p, x.as_slice(), &mut g).unwrap();
    let at = |want: Row| {
        let i = p.rows().iter().position(|r| r.0 == want).unwrap();
        (g[i], p.rows()[i].1, p.rows()[i].2)
    };
    let met = &default_plan()[4].verification.metrics;
    let [pos, vel, acc] = met.contact_at_mid;
    let margin = s.constraints.pass_margin;
    let cases = [
        (Row::PassFoot, pos[0]),
        (Row::PassTangent, vel[1] / p.pass_speed()),
        (Row::PassForward, -vel[0]),
        (Row::PassClearance, acc[1] + margin * vel[0]),
    ];
    for (row, want) in cases {
        let (v, lo, hi) = at(row);
        assert!(
            (v - want).abs() < 1e-8,
            "{row:?}: NLP {v}, verification {want}"
        );
        assert!(
            v >= lo - 1e-8 && v <= hi + 1e-8,
            "{row:?}: {v} not in [{lo}, {hi}]"
        );
    }
    assert_eq!(at(Row::PassForward).1, met.leg_length * margin);
    // The tangency row's speed scale is the foot's speed at the stage's start
    // (here the final gait itself), so its value there is the path's slope.
    assert!(
        (p.pass_speed() + vel[0]).abs() < 1e-9,
        "{} vs {}",
        p.pass_speed(),
        -vel[0]
    );
}
