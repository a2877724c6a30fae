//! The stability of a point's gait: if its final stage verified, the Floquet
//! multipliers open loop and under flat tracking (poles at −4), computed by
//! [`cycles::planned`] exactly as `flatwalk plan` and `flatwalk stability`
//! compute them. The largest moduli go into the row (`open_loop_rho`,
//! `tracking_rho`, with `stability_note` saying why one is missing), the
//! multipliers into the final `stageK.json`. The intermediate stages of a
//! cold point are continuation steps, not results of the sweep: their cycles
//! are not searched here (two Newton searches per stage, up to 0.15 s each;
//! `flatwalk stability points/NNNN/stageK.json` computes them on demand).

use crate::point::PointResult;
use cycles::{StageFloquet, StageStability};
use model_dsl::runtime::Model;
use planner::{PlanSettings, Stage};

/// The multipliers of a point's verified stages.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PointStability {
    /// `(stage index, both searches or why they could not run)`: the final
    /// stage, if it verified.
    pub stages: Vec<(usize, Result<StageStability, String>)>,
}

/// Search the cycles of the final stage of `r` if it verified (`model` and
/// `settings` are the point's).
pub fn of_point<M: Model>(model: &M, settings: &PlanSettings, r: &PointResult) -> PointStability {
    if let Some(c) = r.last_collocation() {
        let stages = if c.feasible() {
            let data = planner::TrajectoryData::Collocation {
                scheme: c.layout.scheme,
                intervals: c.layout.intervals,
                reversal: c.layout.reversal,
                x: c.x.clone(),
            };
            vec![(
                c.stage,
                StageStability::of(model, c.stage, &data).map_err(|e| e.to_string()),
            )]
        } else {
            Vec::new()
        };
        return PointStability { stages };
    }
    let stages = r
        .stages
        .iter()
        .filter(|s| s.stage == Stage::Final && s.verification.passed)
        .map(|s| {
            let data = planner::TrajectoryData::Flat {
                settings: Box::new(settings.clone()),
                x: s.x.clone(),
            };
            (
                s.stage.index(),
                StageStability::of(model, s.stage.index(), &data).map_err(|e| e.to_string()),
            )
        })
        .collect();
    PointStability { stages }
}

/// The row's stability figures.
#[derive(Clone, Debug, PartialEq)]
pub struct RowFigures {
    /// Largest |multiplier| open loop (NaN when not available).
    pub open_loop_rho: f64,
    /// Largest |multiplier| under the feedback controller: flat tracking for
    /// a flat gait, joint tracking otherwise (NaN when not available).
    pub tracking_rho: f64,
    /// Why a figure is missing (empty when both are there).
    pub note: String,
}

impl RowFigures {
    /// No figures, because `why`.
    pub fn none(why: &str) -> Self {
        Self {
            open_loop_rho: f64::NAN,
            tracking_rho: f64::NAN,
            note: why.to_string(),
        }
    }
}

impl PointStability {
    /// The final stage's figures (the point's gait), or why there are none.
    pub fn row_figures(&self) -> RowFigures {
        // Only the final stage (the point's gait) is ever searched.
        match self.stages.last() {
            None => RowFigures::none("not verified"),
            Some((_, Err(e))) => RowFigures::none(&format!("cycle computation failed: {e}")),
            Some((_, Ok(s))) => RowFigures {
                open_loop_rho: s.open_loop.radius().unwrap_or(f64::NAN),
                tracking_rho: s.tracking().radius().unwrap_or(f64::NAN),
                note: s.note().unwrap_or_default(),
            },
        }
    }

    /// The `floquet_*` keys of stage `k`'s `stageK.json` (none unless it verified).
    pub fn stage_fields(&self, k: usize) -> ::output::Extra {
        let Some((_, s)) = self.stages.iter().find(|(s, _)| *s == k) else {
            return Default::default();
        };
        let f = match s {
            Ok(s) => StageFloquet::of(s),
            Err(e) => StageFloquet::failed(&format!("cycle computation failed: {e}")),
        };
        serde_json::to_value(f)
            .ok()
            .and_then(|v| v.as_object().cloned())
            .unwrap_or_default()
    }
}
