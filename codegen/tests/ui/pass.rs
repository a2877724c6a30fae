// A model that compiles: the generated struct implements `Model`.
use model_dsl::runtime::Model;

codegen::model!("good.model");

fn main() {
    let p = pendulum::Pendulum::default();
    assert_eq!(p.coordinates(), vec!["th".to_string()]);
    // Energy at rest at the top: m g l.
    assert!((p.potential_energy(&[0.0f64]) - 9.8).abs() < 1e-12);
}
