//! The report's step by the second transcription (issue 7, item 5):
//! `cargo run --release -p planner --features examples --example report_step_collocation -- [N...]`.
//! biped2 at ε = 0.07 by collocation with every row of the flat final
//! stage's kind — (34) `T ≤ 3`, (35) the fixed step `2|sin q1⁻|`, (36),
//! (37) with the mid-step pinning, (38), (40) with margin 0.02, (41) as
//! meant (`swing_reversal`), impact validity. A continuation in the step:
//! q1⁻ from −0.10 (cold, guessed T = 1.5) towards −π/9, each step started
//! from the last verified gait; a failed step is halved (down to 0.0025
//! rad), a verified one lengthened 1.5×. Then cold starts at −π/9 (guessed
//! T = 1.5, 2, 2.5). Prints, per solve, the final stage's status, verified,
//! objective and the first failure.

use planner::collocation::{self, CollocationConstraints, CollocationSettings};
use std::f64::consts::PI;

fn settings(n: usize, q1: f64, period: Option<f64>) -> CollocationSettings {
    let d = CollocationSettings::default();
    CollocationSettings {
        intervals: n,
        // Twice the default ceiling: near the edge the swing rows hold at
        // the points and fail between them by 1e-5 on N = 160.
        max_intervals: 320,
        constraints: CollocationConstraints {
            step_length: Some(2.0 * q1.sin().abs()),
            period_max: Some(3.0),
            stance_rate: true,
            ydd_margin: Some(0.02),
            swing_reversal: true,
            ..d.constraints
        },
        guess: collocation::CollocationGuess { period },
        ..d
    }
}

fn show(label: &str, plan: &collocation::CollocationPlan, secs: f64) -> bool {
    let c = plan.stages.last().expect("a stage");
    let m = &c.verification.metrics;
    println!(
        "{label:<28} N={:<4} {:<24} verified {:<5} obj {:>12.6e} T {:.4} t_r {:.4} it {:>5} {:>6.2}s {}",
        plan.layout.intervals,
        format!("{:?}", c.status),
        c.verification.passed,
        c.objective,
        m.period,
        m.t_reversal,
        plan.stages.iter().map(|s| s.iterations).sum::<usize>(),
        secs,
        c.verification.failures.first().cloned().unwrap_or_default()
    );
    c.feasible()
}

fn main() {
    let grids: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let grids = if grids.is_empty() {
        vec![20, 40]
    } else {
        grids
    };
    let model = models::Biped2::default();
    let target = PI / 9.0;
    for &n in &grids {
        let mut last: Option<(Vec<f64>, usize)> = None;
        let (mut q, mut dq) = (0.10, 0.025);
        let mut largest = None;
        loop {
            let s = settings(n, -q, Some(1.5));
            let t = std::time::Instant::now();
            let plan = match &last {
                Some((x, intervals)) => {
                    let s = CollocationSettings {
                        intervals: *intervals,
                        ..s
                    };
                    collocation::plan_from(&model, &s, x.clone(), (0.2, 3.0))
                }
                None => collocation::plan(&model, &s),
            };
            let from = if last.is_some() {
                "from the last"
            } else {
                "cold"
            };
            let ok = match plan {
                Ok(plan) => {
                    let label = format!("q1- = {:<8.4} {from}", -q);
                    if show(&label, &plan, t.elapsed().as_secs_f64()) {
                        let c = plan.stages.last().expect("a stage");
                        last = Some((c.x.clone(), plan.layout.intervals));
                        largest = Some(q);
                        true
                    } else {
                        false
                    }
                }
                Err(e) => {
                    println!("q1- = {:<8.4} error: {e}", -q);
                    false
                }
            };
            let Some(base) = largest else { break };
            if ok {
                if q >= target {
                    break;
                }
                dq *= 1.5;
            } else {
                dq *= 0.5;
                if dq < 0.0025 {
                    break;
                }
            }
            q = (base + dq).min(target);
        }
        for p in [1.5, 2.0, 2.5] {
            let t = std::time::Instant::now();
            match collocation::plan(&model, &settings(n, -target, Some(p))) {
                Ok(plan) => {
                    show(
                        &format!("q1- = -pi/9 cold, T0 = {p}"),
                        &plan,
                        t.elapsed().as_secs_f64(),
                    );
                }
                Err(e) => println!("q1- = -pi/9 cold, T0 = {p}: error: {e}"),
            }
        }
        println!(
            "N = {n}: largest verified step of the continuation: q1- = {}",
            largest.map_or("none".into(), |q| format!(
                "{:.4} (L = {:.4})",
                -q,
                2.0 * q.sin()
            ))
        );
    }
}
