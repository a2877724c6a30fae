//! Figure data: series, panels (plots) and a grid of panels, plus the output entry points.

use crate::error::{VizError, invalid};

/// One named curve: `y[i]` against `x[i]`. Non-finite points (NaN, ±∞) break the line.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend name.
    pub name: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates, same length as `x`.
    pub y: Vec<f64>,
}

impl Series {
    /// A series from its name and points.
    pub fn new(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self {
            name: name.into(),
            x,
            y,
        }
    }

    /// A series `y = f(x)` sampled at the given abscissae.
    pub fn from_fn(name: impl Into<String>, x: &[f64], f: impl Fn(f64) -> f64) -> Self {
        Self::new(name, x.to_vec(), x.iter().map(|&t| f(t)).collect())
    }
}

/// One panel: axes with labels, curves, and dashed reference lines.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Plot {
    /// Panel title (above the axes).
    pub title: String,
    /// Label under the horizontal axis.
    pub x_label: String,
    /// Label beside the vertical axis.
    pub y_label: String,
    /// The curves; a legend is drawn when there is more than one.
    pub series: Vec<Series>,
    /// Dashed horizontal lines `y = value` with a label (e.g. constraint bounds).
    pub hlines: Vec<(f64, String)>,
    /// Dashed vertical lines `x = value` with a label (e.g. phase switches).
    pub vlines: Vec<(f64, String)>,
}

impl Plot {
    /// An empty panel with title and axis labels.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Self::default()
        }
    }

    /// Adds a series (builder style).
    pub fn with_series(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }

    /// Adds a dashed horizontal line (builder style).
    pub fn with_hline(mut self, y: f64, label: impl Into<String>) -> Self {
        self.hlines.push((y, label.into()));
        self
    }

    /// Adds a dashed vertical line (builder style).
    pub fn with_vline(mut self, x: f64, label: impl Into<String>) -> Self {
        self.vlines.push((x, label.into()));
        self
    }

    /// Checks that every series has `x.len() == y.len()`.
    pub fn validate(&self) -> Result<(), VizError> {
        for s in &self.series {
            if s.x.len() != s.y.len() {
                return Err(invalid(format!(
                    "series '{}' in plot '{}' has {} x values but {} y values",
                    s.name,
                    self.title,
                    s.x.len(),
                    s.y.len()
                )));
            }
        }
        Ok(())
    }
}

/// A grid of panels, filled row by row, `columns` wide, with an overall title.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Figure {
    /// Figure title (top, centred); empty for none.
    pub title: String,
    /// The panels, row-major.
    pub panels: Vec<Plot>,
    /// Panels per row (0 is treated as 1).
    pub columns: usize,
}

/// Default pixel size of one panel cell.
const CELL_W: u32 = 480;
const CELL_H: u32 = 340;

impl Figure {
    /// A figure with the given title, panels and number of columns.
    pub fn new(title: impl Into<String>, panels: Vec<Plot>, columns: usize) -> Self {
        Self {
            title: title.into(),
            panels,
            columns,
        }
    }

    /// Number of (columns, rows) of the panel grid.
    pub fn grid(&self) -> (usize, usize) {
        let cols = self.columns.max(1).min(self.panels.len().max(1));
        let rows = self.panels.len().div_ceil(cols).max(1);
        (cols, rows)
    }

    /// Natural size in pixels (of the SVG, and the PNG size callers use by default).
    pub fn default_size(&self) -> (u32, u32) {
        let (cols, rows) = self.grid();
        let title = if self.title.is_empty() { 0 } else { 36 };
        (cols as u32 * CELL_W, rows as u32 * CELL_H + title)
    }

    /// Checks every panel (see [`Plot::validate`]).
    pub fn validate(&self) -> Result<(), VizError> {
        self.panels.iter().try_for_each(Plot::validate)
    }
}

/// Rejects degenerate or huge raster sizes.
pub(crate) fn check_size(width: u32, height: u32) -> Result<(), VizError> {
    const MAX: u32 = 8192;
    if !(16..=MAX).contains(&width) || !(16..=MAX).contains(&height) {
        return Err(invalid(format!(
            "image size {width}x{height} out of range (16..={MAX} per side)"
        )));
    }
    Ok(())
}
