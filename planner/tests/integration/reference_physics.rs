//! Invariant tests of the hand-derived reference biped2.

use model_dsl::runtime::Model;
use planner::ReferenceBiped2;
use std::f64::consts::PI;

fn model() -> ReferenceBiped2 {
    ReferenceBiped2::default()
}

#[test]
fn flat_inverse_inverts_flat_derivatives() {
    let m = model();
    let (q, dq): ([f64; 2], [f64; 2]) = ([0.21, 2.6], [-0.7, 1.3]);
    let y = m.flat_derivatives(&q, &dq).unwrap();
    let p = m
        .flat_inverse::<f64>(&[y[0], y[1], y[2], y[3], 0.37])
        .unwrap();
    for i in 0..2 {
        assert!((p.q[i] - q[i]).abs() < 1e-12);
        assert!((p.dq[i] - dq[i]).abs() < 1e-12);
    }
    // The recovered motion satisfies the equations of motion with the recovered u.
    let d = m.mass_matrix(&p.q);
    let b = m.bias(&p.q, &p.dq);
    let r0 = d[0] * p.ddq[0] + d[1] * p.ddq[1] + b[0];
    let r1 = d[2] * p.ddq[0] + d[3] * p.ddq[1] + b[1] - p.u[0];
    assert!(r0.abs() < 1e-12 && r1.abs() < 1e-12, "{r0} {r1}");
    // ÿ outside the domain gives NaN, not a panic.
    assert!(m.flat_inverse::<f64>(&[0.0, 0.0, 1.5, 0.0, 0.0]).unwrap().q[0].is_nan());
}

#[test]
fn ground_reaction_is_weight_at_rest() {
    let f = model().ground_reaction(&[0.0, PI], &[0.0, 0.0], &[0.0, 0.0]);
    assert!(f[0].abs() < 1e-15 && (f[1] - 1.0).abs() < 1e-15);
}

#[test]
fn unforced_motion_conserves_energy() {
    // Semi-analytic: integrate with small RK4 steps and check T + V.
    let m = model();
    let acc = |q: [f64; 2], dq: [f64; 2]| {
        let d = m.mass_matrix(&q);
        let b = m.bias(&q, &dq);
        let det = d[0] * d[3] - d[1] * d[2];
        [
            (-d[3] * b[0] + d[1] * b[1]) / det,
            (d[2] * b[0] - d[0] * b[1]) / det,
        ]
    };
    let energy = |z: [f64; 4]| m.kinetic_energy(&z[..2], &z[2..]) + m.potential_energy(&z[..2]);
    let f = |z: [f64; 4]| {
        let a = acc([z[0], z[1]], [z[2], z[3]]);
        [z[2], z[3], a[0], a[1]]
    };
    let mut z = [0.1, 2.9, -0.3, 0.8];
    let e0 = energy(z);
    let h = 1e-3;
    for _ in 0..1000 {
        let k1 = f(z);
        let k2 = f(std::array::from_fn(|i| z[i] + 0.5 * h * k1[i]));
        let k3 = f(std::array::from_fn(|i| z[i] + 0.5 * h * k2[i]));
        let k4 = f(std::array::from_fn(|i| z[i] + h * k3[i]));
        z = std::array::from_fn(|i| z[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    assert!((energy(z) - e0).abs() < 1e-10, "{} vs {e0}", energy(z));
}

#[test]
fn impact_conserves_momenta_and_relabels() {
    let m = model();
    let eps = m.eps;
    let mass = 1.0 - 2.0 * eps;
    let q1 = -PI / 9.0;
    let q = [q1, PI - 2.0 * q1];
    let dq = [-0.4, 0.2];
    let imp = m.impact(&q, &dq).unwrap();
    // Relabelling of the angles (seed eq 17).
    assert!((imp.q_plus[0] - (q[0] + q[1] - PI)).abs() < 1e-14);
    assert!((imp.q_plus[1] - (2.0 * PI - q[1])).abs() < 1e-14);
    // Trailing leg: its angular momentum about the hip (COM at the hip) is
    // conserved, so the new swing leg's absolute rate equals the old q̇1.
    let swing_rate = imp.dq_plus[0] + imp.dq_plus[1];
    assert!((swing_rate - dq[0]).abs() < 1e-12, "{swing_rate}");
    // Whole-robot angular momentum about the landing foot is conserved
    // (counter-clockwise positive; the angles grow clockwise, hence −ε q̇).
    let foot = m.swing_foot(&q);
    let hip = [q[0].sin(), q[0].cos()];
    let r = [hip[0] - foot[0], hip[1] - foot[1]];
    let v_minus = [q[0].cos() * dq[0], -q[0].sin() * dq[0]];
    let l_minus =
        mass * (r[0] * v_minus[1] - r[1] * v_minus[0]) - eps * dq[0] - eps * (dq[0] + dq[1]);
    // After impact the new stance leg pivots on the landing foot: hip velocity
    // = its rate times the leg vector; the angles are relabelled.
    let (p1, dp1, dp2) = (imp.q_plus[0], imp.dq_plus[0], imp.dq_plus[1]);
    let v_plus = [p1.cos() * dp1, -p1.sin() * dp1];
    let l_plus = mass * (r[0] * v_plus[1] - r[1] * v_plus[0]) - eps * dp1 - eps * (dp1 + dp2);
    assert!((l_plus - l_minus).abs() < 1e-12, "{l_plus} vs {l_minus}");
    // Physical validity at the report's pre-impact state.
    assert!(imp.impulse[1] > 0.0);
    // Energy is lost, not gained.
    let ke_minus = m.kinetic_energy(&q, &dq);
    let ke_plus = m.kinetic_energy(&imp.q_plus, &imp.dq_plus);
    assert!(ke_plus < ke_minus, "{ke_plus} {ke_minus}");
}

/// Angular momentum about the landing foot, before (`pre`) or after impact.
fn momentum_about_landing_foot(
    m: &ReferenceBiped2,
    q: [f64; 2],
    dq: [f64; 2],
    plus: Option<[f64; 2]>,
) -> f64 {
    let mass = 1.0 - 2.0 * m.eps;
    let foot = m.swing_foot(&q);
    let hip = [q[0].sin(), q[0].cos()];
    let r = [hip[0] - foot[0], hip[1] - foot[1]];
    let (a, w1, w2) = match plus {
        None => (q[0], dq[0], dq[0] + dq[1]),
        Some(dp) => (q[0] + q[1] - PI, dp[0], dp[0] + dp[1]),
    };
    let v = [a.cos() * w1, -a.sin() * w1];
    mass * (r[0] * v[1] - r[1] * v[0]) - m.eps * (w1 + w2)
}

#[test]
fn report_eq18_is_checked_not_trusted() {
    // The printed (18) keeps the trailing leg's rate but does not conserve the
    // angular momentum about the landing foot (except by coincidence at the
    // report's own q⁻), so flatwalk uses the derived map.
    let m = model();
    let c = (1.0 - 2.0 * m.eps) / (1.0 - m.eps);
    let q1 = -0.2;
    let (q2, dq): (f64, [f64; 2]) = (PI - 2.0 * q1, [-0.9, 1.7]);
    let imp = m.impact(&[q1, q2], &dq).unwrap();
    let r18 = [
        dq[0] + dq[1] + c * ((1.0 + q2.cos()) * dq[0] + dq[1]),
        -dq[1] + c * (-(1.0 + q2.cos()) * dq[0] - dq[1]),
    ];
    let before = momentum_about_landing_foot(&m, [q1, q2], dq, None);
    let derived =
        momentum_about_landing_foot(&m, [q1, q2], dq, Some([imp.dq_plus[0], imp.dq_plus[1]]));
    let printed = momentum_about_landing_foot(&m, [q1, q2], dq, Some(r18));
    assert!((derived - before).abs() < 1e-12);
    assert!((printed - before).abs() > 1e-3, "{printed} vs {before}");
}
