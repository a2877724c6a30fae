//! The designs of issue 13, compiled by `codegen::model!`, agree with the interpreter
//! (mass matrix, bias with springs/damping, input map, energies, impact) and keep their
//! distinguishing features: acrobot has no contact, counterweight_biped is flat.

use model_dsl::Interpreted;
use model_dsl::runtime::{Model, ModelError};

fn interp(file: &str) -> Interpreted {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    Interpreted::from_file(path).unwrap()
}

fn close(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= 1e-11 * (1.0 + x.abs().max(y.abs())))
}

fn agree(c: &impl Model, i: &Interpreted) {
    let n = c.dof();
    assert_eq!(n, i.dof());
    let q: Vec<f64> = (0..n)
        .map(|k| 0.3 - 0.2 * k as f64 + 3.0 * (k % 2) as f64)
        .collect();
    let dq: Vec<f64> = (0..n).map(|k| 0.5 - 0.35 * k as f64).collect();
    assert!(close(&c.mass_matrix(&q), &i.mass_matrix(&q)));
    assert!(close(&c.bias(&q, &dq), &i.bias(&q, &dq)));
    assert_eq!(c.input_map(), i.input_map());
    assert!(close(&[c.potential_energy(&q)], &[i.potential_energy(&q)]));
    assert_eq!(c.has_contact(), i.has_contact());
    assert_eq!(c.nominal_pose(), i.nominal_pose());
    assert_eq!(c.joint_limits(), i.joint_limits());
    assert_eq!(c.has_swing_angle(), i.has_swing_angle());
    match (c.swing_angle(&q, &dq), i.swing_angle(&q, &dq)) {
        (Some(a), Some(b)) => assert!(close(&a, &b), "{a:?} vs {b:?}"),
        (a, b) => assert_eq!(a, b),
    }
    match (c.impact(&q, &dq), i.impact(&q, &dq)) {
        (Ok(a), Ok(b)) => {
            assert!(close(&a.q_plus, &b.q_plus));
            assert!(close(&a.dq_plus, &b.dq_plus));
        }
        (Err(a), Err(b)) => assert_eq!(a, b),
        (a, b) => panic!("compiled {a:?} vs interpreted {b:?}"),
    }
}

#[test]
fn compiled_designs_agree_with_the_interpreter() {
    agree(&models::TorsoBiped::default(), &interp("torso_biped.model"));
    agree(&models::KneedBiped::default(), &interp("kneed_biped.model"));
    agree(&models::Acrobot::default(), &interp("acrobot.model"));
    agree(
        &models::CounterweightBiped::default(),
        &interp("counterweight_biped.model"),
    );
}

#[test]
fn compiled_limits_and_swing_angles() {
    agree(&models::Biped2::default(), &interp("biped2.model"));
    agree(&models::Compass::default(), &interp("compass.model"));
    let k = models::KneedBiped::default();
    // Knees bend one way: the stance knee q2 ≥ 0, the swing knee q5 ≤ 0.
    assert_eq!(k.joint_limits(), vec![(1, 0.0, 2.5), (4, -2.5, 0.0)]);
    // The swing angle is the hip-to-foot line's: at q5 = 0 the thigh's, a4 − π.
    let q = [-0.1, 0.2, 0.1, 3.3, 0.0];
    let [phi, _] = k.swing_angle(&q, &[0.0; 5]).unwrap();
    assert!((phi - (q[0] + q[1] + q[3] - std::f64::consts::PI)).abs() < 1e-14);
    // With the knee bent, the line from the hip to the foot, from the downward vertical.
    let q = [-0.1, 0.2, 0.1, 3.3, -0.7];
    let [phi, _] = k.swing_angle(&q, &[0.0; 5]).unwrap();
    let i = interp("kneed_biped.model");
    let foot = k.swing_foot(&q);
    let (l1, l2) = (0.4, 0.4);
    let knee = [l1 * (-0.1f64).sin(), l1 * (-0.1f64).cos()];
    let hip = [knee[0] + l2 * 0.1f64.sin(), knee[1] + l2 * 0.1f64.cos()];
    let (dx, dz) = (foot[0] - hip[0], foot[1] - hip[1]);
    // Angle from the downward vertical, measured like the links' (x = sin, z = cos).
    let expected = dx.atan2(dz) - std::f64::consts::PI;
    let wrap = |a: f64| (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU);
    assert!(
        (wrap(phi) - wrap(expected)).abs() < 1e-12,
        "{phi} vs {expected}"
    );
    assert!(i.has_swing_angle());
}

#[test]
fn features_of_the_designs() {
    let a = models::Acrobot::default();
    assert!(!a.has_contact());
    assert!(matches!(
        a.impact(&[0.1, 0.2], &[0.0, 0.0]),
        Err(ModelError::NoContact { .. })
    ));
    // Two motors between the torso and each leg, in absolute angles.
    assert_eq!(
        models::TorsoBiped::default().input_map(),
        vec![1.0, 0.0, 0.0, 1.0, -1.0, -1.0]
    );
    let c = models::CounterweightBiped::default();
    assert!(c.is_flat());
    // D constant in q (the counterweights put each leg's centre of mass at the hip).
    assert!(close(
        &c.mass_matrix(&[0.1, 3.0]),
        &c.mass_matrix(&[-0.4, 2.2])
    ));
    let p = c.flat_inverse(&[0.1f64, -0.2, 0.3, 0.05, 0.0]).unwrap();
    let y: f64 = c.flat_output(&p.q).unwrap();
    assert!((y - 0.1).abs() < 1e-12, "{y}");
}
