//! A display form that groups a canonical expression the way a person
//! writes it: terms collected by their state monomial with factored
//! parameter coefficients, `(eps - (1 - 2*eps)*cos(q2))/(1 - eps)`, and a
//! polynomial part split off state-dependent denominators,
//! `y4/sqrt(1 - y2^2) + y2*y3^2/(sqrt(1 - y2^2)*(1 - y2^2))`.

use super::Simplifier;
use super::poly::{Mono, Poly};
use crate::expr::node::{Id, Node, Rational};
use num_traits::One;
use std::collections::BTreeMap;

/// A numerator over denominator factors.
pub(super) type Part = (Poly, Vec<(Poly, u32)>);

impl Simplifier<'_> {
    /// `V*sqrt(A)/A` written `V/sqrt(A)`: terms with `sqrt(a)` over a
    /// denominator factor equal to `a` (up to a constant) move to a part with
    /// `1/sqrt(a)` and that factor's multiplicity lowered.
    pub(super) fn split_sqrt(&mut self, part: Part) -> Vec<Part> {
        let (num, den) = part;
        for (i, (f, k)) in den.iter().enumerate() {
            let sqrt_atoms: Vec<Id> = num
                .terms
                .keys()
                .flat_map(|m| m.iter().filter(|&&(_, e)| e == 1).map(|&(x, _)| x))
                .filter(|&x| matches!(self.node(x), Node::Func(crate::expr::Func::Sqrt, _)))
                .collect();
            for s in sqrt_atoms {
                let Node::Func(_, arg) = *self.node(s) else {
                    continue;
                };
                let ra = self.rf(arg);
                if !ra.den.is_empty() {
                    continue;
                }
                let (c, m, g) = self.normalize_factor(&ra.num);
                if !m.is_empty() || g != *f {
                    continue;
                }
                let (mut with, mut rest) = (Poly::zero(), Poly::zero());
                for (mo, co) in &num.terms {
                    if mo.contains(&(s, 1)) {
                        let mo2: Mono = mo
                            .iter()
                            .map(|&(x, e)| if x == s { (x, -1) } else { (x, e) })
                            .collect();
                        with.add_term(mo2, co * &c);
                    } else {
                        rest.add_term(mo.clone(), co.clone());
                    }
                }
                let mut den2 = den.clone();
                if *k == 1 {
                    den2.remove(i);
                } else {
                    den2[i].1 -= 1;
                }
                let mut out = self.split_sqrt((with, den2));
                if !rest.is_zero() {
                    out.extend(self.split_sqrt((rest, den.clone())));
                }
                return out;
            }
        }
        vec![(num, den)]
    }

    /// Split off the polynomial part of a numerator over each simple
    /// denominator factor that depends on non-parameters.
    pub(super) fn split_state_den(&mut self, part: Part, params: &[&str]) -> Vec<Part> {
        let (num, den) = part;
        for (f, k) in &den {
            if *k != 1 || self.poly_is_param(f, params) {
                continue;
            }
            if let Some((q, rem)) = num.div_rem(f)
                && !q.is_zero()
                && q.len() + rem.len() <= num.len()
            {
                let rest: Vec<(Poly, u32)> = den.iter().filter(|(g, _)| g != f).cloned().collect();
                let mut out = self.split_state_den((q, rest), params);
                if !rem.is_zero() {
                    out.push((rem, den.clone()));
                }
                return out;
            }
        }
        vec![(num, den)]
    }

    /// A display form of `e` (not canonical, but `simplify(collect(e)) ==
    /// simplify(e)`): terms grouped by the monomial in non-parameter atoms,
    /// each with its coefficient polynomial in the `params` factored
    /// (`(1 - 2*eps)*cos(q1)`), and the quotient by each denominator factor
    /// that depends on non-parameters split off when that shortens the
    /// numerator. Atoms whose symbols are all in `params` count as parameters.
    pub fn collect(&mut self, e: Id, params: &[&str]) -> Id {
        let c = self.simplify(e);
        let r = self.rf(c);
        let mut parts: Vec<Part> = vec![(r.num.clone(), r.den.clone())];
        parts = parts.into_iter().flat_map(|p| self.split_sqrt(p)).collect();
        parts = parts
            .into_iter()
            .flat_map(|p| self.split_state_den(p, params))
            .collect();
        let mut terms = Vec::new();
        for (num, den) in parts {
            let n = self.grouped(&num, params);
            let mut fs = match self.node(n).clone() {
                Node::Mul(v) => v,
                Node::Num(c) if c.is_one() && !den.is_empty() => vec![],
                _ => vec![n],
            };
            for (f, k) in &den {
                let b = self.build_poly(f);
                let e = self.int(-(*k as i64));
                fs.push(self.insert(Node::Pow(b, e)));
            }
            terms.push(if fs.len() == 1 {
                fs[0]
            } else {
                self.insert(Node::Mul(fs))
            });
        }
        if terms.len() == 1 {
            terms[0]
        } else {
            self.insert(Node::Add(terms))
        }
    }

    pub(super) fn atom_is_param(&self, x: Id, params: &[&str]) -> bool {
        self.free_symbols(x)
            .iter()
            .all(|s| params.contains(&s.as_str()))
    }

    pub(super) fn poly_is_param(&self, p: &Poly, params: &[&str]) -> bool {
        p.terms
            .keys()
            .all(|m| m.iter().all(|&(x, _)| self.atom_is_param(x, params)))
    }

    fn grouped(&mut self, p: &Poly, params: &[&str]) -> Id {
        let mut groups: BTreeMap<Mono, Poly> = BTreeMap::new();
        for (m, c) in &p.terms {
            let (pm, sm): (Mono, Mono) =
                m.iter().partition(|&&(x, _)| self.atom_is_param(x, params));
            groups.entry(sm).or_default().add_term(pm, c.clone());
        }
        if groups.len() >= 2 {
            // a parameter factor common to every group: (1 - 2*eps)*(1 + cos(q2))
            let gs: Vec<Poly> = groups
                .values()
                .map(|c| self.normalize_factor(c).2)
                .collect();
            if gs[0].as_constant().is_none()
                && gs.iter().all(|g| *g == gs[0])
                && let Some(q) = p.div_exact(&gs[0])
            {
                let inner = self.grouped(&q, params);
                let g = self.build_poly(&gs[0]);
                let mut fs = vec![g];
                match self.node(inner).clone() {
                    Node::Mul(v) => fs.extend(v),
                    _ => fs.push(inner),
                }
                return self.insert(Node::Mul(fs));
            }
        }
        let mut keys: Vec<Mono> = groups.keys().cloned().collect();
        keys.sort_by(|x, y| self.mono_cmp(x, y));
        let mut terms = Vec::new();
        for sm in keys {
            let coeff = &groups[&sm];
            if coeff.len() == 1 {
                let (pm, c) = coeff
                    .terms
                    .iter()
                    .next()
                    .map(|(m, c)| (m.clone(), c.clone()))
                    .unwrap_or_default();
                let all = super::poly::mono_mul(&pm, &sm);
                terms.push(self.build_term(&all, &c));
                continue;
            }
            let (k, mm, g) = self.normalize_factor(coeff);
            let mut fs = Vec::new();
            if k != Rational::one() {
                fs.push(self.rat(k));
            }
            let head = self.build_term(&mm, &Rational::one());
            if !self.is_one(head) {
                fs.push(head);
            }
            fs.push(self.build_poly(&g));
            let tail = self.build_term(&sm, &Rational::one());
            if !self.is_one(tail) {
                fs.push(tail);
            }
            terms.push(if fs.len() == 1 {
                fs[0]
            } else {
                self.mul_all(&fs)
            });
        }
        match terms.len() {
            0 => self.int(0),
            1 => terms[0],
            _ => self.insert(Node::Add(terms)),
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::expr::{Arena, parse_expr};

    fn c(src: &str, params: &[&str]) -> String {
        let mut a = Arena::new();
        let e = parse_expr(src, &mut a).unwrap();
        let g = a.collect(e, params);
        let s = a.simplify(e);
        assert_eq!(a.simplify(g), s, "collect changed the value of {src}");
        a.to_text(g)
    }

    #[test]
    fn collect_factors_parameter_coefficients() {
        assert_eq!(
            c("(eps - cos(q2) + 2*eps*cos(q2))/(1 - eps)", &["eps"]),
            "(eps - (1 - 2*eps)*cos(q2))/(1 - eps)"
        );
        assert_eq!(
            c("ddq1*cos(q1) - 2*ddq1*eps*cos(q1)", &["eps"]),
            "(1 - 2*eps)*ddq1*cos(q1)"
        );
    }

    #[test]
    fn collect_splits_state_denominators() {
        let src =
            "(y4/sqrt(1 - y2^2) - y2^2*y4/sqrt(1 - y2^2) + y2*y3^2/sqrt(1 - y2^2))/(1 - y2^2)";
        assert_eq!(
            c(src, &["eps"]),
            "y4/sqrt(1 - y2^2) + y2*y3^2/(sqrt(1 - y2^2)*(1 - y2^2))"
        );
    }
}
