//! Benchmark of the whole plan (release binary):
//! `cargo run --release -p planner --example bench [CONFIG.toml]`.
//! Prints wall time per stage, time per solver iteration and the split
//! between function/derivative evaluation and linear algebra.

use planner::{PlanSettings, ReferenceBiped2, Stage};

fn main() {
    let settings = match std::env::args().nth(1) {
        Some(p) => PlanSettings::from_toml(&std::fs::read_to_string(p).expect("read config"))
            .expect("config"),
        None => PlanSettings::default(),
    };
    let model = ReferenceBiped2 { eps: settings.eps };
    let t0 = std::time::Instant::now();
    let res = planner::plan(&model, &settings, &Stage::ALL).expect("plan");
    let total = t0.elapsed().as_secs_f64();
    println!(
        "{:<18} {:>6} {:>9} {:>10} {:>9} {:>9}",
        "stage", "iter", "solve[s]", "ms/iter", "eval[%]", "linalg[%]"
    );
    let (mut it, mut solve, mut ev, mut la) = (0, 0.0, 0.0, 0.0);
    for r in &res {
        let s = r.solve_time.as_secs_f64();
        let (e, l) = (r.eval_time.as_secs_f64(), r.linalg_time.as_secs_f64());
        println!(
            "{:<18} {:>6} {:>9.3} {:>10.3} {:>9.1} {:>9.1}",
            r.stage.label(),
            r.iterations,
            s,
            1e3 * s / r.iterations.max(1) as f64,
            100.0 * e / s.max(1e-12),
            100.0 * l / s.max(1e-12)
        );
        it += r.iterations;
        solve += s;
        ev += e;
        la += l;
    }
    println!(
        "whole plan {total:.3}s (solves {solve:.3}s, {it} iterations, {:.3} ms/iter; eval {:.1}%, linalg {:.1}% of the solve time; the rest is the solver's own bookkeeping)",
        1e3 * solve / it.max(1) as f64,
        100.0 * ev / solve.max(1e-12),
        100.0 * la / solve.max(1e-12)
    );
}
