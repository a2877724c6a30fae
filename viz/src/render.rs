//! Rendering a [`Figure`]: layout into a scene, then SVG or PNG. Kept apart
//! from `plot.rs` (the data) so that the layout depends on the data and the
//! rendering on both, never in a circle.

use crate::error::VizError;
use crate::plot::{Figure, check_size};

impl Figure {
    /// The figure as a standalone SVG document at its default size. Series with mismatched
    /// lengths are truncated to the shorter length (use [`Figure::validate`] to reject them).
    pub fn to_svg(&self) -> String {
        let (w, h) = self.default_size();
        crate::svg::render(&crate::layout::figure_scene(self, w, h))
    }

    /// The figure rasterised to a PNG of `width` × `height` pixels (16..=8192 each).
    pub fn to_png(&self, width: u32, height: u32) -> Result<Vec<u8>, VizError> {
        self.validate()?;
        check_size(width, height)?;
        let scene = crate::layout::figure_scene(self, width, height);
        crate::raster::encode_png(&crate::raster::rasterise(&scene)?)
    }
}
