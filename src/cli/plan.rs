//! `flatwalk plan [--config FILE.toml] [--out DIR]` (issue 4): plan the seed
//! report's cyclic gait on the derived `models::Biped2`, print the stage
//! table, and write CSV, JSON, figures and an animation.

use model_dsl::runtime::Model;
use planner::{PlanSettings, Stage};
use std::path::PathBuf;

/// Run the subcommand.
pub fn run(args: &[String]) -> Result<(), String> {
    let mut config: Option<PathBuf> = None;
    let mut out = PathBuf::from("plan-out");
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--config" => config = Some(it.next().ok_or("--config needs a file")?.into()),
            "--out" => out = it.next().ok_or("--out needs a directory")?.into(),
            "-h" | "--help" => {
                println!(
                    "usage: flatwalk plan [--config FILE.toml] [--out DIR]   (default DIR: plan-out)"
                );
                return Ok(());
            }
            other => return Err(format!("plan: unknown argument `{other}`")),
        }
    }
    let settings = match &config {
        Some(p) => {
            let text =
                std::fs::read_to_string(p).map_err(|e| format!("reading {}: {e}", p.display()))?;
            PlanSettings::from_toml(&text).map_err(|e| format!("{}: {e}", p.display()))?
        }
        None => PlanSettings::default(),
    };
    let mut model = models::Biped2::default();
    model
        .set_parameter("eps", settings.eps)
        .map_err(|e| e.to_string())?;
    std::fs::create_dir_all(&out).map_err(|e| format!("creating {}: {e}", out.display()))?;
    println!(
        "flatwalk plan: model {} (eps = {}), {}, grid {} (verification {}x), objective {:?}",
        model.name(),
        settings.eps,
        match settings.basis {
            planner::BasisKind::Fourier => format!("{} Fourier terms", settings.fourier_terms),
            planner::BasisKind::Bspline => format!(
                "B-spline basis ({} quintic segments, node data as 12 equality rows)",
                settings.spline_segments
            ),
        },
        settings.grid,
        settings.verify_factor,
        settings.objective
    );
    println!("{}", describe_defaults(&settings));
    let t0 = std::time::Instant::now();
    let results = planner::plan::plan_with(&model, &settings, &Stage::ALL, |r| {
        eprintln!(
            "  stage {} done: {:?} in {:.2}s",
            r.stage.index(),
            r.status,
            r.solve_time.as_secs_f64()
        );
    })
    .map_err(|e| e.to_string())?;
    let total = t0.elapsed().as_secs_f64();
    print!("{}", planner::output::table(&results));
    println!("total plan time {total:.2}s");
    for r in &results {
        planner::output::write_stage(&out, r, &settings).map_err(|e| e.to_string())?;
        for f in &r.verification.failures {
            println!("  stage {}: {f}", r.stage.index());
        }
    }
    let best = results
        .iter()
        .rev()
        .find(|r| r.verification.passed)
        .or(results.last());
    if let Some(r) = best {
        let gif =
            planner::output::write_animation(&out, &model, r, 4).map_err(|e| e.to_string())?;
        let m = &r.verification.metrics;
        println!(
            "gait shown: stage {} — T = {:.4}, L = {:.4}, back-swing left {:.4} rad, t_r = {:.4}, required friction {:.3}, impact friction {:.3}, sim deviation {:.1e}, periodicity error {:.1e}",
            r.stage.index(),
            m.period,
            m.step_length,
            m.back_swing,
            m.t_reversal,
            m.required_friction,
            m.impact_friction,
            m.sim_max_deviation,
            m.sim_periodicity_error
        );
        println!(
            "wrote {}/stage*.{{csv,json,svg,png}} and {}/{gif}",
            out.display(),
            out.display()
        );
    }
    Ok(())
}

fn describe_defaults(s: &PlanSettings) -> String {
    let step = match (s.q1_minus_fixed, s.speed) {
        (Some(q), _) => format!(
            "step length fixed by q1- = {q} (L = {:.4})",
            2.0 * q.sin().abs()
        ),
        (None, Some(v)) => format!("average speed fixed at {v}"),
        (None, None) => {
            "step length and speed free (the energy objective then prefers short steps)".into()
        }
    };
    format!(
        "  {step}; T <= {}; |ydd| <= {}; swing: back until t_r, then forward (t_r {}); scuffing: q_m pinned to (0, pi) in the final stage, 2 dq1 + dq2 >= {} at t_m, h >= 0 elsewhere (dense tolerance {:.0e})",
        s.period_max,
        1.0 - s.ydd_margin,
        if s.swing_reversal_free {
            "a variable"
        } else {
            "fixed from the previous stage"
        },
        s.pass_margin,
        s.verify_tol
    )
}
