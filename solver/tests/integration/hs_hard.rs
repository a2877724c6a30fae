//! Hock–Schittkowski problems that exposed robustness defects (issue 8):
//! hs054 (badly scaled, x ~ 1e8), hs099 (termination at the μ floor),
//! hs109 (creeping line search). Formulas from Hock & Schittkowski (1981).
use crate::common;
use common::INF;

hs!(Hs054, x0: [6e3, 1.5, 4e6, 2, 3e-3, 5e7], xl: [0, -10, 0, 0, -1, 0],
    xu: [2e4, 10, 1e7, 20, 1, 2e8], gl: [1.76e4], gu: [1.76e4],
    f: |x| {
        let (y1, y2) = (x[0] - 1e4, x[1] - 1.0);
        let h = (y1 * y1 / 6.4e7 + y1 * y2 / 2e4 + y2 * y2) / 0.96
            + (x[2] - 2e6).powi(2) / 4.9e13
            + (x[3] - 10.0).powi(2) / 2.5e3
            + (x[4] - 1e-3).powi(2) / 2.5e-3
            + (x[5] - 1e8).powi(2) / 2.5e17;
        -(h * -0.5).exp()
    },
    g: |x, g| { g[0] = x[0] + x[1] * 4e3; });

/// Times and accelerations of hs099.
const T99: [f64; 8] = [0.0, 25.0, 50.0, 100.0, 150.0, 200.0, 290.0, 380.0];
const A99: [f64; 8] = [0.0, 50.0, 50.0, 75.0, 75.0, 75.0, 100.0, 100.0];

/// hs099's recursions r_8, q_8, s_8 (Hock & Schittkowski's p. 114).
fn hs099_rqs<D: num_dual::DualNum<Primitive = f64> + Copy>(x: &[D]) -> (D, D, D) {
    let (mut r, mut q, mut s) = (D::from(0.0), D::from(0.0), D::from(0.0));
    for i in 1..8 {
        let dt = T99[i] - T99[i - 1];
        let acc = x[i - 1].sin() * A99[i] - 32.0;
        r += x[i - 1].cos() * (A99[i] * dt);
        q += acc * (0.5 * dt * dt) + s * dt;
        s += acc * dt;
    }
    (r, q, s)
}

hs!(Hs099, x0: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5], xl: [0, 0, 0, 0, 0, 0, 0],
    xu: [1.58, 1.58, 1.58, 1.58, 1.58, 1.58, 1.58], gl: [1e5, 1e3], gu: [1e5, 1e3],
    f: |x| { let (r, _, _) = hs099_rqs(x); -(r * r) },
    g: |x, g| { let (_, q, s) = hs099_rqs(x); g[0] = q; g[1] = s; });

const A109: f64 = 50.176;

hs!(Hs109, x0: [0, 0, 0, 0, 0, 0, 0, 0, 0],
xl: [0, 0, -0.55, -0.55, 196, 196, 196, -400, -400],
xu: [INF, INF, 0.55, 0.55, 252, 252, 252, 800, 800],
gl: [-0.55, 0, 0, 0, 0, 0, 0, 0, 0], gu: [0.55, INF, INF, 0, 0, 0, 0, 0, 0],
f: |x| x[0] * 3.0 + x[0].powi(3) * 1e-6 + x[1] * 2.0 + x[1].powi(3) * (0.522074e-6),
g: |x, g| {
    let (b, c) = (0.25f64.sin(), 0.25f64.cos());
    let q = 0.7533e-3 * A109;
    g[0] = x[3] - x[2];
    g[1] = -(x[0] * x[0]) - x[7] * x[7] + 2.25e6;
    g[2] = -(x[1] * x[1]) - x[8] * x[8] + 2.25e6;
    g[3] = x[4] * x[5] * (-x[2] - 0.25).sin() + x[4] * x[6] * (-x[3] - 0.25).sin()
        + x[4] * x[4] * (2.0 * b) - x[0] * A109 + 400.0 * A109;
    g[4] = x[4] * x[5] * (x[2] - 0.25).sin() + x[5] * x[6] * (x[2] - x[3] - 0.25).sin()
        + x[5] * x[5] * (2.0 * b) - x[1] * A109 + 400.0 * A109;
    g[5] = x[4] * x[6] * (x[3] - 0.25).sin() + x[5] * x[6] * (x[3] - x[2] - 0.25).sin()
        + x[6] * x[6] * (2.0 * b) + 881.779 * A109;
    g[6] = x[7] * A109 + x[4] * x[5] * (-x[2] - 0.25).cos()
        + x[4] * x[6] * (-x[3] - 0.25).cos() - 200.0 * A109
        - x[4] * x[4] * (2.0 * c) + x[4] * x[4] * q;
    g[7] = x[8] * A109 + x[4] * x[5] * (x[2] - 0.25).cos()
        + x[5] * x[6] * (x[2] - x[3] - 0.25).cos() - 200.0 * A109
        - x[5] * x[5] * (2.0 * c) + x[5] * x[5] * q;
    g[8] = x[4] * x[6] * (x[3] - 0.25).cos() + x[5] * x[6] * (x[3] - x[2] - 0.25).cos()
        - 22.938 * A109 - x[6] * x[6] * (2.0 * c) + x[6] * x[6] * q;
});

hs_table! {
    hs054: Hs054 => -(-27.0f64 / 280.0).exp(), Some(&[91600.0 / 7.0, 79.0 / 70.0, 2e6, 10.0, 1e-3, 1e8]);
    hs099: Hs099 => -0.831079892e9, None;
    hs109: Hs109 => 5362.06928, None;
}

/// hs109's creeping line search: the watchdog (10 shortened steps in a row,
/// then up to 3 full steps judged against the stored iterate) brings it from
/// 172 iterations (126 in restoration, creep detection alone) to 102 (32).
#[test]
fn hs109_watchdog() {
    let s = common::run(Hs109);
    assert!(s.status.is_solved(), "{:?}", s.status);
    assert!(
        s.stats.iterations <= 120 && s.stats.restoration_iterations <= 50,
        "{} iterations, {} in restoration",
        s.stats.iterations,
        s.stats.restoration_iterations
    );
}
