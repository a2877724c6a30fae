//! `limit` and `swing_angle`: parsed, validated at line:col, and reaching the runtime.

use crate::expr::Arena;
use crate::runtime::Model;

/// biped2 with `extra` lines appended.
fn biped2_with(extra: &str) -> String {
    format!("{}\n{extra}\n", crate::BIPED2_SOURCE)
}

/// The line (1-based) of the first appended line in [`biped2_with`].
fn first_line() -> usize {
    crate::BIPED2_SOURCE.matches('\n').count() + 2
}

fn error(extra: &str) -> String {
    crate::model::load("t.model", &biped2_with(extra), &mut Arena::new())
        .unwrap_err()
        .to_string()
}

#[test]
fn limits_reach_the_runtime_with_infinite_ends_and_parameters() {
    let src = biped2_with("limit q2 in [pi - 2*eps, inf]\nlimit q1 in [-inf, 0.5]");
    let mut i = crate::Interpreted::from_source("t.model", &src).unwrap();
    let pi = std::f64::consts::PI;
    assert_eq!(
        i.joint_limits(),
        vec![(1, pi - 0.14, f64::INFINITY), (0, f64::NEG_INFINITY, 0.5)]
    );
    i.set_parameter("eps", 0.1).unwrap();
    assert!((i.joint_limits()[0].1 - (pi - 0.2)).abs() < 1e-15);
    // `- inf` with a blank, both ends infinite.
    let j = crate::Interpreted::from_source("t.model", &biped2_with("limit q1 in [- inf, inf]"))
        .unwrap();
    assert_eq!(
        j.joint_limits(),
        vec![(0, f64::NEG_INFINITY, f64::INFINITY)]
    );
    // A name that merely starts with `inf` is a name.
    assert!(error("limit q1 in [-1, info]").contains("unknown name `info`"));
}

#[test]
fn limit_errors_are_at_their_line_and_column() {
    let l = first_line();
    assert_eq!(
        error("limit q3 in [0, 1]"),
        format!("t.model:{l}:7: unknown coordinate `q3` in `limit` (the coordinates are q1, q2)")
    );
    assert_eq!(
        error("limit q1 in [0, 1]\nlimit q1 in [-1, 2]"),
        format!("t.model:{}:7: `q1` has a `limit` already", l + 1)
    );
    assert_eq!(
        error("limit q1 in [1, 1]"),
        format!(
            "t.model:{l}:17: `limit q1` is empty: the upper end 1 is not above the lower end 1"
        )
    );
    assert_eq!(
        error("limit q1 in [inf, 1]"),
        format!(
            "t.model:{l}:19: `limit q1` is empty: the upper end 1 is not above the lower end inf"
        )
    );
    assert!(
        error("limit q1 in [q2, 1]").starts_with(&format!(
            "t.model:{l}:14: `q2` is a coordinate, not allowed in a limit"
        )),
        "{}",
        error("limit q1 in [q2, 1]")
    );
    assert_eq!(
        error("limit q1 [0, 1]"),
        format!("t.model:{l}:10: expected `in`, found `[`")
    );
    assert_eq!(
        error("limit q1 in [0 1]"),
        format!("t.model:{l}:16: expected `,`, found `1`")
    );
    assert!(
        error("limit q1 in [0, sqrt(-1)]").starts_with(&format!(
            "t.model:{l}:17: the upper end of `limit q1` = NaN"
        )),
        "{}",
        error("limit q1 in [0, sqrt(-1)]")
    );
}

#[test]
fn swing_angle_and_its_rate_reach_the_runtime() {
    let i = crate::Interpreted::from_source("t.model", crate::BIPED2_SOURCE).unwrap();
    assert!(i.has_swing_angle());
    let (q, dq) = ([-0.2, 3.5], [0.3, -1.1]);
    let [phi, rate] = i.swing_angle(&q, &dq).unwrap();
    assert!((phi - (q[0] + q[1] - std::f64::consts::PI)).abs() < 1e-15);
    assert!((rate - (dq[0] + dq[1])).abs() < 1e-15);
    // A nonlinear angle: the rate is ∂φ/∂q · q̇ (against a central difference along q̇).
    let src = crate::BIPED2_SOURCE.replace(
        "swing_angle q1 + q2 - pi",
        "swing_angle atan(sin(q2)/(1 + cos(q2))) + q1*q1",
    );
    let m = crate::Interpreted::from_source("t.model", &src).unwrap();
    let [_, rate] = m.swing_angle(&q, &dq).unwrap();
    let h = 1e-6;
    let at = |s: f64| {
        let qs = [q[0] + s * dq[0], q[1] + s * dq[1]];
        m.swing_angle(&qs, &dq).unwrap()[0]
    };
    let fd = (at(h) - at(-h)) / (2.0 * h);
    assert!((rate - fd).abs() < 1e-8, "{rate} vs {fd}");
    // Without a `swing_angle`, none.
    let plain = crate::Interpreted::from_source(
        "t.model",
        &crate::BIPED2_SOURCE.replace("swing_angle q1 + q2 - pi", ""),
    )
    .unwrap();
    assert!(!plain.has_swing_angle());
    assert_eq!(plain.swing_angle(&q, &dq), None);
    assert!(plain.joint_limits().is_empty());
}

#[test]
fn swing_angle_errors_are_at_their_line_and_column() {
    let l = first_line();
    assert_eq!(
        error("swing_angle q1"),
        format!("t.model:{l}:1: `swing_angle` may appear only once")
    );
    let src = crate::BIPED2_SOURCE.replace("swing_angle q1 + q2 - pi", "swing_angle 2*eps");
    let e = crate::model::load("t.model", &src, &mut Arena::new())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("the swing angle does not depend on the coordinates"),
        "{e}"
    );
    let src = crate::BIPED2_SOURCE.replace("swing_angle q1 + q2 - pi", "swing_angle u + q1");
    let e = crate::model::load("t.model", &src, &mut Arena::new())
        .unwrap_err()
        .to_string();
    assert!(e.contains("not allowed in the swing angle"), "{e}");
}
