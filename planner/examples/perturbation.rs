//! The perturbation suite (issue 7): `cargo run --release -p planner
//! --example perturbation [flat]`. Plans biped2 (compiled) at ε from 0.03 to
//! 0.20 and q1⁻ from −0.05 to −0.30 under the report's rows (34)–(40) by
//! collocation on several grids, schemes and tolerances, and (with the
//! argument `flat`) the flat transcription's five stages on a subset;
//! prints status, verified, iterations and wall time per configuration,
//! then the share verified and the slowest.

use model_dsl::runtime::Model;
use planner::collocation::{
    self, CollocationConstraints, CollocationSettings, CollocationSolver, Scheme,
};
use planner::{PlanSettings, Stage};
use std::time::Instant;

struct Outcome {
    label: String,
    status: String,
    verified: bool,
    iterations: usize,
    seconds: f64,
    objective: f64,
}

fn collocation_case(eps: f64, q1: f64, n: usize, scheme: Scheme, tol: f64) -> Outcome {
    let mut m = models::Biped2::default();
    m.set_parameter("eps", eps).expect("eps");
    let d = CollocationSettings::default();
    let s = CollocationSettings {
        intervals: n,
        scheme,
        solver: CollocationSolver {
            tol,
            acceptable_tol: tol.max(1e-4),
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
            Outcome {
                label,
                status: format!("{:?}", last.status),
                verified: last.feasible(),
                iterations: p.stages.iter().map(|r| r.iterations).sum(),
                seconds: t0.elapsed().as_secs_f64(),
                objective: last.objective,
            }
        }
        Err(e) => Outcome {
            label,
            status: format!("error: {e}"),
            verified: false,
            iterations: 0,
            seconds: t0.elapsed().as_secs_f64(),
            objective: f64::NAN,
        },
    }
}

fn flat_case(eps: f64, q1: f64) -> Outcome {
    let mut m = models::Biped2::default();
    m.set_parameter("eps", eps).expect("eps");
    let mut s = PlanSettings::default();
    s.constraints.q1_minus_fixed = Some(q1);
    let t0 = Instant::now();
    let label = format!("flat   F14 grid=40 tol=1e-5 eps={eps:<5} q1-={q1:<6}");
    match planner::plan(&m, &s, &Stage::ALL) {
        Ok(r) => {
            let last = r.last().expect("stage");
            Outcome {
                label,
                status: format!("{:?}", last.status),
                verified: last.feasible(),
                iterations: r.iter().map(|x| x.iterations).sum(),
                seconds: t0.elapsed().as_secs_f64(),
                objective: last.objective,
            }
        }
        Err(e) => Outcome {
            label,
            status: format!("error: {e}"),
            verified: false,
            iterations: 0,
            seconds: t0.elapsed().as_secs_f64(),
            objective: f64::NAN,
        },
    }
}

fn main() {
    let with_flat = std::env::args().any(|a| a == "flat");
    let hs = Scheme::HermiteSimpson;
    let mut cases: Vec<Box<dyn Fn() -> Outcome>> = Vec::new();
    for eps in [0.03, 0.07, 0.12, 0.20] {
        for q1 in [-0.05, -0.10, -0.20, -0.30] {
            cases.push(Box::new(move || collocation_case(eps, q1, 20, hs, 1e-6)));
        }
    }
    for (eps, q1) in [(0.07, -0.10), (0.07, -0.30), (0.20, -0.20)] {
        cases.push(Box::new(move || collocation_case(eps, q1, 10, hs, 1e-6)));
        cases.push(Box::new(move || collocation_case(eps, q1, 40, hs, 1e-6)));
        cases.push(Box::new(move || {
            collocation_case(eps, q1, 40, Scheme::Trapezoid, 1e-6)
        }));
    }
    for (eps, q1) in [(0.05, -0.15), (0.15, -0.25)] {
        cases.push(Box::new(move || collocation_case(eps, q1, 20, hs, 1e-8)));
        cases.push(Box::new(move || collocation_case(eps, q1, 20, hs, 1e-4)));
    }
    if with_flat {
        for eps in [0.03, 0.07, 0.12, 0.20] {
            for q1 in [-0.10, -0.20] {
                cases.push(Box::new(move || flat_case(eps, q1)));
            }
        }
    }
    println!(
        "{:<52} {:<26} {:>8} {:>6} {:>8} {:>12}",
        "configuration", "status", "verified", "iter", "time[s]", "objective"
    );
    let mut out = Vec::new();
    for c in &cases {
        let o = c();
        println!(
            "{:<52} {:<26} {:>8} {:>6} {:>8.3} {:>12.5e}",
            o.label, o.status, o.verified, o.iterations, o.seconds, o.objective
        );
        out.push(o);
    }
    let ok = out.iter().filter(|o| o.verified).count();
    let slow = out.iter().map(|o| o.seconds).fold(0.0, f64::max);
    let over = out.iter().filter(|o| o.seconds > 10.0).count();
    println!(
        "{} configurations: {ok} verified ({:.0} %), slowest {slow:.2}s, {over} over 10 s",
        out.len(),
        100.0 * ok as f64 / out.len() as f64
    );
}
