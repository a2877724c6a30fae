//! The seed report's equations (4), (17), (18), (21)–(27) against the derivation: the
//! corrected closed forms agree with the derived model at random states, and where the
//! report's print differs, an invariant shows the print is wrong.

use crate::common;

use common::*;
use model_dsl::runtime::Model;
use std::f64::consts::PI;

const EPS: f64 = 0.07;

#[test]
fn eq4_mass_matrix_and_gravity() {
    let m = models::Biped2::default();
    check(100, 11, state(), |(q, dq)| {
        assert_eq!(m.mass_matrix(&q), vec![1.0, EPS, EPS, EPS]);
        let h = m.bias(&q, &dq);
        assert!((h[0] + q[0].sin()).abs() < 1e-15 && h[1].abs() < 1e-15);
        Ok(())
    });
    assert_eq!(m.input_map(), vec![0.0, 1.0]);
}

/// Corrected (18): dq+ = {[1 1; 0 -1] - k [1+cos q2, 1; -1-cos q2, -1]} dq-, k = (1-2ε)/(1-ε).
fn eq18(q2: f64, dq: &[f64], sign: f64) -> [f64; 2] {
    let k = sign * (1.0 - 2.0 * EPS) / (1.0 - EPS);
    let c = 1.0 + q2.cos();
    [
        (1.0 - k * c) * dq[0] + (1.0 - k) * dq[1],
        k * c * dq[0] + (-1.0 + k) * dq[1],
    ]
}

/// Angular momentum about the landing foot before impact, and after (new labels), biped2.
fn momenta(q: &[f64], dq: &[f64], dqp: &[f64]) -> (f64, f64) {
    let before = -(1.0 - 2.0 * EPS) * q[1].cos() * dq[0] + EPS * (2.0 * dq[0] + dq[1]);
    let after = (1.0 - 2.0 * EPS) * dqp[0] + EPS * dqp[0] + EPS * (dqp[0] + dqp[1]);
    (before, after)
}

#[test]
fn eq17_eq18_impact_map_and_the_sign_of_the_reports_18() {
    let m = models::Biped2::default();
    check(200, 12, pre_impact_state(), |(q, dq)| {
        let im = m.impact(&q, &dq).unwrap();
        // (17)
        assert!((im.q_plus[0] - (q[0] + q[1] - PI)).abs() < 1e-14);
        assert!((im.q_plus[1] - (2.0 * PI - q[1])).abs() < 1e-14);
        // (18), corrected sign.
        let ours = eq18(q[1], &dq, 1.0);
        assert!((im.dq_plus[0] - ours[0]).abs() < 1e-12 && (im.dq_plus[1] - ours[1]).abs() < 1e-12);
        let (l0, l1) = momenta(&q, &dq, &im.dq_plus);
        assert!((l0 - l1).abs() < 1e-12);
        // The report's print (+k) breaks the angular momentum about the landing foot.
        let printed = eq18(q[1], &dq, -1.0);
        let (_, lp) = momenta(&q, &dq, &printed);
        // (It differs from ours by 2k((1 + cos q2) dq1 + dq2) in dq1+.)
        if ((1.0 + q[1].cos()) * dq[0] + dq[1]).abs() > 0.05 {
            assert!(
                (l0 - lp).abs() > 1e-3,
                "the report's (18) would conserve momentum here"
            );
        }
        Ok(())
    });
}

#[test]
fn eq21_to_eq25_flat_inverse() {
    let m = models::Biped2::default();
    let ys = (
        -1.0..1.0f64,
        -1.0..1.0f64,
        -0.95..0.95f64,
        -2.0..2.0f64,
        -2.0..2.0f64,
    );
    check(200, 13, ys, |(y0, y1, y2, y3, y4)| {
        let y = [y0, y1, y2, y3, y4];
        let p = m.flat_inverse(&y).unwrap();
        let s = (1.0 - y[2] * y[2]).sqrt();
        let q1 = y[2].asin(); // (21)
        let q2 = (y[0] - q1) / EPS; // (22)
        let dq1 = y[3] / s; // (23) corrected: y3 in the numerator
        let dq2 = (y[1] - dq1) / EPS; // (24) with the corrected (23)
        let u = y[2] - (1.0 - EPS) / s * (y[4] + y[2] * y[3] * y[3] / (1.0 - y[2] * y[2])); // (25) corrected
        for (a, b) in [
            (p.q[0], q1),
            (p.q[1], q2),
            (p.dq[0], dq1),
            (p.dq[1], dq2),
            (p.u[0], u),
        ] {
            assert!(rel(a, b) < 1e-11, "{a} vs {b}");
        }
        Ok(())
    });
}

#[test]
fn eq26_eq27_ground_reaction_and_swing_foot_height() {
    let m = models::Biped2::default();
    let cases = (state(), -1.0..1.0f64, -1.0..1.0f64);
    check(200, 14, cases, |((q, dq), a1, a2)| {
        let ddq = [a1, a2];
        // (27)
        let h = m.swing_foot(&q)[1];
        assert!((h - (q[0].cos() + (q[0] + q[1]).cos())).abs() < 1e-14);
        // (26) corrected: N/(2mg) = 1 - (1-2ε)(cos q1 dq1² + sin q1 ddq1); here 2mg = 1.
        let n = m.ground_reaction(&q, &dq, &ddq)[1];
        let want = 1.0 - (1.0 - 2.0 * EPS) * (q[0].cos() * dq[0] * dq[0] + q[0].sin() * ddq[0]);
        assert!((n - want).abs() < 1e-13, "{n} vs {want}");
        // Independent check: N = total mass × (hip's vertical acceleration + g).
        let zdd = -q[0].sin() * ddq[0] - q[0].cos() * dq[0] * dq[0];
        assert!((n - (1.0 - 2.0 * EPS) * (zdd + 1.0 / (1.0 - 2.0 * EPS))).abs() < 1e-13);
        Ok(())
    });
}
