//! Canonical simplification.
//!
//! Every expression is brought to a rational function `N / (f1^k1 … fn^kn)`
//! over *atoms* (symbols, canonical function applications, non-integer
//! powers): `N` is an expanded Laurent polynomial with exact rational
//! coefficients, each `fi` a primitive polynomial (integer coprime
//! coefficients, first term positive, no monomial factor). Factors that
//! divide `N` exactly are cancelled, so `2*(1/2 - eps)/(1 - 2*eps)` is `1`.
//! Products are reduced by the rules in [`rules`] (`sin(x)^2 → 1 - cos(x)^2`,
//! `sqrt(a)^2 → a`, …) and function applications by [`rules::FUNC_RULES`].
//! The result is rebuilt as nodes in a structural order that does not
//! depend on insertion history; see [`Simplifier::simplify`].
//!
//! The [`Simplifier`] owns its caches (canonical form and rational function of every id
//! it has seen) and borrows the node store; [`super::Arena`] keeps one cache between calls.

mod build;
mod collect;
mod display;
mod expand;
mod factor;
mod order;
mod poly;
pub(crate) mod rules;
mod sqrt;
mod trig;

pub use factor::{Basis, Factored, SumSplit};
pub(crate) use order::cmp as structural_cmp;
use poly::{Mono, Poly};

use super::node::{Id, Node, Rational, rat_as_i64};
use crate::expr::nodes::Nodes;
use num_traits::{One, Signed};
use std::collections::HashMap;
use std::ops::{Deref, DerefMut};

/// What a [`Simplifier`] remembers, keyed by the ids of one node store.
#[derive(Clone, Debug, Default)]
pub(crate) struct SimplifyCache {
    /// Input id → canonical id.
    simp: HashMap<Id, Id>,
    /// Id → its rational-function form.
    rf: HashMap<Id, RatFun>,
}

/// Canonical simplification over a borrowed node store, with its own caches.
/// Dereferences to the store, so the builders (`add`, `mul`, …) are at hand.
pub(crate) struct Simplifier<'a> {
    nodes: &'a mut Nodes,
    cache: SimplifyCache,
}

impl<'a> Simplifier<'a> {
    /// A simplifier over `nodes` that resumes from `cache` (which must come from a
    /// simplifier over the same store: ids are only meaningful there).
    pub fn with_cache(nodes: &'a mut Nodes, cache: SimplifyCache) -> Self {
        Simplifier { nodes, cache }
    }

    /// The caches, to resume later with [`Simplifier::with_cache`].
    pub fn into_cache(self) -> SimplifyCache {
        self.cache
    }
}

impl Deref for Simplifier<'_> {
    type Target = Nodes;
    fn deref(&self) -> &Nodes {
        self.nodes
    }
}

impl DerefMut for Simplifier<'_> {
    fn deref_mut(&mut self) -> &mut Nodes {
        self.nodes
    }
}

/// A rational function: expanded numerator over normalised factors.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct RatFun {
    pub num: Poly,
    pub den: Vec<(Poly, u32)>,
}

impl RatFun {
    pub fn constant(c: Rational) -> Self {
        RatFun {
            num: Poly::constant(c),
            den: Vec::new(),
        }
    }
    pub fn int(v: i64) -> Self {
        Self::constant(Rational::from_integer(v.into()))
    }
    pub fn atom(id: Id) -> Self {
        RatFun {
            num: Poly::monomial(vec![(id, 1)], Rational::one()),
            den: Vec::new(),
        }
    }
    pub fn poly(p: Poly) -> Self {
        RatFun {
            num: p,
            den: Vec::new(),
        }
    }
    pub fn as_constant(&self) -> Option<Rational> {
        if self.den.is_empty() {
            self.num.as_constant()
        } else {
            None
        }
    }
}

/// Integer powers beyond this stay unexpanded atoms.
const MAX_EXPONENT: i64 = 1 << 20;

/// Sums of more terms than this are not raised to integer powers above 16.
const MAX_EXPAND_POW: i64 = 16;

impl Simplifier<'_> {
    /// Canonical form of `e`: idempotent, and equal (same [`Id`]) for
    /// expressions that are equal as rational functions of their atoms
    /// after the reduction rules. Results are memoised in the cache.
    pub fn simplify(&mut self, e: Id) -> Id {
        if let Some(&c) = self.cache.simp.get(&e) {
            return c;
        }
        let rf = self.rf(e);
        let rf = self.contract_trig(rf);
        let id = self.build(&rf);
        self.cache.simp.insert(e, id);
        self.cache.simp.insert(id, id);
        id
    }

    /// `num / den` simplified; polynomial factors of `den` that divide
    /// `num` exactly cancel (same as `simplify(div(num, den))`).
    pub fn cancel(&mut self, num: Id, den: Id) -> Id {
        let q = self.div(num, den);
        self.simplify(q)
    }

    /// The rational function of `e` (memoised).
    pub(crate) fn rf(&mut self, e: Id) -> RatFun {
        if let Some(r) = self.cache.rf.get(&e) {
            return r.clone();
        }
        let r = match self.node(e).clone() {
            Node::Num(r) => RatFun::constant(r),
            Node::Float(_) | Node::Sym(_) => RatFun::atom(e),
            Node::Add(v) => {
                let mut acc = RatFun::int(0);
                for c in v {
                    let x = self.rf(c);
                    acc = self.rf_add(&acc, &x);
                }
                acc
            }
            Node::Mul(v) => {
                let mut acc = RatFun::int(1);
                for c in v {
                    let x = self.rf(c);
                    acc = self.rf_mul(&acc, &x);
                }
                acc
            }
            Node::Pow(b, k) => self.rf_pow(b, k),
            Node::Func(f, x) => {
                let cx = self.simplify(x);
                if self.is_nan(cx) {
                    self.rf_nan()
                } else {
                    rules::apply(self, f, cx)
                }
            }
        };
        self.cache.rf.insert(e, r.clone());
        r
    }

    fn rf_pow(&mut self, b: Id, k: Id) -> RatFun {
        let ck = self.simplify(k);
        let rb = self.rf(b);
        if self.is_nan(ck) || self.rf_is_nan(&rb) {
            return self.rf_nan();
        }
        if let Some(r) = self.as_rational(ck).cloned() {
            // (x^m)^n = x^(m*n) for integers: keeps `1/(a + b)^2` factored
            if let Some(n) = rat_as_i64(&r)
                && n < 0
                && let Node::Pow(inner, m) = self.node(b).clone()
                && let Some(m) = self.as_rational(m).and_then(rat_as_i64)
                && let Some(mn) = m.checked_mul(n)
                && mn.abs() <= MAX_EXPONENT
            {
                let e = self.int(mn);
                let p = self.insert(Node::Pow(inner, e));
                return self.rf(p);
            }
            if let Some(n) = rat_as_i64(&r)
                && n < 0
                && let Node::Mul(v) = self.node(b).clone()
            {
                // keep a product's factors apart in a denominator
                let mut acc = RatFun::int(1);
                for f in v {
                    let p = self.insert(Node::Pow(f, ck));
                    let x = self.rf(p);
                    acc = self.rf_mul(&acc, &x);
                }
                return acc;
            }
            if let Some(n) = rat_as_i64(&r) {
                let big = (rb.num.len() > 1 && n.abs() > MAX_EXPAND_POW)
                    || (rb.as_constant().is_some() && n.abs() > 1024)
                    || ((!rb.den.is_empty() || n < 0) && rb.num.len() > 1 && n.abs() > 64)
                    || (!rb.den.is_empty() && n.abs() > 64)
                    || (n.abs() > 64 && self.has_reducible_atom(&rb))
                    || n.abs() > MAX_EXPONENT
                    || expansion_size(rb.num.len(), n.unsigned_abs()) > MAX_TERMS;
                if !big {
                    return self.rf_powi(&rb, n as i32);
                }
            } else if let (Some(n), Some(q)) = (
                rat_as_i64(&Rational::from_integer(r.numer().clone())),
                rat_as_i64(&Rational::from_integer(r.denom().clone())),
            ) && n.abs() <= 64
                && q <= 64
            {
                // b^(n/q) = (b^(1/q))^n, with b^(1/2) = sqrt(b)
                let cb = self.build(&rb);
                let root = if q == 2 {
                    rules::apply(self, super::node::Func::Sqrt, cb)
                } else {
                    let e = self.rational(1, q);
                    RatFun::atom(self.insert(Node::Pow(cb, e)))
                };
                return self.rf_powi(&root, n as i32);
            }
        }
        if let Some(c) = rb.as_constant()
            && c.is_one()
        {
            return RatFun::int(1);
        }
        let cb = self.build(&rb);
        let id = self.insert(Node::Pow(cb, ck));
        RatFun::atom(id)
    }

    fn rf_nan(&mut self) -> RatFun {
        RatFun::atom(self.nan())
    }

    fn rf_is_nan(&self, a: &RatFun) -> bool {
        a.den.is_empty()
            && a.num.len() == 1
            && a.num
                .terms
                .keys()
                .all(|m| m.len() == 1 && self.is_nan(m[0].0))
    }

    /// Whether some atom of `r` is one that the power rules rewrite.
    fn has_reducible_atom(&self, r: &RatFun) -> bool {
        r.num.terms.keys().any(|m| {
            m.iter().any(|&(x, _)| match self.node(x) {
                Node::Func(super::node::Func::Sin | super::node::Func::Sqrt, _) => true,
                Node::Pow(_, e) => self.as_rational(*e).is_some_and(|e| !e.is_integer()),
                _ => false,
            })
        })
    }

    pub(crate) fn rf_add(&mut self, a: &RatFun, b: &RatFun) -> RatFun {
        if self.rf_is_nan(a) || self.rf_is_nan(b) {
            return self.rf_nan();
        }
        if a.num.is_zero() {
            return b.clone();
        }
        if b.num.is_zero() {
            return a.clone();
        }
        if a.den == b.den {
            let r = RatFun {
                num: a.num.add(&b.num),
                den: a.den.clone(),
            };
            return self.rf_cancel(r);
        }
        // Common denominator: the union of factors at their larger multiplicity.
        let mut l = a.den.clone();
        for (f, k) in &b.den {
            match l.iter_mut().find(|(g, _)| g == f) {
                Some((_, j)) => *j = (*j).max(*k),
                None => l.push((f.clone(), *k)),
            }
        }
        let lift = |s: &mut Simplifier<'_>, x: &RatFun| {
            let mut acc = RatFun::poly(x.num.clone());
            for (f, k) in &l {
                let have = x.den.iter().find(|(g, _)| g == f).map_or(0, |p| p.1);
                if k > &have {
                    let fk = RatFun::poly(f.pow(k - have));
                    acc = s.rf_mul(&acc, &fk);
                }
            }
            acc
        };
        let na = lift(self, a);
        let nb = lift(self, b);
        let sum = if na.den.is_empty() && nb.den.is_empty() {
            RatFun::poly(na.num.add(&nb.num))
        } else {
            self.rf_add(&na, &nb)
        };
        let inv = RatFun {
            num: Poly::constant(Rational::one()),
            den: l,
        };
        self.rf_mul(&sum, &inv)
    }

    pub(crate) fn rf_mul(&mut self, a: &RatFun, b: &RatFun) -> RatFun {
        if self.rf_is_nan(a) || self.rf_is_nan(b) {
            return self.rf_nan();
        }
        if a.num.is_zero() || b.num.is_zero() {
            return RatFun::int(0);
        }
        if a.num.len().saturating_mul(b.num.len()) > MAX_TERMS {
            // too large to expand: keep the product as an opaque atom
            let (x, y) = (self.build(a), self.build(b));
            let id = self.insert(Node::Mul(vec![x, y]));
            return RatFun::atom(id);
        }
        let mut den = a.den.clone();
        merge(&mut den, &b.den);
        let r = self.reduce(a.num.mul(&b.num));
        merge(&mut den, &r.den);
        self.rf_cancel(RatFun { num: r.num, den })
    }

    pub(crate) fn rf_recip(&mut self, a: &RatFun) -> RatFun {
        if a.num.is_zero() || self.rf_is_nan(a) {
            return self.rf_nan();
        }
        let (c, m, g) = self.normalize_factor(&a.num);
        let inv_m: Mono = m.iter().map(|&(x, e)| (x, -e)).collect();
        let mut r = RatFun {
            num: Poly::monomial(inv_m, c.recip()),
            den: Vec::new(),
        };
        if g.as_constant().is_none() {
            r.den.push((g, 1));
        }
        for (f, k) in &a.den {
            let fk = RatFun::poly(f.pow(*k));
            r = self.rf_mul(&r, &fk);
        }
        self.rf_cancel(r)
    }

    pub(crate) fn rf_powi(&mut self, a: &RatFun, n: i32) -> RatFun {
        if n < 0 {
            let r = self.rf_recip(a);
            return self.rf_powi(&r, -n);
        }
        let mut acc = RatFun::int(1);
        let mut base = a.clone();
        let mut n = n as u32;
        while n > 0 {
            if n & 1 == 1 {
                acc = self.rf_mul(&acc, &base);
            }
            n >>= 1;
            if n > 0 {
                base = self.rf_mul(&base, &base);
            }
        }
        acc
    }

    /// Cancel denominator factors that divide the numerator exactly.
    fn rf_cancel(&mut self, mut r: RatFun) -> RatFun {
        if r.num.is_zero() {
            return RatFun::int(0);
        }
        r.num = self.absorb_sqrt(r.num);
        for (f, k) in r.den.iter_mut() {
            while *k > 0 {
                match r.num.div_exact(f) {
                    Some(q) => {
                        r.num = q;
                        *k -= 1;
                    }
                    None => break,
                }
            }
        }
        r.den.retain(|(_, k)| *k > 0);
        r
    }

    /// `p = c * m * g` with `g` primitive, first term positive, proper.
    pub(crate) fn normalize_factor(&mut self, p: &Poly) -> (Rational, Mono, Poly) {
        let m = p.mono_content();
        let inv: Mono = m.iter().map(|&(x, e)| (x, -e)).collect();
        let g1 = p.mul_mono(&inv, &Rational::one());
        let mut c = g1.content();
        let mut g = g1.scale(&c.recip());
        let first = self.first_mono(&g);
        if g.first_is_negative(&first) {
            c = -c;
            g = g.neg();
        }
        (c, m, g)
    }

    /// Whether the canonical `e` reads as negative (its first term has a
    /// negative coefficient).
    pub(crate) fn reads_negative(&mut self, e: Id) -> bool {
        let r = self.rf(e);
        let first = self.first_mono(&r.num);
        r.num.coeff_of(&first).is_some_and(|c| c.is_negative())
    }
}

/// Expansions beyond this many terms are not carried out.
const MAX_TERMS: usize = 20_000;

/// Number of terms of a `t`-term sum raised to the `n`-th power (at most):
/// `C(n + t - 1, t - 1)`, saturating.
fn expansion_size(t: usize, n: u64) -> usize {
    if t <= 1 {
        return 1;
    }
    let (mut r, k) = (1u128, (t - 1) as u128);
    for i in 1..=k {
        r = r.saturating_mul(n as u128 + i) / i;
        if r > MAX_TERMS as u128 {
            return usize::MAX;
        }
    }
    r as usize
}

fn merge(den: &mut Vec<(Poly, u32)>, other: &[(Poly, u32)]) {
    for (f, k) in other {
        match den.iter_mut().find(|(g, _)| g == f) {
            Some((_, j)) => *j += k,
            None => den.push((f.clone(), *k)),
        }
    }
}

#[cfg(test)]
mod tests;
