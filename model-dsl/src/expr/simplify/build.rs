//! Rebuilding canonical nodes from rational functions, in a reading order
//! that does not depend on insertion history.

use super::Simplifier;
use super::poly::{Mono, Poly};
use super::{RatFun, structural_cmp};
use crate::expr::node::{Id, Node, Rational};
use num_traits::One;
use std::cmp::Ordering;

impl Simplifier<'_> {
    /// The first monomial of `p` in reading order.
    pub(crate) fn first_mono(&self, p: &Poly) -> Mono {
        p.terms
            .keys()
            .min_by(|x, y| self.mono_cmp(x, y))
            .cloned()
            .unwrap_or_default()
    }

    /// Reading order of monomials: total degree, then atoms structurally
    /// (higher power of the same atom first).
    pub(crate) fn mono_cmp(&self, x: &Mono, y: &Mono) -> Ordering {
        let deg = |m: &Mono| m.iter().map(|&(_, e)| e as i64).sum::<i64>();
        deg(x).cmp(&deg(y)).then_with(|| {
            let sx = self.sorted_atoms(x);
            let sy = self.sorted_atoms(y);
            for (a, b) in sx.iter().zip(&sy) {
                let o = structural_cmp(self, a.0, b.0).then(b.1.cmp(&a.1));
                if o != Ordering::Equal {
                    return o;
                }
            }
            sx.len().cmp(&sy.len())
        })
    }

    pub(crate) fn sorted_atoms(&self, m: &Mono) -> Mono {
        let mut v = m.clone();
        v.sort_by(|a, b| structural_cmp(self, a.0, b.0));
        v
    }

    /// Canonical nodes of a rational function.
    pub(crate) fn build(&mut self, r: &RatFun) -> Id {
        let num = self.build_poly(&r.num);
        if r.den.is_empty() {
            return num;
        }
        let mut factors = match self.node(num).clone() {
            Node::Mul(v) => v,
            Node::Num(c) if c.is_one() => vec![],
            _ => vec![num],
        };
        let mut dens = Vec::new();
        for (f, k) in &r.den {
            let b = self.build_poly(f);
            let e = self.int(-(*k as i64));
            dens.push(self.insert(Node::Pow(b, e)));
        }
        dens.sort_by(|a, b| structural_cmp(self, *a, *b));
        factors.extend(dens);
        if factors.len() == 1 {
            return factors[0];
        }
        self.insert(Node::Mul(factors))
    }

    pub(crate) fn build_poly(&mut self, p: &Poly) -> Id {
        let mut monos: Vec<&Mono> = p.terms.keys().collect();
        monos.sort_by(|x, y| self.mono_cmp(x, y));
        let monos: Vec<Mono> = monos.into_iter().cloned().collect();
        let mut terms = Vec::with_capacity(monos.len());
        for m in monos {
            let c = p.terms[&m].clone();
            terms.push(self.build_term(&m, &c));
        }
        match terms.len() {
            0 => self.int(0),
            1 => terms[0],
            _ => self.insert(Node::Add(terms)),
        }
    }

    pub(crate) fn build_term(&mut self, m: &Mono, c: &Rational) -> Id {
        let mut fs = Vec::with_capacity(m.len() + 1);
        let atoms = self.sorted_atoms(m);
        // positive powers first, then the denominator
        let (pos, neg): (Vec<_>, Vec<_>) = atoms.into_iter().partition(|&(_, e)| e > 0);
        for (x, e) in pos.into_iter().chain(neg) {
            if e == 1 {
                fs.push(x);
            } else {
                let k = self.int(e as i64);
                fs.push(self.insert(Node::Pow(x, k)));
            }
        }
        if fs.is_empty() {
            return self.rat(c.clone());
        }
        if !c.is_one() {
            let n = self.rat(c.clone());
            fs.insert(0, n);
        }
        if fs.len() == 1 {
            fs[0]
        } else {
            self.insert(Node::Mul(fs))
        }
    }
}
