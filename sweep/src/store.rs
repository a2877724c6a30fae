//! A point's folder `points/NNNN`: its `stageK.{csv,json}` (written by the
//! `output` crate, as `flatwalk plan` writes them) and
//! `point.json` (its row and the seed it hands on). The folder is filled
//! under a temporary name and renamed into place, so it is either complete
//! or absent: a rerun skips exactly the points that are there.

use crate::error::SweepError;
use crate::grid::Grid;
use crate::point::{PointResult, Seed};
use crate::row::Row;
use crate::stability::PointStability;
use planner::PlanSettings;
use serde::{Deserialize, Serialize};
use std::fs;
use std::path::{Path, PathBuf};

/// What `point.json` holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PointFile {
    /// The sweep it belongs to ([`crate::Spec::id`]).
    pub spec_id: String,
    /// Its row.
    pub row: Row,
    /// The seed it hands on to the points that start from it.
    pub seed: Option<Seed>,
}

/// What a planned point's folder is written from.
#[derive(Clone, Debug)]
pub struct Saved {
    /// The planner's result.
    pub result: PointResult,
    /// The multipliers of its verified stages.
    pub stability: PointStability,
    /// The point's model parameters (`model_parameters` of `stageK.json`).
    pub parameters: Vec<(String, f64)>,
    /// The model's coordinate and input names (collocation files).
    pub names: (Vec<String>, Vec<String>),
    /// The gait record of each stage (`gait` of `stageK.json`), if the
    /// sweep knows where its model came from.
    pub records: Vec<(String, planner::GaitRecord)>,
}

/// The point's file name.
pub const POINT_FILE: &str = "point.json";

fn temp_prefix() -> &'static str {
    ".tmp-"
}

/// `points/` under the sweep folder.
pub fn points_dir(out: &Path) -> PathBuf {
    out.join("points")
}

/// A complete point `k` of sweep `spec_id`, if its folder holds one.
pub fn load(out: &Path, grid: &Grid, spec_id: &str, k: usize) -> Option<PointFile> {
    let text = fs::read_to_string(out.join(grid.dir_name(k)).join(POINT_FILE)).ok()?;
    let p: PointFile = serde_json::from_str(&text).ok()?;
    let same_values = p.row.values.len() == grid.dim()
        && p.row
            .values
            .iter()
            .zip(grid.values(k))
            .all(|(a, b)| a.to_bits() == b.to_bits());
    (p.spec_id == spec_id && p.row.index == k && same_values).then_some(p)
}

/// Remove temporary folders a killed run left in `points/`.
pub fn clean_temps(out: &Path) {
    if let Ok(rd) = fs::read_dir(points_dir(out)) {
        for e in rd.flatten() {
            if e.file_name().to_string_lossy().starts_with(temp_prefix()) {
                let _ = fs::remove_dir_all(e.path());
            }
        }
    }
}

/// Write point `k` atomically: stage files and `point.json` into a
/// temporary folder, then rename it to `points/NNNN` (replacing an
/// incomplete or stale one).
pub fn save(
    out: &Path,
    settings: &PlanSettings,
    result: Option<&Saved>,
    file: &PointFile,
    figures: bool,
) -> Result<(), SweepError> {
    let points = points_dir(out);
    fs::create_dir_all(&points).map_err(SweepError::io(&points))?;
    let tmp = tempfile::Builder::new()
        .prefix(&format!("{}{}-", temp_prefix(), file.row.index))
        .tempdir_in(&points)
        .map_err(SweepError::io(&points))?;
    if let Some(saved) = result {
        let with_record = |label: String, mut extra: ::output::Extra| {
            if let Some((_, rec)) = saved.records.iter().find(|(l, _)| *l == label)
                && let Ok(v) = serde_json::to_value(rec)
            {
                extra.insert("schema".into(), planner::record::SCHEMA.into());
                extra.insert("gait".into(), v);
            }
            extra
        };
        let fail = |e: ::output::OutputError| SweepError::Output(format!("{}: {e}", file.row.dir));
        for s in &saved.result.stages {
            let extra = with_record(
                s.stage.index().to_string(),
                saved.stability.stage_fields(s.stage.index()),
            );
            ::output::write_stage(tmp.path(), s, settings, &saved.parameters, &extra, figures)
                .map_err(fail)?;
        }
        if !saved.result.collocation.is_empty() {
            let plan = planner::collocation::CollocationPlan {
                model: file.row.dir.clone(),
                coordinates: saved.names.0.clone(),
                inputs: saved.names.1.clone(),
                layout: saved.result.collocation[0].layout,
                stages: Vec::new(),
            };
            let stages = &saved.result.collocation;
            // A flat vector point's flat stage (f1) is written as stage1, in
            // place of the collocation stage c1 it was seeded from.
            for (i, s) in stages.iter().enumerate() {
                if stages[i + 1..].iter().any(|t| t.stage == s.stage) {
                    continue;
                }
                let extra =
                    with_record(s.label().to_string(), saved.stability.stage_fields(s.stage));
                ::output::collocation::write_stage(tmp.path(), &plan, s, &extra, figures)
                    .map_err(fail)?;
            }
        }
    }
    let text = serde_json::to_string(file).map_err(|e| SweepError::Output(e.to_string()))?;
    let pf = tmp.path().join(POINT_FILE);
    ::output::write(&pf, text.as_bytes()).map_err(|e| SweepError::Output(e.to_string()))?;
    let target = out.join(&file.row.dir);
    if target.exists() {
        fs::remove_dir_all(&target).map_err(SweepError::io(&target))?;
    }
    let path = tmp.keep();
    fs::rename(&path, &target).map_err(|e| {
        let _ = fs::remove_dir_all(&path);
        SweepError::Io {
            path: target.clone(),
            source: e,
        }
    })
}

/// Copy a complete point folder `from` to `to` atomically (for merge).
pub fn copy_point(from: &Path, to_out: &Path, dir: &str) -> Result<(), SweepError> {
    let points = points_dir(to_out);
    fs::create_dir_all(&points).map_err(SweepError::io(&points))?;
    let tmp = tempfile::Builder::new()
        .prefix(temp_prefix())
        .tempdir_in(&points)
        .map_err(SweepError::io(&points))?;
    for e in fs::read_dir(from).map_err(SweepError::io(from))? {
        let e = e.map_err(SweepError::io(from))?;
        if e.file_type().map(|t| t.is_file()).unwrap_or(false) {
            let dst = tmp.path().join(e.file_name());
            fs::copy(e.path(), &dst).map_err(SweepError::io(&dst))?;
        }
    }
    let target = to_out.join(dir);
    if target.exists() {
        fs::remove_dir_all(&target).map_err(SweepError::io(&target))?;
    }
    let path = tmp.keep();
    fs::rename(&path, &target).map_err(SweepError::io(&target))
}
