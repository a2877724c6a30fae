//! Collocation on a compiled model:
//! `cargo run --release -p planner --features examples --example collocation -- MODEL [N] [KEY=VALUE]...`
//! with MODEL `compass`, `biped2` or a `.model` path, and settings such as
//! `constraints.step_length=0.3`, `scheme=trapezoid` (dotted paths under
//! `[collocation]`). Prints each stage and its row checks.

use model_dsl::runtime::Model;
use planner::collocation::{self, CollocationSettings};

fn run<M: Model>(m: &M, s: &CollocationSettings) {
    let t0 = std::time::Instant::now();
    let plan = collocation::plan(m, s).expect("plan");
    for r in &plan.stages {
        let v = &r.verification;
        let mm = &v.metrics;
        println!(
            "{:<26} {:<26} it {:>4} {:>7.3}s obj {:>12.6e} T {:.4} L {:.4} verified {} | sim dev {:.2e} period {:.2e} periodic {:.2e}",
            r.name,
            format!("{:?}", r.status),
            r.iterations,
            r.solve_time.as_secs_f64(),
            r.objective,
            mm.period,
            mm.step_length,
            v.passed,
            v.sim.max_deviation,
            v.sim.period_error,
            v.sim.periodicity_error
        );
        println!(
            "    eval {:.3}s linalg {:.3}s",
            r.eval_time.as_secs_f64(),
            r.linalg_time.as_secs_f64()
        );
        if let Ok(dir) = std::env::var("DUMP") {
            let mut t = String::from("t,q,dq,u,x_c,z_c,N\n");
            for d in &r.dense {
                t.push_str(
                    &format!(
                        "{},{:?},{:?},{:?},{},{},{}\n",
                        d.t, d.q, d.dq, d.u, d.contact[0], d.contact[1], d.reaction[1]
                    )
                    .replace(['[', ']'], "")
                    .replace(", ", ";"),
                );
            }
            std::fs::write(format!("{dir}/c{}.csv", r.stage), t).unwrap();
        }
        for f in &v.failures {
            println!("    FAIL {f}");
        }
        for c in &v.rows {
            println!(
                "    {:<18} {:?} worst {:>10.3e} active {}",
                c.name, c.check, c.worst, c.active
            );
        }
    }
    println!("total {:.3}s", t0.elapsed().as_secs_f64());
}

/// `over`'s leaves written into `base` (tables merged key by key).
fn merge(base: &mut toml::Value, over: toml::Value) {
    match (base, over) {
        (toml::Value::Table(b), toml::Value::Table(o)) => {
            for (k, v) in o {
                match b.get_mut(&k) {
                    Some(x) if x.is_table() && v.is_table() => merge(x, v),
                    _ => {
                        b.insert(k, v);
                    }
                }
            }
        }
        (b, o) => *b = o,
    }
}

/// `[biped2|compass|FILE.model] [N] [KEY=VALUE]...`, keys as dotted paths
/// under `[collocation]` (`constraints.step_length=0.4`, `solver.tol=1e-8`).
fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut s = CollocationSettings::default();
    if let Some(n) = args.get(1).and_then(|a| a.parse().ok()) {
        s.intervals = n;
    }
    let mut text = String::new();
    for kv in args.iter().skip(2) {
        let (k, v) = kv.split_once('=').expect("KEY=VALUE");
        text.push_str(&format!("{k} = {v}\n"));
    }
    if !text.is_empty() {
        let over: toml::Value = toml::from_str(&text).expect("settings");
        let mut base = toml::Value::try_from(&s).expect("ser");
        merge(&mut base, over);
        s = base.try_into().expect("settings");
    }
    match args.first().map(String::as_str) {
        Some("biped2") | None => run(&models::Biped2::default(), &s),
        Some("compass") => run(&models::Compass::default(), &s),
        Some(path) => run(&model_dsl::Interpreted::from_file(path).expect("model"), &s),
    }
}
