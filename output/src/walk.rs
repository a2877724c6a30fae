//! The walking animation: stick frames of several consecutive steps of a periodic
//! gait, drawn with the model's own stick figure ([`Model::stick_figure`]: its
//! declared points, the links between them and its bodies), and `walk.gif`.
//!
//! Any gait: a flat stage ([`walk_frames`]), a collocation stage
//! ([`collocation_frames`]) or any [`GaitTrajectory`] ([`trajectory_frames`]). Each
//! step starts at the stance foot where the previous one's contact point
//! ([`Model::swing_foot`] at the step's end) landed. flatwalk's walkers move towards
//! −x; the frames mirror x so that they walk to the right.

use crate::OutputError;
use model_dsl::runtime::{FigureLayout, Limb, Model};
use planner::collocation::CollocationStageResult;
use planner::{GaitTrajectory, StageResult, TrajectoryData};
use std::path::Path;
use viz::{AnimationOptions, Part, StickFrame, StickSegment};

/// Frames drawn per step (before the GIF's resampling by time).
const PER_STEP: usize = 60;

fn gait_error(e: impl std::fmt::Display) -> OutputError {
    OutputError::Gait(e.to_string())
}

/// Draws a model's stick figure ([`Model::stick_figure`]) as [`StickFrame`]s in
/// the animation's world frame: x mirrored (flatwalk's walkers move towards −x,
/// the frames walk to the right), the stance foot at a given place on the ground.
/// The segments on the way from the stance foot to the contact point are the
/// stance and swing legs ([`FigureLayout::limbs`]), mass dots where the model's
/// point masses are, feet at the stance foot and the contact point, and the
/// camera's focus at the mean of the figure's nodes.
pub struct FigureDrawer<'m, M> {
    model: &'m M,
    layout: FigureLayout,
    parts: Vec<Part>,
}

impl<'m, M: Model> FigureDrawer<'m, M> {
    /// The drawer of `model` (its layout is read once).
    pub fn new(model: &'m M) -> Self {
        let layout = model.figure_layout();
        let parts = layout
            .limbs()
            .into_iter()
            .map(|l| match l {
                Limb::Stance => Part::Stance,
                Limb::Swing => Part::Swing,
                Limb::Other => Part::Other,
            })
            .collect();
        FigureDrawer {
            model,
            layout,
            parts,
        }
    }

    /// The frame at time `t`, configuration `q`, stance foot at `stance_x` (model
    /// frame, before mirroring: the sum of the earlier steps' contact-point `x`).
    /// An error for a `q` that does not fit the model.
    pub fn frame(&self, t: f64, q: &[f64], stance_x: f64) -> Result<StickFrame, OutputError> {
        let nodes = self.model.figure_nodes(q).map_err(gait_error)?;
        if nodes.len() != self.layout.nodes.len() {
            return Err(gait_error(format!(
                "the stick figure of `{}` has {} nodes, its layout {}",
                self.model.name(),
                nodes.len(),
                self.layout.nodes.len()
            )));
        }
        let world: Vec<[f64; 2]> = nodes
            .iter()
            .enumerate()
            .map(|(i, p)| {
                // The contact point never shows below the ground (a grazing swing foot).
                let z = if Some(i) == self.layout.contact {
                    p[1].max(0.0)
                } else {
                    p[1]
                };
                [-(stance_x + p[0]), z]
            })
            .collect();
        let at = |i: usize| {
            world
                .get(i)
                .copied()
                .ok_or_else(|| gait_error(format!("node {i} is not in the stick figure")))
        };
        let mut segments = Vec::with_capacity(self.layout.segments.len());
        for (s, part) in self.layout.segments.iter().zip(&self.parts) {
            segments.push(StickSegment {
                from: at(s.from)?,
                to: at(s.to)?,
                part: *part,
            });
        }
        let masses = self
            .layout
            .masses
            .iter()
            .map(|(_, i)| at(*i))
            .collect::<Result<Vec<_>, _>>()?;
        let mut feet = vec![at(0)?];
        if let Some(c) = self.layout.contact {
            feet.push(at(c)?);
        }
        // The camera follows the mean of the nodes: it moves with the walker and,
        // the figure being the same after the legs swap roles, does not jump at an
        // impact.
        let k = world.len().max(1) as f64;
        let focus = [
            world.iter().map(|p| p[0]).sum::<f64>() / k,
            world.iter().map(|p| p[1]).sum::<f64>() / k,
        ];
        Ok(StickFrame {
            t,
            segments,
            masses,
            feet,
            focus,
        })
    }

    /// Frames of `steps` steps, each drawn from `samples` `(t, q)` of one step
    /// (time from the step's start, the last sample at the step's end, where the
    /// contact point lands), one step every `period`.
    fn steps(
        &self,
        samples: &[(f64, Vec<f64>)],
        period: f64,
        steps: usize,
    ) -> Result<Vec<StickFrame>, OutputError> {
        let Some((_, q_end)) = samples.last() else {
            return Err(gait_error("the gait has no samples to draw"));
        };
        if let Some((_, q)) = samples.iter().find(|(_, q)| q.len() != self.model.dof()) {
            return Err(gait_error(model_dsl::runtime::ModelError::Arity {
                what: "q".into(),
                expected: self.model.dof(),
                got: q.len(),
            }));
        }
        if !(period.is_finite() && period > 0.0) {
            return Err(gait_error(format!(
                "the gait's period {period} is not positive"
            )));
        }
        let step = if self.model.has_contact() {
            self.model.swing_foot(q_end)[0]
        } else {
            0.0
        };
        if !step.is_finite() {
            return Err(gait_error("the step length is not a finite number"));
        }
        let mut frames = Vec::with_capacity(steps * samples.len());
        let mut stance_x = 0.0;
        for k in 0..steps {
            for (t, q) in samples {
                frames.push(self.frame(k as f64 * period + t, q, stance_x)?);
            }
            stance_x += step;
        }
        Ok(frames)
    }
}

/// Stick frames of `steps` consecutive steps of a flat stage's gait, from its
/// samples (about 60 a step).
pub fn walk_frames<M: Model>(
    model: &M,
    r: &StageResult,
    steps: usize,
) -> Result<Vec<StickFrame>, OutputError> {
    let period = r.verification.metrics.period;
    let stride = r.samples.len().div_ceil(PER_STEP).max(1);
    let mut samples: Vec<(f64, Vec<f64>)> = r
        .samples
        .iter()
        .step_by(stride)
        .map(|s| (s.t, s.q.to_vec()))
        .collect();
    if let Some(s) = r.samples.last()
        && samples.last().is_none_or(|l| l.0 < s.t)
    {
        samples.push((s.t, s.q.to_vec()));
    }
    FigureDrawer::new(model).steps(&samples, period, steps)
}

/// Stick frames of `steps` consecutive steps of any planned gait, sampled at
/// `per_step + 1` instants of each step (`GaitTrajectory::jet` gives `q`).
pub fn trajectory_frames<M: Model>(
    model: &M,
    gait: &GaitTrajectory<f64>,
    steps: usize,
    per_step: usize,
) -> Result<Vec<StickFrame>, OutputError> {
    let period = gait.period();
    let per_step = per_step.max(1);
    let samples = (0..=per_step)
        .map(|i| {
            let t = period * i as f64 / per_step as f64;
            Ok((t, gait.jet(model, t).map_err(gait_error)?.q))
        })
        .collect::<Result<Vec<_>, OutputError>>()?;
    FigureDrawer::new(model).steps(&samples, period, steps)
}

/// The trajectory of a collocation stage.
fn collocation_trajectory<M: Model>(
    model: &M,
    r: &CollocationStageResult,
) -> Result<GaitTrajectory<f64>, OutputError> {
    let data = TrajectoryData::Collocation {
        scheme: r.layout.scheme,
        intervals: r.layout.intervals,
        reversal: r.layout.reversal,
        x: r.x.clone(),
    };
    GaitTrajectory::new(model, &data).map_err(gait_error)
}

/// Stick frames of `steps` consecutive steps of a collocation stage's gait.
pub fn collocation_frames<M: Model>(
    model: &M,
    r: &CollocationStageResult,
    steps: usize,
) -> Result<Vec<StickFrame>, OutputError> {
    let gait = collocation_trajectory(model, r)?;
    trajectory_frames(model, &gait, steps, PER_STEP)
}

/// Write `frames` as `walk.gif` under `title`; the file's name.
fn write_gif(dir: &Path, frames: &[StickFrame], title: String) -> Result<String, OutputError> {
    let opts = AnimationOptions {
        title,
        ..AnimationOptions::default()
    };
    let gif = viz::animate_gif(frames, &opts)?;
    crate::atomic::write(&dir.join("walk.gif"), &gif)?;
    Ok("walk.gif".into())
}

/// Write `walk.gif` (several steps of the flat stage `r`).
pub fn write_animation<M: Model>(
    dir: &Path,
    model: &M,
    r: &StageResult,
    steps: usize,
) -> Result<String, OutputError> {
    let frames = walk_frames(model, r, steps)?;
    let title = format!("flatwalk: stage {} gait, {steps} steps", r.stage.index());
    write_gif(dir, &frames, title)
}

/// Write `walk.gif` (several steps of the collocation stage `r`).
pub fn write_collocation_animation<M: Model>(
    dir: &Path,
    model: &M,
    r: &CollocationStageResult,
    steps: usize,
) -> Result<String, OutputError> {
    let frames = collocation_frames(model, r, steps)?;
    let title = format!(
        "flatwalk: {}, stage {} gait, {steps} steps",
        model.name(),
        r.label()
    );
    write_gif(dir, &frames, title)
}

#[cfg(test)]
mod tests;
