//! Stick-figure walking animation as an animated GIF with a fixed small palette.

use std::collections::HashMap;

use crate::error::{VizError, invalid};
use crate::palette::{palette, quantise};
use crate::raster::rasterise;
use crate::scene::{Anchor, Color, Scene, Shape};
use crate::ticks::{format_tick, nice_step};

/// Which part of a walker a segment draws: its colour, and the drawing order
/// (swing parts first, then the others, the stance parts on top).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Part {
    /// The stance leg (from the stance foot).
    Stance,
    /// The swing leg (to the swing foot).
    Swing,
    /// Anything else: a torso, a counterweight's arm.
    Other,
}

/// One straight segment of a stick figure, in world coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StickSegment {
    /// One end (x, z).
    pub from: [f64; 2],
    /// The other end (x, z).
    pub to: [f64; 2],
    /// What it draws.
    pub part: Part,
}

/// One instant of a walker in world coordinates (x forward, z up, ground at z = 0):
/// any number of segments, mass dots and feet.
#[derive(Debug, Clone, PartialEq)]
pub struct StickFrame {
    /// Time in seconds.
    pub t: f64,
    /// The segments (links) to draw.
    pub segments: Vec<StickSegment>,
    /// Mass dots (x, z): point masses, centres of mass drawn as dots.
    pub masses: Vec<[f64; 2]>,
    /// Foot markers (x, z): the first is the stance foot (drawn in the stance
    /// colour), the others (the swing foot, the contact point) in the swing colour.
    pub feet: Vec<[f64; 2]>,
    /// The point [`Camera::FollowHip`] keeps in the middle column (a biped's hip, or
    /// any point that moves with the walker).
    pub focus: [f64; 2],
}

impl StickFrame {
    /// The two-leg biped of the seed: stance foot – hip – swing foot, a mass dot at
    /// the hip, feet at both ends, the camera on the hip.
    pub fn biped(t: f64, stance_foot: [f64; 2], hip: [f64; 2], swing_foot: [f64; 2]) -> Self {
        StickFrame {
            t,
            segments: vec![
                StickSegment {
                    from: hip,
                    to: swing_foot,
                    part: Part::Swing,
                },
                StickSegment {
                    from: hip,
                    to: stance_foot,
                    part: Part::Stance,
                },
            ],
            masses: vec![hip],
            feet: vec![stance_foot, swing_foot],
            focus: hip,
        }
    }

    /// Every point of the frame: segment ends, mass dots, feet, the focus.
    fn points(&self) -> impl Iterator<Item = [f64; 2]> + '_ {
        self.segments
            .iter()
            .flat_map(|s| [s.from, s.to])
            .chain(self.masses.iter().copied())
            .chain(self.feet.iter().copied())
            .chain(std::iter::once(self.focus))
    }
}

/// How the view window is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Camera {
    /// One fixed window containing every frame.
    FitAll,
    /// The window follows the frame's [`StickFrame::focus`] (the hip) horizontally;
    /// `width` is the visible width in metres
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
const OTHER: Color = Color(60, 130, 70);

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
        if !f.t.is_finite() || f.points().flatten().any(|v| !v.is_finite()) {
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
    let pts = || frames.iter().flat_map(StickFrame::points);
    // The figure's size: its tallest extent above the ground (or the longest segment).
    let leg = frames
        .iter()
        .map(|f| {
            let z = f.points().map(|p| p[1]).fold(0.0, f64::max);
            let long = f
                .segments
                .iter()
                .map(|s| (s.to[0] - s.from[0]).hypot(s.to[1] - s.from[1]))
                .fold(0.0, f64::max);
            z.max(long)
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
    let cx = v.fixed_cx.unwrap_or(f.focus[0]);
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
    // Links (swing first, so the stance leg is on top), feet and mass dots.
    let lw = (0.03 * v.scale as f32).clamp(2.0, fs * 0.6);
    let colour = |p: Part| match p {
        Part::Stance => STANCE,
        Part::Swing => SWING,
        Part::Other => OTHER,
    };
    for part in [Part::Swing, Part::Other, Part::Stance] {
        for seg in f.segments.iter().filter(|seg| seg.part == part) {
            s.line(vec![p(seg.from), p(seg.to)], colour(part), lw, false);
        }
    }
    for (k, q) in f.feet.iter().enumerate().rev() {
        let (x, y) = p(*q);
        s.shapes.push(Shape::Circle {
            cx: x,
            cy: y,
            r: lw * 0.9,
            fill: if k == 0 { STANCE } else { SWING },
        });
    }
    for q in &f.masses {
        let (hx, hy) = p(*q);
        s.shapes.push(Shape::Circle {
            cx: hx,
            cy: hy,
            r: lw * 1.8,
            fill: INK,
        });
    }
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
/// use viz::{AnimationOptions, Part, StickFrame, StickSegment, animate_gif};
/// let frames: Vec<StickFrame> = (0..10)
///     .map(|i| {
///         let x = 0.05 * i as f64;
///         let (hip, foot) = ([x, 0.9], [2.0 * x - 0.3, 0.05]);
///         // A biped with a torso: three links, a mass dot at the hip.
///         let link = |from, to, part| StickSegment { from, to, part };
///         StickFrame {
///             t: 0.1 * i as f64,
///             segments: vec![
///                 link([0.3, 0.0], hip, Part::Stance),
///                 link(hip, foot, Part::Swing),
///                 link(hip, [x, 1.5], Part::Other),
///             ],
///             masses: vec![hip],
///             feet: vec![[0.3, 0.0], foot],
///             focus: hip,
///         }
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
    let pal = palette(&[STANCE, SWING, INK, OTHER], GROUND);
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
                StickFrame::biped(
                    i as f64 * 0.02,
                    [0.6 * k, 0.0],
                    hip,
                    [hip[0] + th.sin(), 0.02],
                )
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
        let f = &frames[0];
        let (stance_foot, hip) = (f.feet[0], f.focus);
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
        let leg = (stance_foot[0] - hip[0]).hypot(stance_foot[1] - hip[1]);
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
