//! Debug probe: stage 0 then stage 1 with the solver's log printed.
use planner::plan::{guess_vector, run_stage, solver_options};
use planner::{PlanSettings, ReferenceBiped2, Stage};
use solver::Options;
fn main() {
    let settings = PlanSettings {
        grid: 40,
        ..PlanSettings::default()
    };
    let model = ReferenceBiped2 { eps: settings.eps };
    let g = guess_vector(&settings);
    let r0 = run_stage(
        &model,
        &settings,
        Stage::Feasibility,
        &g,
        &g,
        &solver_options(&settings, Stage::Feasibility),
        None,
        0.0,
    )
    .unwrap();
    println!(
        "stage0 {:?} it {} {:?}",
        r0.status, r0.iterations, r0.verification.failures
    );
    let o = Options {
        print: true,
        max_iter: 150,
        ..solver_options(&settings, Stage::First)
    };
    let r1 = run_stage(&model, &settings, Stage::First, &r0.x, &g, &o, None, 0.0).unwrap();
    println!(
        "stage1 {:?} it {} {:?} {:.2}s",
        r1.status,
        r1.iterations,
        r1.verification.failures,
        r1.solve_time.as_secs_f64()
    );
}
