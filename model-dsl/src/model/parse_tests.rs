//! Tests of `parse.rs`.
use super::*;

fn parse_ok(src: &str) -> ModelFile {
    parse("t.model", src, &mut Arena::new()).unwrap()
}

fn parse_err(src: &str) -> String {
    parse("t.model", src, &mut Arena::new())
        .unwrap_err()
        .to_string()
}

#[test]
fn biped2_statements() {
    let m = parse_ok(crate::BIPED2_SOURCE);
    assert_eq!(m.name.unwrap().text, "biped2");
    assert_eq!(m.coordinates.len(), 2);
    assert_eq!(
        (m.params.len(), m.lets.len(), m.points.len(), m.bodies.len()),
        (1, 3, 2, 2)
    );
    assert_eq!(m.relabel.unwrap().maps.len(), 2);
    assert_eq!(m.flat.unwrap().name.text, "y");
}

#[test]
fn comments_semicolons_and_multiline_bodies() {
    let m = parse_ok(
        "model a # c\ncoordinates q # c\nparam k = 2; let j = k*3 # c\nbody b {\n  mass = k # c\n  com = [q, 0]\n}\n",
    );
    assert_eq!(m.lets.len(), 1);
    assert_eq!(m.bodies[0].com.terms.len(), 1);
    assert!(m.bodies[0].inertia.is_none());
}

#[test]
fn errors_point_at_the_offending_token() {
    assert_eq!(
        parse_err("model a\nfoo b"),
        "t.model:2:1: unknown statement `foo`; expected one of model, coordinates, param, let, gravity, point, body, input, spring, potential, damping, contact, relabel, flat, pose, limit, swing_angle"
    );
    assert_eq!(
        parse_err("model a\nmodel b"),
        "t.model:2:1: `model` may appear only once"
    );
    assert_eq!(
        parse_err("body b { mass = 1 }"),
        "t.model:1:6: body `b` has no `com`"
    );
    assert_eq!(
        parse_err("body b { mass = 1, colour = 2 }"),
        "t.model:1:20: unknown body field `colour`; expected mass, com, inertia or angle"
    );
    assert_eq!(
        parse_err("input u q2"),
        "t.model:1:9: expected `on` or `between`, found `q2` (an input acts `on` a coordinate combination or `between` two bodies)"
    );
    assert_eq!(
        parse_err("param k ="),
        "t.model:1:10: expected an expression, found end of file"
    );
}

#[test]
fn a_dangling_operator_is_blamed_on_its_own_line() {
    // The case: `1/2 -` at the end of a line, then a new statement.
    assert_eq!(
        parse_err("model a\ncoordinates q1\nlet a = 1/2 -\n\nparam m = 2\n"),
        "t.model:3:13: expected an operand after `-` at the end of the line; the next line \
         starts with `param m`, which does not continue the expression"
    );
    // Through a comment, inside a body, inside a vector, at the end of the file.
    let e = parse_err("model a\ncoordinates q1\nlet a = q1 + # c\nlet b = 2\n");
    assert!(
        e.starts_with("t.model:3:12: expected an operand after `+`"),
        "{e}"
    );
    let e = parse_err("model a\ncoordinates q1\nbody b {\n  mass = 2 *\n  com = [q1, 0]\n}\n");
    assert!(
        e.starts_with("t.model:4:12: expected an operand after `*`"),
        "{e}"
    );
    assert!(e.contains("`com =`"), "{e}");
    let e = parse_err("model a\ncoordinates q1\npoint p = [q1 +\n, 0]\n");
    assert!(
        e.starts_with("t.model:3:15: expected an operand after `+`"),
        "{e}"
    );
    let e = parse_err("model a\ncoordinates q1\nlet a = q1 ^\n\n");
    assert_eq!(
        e,
        "t.model:3:12: expected an operand after `^`, found end of input"
    );
    // A real continuation still parses.
    let m = parse_ok("model a\ncoordinates q1\nlet a = q1 +\n  2*q1 -\n  sin(q1)\nlet b = a\n");
    assert_eq!(m.lets.len(), 2);
    let m = parse_ok("model a\ncoordinates q1\nbody b { mass = 1 +\n 2, com = [q1 *\n 2, 0] }\n");
    assert_eq!(m.bodies.len(), 1);
}

#[test]
fn an_unclosed_brace_names_the_braces_line() {
    assert_eq!(
        parse_err(
            "model a\ncoordinates q1\nbody b { mass = 1, com = [q1, 0]\nbody c { mass = 1, com = [q1, 0] }\n"
        ),
        "t.model:3:8: unclosed `{` of body `b`: expected `}` before the `body` statement on line 4"
    );
    let e =
        parse_err("model a\ncoordinates q1\nbody b {\n  mass = 1\n  com = [q1, 0]\n\nlet u = 2\n");
    assert!(
        e.starts_with("t.model:3:8: unclosed `{` of body `b`"),
        "{e}"
    );
    assert!(e.ends_with("before the `let` statement on line 7"), "{e}");
    let e = parse_err("model a\ncoordinates q1\nbody b {\n  mass = 1\n  com = [q1, 0]\n");
    assert_eq!(
        e,
        "t.model:3:8: unclosed `{` of body `b`: expected `}` before the end of the file"
    );
}

#[test]
fn an_unclosed_parenthesis_names_its_own_line() {
    let e = parse_err("model a\ncoordinates q1\nlet a = sin((q1)\nlet b = 2\n");
    assert_eq!(
        e,
        "t.model:3:12: unclosed `(`: expected `)` before `let` on line 4"
    );
    let e = parse_err("model a\ncoordinates q1\nlet a = (q1 +\n 2\n");
    assert_eq!(
        e,
        "t.model:3:9: unclosed `(`: expected `)` before the end of the file"
    );
    // On one line the column of the `(` is named (not a byte offset).
    let e = parse_err("model a\ncoordinates q1\nlet a = (q1 + 2]\n");
    assert_eq!(
        e,
        "t.model:3:16: expected `)` to close the `(` at column 9, found `]`"
    );
}

#[test]
fn a_vector_where_a_scalar_belongs_says_where_vectors_go() {
    let e = parse_err("model a\ncoordinates q1\nlet a = 2 * [q1, 0]\n");
    assert!(
        e.starts_with("t.model:3:13: expected expression, found `[`: a scalar is expected here"),
        "{e}"
    );
    assert!(e.contains("`point`"), "{e}");
}
