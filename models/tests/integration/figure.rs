//! The stick figure of every compiled model equals the interpreter's (same layout,
//! same node positions), at parameter defaults and after a parameter change.

use model_dsl::Interpreted;
use model_dsl::runtime::Model;

fn interp(file: &str) -> Interpreted {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    Interpreted::from_file(path).unwrap()
}

fn same_figure(c: &impl Model, i: &Interpreted) {
    assert_eq!(c.figure_layout(), i.figure_layout(), "{}", c.name());
    let n = c.dof();
    for k in 0..3 {
        let q: Vec<f64> = (0..n)
            .map(|j| 0.2 + 0.45 * k as f64 - 0.3 * j as f64 + 2.9 * (j % 2) as f64)
            .collect();
        let a = c.stick_figure(&q).unwrap();
        let b = i.stick_figure(&q).unwrap();
        assert_eq!(a.positions.len(), b.positions.len());
        for (p, r) in a.positions.iter().zip(&b.positions) {
            for d in 0..2 {
                assert!(
                    (p[d] - r[d]).abs() <= 1e-12 * (1.0 + p[d].abs()),
                    "{}: {p:?} vs {r:?}",
                    c.name()
                );
            }
        }
        // The contact node is the swing foot.
        if c.has_contact() {
            let f = a.contact().unwrap();
            let s = c.swing_foot(&q);
            assert!((f[0] - s[0]).abs() < 1e-12 && (f[1] - s[1]).abs() < 1e-12);
        } else {
            assert_eq!(a.contact(), None);
        }
    }
    assert!(c.stick_figure(&vec![0.0; n + 1]).is_err());
}

#[test]
fn compiled_figures_agree_with_the_interpreter() {
    same_figure(&models::Biped2::default(), &interp("biped2.model"));
    same_figure(&models::Biped2Dim::default(), &interp("biped2_dim.model"));
    same_figure(&models::Compass::default(), &interp("compass.model"));
    same_figure(
        &models::SimplestWalker::default(),
        &interp("simplest_walker.model"),
    );
    same_figure(
        &models::CompassSlope::default(),
        &interp("compass_slope.model"),
    );
    same_figure(&models::TorsoBiped::default(), &interp("torso_biped.model"));
    same_figure(&models::KneedBiped::default(), &interp("kneed_biped.model"));
    same_figure(&models::Acrobot::default(), &interp("acrobot.model"));
    same_figure(
        &models::CounterweightBiped::default(),
        &interp("counterweight_biped.model"),
    );
    same_figure(
        &models::SpringCompass::default(),
        &interp("spring_compass.model"),
    );
}

#[test]
fn compiled_figure_follows_its_parameters() {
    let mut c = models::KneedBiped::default();
    let mut i = interp("kneed_biped.model");
    c.set_parameter("lt", 0.9).unwrap();
    i.set_parameter("lt", 0.9).unwrap();
    same_figure(&c, &i);
    let q = [0.0; 5];
    let f = c.stick_figure(&q).unwrap();
    // Upright: the torso's end is lt above the hip.
    let (hip, end) = (f.position("hip").unwrap(), f.position("torso.end").unwrap());
    assert!((end[1] - hip[1] - 0.9).abs() < 1e-12 && (end[0] - hip[0]).abs() < 1e-12);
}
