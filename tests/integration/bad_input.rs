//! Bad model files: each gives one clear error with `file:line:col`; a parser fuzz test
//! finds no panic.

use crate::common;

use model_dsl::{Derivation, Interpreted};

fn err(src: &str) -> String {
    Derivation::from_source("bad.model", src)
        .map(|_| ())
        .unwrap_err()
        .to_string()
}

fn with(line: &str, replacement: &str) -> String {
    let src = model_dsl::BIPED2_SOURCE;
    assert!(src.contains(line), "{line}");
    src.replacen(line, replacement, 1)
}

fn line_of(src: &str, needle: &str) -> usize {
    src.lines().position(|l| l.contains(needle)).unwrap() + 1
}

#[test]
fn malformed_syntax() {
    let src = with("let m = 1/2 - eps", "let m = 1/2 - * eps");
    let e = err(&src);
    assert!(
        e.starts_with(&format!("bad.model:{}:", line_of(&src, "let m"))),
        "{e}"
    );
    let src = with("param eps = 0.07", "param eps 0.07");
    let e = err(&src);
    assert_eq!(
        e,
        format!(
            "bad.model:{}:11: expected `=`, found `0`",
            line_of(&src, "param eps")
        )
    );
    let e = err(&with("coordinates q1, q2", "coordinates q1 q2"));
    assert!(e.contains("expected end of line, found `q2`"), "{e}");
    let e = err(&with(
        "point hip = [sin(q1), cos(q1)]",
        "point hip = [sin(q1), cos(q1)",
    ));
    assert!(e.contains("expected `]`"), "{e}");
    let e = err(&with("model biped2", "modle biped2"));
    assert!(e.contains("unknown statement `modle`"), "{e}");
}

#[test]
fn unknown_names() {
    let src = with("let m = 1/2 - eps", "let m = 1/2 - epsilon");
    let e = err(&src);
    let l = line_of(&src, "let m");
    let col = src.lines().nth(l - 1).unwrap().find("epsilon").unwrap() + 1;
    assert_eq!(
        e,
        format!("bad.model:{l}:{col}: unknown name `epsilon` in a derived parameter")
    );
    let e = err(&with("input u on q2", "input u on q3"));
    assert!(
        e.contains("unknown name `q3` in an input (a combination of the coordinates)"),
        "{e}"
    );
    let e = err(&with("contact swing_foot", "contact swing_fot"));
    assert!(e.contains("unknown point `swing_fot`"), "{e}");
    // A let over coordinates is a named subexpression: the error is where it is
    // used as a constant (`gravity g`), with what is allowed.
    let e = err(&with("let g = 1/(1 - 2*eps)", "let g = 1/(1 - 2*q1)"));
    assert!(
        e.contains("`g` is a `let` over coordinates") && e.contains("not allowed in gravity"),
        "{e}"
    );
}

#[test]
fn wrong_arity() {
    let e = err(&with(
        "point hip = [sin(q1), cos(q1)]",
        "point hip = [sin(q1), cos(q1), 0]",
    ));
    assert!(e.contains("a point has 2 components"), "{e}");
    let e = err(&with(
        "point hip = [sin(q1), cos(q1)]",
        "point hip = [sin(q1)]",
    ));
    assert!(e.contains("a point has 2 components"), "{e}");
    let e = err(&with(
        "relabel q1 = q1 + q2 - pi, q2 = 2*pi - q2",
        "relabel q1 = q1 + q2 - pi",
    ));
    assert!(e.contains("`relabel` does not give `q2`"), "{e}");
    let e = err(&with(
        "point hip = [sin(q1), cos(q1)]",
        "point hip = [sin(q1, q2), cos(q1)]",
    ));
    assert!(e.starts_with("bad.model:"), "{e}");
    // Slices of the wrong length are errors from the Result-returning methods.
    use model_dsl::runtime::Model;
    let m = models::Biped2::default();
    assert!(m.impact(&[0.1], &[0.0, 0.0]).is_err());
    assert!(m.flat_derivatives(&[0.1, 0.2, 0.3], &[0.0, 0.0]).is_err());
}

#[test]
fn non_flat_output_names_the_failing_condition() {
    let d = Derivation::from_source("compass.model", model_dsl::COMPASS_SOURCE).unwrap();
    let e = d.flat_error().unwrap().to_string();
    assert!(e.starts_with("compass.model:"), "{e}");
    assert!(e.contains("D[0][1] = ") || e.contains("D[0][0] = "), "{e}");
    assert!(e.contains("depends on q2"), "{e}");
    // The compass gait still derives dynamics and impact.
    use model_dsl::runtime::Model;
    let m = Interpreted::from_derivation(d);
    assert!(!m.is_flat());
    assert!(
        m.impact(&[-0.2, std::f64::consts::PI + 0.4], &[-0.5, 0.3])
            .is_ok()
    );
    // A wrong output for biped2: not proportional to the unactuated row of D.
    let src = with("flat y = q1 + eps*q2", "flat y = q1 + 2*eps*q2");
    let d = Derivation::from_source("bad.model", &src).unwrap();
    let e = d.flat_error().unwrap().to_string();
    assert!(
        e.contains("not proportional to the unactuated row of D: D[0]·q = q1 + eps*q2"),
        "{e}"
    );
    assert!(
        e.starts_with(&format!("bad.model:{}:", line_of(&src, "flat y"))),
        "{e}"
    );
}

#[test]
fn singular_mass_matrix() {
    // A swing leg with neither mass nor inertia: nothing moves with q2.
    let src = with(
        "body swing_leg { mass = m, com = hip, inertia = I, angle = q1 + q2 }",
        "body swing_leg { mass = 0, com = hip }",
    );
    let e = err(&src);
    assert!(
        e.starts_with(&format!(
            "bad.model:{}:1: singular mass matrix",
            line_of(&src, "coordinates")
        )),
        "{e}"
    );
}

#[test]
fn parser_fuzz_finds_no_panic() {
    use proptest::prelude::*;
    use proptest::sample::Index;
    use std::cell::Cell;
    let alphabet: Vec<char> =
        "[](){}=,;+-*/^#\n q1q2eps0.7e-3_pi sin body point model é∂\t'\" on between"
            .chars()
            .collect();
    // The new syntax too: inputs between bodies, damping, scaled vectors, lets over
    // coordinates, no contact.
    let bases = [
        model_dsl::BIPED2_SOURCE,
        model_dsl::COMPASS_SOURCE,
        include_str!("../../models/acrobot.model"),
        include_str!("../../models/torso_biped.model"),
    ];
    // One to six edits: replace, remove, insert a character, or cut up to 40 characters.
    let edit = (
        0..4u8,
        any::<Index>(),
        prop::sample::select(alphabet.clone()),
        0..40usize,
    );
    let mutant = (
        prop::sample::select(bases.to_vec()),
        prop::collection::vec(edit, 1..7),
    );
    let errors = Cell::new(0);
    common::check(1000, 99, mutant, |(base, edits)| {
        let mut s: Vec<char> = base.chars().collect();
        for (op, at, c, cut) in edits {
            let i = at.index(s.len());
            match op {
                0 => s[i] = c,
                1 => {
                    s.remove(i);
                }
                2 => s.insert(i, c),
                _ => {
                    s.drain(i..(i + cut).min(s.len()));
                }
            }
        }
        let text: String = s.into_iter().collect();
        if let Err(e) = Derivation::from_source("fuzz.model", &text) {
            errors.set(errors.get() + 1);
            let msg = e.to_string();
            prop_assert!(msg.starts_with("fuzz.model:"), "{}", msg);
        }
        Ok(())
    });
    assert!(
        errors.get() > 200,
        "the mutations should break most files ({})",
        errors.get()
    );
    // Pure noise.
    let noise = prop::collection::vec(prop::sample::select(alphabet), 0..80);
    common::check(500, 100, noise, |chars| {
        let text: String = chars.into_iter().collect();
        let _ = Derivation::from_source("noise.model", &text);
        Ok(())
    });
}

#[test]
fn a_line_ending_in_an_operator_is_blamed_on_that_line() {
    // issue 11: `let m = 1/2 -` followed by the next statement.
    let src = with("let m = 1/2 - eps", "let m = 1/2 -");
    let l = line_of(&src, "let m");
    let col = src.lines().nth(l - 1).unwrap().rfind('-').unwrap() + 1;
    let e = err(&src);
    assert!(
        e.starts_with(&format!(
            "bad.model:{l}:{col}: expected an operand after `-` at the end of the line"
        )),
        "{e}"
    );
}

#[test]
fn an_unclosed_brace_is_blamed_on_the_brace() {
    let body = "body swing_leg { mass = m, com = hip, inertia = I, angle = q1 + q2 }";
    let src = with(body, body.trim_end_matches(" }"));
    let l = line_of(&src, "body swing_leg");
    let col = src.lines().nth(l - 1).unwrap().find('{').unwrap() + 1;
    let e = err(&src);
    assert!(
        e.starts_with(&format!(
            "bad.model:{l}:{col}: unclosed `{{` of body `swing_leg`: expected `}}` before"
        )),
        "{e}"
    );
}
