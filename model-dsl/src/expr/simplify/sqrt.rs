//! Normal form of square roots in a numerator (rule `sqrt-absorb`): with
//! `s = sqrt(a)` and `A` the polynomial of `a`, the coefficient `Q` of
//! `1/s` is reduced modulo `A` (`Q = q*A + r`), and `q*A/s` becomes `q*s`.
//! So `x/sqrt(x) = sqrt(x)` and `(1 - y^2)/sqrt(1 - y^2) = sqrt(1 - y^2)`,
//! while `y3/sqrt(1 - y2^2)` keeps its shape.

use super::Simplifier;
use super::poly::{Mono, Poly};
use crate::expr::node::{Func, Id, Node};
use std::collections::BTreeSet;

impl Simplifier<'_> {
    /// Apply `sqrt-absorb` to every `sqrt` atom that has exponent `-1`.
    pub(crate) fn absorb_sqrt(&mut self, mut num: Poly) -> Poly {
        let atoms: BTreeSet<Id> = num
            .terms
            .keys()
            .flat_map(|m| m.iter().filter(|&&(_, e)| e == -1).map(|&(x, _)| x))
            .filter(|&x| matches!(self.node(x), Node::Func(Func::Sqrt, _)))
            .collect();
        for s in atoms {
            let Node::Func(_, arg) = *self.node(s) else {
                continue;
            };
            let ra = self.rf(arg);
            let proper = ra.num.terms.keys().all(|m| m.iter().all(|&(_, e)| e > 0));
            if !ra.den.is_empty() || ra.num.as_constant().is_some() || !proper {
                continue;
            }
            let (mut coeff, mut rest) = (Poly::zero(), Poly::zero());
            for (m, c) in &num.terms {
                match m.iter().position(|&(x, e)| x == s && e == -1) {
                    Some(i) => {
                        let mut m2 = m.clone();
                        m2.remove(i);
                        coeff.add_term(m2, c.clone());
                    }
                    None => rest.add_term(m.clone(), c.clone()),
                }
            }
            let Some((q, r)) = coeff.div_rem(&ra.num) else {
                continue;
            };
            if q.is_zero() {
                continue;
            }
            let up: Mono = vec![(s, 1)];
            let down: Mono = vec![(s, -1)];
            let one = crate::expr::node::rat_int(1);
            num = rest
                .add(&q.mul_mono(&up, &one))
                .add(&r.mul_mono(&down, &one));
        }
        num
    }
}
