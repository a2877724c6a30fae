//! Figures and animations for flatwalk (issue 4, outputs), in pure Rust.
//!
//! * [`Figure`] — a grid of [`Plot`] panels of [`Series`], with 1-2-5 ticks, legends, and
//!   dashed reference lines; written as SVG ([`Figure::to_svg`]) and PNG
//!   ([`Figure::to_png`], rasterised with tiny-skia and a built-in stroke font, so no
//!   system fonts are needed).
//! * [`animate_gif`] — a stick figure (any number of links, mass dots and feet) walking
//!   over a ticked ground line (GIF bytes).
//! * [`Heatmap`] — one coloured cell per point of a 2-D grid, colour bar or legend, marks.
//!
//! Everything returns bytes or text; nothing here writes files (the
//! `output` crate does, atomically).
//!
//! ```
//! use viz::{Figure, Plot, Series};
//! let t: Vec<f64> = (0..50).map(|i| i as f64 * 0.01).collect();
//! let q1 = Series::from_fn("q1", &t, |t| 0.3 - t);
//! let fig = Figure::new("stage 1", vec![Plot::new("q1", "t", "q1").with_series(q1)], 1);
//! assert!(fig.to_svg().starts_with("<svg"));
//! let png = fig.to_png(320, 240).unwrap();
//! assert_eq!(&png[1..4], b"PNG");
//! ```
#![warn(missing_docs)]

mod animation;
mod error;
mod font;
mod heatmap;
mod layout;
mod palette;
mod plot;
mod raster;
mod render;
mod scene;
mod svg;
pub mod ticks;

pub use animation::{AnimationOptions, Camera, Part, StickFrame, StickSegment, animate_gif};
pub use error::VizError;
pub use heatmap::{ColorScale, Heatmap};
pub use plot::{Figure, Plot, Series};
