//! The flatness class: every shipped model's class and reason, the exactness test on
//! hand-built rows of D, and numerical checks of the output found, against the model's
//! mass matrix and potential evaluated numerically (dual numbers give exact derivatives).

use super::flat_class::{FlatClass, Reason, exactness};
use super::{Derivation, probe_configuration};
use crate::interp::Interpreted;
use crate::runtime::Model;
use num_dual::{Dual2_64, Dual64};

fn shipped() -> Vec<(String, String)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "model"))
        .map(|p| {
            let stem = p.file_stem().unwrap().to_string_lossy().into_owned();
            (stem, std::fs::read_to_string(&p).unwrap())
        })
        .collect();
    v.sort();
    v
}

/// What a shipped model must classify as.
enum Expect {
    /// In the class: `φ` as printed, the coordinate paired with `q1`, the other outputs.
    Flat(&'static str, &'static str, &'static [&'static str]),
    /// Outside: the reason and words the explanation must contain.
    Outside(Reason, &'static [&'static str]),
}

fn expected(stem: &str) -> Expect {
    use Expect::*;
    match stem {
        "acrobot" => Outside(Reason::NoContact, &["no `contact`"]),
        "biped2" => Flat("q1 + eps*q2", "q2", &[]),
        "biped2_dim" => Flat("", "q2", &[]),
        "compass" | "compass_slope" | "spring_compass" => Outside(
            Reason::DiagonalNotConstant,
            &["D_11 = ", "depends on q2", "∂D_11/∂q2 ≠ ∂D_12/∂q1 = 0"],
        ),
        "counterweight_biped" => Flat("", "q2", &[]),
        "hipmass" => Flat("", "q2", &[]),
        "kneed_biped" => Outside(Reason::DiagonalNotConstant, &["D_11 = ", "depends on q2"]),
        "simplest_walker" => Outside(Reason::NoInput, &["no input"]),
        "torso_biped" => Outside(
            Reason::NoUnactuated,
            &["th1 + th2 + th3", "does not change coordinates"],
        ),
        "torso_counterweight" => Flat("", "q2", &["q3"]),
        "torso_offset" => Outside(
            Reason::DiagonalNotConstant,
            &["D_11 = ", "depends on q3", "∂D_11/∂q3 ≠ ∂D_13/∂q1 = 0"],
        ),
        other => panic!("models/{other}.model has no expected flatness class in this test"),
    }
}

#[test]
fn every_shipped_model_is_classified_with_its_reason() {
    let models = shipped();
    assert!(models.len() >= 13, "{}", models.len());
    for (stem, src) in models {
        let mut d = Derivation::from_source(&format!("{stem}.model"), &src).unwrap();
        let class = d.flat_class();
        let text = class.lines(&d.arena, &d.mechanism).join("\n");
        assert!(!text.contains("not flat:"), "{stem}: {text}");
        match (expected(&stem), &class) {
            (Expect::Flat(phi, pair, others), FlatClass::Flat(f)) => {
                let c = &d.mechanism.coords;
                if !phi.is_empty() {
                    assert_eq!(d.text(f.phi), phi, "{stem}");
                }
                assert_eq!(c[f.pair], pair, "{stem}: {text}");
                let o: Vec<&str> = f.others.iter().map(|&k| c[k].as_str()).collect();
                assert_eq!(o, others, "{stem}");
                // Every shipped flat model declares its output, and it is verified.
                let decl = f.declared.as_ref().expect("declared output");
                assert!(decl.verdict.is_ok(), "{stem}: {text}");
                assert!(text.contains("verified"), "{stem}: {text}");
            }
            (Expect::Outside(reason, words), FlatClass::Outside { reason: r, why }) => {
                assert_eq!(*r, reason, "{stem}: {why}");
                for w in words {
                    assert!(why.contains(w), "{stem}: `{w}` not in `{why}`");
                }
                assert!(text.starts_with("outside the checked class: "), "{text}");
            }
            (_, _) => panic!("{stem}: classified as {text}"),
        }
    }
}

#[test]
fn for_two_coordinates_the_class_is_the_flat_inverse_class() {
    for (stem, src) in shipped() {
        let mut d = Derivation::from_source(&format!("{stem}.model"), &src).unwrap();
        if d.mechanism.coords.len() != 2 || d.mechanism.flat.is_none() {
            continue;
        }
        let class = d.flat_class();
        assert_eq!(d.flat.is_ok(), class.output().is_some(), "{stem}");
        if let (Ok(f), Some(c)) = (&d.flat, class.output()) {
            // The same output (up to the declared scale) and the same ÿ.
            let k = c.declared.as_ref().unwrap().verdict.clone().unwrap();
            let scaled = d.arena.mul(k, c.ydd);
            let diff = d.arena.sub(f.derivatives[2], scaled);
            assert!(d.arena.is_identically_zero(diff), "{stem}");
        }
    }
}

fn three(row: &str) -> (Derivation, Vec<crate::expr::Id>) {
    let src = "model t\ncoordinates q1, q2, q3\n\
               point p1 = [sin(q1), cos(q1)]\n\
               body a { mass = 1, com = p1, inertia = 1, angle = q1 }\n\
               body b { mass = 1, com = p1, inertia = 1, angle = q1 + q2 }\n\
               body c { mass = 1, com = p1, inertia = 1, angle = q1 + q3 }\n";
    let mut d = Derivation::from_source("t.model", src).unwrap();
    let row = row
        .split(';')
        .map(|e| crate::expr::parse_expr(e, &mut d.arena).unwrap())
        .collect();
    (d, row)
}

#[test]
fn exactness_names_the_offending_entries() {
    // ∂D_12/∂q3 = −sin(q3), ∂D_13/∂q2 = 0: not exact.
    let (mut d, row) = three("5; cos(q3); 2");
    let (r, why) = exactness(&mut d.arena, &d.mechanism, 0, &row).unwrap_err();
    assert_eq!(r, Reason::NotExact);
    assert!(why.contains("∂D_12/∂q3 ≠ ∂D_13/∂q2"), "{why}");
    // D_11 not constant: the form cannot be exact with T independent of q1.
    let (mut d, row) = three("2 + cos(q2); 1; 0");
    let (r, why) = exactness(&mut d.arena, &d.mechanism, 0, &row).unwrap_err();
    assert_eq!(r, Reason::DiagonalNotConstant);
    assert!(
        why.contains("D_11 = 2 + cos(q2)") && why.contains("depends on q2"),
        "{why}"
    );
    // Exact but not constant (q3 dq2 + q2 dq3 = d(q2 q3)), and symmetric only after
    // simplification.
    let (mut d, row) = three("3; q3; q2");
    assert!(exactness(&mut d.arena, &d.mechanism, 0, &row).is_ok());
    let (mut d, row) = three("3; sin(q3)^2 + cos(q3)^2*q2; 1");
    assert!(exactness(&mut d.arena, &d.mechanism, 0, &row).is_err());
}

/// `f(q)` with each `q_i` replaced by `q_i + t v_i`, `t` a dual number.
fn env<'a, D: crate::runtime::Scalar>(
    m: &'a crate::model::Mechanism,
    q: &'a [D],
) -> impl Fn(&str) -> Option<D> + 'a {
    super::env_q(m, q)
}

/// A shipped model interpreted, and its derivation (for its flatness class).
fn derived(stem: &str) -> (Interpreted, super::Derivation) {
    let src = shipped().into_iter().find(|(s, _)| s == stem).unwrap().1;
    let model = Interpreted::from_source(&format!("{stem}.model"), &src).unwrap();
    let d = model.derivation().clone();
    (model, d)
}

/// Solve `a x = b` (row-major `n × n`) by Gaussian elimination with partial pivoting.
fn solve(mut a: Vec<f64>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for c in 0..n {
        let p = (c..n)
            .max_by(|&x, &y| a[x * n + c].abs().total_cmp(&a[y * n + c].abs()))
            .unwrap();
        for j in 0..n {
            a.swap(c * n + j, p * n + j);
        }
        b.swap(c, p);
        for r in c + 1..n {
            let f = a[r * n + c] / a[c * n + c];
            for j in c..n {
                a[r * n + j] -= f * a[c * n + j];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|j| a[r * n + j] * x[j]).sum();
        x[r] = (b[r] - s) / a[r * n + r];
    }
    x
}

/// Deterministic pseudo-random numbers in [−1.5, 1.5].
fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 3.0 - 1.5
}

#[test]
fn the_output_found_satisfies_its_defining_identities_numerically() {
    for stem in [
        "biped2",
        "counterweight_biped",
        "hipmass",
        "torso_counterweight",
    ] {
        let (model, mut d) = derived(stem);
        let class = d.flat_class();
        let f = class
            .output()
            .unwrap_or_else(|| panic!("{stem} in the class"));
        let (u, phi) = (f.unactuated, f.phi);
        let m = &d.mechanism;
        let n = m.coords.len();
        let nu = m.inputs.len();
        let bmat = model.input_map();
        let mut seed = 7 + n as u64;
        for trial in 0..20 {
            let q: Vec<f64> = (0..n).map(|_| lcg(&mut seed) * 2.0).collect();
            let dq: Vec<f64> = (0..n).map(|_| lcg(&mut seed)).collect();
            let u_in: Vec<f64> = (0..nu).map(|_| 10.0 * lcg(&mut seed)).collect();
            // The model's mass matrix, numerically.
            let dm = model.mass_matrix(&q);
            let scale = dm.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            // dφ · D_uu = Σ_j D_uj dq_j: the gradient of φ by dual numbers.
            for j in 0..n {
                let qd: Vec<Dual64> = (0..n)
                    .map(|i| Dual64::new(q[i], if i == j { 1.0 } else { 0.0 }))
                    .collect();
                let g = d.arena.eval::<Dual64>(phi, &env(m, &qd)).unwrap().eps;
                let err = (g * dm[u * n + u] - dm[u * n + j]).abs();
                assert!(err <= 1e-12 * scale, "{stem} {trial} j={j}: {err}");
            }
            // Along the dynamics D q̈ = B u − h: d/dt p_u = −∂V/∂q_u and ÿ1 = −(∂V/∂q_u)/D_uu.
            let h = model.bias(&q, &dq);
            let rhs: Vec<f64> = (0..n)
                .map(|i| (0..nu).map(|k| bmat[i * nu + k] * u_in[k]).sum::<f64>() - h[i])
                .collect();
            let ddq = solve(dm.clone(), rhs);
            let qd: Vec<Dual64> = (0..n).map(|i| Dual64::new(q[i], dq[i])).collect();
            let dm_dt = model.mass_matrix(&qd);
            let p_dot: f64 = (0..n)
                .map(|j| dm[u * n + j] * ddq[j] + dm_dt[u * n + j].eps * dq[j])
                .sum();
            let qv: Vec<Dual64> = (0..n)
                .map(|i| Dual64::new(q[i], if i == u { 1.0 } else { 0.0 }))
                .collect();
            let dv = model.potential_energy(&qv).eps;
            let tol = 1e-10 * (1.0 + dv.abs() + u_in.iter().map(|x| x.abs()).sum::<f64>());
            assert!(
                (p_dot + dv).abs() <= tol,
                "{stem} {trial}: ṗ = {p_dot}, ∂V = {dv}"
            );
            // ÿ1 = ∇φ·q̈ + q̇ᵀ ∇²φ q̇ (second-order dual along q̇).
            let q2: Vec<Dual2_64> = (0..n).map(|i| Dual2_64::new(q[i], dq[i], 0.0)).collect();
            let along = d.arena.eval::<Dual2_64>(phi, &env(m, &q2)).unwrap();
            let mut ydd = along.v2;
            for (j, &a) in ddq.iter().enumerate().take(n) {
                let qd: Vec<Dual64> = (0..n)
                    .map(|i| Dual64::new(q[i], if i == j { 1.0 } else { 0.0 }))
                    .collect();
                ydd += d.arena.eval::<Dual64>(phi, &env(m, &qd)).unwrap().eps * a;
            }
            let want = -dv / dm[u * n + u];
            assert!(
                (ydd - want).abs() <= tol,
                "{stem} {trial}: ÿ1 = {ydd}, want {want}"
            );
        }
    }
}

#[test]
fn torso_counterweight_has_the_stated_mass_matrix_and_the_offset_torso_breaks_it() {
    let src = |s: &str| shipped().into_iter().find(|(t, _)| t == s).unwrap().1;
    let cw = Interpreted::from_source("tc.model", &src("torso_counterweight")).unwrap();
    let (i1, i2, it, ml2) = (0.6, 0.6, 0.8, (15.0 + 2.0 * 5.0 + 10.0) * 1.0);
    for k in 0..4 {
        let q = probe_configuration(3, k);
        let dm = cw.mass_matrix(&q);
        // T = ½ M l² q̇1² + ½ I1 q̇1² + ½ I2 (q̇1 + q̇2)² + ½ It (q̇1 + q̇3)², by hand.
        let want = [i1 + i2 + it + ml2, i2, it, i2, i2, 0.0, it, 0.0, it];
        for (a, b) in dm.iter().zip(want) {
            assert!((a - b).abs() < 1e-12, "{dm:?}");
        }
        // V = M g l cos(q1).
        let v = cw.potential_energy(&q);
        assert!((v - ml2 * 9.81 * q[0].cos()).abs() < 1e-10, "{v}");
    }
    // The offset torso: ∂D_11/∂q3 ≠ 0 numerically, so no φ with D_11 dφ = Σ D_1j dq_j.
    let off = Interpreted::from_source("to.model", &src("torso_offset")).unwrap();
    let q = [Dual64::from(0.1), Dual64::from(2.9), Dual64::new(0.4, 1.0)];
    let d11_q3 = off.mass_matrix(&q)[0].eps;
    assert!(d11_q3.abs() > 0.1, "{d11_q3}");
}

/// The numerical flat inverse of the class (`flat_inverse.rs`): state → flat jet → state
/// to 1e-10 at random states of the domain, for two and three coordinates, and its
/// implicit-function Jacobian against central differences of the inverse.
#[test]
fn the_flat_inverse_round_trips_random_states_and_its_derivatives_are_exact() {
    use crate::runtime::flat_class::{self as fc, FlatJet};
    for stem in [
        "biped2",
        "counterweight_biped",
        "hipmass",
        "torso_counterweight",
    ] {
        let (model, _) = derived(stem);
        let f = model.flat_class().unwrap();
        let n = model.dof();
        let nu = model.inputs().len();
        let mut seed = 11 + n as u64;
        let mut worst = 0.0f64;
        for trial in 0..40 {
            // Inside the domain: the stance angle within ±1 rad of upright (|ÿ1| below its
            // maximum at ±π/2), the rest anywhere; any rates and inputs.
            let q: Vec<f64> = (0..n)
                .map(|i| {
                    let r = lcg(&mut seed);
                    if i == f.unactuated { r * 0.66 } else { r * 2.0 }
                })
                .collect();
            let dq: Vec<f64> = (0..n).map(|_| lcg(&mut seed)).collect();
            let u: Vec<f64> = (0..nu).map(|_| lcg(&mut seed)).collect();
            // q̈ from the equations of motion, independently of the flat maps.
            let (dm, h, b) = (
                model.mass_matrix(&q),
                model.bias(&q, &dq),
                model.input_map(),
            );
            let rhs: Vec<f64> = (0..n)
                .map(|i| (0..nu).map(|j| b[i * nu + j] * u[j]).sum::<f64>() - h[i])
                .collect();
            let ddq = solve(dm, rhs);
            // y1⁽⁴⁾ = d²ÿ1(q(t))/dt² at t = 0 along the Taylor path q + q̇t + q̈t²/2
            // (one second-order dual in t: independent of the module's split into
            // curvature and gradient).
            let t = Dual2_64::new(0.0, 1.0, 0.0);
            let qt: Vec<Dual2_64> = (0..n)
                .map(|i| t * t * (0.5 * ddq[i]) + t * dq[i] + q[i])
                .collect();
            let y4 = model.flat_class_values(&qt).unwrap()[1].v2;
            let s = fc::state_jet(&model, &q, &dq).unwrap();
            let jet = FlatJet {
                y1: [s.y1[0], s.y1[1], s.y1[2], s.y1[3], y4],
                others: f.others.iter().map(|&k| [q[k], dq[k], ddq[k]]).collect(),
            };
            // Start 0.05 rad off in every coordinate (a neighbouring sample).
            let start: Vec<f64> = q.iter().map(|v| v + 0.05).collect();
            let p =
                fc::inverse(&model, &jet, &start).unwrap_or_else(|e| panic!("{stem} {trial}: {e}"));
            for i in 0..n {
                let e = (p.q[i] - q[i]).abs().max((p.dq[i] - dq[i]).abs());
                worst = worst.max(e);
                assert!(e < 1e-10, "{stem} {trial} coordinate {i}: {e:e}");
                let e = (p.ddq[i] - ddq[i]).abs() / (1.0 + ddq[i].abs());
                assert!(e < 1e-9, "{stem} {trial} q̈{i}: {} vs {}", p.ddq[i], ddq[i]);
            }
            for (j, (got, want)) in p.u.iter().zip(&u).enumerate() {
                let e = (got - want).abs() / (1.0 + want.abs());
                assert!(e < 1e-9, "{stem} {trial} u{j}: {got} vs {want}");
            }
            // Exact derivatives through the inverse (dual numbers) against central
            // differences of the f64 inverse, along y1 and along ÿ1.
            if trial < 5 {
                for slot in [0usize, 2] {
                    let lift = |d: f64| FlatJet {
                        y1: std::array::from_fn(|k| {
                            Dual64::new(jet.y1[k], if k == slot { d } else { 0.0 })
                        }),
                        others: jet.others.iter().map(|v| v.map(Dual64::from)).collect(),
                    };
                    let dual = fc::inverse(&model, &lift(1.0), &q).unwrap();
                    let h = 1e-6;
                    let mut plus = jet.clone();
                    let mut minus = jet.clone();
                    plus.y1[slot] += h;
                    minus.y1[slot] -= h;
                    let a = fc::inverse(&model, &plus, &q).unwrap();
                    let b = fc::inverse(&model, &minus, &q).unwrap();
                    for k in 0..n {
                        for (what, x, y, z) in [
                            ("q", &a.q, &b.q, &dual.q),
                            ("q̇", &a.dq, &b.dq, &dual.dq),
                            ("q̈", &a.ddq, &b.ddq, &dual.ddq),
                        ] {
                            let fd = (x[k] - y[k]) / (2.0 * h);
                            let want = z[k].eps;
                            assert!(
                                (fd - want).abs() < 1e-5 * (1.0 + want.abs()),
                                "{stem}: ∂{what}{k}/∂y[{slot}] = {fd} by differences, {want} exact"
                            );
                        }
                    }
                }
            }
        }
        assert!(worst < 1e-10, "{stem}: {worst:e}");
    }
    // Outside the domain (biped2: |ÿ1| = |sin q1| > 1 has no q1) the inverse says why.
    let (model, _) = derived("biped2");
    let jet = FlatJet {
        y1: [0.1, 0.0, 1.2, 0.0, 0.0],
        others: vec![],
    };
    let e = fc::inverse(&model, &jet, &[0.1, 3.0])
        .unwrap_err()
        .to_string();
    assert!(e.contains("flat inverse"), "{e}");
    // A start of the wrong length is an error, not a panic.
    assert!(fc::inverse(&model, &jet, &[0.1]).is_err());
    // A model outside the class says so.
    let (kneed, _) = derived("kneed_biped");
    assert!(kneed.flat_class().is_none());
    let e = fc::state_jet(&kneed, &[0.0; 5], &[0.0; 5])
        .unwrap_err()
        .to_string();
    assert!(e.contains("outside the checked flatness class"), "{e}");
}

/// torso_counterweight with its `flat` line replaced by `decl`.
fn torso_declaring(decl: &str) -> Derivation {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
    let src = std::fs::read_to_string(dir.join("torso_counterweight.model")).unwrap();
    let (head, _) = src.split_once("\nflat ").expect("a flat line");
    Derivation::from_source("t.model", &format!("{head}\n{decl}\n")).unwrap()
}

#[test]
fn a_declared_vector_output_chooses_the_pair_and_a_wrong_one_is_named() {
    let phi = "q1 + (I2*q2 + It*q3)/(I1 + I2 + It + M*l^2)";
    // The shipped declaration: y2 = q3 leaves q2 to pair with q1.
    let mut d = torso_declaring(&format!("flat y1 = {phi}, y2 = q3"));
    let class = d.flat_class();
    let text = class.lines(&d.arena, &d.mechanism).join("\n");
    let f = class.output().unwrap();
    assert_eq!((f.pair, f.others.clone()), (1, vec![2]), "{text}");
    assert!(f.declared.as_ref().unwrap().verdict.is_ok(), "{text}");
    assert!(
        text.contains(", y2 = q3` verified: dy1 = dφ, y2 = q3"),
        "{text}"
    );
    // y2 = q2 instead: the check follows the declaration and pairs q3 with q1
    // (∂V/∂q1 depends on q1 alone and ∂φ/∂q3 = It/D11 ≠ 0, so that Jacobian is regular).
    let mut d = torso_declaring(&format!("flat w = {phi}, z = q2"));
    let class = d.flat_class();
    let text = class.lines(&d.arena, &d.mechanism).join("\n");
    let f = class.output().unwrap();
    assert_eq!((f.pair, f.others.clone()), (2, vec![1]), "{text}");
    assert!(text.contains("verified"), "{text}");
    // Components that are not the class's are refused with the reason, and the check's
    // own output stands.
    for (second, words) in [
        ("y2 = q2 + q3", "is not a coordinate"),
        ("y2 = q1", "the unactuated coordinate"),
    ] {
        let mut d = torso_declaring(&format!("flat y1 = {phi}, {second}"));
        let class = d.flat_class();
        let text = class.lines(&d.arena, &d.mechanism).join("\n");
        let f = class.output().unwrap();
        assert_eq!((f.pair, f.others.clone()), (1, vec![2]), "{text}");
        let err = f.declared.as_ref().unwrap().verdict.clone().unwrap_err();
        assert!(err.contains(words), "{second}: {err}");
        assert!(text.contains("does not match"), "{text}");
    }
    // A wrong first component is still named, whatever the others.
    let mut d = torso_declaring("flat y1 = q1 + q2, y2 = q3");
    let class = d.flat_class();
    let err = class
        .output()
        .unwrap()
        .declared
        .as_ref()
        .unwrap()
        .verdict
        .clone();
    assert!(err.unwrap_err().contains("∂y/∂q2"));
}

#[test]
fn a_vector_output_needs_one_component_per_input() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
    let src = std::fs::read_to_string(dir.join("torso_counterweight.model")).unwrap();
    let (head, _) = src.split_once("\nflat ").unwrap();
    let line = head.matches('\n').count() + 2;
    let bad = format!("{head}\nflat y1 = q1, y2 = q3, y3 = q2\n");
    let e = Derivation::from_source("t.model", &bad)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(&format!("t.model:{line}:"))
            && e.contains("the flat output has 3 components but the model has 2 inputs"),
        "{e}"
    );
    // biped2 (one input) takes one component only.
    let src = std::fs::read_to_string(dir.join("biped2.model")).unwrap();
    let bad = src.replace("flat y = q1 + eps*q2", "flat y = q1 + eps*q2, z = q2");
    assert_ne!(bad, src);
    let e = Derivation::from_source("b.model", &bad)
        .unwrap_err()
        .to_string();
    assert!(e.contains("2 components but the model has 1 input:"), "{e}");
}

/// Where the derivation isolates the pair (`ÿ1` a function of `q1` alone: every shipped
/// model in the class), the closed form inverts `(φ, ÿ1)` back to the coordinates at
/// random states with the stance angle on `asin`'s principal branch.
#[test]
fn the_closed_form_inverse_returns_the_coordinates() {
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut rand = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut found = Vec::new();
    for (stem, src) in shipped() {
        let mut d = Derivation::from_source(&format!("{stem}.model"), &src).unwrap();
        let class = d.flat_class();
        let Some(f) = class.output() else { continue };
        let [a, b] = f.closed.unwrap_or_else(|| panic!("{stem}: no closed form"));
        let [i, j] = f.closed_order;
        assert_eq!((i, j), (f.unactuated, f.pair), "{stem}");
        let m = &d.mechanism;
        let n = m.coords.len();
        for _ in 0..20 {
            let mut q: Vec<f64> = (0..n).map(|_| 6.0 * rand() - 3.0).collect();
            q[i] = 2.0 * rand() - 1.0;
            let env = super::env_f64(m, &q, &[], &[]);
            let y1 = d.arena.eval::<f64>(f.phi, &env).unwrap();
            let ydd1 = d.arena.eval::<f64>(f.ydd, &env).unwrap();
            // The first from ÿ1 (and the others), with q_i itself unknown.
            let mut guess = q.clone();
            guess[i] = f64::NAN;
            guess[j] = f64::NAN;
            let base = super::env_f64(m, &guess, &[], &[]);
            let with = |s: &str| match s {
                "y1" => Some(y1),
                "ddy1" => Some(ydd1),
                _ => base(s),
            };
            let qi = d.arena.eval::<f64>(a, &with).unwrap();
            assert!((qi - q[i]).abs() < 1e-10, "{stem}: {qi} vs {}", q[i]);
            let mut known = guess.clone();
            known[i] = qi;
            let base = super::env_f64(m, &known, &[], &[]);
            let with = |s: &str| match s {
                "y1" => Some(y1),
                _ => base(s),
            };
            let qj = d.arena.eval::<f64>(b, &with).unwrap();
            assert!(
                (qj - q[j]).abs() < 1e-9 * (1.0 + q[j].abs()),
                "{stem}: {qj} vs {}",
                q[j]
            );
        }
        found.push(stem);
    }
    assert_eq!(
        found,
        [
            "biped2",
            "biped2_dim",
            "counterweight_biped",
            "hipmass",
            "torso_counterweight"
        ]
    );
}
