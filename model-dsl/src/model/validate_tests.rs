//! Tests of `validate.rs`.
use crate::expr::Arena;

fn err(src: &str) -> String {
    crate::model::load("t.model", src, &mut Arena::new())
        .unwrap_err()
        .to_string()
}

const HEAD: &str = "model a\ncoordinates q, r\n";

#[test]
fn names_are_unique_and_reserved() {
    assert_eq!(
        err(&format!("{HEAD}param q = 1\n")),
        "t.model:3:7: `q` is declared twice"
    );
    assert_eq!(
        err(&format!("{HEAD}param dq = 1\n")),
        "t.model:3:7: `dq` is a reserved name"
    );
    assert_eq!(
        err(&format!("{HEAD}param pi = 1\n")),
        "t.model:3:7: `pi` is a reserved name"
    );
}

#[test]
fn kinds_are_checked() {
    assert_eq!(
        err(&format!("{HEAD}param k = r\n")),
        "t.model:3:11: `r` is a coordinate, not allowed in a parameter's default value (numbers only)"
    );
    assert_eq!(
        err(&format!(
            "{HEAD}point p = [q, r]\nbody b {{ mass = q, com = p }}\n"
        )),
        "t.model:4:17: `q` is a coordinate, not allowed in a mass"
    );
    assert_eq!(
        err(&format!("{HEAD}body b {{ mass = 1, com = p }}\n")),
        "t.model:3:26: unknown point `p`"
    );
    // `contact` and `relabel` are optional, but only together.
    let ok = format!("{HEAD}point p = [q, r]\nbody b {{ mass = 1, com = p }}\n");
    assert!(crate::model::load("t.model", &ok, &mut Arena::new()).is_ok());
    let e = err(&format!("{ok}contact p\n"));
    assert!(
        e.starts_with("t.model:5:9: `contact` without `relabel`"),
        "{e}"
    );
    let e = err(&format!("{ok}relabel q = r, r = q\n"));
    assert!(
        e.starts_with("t.model:5:1: `relabel` without `contact`"),
        "{e}"
    );
}

#[test]
fn relabelling_must_be_affine() {
    let src = format!(
        "{HEAD}point p = [q, r]\nbody b {{ mass = 1, com = p }}\ncontact p\nrelabel q = q*r, r = r\n"
    );
    let mut a = Arena::new();
    let m = crate::model::load("t.model", &src, &mut a).unwrap();
    let d = crate::derive::euler_lagrange::euler_lagrange(&mut a, &m).unwrap();
    let e = crate::derive::impact::impact(&mut a, &m, &d.mass)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("t.model:6:1: the relabelling must be affine"),
        "{e}"
    );
}

/// biped2 with one line replaced (the adversarial edits of a user).
fn biped2_with(line: &str, replacement: &str) -> String {
    let src = crate::BIPED2_SOURCE;
    assert!(src.contains(line), "{line}");
    err(&src.replacen(line, replacement, 1))
}

#[test]
fn divisions_by_zero_are_errors_at_their_line() {
    let e = biped2_with("let g = 1/(1 - 2*eps)", "let g = 1/0");
    assert!(
        e.starts_with("t.model:13:") && e.contains("divides by zero"),
        "{e}"
    );
    let e = biped2_with(
        "point hip = [sin(q1), cos(q1)]",
        "point hip = [sin(q1)/0, cos(q1)]",
    );
    assert!(
        e.starts_with("t.model:18:") && e.contains("divides by zero"),
        "{e}"
    );
    let e = biped2_with("q2 = 2*pi - q2\n", "q2 = 2*pi - q2/0\n");
    assert!(
        e.contains("t.model:29:") && e.contains("divides by zero"),
        "{e}"
    );
    // Zero only after substitution: 1/(1 - 2 eps) with eps = 1/2.
    let e = biped2_with("param eps = 0.07", "param eps = 0.5");
    assert!(
        e.starts_with("t.model:13:") && e.contains("eps = 0.5"),
        "{e}"
    );
}

#[test]
fn constants_that_are_not_finite_numbers_are_errors() {
    for bad in ["sqrt(-1)", "ln(0)", "asin(2)", "exp(1000)"] {
        let e = biped2_with("let I = eps", &format!("let I = {bad}"));
        assert!(
            e.starts_with("t.model:11:") && e.contains("must be a finite number"),
            "{bad}: {e}"
        );
    }
}

#[test]
fn negative_masses_and_inertias_are_errors() {
    let e = biped2_with("let m = 1/2 - eps", "let m = eps - 1/2");
    assert!(e.contains("mass = ") && e.contains("must be ≥ 0"), "{e}");
    let e = biped2_with("let I = eps", "let I = -eps");
    assert!(e.contains("inertia = ") && e.contains("must be ≥ 0"), "{e}");
}

#[test]
fn messages_point_at_the_real_mistake() {
    // An unclosed `(` inside a point is not an arity error.
    let e = biped2_with(
        "point hip = [sin(q1), cos(q1)]",
        "point hip = [sin(q1, cos(q1)]",
    );
    assert!(
        e.starts_with("t.model:18:17:") && e.contains("never closed"),
        "{e}"
    );
    // A genuine second argument still is.
    let e = biped2_with(
        "point hip = [sin(q1), cos(q1)]",
        "point hip = [sin(q1, q2), cos(q1)]",
    );
    assert!(e.contains("`sin` takes 1 argument, found 2"), "{e}");
    // Circular and self-referencing lets.
    let e = biped2_with("let I = eps", "let I = m");
    assert!(
        e.starts_with("t.model:11:") && e.contains("before it is declared (line 12)"),
        "{e}"
    );
    let e = biped2_with("let I = eps", "let I = 2*I");
    assert!(e.contains("its own definition"), "{e}");
    // A byte-order mark is accepted, a NUL is named, not echoed.
    let with_bom = format!("\u{feff}{}", crate::BIPED2_SOURCE);
    crate::model::load("t.model", &with_bom, &mut Arena::new()).unwrap();
    let e = biped2_with("let I = eps", "let I = eps\0");
    assert!(e.contains("U+0000") && !e.contains('\0'), "{e}");
}

/// The messages of issue 13: each names the place and says what was expected.
mod design_messages {
    use super::*;

    const BASE: &str = "model a\ncoordinates q, r\nparam l = 1\n\
                        point p = l*[sin(q), cos(q)]\n\
                        body b { mass = 1, com = p, inertia = 1, angle = q }\n\
                        body c { mass = 1, com = p + [sin(q + r), cos(q + r)] }\n";

    fn ok(extra: &str) {
        let src = format!("{BASE}{extra}");
        if let Err(e) = crate::model::load("t.model", &src, &mut Arena::new()) {
            panic!("{e}");
        }
    }

    #[test]
    fn scalar_times_vector_and_its_misuse() {
        ok("point s = 2*p - l*[1, 0]\n");
        assert_eq!(
            err(&format!("{BASE}point s = p*2\n")),
            "t.model:7:12: a vector is scaled from the left: write `s * v` (e.g. `0.5*hip`, \
             `l*[sin(q1), cos(q1)]`); dividing a vector is `(1/s) * v`"
        );
    }

    #[test]
    fn points_used_before_their_declaration() {
        let e = err(
            "model a\ncoordinates q\npoint s = p\npoint p = [q, 0]\nbody b { mass = 1, com = s }\n",
        );
        assert_eq!(
            e,
            "t.model:3:11: point `p` is used before it is declared (line 4); declare points above their first use"
        );
    }

    #[test]
    fn inputs_on_combinations_and_between_bodies() {
        ok("input u on r - q\n");
        let e = err(&format!("{BASE}input u on q*r\n"));
        assert!(
            e.starts_with("t.model:7:12: input `u` acts on q*r, which is not linear"),
            "{e}"
        );
        let e = err(&format!("{BASE}input u on l*q\n"));
        assert!(e.contains("the coefficients must be numbers"), "{e}");
        let e = err(&format!("{BASE}input u on r\ninput w on 2*r\n"));
        assert!(
            e.starts_with("t.model:8:12:") && e.contains("combination of what the earlier inputs"),
            "{e}"
        );
        let e = err(&format!("{BASE}input u between b c\n"));
        assert_eq!(
            e,
            "t.model:7:19: body `c` has no `angle`: an input between bodies acts on their relative angle, so both need `angle = ...`"
        );
        let e = err(&format!("{BASE}input u between b x\n"));
        assert!(
            e.starts_with("t.model:7:19: unknown body `x` in `between` (the bodies are `b`, `c`)"),
            "{e}"
        );
        let e = err(&format!("{BASE}input u at q\n"));
        assert!(
            e.starts_with("t.model:7:9: expected `on` or `between`, found `at`"),
            "{e}"
        );
    }

    #[test]
    fn springs_and_dampers_take_constants() {
        ok("spring 2*l on q rest 0.1\ndamping l on r\npotential l*cos(q)\n");
        let e = err(&format!("{BASE}damping l between b b\n"));
        assert!(
            e.contains("a damper between `b` and itself does nothing"),
            "{e}"
        );
    }

    #[test]
    fn spring_and_damper_messages() {
        let e = err(&format!("{BASE}spring q on r\n"));
        assert!(
            e.contains("`q` is a coordinate, not allowed in a stiffness"),
            "{e}"
        );
        let e = err(&format!("{BASE}damping -1 on r\n"));
        assert!(
            e.contains("damping coefficient = -1") && e.contains("must be ≥ 0"),
            "{e}"
        );
        let e = err(&format!("{BASE}spring 1\n"));
        assert!(
            e.contains("expected a stiffness followed by `on EXPR` or `between BODY BODY`"),
            "{e}"
        );
    }

    #[test]
    fn inertia_without_angle() {
        let e = err("model a\ncoordinates q\nbody b { mass = 1, com = [q, 0], inertia = 1 }\n");
        assert_eq!(
            e,
            "t.model:3:6: body `b` has `inertia` but no `angle`: the rotational energy needs the body's absolute angle (`angle = ...`, measured like the coordinates)"
        );
    }

    #[test]
    fn lets_over_coordinates_are_geometry_not_constants() {
        ok("let th = q + r\npoint t = [sin(th), cos(th)]\n");
        let e = err(&format!(
            "{BASE}let th = q + r\nbody d {{ mass = th, com = p }}\n"
        ));
        assert!(e.contains("`th` is a `let` over coordinates"), "{e}");
        assert!(e.contains("not allowed in a mass"), "{e}");
    }
}

/// biped2 with a `pose` line appended.
fn biped2_posed(pose: &str) -> String {
    format!("{}\n{pose}\n", crate::BIPED2_SOURCE)
}

/// The line (1-based) of the appended `pose` in [`biped2_posed`].
fn pose_line() -> usize {
    crate::BIPED2_SOURCE.matches('\n').count() + 2
}

#[test]
fn pose_parses_validates_and_reaches_the_runtime() {
    use crate::runtime::Model;
    let m = crate::model::parse(
        "t.model",
        &biped2_posed("pose q1 = -0.1, q2 = pi + 2*eps"),
        &mut Arena::new(),
    )
    .unwrap();
    let p = m.pose.unwrap();
    assert_eq!(
        p.values
            .iter()
            .map(|(n, _)| n.text.as_str())
            .collect::<Vec<_>>(),
        ["q1", "q2"]
    );
    // Values are constants of the parameters; unnamed coordinates are 0.
    let mut i =
        crate::Interpreted::from_source("t.model", &biped2_posed("pose q2 = pi + 2*eps")).unwrap();
    assert_eq!(
        i.nominal_pose(),
        Some(vec![0.0, std::f64::consts::PI + 0.14])
    );
    i.set_parameter("eps", 0.1).unwrap();
    let p = i.nominal_pose().unwrap();
    assert!((p[1] - (std::f64::consts::PI + 0.2)).abs() < 1e-15, "{p:?}");
    // Without a `pose`, none.
    let plain = crate::Interpreted::from_source("t.model", crate::BIPED2_SOURCE).unwrap();
    assert_eq!(plain.nominal_pose(), None);
}

#[test]
fn pose_errors_are_at_their_line_and_column() {
    let l = pose_line();
    let e = |pose: &str| {
        crate::model::load("t.model", &biped2_posed(pose), &mut Arena::new())
            .unwrap_err()
            .to_string()
    };
    assert_eq!(
        e("pose q1 = -0.1, q4 = 3.4"),
        format!("t.model:{l}:17: unknown coordinate `q4` in `pose` (the coordinates are q1, q2)")
    );
    assert_eq!(
        e("pose q1 = 0.1, q1 = 0.2"),
        format!("t.model:{l}:16: `q1` given twice in `pose`")
    );
    assert!(
        e("pose q1 = q2").starts_with(&format!(
            "t.model:{l}:11: `q2` is a coordinate, not allowed in a pose value"
        )),
        "{}",
        e("pose q1 = q2")
    );
    assert!(
        e("pose q1 = sqrt(-1)").starts_with(&format!("t.model:{l}:11: `pose q1` = NaN")),
        "{}",
        e("pose q1 = sqrt(-1)")
    );
    assert_eq!(
        e("pose q1 = 0.1\npose q2 = 3"),
        format!("t.model:{}:1: `pose` may appear only once", l + 1)
    );
    assert_eq!(
        e("pose q1 0.1"),
        format!("t.model:{l}:9: expected `=`, found `0`")
    );
}
