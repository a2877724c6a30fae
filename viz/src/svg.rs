//! SVG back end: a [`Scene`] as a standalone SVG 1.1 document.

use std::fmt::Write;

use crate::scene::{Anchor, Scene, Shape};

/// Escapes text for XML character data and attribute values.
pub(crate) fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if (c as u32) < 0x20 && c != '\t' && c != '\n' => {}
            c => out.push(c),
        }
    }
    out
}

/// Two decimals, no trailing noise, never `NaN` (non-finite becomes 0).
fn n(v: f32) -> String {
    if !v.is_finite() {
        return "0".into();
    }
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}

/// Renders the scene; output is deterministic.
pub(crate) fn render(scene: &Scene) -> String {
    let (w, h) = (scene.width, scene.height);
    let mut o = String::new();
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="DejaVu Sans, Helvetica, Arial, sans-serif">"#
    );
    let _ = writeln!(
        o,
        r#"<rect x="0" y="0" width="{w}" height="{h}" fill="{}"/>"#,
        scene.background.hex()
    );
    for shape in &scene.shapes {
        match shape {
            Shape::Line {
                pts,
                color,
                width,
                dashed,
            } => {
                if let [p] = pts.as_slice() {
                    let _ = writeln!(
                        o,
                        r#"<circle cx="{}" cy="{}" r="{}" fill="{}"/>"#,
                        n(p.0),
                        n(p.1),
                        n(width * 0.75),
                        color.hex()
                    );
                    continue;
                }
                let points: Vec<String> = pts
                    .iter()
                    .map(|p| format!("{},{}", n(p.0), n(p.1)))
                    .collect();
                let dash = if *dashed {
                    format!(
                        r#" stroke-dasharray="{} {}""#,
                        n(width * 4.0),
                        n(width * 3.0)
                    )
                } else {
                    String::new()
                };
                let _ = writeln!(
                    o,
                    r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="{}" stroke-linejoin="round" stroke-linecap="round"{dash}/>"#,
                    points.join(" "),
                    color.hex(),
                    n(*width)
                );
            }
            Shape::Rect {
                x,
                y,
                w,
                h,
                fill,
                stroke,
            } => {
                let fill = fill.map_or("none".to_string(), |c| c.hex());
                let stroke = stroke.map_or(String::new(), |c| format!(r#" stroke="{}""#, c.hex()));
                let _ = writeln!(
                    o,
                    r#"<rect x="{}" y="{}" width="{}" height="{}" fill="{fill}"{stroke}/>"#,
                    n(*x),
                    n(*y),
                    n(*w),
                    n(*h)
                );
            }
            Shape::Circle { cx, cy, r, fill } => {
                let _ = writeln!(
                    o,
                    r#"<circle cx="{}" cy="{}" r="{}" fill="{}"/>"#,
                    n(*cx),
                    n(*cy),
                    n(*r),
                    fill.hex()
                );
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
                let anchor = match anchor {
                    Anchor::Start => "start",
                    Anchor::Middle => "middle",
                    Anchor::End => "end",
                };
                let rot = if *rotated {
                    format!(r#" transform="rotate(-90 {} {})""#, n(*x), n(*y))
                } else {
                    String::new()
                };
                let _ = writeln!(
                    o,
                    r#"<text x="{}" y="{}" font-size="{}" text-anchor="{anchor}" fill="{}"{rot}>{}</text>"#,
                    n(*x),
                    n(*y),
                    n(*size),
                    color.hex(),
                    escape(text)
                );
            }
        }
    }
    o.push_str("</svg>\n");
    o
}
