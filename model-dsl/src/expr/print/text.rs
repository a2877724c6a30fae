//! Plain-text printer: the model language's infix syntax, minimal parens.

use super::{Fraction, fraction};
use crate::expr::node::{Id, Node, Rational};
use crate::expr::nodes::Nodes;
use num_traits::{One, Signed};

/// Precedence levels: sum < product/negation < power < atom.
pub(crate) const P_ADD: u8 = 1;
pub(crate) const P_MUL: u8 = 2;
pub(crate) const P_POW: u8 = 3;
pub(crate) const P_ATOM: u8 = 4;

pub(super) fn print(a: &Nodes, e: Id) -> String {
    node(a, e).0
}

fn paren(s: (String, u8), min: u8) -> String {
    if s.1 < min { format!("({})", s.0) } else { s.0 }
}

fn rat(r: &Rational) -> (String, u8) {
    if r.is_integer() {
        (
            r.numer().to_string(),
            if r.is_negative() { P_MUL } else { P_ATOM },
        )
    } else {
        (format!("{}/{}", r.numer(), r.denom()), P_MUL)
    }
}

/// Terms of a sum in reading order: a leading negative term is swapped with
/// the first non-negative one (`-x + 1` reads `1 - x`).
pub(crate) fn reading_order(a: &Nodes, terms: &[Id]) -> Vec<Id> {
    let mut t = terms.to_vec();
    if a.negative_coeff(t[0]).is_some()
        && let Some(i) = t.iter().position(|&x| a.negative_coeff(x).is_none())
    {
        let x = t.remove(i);
        t.insert(0, x);
    }
    t
}

fn node(a: &Nodes, e: Id) -> (String, u8) {
    match a.node(e) {
        Node::Num(r) => rat(r),
        Node::Float(b) => {
            let v = b.value();
            let s = if v.is_nan() {
                "(0/0)"
            } else if v > 0.0 {
                "(1/0)"
            } else {
                "(-1/0)"
            };
            (s.into(), P_ATOM)
        }
        Node::Sym(s) => (s.clone(), P_ATOM),
        Node::Func(f, x) => (format!("{}({})", f.name(), node(a, *x).0), P_ATOM),
        Node::Add(v) => {
            let mut s = String::new();
            for (i, &t) in reading_order(a, v).iter().enumerate() {
                if i == 0 {
                    s += &paren(node(a, t), P_ADD);
                } else {
                    let fr = fraction(a, t);
                    if fr.negative {
                        s += " - ";
                        s += &paren(frac(a, &fr, false), P_MUL);
                    } else {
                        s += " + ";
                        s += &paren(node(a, t), P_MUL.min(P_ADD + 1));
                    }
                }
            }
            (s, P_ADD)
        }
        Node::Pow(b, k) if a.as_rational(*k).is_some_and(|r| r.is_negative()) => {
            frac(a, &fraction(a, e), true)
        }
        Node::Mul(_) => frac(a, &fraction(a, e), true),
        Node::Pow(b, k) => power(a, *b, node(a, *k)),
    }
}

fn power(a: &Nodes, b: Id, k: (String, u8)) -> (String, u8) {
    (
        format!("{}^{}", paren(node(a, b), P_ATOM), paren(k, P_ATOM)),
        P_POW,
    )
}

fn frac(a: &Nodes, fr: &Fraction, signed: bool) -> (String, u8) {
    let mut num: Vec<(String, u8)> = Vec::new();
    if !fr.coeff_num.is_one() || fr.num.is_empty() {
        num.push(rat(&fr.coeff_num));
    }
    num.extend(fr.num.iter().map(|&x| node(a, x)));
    let mut den: Vec<(String, u8)> = Vec::new();
    if !fr.coeff_den.is_one() {
        den.push(rat(&fr.coeff_den));
    }
    for (b, k) in &fr.den {
        if k.is_one() {
            den.push(node(a, *b));
        } else {
            den.push(power(a, *b, rat(k)));
        }
    }
    let mut out = if num.len() == 1 && den.is_empty() {
        num.pop().unwrap_or_default()
    } else {
        let n = num
            .into_iter()
            .map(|x| paren(x, P_POW))
            .collect::<Vec<_>>()
            .join("*");
        if den.is_empty() {
            (n, P_MUL)
        } else {
            let d = if den.len() == 1 {
                paren(den.pop().unwrap_or_default(), P_POW)
            } else {
                format!(
                    "({})",
                    den.into_iter()
                        .map(|x| paren(x, P_POW))
                        .collect::<Vec<_>>()
                        .join("*")
                )
            };
            (format!("{n}/{d}"), P_MUL)
        }
    };
    if signed && fr.negative {
        out = (format!("-{}", paren(out, P_MUL)), P_MUL);
    }
    out
}
