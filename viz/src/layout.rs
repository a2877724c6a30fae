//! Lays a [`Figure`] out as a [`Scene`]: panel grid, axes, ticks, curves, legends.

use crate::font::text_width;
use crate::plot::{Figure, Plot};
use crate::scene::{Anchor, Color, SERIES, Scene, Shape};
use crate::ticks::{Ticks, nice_ticks, tick_labels};

/// A rectangle in pixels.
#[derive(Debug, Clone, Copy)]
struct Rect {
    x: f32,
    y: f32,
    w: f32,
    h: f32,
}

/// The scene of `fig` at `width` × `height` pixels.
pub(crate) fn figure_scene(fig: &Figure, width: u32, height: u32) -> Scene {
    let mut scene = Scene::new(width, height);
    let (cols, rows) = fig.grid();
    let (w, h) = (width as f32, height as f32);
    // Base font size from the cell size, so large renders get large text.
    let title_h0 = if fig.title.is_empty() {
        0.0
    } else {
        h / (rows as f32 * 10.0 + 1.0)
    };
    let cell_w = w / cols as f32;
    let cell_h = (h - title_h0) / rows as f32;
    let fs = (cell_w / 40.0).min(cell_h / 26.0).clamp(7.0, 28.0);
    let title_h = if fig.title.is_empty() {
        0.0
    } else {
        (fs * 2.6).min(title_h0.max(fs * 2.0))
    };
    let cell_h = (h - title_h) / rows as f32;
    if !fig.title.is_empty() {
        let size = fs * 1.35;
        scene.text(
            w / 2.0,
            title_h * 0.5 + size * 0.3,
            size,
            Anchor::Middle,
            &fig.title,
            Color::BLACK,
        );
    }
    for (i, plot) in fig.panels.iter().enumerate() {
        let cell = Rect {
            x: (i % cols) as f32 * cell_w,
            y: title_h + (i / cols) as f32 * cell_h,
            w: cell_w,
            h: cell_h,
        };
        panel(&mut scene, plot, cell, fs);
    }
    scene
}

/// Finite (x, y) extents of a plot's data and reference lines.
fn extents(plot: &Plot) -> ((f64, f64), (f64, f64)) {
    let mut xr = (f64::INFINITY, f64::NEG_INFINITY);
    let mut yr = xr;
    let grow = |r: &mut (f64, f64), v: f64| {
        if v.is_finite() {
            r.0 = r.0.min(v);
            r.1 = r.1.max(v);
        }
    };
    for s in &plot.series {
        for (&x, &y) in s.x.iter().zip(&s.y) {
            if x.is_finite() && y.is_finite() {
                grow(&mut xr, x);
                grow(&mut yr, y);
            }
        }
    }
    plot.hlines.iter().for_each(|(v, _)| grow(&mut yr, *v));
    plot.vlines.iter().for_each(|(v, _)| grow(&mut xr, *v));
    let fix = |r: (f64, f64)| if r.0 <= r.1 { r } else { (0.0, 1.0) };
    // x tight (time axes end where the data ends), y with a 5 % margin.
    let (y0, y1) = fix(yr);
    let pad = 0.05 * (y1 - y0);
    (fix(xr), (y0 - pad, y1 + pad))
}

/// Maps data coordinates into the plot area.
struct Map {
    area: Rect,
    xt: Ticks,
    yt: Ticks,
}

impl Map {
    fn x(&self, v: f64) -> f32 {
        self.area.x + ((v - self.xt.lo) / (self.xt.hi - self.xt.lo)) as f32 * self.area.w
    }
    fn y(&self, v: f64) -> f32 {
        self.area.y + self.area.h
            - ((v - self.yt.lo) / (self.yt.hi - self.yt.lo)) as f32 * self.area.h
    }
}

/// Splits a series into runs of consecutive finite points (non-finite points break the line).
pub(crate) fn finite_runs(x: &[f64], y: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut cur = Vec::new();
    for (&a, &b) in x.iter().zip(y) {
        if a.is_finite() && b.is_finite() {
            cur.push((a, b));
        } else if !cur.is_empty() {
            runs.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        runs.push(cur);
    }
    runs
}

/// How many finite data points of `plot` fall inside the pixel rectangle `r` (edges included).
fn points_inside(plot: &Plot, m: &Map, r: Rect) -> usize {
    let inside = |&(a, b): &(f64, f64)| {
        let (px, py) = (m.x(a), m.y(b));
        px >= r.x && px <= r.x + r.w && py >= r.y && py <= r.y + r.h
    };
    plot.series
        .iter()
        .flat_map(|s| finite_runs(&s.x, &s.y))
        .flatten()
        .filter(inside)
        .count()
}

fn panel(scene: &mut Scene, plot: &Plot, cell: Rect, fs: f32) {
    let ((x0, x1), (y0, y1)) = extents(plot);
    let tick = fs * 0.4;
    let top = cell.y
        + if plot.title.is_empty() {
            fs * 1.0
        } else {
            fs * 2.4
        };
    let bottom = cell.y + cell.h - fs * if plot.x_label.is_empty() { 2.2 } else { 3.6 };
    let y_target = (((bottom - top) / (fs * 3.2)) as usize).clamp(2, 10);
    let yt = nice_ticks(y0, y1, y_target);
    let y_labels = tick_labels(&yt);
    let label_w = y_labels
        .iter()
        .map(|l| text_width(l, fs))
        .fold(0.0, f32::max);
    let left = cell.x + label_w + tick + fs * if plot.y_label.is_empty() { 1.0 } else { 2.4 };
    let right = cell.x + cell.w - fs * 1.5;
    let area = Rect {
        x: left,
        y: top,
        w: (right - left).max(1.0),
        h: (bottom - top).max(1.0),
    };
    let x_target = ((area.w / (fs * 6.0)) as usize).clamp(2, 10);
    let xt = nice_ticks(x0, x1, x_target);
    let x_labels = tick_labels(&xt);
    let m = Map { area, xt, yt };
    let (a_l, a_r, a_t, a_b) = (area.x, area.x + area.w, area.y, area.y + area.h);

    // Grid, ticks and tick labels.
    let thin = (fs / 12.0).max(0.6);
    for (v, l) in m.xt.values.iter().zip(&x_labels) {
        let px = m.x(*v);
        scene.line(vec![(px, a_t), (px, a_b)], Color::GRID, thin, false);
        scene.line(vec![(px, a_b), (px, a_b + tick)], Color::AXIS, thin, false);
        scene.text(
            px,
            a_b + tick + fs * 1.05,
            fs,
            Anchor::Middle,
            l,
            Color::AXIS,
        );
    }
    for (v, l) in m.yt.values.iter().zip(&y_labels) {
        let py = m.y(*v);
        scene.line(vec![(a_l, py), (a_r, py)], Color::GRID, thin, false);
        scene.line(vec![(a_l - tick, py), (a_l, py)], Color::AXIS, thin, false);
        scene.text(
            a_l - tick - fs * 0.3,
            py + fs * 0.3,
            fs,
            Anchor::End,
            l,
            Color::AXIS,
        );
    }

    // Reference lines (dashed) with labels.
    let lw = (fs / 8.0).max(1.0);
    let small = fs * 0.85;
    let crowd = |x: f32, y: f32, w: f32, h: f32| points_inside(plot, &m, Rect { x, y, w, h });
    for (v, label) in &plot.hlines {
        if v.is_finite() {
            let py = m.y(*v);
            scene.line(vec![(a_l, py), (a_r, py)], Color::REF, lw, true);
            // At the right end unless the data is denser there than at the left end.
            let tw = text_width(label, small);
            let at_left = crowd(a_l, py - small * 1.2, tw + fs, small * 1.2)
                < crowd(a_r - tw - fs, py - small * 1.2, tw + fs, small * 1.2);
            let (x, anchor) = if at_left {
                (a_l + fs * 0.3, Anchor::Start)
            } else {
                (a_r - fs * 0.3, Anchor::End)
            };
            scene.text(x, py - fs * 0.35, small, anchor, label, Color::REF);
        }
    }
    for (v, label) in &plot.vlines {
        if v.is_finite() {
            let px = m.x(*v);
            scene.line(vec![(px, a_t), (px, a_b)], Color::REF, lw, true);
            let tw = text_width(label, small);
            let at_bottom = crowd(px, a_b - small * 1.6, tw + fs, small * 1.6)
                < crowd(px, a_t, tw + fs, small * 1.6);
            let y = if at_bottom {
                a_b - small * 0.5
            } else {
                a_t + small * 1.1
            };
            scene.text(px + fs * 0.3, y, small, Anchor::Start, label, Color::REF);
        }
    }

    // Curves.
    for (k, s) in plot.series.iter().enumerate() {
        let color = SERIES[k % SERIES.len()];
        for run in finite_runs(&s.x, &s.y) {
            let pts: Vec<(f32, f32)> = run.iter().map(|&(x, y)| (m.x(x), m.y(y))).collect();
            if pts.len() == 1 {
                scene.shapes.push(Shape::Circle {
                    cx: pts[0].0,
                    cy: pts[0].1,
                    r: lw * 1.5,
                    fill: color,
                });
            } else {
                scene.line(pts, color, lw * 1.3, false);
            }
        }
    }
    if plot
        .series
        .iter()
        .all(|s| finite_runs(&s.x, &s.y).is_empty())
    {
        scene.text(
            a_l + area.w / 2.0,
            a_t + area.h / 2.0,
            fs,
            Anchor::Middle,
            "no data",
            Color::AXIS,
        );
    }

    // Frame, titles, axis labels.
    scene.shapes.push(Shape::Rect {
        x: a_l,
        y: a_t,
        w: area.w,
        h: area.h,
        fill: None,
        stroke: Some(Color::AXIS),
    });
    scene.text(
        a_l + area.w / 2.0,
        cell.y + fs * 1.6,
        fs * 1.1,
        Anchor::Middle,
        &plot.title,
        Color::BLACK,
    );
    scene.text(
        a_l + area.w / 2.0,
        a_b + tick + fs * 2.7,
        fs,
        Anchor::Middle,
        &plot.x_label,
        Color::BLACK,
    );
    if !plot.y_label.is_empty() {
        scene.shapes.push(Shape::Text {
            x: cell.x + fs * 1.3,
            y: a_t + area.h / 2.0,
            size: fs,
            anchor: Anchor::Middle,
            rotated: true,
            color: Color::BLACK,
            text: plot.y_label.clone(),
        });
    }
    if plot.series.len() > 1 {
        legend(scene, plot, &m, fs, lw);
    }
}

/// A boxed legend in the corner of the plot area that hides the fewest data points.
fn legend(scene: &mut Scene, plot: &Plot, m: &Map, fs: f32, lw: f32) {
    let size = fs * 0.9;
    let row = size * 1.4;
    let swatch = fs * 1.8;
    let text_w = plot
        .series
        .iter()
        .map(|s| text_width(&s.name, size))
        .fold(0.0, f32::max);
    let w = swatch + text_w + fs * 1.2;
    let h = row * plot.series.len() as f32 + fs * 0.4;
    let area = m.area;
    let (left, right) = (area.x + fs * 0.4, area.x + area.w - w - fs * 0.4);
    let (top, bottom) = (area.y + fs * 0.4, area.y + area.h - h - fs * 0.4);
    let hidden = |x: f32, y: f32| points_inside(plot, m, Rect { x, y, w, h });
    let corners = [(right, top), (left, top), (right, bottom), (left, bottom)];
    let (x, y) = corners
        .into_iter()
        .min_by_key(|&(x, y)| hidden(x, y))
        .unwrap_or((right, top));
    scene.shapes.push(Shape::Rect {
        x,
        y,
        w,
        h,
        fill: Some(Color::WHITE),
        stroke: Some(Color::GRID),
    });
    for (k, s) in plot.series.iter().enumerate() {
        let cy = y + fs * 0.2 + row * (k as f32 + 0.5);
        let color = SERIES[k % SERIES.len()];
        scene.line(
            vec![(x + fs * 0.4, cy), (x + fs * 0.4 + swatch - fs * 0.5, cy)],
            color,
            lw * 1.3,
            false,
        );
        scene.text(
            x + swatch + fs * 0.3,
            cy + size * 0.3,
            size,
            Anchor::Start,
            &s.name,
            Color::BLACK,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nan_breaks_runs() {
        let x = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let y = [0.0, 1.0, f64::NAN, 3.0, 4.0, f64::INFINITY, 6.0];
        let runs = finite_runs(&x, &y);
        assert_eq!(runs.len(), 3);
        assert_eq!(runs[0], vec![(0.0, 0.0), (1.0, 1.0)]);
        assert_eq!(runs[1], vec![(3.0, 3.0), (4.0, 4.0)]);
        assert_eq!(runs[2], vec![(6.0, 6.0)]);
        assert!(finite_runs(&[f64::NAN], &[1.0]).is_empty());
    }
}
