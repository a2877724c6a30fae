//! The perturbation suite (issue 7): `cargo run --release -p planner
//! --example perturbation [collocation|flat]`. Plans biped2 (compiled) at ε from
//! 0.03 to 0.20 and q1⁻ from −0.05 to −0.30: by collocation under the
//! report's rows (34)–(40) on several grids, schemes and tolerances, each
//! twice (sparse and dense KKT back-ends: another order of floating-point
//! operations, whose outcomes must agree), and (unless the argument
//! `collocation` is given; `flat`: these only) by the flat transcription's five stages, all of
//! (34)–(41), at q1⁻ from −0.05 to −0.20. Prints status, verified,
//! iterations, wall time and why a case failed, per configuration; then the
//! share verified per transcription, the slowest and the flips.

use model_dsl::runtime::Model;
use planner::collocation::{
    self, CollocationConstraints, CollocationSettings, CollocationSolver, Scheme,
};
use planner::{Derivatives, PlanSettings, Stage};
use solver::{LinearSolverChoice, Status};
use std::time::Instant;

struct Outcome {
    label: String,
    status: String,
    verified: bool,
    iterations: usize,
    seconds: f64,
    objective: f64,
    /// Why the final stage did not verify (empty when it did).
    failures: Vec<String>,
    /// A solve of the final stage ended `LocallyInfeasible`: the solver's
    /// restoration phase stopped at a stationary point of the constraint
    /// violation that is not feasible (local evidence that no gait exists).
    infeasible: bool,
}

fn collocation_case(
    eps: f64,
    q1: f64,
    n: usize,
    scheme: Scheme,
    tol: f64,
    kkt: LinearSolverChoice,
) -> Outcome {
    let mut m = models::Biped2::default();
    m.set_parameter("eps", eps).expect("eps");
    let d = CollocationSettings::default();
    let s = CollocationSettings {
        intervals: n,
        scheme,
        solver: CollocationSolver {
            tol,
            acceptable_tol: tol.max(1e-4),
            kkt,
            ..d.solver
        },
        constraints: CollocationConstraints {
            step_length: Some(2.0 * q1.sin().abs()),
            period_min: Some(0.5),
            period_max: Some(3.0),
            stance_rate: true,
            ydd_margin: Some(0.02),
            ..d.constraints
        },
        ..d
    };
    let t0 = Instant::now();
    let label = format!(
        "colloc {:<3} N={n:<3} tol={tol:.0e} eps={eps:<5} q1-={q1:<6}",
        if scheme == Scheme::HermiteSimpson {
            "HS"
        } else {
            "TR"
        }
    );
    match collocation::plan(&m, &s) {
        Ok(p) => {
            let last = p.stages.last().expect("stage");
            let refined: usize = p.stages.iter().map(|r| r.refinements).sum();
            let label = if refined > 0 {
                format!("{label} ->N={}", last.layout.intervals)
            } else {
                label
            };
            Outcome {
                label,
                status: format!("{:?}", last.status),
                verified: last.feasible(),
                iterations: p.stages.iter().map(|r| r.iterations).sum(),
                seconds: t0.elapsed().as_secs_f64(),
                objective: last.objective,
                failures: last.verification.failures.clone(),
                infeasible: last.status == Status::LocallyInfeasible,
            }
        }
        Err(e) => Outcome {
            label,
            status: format!("error: {e}"),
            verified: false,
            iterations: 0,
            seconds: t0.elapsed().as_secs_f64(),
            objective: f64::NAN,
            failures: vec![],
            infeasible: false,
        },
    }
}

fn flat_case(eps: f64, q1: f64, derivatives: Derivatives) -> Outcome {
    let mut m = models::Biped2::default();
    m.set_parameter("eps", eps).expect("eps");
    let mut s = PlanSettings::default();
    s.constraints.q1_minus_fixed = Some(q1);
    s.solver.derivatives = derivatives;
    let t0 = Instant::now();
    let label = format!("flat   F14 grid=40 tol=1e-5 eps={eps:<5} q1-={q1:<6}");
    match planner::plan(&m, &s, &Stage::ALL) {
        Ok(r) => {
            let last = r.last().expect("stage");
            let label = if last.grid != s.stages.grid {
                format!("{label} ->grid={}", last.grid)
            } else {
                label
            };
            Outcome {
                label,
                status: format!("{:?}", last.status),
                verified: last.feasible(),
                iterations: r.iter().map(|x| x.iterations).sum(),
                seconds: t0.elapsed().as_secs_f64(),
                objective: last.objective,
                failures: last.verification.failures.clone(),
                // The stage's own solve or its exact-Hessian polish (logged).
                infeasible: last.status == Status::LocallyInfeasible
                    || last
                        .homotopy
                        .iter()
                        .any(|(_, what, _)| what.ends_with("LocallyInfeasible")),
            }
        }
        Err(e) => Outcome {
            label,
            status: format!("error: {e}"),
            verified: false,
            iterations: 0,
            seconds: t0.elapsed().as_secs_f64(),
            objective: f64::NAN,
            failures: vec![],
            infeasible: false,
        },
    }
}

/// One configuration and its transcription (`true`: collocation). Each is
/// run twice, the second time with another order of floating-point
/// operations and the same mathematics (`alt = true`): collocation on the
/// dense instead of the sparse KKT back-end, the flat transcription with
/// num-dual derivatives of the whole NLP instead of the structured chain.
struct Case {
    collocation: bool,
    run: Box<dyn Fn(bool) -> Outcome>,
}

fn main() {
    let with_flat = !std::env::args().any(|a| a == "collocation");
    let with_collocation = !std::env::args().any(|a| a == "flat");
    let hs = Scheme::HermiteSimpson;
    let tr = Scheme::Trapezoid;
    let mut cases = Vec::new();
    let mut colloc = |eps: f64, q1: f64, n: usize, scheme: Scheme, tol: f64| {
        if !with_collocation {
            return;
        }
        cases.push(Case {
            collocation: true,
            run: Box::new(move |alt| {
                let kkt = if alt {
                    LinearSolverChoice::Dense
                } else {
                    LinearSolverChoice::Sparse
                };
                collocation_case(eps, q1, n, scheme, tol, kkt)
            }),
        })
    };
    for eps in [0.03, 0.07, 0.12, 0.20] {
        for q1 in [-0.05, -0.10, -0.20, -0.30] {
            colloc(eps, q1, 20, hs, 1e-6);
        }
    }
    for (eps, q1) in [(0.07, -0.10), (0.07, -0.30), (0.20, -0.20)] {
        colloc(eps, q1, 10, hs, 1e-6);
        colloc(eps, q1, 40, hs, 1e-6);
        colloc(eps, q1, 40, tr, 1e-6);
    }
    for (eps, q1) in [(0.05, -0.15), (0.15, -0.25)] {
        colloc(eps, q1, 20, hs, 1e-8);
        colloc(eps, q1, 20, hs, 1e-4);
    }
    if with_flat {
        for eps in [0.03, 0.07, 0.12, 0.20] {
            for q1 in [-0.05, -0.10, -0.15, -0.20] {
                cases.push(Case {
                    collocation: false,
                    run: Box::new(move |alt| {
                        let d = if alt {
                            Derivatives::Autodiff
                        } else {
                            Derivatives::Structured
                        };
                        flat_case(eps, q1, d)
                    }),
                });
            }
        }
    }
    println!(
        "{:<60} {:<24} {:>8} {:>6} {:>8} {:>12}  reordered (dense KKT / autodiff)",
        "configuration", "status", "verified", "iter", "time[s]", "objective"
    );
    let mut out: Vec<(bool, Outcome)> = Vec::new();
    let mut flips = 0;
    for c in &cases {
        let (o, d) = ((c.run)(false), (c.run)(true));
        let again = if d.verified != o.verified {
            flips += 1;
            format!("FLIPS: verified {}", d.verified)
        } else {
            format!("same ({:+.1e} in objective)", d.objective - o.objective)
        };
        println!(
            "{:<60} {:<24} {:>8} {:>6} {:>8.3} {:>12.5e}  {again}",
            o.label, o.status, o.verified, o.iterations, o.seconds, o.objective
        );
        if o.infeasible {
            println!("    a final-stage solve ended LocallyInfeasible (local evidence of no gait)");
        }
        for f in &o.failures {
            println!("    {f}");
        }
        out.push((c.collocation, o));
    }
    let slow = out.iter().map(|(_, o)| o.seconds).fold(0.0, f64::max);
    let over = out.iter().filter(|(_, o)| o.seconds > 10.0).count();
    let tally = |colloc: bool| {
        let n = out.iter().filter(|(c, _)| *c == colloc).count();
        let ok = out
            .iter()
            .filter(|(c, o)| *c == colloc && o.verified)
            .count();
        (ok, n)
    };
    let ((ca, cn), (fa, fn_)) = (tally(true), tally(false));
    let certified = out
        .iter()
        .filter(|(_, o)| o.infeasible && !o.verified)
        .count();
    let rest = out.len() - certified;
    println!(
        "{} configurations: {} converged and verified ({:.0} %): collocation {ca}/{cn}, flat {fa}/{fn_}",
        out.len(),
        ca + fa,
        100.0 * (ca + fa) as f64 / out.len().max(1) as f64
    );
    println!(
        "{certified} end LocallyInfeasible (local evidence, not proof, that no gait exists); \
         of the other {rest}: {} verified ({:.1} %)",
        ca + fa,
        100.0 * (ca + fa) as f64 / rest.max(1) as f64
    );
    println!(
        "slowest {slow:.2}s, {over} over 10 s; {flips} of {} outcomes flip when reordered (collocation: dense KKT; flat: autodiff)",
        out.len()
    );
}
