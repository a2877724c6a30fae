//! Benchmark of the whole default plan (release binary), on the model the
//! CLI plans by default (the compiled biped2):
//! `cargo run --release -p planner --features examples --example bench [CONFIG.toml]`.
//!
//! Runs the plan twice in the same process, with the structured first
//! derivatives (`derivatives = "structured"`, the default) and with
//! num-dual's sweep of the whole NLP per variable (`"autodiff"`, the
//! baseline), and prints per stage: iterations, restoration iterations,
//! solve time, time per iteration and the evaluation / linear-algebra split.
//! Then the structured plan once more with the other Hessian (exact when the
//! config says L-BFGS, and the reverse), per stage against the first
//! structured run (ratios, same run).
//! Then the derivative evaluations (gradient, Jacobian, Hessian of the
//! Lagrangian) of the final stage's NLP at its solution, each path timed in
//! the same run (ratios against the baseline).

use planner::structured::StructuredGait;
use planner::{Derivatives, GaitProblem, PlanSettings, StageResult};
use solver::{AutoDiff, Nlp};
use std::time::Instant;

fn main() {
    let base = match std::env::args().nth(1) {
        Some(p) => PlanSettings::from_toml(&std::fs::read_to_string(p).expect("read config"))
            .expect("config"),
        None => PlanSettings::default(),
    };
    let model = models::Biped2::default();
    let mut totals = Vec::new();
    let mut last = None;
    for d in [Derivatives::Autodiff, Derivatives::Structured] {
        let mut settings = base.clone();
        settings.solver.derivatives = d;
        let t0 = Instant::now();
        let res = planner::plan(&model, &settings, &planner::Stage::ALL).expect("plan");
        let wall = t0.elapsed().as_secs_f64();
        println!("\nderivatives = {d:?}");
        totals.push((d, wall, table(&res)));
        last = res
            .last()
            .filter(|r| r.x.iter().all(|v| v.is_finite()))
            .map(|r| (r.stage, r.x.clone(), r.objective));
    }
    println!("\nsame run, structured vs autodiff (baseline):");
    let (a, s) = (&totals[0], &totals[1]);
    println!(
        "  whole plan wall {:.3}s vs {:.3}s ({:.2}x); solves {:.3}s vs {:.3}s ({:.2}x); ms/iter {:.3} vs {:.3}",
        s.1,
        a.1,
        a.1 / s.1,
        s.2.0,
        a.2.0,
        a.2.0 / s.2.0,
        1e3 * s.2.0 / s.2.1.max(1) as f64,
        1e3 * a.2.0 / a.2.1.max(1) as f64,
    );
    let other = match base.solver.hessian {
        solver::HessianApprox::Exact => solver::HessianApprox::LBFGS,
        _ => solver::HessianApprox::Exact,
    };
    let mut settings = base.clone();
    settings.solver.derivatives = Derivatives::Structured;
    settings.solver.hessian = other;
    let t0 = Instant::now();
    let res = planner::plan(&model, &settings, &planner::Stage::ALL).expect("plan");
    let wall = t0.elapsed().as_secs_f64();
    println!("\nderivatives = Structured, hessian = {other:?}");
    let o = table(&res);
    println!(
        "\nsame run, hessian {other:?} vs {:?} (both structured): whole plan wall {wall:.3}s vs {:.3}s ({:.2}x); solves {:.3}s vs {:.3}s ({:.2}x); iterations {} vs {} ({:.2}x)",
        base.solver.hessian,
        s.1,
        s.1 / wall,
        o.0,
        s.2.0,
        s.2.0 / o.0,
        o.1,
        s.2.1,
        s.2.1 as f64 / o.1.max(1) as f64,
    );
    if let Some((stage, x, _)) = last {
        eval_bench(&model, &base, stage, &x);
    }
}

/// Print the per-stage table; returns (solve seconds, iterations).
fn table(res: &[StageResult]) -> (f64, usize) {
    println!(
        "{:<18} {:>6} {:>6} {:>9} {:>9} {:>8} {:>9} {:>12}  verified",
        "stage", "iter", "resto", "solve[s]", "ms/iter", "eval[%]", "linalg[%]", "objective"
    );
    let (mut it, mut solve, mut ev, mut la) = (0, 0.0, 0.0, 0.0);
    for r in res {
        let s = r.solve_time.as_secs_f64();
        let (e, l) = (r.eval_time.as_secs_f64(), r.linalg_time.as_secs_f64());
        println!(
            "{:<18} {:>6} {:>6} {:>9.3} {:>9.3} {:>8.1} {:>9.1} {:>12.6e}  {}",
            r.stage.label(),
            r.iterations,
            r.restoration_iterations,
            s,
            1e3 * s / r.iterations.max(1) as f64,
            100.0 * e / s.max(1e-12),
            100.0 * l / s.max(1e-12),
            r.objective,
            r.verification.passed
        );
        it += r.iterations;
        solve += s;
        ev += e;
        la += l;
    }
    println!(
        "solves {solve:.3}s, {it} iterations, {:.3} ms/iter; eval {:.1}%, linalg {:.1}% of the solve time",
        1e3 * solve / it.max(1) as f64,
        100.0 * ev / solve.max(1e-12),
        100.0 * la / solve.max(1e-12)
    );
    (solve, it)
}

/// Mean time of `f` over enough calls to last about 0.2 s.
fn time_it(mut f: impl FnMut()) -> f64 {
    let t0 = Instant::now();
    let mut calls = 0;
    while t0.elapsed().as_secs_f64() < 0.2 {
        f();
        calls += 1;
    }
    t0.elapsed().as_secs_f64() / calls as f64
}

/// Gradient, Jacobian and Hessian of the Lagrangian: structured vs
/// num-dual sweeps (all threads and one thread).
fn eval_bench(model: &models::Biped2, settings: &PlanSettings, stage: planner::Stage, x: &[f64]) {
    let make =
        || GaitProblem::new(model, settings, stage, x.to_vec(), x.to_vec()).expect("problem");
    let st = StructuredGait::new(make());
    let (ad, ad1) = (AutoDiff::new(make()), AutoDiff::new(make()).with_threads(1));
    let threads = std::thread::available_parallelism().map_or(1, |k| k.get());
    let (n, m) = (ad.n_vars(), ad.n_cons());
    let lambda = vec![1.0; m];
    let mut jac = vec![0.0; ad.jacobian_structure().len()];
    let mut hess = vec![0.0; ad.hessian_structure().len()];
    let mut hess_st = vec![0.0; st.hessian_structure().len()];
    let mut grad = vec![0.0; n];
    let mut g = vec![0.0; m];
    let f64_eval = time_it(|| ad.eval_g(x, &mut g).expect("g"));
    let rows = [
        (
            "gradient f",
            time_it(|| st.eval_grad_f(x, &mut grad).expect("grad")),
            time_it(|| ad.eval_grad_f(x, &mut grad).expect("grad")),
            time_it(|| ad1.eval_grad_f(x, &mut grad).expect("grad")),
        ),
        (
            "Jacobian",
            time_it(|| st.eval_jac_g(x, &mut jac).expect("jac")),
            time_it(|| ad.eval_jac_g(x, &mut jac).expect("jac")),
            time_it(|| ad1.eval_jac_g(x, &mut jac).expect("jac")),
        ),
        (
            "Hessian of L",
            time_it(|| {
                st.eval_hess_lag(x, 1.0, &lambda, &mut hess_st)
                    .expect("hess")
            }),
            time_it(|| ad.eval_hess_lag(x, 1.0, &lambda, &mut hess).expect("hess")),
            time_it(|| ad1.eval_hess_lag(x, 1.0, &lambda, &mut hess).expect("hess")),
        ),
    ];
    println!("\nfinal-stage NLP, n = {n}, m = {m}: derivative evaluation at its solution");
    println!("constraint values (f64): {:.3} ms", 1e3 * f64_eval);
    println!(
        "{:<12} {:>15} {:>14} {:>14} {:>9}",
        "",
        "structured[ms]",
        format!("autodiff {threads}thr"),
        "autodiff 1thr",
        "ratio(1thr)"
    );
    for (what, s, a, a1) in rows {
        println!(
            "{what:<12} {:>15.3} {:>14.3} {:>14.3} {:>8.2}x",
            1e3 * s,
            1e3 * a,
            1e3 * a1,
            a1 / s
        );
    }
}
