//! Rust printer: an expression generic over `D: Scalar`.

use super::text::{P_ADD, P_ATOM, P_MUL};
use crate::expr::arena::Arena;
use crate::expr::node::{Id, Node, rat_as_i64, rat_to_f64};
use crate::expr::tape::rust_f64;

pub(super) fn print(a: &Arena, e: Id) -> String {
    node(a, e).0
}

fn paren(s: (String, u8), min: u8) -> String {
    if s.1 < min { format!("({})", s.0) } else { s.0 }
}

fn node(a: &Arena, e: Id) -> (String, u8) {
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
            let s = v
                .iter()
                .map(|&t| paren(node(a, t), P_ADD))
                .collect::<Vec<_>>()
                .join(" + ");
            (s, P_ADD)
        }
        Node::Mul(v) => {
            if let Some(r) = a.as_rational(v[0])
                && rat_to_f64(r) == -1.0
                && v.len() == 2
            {
                return (format!("-{}", paren(node(a, v[1]), P_ATOM)), P_MUL);
            }
            let s = v
                .iter()
                .map(|&t| paren(node(a, t), P_MUL + 1))
                .collect::<Vec<_>>()
                .join(" * ");
            (s, P_MUL)
        }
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
