//! Solution-space sweeps (issue 9): plan a gait at every point of a grid of
//! model parameters and plan settings, warm-started along a fixed
//! continuation order, in parallel, resumable, in deterministic shards.
//!
//! ```text
//! --vary NAME=START:STOP:COUNT …  ──▶ Grid (Cartesian product, row-major)
//!   ──▶ Schedule: chains along the last axis from a root column (cold);
//!       each point warm-starts from its neighbour nearer the root
//!   ──▶ run: rayon pool; point ▶ run_point (the one planner call) ▶
//!       stability (Floquet multipliers of its verified stages) ▶
//!       points/NNNN/{stageK.csv,stageK.json,point.json} (atomic folder)
//!   ──▶ sweep.csv, sweep.json, maps (heatmaps / line plots)
//! ```
//! Everything a point computes depends only on the spec and its
//! predecessor's seed, so results do not depend on completion order, on
//! `--jobs`, on resuming or on `--shard` (a shard also plans the ancestors
//! of its points that another shard owns).
#![warn(missing_docs)]

pub mod error;
pub mod figures;
pub mod grid;
pub mod merge;
pub mod order;
pub mod output;
pub mod point;
pub mod progress;
pub mod row;
pub mod run;
pub mod spec;
pub mod stability;
pub mod store;
pub mod target;

pub use error::SweepError;
pub use grid::{Axis, Grid};
pub use merge::merge;
pub use order::{Schedule, Shard};
pub use output::{Manifest, Provenance, Totals};
pub use point::{PointResult, Seed, Start, run_point};
pub use row::Row;
pub use run::{Observer, Quiet, RunOptions, Summary, run};
pub use spec::Spec;
pub use stability::PointStability;
pub use target::Target;
