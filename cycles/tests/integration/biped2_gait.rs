//! The default biped2 gait (the planner's stage 4, committed as a fixture written by
//! `flatwalk plan`): open-loop multipliers (unstable) and the flat-tracking closed
//! loop (stable; a perturbed walker returns to the cycle).

use cycles::{
    ControllerKind, Controllers, Gains, HybridOptions, JointGains, LimitCycle, PlannedGait,
    ShootingOptions, Status, find_limit_cycle, simulate,
};
use model_dsl::runtime::Model;

fn gait() -> PlannedGait {
    PlannedGait::from_json(include_str!("fixtures/biped2_stage4.json")).unwrap()
}

/// The fixture's `model_parameters` (eps = 0.07, biped2's default).
fn model(_g: &PlannedGait) -> models::Biped2 {
    let mut m = models::Biped2::default();
    m.set_parameter("eps", 0.07).unwrap();
    m
}

fn cycle(
    kind: ControllerKind,
    gains: Gains,
) -> (models::Biped2, Controllers, LimitCycle, Vec<f64>) {
    let g = gait();
    let m = model(&g);
    let ctrl =
        Controllers::planned(&m, kind, &g.data(), gains, JointGains::from_pole(4.0)).unwrap();
    let x0 = g.post_impact(&m).unwrap();
    let lc = find_limit_cycle(&m, &ctrl, &x0, &ShootingOptions::default());
    assert_eq!(lc.status, Status::Converged, "{}", lc.message);
    (m, ctrl, lc, x0)
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()))
}

#[test]
fn open_loop_gait_is_unstable() {
    let (_, _, lc, x0) = cycle(ControllerKind::OpenLoop, Gains::default());
    // The planned post-impact state is the open-loop fixed point (the plan's own
    // periodicity error is ~3e-10).
    assert!(dist(&lc.state, &x0) < 1e-8, "{:?} vs {x0:?}", lc.state);
    assert!((lc.period - gait().period()).abs() < 1e-7);
    // Measured earlier from the CSV by others: ≈ −4.02, 0.69, −0.04.
    let mu = &lc.multipliers;
    assert_eq!(mu.len(), 3);
    assert!(
        mu.iter().all(|v| v[1].abs() < 1e-9),
        "real multipliers: {mu:?}"
    );
    assert!((mu[0][0] - -4.02).abs() < 0.01, "{mu:?}");
    assert!((mu[1][0] - 0.69).abs() < 0.01, "{mu:?}");
    assert!((mu[2][0] - -0.04).abs() < 0.01, "{mu:?}");
    assert!(!lc.stable);
}

#[test]
fn flat_tracking_is_stable_and_recovers() {
    let (m, ctrl, lc, x0) = cycle(ControllerKind::FlatTracking, Gains::default());
    // Tracking the planned reference leaves the planned cycle a fixed point.
    assert!(dist(&lc.state, &x0) < 1e-8);
    assert!(lc.stable, "{:?}", lc.multipliers);
    assert!(lc.spectral_radius < 0.2, "{:?}", lc.multipliers);
    // A push (q̇1 + 0.01 after an impact) decays by about the leading multiplier per step.
    let mut z = lc.state.clone();
    z[2] += 0.01;
    let sim = simulate(&m, &ctrl, &z, 6, &HybridOptions::default(), 0);
    assert!(sim.stopped.is_none(), "{:?}", sim.stopped);
    let d: Vec<f64> = sim
        .steps
        .iter()
        .map(|s| dist(&s.post_impact, &lc.state))
        .collect();
    assert!(d.windows(2).all(|w| w[1] < 0.3 * w[0]), "{d:?}");
    assert!(d[5] < 1e-6, "{d:?}");
    // The same push open loop: the walker leaves the cycle (it grows ×4 per step
    // until it falls or the steps stop being steps).
    let ol = Controllers::planned(
        &m,
        ControllerKind::OpenLoop,
        &gait().data(),
        Gains::default(),
        JointGains::from_pole(4.0),
    )
    .unwrap();
    let sim = simulate(&m, &ol, &z, 6, &HybridOptions::default(), 0);
    let grew = sim
        .steps
        .iter()
        .map(|s| dist(&s.post_impact, &lc.state))
        .fold(0.0, f64::max);
    assert!(
        sim.stopped.is_some() || grew > 0.05,
        "{grew} {:?}",
        sim.stopped
    );
}

#[test]
fn higher_gains_shrink_the_closed_loop_multipliers() {
    let (_, _, slow, _) = cycle(ControllerKind::FlatTracking, Gains::from_pole(2.0));
    let (_, _, fast, _) = cycle(ControllerKind::FlatTracking, Gains::from_pole(8.0));
    assert!(
        fast.spectral_radius < slow.spectral_radius,
        "{} vs {}",
        fast.spectral_radius,
        slow.spectral_radius
    );
}

#[test]
fn a_stage_file_with_the_old_flat_settings_says_so() {
    let old = r#"{"settings": {"basis": "fourier", "max_iter": 5}, "variables": {}}"#;
    let e = PlannedGait::from_json(old).unwrap_err().to_string();
    assert!(e.contains("old flat layout"), "{e}");
    // The fixture's nested settings are the defaults (the guess aside: JSON
    // parsing without serde_json's float_roundtrip may move its last bit).
    let mut s = gait().settings;
    s.guess = planner::Guess::default();
    assert_eq!(s, planner::PlanSettings::default());
}
