//! Rust printer: an expression generic over `D: Scalar`.

use super::text::{P_ADD, P_ATOM, P_MUL};
use crate::expr::node::{Id, Node, rat_as_i64, rat_to_f64};
use crate::expr::nodes::Nodes;
use crate::expr::tape::rust_f64;

pub(super) fn print(a: &Nodes, e: Id) -> String {
    node(a, e).0
}

fn paren(s: (String, u8), min: u8) -> String {
    if s.1 < min { format!("({})", s.0) } else { s.0 }
}

fn node(a: &Nodes, e: Id) -> (String, u8) {
    match a.node(e) {
        Node::Num(_) | Node::Float(_) => {
            let v = a.const_value(e).unwrap_or(f64::NAN);
            (format!("D::from({})", rust_f64(v)), P_ATOM)
        }
        Node::Sym(s) if s == "pi" => ("D::from(std::f64::consts::PI)".into(), P_ATOM),
        Node::Sym(s) => (s.clone(), P_ATOM),
        Node::Func(f, x) => (
            format!("{}.{}()", paren(node(a, *x), P_ATOM), f.name()),
            P_ATOM,
        ),
        Node::Add(v) => {
            let mut s = String::new();
            for (i, &t) in v.iter().enumerate() {
                match (i, a.negative_coeff(t)) {
                    (0, _) => s += &paren(node(a, t), P_ADD),
                    (_, Some(_)) => {
                        s += " - ";
                        s += &paren(product(a, t, true), P_MUL);
                    }
                    _ => {
                        s += " + ";
                        s += &paren(node(a, t), P_ADD);
                    }
                }
            }
            (s, P_ADD)
        }
        Node::Mul(_) => product(a, e, false),
        Node::Pow(b, k) => {
            let base = paren(node(a, *b), P_ATOM);
            match a.as_rational(*k) {
                Some(r) => match rat_as_i64(r).and_then(|k| i32::try_from(k).ok()) {
                    Some(-1) => (format!("{base}.recip()"), P_ATOM),
                    Some(k) => (format!("{base}.powi({k})"), P_ATOM),
                    None => (format!("{base}.powf({})", rust_f64(rat_to_f64(r))), P_ATOM),
                },
                None => (format!("{base}.powd({})", node(a, *k).0), P_ATOM),
            }
        }
    }
}

/// A product (or number), negated when `negate` (used after ` - `).
fn product(a: &Nodes, e: Id, negate: bool) -> (String, u8) {
    let v = match a.node(e) {
        Node::Mul(v) => v.clone(),
        _ => vec![e],
    };
    let mut parts = Vec::with_capacity(v.len());
    let mut sign = if negate { -1.0 } else { 1.0 };
    for (i, &t) in v.iter().enumerate() {
        match a.as_rational(t) {
            Some(r) if i == 0 => {
                let c = sign * rat_to_f64(r);
                sign = 1.0;
                if c == -1.0 && v.len() > 1 {
                    sign = -1.0;
                } else if c != 1.0 || v.len() == 1 {
                    parts.push(format!("D::from({})", rust_f64(c)));
                }
            }
            _ => parts.push(paren(node(a, t), P_MUL + 1)),
        }
    }
    let s = parts.join(" * ");
    if sign < 0.0 {
        (format!("-{s}"), P_MUL)
    } else {
        (s, P_MUL)
    }
}
