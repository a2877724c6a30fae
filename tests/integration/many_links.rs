//! Models with many links derive in bounded time (the symbolic `det M_s`,
//! whose Laplace expansion grows like n!, is expanded only for n ≤ 4 or when
//! it is constant) and their numerically solved impact still obeys the
//! impact laws. Timing is in `cargo bench -p model-dsl --bench derive_chain`.

use model_dsl::derive::calc::dt;
use model_dsl::derive::report::{Format, render};
use model_dsl::runtime::Model;
use model_dsl::{Derivation, Interpreted};

/// A planar 6-link chain with motors on its relative joints; the tip lands.
fn chain(n: usize) -> String {
    let mut src = format!("model chain{n}\ncoordinates ");
    src += &(1..=n)
        .map(|i| format!("q{i}"))
        .collect::<Vec<_>>()
        .join(", ");
    src += "\nparam m = 1\nparam l = 1\ngravity 1\n";
    let mut prev = "origin".to_string();
    let mut angle = String::new();
    for i in 1..=n {
        angle = if i == 1 {
            "q1".into()
        } else {
            format!("{angle} + q{i}")
        };
        src += &format!("point p{i} = {prev} + [l*sin({angle}), l*cos({angle})]\n");
        src += &format!("body b{i} {{ mass = m, com = p{i}, inertia = m/12, angle = {angle} }}\n");
        prev = format!("p{i}");
    }
    for i in 2..=n {
        src += &format!("input u{i} on q{i}\n");
    }
    // The legs swap: the chain is walked from the other end (absolute angles
    // A'_i = A_{n+1-i} + pi), so the new stance foot is where the old tip was.
    let all: Vec<String> = (1..=n).map(|i| format!("q{i}")).collect();
    let mut same = vec![format!("q1 = {} + pi", all.join(" + "))];
    same.extend((2..=n).map(|i| format!("q{i} = -q{}", n + 2 - i)));
    src + &format!("contact {prev}\nrelabel {}\n", same.join(", "))
}

#[test]
fn six_links_derive_and_their_impact_obeys_the_laws() {
    let src = chain(6);
    let mut d = Derivation::from_source("chain6.model", &src).unwrap();
    assert!(
        d.impact.as_ref().unwrap().det.is_none(),
        "det M_s of a 6-link chain depends on q"
    );
    let text = render(&mut d, Format::Text);
    assert!(text.contains("not expanded for 6 coordinates"), "{text}");
    let m = Interpreted::from_source("chain6.model", &src).unwrap();
    let q = [0.2, 0.3, -0.4, 0.5, -0.2, 0.1];
    let dq = [-0.7, 0.4, 0.9, -0.3, 0.6, -0.5];
    let im = m.impact(&q, &dq).unwrap();
    let t0 = m.kinetic_energy(&q, &dq);
    let t1 = m.kinetic_energy(&im.q_plus, &im.dq_plus);
    assert!(
        t1 <= t0 * (1.0 + 1e-12),
        "impact gained energy: {t0} -> {t1}"
    );
    // The landing foot's velocity in the pinned frame is minus the trailing (old
    // stance) foot's: it does not move. In the coordinates before relabelling,
    // dq+ = R dq+_relabelled (the reversal's linear part R is an involution).
    let d = m.derivation();
    let r: Vec<f64> = d
        .impact
        .as_ref()
        .unwrap()
        .relabel_jacobian
        .iter()
        .map(|&e| d.arena.as_f64(e).unwrap())
        .collect();
    let dq_before: Vec<f64> = (0..6)
        .map(|i| (0..6).map(|j| r[i * 6 + j] * im.dq_plus[j]).sum())
        .collect();
    let mut arena = d.arena.clone();
    let env = model_dsl::derive::env_f64(&d.mechanism, &q, &dq_before, &[]);
    let c = d.mechanism.contact.as_ref().unwrap().1;
    let vx = dt(&mut arena, c[0], &d.mechanism.coords);
    let vz = dt(&mut arena, c[1], &d.mechanism.coords);
    let jv = [
        arena.eval::<f64>(vx, &env).unwrap(),
        arena.eval::<f64>(vz, &env).unwrap(),
    ];
    let z = im.trailing_foot_velocity;
    assert!(
        (z[0] + jv[0]).abs() < 1e-10 && (z[1] + jv[1]).abs() < 1e-10,
        "landing foot moves after impact: {jv:?} vs trailing {z:?}"
    );
}

#[test]
fn small_models_still_print_their_symbolic_det() {
    let src = chain(3);
    let mut d = Derivation::from_source("chain3.model", &src).unwrap();
    assert!(d.impact.as_ref().unwrap().det.is_some());
    assert!(render(&mut d, Format::Text).contains("det(M_s) = "));
}
