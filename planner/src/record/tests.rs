//! The gait record: a collocation and a flat record written and read back
//! unchanged, their trajectories evaluated consistently (q̈ = dq̇/dt, the
//! points hit), and files that are not schema-2 records
//! refused with a message that names what is missing.

use super::*;
use crate::collocation::{self, CollocationSettings};
use model_dsl::runtime::Model;

fn model_ref() -> ModelRef {
    ModelRef {
        name: "compass".into(),
        source: ModelSource::Builtin {
            name: "compass".into(),
        },
        sha256: "00".into(),
        parameters: [("mh".to_string(), 10.0)].into_iter().collect(),
    }
}

fn compass_record() -> (
    models::Compass,
    GaitRecord,
    crate::collocation::CollocationStageResult,
) {
    let m = models::Compass::default();
    let plan = collocation::plan(&m, &CollocationSettings::default()).unwrap();
    let r = plan.stages.last().unwrap().clone();
    (m, GaitRecord::from_collocation(model_ref(), &r), r)
}

#[test]
fn a_collocation_record_round_trips_and_its_trajectory_is_one_interpolant() {
    let (m, rec, r) = compass_record();
    assert!(rec.verified && rec.stage == "c1");
    assert!(
        rec.rows.iter().any(|row| row.name == "periodic"),
        "{:?}",
        rec.rows
    );
    let text = serde_json::to_string(&serde_json::json!({ "gait": rec })).unwrap();
    let back = GaitRecord::from_json(&text).unwrap();
    assert_eq!(back, rec);
    let tr = GaitTrajectory::<f64>::new(&m, &back.trajectory).unwrap();
    assert_eq!(tr.period(), rec.period);
    // The interpolant's coordinates hit the dense samples the plan wrote.
    for d in r.dense.iter().step_by(7) {
        let j = tr.jet(&m, d.t).unwrap();
        for i in 0..2 {
            assert!((j.q[i] - d.q[i]).abs() < 1e-12, "t = {}", d.t);
        }
    }
    // q̇ = dq/dt and q̈ = dq̇/dt exactly (one quintic); at the points q̈ is
    // the dynamics'.
    let h = 1e-6;
    let mut worst = 0.0f64;
    for k in 1..40 {
        let t = rec.period * (k as f64 + 0.37) / 41.0;
        let (a, b, c) = (
            tr.jet(&m, t - h).unwrap(),
            tr.jet(&m, t).unwrap(),
            tr.jet(&m, t + h).unwrap(),
        );
        for i in 0..2 {
            worst = worst.max(((c.q[i] - a.q[i]) / (2.0 * h) - b.dq[i]).abs());
            assert!(((c.dq[i] - a.dq[i]) / (2.0 * h) - b.ddq[i]).abs() < 1e-5);
        }
    }
    assert!(worst < 1e-6, "|dq/dt − q̇| = {worst}");
    let j = tr.jet(&m, 0.0).unwrap();
    let ddq = collocation::dynamics::accelerations(&m, &j.q, &j.dq, &j.u).unwrap();
    assert!((ddq[0] - j.ddq[0]).abs() < 1e-9 && (ddq[1] - j.ddq[1]).abs() < 1e-9);
    // A dual time differentiates the same polynomials.
    let t = 0.3 * rec.period;
    let jd = tr_dual(&m, &rec)
        .jet(&m, num_dual::Dual64::new(t, 1.0))
        .unwrap();
    let jf = tr.jet(&m, t).unwrap();
    assert!((jd.dq[1].eps - jf.ddq[1]).abs() < 1e-12);
    assert_eq!(tr.start(), r.x[2..6].to_vec());
}

fn tr_dual(m: &models::Compass, rec: &GaitRecord) -> GaitTrajectory<num_dual::Dual64> {
    GaitTrajectory::new(m, &rec.trajectory).unwrap()
}

#[test]
fn a_flat_record_round_trips_and_evaluates_the_flat_inverse() {
    let fixture = include_str!("../../../cycles/tests/integration/fixtures/biped2_stage4.json");
    let doc: serde_json::Value = serde_json::from_str(fixture).unwrap();
    let settings: PlanSettings = serde_json::from_value(doc["settings"].clone()).unwrap();
    let basis = crate::gait::Basis::from_settings(&settings);
    let names = match &basis {
        crate::gait::Basis::Fourier(b) => crate::report::variable_names(b.len()),
        crate::gait::Basis::Spline(b) => crate::report::spline_variable_names(b.len()),
    };
    let x: Vec<f64> = names
        .iter()
        .map(|n| doc["variables"][n].as_f64().unwrap())
        .collect();
    let mut m = models::Biped2::default();
    m.set_parameter("eps", 0.07).unwrap();
    let data = TrajectoryData::Flat {
        settings: Box::new(settings),
        x: x.clone(),
    };
    let tr = GaitTrajectory::<f64>::new(&m, &data).unwrap();
    assert_eq!(tr.period(), x[crate::gait::PERIOD]);
    // At t = T the flat inverse gives the pre-impact state of the decision vector.
    let j = tr.jet(&m, tr.period()).unwrap();
    assert!(
        (j.q[0] - x[crate::gait::Q1_MINUS]).abs() < 1e-9,
        "{:?}",
        j.q
    );
    assert!((j.dq[0] - x[crate::gait::DQ1_MINUS]).abs() < 1e-9);
    // Beyond T the flat output continues by its Taylor polynomial.
    let late = tr.flat(tr.period() + 1e-3).unwrap();
    let end = tr.flat(tr.period()).unwrap();
    assert!((late[0] - end[0] - 1e-3 * end[1]).abs() < 1e-5);
    let text = serde_json::to_string(&data).unwrap();
    assert_eq!(serde_json::from_str::<TrajectoryData>(&text).unwrap(), data);
}

#[test]
fn files_that_are_not_schema_2_records_are_refused_by_name() {
    let err = |s: &str| GaitRecord::from_json(s).unwrap_err().to_string();
    assert!(err("{").contains("not JSON"));
    let e = err(r#"{"settings": {}, "variables": {}}"#);
    assert!(
        e.contains("no `gait` object") && e.contains("flat stage file of schema 1"),
        "{e}"
    );
    let e = err(r#"{"transcription": "collocation"}"#);
    assert!(e.contains("collocation stage file of schema 1"), "{e}");
    let (_, rec, _) = compass_record();
    let mut v = serde_json::to_value(&rec).unwrap();
    v["schema"] = 3.into();
    assert!(err(&v.to_string()).contains("`gait.schema` is 3"));
    let mut v = serde_json::to_value(&rec).unwrap();
    v["trajectory"]["intervals"] = 1_000_000.into();
    assert!(err(&v.to_string()).contains("gait.trajectory.intervals"));
    let mut v = serde_json::to_value(&rec).unwrap();
    v["trajectory"]["x"][3] = serde_json::Value::Null;
    assert!(err(&v.to_string()).contains("`gait`"));
    let mut v = serde_json::to_value(&rec).unwrap();
    v["period"] = (-1.0).into();
    assert!(err(&v.to_string()).contains("must be positive"));
    // The layout must match the model's sizes.
    let mut short = rec.clone();
    if let TrajectoryData::Collocation { x, .. } = &mut short.trajectory {
        x.pop();
    }
    let e = short.trajectory.layout(2, 1).unwrap_err().to_string();
    assert!(e.contains("need"), "{e}");
    assert!(rec.trajectory.layout(2, 1).unwrap().is_some());
}

#[test]
fn a_worst_value_that_is_not_finite_survives_the_file() {
    let rows = vec![
        RowVerdict::new("a", None, "dense", f64::INFINITY, 0.0),
        RowVerdict::new("b", Some("36"), "dense", f64::NEG_INFINITY, 1e-8),
        RowVerdict::new("c", None, "dense", f64::NAN, 1e-8),
    ];
    let text = serde_json::to_string(&rows).unwrap();
    let back: Vec<RowVerdict> = serde_json::from_str(&text).unwrap();
    assert_eq!(back[0].worst, f64::INFINITY);
    assert_eq!(back[1].worst, f64::NEG_INFINITY);
    assert!(back[2].worst.is_nan() && !back[2].passed);
    assert!(!back[0].passed && back[1].passed);
}
