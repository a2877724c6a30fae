//! Print the iteration log of named Hock–Schittkowski test problems:
//! `cargo run --release -p solver --features tools --example hs_trace -- [--sparse] [--max-iter N] [--ripopt] hs109 hs054`
//! (`--ripopt`: ripopt 0.8.2's log and result instead, same derivatives),
//! or one line per problem (status, iterations and objective with the dense,
//! sparse and L-BFGS paths; deterministic, for before/after comparisons):
//! `cargo run --release -p solver --features tools --example hs_trace -- --all`
//! (`RUST_LOG`-style tracing is the `log` crate's, if a logger is installed).
#![allow(clippy::duplicate_mod)]

use solver::{Options, solve};

// The family files of `hs_set` name `crate::common` (as in the test binary).
#[path = "../tests/integration/common/mod.rs"]
#[macro_use]
mod common;
#[allow(dead_code)]
#[path = "../tests/integration/common/hs_set.rs"]
mod hs_set;
#[allow(dead_code)]
#[path = "../benches/ripopt_nlp.rs"]
mod ripopt_nlp;

/// One line per problem: dense, sparse and L-BFGS status, iterations
/// (restoration iterations) and objective.
fn summary(all: &[hs_set::Entry], opt: &Options) {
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
        let mut line = name.to_string();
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
    let all = hs_set::all();
    let mut names: Vec<String> = std::env::args().skip(1).collect();
    let mut opt = Options::default();
    if let Some(k) = names.iter().position(|a| a == "--sparse") {
        names.remove(k);
        opt.linear_solver = solver::LinearSolverChoice::Sparse;
    }
    let ripopt = names.iter().any(|a| a == "--ripopt");
    names.retain(|a| a != "--ripopt");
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
        summary(&all, &opt);
        return;
    }
    if names.is_empty() {
        eprintln!("usage: hs_trace [--sparse] [--max-iter N] [--ripopt] NAME... (e.g. hs109)");
        std::process::exit(2);
    }
    for name in names {
        let Some((_, nlp, f_star)) = all.iter().find(|p| p.0 == name) else {
            eprintln!("no problem named {name}");
            std::process::exit(2);
        };
        if ripopt {
            // ripopt prints its own iteration log at print level 5.
            let o = ripopt::SolverOptions {
                print_level: 5,
                ..ripopt_nlp::options()
            };
            let r = ripopt_nlp::solve(nlp.as_ref(), &o);
            println!(
                "{name} (ripopt): {:?} f = {:.10} (literature {f_star}) iterations {}\nx = {:?}",
                r.status, r.objective, r.iterations, r.x
            );
            continue;
        }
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
