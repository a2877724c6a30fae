//! Simplification rules as named data: rewrites of a function applied to
//! a canonical argument ([`FUNC_RULES`]), and reductions of powers of atoms
//! inside products ([`POWER_RULES`]). Each has a one-line test in
//! `simplify/tests.rs`.
//!
//! The rules are identities on the real domain where the original is
//! defined, on principal branches: `sqrt(a)^2 = a` needs `a >= 0`,
//! `sin(asin(y)) = y` and `cos(asin(y)) = sqrt(1 - y^2)` need `|y| <= 1`,
//! `exp(ln(y)) = y` needs `y > 0`. Outside those domains the original
//! evaluates to NaN while the simplified form may be finite.

use super::RatFun;
use super::Simplifier;
use super::poly::Poly;
use crate::expr::node::{Func, Id, Node, Rational, rat_as_i64};
use crate::expr::nodes::Nodes;
use num_traits::{One, Signed, Zero};

/// A rewrite of `f(x)` for canonical `x`; `None` if it does not apply.
pub struct FuncRule {
    /// Rule name.
    pub name: &'static str,
    /// What it does, in one line.
    pub doc: &'static str,
    pub(crate) apply: fn(&mut Simplifier<'_>, Func, Id) -> Option<RatFun>,
}

/// Rewrites of function applications, tried in order.
pub const FUNC_RULES: &[FuncRule] = &[
    FuncRule {
        name: "fold-exact",
        doc: "exact values: sin(0) = 0, sqrt(9/4) = 3/2, asin(1) = pi/2, ln(1) = 0",
        apply: fold_exact,
    },
    FuncRule {
        name: "tan-def",
        doc: "tan(x) = sin(x)/cos(x)",
        apply: tan_def,
    },
    FuncRule {
        name: "trig-pi-shift",
        doc: "sin(x + k*pi/2), cos(x + k*pi/2) by quarter turns",
        apply: pi_shift,
    },
    FuncRule {
        name: "odd-even",
        doc: "sin, asin, atan odd; cos even; acos(-x) = pi - acos(x)",
        apply: odd_even,
    },
    FuncRule {
        name: "trig-of-inverse",
        doc: "sin(asin y) = y, cos(asin y) = sqrt(1 - y^2), sin(atan y) = y/sqrt(1 + y^2), …",
        apply: trig_of_inverse,
    },
    FuncRule {
        name: "exp-ln",
        doc: "ln(exp(y)) = y, exp(ln(y)) = y",
        apply: exp_ln,
    },
];

/// A reduction of `atom^k` inside a product.
pub struct PowerRule {
    /// Rule name.
    pub name: &'static str,
    /// What it does, in one line.
    pub doc: &'static str,
}

/// Power reductions applied to every monomial of a product.
pub const POWER_RULES: &[PowerRule] = &[
    PowerRule {
        name: "pythagoras",
        doc: "sin(x)^(2q + r) = sin(x)^r * (1 - cos(x)^2)^q with r in {0, 1}, also for q < 0",
    },
    PowerRule {
        name: "sqrt-power",
        doc: "sqrt(a)^(2q + r) = a^q * sqrt(a)^r, |r| <= 1",
    },
    PowerRule {
        name: "sqrt-absorb",
        doc: "Q/sqrt(a) with Q = q*a + r becomes q*sqrt(a) + r/sqrt(a) (see simplify/sqrt.rs)",
    },
    PowerRule {
        name: "power-power",
        doc: "b^(n/q) = (b^(1/q))^n and (b^(1/q))^(q*m + r) = b^m * (b^(1/q))^r",
    },
];

/// Canonical `f(x)` for canonical `x`.
pub(crate) fn apply(a: &mut Simplifier<'_>, f: Func, x: Id) -> RatFun {
    for r in FUNC_RULES {
        if let Some(v) = (r.apply)(a, f, x) {
            return v;
        }
    }
    let id = a.insert(Node::Func(f, x));
    RatFun::atom(id)
}

fn rat(p: i64, q: i64) -> Rational {
    Rational::new(p.into(), q.into())
}

fn pi_times(a: &mut Simplifier<'_>, c: Rational) -> RatFun {
    let pi = a.sym("pi");
    RatFun::poly(Poly::monomial(vec![(pi, 1)], c))
}

fn fold_exact(a: &mut Simplifier<'_>, f: Func, x: Id) -> Option<RatFun> {
    let v = a.as_rational(x)?.clone();
    let z = v.is_zero();
    let one = v.is_one();
    let m1 = v == -Rational::one();
    Some(match f {
        Func::Sin | Func::Tan | Func::Asin | Func::Atan if z => RatFun::int(0),
        Func::Cos | Func::Exp if z => RatFun::int(1),
        Func::Acos | Func::Ln if one => RatFun::int(0),
        Func::Asin if one || m1 => pi_times(a, rat(if one { 1 } else { -1 }, 2)),
        Func::Acos if z => pi_times(a, rat(1, 2)),
        Func::Acos if m1 => pi_times(a, rat(1, 1)),
        Func::Atan if one || m1 => pi_times(a, rat(if one { 1 } else { -1 }, 4)),
        Func::Sqrt if !v.is_negative() => {
            let n = v.numer().sqrt();
            let d = v.denom().sqrt();
            if &n * &n == *v.numer() && &d * &d == *v.denom() {
                RatFun::constant(Rational::new(n, d))
            } else {
                return None;
            }
        }
        _ => return None,
    })
}

fn tan_def(a: &mut Simplifier<'_>, f: Func, x: Id) -> Option<RatFun> {
    if f != Func::Tan {
        return None;
    }
    let s = apply(a, Func::Sin, x);
    let c = apply(a, Func::Cos, x);
    let ic = a.rf_recip(&c);
    Some(a.rf_mul(&s, &ic))
}

fn pi_shift(a: &mut Simplifier<'_>, f: Func, x: Id) -> Option<RatFun> {
    if f != Func::Sin && f != Func::Cos {
        return None;
    }
    let r = a.rf(x);
    if !r.den.is_empty() {
        return None;
    }
    let pi = a.sym("pi");
    let c = r.num.coeff_of(&vec![(pi, 1)])?.clone();
    let two_c = &c * Rational::from_integer(2.into());
    let mut rest = r.num.clone();
    rest.add_term(vec![(pi, 1)], -c.clone());
    let rest = a.build(&RatFun::poly(rest));
    if !two_c.is_integer() {
        // reduce the multiple of pi into [0, 2)
        let k = (&c / Rational::from_integer(2.into())).floor();
        if k.is_zero() {
            return None;
        }
        let shifted = c - k * Rational::from_integer(2.into());
        let p = a.rat(shifted);
        let pie = a.sym("pi");
        let t = a.mul(p, pie);
        let arg = a.add(rest, t);
        let arg = a.simplify(arg);
        return Some(apply(a, f, arg));
    }
    let q = rat_as_i64(&two_c)?.rem_euclid(4);
    // f(rest + q*pi/2): quarter turns
    let (g, neg) = match (f, q) {
        (Func::Sin, 0) => (Func::Sin, false),
        (Func::Sin, 1) => (Func::Cos, false),
        (Func::Sin, 2) => (Func::Sin, true),
        (Func::Sin, _) => (Func::Cos, true),
        (_, 0) => (Func::Cos, false),
        (_, 1) => (Func::Sin, true),
        (_, 2) => (Func::Cos, true),
        _ => (Func::Sin, false),
    };
    let v = apply(a, g, rest);
    Some(if neg {
        a.rf_mul(&v, &RatFun::int(-1))
    } else {
        v
    })
}

fn odd_even(a: &mut Simplifier<'_>, f: Func, x: Id) -> Option<RatFun> {
    if !matches!(
        f,
        Func::Sin | Func::Cos | Func::Asin | Func::Atan | Func::Acos
    ) || !a.reads_negative(x)
    {
        return None;
    }
    let nx = a.neg(x);
    let nx = a.simplify(nx);
    let v = apply(a, f, nx);
    Some(match f {
        Func::Cos => v,
        Func::Acos => {
            let pi = pi_times(a, Rational::one());
            let m = a.rf_mul(&v, &RatFun::int(-1));
            a.rf_add(&pi, &m)
        }
        _ => a.rf_mul(&v, &RatFun::int(-1)),
    })
}

fn trig_of_inverse(a: &mut Simplifier<'_>, f: Func, x: Id) -> Option<RatFun> {
    let Node::Func(g, y) = *a.node(x) else {
        return None;
    };
    let one = a.int(1);
    let y2 = a.powi(y, 2);
    let e = match (f, g) {
        (Func::Sin, Func::Asin) | (Func::Cos, Func::Acos) => y,
        (Func::Cos, Func::Asin) | (Func::Sin, Func::Acos) => {
            let d = a.sub(one, y2);
            a.func(Func::Sqrt, d)
        }
        (Func::Sin, Func::Atan) | (Func::Cos, Func::Atan) => {
            let d = a.add(one, y2);
            let s = a.func(Func::Sqrt, d);
            let n = if f == Func::Sin { y } else { one };
            a.div(n, s)
        }
        _ => return None,
    };
    Some(a.rf(e))
}

fn exp_ln(a: &mut Simplifier<'_>, f: Func, x: Id) -> Option<RatFun> {
    match (f, a.node(x)) {
        (Func::Ln, Node::Func(Func::Exp, y)) | (Func::Exp, Node::Func(Func::Ln, y)) => {
            let y = *y;
            Some(a.rf(y))
        }
        _ => None,
    }
}

/// Largest `|k|` for which `atom^k` is reduced.
const MAX_REDUCED_POWER: i32 = 64;

/// Whether `atom^k` is reduced by a [`POWER_RULES`] entry.
pub(crate) fn reducible(a: &Nodes, x: Id, k: i32) -> bool {
    // Beyond this the reductions would expand huge powers; such powers stay as they are.
    if k.abs() > MAX_REDUCED_POWER {
        return false;
    }
    match a.node(x) {
        Node::Func(Func::Sin, _) => k >= 2 || k <= -1,
        Node::Func(Func::Sqrt, _) => k.abs() >= 2,
        Node::Pow(_, r) => a
            .as_rational(*r)
            .and_then(|r| rat_as_i64(&Rational::from_integer(r.denom().clone())))
            .is_some_and(|q| q > 1 && i64::from(k).abs() >= q),
        _ => false,
    }
}

/// Reduce `atom^k`: returns the exponent left on the atom and the factor
/// that replaces the rest.
pub(crate) fn reduce_atom(a: &mut Simplifier<'_>, x: Id, k: i32) -> (i32, RatFun) {
    match a.node(x).clone() {
        Node::Func(Func::Sin, arg) => {
            let c = apply(a, Func::Cos, arg);
            let c2 = a.rf_mul(&c, &c);
            let m = a.rf_mul(&c2, &RatFun::int(-1));
            let one_minus = a.rf_add(&RatFun::int(1), &m);
            (k.rem_euclid(2), a.rf_powi(&one_minus, k.div_euclid(2)))
        }
        Node::Func(Func::Sqrt, arg) => {
            let r = a.rf(arg);
            (k % 2, a.rf_powi(&r, k / 2))
        }
        Node::Pow(b, r) => {
            let q = a
                .as_rational(r)
                .and_then(|r| rat_as_i64(&Rational::from_integer(r.denom().clone())))
                .unwrap_or(1);
            let q = i32::try_from(q).unwrap_or(1);
            let rb = a.rf(b);
            (k % q, a.rf_powi(&rb, k / q))
        }
        _ => (k, RatFun::int(1)),
    }
}

impl Simplifier<'_> {
    /// Apply the power rules to every monomial of `p`.
    pub(crate) fn reduce(&mut self, p: Poly) -> RatFun {
        let needs = |a: &Nodes, m: &super::Mono| m.iter().any(|&(x, e)| reducible(a, x, e));
        if !p.terms.keys().any(|m| needs(self, m)) {
            return RatFun::poly(p);
        }
        let mut keep = Poly::zero();
        let mut extra = Vec::new();
        for (m, c) in p.terms {
            match m.iter().position(|&(x, e)| reducible(self, x, e)) {
                Some(i) => {
                    let (x, e) = m[i];
                    let (left, rep) = reduce_atom(self, x, e);
                    let mut rest = m.clone();
                    if left == 0 {
                        rest.remove(i);
                    } else {
                        rest[i].1 = left;
                    }
                    let t = RatFun::poly(Poly::monomial(rest, c));
                    extra.push(self.rf_mul(&t, &rep));
                }
                None => keep.add_term(m, c),
            }
        }
        let mut acc = RatFun::poly(keep);
        for x in extra {
            acc = self.rf_add(&acc, &x);
        }
        acc
    }
}
