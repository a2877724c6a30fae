//! A planned gait as a self-describing value ([`GaitRecord`]): the model it
//! was planned on (name, where it came from, the sha256 of its text, its
//! parameter values), the transcription with everything needed to evaluate
//! the trajectory exactly at any `t`, the period and step length, every
//! verification row, and the solver's status. `stability`, `simulate`,
//! `sweep` and the figures take a gait through this value and nothing else.
//!
//! ```text
//! StageResult (flat) ─────────┐
//!                             ├─▶ GaitRecord ──serde──▶ stageK.json ("gait")
//! CollocationStageResult ─────┘        │
//!                                      └─▶ GaitTrajectory (q, q̇, q̈, u at any t, any scalar)
//! ```
//! A record read back is validated like a config ([`GaitRecord::from_json`]):
//! the schema version, caps on every size, finite numbers, and the flat
//! settings through [`crate::PlanSettings::validate`].

mod eval;
mod rows;

pub use eval::{GaitTrajectory, TrajectoryError};
pub use rows::RowVerdict;

use crate::collocation::{CollocationStageResult, Layout, Scheme};
use crate::{PlanSettings, StageResult};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The version of [`GaitRecord`]'s layout. `1` was the flat-only stage file
/// (`settings` + `variables`, biped2 only); `2` adds the `gait` object.
pub const SCHEMA: u32 = 2;

/// Largest decision vector a record may hold (a collocation gait of 5
/// coordinates, 2 inputs and 640 Hermite–Simpson intervals has ~15 k).
pub const MAX_VARIABLES: usize = 200_000;
/// Largest number of collocation intervals a record may hold.
pub const MAX_INTERVALS: usize = 20_000;

/// Where a gait's model came from.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum ModelSource {
    /// A built-in (compiled) model by its registry name.
    Builtin {
        /// Registry name (`biped2`, `compass`, …).
        name: String,
    },
    /// A `.model` file (interpreted), by the path it was read from.
    File {
        /// The path as given to `plan`.
        path: String,
    },
}

/// The model a gait was planned on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelRef {
    /// The model's declared name.
    pub name: String,
    /// Built-in name or file.
    pub source: ModelSource,
    /// sha256 of the model text (hex), so a changed file is noticed.
    pub sha256: String,
    /// Every free parameter's value when the gait was planned.
    pub parameters: BTreeMap<String, f64>,
}

/// The transcription and the data that evaluate its trajectory exactly.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum TrajectoryData {
    /// The flat output's trajectory (basis and node data from the settings).
    Flat {
        /// The plan settings that give `x` its meaning.
        settings: Box<PlanSettings>,
        /// The decision vector (layout of [`crate::gait`]).
        x: Vec<f64>,
    },
    /// Direct collocation: states and inputs at the points.
    Collocation {
        /// The scheme.
        scheme: Scheme,
        /// Intervals `N`.
        intervals: usize,
        /// Intervals before the swing reversal (`0`: none).
        reversal: usize,
        /// The decision vector (layout of [`crate::collocation::layout`]).
        x: Vec<f64>,
    },
}

impl TrajectoryData {
    /// `"flat"` or `"collocation"`.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Flat { .. } => "flat",
            Self::Collocation { .. } => "collocation",
        }
    }

    /// The collocation layout on a model of `dof` coordinates and `inputs`
    /// inputs, checked against the length of `x` (`None` for a flat gait).
    pub fn layout(&self, dof: usize, inputs: usize) -> Result<Option<Layout>, RecordError> {
        let TrajectoryData::Collocation {
            scheme,
            intervals,
            reversal,
            x,
        } = self
        else {
            return Ok(None);
        };
        let layout = Layout {
            dof,
            inputs,
            intervals: *intervals,
            scheme: *scheme,
            reversal: *reversal,
        };
        if layout.n_vars() != x.len() {
            return Err(fmt_err(format!(
                "`gait.trajectory.x` has {} values; {} intervals of {scheme:?} on a model of {dof} coordinates and {inputs} inputs need {}",
                x.len(),
                intervals,
                layout.n_vars()
            )));
        }
        Ok(Some(layout))
    }
}

/// How the solver ended.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SolverRecord {
    /// Status (`Solved`, `MaxIterations`, …).
    pub status: String,
    /// Whether the status counts as converged.
    pub converged: bool,
    /// Iterations.
    pub iterations: usize,
    /// Wall time of the solve (s).
    pub seconds: f64,
    /// Objective at the end.
    pub objective: f64,
}

/// A planned gait, self-describing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaitRecord {
    /// [`SCHEMA`].
    pub schema: u32,
    /// Stage label (`0` … `4` flat, `c0`, `c1` collocation).
    pub stage: String,
    /// The model.
    pub model: ModelRef,
    /// The trajectory.
    pub trajectory: TrajectoryData,
    /// Step period `T`.
    pub period: f64,
    /// Step length (the contact point's distance ahead of the stance foot at impact).
    pub step_length: f64,
    /// Every verification check passed.
    pub verified: bool,
    /// One verdict per verification row.
    pub rows: Vec<RowVerdict>,
    /// Failed checks, one line each.
    pub failures: Vec<String>,
    /// The solve.
    pub solver: SolverRecord,
}

/// Why a gait record could not be read.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RecordError {
    /// Not JSON, a missing or malformed key, or a value out of range.
    #[error("{0}")]
    Format(String),
}

fn fmt_err(s: impl Into<String>) -> RecordError {
    RecordError::Format(s.into())
}

impl GaitRecord {
    /// The record of a flat stage.
    pub fn from_flat(model: ModelRef, settings: &PlanSettings, r: &StageResult) -> Self {
        Self {
            schema: SCHEMA,
            stage: r.stage.index().to_string(),
            model,
            trajectory: TrajectoryData::Flat {
                settings: Box::new(settings.clone()),
                x: r.x.clone(),
            },
            period: r.verification.metrics.period,
            step_length: r.verification.metrics.step_length,
            verified: r.verification.passed,
            rows: r.verification.rows.clone(),
            failures: r.verification.failures.clone(),
            solver: SolverRecord {
                status: format!("{:?}", r.status),
                converged: r.status.is_success(),
                iterations: r.iterations,
                seconds: r.solve_time.as_secs_f64(),
                objective: r.objective,
            },
        }
    }

    /// The record of a collocation stage.
    pub fn from_collocation(model: ModelRef, r: &CollocationStageResult) -> Self {
        let v = &r.verification;
        Self {
            schema: SCHEMA,
            stage: r.label().to_string(),
            model,
            trajectory: TrajectoryData::Collocation {
                scheme: r.layout.scheme,
                intervals: r.layout.intervals,
                reversal: r.layout.reversal,
                x: r.x.clone(),
            },
            period: v.metrics.period,
            step_length: v.metrics.step_length,
            verified: r.feasible(),
            rows: v.rows.iter().map(RowVerdict::from).collect(),
            failures: v.failures.clone(),
            solver: SolverRecord {
                status: format!("{:?}", r.status),
                converged: r.status.is_success(),
                iterations: r.iterations,
                seconds: r.solve_time.as_secs_f64(),
                objective: r.objective,
            },
        }
    }

    /// Read the `gait` object of a stage file (or a bare record), checked:
    /// the schema, the sizes (≤ [`MAX_VARIABLES`], ≤ [`MAX_INTERVALS`]),
    /// finite numbers, and flat settings by [`PlanSettings::validate`].
    /// A file of an older flatwalk gets a message naming what it lacks.
    pub fn from_json(text: &str) -> Result<Self, RecordError> {
        let doc: serde_json::Value =
            serde_json::from_str(text).map_err(|e| fmt_err(format!("not JSON: {e}")))?;
        let raw = match doc.get("gait") {
            Some(g) => g,
            None if doc.get("schema").is_some() => &doc,
            None => {
                let what = if doc.get("settings").is_some() {
                    "a flat stage file of schema 1 (before the `gait` object)"
                } else if doc.get("transcription").and_then(|t| t.as_str()) == Some("collocation") {
                    "a collocation stage file of schema 1 (it has no trajectory data)"
                } else {
                    "not a stage file"
                };
                return Err(fmt_err(format!(
                    "no `gait` object: {what}; plan it again with this flatwalk (schema {SCHEMA})"
                )));
            }
        };
        match raw.get("schema").and_then(|s| s.as_u64()) {
            Some(s) if s == u64::from(SCHEMA) => {}
            Some(s) => {
                return Err(fmt_err(format!(
                    "`gait.schema` is {s}; this flatwalk reads schema {SCHEMA}"
                )));
            }
            None => return Err(fmt_err("`gait.schema` missing or not a number")),
        }
        let rec: GaitRecord =
            serde_json::from_value(raw.clone()).map_err(|e| fmt_err(format!("`gait`: {e}")))?;
        rec.validate()?;
        Ok(rec)
    }

    /// The checks of [`GaitRecord::from_json`] on a value.
    pub fn validate(&self) -> Result<(), RecordError> {
        let finite = |what: &str, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(fmt_err(format!("`gait.{what}` = {v} is not finite")))
            }
        };
        finite("period", self.period)?;
        if self.period <= 0.0 {
            return Err(fmt_err(format!(
                "`gait.period` = {} must be positive",
                self.period
            )));
        }
        for (k, v) in &self.model.parameters {
            finite(&format!("model.parameters.{k}"), *v)?;
        }
        let x = match &self.trajectory {
            TrajectoryData::Flat { settings, x } => {
                settings
                    .validate()
                    .map_err(|e| fmt_err(format!("`gait.trajectory.settings`: {e}")))?;
                x
            }
            TrajectoryData::Collocation {
                intervals,
                reversal,
                x,
                ..
            } => {
                if *intervals < 4 || intervals % 2 != 0 || *intervals > MAX_INTERVALS {
                    return Err(fmt_err(format!(
                        "`gait.trajectory.intervals` = {intervals}: must be even, in [4, {MAX_INTERVALS}]"
                    )));
                }
                if *reversal >= intervals / 2 {
                    return Err(fmt_err(format!(
                        "`gait.trajectory.reversal` = {reversal}: must be below intervals / 2 = {}",
                        intervals / 2
                    )));
                }
                x
            }
        };
        if x.len() > MAX_VARIABLES {
            return Err(fmt_err(format!(
                "`gait.trajectory.x` has {} values (at most {MAX_VARIABLES})",
                x.len()
            )));
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(fmt_err(format!("`gait.trajectory.x[{i}]` is not finite")));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
