//! The grouped form behind the compact printer: a canonical expression rewritten as a sum
//! over its state monomials (products of atoms that are not constants), each with one
//! constant coefficient, over state denominators normalised to a leading constant 1:
//! `K1*y2 - K2*y4/sqrt(1 - K3*y2^2)`. Every `Ki` is a canonical expression in the
//! parameters only (the printer names or factors it); function arguments are grouped
//! the same way. Not canonical, but it simplifies back to the input.

use super::Simplifier;
use super::collect::Part;
use super::poly::{Mono, Poly};
use crate::expr::node::{Id, Node};
use std::collections::{BTreeMap, HashMap};

impl Simplifier<'_> {
    /// The grouped form of `e`; `params` are the constant symbols. Memoised in `memo`
    /// (canonical id → grouped id), which the caller keeps across the roots of one report.
    pub(crate) fn grouped_form(
        &mut self,
        e: Id,
        params: &[&str],
        memo: &mut HashMap<Id, Id>,
    ) -> Id {
        let e = self.simplify(e);
        if let Some(&g) = memo.get(&e) {
            return g;
        }
        let g = if self.atom_is_param(e, params) {
            e
        } else {
            match self.node(e).clone() {
                Node::Sym(_) | Node::Float(_) | Node::Num(_) => e,
                Node::Func(f, x) => {
                    let gx = self.grouped_form(x, params, memo);
                    self.insert(Node::Func(f, gx))
                }
                _ => {
                    let r = self.rf(e);
                    let parts: Vec<Part> = self
                        .split_sqrt((r.num, r.den))
                        .into_iter()
                        .flat_map(|p| self.split_state_den(p, params))
                        .collect();
                    let terms: Vec<Id> = parts
                        .into_iter()
                        .map(|p| self.grouped_part(p, params, memo))
                        .collect();
                    sum(self, terms)
                }
            }
        };
        memo.insert(e, g);
        g
    }

    /// An atom of a state monomial, grouped inside.
    fn grouped_atom(&mut self, x: Id, params: &[&str], memo: &mut HashMap<Id, Id>) -> Id {
        match self.node(x).clone() {
            Node::Func(..) => self.grouped_form(x, params, memo),
            Node::Pow(b, k) => {
                let gb = self.grouped_form(b, params, memo);
                let gk = self.grouped_form(k, params, memo);
                self.insert(Node::Pow(gb, gk))
            }
            _ => x,
        }
    }

    /// Terms of `p` grouped by their state monomial: (state monomial, parameter
    /// coefficient), in reading order.
    fn state_groups(&mut self, p: &Poly, params: &[&str]) -> Vec<(Mono, Poly)> {
        let mut groups: BTreeMap<Mono, Poly> = BTreeMap::new();
        for (m, c) in &p.terms {
            let (pm, sm): (Mono, Mono) =
                m.iter().partition(|&&(x, _)| self.atom_is_param(x, params));
            groups.entry(sm).or_default().add_term(pm, c.clone());
        }
        let mut v: Vec<(Mono, Poly)> = groups.into_iter().collect();
        v.sort_by(|x, y| self.mono_cmp(&x.0, &y.0));
        v
    }

    /// `Σ Kᵢ·mᵢ` for state groups, each coefficient times `scale` (a product of
    /// canonical constants), simplified to one canonical constant.
    fn group_sum(
        &mut self,
        groups: &[(Mono, Poly)],
        scale: &[Id],
        params: &[&str],
        memo: &mut HashMap<Id, Id>,
    ) -> Id {
        let mut terms = Vec::with_capacity(groups.len());
        for (sm, coeff) in groups {
            let c = self.build_poly(coeff);
            let mut fs = vec![c];
            fs.extend_from_slice(scale);
            let k = self.mul_all(&fs);
            let k = self.simplify(k);
            let mut num = Vec::new();
            let mut den = Vec::new();
            for &(x, e) in &self.sorted_atoms(sm) {
                let gx = self.grouped_atom(x, params, memo);
                let f = if e.abs() == 1 {
                    gx
                } else {
                    let ke = self.int(e.abs() as i64);
                    self.insert(Node::Pow(gx, ke))
                };
                if e > 0 { num.push(f) } else { den.push(f) }
            }
            let mut fs = Vec::new();
            if !self.is_one(k) || (num.is_empty() && den.is_empty()) {
                fs.push(k);
            }
            fs.extend(num);
            for d in den {
                let m1 = self.int(-1);
                fs.push(self.insert(Node::Pow(d, m1)));
            }
            terms.push(product(self, fs));
        }
        // `q1 + q2 - pi`, not `-pi + q1 + q2`: a negative constant term goes last.
        if terms.len() > 1 && groups[0].0.is_empty() {
            let k = self.build_poly(&groups[0].1);
            let k = self.mul_all(&[k]);
            let scaled = {
                let mut fs = vec![k];
                fs.extend_from_slice(scale);
                let p = self.mul_all(&fs);
                self.simplify(p)
            };
            if self.reads_negative(scaled) {
                terms.rotate_left(1);
            }
        }
        sum(self, terms)
    }

    /// One part `num / Π den` of a grouped sum.
    fn grouped_part(&mut self, part: Part, params: &[&str], memo: &mut HashMap<Id, Id>) -> Id {
        let (num, den) = part;
        let mut scale = Vec::new();
        let mut state_den = Vec::new();
        for (f, k) in &den {
            if self.poly_is_param(f, params) {
                let b = self.build_poly(f);
                let e = self.int(-(*k as i64));
                scale.push(self.pow(b, e));
            } else {
                // f = K0 * (1 + …): K0 goes to the coefficients, the factor reads `1 + …`.
                let groups = self.state_groups(f, params);
                let k0 = self.build_poly(&groups[0].1);
                let k0 = self.simplify(k0);
                let m1 = self.int(-1);
                let inv = self.pow(k0, m1);
                let g = self.group_sum(&groups, &[inv], params, memo);
                let e = self.int(-(*k as i64));
                scale.push(self.pow(k0, e));
                state_den.push((g, *k));
            }
        }
        let groups = self.state_groups(&num, params);
        let n = self.group_sum(&groups, &scale, params, memo);
        if state_den.is_empty() {
            return n;
        }
        let mut fs = match self.node(n).clone() {
            Node::Mul(v) => v,
            _ => vec![n],
        };
        for (g, k) in state_den {
            let e = self.int(-(k as i64));
            fs.push(self.insert(Node::Pow(g, e)));
        }
        product(self, fs)
    }
}

fn sum(s: &mut Simplifier<'_>, terms: Vec<Id>) -> Id {
    match terms.len() {
        0 => s.int(0),
        1 => terms[0],
        _ => s.insert(Node::Add(terms)),
    }
}

fn product(s: &mut Simplifier<'_>, fs: Vec<Id>) -> Id {
    match fs.len() {
        0 => s.int(1),
        1 => fs[0],
        _ => s.insert(Node::Mul(fs)),
    }
}
