//! Heatmaps over a 2-D grid of points (sweep maps): one filled cell per
//! point, a colour bar (continuous values, optionally logarithmic) or a
//! legend (categories), and labelled marks. Written through the same scene,
//! SVG, raster and atomic-write plumbing as [`crate::Figure`].

use crate::error::{VizError, invalid};
use crate::font::text_width;
use crate::scene::{Anchor, Color, Scene, Shape};
use crate::ticks::{nice_ticks, tick_labels};

/// How cell values become colours.
#[derive(Debug, Clone, PartialEq)]
pub enum ColorScale {
    /// Values on a blue–green–yellow ramp between their finite min and max,
    /// with a labelled colour bar; `log`: on `log10` of the value (values
    /// ≤ 0 count as missing).
    Continuous {
        /// Colour-bar label.
        label: String,
        /// Logarithmic.
        log: bool,
    },
    /// Value `k` (a whole number) is category `k`: `(name, [r, g, b])`.
    Categories(Vec<(String, [u8; 3])>),
}

/// A heatmap: `values[i * y.len() + j]` is the cell at `(x[i], y[j])`.
/// Non-finite values (and out-of-range categories) are drawn light grey.
#[derive(Debug, Clone, PartialEq)]
pub struct Heatmap {
    /// Title above the map.
    pub title: String,
    /// Horizontal axis label.
    pub x_label: String,
    /// Vertical axis label.
    pub y_label: String,
    /// Cell centres along x (strictly monotone).
    pub x: Vec<f64>,
    /// Cell centres along y (strictly monotone).
    pub y: Vec<f64>,
    /// Cell values, x-major.
    pub values: Vec<f64>,
    /// Colouring.
    pub scale: ColorScale,
    /// Marked points `(x, y, label)`.
    pub marks: Vec<(f64, f64, String)>,
}

const MISSING: Color = Color(215, 215, 215);
/// Ramp anchors (dark blue → teal → green → yellow).
const RAMP: [Color; 5] = [
    Color(48, 18, 120),
    Color(40, 90, 160),
    Color(30, 150, 140),
    Color(110, 200, 80),
    Color(250, 230, 40),
];

fn ramp(t: f64) -> Color {
    let t = t.clamp(0.0, 1.0) * (RAMP.len() - 1) as f64;
    let i = (t.floor() as usize).min(RAMP.len() - 2);
    let f = t - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    let (a, b) = (RAMP[i], RAMP[i + 1]);
    Color(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Cell edges from centres: midpoints, the ends half a step out.
fn edges(c: &[f64]) -> Vec<f64> {
    match c.len() {
        0 => vec![0.0, 1.0],
        1 => {
            let d = if c[0] == 0.0 { 0.5 } else { 0.05 * c[0].abs() };
            vec![c[0] - d, c[0] + d]
        }
        n => {
            let mut e = vec![c[0] - 0.5 * (c[1] - c[0])];
            e.extend(c.windows(2).map(|w| 0.5 * (w[0] + w[1])));
            e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
            e
        }
    }
}

impl Heatmap {
    /// Checks sizes, monotone centres and categories.
    pub fn validate(&self) -> Result<(), VizError> {
        if self.x.is_empty() || self.y.is_empty() {
            return Err(invalid(format!("heatmap '{}' has no cells", self.title)));
        }
        if self.values.len() != self.x.len() * self.y.len() {
            return Err(invalid(format!(
                "heatmap '{}': {} values for {} x {} cells",
                self.title,
                self.values.len(),
                self.x.len(),
                self.y.len()
            )));
        }
        let mono = |c: &[f64]| {
            c.iter().all(|v| v.is_finite())
                && (c.windows(2).all(|w| w[1] > w[0]) || c.windows(2).all(|w| w[1] < w[0]))
        };
        if !mono(&self.x) || !mono(&self.y) {
            return Err(invalid(format!(
                "heatmap '{}': cell centres must be finite and strictly monotone",
                self.title
            )));
        }
        Ok(())
    }

    /// The colour of value `v`, given the finite range `(lo, hi)` of the scale.
    fn color(&self, v: f64, range: (f64, f64)) -> Color {
        match &self.scale {
            ColorScale::Categories(cats) => {
                if v.is_finite() && v >= 0.0 && v.fract() == 0.0 {
                    cats.get(v as usize)
                        .map_or(MISSING, |(_, c)| Color(c[0], c[1], c[2]))
                } else {
                    MISSING
                }
            }
            ColorScale::Continuous { log, .. } => match self.scaled(v, *log) {
                Some(s) if range.1 > range.0 => ramp((s - range.0) / (range.1 - range.0)),
                Some(_) => ramp(0.5),
                None => MISSING,
            },
        }
    }

    fn scaled(&self, v: f64, log: bool) -> Option<f64> {
        let s = if log { v.log10() } else { v };
        (v.is_finite() && s.is_finite()).then_some(s)
    }

    /// Finite range of the (scaled) values.
    fn range(&self) -> (f64, f64) {
        let log = matches!(self.scale, ColorScale::Continuous { log: true, .. });
        self.values
            .iter()
            .filter_map(|&v| self.scaled(v, log))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), s| {
                (a.min(s), b.max(s))
            })
    }

    fn scene(&self, width: u32, height: u32) -> Scene {
        let mut sc = Scene::new(width, height);
        let (w, h) = (width as f32, height as f32);
        let fs = (w / 48.0).min(h / 34.0).clamp(7.0, 28.0);
        let thin = (fs / 12.0).max(0.6);
        let (ex, ey) = (edges(&self.x), edges(&self.y));
        let span = |e: &[f64]| (e[0].min(e[e.len() - 1]), e[0].max(e[e.len() - 1]));
        let ((x0, x1), (y0, y1)) = (span(&ex), span(&ey));
        let yt = nice_ticks(y0, y1, 6);
        let y_labels = tick_labels(&yt);
        let label_w = y_labels
            .iter()
            .map(|l| text_width(l, fs))
            .fold(0.0, f32::max);
        // Right-hand key: colour bar or legend.
        let key_w = match &self.scale {
            ColorScale::Categories(c) => {
                c.iter().map(|(n, _)| text_width(n, fs)).fold(0.0, f32::max) + fs * 3.0
            }
            ColorScale::Continuous { .. } => fs * 7.0,
        };
        let left = label_w + fs * 3.2;
        let top = fs * 3.0;
        let right = w - key_w - fs * 1.5;
        let bottom = h - fs * 3.8;
        let (aw, ah) = ((right - left).max(1.0), (bottom - top).max(1.0));
        let xt = nice_ticks(x0, x1, ((aw / (fs * 6.0)) as usize).clamp(2, 8));
        let px = |v: f64| left + ((v - x0) / (x1 - x0)) as f32 * aw;
        let py = |v: f64| bottom - ((v - y0) / (y1 - y0)) as f32 * ah;
        sc.text(
            w / 2.0,
            fs * 1.8,
            fs * 1.25,
            Anchor::Middle,
            &self.title,
            Color::BLACK,
        );
        // Cells (stroked in their own colour so no hairline gaps show).
        let range = self.range();
        let ny = self.y.len();
        for i in 0..self.x.len() {
            for j in 0..ny {
                let c = self.color(self.values[i * ny + j], range);
                let (xa, xb) = (px(ex[i]), px(ex[i + 1]));
                let (ya, yb) = (py(ey[j]), py(ey[j + 1]));
                sc.shapes.push(Shape::Rect {
                    x: xa.min(xb),
                    y: ya.min(yb),
                    w: (xb - xa).abs(),
                    h: (yb - ya).abs(),
                    fill: Some(c),
                    stroke: Some(c),
                });
            }
        }
        sc.shapes.push(Shape::Rect {
            x: left,
            y: top,
            w: aw,
            h: ah,
            fill: None,
            stroke: Some(Color::AXIS),
        });
        let tick = fs * 0.4;
        for (v, l) in xt.values.iter().zip(tick_labels(&xt)) {
            let x = px(*v);
            sc.line(
                vec![(x, bottom), (x, bottom + tick)],
                Color::AXIS,
                thin,
                false,
            );
            sc.text(
                x,
                bottom + tick + fs * 1.05,
                fs,
                Anchor::Middle,
                &l,
                Color::AXIS,
            );
        }
        for (v, l) in yt.values.iter().zip(&y_labels) {
            let y = py(*v);
            sc.line(vec![(left - tick, y), (left, y)], Color::AXIS, thin, false);
            sc.text(
                left - tick - fs * 0.3,
                y + fs * 0.3,
                fs,
                Anchor::End,
                l,
                Color::AXIS,
            );
        }
        sc.text(
            left + aw / 2.0,
            h - fs * 0.8,
            fs,
            Anchor::Middle,
            &self.x_label,
            Color::BLACK,
        );
        sc.shapes.push(Shape::Text {
            x: fs * 1.2,
            y: top + ah / 2.0,
            size: fs,
            anchor: Anchor::Middle,
            rotated: true,
            color: Color::BLACK,
            text: self.y_label.clone(),
        });
        // Marks: white-ringed black dot and a label.
        for (mx, my, label) in &self.marks {
            if !(mx.is_finite() && my.is_finite()) {
                continue;
            }
            let (cx, cy) = (px(*mx), py(*my));
            sc.shapes.push(Shape::Circle {
                cx,
                cy,
                r: fs * 0.55,
                fill: Color::WHITE,
            });
            sc.shapes.push(Shape::Circle {
                cx,
                cy,
                r: fs * 0.35,
                fill: Color::BLACK,
            });
            let tw = text_width(label, fs);
            let (tx, anchor) = if cx + fs + tw < right {
                (cx + fs * 0.8, Anchor::Start)
            } else {
                (cx - fs * 0.8, Anchor::End)
            };
            sc.text(tx, cy - fs * 0.6, fs, anchor, label, Color::BLACK);
        }
        self.key(&mut sc, right + fs * 1.5, top, ah, fs, range);
        sc
    }

    fn key(&self, sc: &mut Scene, x: f32, top: f32, ah: f32, fs: f32, range: (f64, f64)) {
        match &self.scale {
            ColorScale::Categories(cats) => {
                for (k, (name, c)) in cats.iter().enumerate() {
                    let y = top + k as f32 * fs * 1.8;
                    sc.shapes.push(Shape::Rect {
                        x,
                        y,
                        w: fs,
                        h: fs,
                        fill: Some(Color(c[0], c[1], c[2])),
                        stroke: Some(Color::AXIS),
                    });
                    sc.text(
                        x + fs * 1.5,
                        y + fs * 0.85,
                        fs,
                        Anchor::Start,
                        name,
                        Color::AXIS,
                    );
                }
            }
            ColorScale::Continuous { label, log } => {
                let bw = fs * 1.2;
                let n = 48;
                for k in 0..n {
                    let t = k as f64 / (n - 1) as f64;
                    let y = top + ah * (1.0 - (k + 1) as f32 / n as f32);
                    sc.shapes.push(Shape::Rect {
                        x,
                        y,
                        w: bw,
                        h: ah / n as f32 + 0.5,
                        fill: Some(ramp(t)),
                        stroke: None,
                    });
                }
                sc.shapes.push(Shape::Rect {
                    x,
                    y: top,
                    w: bw,
                    h: ah,
                    fill: None,
                    stroke: Some(Color::AXIS),
                });
                if range.0.is_finite() && range.1 >= range.0 {
                    let t = nice_ticks(range.0, range.1, 5);
                    for (v, l) in t.values.iter().zip(tick_labels(&t)) {
                        let f = if range.1 > range.0 {
                            ((v - range.0) / (range.1 - range.0)) as f32
                        } else {
                            0.5
                        };
                        let y = top + ah * (1.0 - f);
                        // Log scale: the value itself, 3 significant digits.
                        let l = if *log {
                            format!("{:.2e}", 10f64.powf(*v))
                        } else {
                            l
                        };
                        sc.text(
                            x + bw + fs * 0.4,
                            y + fs * 0.3,
                            fs * 0.85,
                            Anchor::Start,
                            &l,
                            Color::AXIS,
                        );
                    }
                }
                sc.text(
                    x,
                    top - fs * 0.6,
                    fs * 0.85,
                    Anchor::Start,
                    label,
                    Color::AXIS,
                );
            }
        }
    }

    /// Default pixel size.
    pub fn default_size(&self) -> (u32, u32) {
        (720, 540)
    }

    /// The map as an SVG document at its default size.
    pub fn to_svg(&self) -> String {
        let (w, h) = self.default_size();
        crate::svg::render(&self.scene(w, h))
    }

    /// The map as a PNG of `width` × `height` pixels.
    pub fn to_png(&self, width: u32, height: u32) -> Result<Vec<u8>, VizError> {
        self.validate()?;
        crate::plot::check_size(width, height)?;
        crate::raster::encode_png(&crate::raster::rasterise(&self.scene(width, height))?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map(scale: ColorScale, values: Vec<f64>) -> Heatmap {
        Heatmap {
            title: "t".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            x: vec![0.0, 1.0, 2.0],
            y: vec![-1.0, -2.0],
            values,
            scale,
            marks: vec![(1.0, -1.5, "here".into())],
        }
    }

    #[test]
    fn edges_bracket_the_centres() {
        assert_eq!(edges(&[0.0, 1.0, 3.0]), vec![-0.5, 0.5, 2.0, 4.0]);
        assert_eq!(edges(&[2.0]), vec![1.9, 2.1]);
    }

    #[test]
    fn ramp_ends_and_colours_follow_values() {
        assert_eq!(ramp(0.0), RAMP[0]);
        assert_eq!(ramp(1.0), RAMP[4]);
        let m = map(
            ColorScale::Continuous {
                label: "v".into(),
                log: true,
            },
            vec![1.0, 10.0, 100.0, f64::NAN, -1.0, 1.0],
        );
        let r = m.range();
        assert_eq!(r, (0.0, 2.0));
        assert_eq!(m.color(100.0, r), RAMP[4]);
        assert_eq!(m.color(f64::NAN, r), MISSING);
        assert_eq!(m.color(-1.0, r), MISSING);
        let c = map(
            ColorScale::Categories(vec![
                ("no".into(), [200, 0, 0]),
                ("yes".into(), [0, 150, 0]),
            ]),
            vec![0.0; 6],
        );
        assert_eq!(c.color(1.0, (0.0, 0.0)), Color(0, 150, 0));
        assert_eq!(c.color(2.0, (0.0, 0.0)), MISSING);
    }

    #[test]
    fn renders_svg_and_png_and_rejects_bad_sizes() {
        let m = map(
            ColorScale::Categories(vec![
                ("no".into(), [200, 0, 0]),
                ("yes".into(), [0, 150, 0]),
            ]),
            vec![0.0, 1.0, 1.0, 0.0, 1.0, 1.0],
        );
        let svg = m.to_svg();
        assert!(
            svg.starts_with("<svg") && svg.contains("here"),
            "{}",
            &svg[..80]
        );
        let png = m.to_png(200, 150).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        let mut bad = m.clone();
        bad.values.pop();
        assert!(
            bad.to_png(200, 150)
                .unwrap_err()
                .to_string()
                .contains("5 values")
        );
        bad = m.clone();
        bad.x = vec![0.0, 0.0, 1.0];
        assert!(bad.validate().is_err());
    }
}
