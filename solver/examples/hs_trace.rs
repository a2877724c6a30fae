//! Print the iteration log of named Hock–Schittkowski test problems:
//! `cargo run --release -p solver --example hs_trace -- [--sparse] [--max-iter N] hs109 hs054`,
//! or one line per problem (status, iterations and objective with the dense,
//! sparse and L-BFGS paths; deterministic, for before/after comparisons):
//! `cargo run --release -p solver --example hs_trace -- --all`
//! (`RUST_LOG`-style tracing is the `log` crate's, if a logger is installed).
#![allow(clippy::duplicate_mod)]

use solver::{Options, solve};

#[allow(dead_code)]
#[path = "../tests/hs_bounds.rs"]
mod hs_bounds;
#[allow(dead_code)]
#[path = "../tests/hs_equality.rs"]
mod hs_equality;
#[allow(dead_code)]
#[path = "../tests/hs_hard.rs"]
mod hs_hard;
#[allow(dead_code)]
#[path = "../tests/hs_inequality.rs"]
mod hs_inequality;
#[allow(dead_code)]
#[path = "../tests/hs_more_a.rs"]
mod hs_more_a;
#[allow(dead_code)]
#[path = "../tests/hs_more_b.rs"]
mod hs_more_b;

/// One line per problem: dense, sparse and L-BFGS status, iterations
/// (restoration iterations) and objective.
fn summary(all: &[(&str, Box<dyn solver::Nlp>, f64)], opt: &Options) {
    let sparse = Options {
        linear_solver: solver::LinearSolverChoice::Sparse,
        ..opt.clone()
    };
    let lbfgs = Options {
        hessian: solver::HessianApprox::LimitedMemory { memory: 6 },
        ..opt.clone()
    };
    let mut totals = [0usize; 3];
    for (name, nlp, _) in all {
        let mut line = format!("{name}");
        for (k, o) in [opt, &sparse, &lbfgs].into_iter().enumerate() {
            let s = solve(nlp.as_ref(), o, None);
            totals[k] += s.stats.iterations;
            line += &format!(
                " | {:?} {} ({}) {:.10e}",
                s.status, s.stats.iterations, s.stats.restoration_iterations, s.objective
            );
        }
        println!("{line}");
    }
    println!(
        "total iterations: dense {}, sparse {}, L-BFGS {}",
        totals[0], totals[1], totals[2]
    );
}

fn main() {
    let mut all = hs_bounds::all();
    all.extend(hs_equality::all());
    all.extend(hs_inequality::all());
    all.extend(hs_hard::all());
    all.extend(hs_more_a::all());
    all.extend(hs_more_b::all());
    let mut names: Vec<String> = std::env::args().skip(1).collect();
    let mut opt = Options::default();
    if let Some(k) = names.iter().position(|a| a == "--sparse") {
        names.remove(k);
        opt.linear_solver = solver::LinearSolverChoice::Sparse;
    }
    if let Some(k) = names.iter().position(|a| a == "--max-iter") {
        names.remove(k);
        match names.get(k).map(|v| v.parse::<usize>()) {
            Some(Ok(v)) => opt.max_iter = v,
            _ => {
                eprintln!("--max-iter needs a count");
                std::process::exit(2);
            }
        }
        names.remove(k);
    }
    if names.iter().any(|a| a == "--all") {
        all.sort_by(|a, b| a.0.cmp(b.0));
        summary(&all, &opt);
        return;
    }
    if names.is_empty() {
        eprintln!("usage: hs_trace [--sparse] [--max-iter N] NAME... (e.g. hs109)");
        std::process::exit(2);
    }
    for name in names {
        let Some((_, nlp, f_star)) = all.iter().find(|p| p.0 == name) else {
            eprintln!("no problem named {name}");
            std::process::exit(2);
        };
        let s = solve(nlp.as_ref(), &opt, None);
        for line in &s.log {
            println!("{line}");
        }
        println!(
            "{name}: {:?} f = {:.10} (literature {f_star}) iterations {} (restoration {})",
            s.status, s.objective, s.stats.iterations, s.stats.restoration_iterations
        );
        let (gl, gu) = nlp.con_bounds();
        let viol = (0..gl.len())
            .map(|i| (gl[i] - s.g[i]).max(s.g[i] - gu[i]).max(0.0))
            .fold(0.0, f64::max);
        println!(
            "x = {:?}\nlambda = {:?}\nmax violation of g_L <= g <= g_U: {viol:.2e}",
            s.x, s.lambda
        );
    }
}
