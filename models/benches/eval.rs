//! Evaluation speed of the derived biped2: compiled (`models::Biped2`) vs interpreted
//! (`model_dsl::Interpreted`), f64 and num-dual. Run: `cargo bench -p models`.

use criterion::{Criterion, criterion_group, criterion_main};
use model_dsl::runtime::Model;
use num_dual::Dual64;
use std::hint::black_box;

fn bench<M: Model>(c: &mut Criterion, label: &str, m: &M) {
    let y = [0.3, -0.2, 0.4, 0.1, -0.3];
    let q = [-0.3, std::f64::consts::PI + 0.6];
    let dq = [-0.8, 0.4];
    c.bench_function(&format!("{label}/flat_inverse f64"), |b| {
        b.iter(|| m.flat_inverse(black_box(&y)).unwrap())
    });
    let yd = y.map(Dual64::from);
    c.bench_function(&format!("{label}/flat_inverse Dual64"), |b| {
        b.iter(|| m.flat_inverse(black_box(&yd)).unwrap())
    });
    c.bench_function(&format!("{label}/impact f64"), |b| {
        b.iter(|| m.impact(black_box(&q), black_box(&dq)).unwrap())
    });
    c.bench_function(&format!("{label}/ground_reaction f64"), |b| {
        b.iter(|| m.ground_reaction(black_box(&q), black_box(&dq), black_box(&dq)))
    });
}

fn all(c: &mut Criterion) {
    bench(c, "compiled", &models::Biped2::default());
    let i = model_dsl::Interpreted::from_source("biped2.model", model_dsl::BIPED2_SOURCE).unwrap();
    bench(c, "interpreted", &i);
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(1)).warm_up_time(std::time::Duration::from_millis(300));
    targets = all
}
criterion_main!(benches);
