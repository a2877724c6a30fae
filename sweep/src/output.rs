//! The sweep folder's own files: `sweep.json` (spec, versions, provenance,
//! totals), `sweep.csv` (one row per point) and the maps; and the check
//! that a folder being resumed holds the same sweep.

use crate::error::SweepError;
use crate::order::Shard;
use crate::row::{Row, csv_text};
use crate::spec::Spec;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;
use std::time::{SystemTime, UNIX_EPOCH};

/// Format tag of `sweep.json`.
pub const FORMAT: &str = "flatwalk-sweep/1";

/// Where the results came from.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// The command line.
    pub command: Vec<String>,
    /// Host name, if readable.
    pub host: Option<String>,
    /// Worker threads.
    pub jobs: usize,
    /// Seconds since the Unix epoch when written.
    pub written_unix: u64,
    /// For a merge: the folders merged.
    pub merged_from: Vec<String>,
}

impl Provenance {
    /// This process's provenance.
    pub fn here(jobs: usize) -> Self {
        Self {
            command: std::env::args().collect(),
            host: std::fs::read_to_string("/etc/hostname")
                .ok()
                .map(|s| s.trim().to_string()),
            jobs,
            written_unix: 0,
            merged_from: Vec::new(),
        }
    }
}

/// Sums and fractions over the rows.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Totals {
    /// Rows.
    pub points: usize,
    /// Rows whose final stage verified.
    pub verified: usize,
    /// `verified / points`.
    pub verified_fraction: f64,
    /// Sum of the points' wall times (s).
    pub point_time_s: f64,
    /// Mean wall time per point (s).
    pub mean_point_s: f64,
    /// Sum of solver iterations.
    pub iterations: usize,
    /// Mean iterations per point.
    pub mean_iterations: f64,
    /// Points kept from a warm start.
    pub warm: usize,
    /// Points started cold (roots).
    pub cold: usize,
    /// Points whose warm start failed and that were planned cold.
    pub cold_after_warm: usize,
}

impl Totals {
    /// Totals of `rows`.
    pub fn of(rows: &[Row]) -> Self {
        use crate::point::Start;
        let n = rows.len();
        let verified = rows.iter().filter(|r| r.verified).count();
        let time: f64 = rows.iter().map(|r| r.time_s).sum();
        let iterations = rows.iter().map(|r| r.iterations).sum();
        let count = |s: Start| rows.iter().filter(|r| r.start == s).count();
        let per = |x: f64| if n == 0 { 0.0 } else { x / n as f64 };
        Self {
            points: n,
            verified,
            verified_fraction: per(verified as f64),
            point_time_s: time,
            mean_point_s: per(time),
            iterations,
            mean_iterations: per(iterations as f64),
            warm: count(Start::Warm),
            cold: count(Start::Cold),
            cold_after_warm: count(Start::ColdAfterWarm),
        }
    }
}

/// `sweep.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// [`FORMAT`].
    pub format: String,
    /// [`Spec::id`].
    pub spec_id: String,
    /// The sweep.
    pub spec: Spec,
    /// The slice this folder holds (`None`: all points).
    pub shard: Option<Shard>,
    /// Points of the grid.
    pub points_total: usize,
    /// Points this folder is responsible for.
    pub points_owned: usize,
    /// Every owned point is complete.
    pub complete: bool,
    /// Crate versions.
    pub versions: BTreeMap<String, String>,
    /// Where it came from.
    pub provenance: Provenance,
    /// Sums over the rows.
    pub totals: Totals,
    /// Wall time of the run that wrote it (s).
    pub wall_s: f64,
    /// Files written beside it.
    pub files: Vec<String>,
}

impl Manifest {
    /// A manifest for `spec` (totals from `rows`).
    pub fn new(spec: &Spec, shard: Option<Shard>, owned: usize, rows: &[Row]) -> Self {
        let mut versions = BTreeMap::new();
        versions.insert("sweep".into(), env!("CARGO_PKG_VERSION").into());
        Self {
            format: FORMAT.into(),
            spec_id: spec.id(),
            spec: spec.clone(),
            shard,
            points_total: spec.grid.len(),
            points_owned: owned,
            complete: rows.len() == owned,
            versions,
            provenance: Provenance::default(),
            totals: Totals::of(rows),
            wall_s: 0.0,
            files: Vec::new(),
        }
    }

    /// Read `dir/sweep.json`.
    pub fn read(dir: &Path) -> Result<Self, SweepError> {
        let path = dir.join("sweep.json");
        let text = std::fs::read_to_string(&path).map_err(SweepError::io(&path))?;
        serde_json::from_str(&text).map_err(|e| SweepError::Parse {
            path,
            reason: format!("not a flatwalk sweep manifest: {e}"),
        })
    }

    /// Write `dir/sweep.json` atomically.
    pub fn write(&mut self, dir: &Path) -> Result<(), SweepError> {
        self.provenance.written_unix = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map_or(0, |d| d.as_secs());
        let text =
            serde_json::to_string_pretty(self).map_err(|e| SweepError::Output(e.to_string()))?;
        let path = dir.join("sweep.json");
        ::output::write(&path, text.as_bytes()).map_err(|e| SweepError::Output(e.to_string()))
    }
}

/// A folder being (re)used for `spec` must hold no sweep or the same one.
pub fn check_folder(out: &Path, spec: &Spec) -> Result<(), SweepError> {
    if !out.join("sweep.json").exists() {
        return check_fresh(out);
    }
    let m = Manifest::read(out)?;
    match spec.difference(&m.spec) {
        None => Ok(()),
        Some(d) => Err(SweepError::Mismatch {
            dir: out.to_path_buf(),
            reason: format!("holds another sweep ({d}); choose another --out"),
        }),
    }
}

/// A folder without `sweep.json` is a new sweep's only if it is empty (or
/// holds what a run killed before writing `sweep.json` leaves: `points/` and
/// the lock): a sweep writes `sweep.csv` and its maps in place, and a
/// user's files of those names would be overwritten.
fn check_fresh(out: &Path) -> Result<(), SweepError> {
    let Ok(entries) = std::fs::read_dir(out) else {
        return Ok(());
    };
    let mut foreign: Vec<String> = entries
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != ".sweep.lock" && n != "points")
        .collect();
    foreign.sort();
    match foreign.first() {
        None => Ok(()),
        Some(first) => Err(SweepError::Mismatch {
            dir: out.to_path_buf(),
            reason: format!(
                "is not a sweep folder (no sweep.json) and holds `{first}`{}; a sweep writes \
                 sweep.csv, sweep.json and maps in place: choose an empty or new --out",
                if foreign.len() > 1 {
                    format!(" and {} more", foreign.len() - 1)
                } else {
                    String::new()
                }
            ),
        }),
    }
}

/// Write `sweep.csv`, the maps (unsharded only) and `sweep.json`.
pub fn write_results(out: &Path, manifest: &mut Manifest, rows: &[Row]) -> Result<(), SweepError> {
    let names: Vec<String> = manifest
        .spec
        .grid
        .axes
        .iter()
        .map(|a| a.name.clone())
        .collect();
    let csv = csv_text(&names, rows).map_err(|e| SweepError::Output(e.to_string()))?;
    let path = out.join("sweep.csv");
    ::output::write(&path, csv.as_bytes()).map_err(|e| SweepError::Output(e.to_string()))?;
    let mut files = vec!["sweep.csv".to_string()];
    if manifest.shard.is_none() {
        for (stem, fig) in crate::figures::maps(&manifest.spec.grid, rows, &[]) {
            fig.write(out, &stem)
                .map_err(|e| SweepError::Output(format!("figure {stem}: {e}")))?;
            files.push(format!("{stem}.svg"));
            files.push(format!("{stem}.png"));
        }
    }
    manifest.totals = Totals::of(rows);
    manifest.complete = rows.len() == manifest.points_owned;
    manifest.files = files;
    manifest.write(out)
}
