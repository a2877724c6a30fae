//! Tests of the guess-free limit-cycle search.

use super::*;
use std::f64::consts::PI;

/// The CLI's old default guess (near the simplest walker's gait).
fn old_default_guess() -> Vec<f64> {
    let q1: f64 = 0.2;
    vec![q1, PI - 2.0 * q1, -0.2, 0.2 * (1.0 - (2.0 * q1).cos())]
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    inf_dist(a, b) < tol
}

#[test]
fn the_time_scale_is_the_swing_pendulum_frequency() {
    // Goswami's compass: a point mass m at b below the hip, ω₀ = √(g/b).
    let w = time_scale(&models::CompassSlope::default());
    assert!((w - (9.81f64 / 0.5).sqrt()).abs() < 1e-6, "{w}");
    // The simplest walker: foot mass 1e-6 at l = 1, g = 1.
    let w = time_scale(&models::SimplestWalker::default());
    assert!((w - 1.0).abs() < 1e-6, "{w}");
}

#[test]
fn compass_slope_default_without_a_guess_is_goswamis_gait() {
    let m = models::CompassSlope::default();
    let s = search_limit_cycle(&m, &SearchOptions::default());
    assert_eq!(s.cycle.status, Status::Converged, "{}", s.cycle.message);
    assert!(matches!(s.found_by, FoundBy::Grid(_)), "{}", s.found_by);
    let reference = [0.27103, 2.59954, -1.09238, 0.71501];
    assert!(
        close(&s.cycle.state, &reference, 1e-4),
        "{:?}",
        s.cycle.state
    );
    assert!(
        (s.cycle.period - 0.73435).abs() < 1e-4,
        "{}",
        s.cycle.period
    );
    assert!(s.cycle.stable);
    // The short unstable gait (period 0.5819) is found too and listed, not reported.
    assert!(
        s.others
            .iter()
            .any(|o| (o.period - 0.5819).abs() < 1e-3 && o.spectral_radius > 1.0),
        "{:?}",
        s.others
    );
}

#[test]
fn simplest_walker_without_a_guess_matches_newton_from_a_guess() {
    let mut m = models::SimplestWalker::default();
    let newton = |m: &models::SimplestWalker, x: &[f64]| {
        let lc = find_limit_cycle(m, &Controllers::none(), x, &ShootingOptions::default());
        assert_eq!(lc.status, Status::Converged);
        lc
    };
    // γ = 0.009: Newton from the CLI's old default guess gives Garcia's gait.
    m.set_parameter("gamma", 0.009).unwrap();
    let s = search_limit_cycle(&m, &SearchOptions::default());
    assert_eq!(s.cycle.status, Status::Converged, "{}", s.cycle.message);
    let by_guess = newton(&m, &old_default_guess());
    assert!(
        close(&s.cycle.state, &by_guess.state, 1e-8),
        "{:?}",
        s.cycle.state
    );
    assert!((s.cycle.state[0] - 0.20031).abs() < 1e-5);
    assert!(
        (s.cycle.period - 3.8824632).abs() < 1e-6,
        "{}",
        s.cycle.period
    );
    assert!(s.cycle.stable);
    // γ = 0.015: the stable long-period gait, as Newton finds it from the γ = 0.009
    // cycle. (From the old default guess Newton lands on the short-period, unstable
    // gait instead: the search reports the stable one.)
    let at_009 = by_guess.state;
    m.set_parameter("gamma", 0.015).unwrap();
    let s = search_limit_cycle(&m, &SearchOptions::default());
    assert_eq!(s.cycle.status, Status::Converged, "{}", s.cycle.message);
    let by_guess = newton(&m, &at_009);
    assert!(
        close(&s.cycle.state, &by_guess.state, 1e-8),
        "{:?} vs {:?} ({})",
        s.cycle.state,
        by_guess.state,
        s.found_by
    );
    assert!(
        (s.cycle.period - 3.9120034).abs() < 1e-6,
        "{}",
        s.cycle.period
    );
    assert!(s.cycle.stable, "{}", s.cycle.spectral_radius);
    let short = newton(&m, &old_default_guess());
    assert!((short.period - 3.0747).abs() < 1e-3 && !short.stable);
}

#[test]
fn continuation_follows_the_stable_gait_past_its_period_doubling() {
    // From Garcia's gait at γ = 0.009 to γ = 0.018, beyond the period doubling at
    // ≈ 0.0151: the same cycle as Newton from the γ = 0.017 cycle, now unstable
    // through a multiplier below −1.
    let mut m = models::SimplestWalker::default();
    let opts = ShootingOptions::default();
    let x009 = find_limit_cycle(&m, &Controllers::none(), &old_default_guess(), &opts).state;
    let (lc, steps) = continue_in(&m, "gamma", 0.009, 0.018, &x009, &opts).unwrap();
    assert!(steps >= 2, "{steps}");
    assert_eq!(lc.status, Status::Converged);
    m.set_parameter("gamma", 0.017).unwrap();
    let x017 = continue_in(&m, "gamma", 0.009, 0.017, &x009, &opts)
        .unwrap()
        .0
        .state;
    m.set_parameter("gamma", 0.018).unwrap();
    let by_newton = find_limit_cycle(&m, &Controllers::none(), &x017, &opts);
    assert!(close(&lc.state, &by_newton.state, 1e-8));
    assert!((lc.period - 3.9253879).abs() < 1e-6, "{}", lc.period);
    assert!(
        !lc.stable && lc.multipliers[0][0] < -1.0,
        "{:?}",
        lc.multipliers
    );
}

#[test]
fn an_interpreted_model_file_gives_the_compiled_cycle() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/compass_slope.model");
    let mut file = model_dsl::Interpreted::from_file(std::path::Path::new(path)).unwrap();
    let mut compiled = models::CompassSlope::default();
    file.set_parameter("gamma", 0.07).unwrap();
    compiled.set_parameter("gamma", 0.07).unwrap();
    let a = search_limit_cycle(&file, &SearchOptions::default());
    assert_eq!(a.cycle.status, Status::Converged, "{}", a.cycle.message);
    // A fixed point of the compiled model's stride map too.
    let b = find_limit_cycle(
        &compiled,
        &Controllers::none(),
        &a.cycle.state,
        &ShootingOptions::default(),
    );
    assert_eq!((b.status, b.iterations), (Status::Converged, 0));
    assert!(
        a.cycle.stable && (a.cycle.period - 0.7488).abs() < 1e-3,
        "{}",
        a.cycle.period
    );
}

#[test]
fn level_ground_has_no_passive_cycle_and_says_so() {
    let mut m = models::SimplestWalker::default();
    m.set_parameter("gamma", 0.0).unwrap();
    let s = search_limit_cycle(&m, &SearchOptions::default());
    assert_ne!(s.cycle.status, Status::Converged);
    assert!(matches!(s.found_by, FoundBy::NotFound { .. }));
    assert!(
        s.cycle.message.starts_with("no passive cycle found from"),
        "{}",
        s.cycle.message
    );
    assert!(s.cycle.multipliers.is_empty() && !s.cycle.stable);
}
