//! The files flatwalk writes, from the typed `Serialize` results of its
//! libraries (the libraries write none of them): per plan stage
//! `stageK.csv` (dense samples, through the csv crate), `stageK.json`
//! ([`planner::report::StageReport`] through serde, plus what the caller
//! adds, e.g. Floquet multipliers), the report-style figures (`stageK_q`,
//! `_dq`, `_y`, `_hN`, `_u`; SVG + PNG) and `walk.gif`; per collocation
//! stage `collocationK.{csv,json}` and its figures ([`collocation`]); the
//! stage tables of both ([`table()`], [`collocation_table`]); every file written
//! atomically through tempfile ([`atomic`]). Used by the CLI (`flatwalk
//! plan`) and by the sweep's point folders, so both write the same bytes.
#![warn(missing_docs)]

pub mod atomic;
pub mod collocation;
pub mod figures;
pub mod stage;
pub mod table;
pub mod walk;

pub use atomic::{Drawing, write, write_figure};
pub use stage::{Extra, write_stage};
pub use table::{collocation_table, table};
pub use walk::{
    FigureDrawer, collocation_frames, trajectory_frames, walk_frames, write_animation,
    write_collocation_animation,
};

use std::path::PathBuf;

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
    /// A gait that cannot be drawn (it does not fit the model, or has no samples).
    #[error("drawing the gait: {0}")]
    Gait(String),
    /// A table or document could not be encoded.
    #[error("encoding {what}: {reason}")]
    Encode {
        /// The file.
        what: String,
        /// The cause.
        reason: String,
    },
}
