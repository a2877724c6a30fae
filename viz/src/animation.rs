//! Stick-figure walking animation as an animated GIF with a fixed small palette.

use std::collections::HashMap;

use crate::error::{VizError, invalid};
use crate::palette::{palette, quantise};
use crate::raster::rasterise;
use crate::scene::{Anchor, Color, Scene, Shape};
use crate::ticks::{format_tick, nice_step};

/// One instant of the biped in world coordinates (x forward, z up, ground at z = 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StickFrame {
    /// Time in seconds.
    pub t: f64,
    /// Stance foot (x, z).
    pub stance_foot: [f64; 2],
    /// Hip (x, z).
    pub hip: [f64; 2],
    /// Swing foot (x, z).
    pub swing_foot: [f64; 2],
}

/// How the view window is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Camera {
    /// One fixed window containing every frame.
    FitAll,
    /// The window follows the hip horizontally; `width` is the visible width in metres
    /// (`0.0` = automatic: as wide as the height fit allows).
    FollowHip {
        /// Visible width in metres, or 0 for automatic.
        width: f64,
    },
}

/// Settings of [`animate_gif`].
#[derive(Debug, Clone, PartialEq)]
pub struct AnimationOptions {
    /// Image width in pixels (16..=2048).
    pub width: u32,
    /// Image height in pixels (16..=2048).
    pub height: u32,
    /// Frames per second of the GIF (1..=50).
    pub fps: u32,
    /// Playback speed: 1 is real time, 0.5 is slow motion. Used when `resample` is set.
    pub speed: f64,
    /// Resample the input by time (`t`) at `fps / speed`, holding the latest input frame;
    /// otherwise every input frame becomes one GIF frame.
    pub resample: bool,
    /// View window.
    pub camera: Camera,
    /// Caption drawn at the top (may be empty).
    pub title: String,
    /// Upper bound on the number of GIF frames (an error beyond it, never silent truncation).
    pub max_frames: usize,
}

impl Default for AnimationOptions {
    fn default() -> Self {
        Self {
            width: 480,
            height: 300,
            fps: 25,
            speed: 1.0,
            resample: true,
            camera: Camera::FollowHip { width: 0.0 },
            title: String::new(),
            max_frames: 1500,
        }
    }
}

impl AnimationOptions {
    /// Checks ranges of all settings.
    pub fn validate(&self) -> Result<(), VizError> {
        if !(16..=2048).contains(&self.width) || !(16..=2048).contains(&self.height) {
            return Err(invalid(format!(
                "GIF size {}x{} out of 16..=2048",
                self.width, self.height
            )));
        }
        if !(1..=50).contains(&self.fps) {
            return Err(invalid(format!("fps {} out of 1..=50", self.fps)));
        }
        if !(self.speed.is_finite() && self.speed > 0.0) {
            return Err(invalid(format!(
                "speed must be positive, got {}",
                self.speed
            )));
        }
        if let Camera::FollowHip { width } = self.camera
            && !(width.is_finite() && width >= 0.0)
        {
            return Err(invalid(format!("camera width must be >= 0, got {width}")));
        }
        if self.max_frames == 0 {
            return Err(invalid("max_frames must be at least 1"));
        }
        Ok(())
    }
}

const GROUND: Color = Color(228, 224, 214);
const STANCE: Color = Color(31, 90, 180);
const SWING: Color = Color(210, 60, 40);
const INK: Color = Color(40, 40, 40);

/// Input frame indices shown in the GIF, in order.
fn schedule(frames: &[StickFrame], opts: &AnimationOptions) -> Result<Vec<usize>, VizError> {
    let idx: Vec<usize> = if opts.resample && frames.len() > 1 {
        let (t0, t1) = (frames[0].t, frames[frames.len() - 1].t);
        let dt = opts.speed / f64::from(opts.fps);
        let n = ((t1 - t0) / dt + 1e-9).floor() as usize + 1;
        if n > opts.max_frames {
            return Err(invalid(format!(
                "{n} GIF frames needed for {:.3} s at {} fps (max_frames = {})",
                t1 - t0,
                opts.fps,
                opts.max_frames
            )));
        }
        (0..n)
            .map(|k| {
                let t = t0 + k as f64 * dt;
                frames
                    .partition_point(|f| f.t <= t + 1e-12)
                    .saturating_sub(1)
            })
            .collect()
    } else {
        (0..frames.len()).collect()
    };
    if idx.len() > opts.max_frames {
        return Err(invalid(format!(
            "{} frames exceed max_frames = {}",
            idx.len(),
            opts.max_frames
        )));
    }
    Ok(idx)
}

fn check_frames(frames: &[StickFrame]) -> Result<(), VizError> {
    if frames.is_empty() {
        return Err(invalid("no frames to animate"));
    }
    for (i, f) in frames.iter().enumerate() {
        let vals = [
            f.t,
            f.stance_foot[0],
            f.stance_foot[1],
            f.hip[0],
            f.hip[1],
            f.swing_foot[0],
            f.swing_foot[1],
        ];
        if vals.iter().any(|v| !v.is_finite()) {
            return Err(invalid(format!(
                "frame {i} (t = {}) has a position that is not a finite number",
                f.t
            )));
        }
        if i > 0 && f.t < frames[i - 1].t {
            return Err(invalid(format!(
                "frame times decrease at frame {i} ({} < {})",
                f.t,
                frames[i - 1].t
            )));
        }
    }
    Ok(())
}

/// World window: vertical range, pixel scale and per-frame horizontal centre.
struct View {
    z_lo: f64,
    scale: f64,
    fixed_cx: Option<f64>,
}

fn view(frames: &[StickFrame], opts: &AnimationOptions) -> View {
    let pts = || {
        frames
            .iter()
            .flat_map(|f| [f.stance_foot, f.hip, f.swing_foot])
    };
    let leg = frames
        .iter()
        .flat_map(|f| {
            [f.stance_foot, f.swing_foot].map(|p| (p[0] - f.hip[0]).hypot(p[1] - f.hip[1]))
        })
        .fold(0.0, f64::max);
    let leg = if leg > 1e-9 { leg } else { 1.0 };
    let z_hi = pts().map(|p| p[1]).fold(0.0, f64::max) + 0.35 * leg;
    let z_lo = pts().map(|p| p[1]).fold(0.0, f64::min) - 0.3 * leg;
    let (w, h) = (f64::from(opts.width), f64::from(opts.height));
    let fit_h = h / (z_hi - z_lo);
    match opts.camera {
        Camera::FitAll => {
            let x_lo = pts().map(|p| p[0]).fold(f64::INFINITY, f64::min) - 0.3 * leg;
            let x_hi = pts().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max) + 0.3 * leg;
            let scale = fit_h.min(w / (x_hi - x_lo));
            View {
                z_lo,
                scale,
                fixed_cx: Some(0.5 * (x_lo + x_hi)),
            }
        }
        Camera::FollowHip { width } => {
            let scale = if width > 0.0 {
                fit_h.min(w / width)
            } else {
                fit_h
            };
            View {
                z_lo,
                scale,
                fixed_cx: None,
            }
        }
    }
}

/// The scene of one frame.
fn frame_scene(f: &StickFrame, v: &View, opts: &AnimationOptions) -> Scene {
    let (w, h) = (opts.width as f32, opts.height as f32);
    let cx = v.fixed_cx.unwrap_or(f.hip[0]);
    let px = |x: f64| (f64::from(opts.width) / 2.0 + (x - cx) * v.scale) as f32;
    let pz = |z: f64| (f64::from(opts.height) - (z - v.z_lo) * v.scale) as f32;
    let p = |q: [f64; 2]| (px(q[0]), pz(q[1]));
    let fs = (h / 22.0).clamp(7.0, 24.0);
    let mut s = Scene::new(opts.width, opts.height);
    // Ground with tick marks every nice step, labelled.
    let g = pz(0.0);
    s.shapes.push(Shape::Rect {
        x: 0.0,
        y: g,
        w,
        h: (h - g).max(0.0),
        fill: Some(GROUND),
        stroke: None,
    });
    s.line(vec![(0.0, g), (w, g)], INK, (fs / 8.0).max(1.0), false);
    let visible = f64::from(opts.width) / v.scale;
    let step = nice_step(visible, 6);
    let x_left = cx - visible / 2.0;
    let k0 = (x_left / step).floor() as i64;
    for k in k0..=k0 + (visible / step).ceil() as i64 + 1 {
        let x = k as f64 * step;
        let gx = px(x);
        s.line(
            vec![(gx, g), (gx, g + fs * 0.5)],
            INK,
            (fs / 10.0).max(0.8),
            false,
        );
        let label = format_tick(x, step, 1.0f64.max(x.abs()));
        s.text(gx, g + fs * 1.6, fs * 0.8, Anchor::Middle, &label, INK);
    }
    // Legs (swing first, so the stance leg is on top), feet and hip.
    let lw = (0.03 * v.scale as f32).clamp(2.0, fs * 0.6);
    s.line(vec![p(f.hip), p(f.swing_foot)], SWING, lw, false);
    s.line(vec![p(f.hip), p(f.stance_foot)], STANCE, lw, false);
    for (q, c) in [(f.swing_foot, SWING), (f.stance_foot, STANCE)] {
        let (x, y) = p(q);
        s.shapes.push(Shape::Circle {
            cx: x,
            cy: y,
            r: lw * 0.9,
            fill: c,
        });
    }
    let (hx, hy) = p(f.hip);
    s.shapes.push(Shape::Circle {
        cx: hx,
        cy: hy,
        r: lw * 1.8,
        fill: INK,
    });
    // Captions.
    s.text(
        fs * 0.6,
        fs * 1.4,
        fs,
        Anchor::Start,
        &format!("t = {:.2} s", f.t),
        INK,
    );
    s.text(w / 2.0, fs * 1.4, fs, Anchor::Middle, &opts.title, INK);
    s.text(
        w - fs * 0.6,
        fs * 1.4,
        fs * 0.85,
        Anchor::End,
        "stance",
        STANCE,
    );
    s.text(
        w - fs * 0.6,
        fs * 2.6,
        fs * 0.85,
        Anchor::End,
        "swing",
        SWING,
    );
    s
}

/// Encodes the frames as a looping animated GIF (see [`AnimationOptions`]).
///
/// ```
/// use viz::{AnimationOptions, StickFrame, animate_gif};
/// let frames: Vec<StickFrame> = (0..10)
///     .map(|i| {
///         let x = 0.05 * i as f64;
///         StickFrame { t: 0.1 * i as f64, stance_foot: [0.3, 0.0], hip: [x, 0.9], swing_foot: [2.0 * x - 0.3, 0.05] }
///     })
///     .collect();
/// let gif = animate_gif(&frames, &AnimationOptions { fps: 10, ..AnimationOptions::default() }).unwrap();
/// assert_eq!(&gif[..6], b"GIF89a");
/// ```
pub fn animate_gif(frames: &[StickFrame], opts: &AnimationOptions) -> Result<Vec<u8>, VizError> {
    opts.validate()?;
    check_frames(frames)?;
    let order = schedule(frames, opts)?;
    let v = view(frames, opts);
    let pal = palette(&[STANCE, SWING, INK], GROUND);
    let flat: Vec<u8> = pal.iter().flat_map(|c| [c.0, c.1, c.2]).collect();
    let (w16, h16) = (opts.width as u16, opts.height as u16);
    let enc_err = |e: ::gif::EncodingError| VizError::Encode(e.to_string());
    let mut out = Vec::new();
    {
        let mut enc = ::gif::Encoder::new(&mut out, w16, h16, &flat).map_err(enc_err)?;
        enc.set_repeat(::gif::Repeat::Infinite).map_err(enc_err)?;
        let delay = (100.0 / f64::from(opts.fps)).round() as u16;
        let mut cache = HashMap::new();
        for &i in &order {
            let pm = rasterise(&frame_scene(&frames[i], &v, opts))?;
            let idx = quantise(pm.data(), &pal, &mut cache);
            let mut frame = ::gif::Frame::from_indexed_pixels(w16, h16, idx, None);
            frame.delay = delay;
            enc.write_frame(&frame).map_err(enc_err)?;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn walk() -> Vec<StickFrame> {
        (0..120)
            .map(|i| {
                let k = (i / 30) as f64;
                let s = (i % 30) as f64 / 30.0;
                let th = 0.3 - 0.6 * s;
                let hip = [0.6 * k - th.sin(), th.cos()];
                StickFrame {
                    t: i as f64 * 0.02,
                    stance_foot: [0.6 * k, 0.0],
                    hip,
                    swing_foot: [hip[0] + th.sin(), 0.02],
                }
            })
            .collect()
    }

    /// Pixel positions of the two legs' end points (the leg polylines) in a frame scene.
    fn leg_points(s: &Scene) -> Vec<(f32, f32)> {
        s.shapes
            .iter()
            .filter_map(|sh| match sh {
                Shape::Line { pts, color, .. } if *color == STANCE || *color == SWING => {
                    Some(pts.clone())
                }
                _ => None,
            })
            .flatten()
            .collect()
    }

    #[test]
    fn walker_stays_in_view() {
        let frames = walk();
        for camera in [
            Camera::FitAll,
            Camera::FollowHip { width: 0.0 },
            Camera::FollowHip { width: 3.0 },
        ] {
            let opts = AnimationOptions {
                camera,
                ..AnimationOptions::default()
            };
            let v = view(&frames, &opts);
            for f in &frames {
                let s = frame_scene(f, &v, &opts);
                let pts = leg_points(&s);
                assert_eq!(pts.len(), 4);
                for (x, y) in pts {
                    assert!(
                        x > 0.0 && x < opts.width as f32 && y > 0.0 && y < opts.height as f32,
                        "{camera:?} {x} {y}"
                    );
                }
                if let Camera::FollowHip { .. } = camera {
                    // The hip is the first point of each leg and sits in the middle column.
                    let hx = leg_points(&s)[0].0;
                    assert!((hx - opts.width as f32 / 2.0).abs() < 1e-3);
                }
            }
        }
    }

    #[test]
    fn world_scale_is_isotropic_and_ground_at_z0() {
        let frames = walk();
        let opts = AnimationOptions::default();
        let v = view(&frames, &opts);
        let s = frame_scene(&frames[0], &v, &opts);
        let pts = leg_points(&s);
        let f = frames[0];
        // Stance foot is on the ground line: its pixel row equals the ground line's row.
        let ground_y = s
            .shapes
            .iter()
            .find_map(|sh| match sh {
                Shape::Line { pts, color, .. }
                    if *color == INK && pts.len() == 2 && pts[0].1 == pts[1].1 =>
                {
                    Some(pts[0].1)
                }
                _ => None,
            })
            .unwrap();
        assert!((pts[3].1 - ground_y).abs() < 1e-3);
        // Leg length in pixels equals leg length in metres times the scale.
        let (dx, dy) = (pts[3].0 - pts[2].0, pts[3].1 - pts[2].1);
        let leg = (f.stance_foot[0] - f.hip[0]).hypot(f.stance_foot[1] - f.hip[1]);
        assert!(((dx.hypot(dy) as f64) - leg * v.scale).abs() < 1e-2);
    }

    #[test]
    fn schedule_holds_the_latest_frame() {
        let frames = walk(); // t = 0, 0.02, .., 2.38
        let opts = AnimationOptions {
            fps: 10,
            ..AnimationOptions::default()
        };
        let idx = schedule(&frames, &opts).unwrap();
        assert_eq!(idx.len(), 24);
        for (k, &i) in idx.iter().enumerate() {
            let t = k as f64 * 0.1;
            assert!(
                frames[i].t <= t + 1e-9 && (i + 1 == frames.len() || frames[i + 1].t > t + 1e-9)
            );
        }
    }
}
