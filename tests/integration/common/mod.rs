//! Shared helpers for the model tests: a proptest runner with fixed seeds, RK4, state
//! strategies.
#![allow(dead_code)]

use model_dsl::runtime::{Model, Scalar};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestCaseResult, TestRunner};
use std::f64::consts::PI;

/// Run `test` on `cases` values drawn from `strategy` with a fixed seed (reproducible in
/// CI); a failure (a `prop_assert!` or a panic) is shrunk and reported with the smallest
/// input found.
pub fn check<S: Strategy>(
    cases: u32,
    seed: u64,
    strategy: S,
    test: impl Fn(S::Value) -> TestCaseResult,
) {
    let config = Config {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        ..Config::default()
    };
    if let Err(e) = TestRunner::new(config).run(&strategy, test) {
        panic!("{e}");
    }
}

/// Solve the small dense system `a x = b` (f64).
pub fn solve(mut a: Vec<f64>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    model_dsl::numeric::solve(&mut a, &mut b, n, "test system").expect("regular");
    b
}

/// Swing-phase accelerations `q̈ = D⁻¹ (B u − h)`.
pub fn accel<M: Model>(m: &M, q: &[f64], dq: &[f64], u: &[f64]) -> Vec<f64> {
    let n = q.len();
    let h = m.bias(q, dq);
    let b = m.input_map();
    let nu = u.len();
    let rhs: Vec<f64> = (0..n)
        .map(|i| (0..nu).map(|k| b[i * nu + k] * u[k]).sum::<f64>() - h[i])
        .collect();
    solve(m.mass_matrix(q), rhs)
}

/// One RK4 step of the swing dynamics with `u = 0`.
pub fn rk4_step<M: Model>(m: &M, q: &mut [f64], dq: &mut [f64], dt: f64) {
    let n = q.len();
    let u = vec![0.0; m.inputs().len()];
    let f = |q: &[f64], dq: &[f64]| (dq.to_vec(), accel(m, q, dq, &u));
    let add =
        |x: &[f64], k: &[f64], s: f64| x.iter().zip(k).map(|(a, b)| a + s * b).collect::<Vec<_>>();
    let (k1q, k1v) = f(q, dq);
    let (k2q, k2v) = f(&add(q, &k1q, dt / 2.0), &add(dq, &k1v, dt / 2.0));
    let (k3q, k3v) = f(&add(q, &k2q, dt / 2.0), &add(dq, &k2v, dt / 2.0));
    let (k4q, k4v) = f(&add(q, &k3q, dt), &add(dq, &k3v, dt));
    for i in 0..n {
        q[i] += dt / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
        dq[i] += dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
    }
}

/// Pre-impact states on the surface `2 q1 + q2 = π` (stance leg behind, walking towards
/// −x as in the seed: `q1 < 0`).
pub fn pre_impact_state() -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> {
    (-0.7..-0.05f64, -1.5..0.5f64, -2.0..2.0f64)
        .prop_map(|(q1, dq1, dq2)| (vec![q1, PI - 2.0 * q1], vec![dq1, dq2]))
}

/// Swing-phase states of a two-coordinate biped.
pub fn state() -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> {
    (-0.8..0.8f64, 1.0..5.0f64, -1.5..1.5f64, -2.0..2.0f64)
        .prop_map(|(q1, q2, dq1, dq2)| (vec![q1, q2], vec![dq1, dq2]))
}

/// Relative difference with an absolute floor of 1.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1.0)
}

/// Generic re-export check: every `Scalar` works (compile-time use).
pub fn total_energy<M: Model, D: Scalar>(m: &M, q: &[D], dq: &[D]) -> D {
    m.kinetic_energy(q, dq) + m.potential_energy(q)
}
