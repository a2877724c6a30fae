//! Trigonometric contraction (rule `angle-sum`): pairs of terms
//! `c·sin a·sin b·M ± c·cos a·cos b·M` become `c·cos(a ∓ b)·M`, and
//! `c·sin a·cos b·M ± c·cos a·sin b·M` become `c·sin(a ± b)·M`, as long as
//! that shortens the sum. Run to a fixpoint at the end of `simplify`, so
//! `sin(q1)*sin(q1 + q2) + cos(q1)*cos(q1 + q2)` is `cos(q2)`.

use super::RatFun;
use super::Simplifier;
use super::poly::{Mono, Poly, mono_div, mono_mul};
use super::rules;
use crate::expr::node::{Func, Id, Node, Rational};
use crate::expr::nodes::Nodes;

/// One contraction candidate: drop the two monomials, add `coeff·M·f(arg)`.
struct Pair {
    drop: [Mono; 2],
    rest: Mono,
    coeff: Rational,
    func: Func,
    a: Id,
    b: Id,
    minus: bool,
}

fn trig_atoms(a: &Nodes, m: &Mono, f: Func) -> Vec<(Id, Id, i32)> {
    m.iter()
        .filter_map(|&(x, e)| match a.node(x) {
            Node::Func(g, arg) if *g == f => Some((x, *arg, e)),
            _ => None,
        })
        .collect()
}

fn candidates(a: &mut Simplifier<'_>, p: &Poly) -> Vec<Pair> {
    let mut out = Vec::new();
    for (m, c) in &p.terms {
        let sins = trig_atoms(a, m, Func::Sin);
        let coss = trig_atoms(a, m, Func::Cos);
        // sin a · sin b  with partner cos a · cos b
        for (i, &(sa, xa, _)) in sins.iter().enumerate() {
            for &(sb, xb, _) in &sins[i + 1..] {
                let rest = mono_div(m, &vec_sorted(&[(sa, 1), (sb, 1)]));
                let (ca, cb) = (cos_atom(a, xa), cos_atom(a, xb));
                let partner = mono_mul(&rest, &vec_sorted(&[(ca, 1), (cb, 1)]));
                out.extend(pair_with(p, m, c, partner, rest, Func::Cos, (xa, xb)));
            }
        }
        // sin a · cos b  with partner cos a · sin b
        for &(sa, xa, _) in &sins {
            for &(cb, xb, _) in &coss {
                if xa == xb || sins.iter().any(|s| s.1 == xb) {
                    continue;
                }
                let rest = mono_div(m, &vec_sorted(&[(sa, 1), (cb, 1)]));
                let ca = cos_atom(a, xa);
                let sb = sin_atom(a, xb);
                let partner = mono_mul(&rest, &vec_sorted(&[(ca, 1), (sb, 1)]));
                out.extend(pair_with(p, m, c, partner, rest, Func::Sin, (xa, xb)));
            }
        }
    }
    out
}

/// The pair contracting the term `c·m` with `partner` into `func` of `a ± b`,
/// if `p` holds `partner` with coefficient `c` or `-c`.
fn pair_with(
    p: &Poly,
    m: &Mono,
    c: &Rational,
    partner: Mono,
    rest: Mono,
    func: Func,
    (a, b): (Id, Id),
) -> Option<Pair> {
    let d = p.terms.get(&partner)?;
    let same = if d == c {
        true
    } else if *d == -c.clone() {
        false
    } else {
        return None;
    };
    // sin a·sin b ± cos a·cos b = ±cos(a ∓ b);  sin a·cos b ± cos a·sin b = sin(a ± b).
    let (coeff, minus) = match func {
        Func::Cos if same => (c.clone(), true),
        Func::Cos => (-c.clone(), false),
        _ => (c.clone(), !same),
    };
    Some(Pair {
        drop: [m.clone(), partner],
        rest,
        coeff,
        func,
        a,
        b,
        minus,
    })
}

fn vec_sorted(v: &[(Id, i32)]) -> Mono {
    let mut v = v.to_vec();
    v.sort();
    v
}

fn cos_atom(a: &mut Simplifier<'_>, x: Id) -> Id {
    a.insert(Node::Func(Func::Cos, x))
}

fn sin_atom(a: &mut Simplifier<'_>, x: Id) -> Id {
    a.insert(Node::Func(Func::Sin, x))
}

impl Simplifier<'_> {
    /// Contract angle sums in the numerator while that shortens it.
    pub(crate) fn contract_trig(&mut self, mut r: RatFun) -> RatFun {
        for _ in 0..64 {
            let mut improved = false;
            for pair in candidates(self, &r.num) {
                let mut rest = r.num.clone();
                for m in &pair.drop {
                    rest.terms.remove(m);
                }
                let arg = if pair.minus {
                    self.sub(pair.a, pair.b)
                } else {
                    self.add(pair.a, pair.b)
                };
                let arg = self.simplify(arg);
                let f = rules::apply(self, pair.func, arg);
                let t = RatFun::poly(Poly::monomial(pair.rest.clone(), pair.coeff.clone()));
                let t = self.rf_mul(&t, &f);
                let new = self.rf_add(&RatFun::poly(rest), &t);
                if new.den.is_empty() && new.num.len() < r.num.len() {
                    r.num = new.num;
                    improved = true;
                    break;
                }
            }
            if !improved {
                break;
            }
        }
        r
    }
}
