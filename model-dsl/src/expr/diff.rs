//! Symbolic differentiation. The derivative of each elementary function is
//! a named rule in [`DIFF_RULES`]; sums, products and powers follow the
//! usual calculus.

use super::arena::Arena;
use super::node::{Func, Id, Node};
use std::collections::HashMap;

/// A derivative rule: `d/dx f(x)` as an expression of `x`.
pub struct DiffRule {
    /// Rule name, e.g. `d-sin`.
    pub name: &'static str,
    /// The function it differentiates.
    pub func: Func,
    /// Builds `f'(x)`.
    pub derivative: fn(&mut Arena, Id) -> Id,
}

/// The derivative of every elementary function.
pub const DIFF_RULES: &[DiffRule] = &[
    DiffRule {
        name: "d-sin",
        func: Func::Sin,
        derivative: |a, x| a.func(Func::Cos, x),
    },
    DiffRule {
        name: "d-cos",
        func: Func::Cos,
        derivative: |a, x| {
            let s = a.func(Func::Sin, x);
            a.neg(s)
        },
    },
    DiffRule {
        name: "d-tan",
        func: Func::Tan,
        derivative: |a, x| {
            let c = a.func(Func::Cos, x);
            a.powi(c, -2)
        },
    },
    DiffRule {
        name: "d-asin",
        func: Func::Asin,
        derivative: |a, x| one_over_sqrt_1_minus_sq(a, x, 1),
    },
    DiffRule {
        name: "d-acos",
        func: Func::Acos,
        derivative: |a, x| one_over_sqrt_1_minus_sq(a, x, -1),
    },
    DiffRule {
        name: "d-atan",
        func: Func::Atan,
        derivative: |a, x| {
            let x2 = a.powi(x, 2);
            let one = a.int(1);
            let d = a.add(one, x2);
            a.powi(d, -1)
        },
    },
    DiffRule {
        name: "d-sqrt",
        func: Func::Sqrt,
        derivative: |a, x| {
            let s = a.func(Func::Sqrt, x);
            let h = a.rational(1, 2);
            let is = a.powi(s, -1);
            a.mul(h, is)
        },
    },
    DiffRule {
        name: "d-exp",
        func: Func::Exp,
        derivative: |a, x| a.func(Func::Exp, x),
    },
    DiffRule {
        name: "d-ln",
        func: Func::Ln,
        derivative: |a, x| a.powi(x, -1),
    },
];

fn one_over_sqrt_1_minus_sq(a: &mut Arena, x: Id, sign: i64) -> Id {
    let x2 = a.powi(x, 2);
    let one = a.int(1);
    let d = a.sub(one, x2);
    let s = a.func(Func::Sqrt, d);
    let sg = a.int(sign);
    let inv = a.powi(s, -1);
    a.mul(sg, inv)
}

/// The rule for `f`.
pub fn rule(f: Func) -> &'static DiffRule {
    DIFF_RULES
        .iter()
        .find(|r| r.func == f)
        .unwrap_or(&DIFF_RULES[0])
}

impl Arena {
    /// `∂e/∂var`, simplified.
    pub fn diff(&mut self, e: Id, var: &str) -> Id {
        let e = self.simplify(e);
        let d = self.diff_raw(e, var);
        self.simplify(d)
    }

    /// `∂e/∂var` by the rules, not simplified.
    pub fn diff_raw(&mut self, e: Id, var: &str) -> Id {
        let order = self.reachable(&[e]);
        let mut d: HashMap<Id, Id> = HashMap::with_capacity(order.len());
        let zero = self.int(0);
        for id in order {
            let node = self.node(id).clone();
            let r = match node {
                Node::Num(_) | Node::Float(_) => zero,
                Node::Sym(s) => self.int(i64::from(s == var)),
                Node::Add(v) => {
                    let ds: Vec<Id> = v.iter().map(|c| d[c]).collect();
                    self.add_all(&ds)
                }
                Node::Mul(v) => {
                    let mut terms = Vec::new();
                    for i in 0..v.len() {
                        if self.is_zero(d[&v[i]]) {
                            continue;
                        }
                        let mut f = v.clone();
                        f[i] = d[&v[i]];
                        terms.push(self.mul_all(&f));
                    }
                    self.add_all(&terms)
                }
                Node::Pow(b, k) => {
                    let (db, dk) = (d[&b], d[&k]);
                    let mut terms = Vec::new();
                    if !self.is_zero(db) {
                        // k * b^(k-1) * b'
                        let m1 = self.int(-1);
                        let km1 = self.add(k, m1);
                        let p = self.pow(b, km1);
                        terms.push(self.mul_all(&[k, p, db]));
                    }
                    if !self.is_zero(dk) {
                        // b^k * ln(b) * k'
                        let l = self.func(Func::Ln, b);
                        terms.push(self.mul_all(&[id, l, dk]));
                    }
                    self.add_all(&terms)
                }
                Node::Func(f, x) => {
                    let dx = d[&x];
                    if self.is_zero(dx) {
                        zero
                    } else {
                        let fp = (rule(f).derivative)(self, x);
                        self.mul(fp, dx)
                    }
                }
            };
            d.insert(id, r);
        }
        d[&e]
    }
}

#[cfg(test)]
mod tests {
    use crate::expr::{Arena, parse_expr};

    fn check(f: &str, x: &str, expect: &str) {
        let mut a = Arena::new();
        let e = parse_expr(f, &mut a).unwrap();
        let d = a.diff(e, x);
        let want = parse_expr(expect, &mut a).unwrap();
        let want = a.simplify(want);
        assert_eq!(a.to_text(d), a.to_text(want), "d/d{x} {f}");
    }

    #[test]
    fn d_sin() {
        check("sin(x)", "x", "cos(x)")
    }
    #[test]
    fn d_cos() {
        check("cos(q1 + q2)", "q1", "-sin(q1 + q2)")
    }
    #[test]
    fn d_tan() {
        check("tan(x)", "x", "1/cos(x)^2")
    }
    #[test]
    fn d_asin() {
        check("asin(x)", "x", "1/sqrt(1 - x^2)")
    }
    #[test]
    fn d_acos() {
        check("acos(x)", "x", "-1/sqrt(1 - x^2)")
    }
    #[test]
    fn d_atan() {
        check("atan(x)", "x", "1/(1 + x^2)")
    }
    #[test]
    fn d_sqrt() {
        check("sqrt(x)", "x", "1/(2*sqrt(x))")
    }
    #[test]
    fn d_exp() {
        check("exp(2*x)", "x", "2*exp(2*x)")
    }
    #[test]
    fn d_ln() {
        check("ln(x)", "x", "1/x")
    }
    #[test]
    fn d_pow() {
        check("x^3", "x", "3*x^2")
    }
    #[test]
    fn d_pow_sym() {
        check("2^x", "x", "2^x*ln(2)")
    }
    #[test]
    fn d_mul() {
        check("x*y", "x", "y")
    }
    #[test]
    fn d_const() {
        check("eps", "q1", "0")
    }
}
