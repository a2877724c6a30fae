//! A fixed small GIF palette and nearest-colour quantisation of RGBA pixels.

use std::collections::HashMap;

use crate::scene::Color;

/// Palette size (a power of two, as GIF requires).
const SIZE: usize = 32;

/// White, black and `background`, then each colour of `inks` with tints towards white and
/// towards `background` (so anti-aliased edges map to something close), padded to 32.
pub(crate) fn palette(inks: &[Color], background: Color) -> Vec<Color> {
    let mix = |a: Color, b: Color, t: f32| {
        let m = |x: u8, y: u8| (f32::from(x) * (1.0 - t) + f32::from(y) * t).round() as u8;
        Color(m(a.0, b.0), m(a.1, b.1), m(a.2, b.2))
    };
    let mut p = vec![Color::WHITE, Color::BLACK, background];
    for &c in inks {
        p.push(c);
        for t in [0.3, 0.6, 0.85] {
            p.push(mix(c, Color::WHITE, t));
        }
        p.push(mix(c, background, 0.5));
        p.push(mix(c, background, 0.8));
    }
    p.truncate(SIZE);
    p.resize(SIZE, Color::BLACK);
    p
}

/// Maps RGBA pixels to palette indices (nearest colour, memoised; runs of one colour are cheap).
pub(crate) fn quantise(rgba: &[u8], pal: &[Color], cache: &mut HashMap<[u8; 3], u8>) -> Vec<u8> {
    let mut last: Option<([u8; 3], u8)> = None;
    rgba.chunks_exact(4)
        .map(|px| {
            let rgb = [px[0], px[1], px[2]];
            match last {
                Some((c, i)) if c == rgb => i,
                _ => {
                    let i = *cache.entry(rgb).or_insert_with(|| nearest(pal, rgb));
                    last = Some((rgb, i));
                    i
                }
            }
        })
        .collect()
}

/// Index of the palette colour nearest to `rgb` (squared RGB distance).
fn nearest(pal: &[Color], rgb: [u8; 3]) -> u8 {
    let d = |c: &Color| {
        let e = |a: u8, b: u8| (i32::from(a) - i32::from(b)).pow(2);
        e(c.0, rgb[0]) + e(c.1, rgb[1]) + e(c.2, rgb[2])
    };
    (0..pal.len()).min_by_key(|&i| d(&pal[i])).unwrap_or(0) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palette_colours_map_to_themselves() {
        let inks = [Color(31, 90, 180), Color(210, 60, 40), Color(40, 40, 40)];
        let pal = palette(&inks, Color(228, 224, 214));
        assert_eq!(pal.len(), SIZE);
        let rgba: Vec<u8> = pal
            .iter()
            .take(21)
            .flat_map(|c| [c.0, c.1, c.2, 255])
            .collect();
        let idx = quantise(&rgba, &pal, &mut HashMap::new());
        for (k, &i) in idx.iter().enumerate() {
            assert_eq!(pal[i as usize], pal[k]);
        }
    }

    #[test]
    fn nearest_colour() {
        let pal = [Color::WHITE, Color::BLACK, Color(200, 0, 0)];
        let px = [
            250, 250, 250, 255, 10, 0, 0, 255, 180, 20, 10, 255, 180, 20, 10, 255,
        ];
        assert_eq!(quantise(&px, &pal, &mut HashMap::new()), vec![0, 1, 2, 2]);
    }
}
