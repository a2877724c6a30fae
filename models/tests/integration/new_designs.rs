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
