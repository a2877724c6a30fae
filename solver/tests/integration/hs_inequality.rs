//! Hock–Schittkowski problems with inequality (and mixed) constraints.
use crate::common;
use common::INF;

const S3: f64 = 1.7320508075688772;

hs!(Hs010, x0: [-10, 10], xl: [-INF, -INF], xu: [INF, INF], gl: [0], gu: [INF],
    f: |x| x[0] - x[1],
    g: |x, g| { g[0] = x[0] * x[0] * -3.0 + x[0] * x[1] * 2.0 - x[1] * x[1] + 1.0; });
hs!(Hs011, x0: [4.9, 0.1], xl: [-INF, -INF], xu: [INF, INF], gl: [0], gu: [INF],
    f: |x| (x[0] - 5.0).powi(2) + x[1] * x[1] - 25.0,
    g: |x, g| { g[0] = -(x[0] * x[0]) + x[1]; });
hs!(Hs012, x0: [0, 0], xl: [-INF, -INF], xu: [INF, INF], gl: [0], gu: [INF],
    f: |x| x[0] * x[0] * 0.5 + x[1] * x[1] - x[0] * x[1] - x[0] * 7.0 - x[1] * 7.0,
    g: |x, g| { g[0] = -(x[0] * x[0] * 4.0) - x[1] * x[1] + 25.0; });
hs!(Hs014, x0: [2, 2], xl: [-INF, -INF], xu: [INF, INF], gl: [0, 0], gu: [0, INF],
    f: |x| (x[0] - 2.0).powi(2) + (x[1] - 1.0).powi(2),
    g: |x, g| { g[0] = x[0] - x[1] * 2.0 + 1.0; g[1] = -(x[0] * x[0]) / 4.0 - x[1] * x[1] + 1.0; });
hs!(Hs015, x0: [-2, 1], xl: [-INF, -INF], xu: [0.5, INF], gl: [0, 0], gu: [INF, INF],
    f: |x| (x[1] - x[0] * x[0]).powi(2) * 100.0 + (x[0] - 1.0).powi(2),
    g: |x, g| { g[0] = x[0] * x[1] - 1.0; g[1] = x[0] + x[1] * x[1]; });
hs!(Hs016, x0: [-2, 1], xl: [-0.5, -INF], xu: [0.5, 1], gl: [0, 0], gu: [INF, INF],
    f: |x| (x[1] - x[0] * x[0]).powi(2) * 100.0 + (x[0] - 1.0).powi(2),
    g: |x, g| { g[0] = x[0] + x[1] * x[1]; g[1] = x[0] * x[0] + x[1]; });
hs!(Hs017, x0: [-2, 1], xl: [-2, -INF], xu: [0.5, 1], gl: [0, 0], gu: [INF, INF],
    f: |x| (x[1] - x[0] * x[0]).powi(2) * 100.0 + (x[0] - 1.0).powi(2),
    g: |x, g| { g[0] = x[1] * x[1] - x[0]; g[1] = x[0] * x[0] - x[1]; });
hs!(Hs018, x0: [2, 2], xl: [2, 0], xu: [50, 50], gl: [0, 0], gu: [INF, INF],
    f: |x| x[0] * x[0] * 0.01 + x[1] * x[1],
    g: |x, g| { g[0] = x[0] * x[1] - 25.0; g[1] = x[0] * x[0] + x[1] * x[1] - 25.0; });
hs!(Hs019, x0: [20.1, 5.84], xl: [13, 0], xu: [100, 100], gl: [0, 0], gu: [INF, INF],
f: |x| (x[0] - 10.0).powi(3) + (x[1] - 20.0).powi(3),
g: |x, g| {
    g[0] = (x[0] - 5.0).powi(2) + (x[1] - 5.0).powi(2) - 100.0;
    g[1] = -(x[1] - 5.0).powi(2) - (x[0] - 6.0).powi(2) + 82.81;
});
hs!(Hs020, x0: [-2, 1], xl: [-0.5, -INF], xu: [0.5, INF], gl: [0, 0, 0], gu: [INF, INF, INF],
f: |x| (x[1] - x[0] * x[0]).powi(2) * 100.0 + (x[0] - 1.0).powi(2),
g: |x, g| {
    g[0] = x[0] + x[1] * x[1];
    g[1] = x[0] * x[0] + x[1];
    g[2] = x[0] * x[0] + x[1] * x[1] - 1.0;
});
hs!(Hs021, x0: [-1, -1], xl: [2, -50], xu: [50, 50], gl: [0], gu: [INF],
    f: |x| x[0] * x[0] * 0.01 + x[1] * x[1] - 100.0,
    g: |x, g| { g[0] = x[0] * 10.0 - x[1] - 10.0; });
hs!(Hs022, x0: [2, 2], xl: [-INF, -INF], xu: [INF, INF], gl: [0, 0], gu: [INF, INF],
    f: |x| (x[0] - 2.0).powi(2) + (x[1] - 1.0).powi(2),
    g: |x, g| { g[0] = -x[0] - x[1] + 2.0; g[1] = -(x[0] * x[0]) + x[1]; });
hs!(Hs023, x0: [3, 1], xl: [-50, -50], xu: [50, 50], gl: [0, 0, 0, 0, 0], gu: [INF, INF, INF, INF, INF],
f: |x| x[0] * x[0] + x[1] * x[1],
g: |x, g| {
    g[0] = x[0] + x[1] - 1.0;
    g[1] = x[0] * x[0] + x[1] * x[1] - 1.0;
    g[2] = x[0] * x[0] * 9.0 + x[1] * x[1] - 9.0;
    g[3] = x[0] * x[0] - x[1];
    g[4] = x[1] * x[1] - x[0];
});
hs!(Hs024, x0: [1, 0.5], xl: [0, 0], xu: [INF, INF], gl: [0, 0, 0], gu: [INF, INF, INF],
f: |x| ((x[0] - 3.0).powi(2) - 9.0) * x[1].powi(3) / (27.0 * S3),
g: |x, g| {
    g[0] = x[0] / S3 - x[1];
    g[1] = x[0] + x[1] * S3;
    g[2] = -x[0] - x[1] * S3 + 6.0;
});
hs!(Hs029, x0: [1, 1, 1], xl: [-INF, -INF, -INF], xu: [INF, INF, INF], gl: [0], gu: [INF],
    f: |x| -(x[0] * x[1] * x[2]),
    g: |x, g| { g[0] = -(x[0] * x[0]) - x[1] * x[1] * 2.0 - x[2] * x[2] * 4.0 + 48.0; });
hs!(Hs030, x0: [1, 1, 1], xl: [1, -10, -10], xu: [10, 10, 10], gl: [0], gu: [INF],
    f: |x| x[0] * x[0] + x[1] * x[1] + x[2] * x[2],
    g: |x, g| { g[0] = x[0] * x[0] + x[1] * x[1] - 1.0; });
hs!(Hs031, x0: [1, 1, 1], xl: [-10, 1, -10], xu: [10, 10, 1], gl: [0], gu: [INF],
    f: |x| x[0] * x[0] * 9.0 + x[1] * x[1] + x[2] * x[2] * 9.0,
    g: |x, g| { g[0] = x[0] * x[1] - 1.0; });
hs!(Hs032, x0: [0.1, 0.7, 0.2], xl: [0, 0, 0], xu: [INF, INF, INF], gl: [0, 0], gu: [INF, 0],
f: |x| (x[0] + x[1] * 3.0 + x[2]).powi(2) + (x[0] - x[1]).powi(2) * 4.0,
g: |x, g| {
    g[0] = x[1] * 6.0 + x[2] * 4.0 - x[0].powi(3) - 3.0;
    g[1] = -x[0] - x[1] - x[2] + 1.0;
});
hs!(Hs033, x0: [0, 0, 3], xl: [0, 0, 0], xu: [INF, INF, 5], gl: [0, 0], gu: [INF, INF],
f: |x| (x[0] - 1.0) * (x[0] - 2.0) * (x[0] - 3.0) + x[2],
g: |x, g| {
    g[0] = x[2] * x[2] - x[0] * x[0] - x[1] * x[1];
    g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] - 4.0;
});
hs!(Hs034, x0: [0, 1.05, 2.9], xl: [0, 0, 0], xu: [100, 100, 10], gl: [0, 0], gu: [INF, INF],
    f: |x| -x[0],
    g: |x, g| { g[0] = x[1] - x[0].exp(); g[1] = x[2] - x[1].exp(); });
hs!(Hs035, x0: [0.5, 0.5, 0.5], xl: [0, 0, 0], xu: [INF, INF, INF], gl: [0], gu: [INF],
    f: |x| -(x[0] * 8.0) - x[1] * 6.0 - x[2] * 4.0 + x[0] * x[0] * 2.0 + x[1] * x[1] * 2.0
        + x[2] * x[2] + x[0] * x[1] * 2.0 + x[0] * x[2] * 2.0 + 9.0,
    g: |x, g| { g[0] = -x[0] - x[1] - x[2] * 2.0 + 3.0; });
hs!(Hs036, x0: [10, 10, 10], xl: [0, 0, 0], xu: [20, 11, 42], gl: [0], gu: [INF],
    f: |x| -(x[0] * x[1] * x[2]),
    g: |x, g| { g[0] = -x[0] - x[1] * 2.0 - x[2] * 2.0 + 72.0; });
hs!(Hs037, x0: [10, 10, 10], xl: [0, 0, 0], xu: [42, 42, 42], gl: [0, 0], gu: [INF, INF],
    f: |x| -(x[0] * x[1] * x[2]),
    g: |x, g| { g[0] = -x[0] - x[1] * 2.0 - x[2] * 2.0 + 72.0; g[1] = x[0] + x[1] * 2.0 + x[2] * 2.0; });
hs!(Hs041, x0: [2, 2, 2, 2], xl: [0, 0, 0, 0], xu: [1, 1, 1, 2], gl: [0], gu: [0],
    f: |x| -(x[0] * x[1] * x[2]) + 2.0,
    g: |x, g| { g[0] = x[0] + x[1] * 2.0 + x[2] * 2.0 - x[3]; });
hs!(Hs043, x0: [0, 0, 0, 0], xl: [-INF, -INF, -INF, -INF], xu: [INF, INF, INF, INF],
gl: [0, 0, 0], gu: [INF, INF, INF],
f: |x| x[0] * x[0] + x[1] * x[1] + x[2] * x[2] * 2.0 + x[3] * x[3]
    - x[0] * 5.0 - x[1] * 5.0 - x[2] * 21.0 + x[3] * 7.0,
g: |x, g| {
    g[0] = -(x[0] * x[0]) - x[1] * x[1] - x[2] * x[2] - x[3] * x[3] - x[0] + x[1] - x[2] + x[3] + 8.0;
    g[1] = -(x[0] * x[0]) - x[1] * x[1] * 2.0 - x[2] * x[2] - x[3] * x[3] * 2.0 + x[0] + x[3] + 10.0;
    g[2] = -(x[0] * x[0] * 2.0) - x[1] * x[1] - x[2] * x[2] - x[0] * 2.0 + x[1] + x[3] + 5.0;
});
hs!(Hs065, x0: [-5, 5, 0], xl: [-4.5, -4.5, -5], xu: [4.5, 4.5, 5], gl: [0], gu: [INF],
    f: |x| (x[0] - x[1]).powi(2) + (x[0] + x[1] - 10.0).powi(2) / 9.0 + (x[2] - 5.0).powi(2),
    g: |x, g| { g[0] = -(x[0] * x[0]) - x[1] * x[1] - x[2] * x[2] + 48.0; });
hs!(Hs071, x0: [1, 5, 5, 1], xl: [1, 1, 1, 1], xu: [5, 5, 5, 5], gl: [25, 40], gu: [INF, 40],
f: |x| x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2],
g: |x, g| {
    g[0] = x[0] * x[1] * x[2] * x[3];
    g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
});
hs!(Hs076, x0: [0.5, 0.5, 0.5, 0.5], xl: [0, 0, 0, 0], xu: [INF, INF, INF, INF],
gl: [0, 0, 0], gu: [INF, INF, INF],
f: |x| x[0] * x[0] + x[1] * x[1] * 0.5 + x[2] * x[2] + x[3] * x[3] * 0.5 - x[0] * x[2]
    + x[2] * x[3] - x[0] - x[1] * 3.0 + x[2] - x[3],
g: |x, g| {
    g[0] = -x[0] - x[1] * 2.0 - x[2] - x[3] + 5.0;
    g[1] = -(x[0] * 3.0) - x[1] - x[2] * 2.0 + x[3] + 4.0;
    g[2] = x[1] + x[2] * 4.0 - 1.5;
});
hs!(Hs100, x0: [1, 2, 0, 4, 0, 1, 1], xl: [-INF, -INF, -INF, -INF, -INF, -INF, -INF],
xu: [INF, INF, INF, INF, INF, INF, INF], gl: [0, 0, 0, 0], gu: [INF, INF, INF, INF],
f: |x| (x[0] - 10.0).powi(2) + (x[1] - 12.0).powi(2) * 5.0 + x[2].powi(4) + (x[3] - 11.0).powi(2) * 3.0
    + x[4].powi(6) * 10.0 + x[5] * x[5] * 7.0 + x[6].powi(4) - x[5] * x[6] * 4.0 - x[5] * 10.0 - x[6] * 8.0,
g: |x, g| {
    g[0] = -(x[0] * x[0] * 2.0) - x[1].powi(4) * 3.0 - x[2] - x[3] * x[3] * 4.0 - x[4] * 5.0 + 127.0;
    g[1] = -(x[0] * 7.0) - x[1] * 3.0 - x[2] * x[2] * 10.0 - x[3] + x[4] + 282.0;
    g[2] = -(x[0] * 23.0) - x[1] * x[1] - x[5] * x[5] * 6.0 + x[6] * 8.0 + 196.0;
    g[3] = -(x[0] * x[0] * 4.0) - x[1] * x[1] + x[0] * x[1] * 3.0 - x[2] * x[2] * 2.0 - x[5] * 5.0 + x[6] * 11.0;
});

/// hs016's bounds are -0.5 <= x1 <= 0.5, x2 <= 1 (Hock & Schittkowski; the
/// set had -2 until 2026-12-21). From the standard start the iterates reach
/// the vertex x = (-0.5, 1/√2) (x1 at its bound, `x1 + x2² >= 0` active,
/// both multipliers positive: a strict local minimiser, see `examples/
/// second_order.rs`), f = 100 (1/√2 - 1/4)² + 9/4 = 23.14466; from a start
/// near the literature solution it finds f* = 0.25 at (0.5, 0.25).
const HS016_VERTEX: f64 = 23.1446609407;

#[test]
fn hs016() {
    let s = common::check(
        Hs016,
        HS016_VERTEX,
        Some(&[-0.5, std::f64::consts::FRAC_1_SQRT_2]),
    );
    assert!(s.g[0].abs() < 1e-6 && s.z_l[0] > 0.0);
    let near = common::run_from(Hs016, &[0.4, 0.4]);
    assert!(near.status.is_success());
    assert!((near.objective - 0.25).abs() < 1e-6, "{}", near.objective);
}
/// With the inertia correction's `δw` weighed by the condensed diagonal
/// (`Regularization::Scaled`, not the default) the same standard start
/// reaches the literature optimum f* = 0.25; with `δw I` the vertex above.
#[test]
fn hs016_scaled_regularization_reaches_the_literature_optimum() {
    use solver::{AutoDiff, Options, Regularization, solve};
    let end = |regularization| {
        let opt = Options {
            regularization,
            ..Options::default()
        };
        let s = solve(&AutoDiff::new(Hs016), &opt, None);
        assert!(s.status.is_success(), "{:?}", s.status);
        s.objective
    };
    let scaled = end(Regularization::Scaled);
    assert!((scaled - 0.25).abs() < 1e-6, "{scaled}");
    let identity = end(Regularization::Identity);
    assert!(
        (identity - HS016_VERTEX).abs() < 1e-6 * HS016_VERTEX,
        "{identity}"
    );
}
/// The literature optimum 81.5 - 25√3 is at (0.5, √3/2); from the standard
/// start the iterates reach the mirror local minimiser (-0.5, √3/2) with
/// f = 40.19873 (x1 at its lower bound, x1² + x2² >= 1 active). From a start
/// on the right-hand side the literature optimum is found.
#[test]
fn hs020() {
    let s = common::check(Hs020, 83.5 - 25.0 * S3, Some(&[-0.5, S3 / 2.0]));
    assert!(s.z_l[0] > 0.0);
    let near = common::run_from(Hs020, &[0.4, 1.0]);
    assert!(near.status.is_success());
    assert!(
        (near.objective - (81.5 - 25.0 * S3)).abs() < 1e-6 * 38.2,
        "{}",
        near.objective
    );
}
#[test]
fn hs071() {
    common::check(
        Hs071,
        17.0140173,
        Some(&[1.0, 4.7429994, 3.8211503, 1.3794082]),
    );
}

hs_table! {
    hs010: Hs010 => -1.0, Some(&[0.0, 1.0]);
    hs011: Hs011 => -8.498464223, None;
    hs012: Hs012 => -30.0, Some(&[2.0, 3.0]);
    hs014: Hs014 => 9.0 - 2.875 * 7f64.sqrt(), None;
    hs015: Hs015 => 306.5, Some(&[0.5, 2.0]);
    hs017: Hs017 => 1.0, Some(&[0.0, 0.0]);
    hs018: Hs018 => 5.0, Some(&[250f64.sqrt(), 2.5f64.sqrt()]);
    hs019: Hs019 => -6961.81381, None;
    hs021: Hs021 => -99.96, Some(&[2.0, 0.0]);
    hs022: Hs022 => 1.0, Some(&[1.0, 1.0]);
    hs023: Hs023 => 2.0, Some(&[1.0, 1.0]);
    hs024: Hs024 => -1.0, Some(&[3.0, S3]);
    hs029: Hs029 => -16.0 * std::f64::consts::SQRT_2, None;
    hs030: Hs030 => 1.0, None;
    hs031: Hs031 => 6.0, None;
    hs032: Hs032 => 1.0, Some(&[0.0, 0.0, 1.0]);
    hs033: Hs033 => std::f64::consts::SQRT_2 - 6.0, None;
    hs034: Hs034 => -(10f64.ln().ln()), None;
    hs035: Hs035 => 1.0 / 9.0, Some(&[4.0 / 3.0, 7.0 / 9.0, 4.0 / 9.0]);
    hs036: Hs036 => -3300.0, Some(&[20.0, 11.0, 15.0]);
    hs037: Hs037 => -3456.0, Some(&[24.0, 12.0, 12.0]);
    hs041: Hs041 => 52.0 / 27.0, None;
    hs043: Hs043 => -44.0, Some(&[0.0, 1.0, 2.0, -1.0]);
    hs065: Hs065 => 0.9535288567, None;
    hs076: Hs076 => -4.681818181, None;
    hs100: Hs100 => 680.6300573, None;
    ; extra:
    hs016: Hs016 => HS016_VERTEX;
    hs020: Hs020 => 83.5 - 25.0 * S3;
    hs071: Hs071 => 17.0140173;
}
