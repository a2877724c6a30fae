//! Garcia et al. (1998), "The simplest walking model": the fixed point and the
//! multipliers of `models/simplest_walker.model` at γ = 0.009, against the paper and
//! against an independent implementation of the paper's m/M → 0 limit equations
//! written here by hand (own RK4 and event, finite-difference Jacobian).

use cycles::{Controllers, ShootingOptions, Status, find_limit_cycle};
use model_dsl::runtime::Model;
use std::f64::consts::PI;

/// Garcia's (θ, θ̇, φ, φ̇) → the model's (q1, q2, q̇1, q̇2): q1 = θ, q2 = π − φ.
fn from_garcia(theta: f64, dtheta: f64, phi: f64, dphi: f64) -> Vec<f64> {
    vec![theta, PI - phi, dtheta, -dphi]
}

/// The paper's limit equations (β = m/M → 0), state (θ, φ, θ̇, φ̇):
/// θ̈ = sin(θ − γ), φ̈ = sin(θ − γ) + sin φ (θ̇² − cos(θ − γ)).
fn limit_rhs(z: [f64; 4], gamma: f64) -> [f64; 4] {
    let tdd = (z[0] - gamma).sin();
    let pdd = tdd + z[1].sin() * (z[2] * z[2] - (z[0] - gamma).cos());
    [z[2], z[3], tdd, pdd]
}

fn limit_rk4(z: [f64; 4], h: f64, gamma: f64) -> [f64; 4] {
    let add = |a: [f64; 4], k: [f64; 4], c: f64| std::array::from_fn(|i| a[i] + c * k[i]);
    let k1 = limit_rhs(z, gamma);
    let k2 = limit_rhs(add(z, k1, h / 2.0), gamma);
    let k3 = limit_rhs(add(z, k2, h / 2.0), gamma);
    let k4 = limit_rhs(add(z, k3, h), gamma);
    std::array::from_fn(|i| z[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// The paper's reduced stride map (θ, θ̇) → (θ, θ̇) just after heelstrike
/// (φ = 2θ, φ̇ = (1 − cos 2θ) θ̇ there); heelstrike φ − 2θ = 0 with θ < 0.
fn limit_stride(x: [f64; 2], gamma: f64) -> ([f64; 2], f64) {
    let h = 1e-3;
    let mut t = 0.0;
    let mut z = [x[0], 2.0 * x[0], x[1], (1.0 - (2.0 * x[0]).cos()) * x[1]];
    let ev = |z: &[f64; 4]| z[1] - 2.0 * z[0];
    loop {
        let zn = limit_rk4(z, h, gamma);
        if zn[0] < -0.05 && ev(&z) < 0.0 && ev(&zn) >= 0.0 {
            let (mut lo, mut hi) = (0.0, h);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if ev(&limit_rk4(z, mid, gamma)) < 0.0 {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            let pre = limit_rk4(z, 0.5 * (lo + hi), gamma);
            return (
                [-pre[0], (2.0 * pre[0]).cos() * pre[2]],
                t + 0.5 * (lo + hi),
            );
        }
        z = zn;
        t += h;
    }
}

/// Fixed point and eigenvalues of the limit map (Newton with central differences).
fn limit_cycle(guess: [f64; 2], gamma: f64) -> ([f64; 2], [[f64; 2]; 2], f64) {
    let mut x = guess;
    let mut jac = [[0.0; 2]; 2];
    for _ in 0..12 {
        let f = limit_stride(x, gamma).0;
        let r = [f[0] - x[0], f[1] - x[1]];
        for j in 0..2 {
            let mut p = x;
            let mut m = x;
            p[j] += 1e-6;
            m[j] -= 1e-6;
            let (fp, fm) = (limit_stride(p, gamma).0, limit_stride(m, gamma).0);
            for i in 0..2 {
                jac[i][j] = (fp[i] - fm[i]) / 2e-6;
            }
        }
        let a = [[jac[0][0] - 1.0, jac[0][1]], [jac[1][0], jac[1][1] - 1.0]];
        let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        x[0] -= (a[1][1] * r[0] - a[0][1] * r[1]) / det;
        x[1] -= (a[0][0] * r[1] - a[1][0] * r[0]) / det;
    }
    (x, jac, limit_stride(x, gamma).1)
}

fn eig2(j: [[f64; 2]; 2]) -> [[f64; 2]; 2] {
    let tr = j[0][0] + j[1][1];
    let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    let disc = tr * tr / 4.0 - det;
    if disc < 0.0 {
        [[tr / 2.0, (-disc).sqrt()], [tr / 2.0, -(-disc).sqrt()]]
    } else {
        [[tr / 2.0 + disc.sqrt(), 0.0], [tr / 2.0 - disc.sqrt(), 0.0]]
    }
}

fn walker(gamma: f64) -> models::SimplestWalker {
    let mut w = models::SimplestWalker::default();
    w.set_parameter("gamma", gamma).unwrap();
    w
}

#[test]
fn long_period_gait_matches_garcia() {
    let model = walker(0.009);
    let guess = from_garcia(0.2, -0.2, 0.4, (1.0 - 0.4f64.cos()) * -0.2);
    let t0 = std::time::Instant::now();
    let lc = find_limit_cycle(
        &model,
        &Controllers::none(),
        &guess,
        &ShootingOptions::default(),
    );
    eprintln!("{lc:#?} in {:?}", t0.elapsed());
    assert_eq!(lc.status, Status::Converged, "{}", lc.message);
    // Garcia et al. 1998 (γ = 0.009, long-period gait): θ* = 0.20031, θ̇* = −0.19983
    // (post-heelstrike), φ* = 2θ*.
    let (q1, dq1) = (lc.fixed_point["q1"], lc.fixed_point["dq1"]);
    assert!((q1 - 0.20031).abs() < 1e-5, "theta* = {q1}");
    assert!((dq1 - (-0.19983)).abs() < 1e-5, "dtheta* = {dq1}");
    assert!(
        (PI - lc.fixed_point["q2"] - 2.0 * q1).abs() < 1e-9,
        "phi* = 2 theta*"
    );
    // Independent limit-equation oracle.
    let (xl, jl, tl) = limit_cycle([0.2, -0.2], 0.009);
    let el = eig2(jl);
    eprintln!("limit oracle: fixed point {xl:?}, period {tl}, eigenvalues {el:?}");
    assert!((q1 - xl[0]).abs() < 1e-5 && (dq1 - xl[1]).abs() < 1e-5);
    assert!(
        (lc.period - tl).abs() < 1e-5,
        "period {} vs {tl}",
        lc.period
    );
    // Published (Garcia et al. 1998): λ = −0.191 ± 0.556i for this gait; the
    // model's third multiplier is O(m/M) (the trailing foot's mass).
    let mu = &lc.multipliers;
    assert_eq!(mu.len(), 3);
    assert!(lc.stable);
    for (a, b) in mu[..2].iter().zip(&el) {
        assert!(
            (a[0] - b[0]).abs() < 1e-4 && (a[1].abs() - b[1].abs()).abs() < 1e-4,
            "{a:?} vs {b:?}"
        );
        assert!(
            (a[0] - -0.191).abs() < 2e-3 && (a[1].abs() - 0.556).abs() < 2e-3,
            "{a:?}"
        );
    }
    assert!(
        mu[2][0].hypot(mu[2][1]) < 1e-3,
        "third multiplier {:?}",
        mu[2]
    );
    assert!(lc.section_leak < 1e-9, "leak {}", lc.section_leak);
}

#[test]
fn finite_foot_mass_matches_a_published_root() {
    // Bhounsule's passivewalker.m (Cornell, 2009) lists its root for M = 1000,
    // m = 1 (m/M = 1e-3), γ = 0.009: θ* = 0.200161072169750, θ̇* = −0.199906060087682,
    // φ* = 0.400322144339512, φ̇* = −0.015805473227965 (Garcia's coordinates).
    let mut model = walker(0.009);
    model.set_parameter("m", 1e-3).unwrap();
    let guess = from_garcia(0.2, -0.2, 0.4, -0.0158);
    let lc = find_limit_cycle(
        &model,
        &Controllers::none(),
        &guess,
        &ShootingOptions::default(),
    );
    assert_eq!(lc.status, Status::Converged, "{}", lc.message);
    let want = from_garcia(
        0.200161072169750,
        -0.199906060087682,
        0.400322144339512,
        -0.015805473227965,
    );
    for (got, want) in lc.state.iter().zip(&want) {
        assert!((got - want).abs() < 1e-9, "{:?} vs {want:?}", lc.state);
    }
}
