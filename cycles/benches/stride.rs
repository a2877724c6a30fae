//! `cargo bench -p cycles --bench stride`: the exact stride-map Jacobian (one
//! `Dual64` pass per state component) against central finite differences (two value
//! passes per component), and one value pass, measured in the same run; ratios
//! against the value pass.

use cycles::{
    ControllerKind, Controllers, Gains, HybridOptions, JointGains, PlannedGait, stride,
    stride_jacobian,
};
use model_dsl::runtime::Model;
use std::time::Instant;

fn time(reps: usize, mut f: impl FnMut()) -> f64 {
    f();
    let t = Instant::now();
    for _ in 0..reps {
        f();
    }
    t.elapsed().as_secs_f64() / reps as f64
}

fn case<M: Model>(name: &str, m: &M, c: &Controllers, x: &[f64]) {
    let o = HybridOptions::default();
    let reps = 10;
    let value = time(reps, || {
        stride(m, c, x, &o).unwrap();
    });
    let exact = time(reps, || {
        stride_jacobian(m, c, x, &o).unwrap();
    });
    let fd = time(reps, || {
        for j in 0..x.len() {
            for s in [-1.0, 1.0] {
                let mut p = x.to_vec();
                p[j] += s * 1e-6;
                stride(m, c, &p, &o).unwrap();
            }
        }
    });
    println!(
        "{name:<28} value {:>8.2} ms   exact J {:>8.2} ms ({:>4.1}x value)   central FD J {:>8.2} ms ({:>4.1}x value)",
        value * 1e3,
        exact * 1e3,
        exact / value,
        fd * 1e3,
        fd / value
    );
}

fn main() {
    let mut w = models::SimplestWalker::default();
    w.set_parameter("gamma", 0.009).unwrap();
    case(
        "simplest walker (passive)",
        &w,
        &Controllers::none(),
        &[0.2003, 2.741, -0.1998, 0.0158],
    );
    let g = PlannedGait::from_json(include_str!(
        "../tests/integration/fixtures/biped2_stage4.json"
    ))
    .unwrap();
    let b = models::Biped2::default();
    let x = g.post_impact(&b).unwrap();
    for kind in [ControllerKind::OpenLoop, ControllerKind::FlatTracking] {
        let c = Controllers::planned(
            &b,
            kind,
            &g.data(),
            Gains::default(),
            JointGains::from_pole(4.0),
        )
        .unwrap();
        case(&format!("biped2 {kind:?}"), &b, &c, &x);
    }
}
