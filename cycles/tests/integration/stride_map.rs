//! The stride map's exact Jacobian against central finite differences, the
//! integrator step against a halved one, the honest status without a cycle, and
//! the short-period (unstable) gait of the simplest walker.

use cycles::{
    ControllerKind, Controllers, Gains, HybridOptions, JointGains, PlannedGait, ShootingOptions,
    Status, find_limit_cycle, stride, stride_jacobian,
};
use model_dsl::runtime::Model;
use std::f64::consts::PI;

fn walker(gamma: f64) -> models::SimplestWalker {
    let mut w = models::SimplestWalker::default();
    w.set_parameter("gamma", gamma).unwrap();
    w
}

/// Central differences of the stride map, Richardson-extrapolated from steps `h`
/// and `h/2` (error O(h⁴) plus rounding ~ε·|P|/h).
fn fd_jacobian<M: Model>(m: &M, c: &Controllers, x: &[f64], h: f64) -> Vec<f64> {
    let a = central(m, c, x, h);
    let b = central(m, c, x, h / 2.0);
    a.iter().zip(&b).map(|(a, b)| (4.0 * b - a) / 3.0).collect()
}

fn central<M: Model>(m: &M, c: &Controllers, x: &[f64], h: f64) -> Vec<f64> {
    let n = x.len();
    let o = HybridOptions::default();
    let mut jac = vec![0.0; n * n];
    for j in 0..n {
        let mut p = x.to_vec();
        let mut q = x.to_vec();
        p[j] += h;
        q[j] -= h;
        let (fp, fq) = (stride(m, c, &p, &o).unwrap(), stride(m, c, &q, &o).unwrap());
        for i in 0..n {
            jac[i * n + j] = (fp.post[i] - fq.post[i]) / (2.0 * h);
        }
    }
    jac
}

fn compare(exact: &[f64], fd: &[f64], tol: f64) {
    let scale = exact.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let err = exact
        .iter()
        .zip(fd)
        .fold(0.0f64, |a, (e, f)| a.max((e - f).abs()));
    assert!(
        err < tol * scale,
        "exact vs FD: {err:e} (scale {scale})\n{exact:?}\n{fd:?}"
    );
}

#[test]
fn exact_jacobian_matches_finite_differences() {
    // Simplest walker, away from the fixed point.
    let w = walker(0.009);
    let x = vec![0.202, PI - 0.405, -0.201, 0.017];
    let c = Controllers::none();
    let sj = stride_jacobian(&w, &c, &x, &HybridOptions::default()).unwrap();
    // The q̇2 row goes through the impact of the 1e-6 foot mass (condition ~1e6):
    // rounding in central differences is ~1e-16·1e6/h, so h = 2e-4 here.
    compare(&sj.jacobian, &fd_jacobian(&w, &c, &x, 2e-4), 1e-6);
    // Compass gait on a slope (masses on the legs, SI units).
    let cg = models::CompassSlope::default();
    let x = vec![0.26, PI - 0.52, -1.1, 0.7];
    let sj = stride_jacobian(&cg, &c, &x, &HybridOptions::default()).unwrap();
    compare(&sj.jacobian, &fd_jacobian(&cg, &c, &x, 1e-4), 1e-7);
    // biped2 under flat tracking: the derivative goes through the controller.
    let g = PlannedGait::from_json(include_str!("fixtures/biped2_stage4.json")).unwrap();
    let b = models::Biped2::default();
    let c = Controllers::planned(
        &b,
        ControllerKind::FlatTracking,
        &g.data(),
        Gains::default(),
        JointGains::from_pole(4.0),
    )
    .unwrap();
    let mut x = g.post_impact(&b).unwrap();
    x[2] += 0.003;
    x[1] -= 0.002;
    let sj = stride_jacobian(&b, &c, &x, &HybridOptions::default()).unwrap();
    compare(&sj.jacobian, &fd_jacobian(&b, &c, &x, 1e-4), 1e-7);
}

#[test]
fn halving_the_step_leaves_the_fixed_point() {
    let w = walker(0.009);
    let guess = vec![0.2, PI - 0.4, -0.2, 0.0158];
    let c = Controllers::none();
    let a = find_limit_cycle(&w, &c, &guess, &ShootingOptions::default());
    let mut o = ShootingOptions::default();
    o.hybrid.dt /= 2.0;
    let b = find_limit_cycle(&w, &c, &guess, &o);
    assert_eq!((a.status, b.status), (Status::Converged, Status::Converged));
    let d = a
        .state
        .iter()
        .zip(&b.state)
        .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
    assert!(d < 1e-9, "dt vs dt/2: {d:e}");
    assert!((a.multipliers[0][0] - b.multipliers[0][0]).abs() < 1e-8);
}

#[test]
fn level_ground_has_no_passive_cycle() {
    // γ = 0: every impact loses energy and nothing puts it back; no gait exists
    // (the gaits of the slope shrink to standing still as γ → 0, step ~ γ^(1/3)).
    // Newton follows the residual down towards ever shorter steps until the event
    // rule (the foot at least `min_ahead` ahead) stops it, and says so.
    let w = walker(0.0);
    let lc = find_limit_cycle(
        &w,
        &Controllers::none(),
        &[0.2, PI - 0.4, -0.2, 0.0158],
        &ShootingOptions::default(),
    );
    assert_eq!(lc.status, Status::NotConverged, "{lc:?}");
    assert!(!lc.stable && lc.multipliers.is_empty() && lc.spectral_radius.is_nan());
    assert!(lc.residual > ShootingOptions::default().tol, "{lc:?}");
    assert!(!lc.message.is_empty());
}

#[test]
fn a_guess_that_falls_says_so() {
    // Far too slow to get over the stance foot: it falls back.
    let w = walker(0.009);
    let lc = find_limit_cycle(
        &w,
        &Controllers::none(),
        &[0.3, PI - 0.6, -0.01, 0.0],
        &ShootingOptions::default(),
    );
    assert_eq!(lc.status, Status::NoStep, "{lc:?}");
    assert!(
        lc.message.contains("fell") || lc.message.contains("no impact"),
        "{}",
        lc.message
    );
    assert!(lc.residual.is_infinite());
}

#[test]
fn short_period_gait_is_unstable_as_published() {
    // Garcia et al. 1998's second (short-step) period-one gait at γ = 0.009:
    // θ* ≈ 0.19394, θ̇* ≈ −0.20387, multipliers ≈ 4.000 and 0.459.
    let w = walker(0.009);
    let (t, dt) = (0.1939, -0.2039);
    let guess = vec![t, PI - 2.0 * t, dt, -(1.0 - (2.0 * t).cos()) * dt];
    let lc = find_limit_cycle(
        &w,
        &Controllers::none(),
        &guess,
        &ShootingOptions::default(),
    );
    assert_eq!(lc.status, Status::Converged, "{}", lc.message);
    assert!((lc.fixed_point["q1"] - 0.193937).abs() < 1e-5, "{lc:?}");
    assert!((lc.fixed_point["dq1"] - -0.203867).abs() < 1e-5, "{lc:?}");
    let mu = &lc.multipliers;
    assert!((mu[0][0] - 4.000).abs() < 5e-3 && mu[0][1] == 0.0, "{mu:?}");
    assert!((mu[1][0] - 0.459).abs() < 5e-3 && mu[1][1] == 0.0, "{mu:?}");
    assert!(!lc.stable);
}
