//! One row of `sweep.csv`: a point's values and what its plan gave.

use crate::point::{PointResult, Start};
use crate::stability::RowFigures;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Non-finite numbers as JSON `null` (read back as NaN).
mod finite {
    use super::*;
    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if v.is_finite() {
            s.serialize_some(v)
        } else {
            s.serialize_none()
        }
    }
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
    }
}

/// A point's row (typed; the CSV and JSON are written from it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Point number.
    pub index: usize,
    /// Its value of each varied name, in axis order.
    pub values: Vec<f64>,
    /// Solver status of the kept final stage (or `error: …`).
    pub status: String,
    /// The final stage passed verification (dense grid + re-simulation).
    pub verified: bool,
    /// The final stage's solver converged.
    pub converged: bool,
    /// Objective of the final stage.
    #[serde(with = "finite")]
    pub objective: f64,
    /// Step period `T`.
    #[serde(with = "finite")]
    pub period: f64,
    /// Step length `L`.
    #[serde(with = "finite")]
    pub step_length: f64,
    /// `min h` over the step.
    #[serde(with = "finite")]
    pub min_h: f64,
    /// Back-swing left (rad).
    #[serde(with = "finite")]
    pub back_swing: f64,
    /// Required friction coefficient `max |F_T|/N`.
    #[serde(with = "finite")]
    pub required_friction: f64,
    /// Cost of transport `∫u² dt / L` (dense grid).
    #[serde(with = "finite")]
    pub cost_of_transport: f64,
    /// Solver iterations of every solve of the point.
    pub iterations: usize,
    /// Wall time of the point, its cycle searches included (the one column
    /// that differs between runs).
    #[serde(with = "finite")]
    pub time_s: f64,
    /// Largest |Floquet multiplier| of the final stage's gait, open loop (NaN,
    /// an empty cell, when not verified or no cycle was found).
    #[serde(with = "finite")]
    pub open_loop_rho: f64,
    /// The same under flat tracking (poles at −4).
    #[serde(with = "finite")]
    pub tracking_rho: f64,
    /// Why a stability figure is missing (`not verified`, `open loop: no cycle
    /// (not-converged, residual …)`, …); empty when both are there.
    pub stability_note: String,
    /// How the kept result started.
    pub start: Start,
    /// The point whose seed was offered, if any.
    pub seed_from: Option<usize>,
    /// The point's folder relative to the sweep folder.
    pub dir: String,
    /// The first failed check of the final stage (empty if verified); after
    /// a failed collocation retry, how both transcriptions ended.
    pub failure: String,
    /// Which transcription the row's gait is from: `flat`, `collocation`,
    /// or `collocation retry` (the flat transcription did not verify the
    /// point, collocation did: see [`crate::point::retry_by_collocation`]).
    #[serde(default)]
    pub transcription: String,
}

impl Row {
    /// The row of point `index` from its result.
    pub fn new(
        index: usize,
        values: Vec<f64>,
        dir: String,
        r: &PointResult,
        stability: RowFigures,
    ) -> Self {
        if let Some(c) = r.last_collocation() {
            return Self::of_collocation(index, values, dir, r, c, stability);
        }
        let last = r.last();
        let m = last.map(|s| &s.verification.metrics);
        let f = |g: fn(&planner::Metrics) -> f64| m.map_or(f64::NAN, g);
        Self {
            index,
            values,
            status: last.map_or("no stage".into(), |s| {
                if s.stage == planner::Stage::Final {
                    format!("{:?}", s.status)
                } else {
                    format!("stage {}: {:?}", s.stage.index(), s.status)
                }
            }),
            verified: last
                .is_some_and(|s| s.stage == planner::Stage::Final && s.verification.passed),
            converged: last.is_some_and(|s| s.status.is_success()),
            objective: last.map_or(f64::NAN, |s| s.objective),
            period: f(|m| m.period),
            step_length: f(|m| m.step_length),
            min_h: f(|m| m.min_h),
            back_swing: f(|m| m.back_swing),
            required_friction: f(|m| m.required_friction),
            cost_of_transport: f(|m| m.cost_of_transport),
            iterations: r.iterations,
            time_s: r.time.as_secs_f64(),
            open_loop_rho: stability.open_loop_rho,
            tracking_rho: stability.tracking_rho,
            stability_note: stability.note,
            start: r.start,
            seed_from: r.seed_from,
            dir,
            failure: match &r.retried {
                Some(how) => how.clone(),
                None => last
                    .and_then(|s| s.verification.failures.first().cloned())
                    .unwrap_or_default(),
            },
            transcription: "flat".into(),
        }
    }

    fn of_collocation(
        index: usize,
        values: Vec<f64>,
        dir: String,
        r: &PointResult,
        c: &planner::collocation::CollocationStageResult,
        stability: RowFigures,
    ) -> Self {
        let m = &c.verification.metrics;
        let last = c.stage + 1 == planner::collocation::STAGES.len();
        Self {
            index,
            values,
            status: if last {
                format!("{:?}", c.status)
            } else {
                format!("stage {}: {:?}", c.label(), c.status)
            },
            verified: last && c.feasible(),
            converged: c.status.is_success(),
            objective: c.objective,
            period: m.period,
            step_length: m.step_length,
            min_h: m.min_height,
            back_swing: f64::NAN,
            required_friction: m.required_friction,
            cost_of_transport: m.cost_of_transport,
            iterations: r.iterations,
            time_s: r.time.as_secs_f64(),
            open_loop_rho: stability.open_loop_rho,
            tracking_rho: stability.tracking_rho,
            stability_note: stability.note,
            start: r.start,
            seed_from: r.seed_from,
            dir,
            failure: c.verification.failures.first().cloned().unwrap_or_default(),
            transcription: if r.retried.is_some() {
                "collocation retry".into()
            } else {
                c.transcription().into()
            },
        }
    }

    /// The row of a point whose plan could not run at all.
    pub fn error(index: usize, values: Vec<f64>, dir: String, message: &str) -> Self {
        Self {
            index,
            values,
            status: format!("error: {message}"),
            verified: false,
            converged: false,
            objective: f64::NAN,
            period: f64::NAN,
            step_length: f64::NAN,
            min_h: f64::NAN,
            back_swing: f64::NAN,
            required_friction: f64::NAN,
            cost_of_transport: f64::NAN,
            iterations: 0,
            time_s: 0.0,
            open_loop_rho: f64::NAN,
            tracking_rho: f64::NAN,
            stability_note: "not verified".into(),
            start: Start::Cold,
            seed_from: None,
            dir,
            failure: message.to_string(),
            transcription: String::new(),
        }
    }

    /// The columns after the varied names.
    pub const COLUMNS: [&'static str; 20] = [
        "status",
        "verified",
        "converged",
        "objective",
        "T",
        "step_length",
        "min_h",
        "back_swing",
        "required_friction",
        "cost_of_transport",
        "iterations",
        "time_s",
        "open_loop_rho",
        "tracking_rho",
        "stability_note",
        "start",
        "seed_from",
        "dir",
        "failure",
        "transcription",
    ];

    /// The CSV fields (values first, then [`Row::COLUMNS`]).
    pub fn fields(&self) -> Vec<String> {
        let mut v: Vec<String> = self.values.iter().map(|x| x.to_string()).collect();
        v.extend([
            self.status.clone(),
            self.verified.to_string(),
            self.converged.to_string(),
            self.objective.to_string(),
            self.period.to_string(),
            self.step_length.to_string(),
            self.min_h.to_string(),
            self.back_swing.to_string(),
            self.required_friction.to_string(),
            self.cost_of_transport.to_string(),
            self.iterations.to_string(),
            format!("{:.3}", self.time_s),
            cell(self.open_loop_rho),
            cell(self.tracking_rho),
            self.stability_note.clone(),
            self.start.as_str().to_string(),
            self.seed_from.map_or(String::new(), |k| k.to_string()),
            self.dir.clone(),
            self.failure.clone(),
            self.transcription.clone(),
        ]);
        v
    }

    /// The row without its run-dependent field (`time_s`), for comparing runs.
    pub fn without_time(&self) -> Self {
        Self {
            time_s: 0.0,
            ..self.clone()
        }
    }
}

/// A number, or an empty cell for NaN.
fn cell(x: f64) -> String {
    if x.is_nan() {
        String::new()
    } else {
        x.to_string()
    }
}

/// `sweep.csv` as text: header (varied names, then [`Row::COLUMNS`]) and rows.
pub fn csv_text(names: &[String], rows: &[Row]) -> Result<String, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut head: Vec<&str> = names.iter().map(String::as_str).collect();
    head.extend(Row::COLUMNS);
    w.write_record(&head)?;
    for r in rows {
        w.write_record(r.fields())?;
    }
    let bytes = w.into_inner().map_err(|e| e.into_error())?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}
