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
    assert_eq!(
        err(&format!(
            "{HEAD}point p = [q, r]\nbody b {{ mass = 1, com = p }}\n"
        )),
        "t.model:2:1: missing `contact POINT` (the swing foot)"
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
