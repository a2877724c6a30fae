//! Figures of `flatwalk simulate`: phase portraits (`qᵢ` against `q̇ᵢ`, one curve
//! per step, the first and the last few) and a stick-figure animation.
//!
//! The animation draws the model's own stick figure (`Model::stick_figure`: its
//! declared points, the links between them, its bodies; see
//! `output::walk::FigureDrawer`), each step from where the previous one's swing foot
//! landed. It is drawn in the ground's frame (a slope shows as level ground),
//! walking to the right.

use super::CliError;
use cycles::Simulation;
use model_dsl::runtime::Model;
use std::path::Path;
use viz::{AnimationOptions, Figure, Plot, Series, StickFrame};

fn fail(e: impl std::fmt::Display) -> CliError {
    CliError::Failed(format!("figures: {e}"))
}

/// Write `phase.svg`, `phase.png` and `walk.gif` into `dir`.
pub fn write<M: Model>(dir: &Path, m: &M, sim: &Simulation) -> Result<(), CliError> {
    let n = m.dof();
    let coords = m.coordinates();
    let n_steps = sim.path.last().map_or(0, |p| p.0 + 1);
    let shown: Vec<usize> = (0..n_steps)
        .filter(|&k| k < 3 || k + 3 >= n_steps)
        .collect();
    let mut panels = Vec::new();
    for i in 0..n {
        let mut p = Plot::new(
            format!("phase portrait of {}", coords[i]),
            coords[i].clone(),
            format!("d{}", coords[i]),
        );
        for &k in &shown {
            let pts: Vec<&Vec<f64>> = sim.path.iter().filter(|p| p.0 == k).map(|p| &p.2).collect();
            p = p.with_series(Series::new(
                format!("step {k}"),
                pts.iter().map(|z| z[i]).collect(),
                pts.iter().map(|z| z[n + i]).collect(),
            ));
        }
        panels.push(p);
    }
    if !panels.is_empty() && n_steps > 0 {
        let fig = Figure::new(
            format!(
                "{}: {} steps (first and last three shown)",
                m.name(),
                n_steps
            ),
            panels,
            n.min(2),
        );
        output::write_figure(dir, "phase", &fig).map_err(|e| CliError::Failed(e.to_string()))?;
    }
    let frames = frames(m, sim)?;
    if frames.len() >= 2 {
        let total = frames.last().map_or(0.0, |f| f.t);
        let mut opts = AnimationOptions {
            title: format!("flatwalk simulate: {}, {} steps", m.name(), sim.steps.len()),
            ..AnimationOptions::default()
        };
        // Keep within the frame budget by speeding up long runs.
        let budget = (opts.max_frames - 10) as f64;
        opts.speed = (total * opts.fps as f64 / budget).max(1.0);
        let gif = viz::animate_gif(&frames, &opts).map_err(fail)?;
        output::write(&dir.join("walk.gif"), &gif).map_err(|e| CliError::Failed(e.to_string()))?;
    }
    Ok(())
}

fn frames<M: Model>(m: &M, sim: &Simulation) -> Result<Vec<StickFrame>, CliError> {
    let n = m.dof();
    let drawer = output::FigureDrawer::new(m);
    let mut out = Vec::new();
    let mut stance_x = 0.0;
    let mut t0 = 0.0;
    for (k, step) in std::iter::once(None)
        .chain(sim.steps.iter().map(Some))
        .enumerate()
        .skip(1)
    {
        let pts: Vec<&(usize, f64, Vec<f64>)> = sim.path.iter().filter(|p| p.0 == k - 1).collect();
        let every = pts.len().div_ceil(80).max(1);
        for p in pts.iter().step_by(every) {
            let q =
                p.2.get(..n)
                    .ok_or_else(|| fail("a simulated state is too short"))?;
            out.push(drawer.frame(t0 + p.1, q, stance_x).map_err(fail)?);
        }
        if let Some(s) = step {
            let q = s
                .pre_impact
                .get(..n)
                .ok_or_else(|| fail("a pre-impact state is too short"))?;
            stance_x += m.swing_foot(q)[0];
            t0 += s.duration;
        }
    }
    Ok(out)
}
