//! Constant coefficients of the compact form written through the user's `let`s.
//!
//! Every maximal constant subexpression and every constant `let` value are factored over
//! one basis of atoms and primitive polynomials ([`Arena::common_factors`]). A constant
//! `K = c Π bᵢ^kᵢ` is then written as `c' Π Lⱼ^nⱼ Π bᵢ^rᵢ` for the integer combination
//! `n` of the lets `Lⱼ = cⱼ Π bᵢ^lⱼᵢ` that prints shortest (`rᵢ = kᵢ − Σ nⱼ lⱼᵢ`,
//! `c' = c / Π cⱼ^nⱼ`): an identity of exponent vectors, so exact. Only lets whose value
//! has a polynomial factor are used (a let that is a monomial of parameters, `I = eps`,
//! would only rename a parameter).

use crate::expr::{Arena, Factored, Id, Node, Rational, SumSplit};
use crate::model::Mechanism;
use num_traits::{One, Signed};

/// Exponents tried for each let.
const MAX_LET_POWER: i32 = 4;
/// At most this many lets are combined for one constant.
const MAX_LETS: usize = 4;

/// How a constant prints: a tree (not canonical) and whether it is the negation of the
/// constant (the tree is `-K`, positive reading).
#[derive(Clone, Copy, Debug)]
pub(super) struct ConstForm {
    pub tree: Id,
    pub negated: bool,
    pub len: usize,
}

/// Forms for each of `consts` (canonical, constant, non-zero or not).
pub(super) fn const_forms(arena: &mut Arena, m: &Mechanism, consts: &[Id]) -> Vec<ConstForm> {
    let lets: Vec<(String, Id)> = m
        .lets
        .iter()
        .filter(|l| l.constant)
        .map(|l| (l.name.clone(), l.value))
        .collect();
    let mut all: Vec<Id> = lets.iter().map(|l| l.1).collect();
    all.extend_from_slice(consts);
    let (basis, factored) = arena.common_factors(&all);
    let nb = basis.elems.len();
    let let_f: Vec<Option<Factored>> = factored[..lets.len()]
        .iter()
        .map(|f| {
            f.clone()
                .filter(|f| (0..nb).any(|i| basis.is_poly[i] && f.exp(i) != 0))
        })
        .collect();
    let elem_len: Vec<usize> = basis
        .elems
        .iter()
        .map(|&e| arena.to_text(e).len())
        .collect();
    let mut out = Vec::with_capacity(consts.len());
    for (k, &c) in consts.iter().enumerate() {
        let negative = arena.reads_negative(c);
        let raw = if negative {
            let n = arena.neg(c);
            arena.simplify(n)
        } else {
            c
        };
        let raw_len = arena.to_text(raw).len();
        let mut best = ConstForm {
            tree: raw,
            negated: negative,
            len: raw_len,
        };
        if let Some(f) = &factored[lets.len() + k] {
            // Lets sharing a polynomial factor with K, or with a let already taken.
            let mut support: Vec<bool> =
                (0..nb).map(|i| basis.is_poly[i] && f.exp(i) != 0).collect();
            let mut relevant: Vec<usize> = Vec::new();
            while relevant.len() < MAX_LETS {
                let next = (0..lets.len()).find(|&j| {
                    !relevant.contains(&j)
                        && let_f[j]
                            .as_ref()
                            .is_some_and(|l| (0..nb).any(|i| support[i] && l.exp(i) != 0))
                });
                let Some(j) = next else { break };
                relevant.push(j);
                if let Some(l) = &let_f[j] {
                    for (i, s) in support.iter_mut().enumerate() {
                        *s |= basis.is_poly[i] && l.exp(i) != 0;
                    }
                }
            }
            let span = (2 * MAX_LET_POWER + 1) as usize;
            let combos = span.pow(relevant.len() as u32);
            let mut best_combo: Option<(usize, Vec<i32>)> = None;
            for code in 0..combos {
                let mut n = vec![0i32; relevant.len()];
                let mut x = code;
                for v in n.iter_mut() {
                    *v = (x % span) as i32 - MAX_LET_POWER;
                    x /= span;
                }
                let (coeff, resid) = residual(f, &n, &relevant, &let_f, nb);
                let len = approx_len(
                    &coeff,
                    &resid,
                    &n,
                    &relevant,
                    &lets,
                    &elem_len,
                    &basis.is_poly,
                );
                if best_combo.as_ref().is_none_or(|b| len < b.0) {
                    best_combo = Some((len, n));
                }
            }
            if let Some((_, n)) = best_combo {
                let (coeff, resid) = residual(f, &n, &relevant, &let_f, nb);
                let negated = coeff.is_negative();
                let coeff = coeff.abs();
                let mut fs = factors(arena, &n, &relevant, &lets, &resid, &basis.elems);
                let tree = build(arena, &coeff, &fs);
                let len = arena.to_text(tree).len();
                if len <= best.len {
                    best = ConstForm { tree, negated, len };
                }
                // A polynomial factor that is a sum of lets times monomials: `J + M*l^2`.
                let let_values: Vec<Id> = lets.iter().map(|l| l.1).collect();
                let mut changed = false;
                for (i, &e) in resid.iter().enumerate() {
                    if e == 0 || !basis.is_poly[i] {
                        continue;
                    }
                    let Some(sp) = arena.split_over(basis.elems[i], &let_values) else {
                        continue;
                    };
                    let sum = sum_tree(arena, &sp, &lets);
                    for fx in fs.iter_mut() {
                        if fx.0 == basis.elems[i] {
                            fx.0 = sum;
                        }
                    }
                    for &(x, k) in &sp.content {
                        match fs.iter_mut().find(|fx| fx.0 == x) {
                            Some(fx) => fx.1 += k * e,
                            None => fs.push((x, k * e)),
                        }
                    }
                    fs.retain(|fx| fx.1 != 0);
                    changed = true;
                }
                if changed {
                    let tree = build(arena, &coeff, &fs);
                    let len = arena.to_text(tree).len();
                    if len < best.len {
                        best = ConstForm { tree, negated, len };
                    }
                }
            }
        }
        out.push(best);
    }
    out
}

/// Coefficient and basis exponents left after taking out `Π L_j^n_j`.
fn residual(
    f: &Factored,
    n: &[i32],
    relevant: &[usize],
    let_f: &[Option<Factored>],
    nb: usize,
) -> (Rational, Vec<i32>) {
    let mut coeff = f.coeff.clone();
    let mut r: Vec<i32> = (0..nb).map(|i| f.exp(i)).collect();
    for (&nj, &j) in n.iter().zip(relevant) {
        if nj == 0 {
            continue;
        }
        let Some(l) = &let_f[j] else { continue };
        let p = num_traits::pow(l.coeff.clone(), nj.unsigned_abs() as usize);
        coeff = if nj > 0 { coeff / p } else { coeff * p };
        for (i, ri) in r.iter_mut().enumerate() {
            *ri -= nj * l.exp(i);
        }
    }
    (coeff, r)
}

/// Printed length of a product, roughly (the search only ranks candidates).
#[allow(clippy::too_many_arguments)]
fn approx_len(
    coeff: &Rational,
    resid: &[i32],
    n: &[i32],
    relevant: &[usize],
    lets: &[(String, Id)],
    elem_len: &[usize],
    is_poly: &[bool],
) -> usize {
    let (mut num, mut den) = (Vec::new(), Vec::new());
    let c = coeff.abs();
    if !c.numer().is_one() {
        num.push(c.numer().to_string().len());
    }
    if !c.denom().is_one() {
        den.push(c.denom().to_string().len());
    }
    let mut put = |len: usize, e: i32| {
        let l = len + if e.abs() > 1 { 2 } else { 0 };
        if e > 0 {
            num.push(l);
        } else if e < 0 {
            den.push(l);
        }
    };
    for (i, &e) in resid.iter().enumerate() {
        put(elem_len[i] + if is_poly[i] { 2 } else { 0 }, e);
    }
    for (&nj, &j) in n.iter().zip(relevant) {
        put(lets[j].0.len(), nj);
    }
    let sum = |v: &[usize]| v.iter().sum::<usize>() + v.len().saturating_sub(1);
    let mut len = sum(&num).max(1);
    if !den.is_empty() {
        len += 1 + sum(&den) + if den.len() > 1 { 2 } else { 0 };
    }
    len
}

/// The factors `(expression, exponent)` of `Π L_j^n_j Π b_i^r_i`.
fn factors(
    arena: &mut Arena,
    n: &[i32],
    relevant: &[usize],
    lets: &[(String, Id)],
    resid: &[i32],
    elems: &[Id],
) -> Vec<(Id, i32)> {
    let mut out: Vec<(Id, i32)> = Vec::new();
    for (&nj, &j) in n.iter().zip(relevant) {
        if nj != 0 {
            out.push((arena.sym(&lets[j].0), nj));
        }
    }
    for (i, &e) in resid.iter().enumerate() {
        if e != 0 {
            out.push((elems[i], e));
        }
    }
    out
}

/// `Σ cᵢ Lᵢ μᵢ + rest` of a [`SumSplit`] as a printed tree.
fn sum_tree(arena: &mut Arena, sp: &SumSplit, lets: &[(String, Id)]) -> Id {
    let mut terms = Vec::new();
    for (c, mu, j) in &sp.terms {
        let mut fs = vec![(arena.sym(&lets[*j].0), 1)];
        fs.extend(mu.iter().copied());
        terms.push(build(arena, c, &fs));
    }
    match arena.node(sp.rest) {
        Node::Add(v) => terms.extend(v.clone()),
        _ if arena.is_zero(sp.rest) => {}
        _ => terms.push(sp.rest),
    }
    match terms.len() {
        1 => terms[0],
        _ => arena.insert(Node::Add(terms)),
    }
}

/// `coeff · Π x^e` as a printed tree: the coefficient first, then the factors with
/// positive exponents, then those with negative ones (the denominator).
fn build(arena: &mut Arena, coeff: &Rational, factors: &[(Id, i32)]) -> Id {
    let mut fs = Vec::new();
    if !coeff.is_one() {
        fs.push(arena.rat(coeff.clone()));
    }
    let mut factors = factors.to_vec();
    factors.sort_by_key(|&(_, e)| e < 0);
    for (x, e) in factors {
        fs.push(if e == 1 {
            x
        } else {
            let k = arena.int(e as i64);
            arena.insert(Node::Pow(x, k))
        });
    }
    match fs.len() {
        0 => arena.int(1),
        1 => fs[0],
        _ => arena.insert(Node::Mul(fs)),
    }
}
