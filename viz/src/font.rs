//! A small stroke (vector) font drawn on a 5 × 9 grid, so raster output needs no system fonts.
//!
//! Each glyph is a list of strokes separated by `|`; a stroke is a list of grid points `xy`
//! (one digit each). The baseline is `y = 2`, capitals reach `y = 8`, the x-height is `y = 6`
//! and descenders go down to `y = 0`. A one-point stroke is a dot.

use crate::scene::Anchor;

/// Grid units per em: a glyph unit is `size / EM` pixels.
const EM: f32 = 10.0;
/// Gap between glyphs, in grid units.
const GAP: f32 = 1.6;
/// Width of a space, in grid units.
const SPACE: f32 = 3.0;

/// The glyph table: (character, strokes).
const GLYPHS: &[(char, &str)] = &[
    ('0', "12 32 43 47 38 18 07 03 12"),
    ('1', "17 28 22 | 12 32"),
    ('2', "07 18 38 47 46 02 42"),
    ('3', "07 18 38 47 46 35 15 | 35 44 43 32 12 03"),
    ('4', "32 38 04 44"),
    ('5', "48 08 05 35 44 43 32 12 03"),
    ('6', "47 38 18 07 03 12 32 43 44 35 15 04"),
    ('7', "08 48 12"),
    ('8', "18 38 47 46 35 15 04 03 12 32 43 44 35 | 15 06 07 18"),
    ('9', "44 35 15 06 07 18 38 47 43 32 12 03"),
    ('A', "02 28 42 | 15 35"),
    ('B', "02 08 38 47 46 35 05 | 35 44 43 32 02"),
    ('C', "47 38 18 07 03 12 32 43"),
    ('D', "02 08 38 47 43 32 02"),
    ('E', "42 02 08 48 | 05 35"),
    ('F', "02 08 48 | 05 35"),
    ('G', "47 38 18 07 03 12 32 43 45 25"),
    ('H', "02 08 | 42 48 | 05 45"),
    ('I', "12 32 | 22 28 | 18 38"),
    ('J', "18 48 | 38 33 22 12 03"),
    ('K', "02 08 | 48 04 | 15 42"),
    ('L', "08 02 42"),
    ('M', "02 08 25 48 42"),
    ('N', "02 08 42 48"),
    ('O', "12 32 43 47 38 18 07 03 12"),
    ('P', "02 08 38 47 46 35 05"),
    ('Q', "12 32 43 47 38 18 07 03 12 | 24 42"),
    ('R', "02 08 38 47 46 35 05 | 25 42"),
    ('S', "47 38 18 07 06 15 35 44 43 32 12 03"),
    ('T', "08 48 | 28 22"),
    ('U', "08 03 12 32 43 48"),
    ('V', "08 22 48"),
    ('W', "08 12 25 32 48"),
    ('X', "02 48 | 08 42"),
    ('Y', "08 25 48 | 25 22"),
    ('Z', "08 48 02 42"),
    ('a', "16 36 45 42 | 44 14 03 12 32 43"),
    ('b', "08 02 32 43 45 36 06"),
    ('c', "45 36 16 05 03 12 32 43"),
    ('d', "48 42 12 03 05 16 46"),
    ('e', "04 44 45 36 16 05 03 12 42"),
    ('f', "22 27 38 48 | 16 36"),
    ('g', "42 12 03 05 16 46 41 30 10 01"),
    ('h', "08 02 | 05 16 36 45 42"),
    ('i', "26 22 | 28"),
    ('j', "36 31 20 10 | 38"),
    ('k', "08 02 | 46 04 42"),
    ('l', "18 28 23 32"),
    ('m', "02 06 | 05 16 25 22 | 25 36 45 42"),
    ('n', "02 06 | 05 16 36 45 42"),
    ('o', "12 32 43 45 36 16 05 03 12"),
    ('p', "00 06 36 45 43 32 02"),
    ('q', "40 46 16 05 03 12 42"),
    ('r', "02 06 | 04 26 46"),
    ('s', "46 16 05 14 34 43 32 02"),
    ('t', "28 23 32 42 | 16 36"),
    ('u', "06 03 12 32 43 | 46 42"),
    ('v', "06 22 46"),
    ('w', "06 12 24 32 46"),
    ('x', "06 42 | 02 46"),
    ('y', "06 04 13 33 44 | 46 41 30 10"),
    ('z', "06 46 02 42"),
    ('-', "05 35"),
    ('+', "05 45 | 23 27"),
    ('=', "04 44 | 06 46"),
    ('.', "02"),
    (',', "12 01"),
    (':', "02 | 05"),
    (';', "12 01 | 15"),
    ('/', "02 48"),
    ('\\', "08 42"),
    ('(', "28 17 13 22"),
    (')', "08 17 13 02"),
    ('[', "28 08 02 22"),
    (']', "08 28 22 02"),
    ('<', "47 05 43"),
    ('>', "07 45 03"),
    ('_', "01 41"),
    ('^', "06 28 46"),
    ('*', "17 33 | 37 13 | 05 45"),
    ('\'', "08 07"),
    ('"', "08 07 | 28 27"),
    ('!', "08 04 | 02"),
    ('?', "07 18 38 47 46 35 25 24 | 22"),
    ('|', "00 08"),
    ('#', "14 17 | 34 37 | 05 45 | 06 46"),
    ('%', "48 02 | 08 | 42"),
    ('~', "05 16 25 34 45"),
];

/// Fallback for characters without a glyph: an open box.
const UNKNOWN: &str = "02 08 48 42 02";

/// Polylines, each a list of points.
type Strokes = Vec<Vec<(f32, f32)>>;

/// Strokes of `c` in grid units, plus (min x, max x).
fn glyph(c: char) -> Option<(Strokes, f32, f32)> {
    if c == ' ' {
        return None;
    }
    let src = GLYPHS
        .iter()
        .find(|(g, _)| *g == c)
        .map_or(UNKNOWN, |(_, s)| s);
    let strokes: Vec<Vec<(f32, f32)>> = src
        .split('|')
        .map(|stroke| {
            stroke
                .split_whitespace()
                .map(|p| {
                    let b = p.as_bytes();
                    (f32::from(b[0] - b'0'), f32::from(b[1] - b'0'))
                })
                .collect()
        })
        .collect();
    let xs = strokes.iter().flatten().map(|p| p.0);
    let lo = xs.clone().fold(f32::INFINITY, f32::min);
    let hi = xs.fold(f32::NEG_INFINITY, f32::max);
    Some((strokes, lo, hi))
}

/// Advance of `c` in grid units.
fn advance(c: char) -> f32 {
    match glyph(c) {
        None => SPACE,
        Some((_, lo, hi)) => hi - lo + GAP,
    }
}

/// Width in pixels of `text` at font size `size`.
pub(crate) fn text_width(text: &str, size: f32) -> f32 {
    let units: f32 =
        text.chars().map(advance).sum::<f32>() - if text.is_empty() { 0.0 } else { GAP };
    units.max(0.0) * size / EM
}

/// Stroke width in pixels for font size `size`.
pub(crate) fn stroke_width(size: f32) -> f32 {
    (size / 11.0).max(0.8)
}

/// The strokes of `text` in pixel coordinates (y down), baseline through `(x, y)`,
/// anchored horizontally by `anchor`, optionally rotated 90° counter-clockwise.
pub(crate) fn layout_text(
    text: &str,
    x: f32,
    y: f32,
    size: f32,
    anchor: Anchor,
    rotated: bool,
) -> Strokes {
    let u = size / EM;
    let shift = match anchor {
        Anchor::Start => 0.0,
        Anchor::Middle => -0.5 * text_width(text, size),
        Anchor::End => -text_width(text, size),
    };
    let place = |dx: f32, dy: f32| {
        if rotated {
            (x + dy, y - dx)
        } else {
            (x + dx, y + dy)
        }
    };
    let mut pen = 0.0f32;
    let mut out = Vec::new();
    for c in text.chars() {
        if let Some((strokes, lo, hi)) = glyph(c) {
            for s in strokes {
                out.push(
                    s.iter()
                        .map(|&(gx, gy)| place(shift + (pen + gx - lo) * u, -(gy - 2.0) * u))
                        .collect(),
                );
            }
            pen += hi - lo + GAP;
        } else {
            pen += SPACE;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_well_formed() {
        let mut seen = std::collections::HashSet::new();
        for (c, src) in GLYPHS.iter().chain(std::iter::once(&('\u{fffd}', UNKNOWN))) {
            assert!(seen.insert(*c), "duplicate glyph {c}");
            for p in src.split(['|', ' ']).filter(|p| !p.is_empty()) {
                let b = p.as_bytes();
                assert_eq!(b.len(), 2, "glyph {c}: bad point '{p}'");
                assert!(
                    b[0].is_ascii_digit() && b[0] <= b'4',
                    "glyph {c}: x in '{p}'"
                );
                assert!(
                    b[1].is_ascii_digit() && b[1] <= b'8',
                    "glyph {c}: y in '{p}'"
                );
            }
        }
        for c in ('0'..='9').chain('a'..='z').chain('A'..='Z') {
            assert!(GLYPHS.iter().any(|(g, _)| *g == c), "missing {c}");
        }
    }

    #[test]
    fn width_and_anchoring() {
        let w = text_width("-0.35", 10.0);
        assert!(w > 10.0 && w < 30.0, "{w}");
        assert!(text_width("mm", 10.0) > text_width("ii", 10.0));
        let s = layout_text("ab", 100.0, 50.0, 10.0, Anchor::End, false);
        let max_x = s.iter().flatten().map(|p| p.0).fold(f32::MIN, f32::max);
        assert!((max_x - 100.0).abs() < 1e-3, "{max_x}");
        // Capitals sit on the baseline and rise 0.6 em.
        let s = layout_text("H", 0.0, 50.0, 10.0, Anchor::Start, false);
        let ys: Vec<f32> = s.iter().flatten().map(|p| p.1).collect();
        assert_eq!(ys.iter().cloned().fold(f32::MIN, f32::max), 50.0);
        assert!((ys.iter().cloned().fold(f32::MAX, f32::min) - 44.0).abs() < 1e-4);
    }

    #[test]
    fn rotation_reads_upwards() {
        let s = layout_text("ll", 10.0, 100.0, 10.0, Anchor::Start, true);
        let ys: Vec<f32> = s.iter().flatten().map(|p| p.1).collect();
        // The text runs from the anchor upwards (smaller y), glyph tops point left.
        assert!(ys.iter().all(|&y| y <= 100.0 + 1e-4));
        assert!(s.iter().flatten().all(|p| p.0 <= 10.0 + 1e-4));
    }
}
