//! Second-order check at the points the solver reaches on named
//! Hock–Schittkowski problems (default: the set's misses): active set,
//! weakly active constraints and the eigenvalues of the reduced Hessian of
//! the Lagrangian, i.e. local minimiser or saddle.
//! `cargo run --release -p solver --features tools --example second_order -- [--all] [hs044 ...]`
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
#[path = "../tests/integration/common/second_order.rs"]
mod second_order;

/// The problems that ended away from the literature optimum (2026-12-21).
const MISSES: [&str; 8] = [
    "hs002", "hs016", "hs020", "hs044", "hs055", "hs057", "hs097", "hs108",
];

fn main() {
    let mut names: Vec<String> = std::env::args().skip(1).collect();
    let every = names.iter().any(|a| a == "--all");
    names.retain(|a| a != "--all");
    if names.is_empty() && !every {
        names = MISSES.iter().map(|s| s.to_string()).collect();
    }
    for (name, nlp, f_star) in hs_set::all() {
        if !every && !names.iter().any(|n| n == name) {
            continue;
        }
        let sol = solve(nlp.as_ref(), &Options::default(), None);
        let report = second_order::analyse(nlp.as_ref(), &sol, 1e-6);
        println!(
            "{name}: {:?} f = {:.10} (f* = {f_star:.10}), x = {:?}\n    {}",
            sol.status,
            sol.objective,
            sol.x,
            report.describe()
        );
    }
}
