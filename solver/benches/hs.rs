//! `cargo bench -p solver --bench hs`: iterations and wall time per
//! Hock–Schittkowski problem (the test set), as a Markdown table.

// Each family file carries its own copy of the tiny `common` builders.
#![allow(clippy::duplicate_mod)]

use std::time::{Duration, Instant};

use solver::{Nlp, Options, solve};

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

fn time_solve(nlp: &dyn Nlp, opt: &Options) -> (solver::Solution, Duration) {
    let mut best = Duration::MAX;
    let mut reps = 0;
    let start = Instant::now();
    let mut last = None;
    while reps < 5 || (start.elapsed() < Duration::from_millis(200) && reps < 2000) {
        let t = Instant::now();
        let s = solve(nlp, opt, None);
        best = best.min(t.elapsed());
        last = Some(s);
        reps += 1;
    }
    (last.expect("at least one run"), best)
}

fn main() {
    let mut all = hs_bounds::all();
    all.extend(hs_equality::all());
    all.extend(hs_inequality::all());
    all.extend(hs_hard::all());
    all.extend(hs_more_a::all());
    all.extend(hs_more_b::all());
    all.sort_by(|a, b| a.0.cmp(b.0));
    let exact = Options {
        log: false,
        ..Options::default()
    };
    let lbfgs = Options {
        hessian: solver::HessianApprox::LimitedMemory { memory: 6 },
        ..exact.clone()
    };
    let sparse = Options {
        linear_solver: solver::LinearSolverChoice::Sparse,
        ..exact.clone()
    };
    // Reached: a success status and f no more than 1e-6 max(1, |f*|) above
    // the literature value (hs059 and hs116 end slightly below it).
    let reached = |s: &solver::Solution, f_star: f64| {
        s.status.is_success() && s.objective - f_star <= 1e-6 * f_star.abs().max(1.0)
    };
    println!(
        "| problem | n | m | status | f* reached | iter | time (µs) | objective | f - f* | sparse: reached, iter | L-BFGS iter | L-BFGS time (µs) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    let (mut tot_it, mut tot_t, mut solved) = (0, Duration::ZERO, 0);
    let (mut sp_it, mut sp_t, mut sp_solved) = (0, Duration::ZERO, 0);
    let mut misses = Vec::new();
    for (name, nlp, f_star) in &all {
        let (s, t) = time_solve(nlp.as_ref(), &exact);
        let (ss, ts) = time_solve(nlp.as_ref(), &sparse);
        let (sl, tl) = time_solve(nlp.as_ref(), &lbfgs);
        let ok = reached(&s, *f_star);
        let sok = reached(&ss, *f_star);
        solved += ok as usize;
        sp_solved += sok as usize;
        if !ok {
            misses.push(*name);
        }
        tot_it += s.stats.iterations;
        tot_t += t;
        sp_it += ss.stats.iterations;
        sp_t += ts;
        let lb = if sl.status.is_success() {
            format!("{}", sl.stats.iterations)
        } else {
            format!("{:?}", sl.status)
        };
        let yes = |b: bool| if b { "yes" } else { "**no**" };
        println!(
            "| {name} | {} | {} | {:?} | {} | {} | {:.0} | {:.8} | {:.1e} | {}, {} | {lb} | {:.0} |",
            nlp.n_vars(),
            nlp.n_cons(),
            s.status,
            yes(ok),
            s.stats.iterations,
            t.as_secs_f64() * 1e6,
            s.objective,
            s.objective - f_star,
            yes(sok),
            ss.stats.iterations,
            tl.as_secs_f64() * 1e6,
        );
    }
    println!();
    println!(
        "dense: {solved}/{} at the literature optimum, {tot_it} iterations, {:.2} ms in total (exact Hessian, best of repeated runs); not reached: {}.",
        all.len(),
        tot_t.as_secs_f64() * 1e3,
        misses.join(", ")
    );
    println!(
        "sparse: {sp_solved}/{} at the literature optimum, {sp_it} iterations, {:.2} ms in total (time ratio sparse/dense {:.2}).",
        all.len(),
        sp_t.as_secs_f64() * 1e3,
        sp_t.as_secs_f64() / tot_t.as_secs_f64()
    );
}
