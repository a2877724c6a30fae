//! `cargo bench -p solver --features tools --bench hs`: iterations and wall time per
//! Hock–Schittkowski problem (the test set), as a Markdown table, with
//! ripopt 0.8.2 on the same problems and the same exact derivatives as the
//! baseline (same run, same timing rule).

// `common` and `hs_set` share files with the test binary.
#![allow(clippy::duplicate_mod)]

use std::time::{Duration, Instant};

use solver::{Nlp, Options, solve};

// The family files of `hs_set` name `crate::common` (as in the test binary).
#[path = "../tests/integration/common/mod.rs"]
#[macro_use]
mod common;
#[allow(dead_code)]
#[path = "../tests/integration/common/hs_set.rs"]
mod hs_set;
mod ripopt_nlp;

/// Best wall time of at least 5 runs of `run` (more, up to 2000, while
/// under 200 ms in all), with the last result.
fn best_of<T>(mut run: impl FnMut() -> T) -> (T, Duration) {
    let mut best = Duration::MAX;
    let mut reps = 0;
    let start = Instant::now();
    let mut last = None;
    while reps < 5 || (start.elapsed() < Duration::from_millis(200) && reps < 2000) {
        let t = Instant::now();
        let s = run();
        best = best.min(t.elapsed());
        last = Some(s);
        reps += 1;
    }
    (last.expect("at least one run"), best)
}

fn time_solve(nlp: &dyn Nlp, opt: &Options) -> (solver::Solution, Duration) {
    best_of(|| solve(nlp, opt, None))
}

fn main() {
    // With the literature optimum, also where the tests hold a problem to
    // the documented other local minimiser it reaches.
    let all = hs_set::all();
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
    // At most 1e-6 above f*, and at most 1e-4 below it (further below is a
    // near-infeasible point, hs013: `tests/integration/common/set.rs::at_least_as_good`).
    let below = |f: f64, f_star: f64| {
        let scale = f_star.abs().max(1.0);
        f - f_star <= 1e-6 * scale && f_star - f <= 1e-4 * scale
    };
    let reached =
        |s: &solver::Solution, f_star: f64| s.status.is_success() && below(s.objective, f_star);
    let ropt = ripopt_nlp::options();
    println!(
        "| problem | n | m | status | f* reached | iter | time (µs) | objective | f - f* | sparse: reached, iter | L-BFGS iter | L-BFGS time (µs) | ripopt status | ripopt f* reached | ripopt iter | ripopt time (µs) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let (mut tot_it, mut tot_t, mut solved) = (0, Duration::ZERO, 0);
    let (mut sp_it, mut sp_t, mut sp_solved) = (0, Duration::ZERO, 0);
    let (mut rp_it, mut rp_t, mut rp_solved) = (0, Duration::ZERO, 0);
    // Over the problems both reach: (flatwalk iterations, time; ripopt's).
    let (mut both, mut both_it, mut both_t) = (0, (0, 0), (Duration::ZERO, Duration::ZERO));
    let (mut misses, mut rp_misses) = (Vec::new(), Vec::new());
    for (name, nlp, f_star) in &all {
        let (s, t) = time_solve(nlp.as_ref(), &exact);
        let (ss, ts) = time_solve(nlp.as_ref(), &sparse);
        let (sl, tl) = time_solve(nlp.as_ref(), &lbfgs);
        let (r, tr) = best_of(|| ripopt_nlp::solve(nlp.as_ref(), &ropt));
        let ok = reached(&s, *f_star);
        let sok = reached(&ss, *f_star);
        let rok = ripopt_nlp::is_success(r.status) && below(r.objective, *f_star);
        solved += ok as usize;
        sp_solved += sok as usize;
        rp_solved += rok as usize;
        if !ok {
            misses.push(*name);
        }
        if !rok {
            rp_misses.push(*name);
        }
        rp_it += r.iterations;
        rp_t += tr;
        if ok && rok {
            both += 1;
            both_it.0 += s.stats.iterations;
            both_it.1 += r.iterations;
            both_t.0 += t;
            both_t.1 += tr;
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
            "| {name} | {} | {} | {:?} | {} | {} | {:.0} | {:.8} | {:.1e} | {}, {} | {lb} | {:.0} | {:?} | {} | {} | {:.0} |",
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
            r.status,
            yes(rok),
            r.iterations,
            tr.as_secs_f64() * 1e6,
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
    println!(
        "ripopt 0.8.2: {rp_solved}/{} at the literature optimum, {rp_it} iterations, {:.2} ms in total; not reached: {}. Time ratio flatwalk dense / ripopt: {:.3}.",
        all.len(),
        rp_t.as_secs_f64() * 1e3,
        rp_misses.join(", "),
        tot_t.as_secs_f64() / rp_t.as_secs_f64()
    );
    println!(
        "on the {both} problems both reach: flatwalk {} iterations, {:.2} ms; ripopt {} iterations, {:.2} ms (time ratio {:.3}).",
        both_it.0,
        both_t.0.as_secs_f64() * 1e3,
        both_it.1,
        both_t.1.as_secs_f64() * 1e3,
        both_t.0.as_secs_f64() / both_t.1.as_secs_f64()
    );
}
