//! Invariants of the derived models at many random states, for the compiled
//! (`models::Biped2`, `models::Compass`) and the interpreted (`model_dsl::Interpreted`)
//! forms: energy conservation, impact laws, flat round trip, compiled = interpreted,
//! num-dual derivatives = finite differences.

use crate::common;

use common::*;
use model_dsl::Interpreted;
use model_dsl::derive::calc::dt;
use model_dsl::runtime::Model;
use num_dual::Dual64;
use std::cell::Cell;

fn interp(src: &str) -> Interpreted {
    Interpreted::from_source("model", src).expect("model derives")
}

fn energy_is_conserved<M: Model>(m: &M, seed: u64) {
    check(6, seed, state(), |(mut q, mut dq)| {
        let e0 = total_energy(m, &q, &dq);
        for _ in 0..2000 {
            rk4_step(m, &mut q, &mut dq, 1e-3);
        }
        let e1 = total_energy(m, &q, &dq);
        assert!(
            rel(e0, e1) < 1e-9,
            "{}: energy drift {e0} -> {e1}",
            m.name()
        );
        Ok(())
    });
}

#[test]
fn swing_dynamics_conserve_energy_with_zero_input() {
    energy_is_conserved(&models::Biped2::default(), 1);
    energy_is_conserved(&interp(model_dsl::BIPED2_SOURCE), 2);
    // Compass gait in SI units: shorter steps for the same accuracy.
    energy_is_conserved(&models::Compass::default(), 3);
    energy_is_conserved(&models::Biped2Dim::default(), 15);
}

/// Angular momentum (counter-clockwise, in the x–z plane) about `o` of the bodies named
/// in `which` (all if empty), at base velocity `zdot` and coordinate velocities `dq`
/// (old labelling), from the symbolic bodies of the interpreted model.
fn angular_momentum(
    m: &Interpreted,
    which: &[&str],
    q: &[f64],
    dq: &[f64],
    zdot: [f64; 2],
    o: [f64; 2],
) -> f64 {
    let d = m.derivation();
    let mut arena = d.arena.clone();
    let mech = &d.mechanism;
    let env = model_dsl::derive::env_f64(mech, q, dq, &[]);
    let mut l = 0.0;
    for b in mech
        .bodies
        .iter()
        .filter(|b| which.is_empty() || which.contains(&b.name.as_str()))
    {
        let ev = |arena: &model_dsl::expr::Arena, e| arena.eval::<f64>(e, &env).unwrap();
        let r = [ev(&arena, b.com[0]) - o[0], ev(&arena, b.com[1]) - o[1]];
        let vx = dt(&mut arena, b.com[0], &mech.coords);
        let vz = dt(&mut arena, b.com[1], &mech.coords);
        let w = dt(&mut arena, b.angle, &mech.coords);
        let v = [ev(&arena, vx) + zdot[0], ev(&arena, vz) + zdot[1]];
        let mass = ev(&arena, b.mass);
        let inertia = ev(&arena, b.inertia);
        // Angles are measured from the vertical towards +x: clockwise, hence the minus.
        l += mass * (r[0] * v[1] - r[1] * v[0]) - inertia * ev(&arena, w);
    }
    l
}

/// Linear momentum `Σ m v` of all bodies (see [`angular_momentum`]).
fn linear_momentum(m: &Interpreted, q: &[f64], dq: &[f64], zdot: [f64; 2]) -> [f64; 2] {
    let d = m.derivation();
    let mut arena = d.arena.clone();
    let mech = &d.mechanism;
    let env = model_dsl::derive::env_f64(mech, q, dq, &[]);
    let mut p = [0.0; 2];
    for b in &mech.bodies {
        let mass = arena.eval::<f64>(b.mass, &env).unwrap();
        for k in 0..2 {
            let v = dt(&mut arena, b.com[k], &mech.coords);
            p[k] += mass * (arena.eval::<f64>(v, &env).unwrap() + zdot[k]);
        }
    }
    p
}

fn impact_laws_hold(m: &Interpreted, seed: u64) {
    let r = [1.0, 1.0, 0.0, -1.0]; // relabel matrix of both models (checked below)
    check(200, seed, pre_impact_state(), |(q, dq)| {
        let im = m.impact(&q, &dq).unwrap();
        // Kinetic energy never increases.
        let t0 = m.kinetic_energy(&q, &dq);
        let t1 = m.kinetic_energy(&im.q_plus, &im.dq_plus);
        assert!(
            t1 <= t0 * (1.0 + 1e-12) + 1e-15,
            "impact gained energy: {t0} -> {t1}"
        );
        // Lands on the switching surface: the new swing foot (old stance foot) is on the ground.
        let h = m.swing_foot(&im.q_plus)[1];
        assert!(
            h.abs() < 1e-12,
            "after relabelling the swing foot is at height {h}"
        );
        // Old-label post-impact velocities: R is an involution ([1 1; 0 -1]^2 = I).
        let dq_old = [
            r[0] * im.dq_plus[0] + r[1] * im.dq_plus[1],
            r[2] * im.dq_plus[0] + r[3] * im.dq_plus[1],
        ];
        let foot = m.swing_foot(&q);
        // The landing foot does not move after impact.
        let jv = {
            let d = m.derivation();
            let mut arena = d.arena.clone();
            let env = model_dsl::derive::env_f64(&d.mechanism, &q, &dq_old, &[]);
            let c = d.mechanism.contact.as_ref().unwrap().1;
            let vx = dt(&mut arena, c[0], &d.mechanism.coords);
            let vz = dt(&mut arena, c[1], &d.mechanism.coords);
            [
                arena.eval::<f64>(vx, &env).unwrap(),
                arena.eval::<f64>(vz, &env).unwrap(),
            ]
        };
        let z = im.trailing_foot_velocity;
        assert!(
            (z[0] + jv[0]).abs() < 1e-12 && (z[1] + jv[1]).abs() < 1e-12,
            "landing foot slips or rebounds"
        );
        // Whole system's angular momentum about the landing foot is conserved.
        let l0 = angular_momentum(m, &[], &q, &dq, [0.0, 0.0], foot);
        let l1 = angular_momentum(m, &[], &q, &dq_old, z, foot);
        assert!(
            rel(l0, l1) < 1e-12,
            "angular momentum about the landing foot: {l0} -> {l1}"
        );
        // The impulse is the jump of the linear momentum.
        let p0 = linear_momentum(m, &q, &dq, [0.0, 0.0]);
        let p1 = linear_momentum(m, &q, &dq_old, z);
        for k in 0..2 {
            assert!(
                rel(p1[k] - p0[k], im.impulse[k]) < 1e-12,
                "impulse {:?} vs momentum jump",
                im.impulse
            );
        }
        // The trailing leg's angular momentum about the hip is conserved.
        let hip = {
            let d = m.derivation();
            let p = d
                .mechanism
                .points
                .iter()
                .find(|(n, _)| n == "hip")
                .unwrap()
                .1;
            let env = model_dsl::derive::env_f64(&d.mechanism, &q, &[], &[]);
            [
                d.arena.eval::<f64>(p[0], &env).unwrap(),
                d.arena.eval::<f64>(p[1], &env).unwrap(),
            ]
        };
        let a0 = angular_momentum(m, &["stance_leg"], &q, &dq, [0.0, 0.0], hip);
        let a1 = angular_momentum(m, &["stance_leg"], &q, &dq_old, z, hip);
        assert!(
            rel(a0, a1) < 1e-12,
            "trailing leg's angular momentum about the hip: {a0} -> {a1}"
        );
        Ok(())
    });
}

#[test]
fn impact_never_gains_energy_conserves_momenta_and_lands_on_the_surface() {
    for (src, seed) in [
        (model_dsl::BIPED2_SOURCE, 4),
        (model_dsl::COMPASS_SOURCE, 5),
    ] {
        let m = interp(src);
        assert_eq!(
            m.derivation()
                .impact
                .as_ref()
                .unwrap()
                .relabel_jacobian
                .iter()
                .map(|&e| m.derivation().arena.as_f64(e).unwrap())
                .collect::<Vec<_>>(),
            vec![1.0, 1.0, 0.0, -1.0]
        );
        impact_laws_hold(&m, seed);
    }
}

#[test]
fn flat_inverse_round_trips_and_satisfies_the_dynamics() {
    let compiled = models::Biped2::default();
    let interpreted = interp(model_dsl::BIPED2_SOURCE);
    let worst = Cell::new(0.0f64);
    let cases = (
        -1.2..1.2f64,
        0.5..5.5f64,
        -2.0..2.0f64,
        -3.0..3.0f64,
        -2.0..2.0f64,
    );
    check(500, 6, cases, |(q1, q2, dq1, dq2, y4)| {
        let (q, dq) = (vec![q1, q2], vec![dq1, dq2]);
        let y = compiled.flat_derivatives(&q, &dq).unwrap();
        let yy = [y[0], y[1], y[2], y[3], y4];
        for p in [
            compiled.flat_inverse(&yy).unwrap(),
            interpreted.flat_inverse(&yy).unwrap(),
        ] {
            for i in 0..2 {
                worst.set(
                    worst
                        .get()
                        .max((p.q[i] - q[i]).abs())
                        .max((p.dq[i] - dq[i]).abs()),
                );
            }
            // D q̈ + h = B u.
            let d = compiled.mass_matrix(&p.q);
            let h = compiled.bias(&p.q, &p.dq);
            for i in 0..2 {
                let r = d[2 * i] * p.ddq[0] + d[2 * i + 1] * p.ddq[1] + h[i]
                    - if i == 1 { p.u[0] } else { 0.0 };
                assert!(r.abs() < 1e-9, "dynamics residual {r}");
            }
        }
        Ok(())
    });
    assert!(worst.get() < 1e-11, "flat round trip error {}", worst.get());
    // Outside the domain (|ÿ| > 1) the inverse gives NaN, not an error.
    let p = compiled
        .flat_inverse(&[0.0f64, 0.0, 1.5, 0.0, 0.0])
        .unwrap();
    assert!(p.q[0].is_nan());
}

fn agree<A: Model, B: Model>(a: &A, b: &B, seed: u64) {
    let close = |x: &[f64], y: &[f64], what: &str| {
        assert_eq!(x.len(), y.len());
        for (u, v) in x.iter().zip(y) {
            assert!(rel(*u, *v) < 1e-12, "{what}: {x:?} vs {y:?}");
        }
    };
    assert_eq!(a.coordinates(), b.coordinates());
    assert_eq!(a.inputs(), b.inputs());
    assert_eq!(a.parameters(), b.parameters());
    assert_eq!(a.input_map(), b.input_map());
    assert_eq!(a.is_flat(), b.is_flat());
    let cases = (state(), -1.0..1.0f64, -1.0..1.0f64, pre_impact_state());
    check(200, seed, cases, |((q, dq), a1, a2, (qi, dqi))| {
        let ddq = [a1, a2];
        close(&a.mass_matrix(&q), &b.mass_matrix(&q), "mass matrix");
        close(&a.bias(&q, &dq), &b.bias(&q, &dq), "bias");
        close(
            &[a.kinetic_energy(&q, &dq), a.potential_energy(&q)],
            &[b.kinetic_energy(&q, &dq), b.potential_energy(&q)],
            "energy",
        );
        close(&a.swing_foot(&q), &b.swing_foot(&q), "swing foot");
        close(
            &a.ground_reaction(&q, &dq, &ddq),
            &b.ground_reaction(&q, &dq, &ddq),
            "ground reaction",
        );
        let (ia, ib) = (a.impact(&qi, &dqi).unwrap(), b.impact(&qi, &dqi).unwrap());
        close(&ia.q_plus, &ib.q_plus, "q+");
        close(&ia.dq_plus, &ib.dq_plus, "dq+");
        close(&ia.impulse, &ib.impulse, "impulse");
        close(
            &ia.trailing_foot_velocity,
            &ib.trailing_foot_velocity,
            "trailing foot",
        );
        if a.is_flat() {
            let y = a.flat_derivatives(&q, &dq).unwrap();
            close(
                &y,
                &b.flat_derivatives(&q, &dq).unwrap(),
                "flat derivatives",
            );
            let yy = [y[0], y[1], (y[2] * 0.9).clamp(-0.9, 0.9), y[3], 0.3];
            let (pa, pb) = (a.flat_inverse(&yy).unwrap(), b.flat_inverse(&yy).unwrap());
            close(&pa.q, &pb.q, "flat q");
            close(&pa.ddq, &pb.ddq, "flat ddq");
            close(&pa.u, &pb.u, "flat u");
        } else {
            assert!(a.flat_inverse(&[0.0; 5]).is_err() && b.flat_inverse(&[0.0; 5]).is_err());
        }
        Ok(())
    });
}

#[test]
fn compiled_and_interpreted_agree() {
    agree(
        &models::Biped2::default(),
        &interp(model_dsl::BIPED2_SOURCE),
        7,
    );
    agree(
        &models::Compass::default(),
        &interp(model_dsl::COMPASS_SOURCE),
        8,
    );
    // Parameters are live in both.
    let mut a = models::Biped2::default();
    let mut b = interp(model_dsl::BIPED2_SOURCE);
    a.set_parameter("eps", 0.2).unwrap();
    b.set_parameter("eps", 0.2).unwrap();
    assert_eq!(a.mass_matrix(&[0.1, 2.0]), vec![1.0, 0.2, 0.2, 0.2]);
    agree(&a, &b, 9);
    assert!(a.set_parameter("nope", 1.0).is_err() && b.set_parameter("nope", 1.0).is_err());
}

#[test]
fn dual_derivatives_through_generated_code_match_finite_differences() {
    let m = models::Biped2::default();
    let fd = 1e-6;
    check(
        50,
        10,
        (pre_impact_state(), -0.8..0.8f64),
        |((q, dq), ydd)| {
            for k in 0..2 {
                let qd: Vec<Dual64> = q
                    .iter()
                    .enumerate()
                    .map(|(i, &v)| {
                        if i == k {
                            Dual64::from(v).derivative()
                        } else {
                            Dual64::from(v)
                        }
                    })
                    .collect();
                let dqd: Vec<Dual64> = dq.iter().map(|&v| Dual64::from(v)).collect();
                let shift = |s: f64| {
                    let mut p = q.clone();
                    p[k] += s;
                    p
                };
                let (qp, qm) = (shift(fd), shift(-fd));
                // Impact map (solved numerically in dual arithmetic) and flat output derivatives.
                let id = m.impact(&qd, &dqd).unwrap();
                let (ip, imn) = (m.impact(&qp, &dq).unwrap(), m.impact(&qm, &dq).unwrap());
                for i in 0..2 {
                    let num = (ip.dq_plus[i] - imn.dq_plus[i]) / (2.0 * fd);
                    assert!(
                        (id.dq_plus[i].eps - num).abs() < 1e-6,
                        "d dq+[{i}]/dq{k}: {} vs {num}",
                        id.dq_plus[i].eps
                    );
                    let num = (ip.impulse[i] - imn.impulse[i]) / (2.0 * fd);
                    assert!((id.impulse[i].eps - num).abs() < 1e-6);
                }
                let yd = m.flat_derivatives(&qd, &dqd).unwrap();
                let (yp, ym) = (
                    m.flat_derivatives(&qp, &dq).unwrap(),
                    m.flat_derivatives(&qm, &dq).unwrap(),
                );
                for i in 0..4 {
                    assert!((yd[i].eps - (yp[i] - ym[i]) / (2.0 * fd)).abs() < 1e-6);
                }
            }
            // Flat inverse w.r.t. ÿ.
            let y = [0.3, -0.2, ydd, 0.4, -0.5];
            let yd = [
                Dual64::from(y[0]),
                Dual64::from(y[1]),
                Dual64::from(y[2]).derivative(),
                Dual64::from(y[3]),
                Dual64::from(y[4]),
            ];
            let pd = m.flat_inverse(&yd).unwrap();
            let mut yp = y;
            yp[2] += fd;
            let mut ym = y;
            ym[2] -= fd;
            let (pp, pm) = (m.flat_inverse(&yp).unwrap(), m.flat_inverse(&ym).unwrap());
            let num = (pp.u[0] - pm.u[0]) / (2.0 * fd);
            assert!(
                (pd.u[0].eps - num).abs() < 1e-5 * num.abs().max(1.0),
                "du/dydd {} vs {num}",
                pd.u[0].eps
            );
            Ok(())
        },
    );
}

#[test]
fn dimensional_biped_matches_the_nondimensional_one() {
    // Time scale sqrt((I + m l^2)/(m g l)), torque scale 2 m g l, eps = I/(2(I + m l^2)).
    let dim = models::Biped2Dim::default();
    let (m, l, i, g) = (dim.m, dim.l, dim.I, dim.g);
    let eps = i / (2.0 * (i + m * l * l));
    let mut nd = models::Biped2::default();
    nd.set_parameter("eps", eps).unwrap();
    let tau = ((i + m * l * l) / (m * g * l)).sqrt();
    check(100, 18, pre_impact_state(), |(q, dq)| {
        let dq_dim = [dq[0] / tau, dq[1] / tau];
        let (a, b) = (
            nd.impact(&q, &dq).unwrap(),
            dim.impact(&q, &dq_dim).unwrap(),
        );
        for k in 0..2 {
            assert!((a.dq_plus[k] - b.dq_plus[k] * tau).abs() < 1e-12);
        }
        // Same flat inverse after scaling: y is the same function of q, time derivatives scale.
        let y = nd.flat_derivatives(&q, &dq).unwrap();
        let yd = dim.flat_derivatives(&q, &dq_dim).unwrap();
        for k in 0..4 {
            assert!(rel(y[k], yd[k] * tau.powi(k as i32)) < 1e-12, "y{k}");
        }
        let y4 = 0.2;
        let p = nd.flat_inverse(&[y[0], y[1], y[2], y[3], y4]).unwrap();
        let pd = dim
            .flat_inverse(&[yd[0], yd[1], yd[2], yd[3], y4 / tau.powi(4)])
            .unwrap();
        assert!(
            rel(p.u[0], pd.u[0] / (2.0 * m * g * l)) < 1e-10,
            "{} vs {}",
            p.u[0],
            pd.u[0] / (2.0 * m * g * l)
        );
        Ok(())
    });
}

/// A three-link biped with a torso (point masses at the hip, mid-legs and torso top):
/// three coordinates, two inputs. Not flat in the checked class, but everything else must
/// derive and hold.
const TORSO: &str = "
model torso3
coordinates q1, q2, q3      # stance leg, swing leg (relative), torso (relative to stance leg)
param m = 1
param mh = 2
param mt = 1.5
param r = 0.6
param g = 1
point hip = [sin(q1), cos(q1)]
point swing_foot = hip + [sin(q1 + q2), cos(q1 + q2)]
body hip_mass { mass = mh, com = hip }
body stance_leg { mass = m, com = [sin(q1)/2, cos(q1)/2], inertia = m/12, angle = q1 }
body swing_leg { mass = m, com = hip + [sin(q1 + q2)/2, cos(q1 + q2)/2], inertia = m/12, angle = q1 + q2 }
body torso { mass = mt, com = hip + [r*sin(q1 + q3), r*cos(q1 + q3)], inertia = mt/20, angle = q1 + q3 }
gravity g
input u2 on q2
input u3 on q3
contact swing_foot
relabel q1 = q1 + q2 - pi, q2 = 2*pi - q2, q3 = q3 - q2 + pi
flat y = q1
";

#[test]
fn three_link_biped_with_torso_derives_and_conserves() {
    let m = interp(TORSO);
    assert_eq!(m.dof(), 3);
    assert!(!m.is_flat());
    let swing = (
        (-0.5..0.5f64, 2.0..4.0f64, -0.5..0.5f64),
        (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64),
    );
    check(4, 19, swing, |((q1, q2, q3), (dq1, dq2, dq3))| {
        let (mut q, mut dq) = (vec![q1, q2, q3], vec![dq1, dq2, dq3]);
        let e0 = total_energy(&m, &q, &dq);
        for _ in 0..1000 {
            rk4_step(&m, &mut q, &mut dq, 1e-3);
        }
        assert!(rel(e0, total_energy(&m, &q, &dq)) < 1e-9);
        Ok(())
    });
    let pre = (
        (-0.6..-0.05f64, -0.5..0.5f64),
        (-1.5..0.5f64, -2.0..2.0f64, -1.0..1.0f64),
    );
    check(100, 20, pre, |((q1, q3), (dq1, dq2, dq3))| {
        let q = vec![q1, std::f64::consts::PI - 2.0 * q1, q3];
        let dq = vec![dq1, dq2, dq3];
        let im = m.impact(&q, &dq).unwrap();
        assert!(
            m.kinetic_energy(&im.q_plus, &im.dq_plus) <= m.kinetic_energy(&q, &dq) * (1.0 + 1e-12)
        );
        assert!(m.swing_foot(&im.q_plus)[1].abs() < 1e-12);
        // The torso's absolute angle q1 + q3 is unchanged by the relabelling.
        assert!(((im.q_plus[0] + im.q_plus[2]) - (q[0] + q[2])).abs() < 1e-12);
        // Whole-system angular momentum about the landing foot (old labels: R^-1 dq+).
        let r_inv = |d: &[f64]| vec![d[0] + d[1], -d[1], d[2] - d[1]];
        let dq_old = r_inv(&im.dq_plus);
        let foot = m.swing_foot(&q);
        let l0 = angular_momentum(&m, &[], &q, &dq, [0.0, 0.0], foot);
        let l1 = angular_momentum(&m, &[], &q, &dq_old, im.trailing_foot_velocity, foot);
        assert!(rel(l0, l1) < 1e-12, "{l0} vs {l1}");
        Ok(())
    });
}
