//! The walking animation: stick frames of several consecutive steps of a
//! periodic gait, and `walk.gif`.

use crate::OutputError;
use model_dsl::runtime::Model;
use planner::StageResult;
use std::path::Path;
use viz::{AnimationOptions, StickFrame};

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
    let gif = viz::animate_gif(&frames, &opts)?;
    crate::atomic::write(&dir.join("walk.gif"), &gif)?;
    Ok("walk.gif".into())
}
