//! Files a plan writes, all atomically through `viz`: per stage
//! `stageK.csv` (dense samples), `stageK.json` (settings, status, variables,
//! metrics, figures), figures in the manner of the report's figs 4–15
//! (`stageK_q`, `_dq`, `_y`, `_hN`, `_u`; SVG + PNG), and a GIF of the biped
//! walking several steps.

use crate::plan::StageResult;
use crate::samples::Sample;
use crate::settings::PlanSettings;
use model_dsl::runtime::Model;
use serde_json::json;
use std::path::{Path, PathBuf};
use viz::{AnimationOptions, Figure, Plot, Series, StickFrame};

/// Something could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// File system.
    #[error("writing {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// Figure or animation.
    #[error("figure: {0}")]
    Viz(#[from] viz::VizError),
}

fn write(path: PathBuf, bytes: &[u8]) -> Result<(), OutputError> {
    viz::atomic_write(&path, bytes).map_err(|source| OutputError::Io { path, source })
}

/// Names of the decision variables, in order.
pub fn variable_names(n_terms: usize) -> Vec<String> {
    let mut v = variable_names_head();
    let nc = n_terms / 2;
    v.extend((0..nc).map(|k| format!("a{k}")));
    v.extend((1..=n_terms - nc).map(|k| format!("b{k}")));
    v
}

/// Names of the decision variables with `n` B-spline coefficients `c0 …`.
pub fn spline_variable_names(n: usize) -> Vec<String> {
    let mut v = variable_names_head();
    v.extend((0..n).map(|k| format!("c{k}")));
    v
}

fn variable_names_head() -> Vec<String> {
    [
        "T",
        "t_m",
        "q1_minus",
        "dq1_minus",
        "dq2_minus",
        "q1_mid",
        "q2_mid",
        "dq1_mid",
        "dq2_mid",
        "s_reversal",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}

fn series(name: &str, s: &[Sample], f: impl Fn(&Sample) -> f64) -> Series {
    Series::new(
        name,
        s.iter().map(|p| p.t).collect(),
        s.iter().map(f).collect(),
    )
}

fn pair(title: &str, a: Plot, b: Plot) -> Figure {
    Figure::new(title, vec![a, b], 2)
}

/// The report-style figures of one stage: `(stem, figure)`.
pub fn figures(r: &StageResult, settings: &PlanSettings) -> Vec<(String, Figure)> {
    let k = r.stage.index();
    let s = &r.samples;
    let m = &r.verification.metrics;
    let lim = 1.0 - settings.ydd_margin;
    let t_lab = "t";
    let tm = (m.t_mid, "t_m".to_string());
    vec![
        (
            format!("stage{k}_q"),
            pair(
                &format!("stage {k}: joint angles"),
                Plot::new("q1", t_lab, "q1")
                    .with_series(series("q1", s, |p| p.q[0]))
                    .with_vline(tm.0, tm.1.clone()),
                Plot::new("q2", t_lab, "q2")
                    .with_series(series("q2", s, |p| p.q[1]))
                    .with_vline(tm.0, tm.1.clone()),
            ),
        ),
        (
            format!("stage{k}_dq"),
            pair(
                &format!("stage {k}: joint rates"),
                Plot::new("dq1/dt", t_lab, "dq1")
                    .with_series(series("dq1", s, |p| p.dq[0]))
                    .with_hline(0.0, "0"),
                Plot::new("dq2/dt and swing rate", t_lab, "rate")
                    .with_series(series("dq2", s, |p| p.dq[1]))
                    .with_series(series("dphi = dq1+dq2", s, Sample::swing_rate))
                    .with_hline(0.0, "0"),
            ),
        ),
        (
            format!("stage{k}_y"),
            pair(
                &format!("stage {k}: flat output"),
                Plot::new("y", t_lab, "y").with_series(series("y", s, |p| p.y[0])),
                Plot::new("d2y/dt2", t_lab, "ddy")
                    .with_series(series("ddy", s, |p| p.y[2]))
                    .with_hline(lim, format!("{lim}"))
                    .with_hline(-lim, format!("-{lim}")),
            ),
        ),
        (
            format!("stage{k}_hN"),
            pair(
                &format!("stage {k}: heel height and normal reaction"),
                Plot::new("h", t_lab, "h")
                    .with_series(series("h", s, |p| p.h))
                    .with_hline(0.0, "0")
                    .with_vline(tm.0, tm.1.clone()),
                Plot::new("N", t_lab, "N")
                    .with_series(series("N", s, |p| p.normal))
                    .with_hline(0.0, "0"),
            ),
        ),
        (
            format!("stage{k}_u"),
            pair(
                &format!("stage {k}: input and friction"),
                Plot::new("u", t_lab, "u").with_series(series("u", s, |p| p.u)),
                Plot::new("F_T and N", t_lab, "force")
                    .with_series(series("F_T", s, |p| p.tangential))
                    .with_series(series("N", s, |p| p.normal)),
            ),
        ),
    ]
}

/// Fields a caller adds to `stageK.json` (e.g. the Floquet multipliers of a
/// verified stage, computed outside the planner); keys of the planner's own
/// take precedence.
pub type Extra = serde_json::Map<String, serde_json::Value>;

/// Write `stageK.csv`, `stageK.json` and the figures of one stage into `dir`.
/// `parameters` are the model's (name, value) pairs, written as
/// `model_parameters` (model parameters are not plan settings); `extra` is
/// added to `stageK.json`.
pub fn write_stage(
    dir: &Path,
    r: &StageResult,
    settings: &PlanSettings,
    parameters: &[(String, f64)],
    extra: &Extra,
) -> Result<Vec<String>, OutputError> {
    write_stage_with(dir, r, settings, true, parameters, extra)
}

/// [`write_stage`], the figures only if `with_figures` (`stageK.json` then
/// lists none); a sweep writes its points this way.
pub fn write_stage_with(
    dir: &Path,
    r: &StageResult,
    settings: &PlanSettings,
    with_figures: bool,
    parameters: &[(String, f64)],
    extra: &Extra,
) -> Result<Vec<String>, OutputError> {
    write_stage_full(dir, r, settings, with_figures, parameters, extra)
}

fn write_stage_full(
    dir: &Path,
    r: &StageResult,
    settings: &PlanSettings,
    with_figures: bool,
    parameters: &[(String, f64)],
    extra: &Extra,
) -> Result<Vec<String>, OutputError> {
    let k = r.stage.index();
    let mut csv = String::from(Sample::CSV_HEADER);
    csv.push('\n');
    for s in &r.samples {
        csv.push_str(&s.csv_row());
        csv.push('\n');
    }
    write(dir.join(format!("stage{k}.csv")), csv.as_bytes())?;
    let mut files = vec![format!("stage{k}.csv")];
    let mut figs = Vec::new();
    let drawn = if with_figures {
        figures(r, settings)
    } else {
        Vec::new()
    };
    for (stem, fig) in drawn {
        fig.write(dir, &stem)?;
        figs.push(format!("{stem}.svg"));
        figs.push(format!("{stem}.png"));
    }
    let names = match crate::gait::Basis::from_settings(settings) {
        crate::gait::Basis::Fourier(b) => variable_names(b.len()),
        crate::gait::Basis::Spline(b) => spline_variable_names(b.len()),
    };
    let vars: serde_json::Map<String, serde_json::Value> = names
        .iter()
        .zip(&r.x)
        .map(|(n, v)| (n.clone(), json!(v)))
        .collect();
    let mut doc = json!({
        "stage": r.stage,
        "label": r.stage.label(),
        "status": format!("{:?}", r.status),
        "converged": r.status.is_success(),
        "verified": r.verification.passed,
        "feasible": r.feasible(),
        "iterations": r.iterations,
        "restoration_iterations": r.restoration_iterations,
        "solve_time_s": r.solve_time.as_secs_f64(),
        "eval_time_s": r.eval_time.as_secs_f64(),
        "linalg_time_s": r.linalg_time.as_secs_f64(),
        "objective": r.objective,
        "homotopy": r.homotopy,
        "objective_kind": settings.objective,
        "variables": vars,
        "q_minus": r.verification.metrics.q_minus,
        "metrics": r.verification.metrics,
        "failures": r.verification.failures,
        "simulation": { "impact_time": r.sim.impact_time, "early_contacts": r.sim.early_contacts },
        "settings": settings,
        "model_parameters": parameters
            .iter()
            .map(|(k, v)| (k.clone(), json!(v)))
            .collect::<serde_json::Map<String, serde_json::Value>>(),
        "figures": figs,
        "csv": format!("stage{k}.csv"),
    });
    if let Some(map) = doc.as_object_mut() {
        for (key, v) in extra {
            map.entry(key.clone()).or_insert_with(|| v.clone());
        }
    }
    let text = serde_json::to_string_pretty(&doc).unwrap_or_default();
    write(dir.join(format!("stage{k}.json")), text.as_bytes())?;
    files.push(format!("stage{k}.json"));
    files.extend(figs);
    Ok(files)
}

/// Stick frames of `steps` consecutive steps of a periodic gait (the
/// walker moves towards −x in flatwalk's frame; the frames mirror x so it
/// walks to the right).
pub fn walk_frames<M: Model>(model: &M, r: &StageResult, steps: usize) -> Vec<StickFrame> {
    let period = r.verification.metrics.period;
    let mut frames = Vec::new();
    let mut stance_x = 0.0;
    let stride = r.samples.len().div_ceil(60).max(1);
    for k in 0..steps {
        for s in r.samples.iter().step_by(stride).chain(r.samples.last()) {
            let hip = [s.q[0].sin(), s.q[0].cos()];
            let foot = model.swing_foot(&s.q);
            frames.push(StickFrame {
                t: k as f64 * period + s.t,
                stance_foot: [-stance_x, 0.0],
                hip: [-(stance_x + hip[0]), hip[1]],
                swing_foot: [-(stance_x + foot[0]), foot[1].max(0.0)],
            });
        }
        stance_x += r.samples.last().map(|s| s.foot_x).unwrap_or(0.0);
    }
    frames
}

/// Write `walk.gif` (several steps of `r`).
pub fn write_animation<M: Model>(
    dir: &Path,
    model: &M,
    r: &StageResult,
    steps: usize,
) -> Result<String, OutputError> {
    let frames = walk_frames(model, r, steps);
    let opts = AnimationOptions {
        title: format!("flatwalk: stage {} gait, {steps} steps", r.stage.index()),
        ..AnimationOptions::default()
    };
    viz::write_gif(&dir.join("walk.gif"), &frames, &opts)?;
    Ok("walk.gif".into())
}

/// The summary table the CLI prints.
pub fn table(results: &[StageResult]) -> String {
    let mut t = format!(
        "{:<18} {:<24} {:>5} {:>8} {:>11} {:>6} {:>6} {:>10} {:>8} {:>10} {:>10}  {}\n",
        "stage",
        "status",
        "iter",
        "time[s]",
        "objective",
        "T",
        "L",
        "min h",
        "min N",
        "max dq1",
        "min dphi",
        "verification"
    );
    for r in results {
        let m = &r.verification.metrics;
        let ver = if r.feasible() {
            "feasible (verified)".to_string()
        } else if r.verification.passed {
            "verified, not converged".to_string()
        } else {
            format!(
                "FAILED: {}",
                r.verification.failures.first().cloned().unwrap_or_default()
            )
        };
        t.push_str(&format!(
            "{:<18} {:<24} {:>5} {:>8.3} {:>11.5e} {:>6.3} {:>6.3} {:>10.2e} {:>8.3} {:>10.2e} {:>10.2e}  {}\n",
            r.stage.label(),
            format!("{:?}", r.status),
            r.iterations,
            r.solve_time.as_secs_f64(),
            r.objective,
            m.period,
            m.step_length,
            m.min_h,
            m.min_normal,
            m.max_dq1,
            m.min_swing_rate,
            ver
        ));
    }
    t
}
