//! `cargo bench -p solver --bench chain`: the banded optimal-control chain
//! (`tests/integration/common/chain.rs`) for growing N, sparse vs dense KKT back-end, as
//! a Markdown table: iterations, time per iteration, linear-algebra time per
//! factorisation, derivative sweeps. Dense only while it stays sane.

use std::time::Duration;

use solver::{AutoDiff, LinearSolverChoice, Nlp, Options, Problem, solve};

#[path = "../tests/integration/common/chain.rs"]
mod chain;

fn per(d: Duration, k: usize) -> f64 {
    d.as_secs_f64() * 1e3 / k.max(1) as f64
}

fn main() {
    let dense_max = std::env::var("CHAIN_DENSE_MAX")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(700);
    println!(
        "| N | n | m | back-end | status | iter | total (ms) | per iter (ms) | linalg per factorisation (ms) | eval per iter (ms) | Jacobian sweeps | Hessian sweeps |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    for intervals in [16, 50, 100, 200, 400, 700] {
        let p = chain::Chain {
            intervals,
            sparse: true,
            terms: true,
        };
        let nlp = AutoDiff::new(p);
        for choice in [LinearSolverChoice::Sparse, LinearSolverChoice::Dense] {
            let n = p.n_vars();
            if choice == LinearSolverChoice::Dense && n > dense_max {
                continue;
            }
            let opt = Options {
                linear_solver: choice,
                log: false,
                ..Options::default()
            };
            // Best of a few runs (the machine is shared).
            let mut best: Option<solver::Solution> = None;
            for _ in 0..3 {
                let s = solve(&nlp, &opt, None);
                if best
                    .as_ref()
                    .is_none_or(|b| s.stats.total_time < b.stats.total_time)
                {
                    best = Some(s);
                }
            }
            let s = best.expect("ran");
            let st = &s.stats;
            println!(
                "| {intervals} | {n} | {} | {:?} | {:?} | {} | {:.1} | {:.2} | {:.3} | {:.2} | {} | {} |",
                nlp.n_cons(),
                choice,
                s.status,
                st.iterations,
                st.total_time.as_secs_f64() * 1e3,
                per(st.total_time, st.iterations),
                per(st.linalg_time, st.n_factorizations),
                per(st.eval_time, st.iterations),
                nlp.jacobian_sweeps(),
                nlp.hessian_sweeps(),
            );
        }
    }
}
