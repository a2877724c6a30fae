//! Hock–Schittkowski problems with equality constraints.
use crate::common;
use common::INF;

const S2: f64 = std::f64::consts::SQRT_2;

hs!(Hs006, x0: [-1.2, 1], xl: [-INF, -INF], xu: [INF, INF], gl: [0], gu: [0],
    f: |x| (x[0] - 1.0).powi(2), g: |x, g| { g[0] = (x[1] - x[0] * x[0]) * 10.0; });
hs!(Hs007, x0: [2, 2], xl: [-INF, -INF], xu: [INF, INF], gl: [0], gu: [0],
    f: |x| (x[0] * x[0] + 1.0).ln() - x[1],
    g: |x, g| { g[0] = (x[0] * x[0] + 1.0).powi(2) + x[1] * x[1] - 4.0; });
hs!(Hs008, x0: [2, 1], xl: [-INF, -INF], xu: [INF, INF], gl: [0, 0], gu: [0, 0],
    f: |x| x[0] * 0.0 - 1.0,
    g: |x, g| { g[0] = x[0] * x[0] + x[1] * x[1] - 25.0; g[1] = x[0] * x[1] - 9.0; });
hs!(Hs009, x0: [0, 0], xl: [-INF, -INF], xu: [INF, INF], gl: [0], gu: [0],
    f: |x| (x[0] * (std::f64::consts::PI / 12.0)).sin() * (x[1] * (std::f64::consts::PI / 16.0)).cos(),
    g: |x, g| { g[0] = x[0] * 4.0 - x[1] * 3.0; });
hs!(Hs026, x0: [-2.6, 2, 2], xl: [-INF, -INF, -INF], xu: [INF, INF, INF], gl: [0], gu: [0],
    f: |x| (x[0] - x[1]).powi(2) + (x[1] - x[2]).powi(4),
    g: |x, g| { g[0] = (x[1] * x[1] + 1.0) * x[0] + x[2].powi(4) - 3.0; });
hs!(Hs027, x0: [2, 2, 2], xl: [-INF, -INF, -INF], xu: [INF, INF, INF], gl: [0], gu: [0],
    f: |x| (x[0] - 1.0).powi(2) * 0.01 + (x[1] - x[0] * x[0]).powi(2),
    g: |x, g| { g[0] = x[0] + x[2] * x[2] + 1.0; });
hs!(Hs028, x0: [-4, 1, 1], xl: [-INF, -INF, -INF], xu: [INF, INF, INF], gl: [0], gu: [0],
    f: |x| (x[0] + x[1]).powi(2) + (x[1] + x[2]).powi(2),
    g: |x, g| { g[0] = x[0] + x[1] * 2.0 + x[2] * 3.0 - 1.0; });
hs!(Hs039, x0: [2, 2, 2, 2], xl: [-INF, -INF, -INF, -INF], xu: [INF, INF, INF, INF], gl: [0, 0], gu: [0, 0],
    f: |x| -x[0],
    g: |x, g| { g[0] = x[1] - x[0].powi(3) - x[2] * x[2]; g[1] = x[0] * x[0] - x[1] - x[3] * x[3]; });
hs!(Hs040, x0: [0.8, 0.8, 0.8, 0.8], xl: [-INF, -INF, -INF, -INF], xu: [INF, INF, INF, INF],
gl: [0, 0, 0], gu: [0, 0, 0],
f: |x| -(x[0] * x[1] * x[2] * x[3]),
g: |x, g| {
    g[0] = x[0].powi(3) + x[1] * x[1] - 1.0;
    g[1] = x[0] * x[0] * x[3] - x[2];
    g[2] = x[3] * x[3] - x[1];
});
hs!(Hs042, x0: [1, 1, 1, 1], xl: [-INF, -INF, -INF, -INF], xu: [INF, INF, INF, INF], gl: [0, 0], gu: [0, 0],
    f: |x| (x[0] - 1.0).powi(2) + (x[1] - 2.0).powi(2) + (x[2] - 3.0).powi(2) + (x[3] - 4.0).powi(2),
    g: |x, g| { g[0] = x[0] - 2.0; g[1] = x[2] * x[2] + x[3] * x[3] - 2.0; });
hs!(Hs046, x0: [S2 / 2.0, 1.75, 0.5, 2, 2], xl: [-INF, -INF, -INF, -INF, -INF], xu: [INF, INF, INF, INF, INF],
gl: [0, 0], gu: [0, 0],
f: |x| (x[0] - x[1]).powi(2) + (x[2] - 1.0).powi(2) + (x[3] - 1.0).powi(4) + (x[4] - 1.0).powi(6),
g: |x, g| {
    g[0] = x[0] * x[0] * x[3] + (x[3] - x[4]).sin() - 1.0;
    g[1] = x[1] + x[2].powi(4) * x[3] * x[3] - 2.0;
});
hs!(Hs048, x0: [3, 5, -3, 2, -2], xl: [-INF, -INF, -INF, -INF, -INF], xu: [INF, INF, INF, INF, INF],
gl: [0, 0], gu: [0, 0],
f: |x| (x[0] - 1.0).powi(2) + (x[1] - x[2]).powi(2) + (x[3] - x[4]).powi(2),
g: |x, g| {
    g[0] = x[0] + x[1] + x[2] + x[3] + x[4] - 5.0;
    g[1] = x[2] - (x[3] + x[4]) * 2.0 + 3.0;
});
hs!(Hs049, x0: [10, 7, 2, -3, 0.8], xl: [-INF, -INF, -INF, -INF, -INF], xu: [INF, INF, INF, INF, INF],
    gl: [0, 0], gu: [0, 0],
    f: |x| (x[0] - x[1]).powi(2) + (x[2] - 1.0).powi(2) + (x[3] - 1.0).powi(4) + (x[4] - 1.0).powi(6),
    g: |x, g| { g[0] = x[0] + x[1] + x[2] + x[3] * 4.0 - 7.0; g[1] = x[2] + x[4] * 5.0 - 6.0; });
hs!(Hs050, x0: [35, -31, 11, 5, -5], xl: [-INF, -INF, -INF, -INF, -INF], xu: [INF, INF, INF, INF, INF],
gl: [0, 0, 0], gu: [0, 0, 0],
f: |x| (x[0] - x[1]).powi(2) + (x[1] - x[2]).powi(2) + (x[2] - x[3]).powi(4) + (x[3] - x[4]).powi(2),
g: |x, g| {
    g[0] = x[0] + x[1] * 2.0 + x[2] * 3.0 - 6.0;
    g[1] = x[1] + x[2] * 2.0 + x[3] * 3.0 - 6.0;
    g[2] = x[2] + x[3] * 2.0 + x[4] * 3.0 - 6.0;
});
hs!(Hs051, x0: [2.5, 0.5, 2, -1, 0.5], xl: [-INF, -INF, -INF, -INF, -INF], xu: [INF, INF, INF, INF, INF],
    gl: [0, 0, 0], gu: [0, 0, 0],
    f: |x| (x[0] - x[1]).powi(2) + (x[1] + x[2] - 2.0).powi(2) + (x[3] - 1.0).powi(2) + (x[4] - 1.0).powi(2),
    g: |x, g| { g[0] = x[0] + x[1] * 3.0 - 4.0; g[1] = x[2] + x[3] - x[4] * 2.0; g[2] = x[1] - x[4]; });
hs!(Hs052, x0: [2, 2, 2, 2, 2], xl: [-INF, -INF, -INF, -INF, -INF], xu: [INF, INF, INF, INF, INF],
    gl: [0, 0, 0], gu: [0, 0, 0],
    f: |x| (x[0] * 4.0 - x[1]).powi(2) + (x[1] + x[2] - 2.0).powi(2) + (x[3] - 1.0).powi(2) + (x[4] - 1.0).powi(2),
    g: |x, g| { g[0] = x[0] + x[1] * 3.0; g[1] = x[2] + x[3] - x[4] * 2.0; g[2] = x[1] - x[4]; });
hs!(Hs053, x0: [2, 2, 2, 2, 2], xl: [-10, -10, -10, -10, -10], xu: [10, 10, 10, 10, 10],
    gl: [0, 0, 0], gu: [0, 0, 0],
    f: |x| (x[0] - x[1]).powi(2) + (x[1] + x[2] - 2.0).powi(2) + (x[3] - 1.0).powi(2) + (x[4] - 1.0).powi(2),
    g: |x, g| { g[0] = x[0] + x[1] * 3.0; g[1] = x[2] + x[3] - x[4] * 2.0; g[2] = x[1] - x[4]; });
hs!(Hs060, x0: [2, 2, 2], xl: [-10, -10, -10], xu: [10, 10, 10], gl: [0], gu: [0],
    f: |x| (x[0] - 1.0).powi(2) + (x[0] - x[1]).powi(2) + (x[1] - x[2]).powi(4),
    g: |x, g| { g[0] = x[0] * (x[1] * x[1] + 1.0) + x[2].powi(4) - 4.0 - 3.0 * S2; });
hs!(Hs077, x0: [2, 2, 2, 2, 2], xl: [-INF, -INF, -INF, -INF, -INF], xu: [INF, INF, INF, INF, INF],
gl: [0, 0], gu: [0, 0],
f: |x| (x[0] - 1.0).powi(2) + (x[0] - x[1]).powi(2) + (x[2] - 1.0).powi(2)
    + (x[3] - 1.0).powi(4) + (x[4] - 1.0).powi(6),
g: |x, g| {
    g[0] = x[0] * x[0] * x[3] + (x[3] - x[4]).sin() - 2.0 * S2;
    g[1] = x[1] + x[2].powi(4) * x[3] * x[3] - 8.0 - S2;
});
hs!(Hs078, x0: [-2, 1.5, 2, -1, -1], xl: [-INF, -INF, -INF, -INF, -INF], xu: [INF, INF, INF, INF, INF],
gl: [0, 0, 0], gu: [0, 0, 0],
f: |x| x[0] * x[1] * x[2] * x[3] * x[4],
g: |x, g| {
    g[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] + x[4] * x[4] - 10.0;
    g[1] = x[1] * x[2] - x[3] * x[4] * 5.0;
    g[2] = x[0].powi(3) + x[1].powi(3) + 1.0;
});
hs!(Hs079, x0: [2, 2, 2, 2, 2], xl: [-INF, -INF, -INF, -INF, -INF], xu: [INF, INF, INF, INF, INF],
gl: [0, 0, 0], gu: [0, 0, 0],
f: |x| (x[0] - 1.0).powi(2) + (x[0] - x[1]).powi(2) + (x[1] - x[2]).powi(2)
    + (x[2] - x[3]).powi(4) + (x[3] - x[4]).powi(4),
g: |x, g| {
    g[0] = x[0] + x[1] * x[1] + x[2].powi(3) - 2.0 - 3.0 * S2;
    g[1] = x[1] - x[2] * x[2] + x[3] + 2.0 - 2.0 * S2;
    g[2] = x[0] * x[4] - 2.0;
});

#[test]
fn hs042() {
    common::check(
        Hs042,
        28.0 - 10.0 * S2,
        Some(&[2.0, 2.0, 0.6 * S2, 0.8 * S2]),
    );
}

hs_table! {
    hs006: Hs006 => 0.0, Some(&[1.0, 1.0]);
    hs007: Hs007 => -(3f64.sqrt()), Some(&[0.0, 3f64.sqrt()]);
    hs008: Hs008 => -1.0, None;
    hs009: Hs009 => -0.5, None;
    hs026: Hs026 => 0.0, None;
    hs027: Hs027 => 0.04, Some(&[-1.0, 1.0, 0.0]);
    hs028: Hs028 => 0.0, Some(&[0.5, -0.5, 0.5]);
    hs039: Hs039 => -1.0, Some(&[1.0, 1.0, 0.0, 0.0]);
    hs040: Hs040 => -0.25, None;
    hs046: Hs046 => 0.0, None;
    hs048: Hs048 => 0.0, Some(&[1.0; 5]);
    hs049: Hs049 => 0.0, None;
    hs050: Hs050 => 0.0, Some(&[1.0; 5]);
    hs051: Hs051 => 0.0, Some(&[1.0; 5]);
    hs052: Hs052 => 1859.0 / 349.0, None;
    hs053: Hs053 => 176.0 / 43.0, None;
    hs060: Hs060 => 0.03256820025, None;
    hs077: Hs077 => 0.2415051288, None;
    hs078: Hs078 => -2.919700, None;
    hs079: Hs079 => 0.0787768209, None;
    ; extra:
    hs042: Hs042 => 28.0 - 10.0 * S2;
}
