//! Hock–Schittkowski problems with bounds only.
use crate::common;
use common::INF;

hs!(Hs001, x0: [-2, 1], xl: [-INF, -1.5], xu: [INF, INF], gl: [], gu: [],
    f: |x| (x[1] - x[0] * x[0]).powi(2) * 100.0 + (x[0] - 1.0).powi(2), g: |x, g| {});
hs!(Hs002, x0: [-2, 1], xl: [-INF, 1.5], xu: [INF, INF], gl: [], gu: [],
    f: |x| (x[1] - x[0] * x[0]).powi(2) * 100.0 + (x[0] - 1.0).powi(2), g: |x, g| {});
hs!(Hs003, x0: [10, 1], xl: [-INF, 0], xu: [INF, INF], gl: [], gu: [],
    f: |x| x[1] + (x[1] - x[0]).powi(2) * 1e-5, g: |x, g| {});
hs!(Hs004, x0: [1.125, 0.125], xl: [1, 0], xu: [INF, INF], gl: [], gu: [],
    f: |x| (x[0] + 1.0).powi(3) / 3.0 + x[1], g: |x, g| {});
hs!(Hs005, x0: [0, 0], xl: [-1.5, -3], xu: [4, 3], gl: [], gu: [],
    f: |x| (x[0] + x[1]).sin() + (x[0] - x[1]).powi(2) - x[0] * 1.5 + x[1] * 2.5 + 1.0,
    g: |x, g| {});
hs!(Hs038, x0: [-3, -1, -3, -1], xl: [-10, -10, -10, -10], xu: [10, 10, 10, 10], gl: [], gu: [],
    f: |x| (x[1] - x[0] * x[0]).powi(2) * 100.0 + (x[0] - 1.0).powi(2)
        + (x[3] - x[2] * x[2]).powi(2) * 90.0 + (x[2] - 1.0).powi(2)
        + ((x[1] - 1.0).powi(2) + (x[3] - 1.0).powi(2)) * 10.1
        + (x[1] - 1.0) * (x[3] - 1.0) * 19.8,
    g: |x, g| {});

/// The literature (global) optimum is 0.0504261879 at x1 = 1.2244; from the
/// standard start a local method reaches the local minimiser on the other
/// side, x = (-1.2238, 1.5), f = 4.9412293 (a KKT point: x2 at its bound).

#[test]
fn hs002() {
    let s = common::check(Hs002, 4.941229340, None);
    assert!((s.x[1] - 1.5).abs() < 1e-6 && s.z_l[1] > 0.0);
}
#[test]
fn hs005() {
    let pi3 = std::f64::consts::PI / 3.0;
    common::check(
        Hs005,
        -(3f64.sqrt() / 2.0) - pi3,
        Some(&[0.5 - pi3, -0.5 - pi3]),
    );
}

hs_table! {
    hs001: Hs001 => 0.0, Some(&[1.0, 1.0]);
    hs003: Hs003 => 0.0, Some(&[0.0, 0.0]);
    hs004: Hs004 => 8.0 / 3.0, Some(&[1.0, 0.0]);
    hs038: Hs038 => 0.0, Some(&[1.0; 4]);
    ; extra:
    hs002: Hs002 => 4.941229340;
    hs005: Hs005 => -(3f64.sqrt() / 2.0) - std::f64::consts::PI / 3.0;
}
