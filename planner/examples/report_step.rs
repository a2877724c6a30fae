//! Evidence on the report's own step (issue 7 item 5): how far from
//! feasible the swing rows (41) are, as the step grows, at ε = 0.07.
//! `cargo run --release -p planner --features examples --example report_step [-- Q1 ...]`.
//!
//! For each q1⁻ and several starts (guessed periods, both bases) it runs the
//! staged flat plan up to stage 3 with the planner's adaptive swing homotopy
//! (`stages.swing_homotopy`): stage 3's rows (34)–(41 as meant) with the swing rows
//! relaxed by `r` (φ̇ ≤ r before the reversal, φ̇ ≥ −r after it), `r`
//! brought from the stage-2 gait's own violation towards 0, halving a step
//! that fails. The smallest `r` at which the solver converged is printed
//! (0 also when the stage-3 gait passes verification at `r = 0`):
//! 0 when the step has a gait with every stage-3 row (then the final stage
//! can follow), otherwise the least swing violation this local search
//! reached. The final stage's rows include stage 3's, so a step whose
//! least `r` stays well above the verification tolerance on every start
//! has no final-stage gait that these searches can find.

use model_dsl::runtime::Model;
use planner::{BasisKind, PlanSettings, Stage};
use std::f64::consts::PI;

fn main() {
    let q1s: Vec<f64> = {
        let given: Vec<f64> = std::env::args()
            .skip(1)
            .filter_map(|a| a.parse().ok())
            .collect();
        if given.is_empty() {
            vec![-0.1, -0.15, -0.2, -0.25, -0.3, -PI / 9.0]
        } else {
            given
        }
    };
    let mut model = models::Biped2::default();
    model.set_parameter("eps", 0.07).expect("eps");
    println!(
        "{:>8} {:>6} {:<8} {:>5} {:>12} {:>8} {:>7}  stage-3 status",
        "q1-", "L", "basis", "T0", "least r", "solves", "iter"
    );
    let stages = &Stage::ALL[..=Stage::Third.index()];
    for &q1 in &q1s {
        let mut best = f64::INFINITY;
        for basis in [BasisKind::Fourier, BasisKind::Bspline] {
            for period in [1.5, 2.0, 2.5] {
                let mut s = PlanSettings::default();
                s.constraints.q1_minus_fixed = Some(q1);
                s.stages.swing_homotopy = 8;
                s.basis.kind = basis;
                s.guess.period = period;
                s.guess.t_mid = period / 2.0;
                let (least, solves, iters, status) = match planner::plan(&model, &s, stages) {
                    Ok(r) => {
                        let third = r.last().expect("stage 3");
                        let mut least = f64::INFINITY;
                        if third.status.is_success() || third.verification.passed {
                            least = 0.0;
                        }
                        for (relax, status, _) in &third.homotopy {
                            if status.starts_with("Solved") {
                                least = least.min(*relax);
                            }
                        }
                        let iters: usize = r.iter().map(|x| x.iterations).sum();
                        let status = format!(
                            "{:?}{}",
                            third.status,
                            if third.verification.passed {
                                " (verified)"
                            } else {
                                ""
                            }
                        );
                        (least, third.homotopy.len() + 1, iters, status)
                    }
                    Err(e) => (f64::INFINITY, 0, 0, format!("error: {e}")),
                };
                best = best.min(least);
                println!(
                    "{q1:>8.4} {:>6.3} {:<8} {period:>5.1} {least:>12.3e} {solves:>8} {iters:>7}  {status}",
                    2.0 * q1.sin().abs(),
                    format!("{basis:?}").to_lowercase(),
                );
            }
        }
        println!("{q1:>8.4}: least swing relaxation over all starts {best:.3e} rad/s");
    }
}
