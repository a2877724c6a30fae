//! Numeric checks of the constructs for real designs, each against an independent
//! computation: springs (energy conserved), dampers (dE/dt = −c ω²), inputs between
//! bodies (virtual power), lets over coordinates and scalar × vector (same model written
//! out), no contact (no impact), singular impacts and wrong relabellings (errors).

use crate::interp::Interpreted;
use crate::runtime::{Model, ModelError};

/// A double pendulum with a torsion spring at the shoulder (rest angle 0.2), one between
/// the links, an optional damper between the links, and a motor between them.
fn pendulum(damping: &str) -> String {
    format!(
        "model p
coordinates q1, q2
param k1 = 3
param k2 = 2
param c = 0.7
param g = 9.81
gravity g
let th2 = q1 + q2
point elbow = [sin(q1), cos(q1)]
body a {{ mass = 1, com = 0.5*elbow, inertia = 0.1, angle = q1 }}
body b {{ mass = 2, com = elbow + 0.5*[sin(th2), cos(th2)], inertia = 0.2, angle = th2 }}
spring k1 on q1 rest 0.2
spring k2 between a b
input u between a b
{damping}
"
    )
}

type State = [f64; 4];

fn accel(m: &impl Model, z: State) -> State {
    let d = m.mass_matrix(&z[..2]);
    let h = m.bias(&z[..2], &z[2..]);
    let det = d[0] * d[3] - d[1] * d[2];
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

fn energy(m: &impl Model, z: State) -> f64 {
    m.kinetic_energy(&z[..2], &z[2..]) + m.potential_energy(&z[..2])
}

#[test]
fn spring_potential_is_the_stated_one_and_energy_is_conserved() {
    let m = Interpreted::from_source("p.model", &pendulum("")).unwrap();
    let q = [0.4f64, -0.9];
    // Independent potential: gravity of both centres of mass plus both springs.
    let za = 0.5 * q[0].cos();
    let zb = q[0].cos() + 0.5 * (q[0] + q[1]).cos();
    let v = 9.81 * (za + 2.0 * zb) + 0.5 * 3.0 * (q[0] - 0.2).powi(2) + 0.5 * 2.0 * q[1].powi(2);
    assert!((m.potential_energy(&q) - v).abs() < 1e-12);
    let mut z = [0.6, -0.3, 1.1, -2.0];
    let e0 = energy(&m, z);
    let mut drift: f64 = 0.0;
    for _ in 0..2000 {
        z = rk4(&m, z, 1e-3);
        drift = drift.max((energy(&m, z) - e0).abs());
    }
    assert!(drift < 1e-8 * e0.abs().max(1.0), "drift {drift}");
    // The springs do enter the dynamics: without them the motion differs.
    let free = Interpreted::from_source(
        "p.model",
        &pendulum("").replace("spring k1 on q1 rest 0.2", ""),
    )
    .unwrap();
    let (a, b) = (m.bias(&q, &[0.0, 0.0]), free.bias(&q, &[0.0, 0.0]));
    assert!(
        (a[0] - b[0] - 3.0 * (0.4 - 0.2)).abs() < 1e-12,
        "{a:?} {b:?}"
    );
}

#[test]
fn damping_dissipates_at_the_rate_c_omega_squared() {
    let m = Interpreted::from_source("p.model", &pendulum("damping c between a b")).unwrap();
    let mut z = [0.6, -0.3, 1.1, -2.0];
    let h = 1e-4;
    for step in 0..50 {
        let (zm, zp) = (rk4(&m, z, -h), rk4(&m, z, h));
        let de_dt = (energy(&m, zp) - energy(&m, zm)) / (2.0 * h);
        let omega = z[3]; // relative angular velocity of b with respect to a
        let expected = -0.7 * omega * omega;
        assert!(
            (de_dt - expected).abs() < 1e-6 * (1.0 + expected.abs()),
            "step {step}: dE/dt = {de_dt}, −c ω² = {expected}"
        );
        z = rk4(&m, z, 1e-2);
    }
    // A damper on a coordinate combination, same rate with ω = d(q1 + q2)/dt.
    let m = Interpreted::from_source("p.model", &pendulum("damping c on q1 + q2")).unwrap();
    let z = [0.2, 0.5, -0.8, 1.7];
    let (zm, zp) = (rk4(&m, z, -h), rk4(&m, z, h));
    let de_dt = (energy(&m, zp) - energy(&m, zm)) / (2.0 * h);
    let expected = -0.7 * (z[2] + z[3]).powi(2);
    assert!((de_dt - expected).abs() < 1e-6 * (1.0 + expected.abs()));
}

#[test]
fn inputs_between_bodies_and_on_combinations_have_the_virtual_power_column() {
    let m = Interpreted::from_source("p.model", &pendulum("")).unwrap();
    // Torque between a and b acts on the relative angle q2 only.
    assert_eq!(m.input_map(), vec![0.0, 1.0]);
    let src = pendulum("").replace("input u between a b", "input u on 2*q1 - q2\ninput w on q2");
    let m = Interpreted::from_source("p.model", &src).unwrap();
    assert_eq!(m.input_map(), vec![2.0, 0.0, -1.0, 1.0]);
    // Absolute angles: the same motor is the column (−1, 1).
    let abs = "model t\ncoordinates a1, a2\nbody x { mass = 1, com = [sin(a1), cos(a1)], inertia = 1, angle = a1 }\n\
               body y { mass = 1, com = [sin(a1) + sin(a2), cos(a1) + cos(a2)], inertia = 1, angle = a2 }\n\
               input u between x y\n";
    let m = Interpreted::from_source("t.model", abs).unwrap();
    assert_eq!(m.input_map(), vec![-1.0, 1.0]);
}

#[test]
fn lets_over_coordinates_and_scaled_vectors_equal_the_written_out_model() {
    let short = Interpreted::from_source("p.model", &pendulum("")).unwrap();
    let long_src = pendulum("")
        .replace("let th2 = q1 + q2\n", "")
        .replace("com = 0.5*elbow", "com = [0.5*sin(q1), 0.5*cos(q1)]")
        .replace(
            "elbow + 0.5*[sin(th2), cos(th2)], inertia = 0.2, angle = th2",
            "elbow + [0.5*sin(q1 + q2), 0.5*cos(q1 + q2)], inertia = 0.2, angle = q1 + q2",
        );
    let long = Interpreted::from_source("p.model", &long_src).unwrap();
    for q in [[0.3f64, -1.2], [2.0, 0.4]] {
        let dq = [0.7, -0.2];
        assert_eq!(short.mass_matrix(&q), long.mass_matrix(&q));
        let (a, b) = (short.bias(&q, &dq), long.bias(&q, &dq));
        assert!((a[0] - b[0]).abs() < 1e-13 && (a[1] - b[1]).abs() < 1e-13);
    }
}

#[test]
fn a_model_without_contact_has_no_impact() {
    let m = Interpreted::from_source("p.model", &pendulum("")).unwrap();
    assert!(!m.has_contact());
    assert!(m.swing_foot(&[0.1f64, 0.2])[0].is_nan());
    let e = m.impact(&[0.1f64, 0.2], &[0.0, 0.0]).unwrap_err();
    assert!(matches!(e, ModelError::NoContact { .. }));
    assert!(e.to_string().contains("has no `contact`"), "{e}");
    let mut d = m.derivation().clone();
    let text = crate::derive::report::render(&mut d, crate::derive::report::Format::Text);
    assert!(!text.contains("Impact"), "{text}");
    assert!(!text.contains("not flat"), "{text}");
}

#[test]
fn a_singular_impact_is_an_error_at_the_contact_line() {
    // A cart-pole "walking" on its pole tip: pinned at the tip, the cart slides freely.
    let src = "model cp\ncoordinates x, th\nparam g = 9.81\ngravity g\n\
               point cart = [x, 0]\npoint tip = cart + [sin(th), cos(th)]\n\
               body c { mass = 1, com = cart }\nbody p { mass = 0.2, com = tip }\n\
               input f on x\ncontact tip\nrelabel x = x, th = th\n";
    let e = Interpreted::from_source("cp.model", src)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("cp.model:10:9: singular impact: det M_s = "),
        "{e}"
    );
}

#[test]
fn a_wrong_relabelling_names_the_failing_condition() {
    let src = crate::BIPED2_SOURCE.replace(
        "relabel q1 = q1 + q2 - pi, q2 = 2*pi - q2",
        "relabel q1 = q1 + q2, q2 = pi - q2",
    );
    let e = Interpreted::from_source("b.model", &src)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("does not map the switching surface onto itself"),
        "{e}"
    );
    // No swap at all: the swing foot stays on the ground, but at the wrong place.
    let src = crate::BIPED2_SOURCE.replace(
        "relabel q1 = q1 + q2 - pi, q2 = 2*pi - q2",
        "relabel q1 = q1, q2 = q2",
    );
    let e = Interpreted::from_source("b.model", &src)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("does not put the new stance foot where the old swing foot was"),
        "{e}"
    );
    let line = src.lines().position(|l| l.starts_with("relabel")).unwrap() + 1;
    assert!(e.starts_with(&format!("b.model:{line}:1:")), "{e}");
}

#[test]
fn the_flat_inverse_covers_two_coordinates_and_one_input_and_says_so() {
    use crate::derive::Derivation;
    // In the class: the report's biped.
    assert!(
        Derivation::from_source("b.model", crate::BIPED2_SOURCE)
            .unwrap()
            .flat
            .is_ok()
    );
    // Two coordinates, one input, but the unactuated row of D depends on q2.
    let d = Derivation::from_source("c.model", crate::COMPASS_SOURCE).unwrap();
    let e = d.flat.unwrap_err();
    assert!(e.contains("D[0][0]") && e.contains("depends on q2"), "{e}");
    // Three links (centres of mass at the joints above) with two motors: a flat output
    // would have two components, a scalar `flat` cannot be one.
    let src = "model three\ncoordinates q1, q2, q3\nparam g = 1\ngravity g\n\
               point p1 = [sin(q1), cos(q1)]\npoint p2 = p1 + [sin(q1 + q2), cos(q1 + q2)]\n\
               body a { mass = 1, com = p1, inertia = 0.1, angle = q1 }\n\
               body b { mass = 1, com = p2, inertia = 0.1, angle = q1 + q2 }\n\
               body c { mass = 1, com = p2, inertia = 0.1, angle = q1 + q2 + q3 }\n\
               input u2 on q2\ninput u3 on q3\nflat y = q1\n";
    let d = Derivation::from_source("three.model", src).unwrap();
    let e = d.flat.unwrap_err();
    assert!(
        e.contains("3 coordinates and 2 inputs") && e.contains("has 2 components"),
        "{e}"
    );
    let note = crate::derive::report::render(
        &mut Derivation::from_source("three.model", src).unwrap(),
        crate::derive::report::Format::Text,
    );
    assert!(note.contains("flat inverse not built: "), "{note}");
    // The flatness class covers it: centres of mass at the joints, constant first row.
    let mut d = Derivation::from_source("three.model", src).unwrap();
    let class = d.flat_class_lines().join("\n");
    assert!(class.starts_with("outside the checked class: "), "{class}");
}
