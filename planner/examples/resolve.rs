//! Solver reproducer: solve stage 1 from stage 0, then solve the *same*
//! stage-1 problem again, cold (no warm start), from its own solution.
//! A robust interior point should stop after a few iterations at the same
//! objective. `cargo run --release -p planner --features examples --example resolve`

use planner::plan::{guess_vector, run_stage, solver_options};
use planner::{PlanSettings, ReferenceBiped2, Stage};

fn main() {
    let s = PlanSettings::default();
    let m = ReferenceBiped2::default();
    let g = guess_vector(&s);
    let r0 = run_stage(
        &m,
        &s,
        Stage::Feasibility,
        &g,
        &g,
        &solver_options(&s, Stage::Feasibility),
        None,
        0.0,
    )
    .unwrap();
    let o = solver_options(&s, Stage::First);
    let r1 = run_stage(&m, &s, Stage::First, &r0.x, &g, &o, None, 0.0).unwrap();
    println!(
        "stage 1 from stage 0: {:?}, {} iterations, objective {:.6e}",
        r1.status, r1.iterations, r1.objective
    );
    let again = run_stage(&m, &s, Stage::First, &r1.x, &g, &o, None, 0.0).unwrap();
    println!(
        "same problem, cold from its solution: {:?}, {} iterations ({} restoration), objective {:.6e}",
        again.status, again.iterations, again.restoration_iterations, again.objective
    );
    println!("x* = {:?}", r1.x);
}
