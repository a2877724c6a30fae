//! Raster back end: a [`Scene`] painted with tiny-skia (text with the built-in stroke font).

use tiny_skia::{
    FillRule, LineCap, LineJoin, Paint, PathBuilder, Pixmap, Stroke, StrokeDash, Transform,
};

use crate::error::{VizError, invalid};
use crate::font::{layout_text, stroke_width};
use crate::scene::{Color, Scene, Shape};

fn paint(c: Color) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color_rgba8(c.0, c.1, c.2, 255);
    p.anti_alias = true;
    p
}

fn stroke(width: f32, dashed: bool) -> Stroke {
    Stroke {
        width,
        line_cap: if dashed {
            LineCap::Butt
        } else {
            LineCap::Round
        },
        line_join: LineJoin::Round,
        dash: if dashed {
            StrokeDash::new(vec![width * 4.0, width * 3.0], 0.0)
        } else {
            None
        },
        ..Stroke::default()
    }
}

/// Strokes a polyline; a single point becomes a dot of diameter `width`.
fn polyline(pm: &mut Pixmap, pts: &[(f32, f32)], color: Color, width: f32, dashed: bool) {
    let path = match pts {
        [] => return,
        [p] => PathBuilder::from_circle(p.0, p.1, width * 0.75),
        _ => {
            let mut pb = PathBuilder::new();
            pb.move_to(pts[0].0, pts[0].1);
            pts[1..].iter().for_each(|p| pb.line_to(p.0, p.1));
            pb.finish()
        }
    };
    let Some(path) = path else { return };
    if pts.len() == 1 {
        pm.fill_path(
            &path,
            &paint(color),
            FillRule::Winding,
            Transform::identity(),
            None,
        );
    } else {
        pm.stroke_path(
            &path,
            &paint(color),
            &stroke(width, dashed),
            Transform::identity(),
            None,
        );
    }
}

/// Paints the scene into a new pixmap.
pub(crate) fn rasterise(scene: &Scene) -> Result<Pixmap, VizError> {
    let mut pm = Pixmap::new(scene.width, scene.height).ok_or_else(|| {
        invalid(format!(
            "cannot allocate a {}x{} image",
            scene.width, scene.height
        ))
    })?;
    let bg = scene.background;
    pm.fill(tiny_skia::Color::from_rgba8(bg.0, bg.1, bg.2, 255));
    for shape in &scene.shapes {
        match shape {
            Shape::Line {
                pts,
                color,
                width,
                dashed,
            } => polyline(&mut pm, pts, *color, *width, *dashed),
            Shape::Rect {
                x,
                y,
                w,
                h,
                fill,
                stroke: edge,
            } => {
                let Some(rect) = tiny_skia::Rect::from_xywh(*x, *y, w.max(0.01), h.max(0.01))
                else {
                    continue;
                };
                if let Some(c) = fill {
                    pm.fill_rect(rect, &paint(*c), Transform::identity(), None);
                }
                if let Some(c) = edge {
                    let path = PathBuilder::from_rect(rect);
                    pm.stroke_path(
                        &path,
                        &paint(*c),
                        &stroke(1.0, false),
                        Transform::identity(),
                        None,
                    );
                }
            }
            Shape::Circle { cx, cy, r, fill } => {
                if let Some(path) = PathBuilder::from_circle(*cx, *cy, *r) {
                    pm.fill_path(
                        &path,
                        &paint(*fill),
                        FillRule::Winding,
                        Transform::identity(),
                        None,
                    );
                }
            }
            Shape::Text {
                x,
                y,
                size,
                anchor,
                rotated,
                color,
                text,
            } => {
                let w = stroke_width(*size);
                for s in layout_text(text, *x, *y, *size, *anchor, *rotated) {
                    polyline(&mut pm, &s, *color, w, false);
                }
            }
        }
    }
    Ok(pm)
}

/// PNG bytes of a pixmap.
pub(crate) fn encode_png(pm: &Pixmap) -> Result<Vec<u8>, VizError> {
    pm.encode_png().map_err(|e| VizError::Encode(e.to_string()))
}
