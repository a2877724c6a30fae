//! `spring_compass.model`: along an unforced, undamped swing (RK4 on the compiled
//! dynamics) the energy computed by hand from the geometry — kinetic energy of the three
//! masses and two leg inertias, gravity, the hip spring and its hardening term — stays
//! constant; the springs do enter the dynamics (without them that energy drifts).

use model_dsl::runtime::Model;
use std::f64::consts::PI;

const MH: f64 = 10.0;
const M: f64 = 5.0;
const A: f64 = 0.5;
const L: f64 = 1.0;
const I: f64 = 0.1;
const K: f64 = 20.0;
const K3: f64 = 5.0;
const G: f64 = 9.81;

type State = [f64; 4];

/// T + V from the model file's geometry, written out independently of the derivation.
fn energy_by_hand(z: State, springs: bool) -> f64 {
    let [q1, q2, dq1, dq2] = z;
    let th2 = q1 + q2;
    let dth2 = dq1 + dq2;
    // velocities: stance mass a*dq1, hip l*dq1, swing mass hip + (l - a)*(sin, cos)(th2)
    let vx = L * dq1 * q1.cos() + (L - A) * dth2 * th2.cos();
    let vz = -L * dq1 * q1.sin() - (L - A) * dth2 * th2.sin();
    let t = 0.5 * MH * (L * dq1).powi(2)
        + 0.5 * M * (A * dq1).powi(2)
        + 0.5 * M * (vx * vx + vz * vz)
        + 0.5 * I * dq1 * dq1
        + 0.5 * I * dth2 * dth2;
    let heights = MH * L * q1.cos() + M * A * q1.cos() + M * (L * q1.cos() + (L - A) * th2.cos());
    let s = q2 - PI;
    let spring = if springs {
        0.5 * K * s * s + K3 / 4.0 * s.powi(4)
    } else {
        0.0
    };
    t + G * heights + spring
}

fn accel(m: &impl Model, z: State) -> State {
    let d = m.mass_matrix(&z[..2]);
    let h = m.bias(&z[..2], &z[2..]);
    let det = d[0] * d[3] - d[1] * d[2];
    // D ddq + h = B u with u = 0
    [
        z[2],
        z[3],
        (-d[3] * h[0] + d[1] * h[1]) / det,
        (d[2] * h[0] - d[0] * h[1]) / det,
    ]
}

fn rk4(m: &impl Model, z: State, h: f64) -> State {
    let add = |a: State, k: State, c: f64| -> State { std::array::from_fn(|i| a[i] + c * k[i]) };
    let k1 = accel(m, z);
    let k2 = accel(m, add(z, k1, h / 2.0));
    let k3 = accel(m, add(z, k2, h / 2.0));
    let k4 = accel(m, add(z, k3, h));
    std::array::from_fn(|i| z[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// Largest deviation of the hand energy from its start over 2 s of swing.
fn drift(m: &impl Model, springs: bool) -> (f64, f64) {
    // legs scissored 0.5 rad past aligned, swinging: the spring is loaded throughout
    let mut z: State = [0.15, PI - 0.5, -0.8, 2.5];
    let e0 = energy_by_hand(z, springs);
    let mut worst: f64 = 0.0;
    for _ in 0..2000 {
        z = rk4(m, z, 1e-3);
        worst = worst.max((energy_by_hand(z, springs) - e0).abs());
    }
    (worst, e0)
}

#[test]
fn energy_with_the_hip_springs_is_conserved_without_input_and_damping() {
    let m = models::SpringCompass::default();
    let z: State = [0.2, PI - 0.7, 0.9, -1.3];
    let t = m.kinetic_energy(&z[..2], &z[2..]);
    let v = m.potential_energy(&z[..2]);
    assert!(
        (t + v - energy_by_hand(z, true)).abs() < 1e-10,
        "{} vs {}",
        t + v,
        energy_by_hand(z, true)
    );
    let (worst, e0) = drift(&m, true);
    assert!(
        worst < 1e-8 * e0.abs().max(1.0),
        "energy drift {worst} (E0 = {e0})"
    );
    // The springs act: the same motion does not conserve the energy without them.
    let (without, _) = drift(&m, false);
    println!(
        "hand energy drift over 2 s: {worst:.2e} (E0 = {e0:.4}); without the springs {without:.2e}"
    );
    assert!(without > 1e-2, "spring-free energy drift only {without}");
}

#[test]
fn the_interpreter_agrees_and_the_impact_swaps_the_legs() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("spring_compass.model");
    let i = model_dsl::Interpreted::from_file(path).unwrap();
    let c = models::SpringCompass::default();
    let q = [0.2, PI - 0.4];
    let dq = [-0.7, 1.1];
    let (bc, bi) = (c.bias(&q, &dq), i.bias(&q, &dq));
    assert!(
        bc.iter().zip(&bi).all(|(x, y)| (x - y).abs() < 1e-11),
        "{bc:?} vs {bi:?}"
    );
    assert_eq!(c.input_map(), vec![0.0, 1.0]);
    let im = c.impact(&q, &dq).unwrap();
    assert!((im.q_plus[0] - (q[0] + q[1] - PI)).abs() < 1e-14);
    assert!((im.q_plus[1] - (2.0 * PI - q[1])).abs() < 1e-14);
}
