//! What a plan and a sweep report of a planned gait's stability
//! (`cycles::planned`): the same numbers as the direct search, the
//! `stageK.json` keys, and an honest note when no cycle is found.

use cycles::{
    ControllerKind, Controllers, Gains, JointGains, PlannedGait, ShootingOptions, StageFloquet,
    StageStability, Status, find_limit_cycle,
};
use model_dsl::runtime::Model;

fn gait() -> PlannedGait {
    PlannedGait::from_json(include_str!("fixtures/biped2_stage4.json")).unwrap()
}

fn model() -> models::Biped2 {
    let mut m = models::Biped2::default();
    m.set_parameter("eps", 0.07).unwrap();
    m
}

#[test]
fn report_matches_the_direct_search_and_its_json_keys() {
    let (m, g) = (model(), gait());
    let s = StageStability::of(&m, g.stage, &g.data()).unwrap();
    for (kind, got) in [
        (ControllerKind::OpenLoop, &s.open_loop),
        (
            ControllerKind::FlatTracking,
            s.flat_tracking.as_ref().unwrap(),
        ),
    ] {
        let c = Controllers::planned(
            &m,
            kind,
            &g.data(),
            // The report's default: poles at −12/T (T ≈ 3 here, so ≈ −4).
            Gains::default_for(
                planner::GaitTrajectory::<f64>::new(&m, &g.data())
                    .unwrap()
                    .period(),
            ),
            JointGains::from_pole(4.0),
        )
        .unwrap();
        let lc = find_limit_cycle(&m, &c, &g.post_impact(&m).unwrap(), &Default::default());
        assert_eq!(got.multipliers, lc.multipliers);
        assert_eq!(got.radius(), Some(lc.spectral_radius));
    }
    assert!(
        s.open_loop.radius().unwrap() > 1.0
            && s.flat_tracking.as_ref().unwrap().radius().unwrap() < 1.0
    );
    assert_eq!(s.note(), None);
    let v = serde_json::to_value(StageFloquet::of(&s)).unwrap();
    let ol = v["floquet_open_loop"].as_array().unwrap();
    assert_eq!(ol.len(), 3);
    // {re, im}, largest modulus first, equal to the radius.
    let modulus =
        |z: &serde_json::Value| z["re"].as_f64().unwrap().hypot(z["im"].as_f64().unwrap());
    assert_eq!(modulus(&ol[0]), s.open_loop.spectral_radius);
    assert_eq!(v["floquet_tracking"].as_array().unwrap().len(), 3);
    assert!(v.get("floquet_note").is_none(), "{v}");
}

#[test]
fn no_cycle_is_a_note_not_a_number() {
    // The gait planned at eps = 0.07 run on the model at eps = 0.01: the
    // planned input no longer repeats open loop (Newton stops at a residual
    // ≈ 7e-3), while flat tracking still closes the loop.
    let mut m = model();
    m.set_parameter("eps", 0.01).unwrap();
    let g = gait();
    let s = StageStability::of(&m, g.stage, &g.data()).unwrap();
    let c = Controllers::planned(
        &m,
        ControllerKind::OpenLoop,
        &g.data(),
        Gains::default(),
        JointGains::from_pole(4.0),
    )
    .unwrap();
    let lc = find_limit_cycle(
        &m,
        &c,
        &g.post_impact(&m).unwrap(),
        &ShootingOptions::default(),
    );
    assert_eq!(lc.status, Status::NotConverged, "{}", lc.message);
    assert_eq!(s.open_loop.status, lc.status);
    assert_eq!(s.open_loop.radius(), None);
    assert!(s.flat_tracking.as_ref().unwrap().radius().unwrap() < 1.0);
    let note = s.note().unwrap();
    assert!(
        note.starts_with("open loop: no cycle (not-converged at residual"),
        "{note}"
    );
    assert!(!note.contains("flat tracking"), "{note}");
    let v = serde_json::to_value(StageFloquet::of(&s)).unwrap();
    assert!(v["floquet_open_loop"].is_null(), "{v}");
    assert_eq!(v["floquet_tracking"].as_array().unwrap().len(), 3);
    assert_eq!(v["floquet_note"].as_str(), Some(note.as_str()));
}

#[test]
fn a_stage_file_names_its_stage() {
    // `flatwalk plan` writes `"stage": "final"`; that is stage 4.
    assert_eq!(gait().stage, 4);
    let mut doc: serde_json::Value =
        serde_json::from_str(include_str!("fixtures/biped2_stage4.json")).unwrap();
    doc["stage"] = serde_json::json!("sideways");
    let e = PlannedGait::from_json(&doc.to_string())
        .unwrap_err()
        .to_string();
    assert!(e.contains("`stage`"), "{e}");
}
