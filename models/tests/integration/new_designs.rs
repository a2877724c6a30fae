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

/// The three-link design's vector flat output compiled by `model!` gives what the
/// interpreter gives: the class's coordinates, `[φ, ÿ1]` with its derivatives, and so
/// the same flat inverse (issue 21, "the same results compiled and interpreted").
#[test]
fn torso_counterweight_flat_class_compiled_agrees_with_the_interpreter() {
    use model_dsl::runtime::flat_class;
    use num_dual::{Dual2_64, Dual64};
    let c = models::TorsoCounterweight::default();
    let i = interp("../models/torso_counterweight.model");
    agree(&c, &i);
    let out = c.flat_class().expect("compiled flat class");
    assert_eq!(Some(out.clone()), i.flat_class());
    assert_eq!((out.unactuated, out.pair, out.others), (0, 1, vec![2]));
    assert!(flat_class::is_vector(&c));
    for k in 0..5 {
        let t = k as f64;
        let q = [-0.25 + 0.1 * t, 3.0 + 0.15 * t, 0.3 - 0.2 * t];
        let dq = [-0.5 + 0.05 * t, 0.2 - 0.1 * t, 0.4 * t - 0.3];
        let (a, b) = (
            c.flat_class_values(&q).unwrap(),
            i.flat_class_values(&q).unwrap(),
        );
        assert!(close(&a, &b), "{a:?} {b:?}");
        // Second derivatives along a direction: the duals agree too.
        let d2 = |v: &[f64]| -> Vec<Dual2_64> {
            v.iter()
                .zip(&dq)
                .map(|(&x, &e)| Dual2_64::new(x, e, 0.0))
                .collect()
        };
        let (a, b) = (
            c.flat_class_values(&d2(&q)).unwrap(),
            i.flat_class_values(&d2(&q)).unwrap(),
        );
        for (x, y) in a.iter().zip(&b) {
            assert!(
                close(&[x.re, x.v1, x.v2], &[y.re, y.v1, y.v2]),
                "{x:?} {y:?}"
            );
        }
        // The run-time inverse on the compiled model returns the state, with exact
        // first derivatives along a direction in y.
        let ddq = [0.1, -0.2, 0.3];
        let jet = flat_class::motion_jet(&c, &q, &dq, &ddq).unwrap();
        let p = flat_class::inverse(&c, &jet, &q).unwrap();
        assert!(close(&p.q, &q) && close(&p.dq, &dq), "{p:?}");
        // The same inverse with y1 seeded as the dual direction: value and derivative
        // (implicit-function theorem) agree between compiled and interpreted.
        let mut jd = flat_class::FlatJet {
            y1: jet.y1.map(Dual64::from),
            others: jet.others.iter().map(|o| o.map(Dual64::from)).collect(),
        };
        jd.y1[0].eps = 1.0;
        let pd = flat_class::inverse(&c, &jd, &q).unwrap();
        let pi = flat_class::inverse(&i, &jd, &q).unwrap();
        let parts = |p: &model_dsl::runtime::FlatPoint<Dual64>| -> Vec<f64> {
            [&p.q, &p.dq, &p.ddq, &p.u]
                .iter()
                .flat_map(|v| v.iter().flat_map(|x| [x.re, x.eps]))
                .collect()
        };
        let (a, b) = (parts(&pd), parts(&pi));
        assert!(a.iter().skip(1).step_by(2).any(|e| e.abs() > 1e-3), "{a:?}");
        assert!(close(&a, &b), "{a:?}\n{b:?}");
    }
    // Outside the class, the compiled model says so.
    assert!(models::KneedBiped::default().flat_class().is_none());
}
