//! Evaluation speed of derived models: `model!`-compiled (`models::Compass`,
//! `models::KneedBiped`, `models::Biped2`) against the interpreter
//! (`model_dsl::Interpreted`) on the same model file, for every quantity the
//! collocation planner evaluates, in the scalars it evaluates them in:
//!
//! * `mass_matrix`, `bias`, `input_map`, `swing_foot` (contact point),
//!   `ground_reaction` and `impact` in `f64`, `Dual64` (Jacobian sweeps) and
//!   `HyperDual64` (Hessian sweeps);
//! * the contact velocity `ṗ = (∂p/∂q) q̇` as the planner computes it
//!   (`swing_foot` over `Dual<D>`, `D` each of the three; its `eps` parts over
//!   the Jacobian/Hessian sweeps are the contact Jacobian's products);
//! * biped2's `flat_inverse` (the flat transcription).
//!
//! Each group `MODEL/QUANTITY SCALAR` has two functions, `compiled` and
//! `interpreted`; the ratio interpreted/compiled is the figure in
//! `docs/collocation-profile.md` (with the latest run's table). Run: `cargo bench -p models --bench eval`
//! (filter with a group name, e.g. `-- kneed_biped/bias`).

use criterion::{Criterion, criterion_group, criterion_main};
use model_dsl::runtime::{Model, Scalar};
use num_dual::{Dual, Dual64, HyperDual64};
use std::hint::black_box;

fn interp(file: &str) -> model_dsl::Interpreted {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    model_dsl::Interpreted::from_file(path).expect("model file derives")
}

/// A scalar with a nonzero derivative part seeded from an index (so no
/// derivative is trivially zero).
trait Seed: Scalar {
    fn seed(v: f64, k: usize) -> Self;
    const NAME: &'static str;
}
impl Seed for f64 {
    fn seed(v: f64, _: usize) -> Self {
        v
    }
    const NAME: &'static str = "f64";
}
impl Seed for Dual64 {
    fn seed(v: f64, k: usize) -> Self {
        Dual64::new(v, 0.3 + 0.1 * k as f64)
    }
    const NAME: &'static str = "Dual64";
}
impl Seed for HyperDual64 {
    fn seed(v: f64, k: usize) -> Self {
        HyperDual64::new(v, 0.3 + 0.1 * k as f64, 0.7 - 0.1 * k as f64, 0.0)
    }
    const NAME: &'static str = "HyperDual64";
}

/// Compare the two implementations on one quantity (`f` evaluates it).
fn pair<C: Model, I: Model, R>(
    c: &mut Criterion,
    group: &str,
    compiled: &C,
    interpreted: &I,
    fc: impl Fn(&C) -> R,
    fi: impl Fn(&I) -> R,
) {
    let mut g = c.benchmark_group(group);
    g.bench_function("compiled", |b| b.iter(|| fc(black_box(compiled))));
    g.bench_function("interpreted", |b| b.iter(|| fi(black_box(interpreted))));
    g.finish();
}

/// Every planner quantity of one model in scalar `D`.
fn quantities<D: Seed, C: Model, I: Model>(
    c: &mut Criterion,
    name: &str,
    compiled: &C,
    interpreted: &I,
    q0: &[f64],
    dq0: &[f64],
) {
    let q: Vec<D> = q0.iter().enumerate().map(|(k, &v)| D::seed(v, k)).collect();
    let dq: Vec<D> = dq0
        .iter()
        .enumerate()
        .map(|(k, &v)| D::seed(v, k + 3))
        .collect();
    let ddq: Vec<D> = dq.iter().map(|&v| v * 0.5 - 0.1).collect();
    let t = D::NAME;
    let (q, dq, ddq) = (&q, &dq, &ddq);
    macro_rules! both {
        ($what:literal, |$m:ident| $e:expr) => {
            pair(
                c,
                &format!("{name}/{} {t}", $what),
                compiled,
                interpreted,
                |$m: &C| $e,
                |$m: &I| $e,
            )
        };
    }
    both!("mass_matrix", |m| m.mass_matrix(black_box(q)));
    both!("bias", |m| m.bias(black_box(q), black_box(dq)));
    both!("swing_foot", |m| m.swing_foot(black_box(q)));
    both!("ground_reaction", |m| m.ground_reaction(
        black_box(q),
        black_box(dq),
        black_box(ddq)
    ));
    both!("impact", |m| m.impact(black_box(q), black_box(dq)).unwrap());
    // The planner's contact velocity (`dynamics::contact_motion`).
    let qd: Vec<Dual<D>> = q.iter().zip(dq).map(|(&a, &b)| Dual::new(a, b)).collect();
    let qd = &qd;
    both!("contact_velocity", |m| m.swing_foot(black_box(qd)));
}

/// The quantities of one model in all three scalars, after checking that the
/// two implementations agree (so the bench times equal work).
fn model<C: Model, I: Model>(c: &mut Criterion, name: &str, compiled: &C, interpreted: &I) {
    let n = compiled.dof();
    let q: Vec<f64> = (0..n)
        .map(|k| 0.3 - 0.2 * k as f64 + 3.0 * (k % 2) as f64)
        .collect();
    let dq: Vec<f64> = (0..n).map(|k| 0.5 - 0.35 * k as f64).collect();
    let close = |a: &[f64], b: &[f64]| {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(x, y)| (x - y).abs() <= 1e-12 * (1.0 + x.abs().max(y.abs())))
    };
    assert!(close(
        &compiled.mass_matrix(&q),
        &interpreted.mass_matrix(&q)
    ));
    assert!(close(&compiled.bias(&q, &dq), &interpreted.bias(&q, &dq)));
    assert_eq!(compiled.input_map(), interpreted.input_map());
    pair(
        c,
        &format!("{name}/input_map"),
        compiled,
        interpreted,
        |m: &C| m.input_map(),
        |m: &I| m.input_map(),
    );
    quantities::<f64, C, I>(c, name, compiled, interpreted, &q, &dq);
    quantities::<Dual64, C, I>(c, name, compiled, interpreted, &q, &dq);
    quantities::<HyperDual64, C, I>(c, name, compiled, interpreted, &q, &dq);
}

fn flat<C: Model, I: Model>(c: &mut Criterion, compiled: &C, interpreted: &I) {
    let y = [0.3, -0.2, 0.4, 0.1, -0.3];
    pair(
        c,
        "biped2/flat_inverse f64",
        compiled,
        interpreted,
        |m: &C| m.flat_inverse(black_box(&y)).unwrap(),
        |m: &I| m.flat_inverse(black_box(&y)).unwrap(),
    );
    let yd = [0, 1, 2, 3, 4].map(|k| Dual64::seed(y[k], k));
    pair(
        c,
        "biped2/flat_inverse Dual64",
        compiled,
        interpreted,
        |m: &C| m.flat_inverse(black_box(&yd)).unwrap(),
        |m: &I| m.flat_inverse(black_box(&yd)).unwrap(),
    );
}

fn all(c: &mut Criterion) {
    model(
        c,
        "compass",
        &models::Compass::default(),
        &interp("compass.model"),
    );
    model(
        c,
        "kneed_biped",
        &models::KneedBiped::default(),
        &interp("kneed_biped.model"),
    );
    flat(c, &models::Biped2::default(), &interp("biped2.model"));
}

criterion_group! {
    name = benches;
    // No plots: drawing them took most of the bench's 14 minutes.
    config = Criterion::default()
        .without_plots()
        .sample_size(20)
        .measurement_time(std::time::Duration::from_millis(800))
        .warm_up_time(std::time::Duration::from_millis(200));
    targets = all
}
criterion_main!(benches);
