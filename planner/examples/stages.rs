//! Run the staged plan on the reference model and print a summary.
//! `cargo run --release -p planner --features examples --example stages [CONFIG.toml]`

use planner::{PlanSettings, ReferenceBiped2, Stage};

fn main() {
    let settings = match std::env::args().nth(1) {
        Some(p) => PlanSettings::from_toml(&std::fs::read_to_string(p).expect("read config"))
            .expect("config"),
        None => PlanSettings::default(),
    };
    let model = ReferenceBiped2::default();
    planner::plan::plan_with(&model, &settings, &Stage::ALL, |r| {
        let m = &r.verification.metrics;
        println!(
            "{:<18} {:?} it={} ({} resto) {:.3}s obj={:.5} T={:.4} L={:.4} minh={:.2e} minN={:.3} maxdq1={:.2e} minswing={:.2e} maxydd={:.4} sim dev={:.1e} per={:.1e} verified={}",
            r.stage.label(), r.status, r.iterations, r.restoration_iterations, r.solve_time.as_secs_f64(), r.objective, m.period, m.step_length, m.min_h, m.min_normal, m.max_dq1, m.min_swing_rate, m.max_ydd, m.sim_max_deviation, m.sim_periodicity_error, r.verification.passed
        );
        for h in &r.homotopy {
            println!("    homotopy {h:?}");
        }
        for f in &r.verification.failures {
            println!("    fail: {f}");
        }
        println!("    x = {:?}", r.x.iter().map(|v| (v * 1e4).round() / 1e4).collect::<Vec<_>>());
    })
    .expect("plan");
}
