//! Debug probe: stages 0–2 with L-BFGS, then stage 3 (homotopy) with the exact Hessian.
use planner::settings::Hessian;
use planner::{PlanSettings, ReferenceBiped2, Stage};
fn main() {
    let settings = PlanSettings::default();
    let model = ReferenceBiped2 { eps: settings.eps };
    let mut res = planner::plan(
        &model,
        &settings,
        &[Stage::Feasibility, Stage::First, Stage::Second],
    )
    .unwrap();
    let x2 = res.pop().unwrap().x;
    println!("x2 = {x2:?}");
    let exact = PlanSettings {
        hessian: Hessian::Exact,
        max_iter: 200,
        guess: settings.guess.clone(),
        ..settings.clone()
    };
    let mut warm = None;
    let mut x = x2.clone();
    let g = planner::plan::guess_vector(&settings);
    for relax in [0.2, 0.1, 0.05, 0.0] {
        let o = planner::plan::solver_options(&exact, Stage::Third);
        let r = planner::plan::run_stage(
            &model,
            &exact,
            Stage::Third,
            &x,
            &g,
            &o,
            warm.as_ref(),
            relax,
        )
        .unwrap();
        let m = &r.verification.metrics;
        println!(
            "relax {relax}: {:?} it={} {:.1}s obj={:.5} minswing={:.3e} maxback={:.3e} {:?}",
            r.status,
            r.iterations,
            r.solve_time.as_secs_f64(),
            r.objective,
            m.min_swing_rate,
            m.max_back_rate,
            r.verification.failures
        );
        if r.status.is_success() {
            x = r.x.clone();
            warm = Some(r.warm.clone());
        }
    }
}
