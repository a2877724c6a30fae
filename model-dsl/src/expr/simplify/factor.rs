//! Factoring expressions over a common multiplicative basis: each expression becomes
//! `c · Π bᵢ^eᵢ` with a rational `c`, integer exponents and basis elements that are atoms
//! or primitive polynomials none of which divides another. The compact printer uses it to
//! write a derived constant through the user's `let`s (`J/(g*k*l*M)`) by comparing
//! exponent vectors.

use super::Simplifier;
use super::poly::Poly;
use crate::expr::node::{Id, Rational};
use num_traits::{One, Zero};

/// One expression factored over a [`Basis`]: `coeff · Π basis[i]^exps[i]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Factored {
    /// The rational coefficient.
    pub coeff: Rational,
    /// One exponent per basis element (the vector may be shorter than the basis: missing
    /// entries are 0).
    pub exps: Vec<i32>,
}

impl Factored {
    /// The exponent of basis element `i`.
    pub fn exp(&self, i: usize) -> i32 {
        self.exps.get(i).copied().unwrap_or(0)
    }
}

/// The common basis: canonical ids of atoms and primitive polynomials.
#[derive(Clone, Debug, Default)]
pub struct Basis {
    /// The elements.
    pub elems: Vec<Id>,
    /// Whether element `i` is a polynomial (a sum), not an atom.
    pub is_poly: Vec<bool>,
}

/// A factor of one expression before the basis is fixed.
enum Raw {
    Atom(Id, i32),
    Poly(Poly, i32),
}

/// A monomial of atoms: `(atom, exponent)`.
pub type Monomial = Vec<(Id, i32)>;

/// One term `cᵢ μᵢ Lᵢ` of a [`SumSplit`]: coefficient, monomial and the index of `Lᵢ`.
pub type SplitTerm = (Rational, Monomial, usize);

/// A polynomial written as `ν · (Σ cᵢ μᵢ Lᵢ + rest)` over given expressions `Lᵢ`.
#[derive(Clone, Debug)]
pub struct SumSplit {
    /// The monomial `ν` taken out of every term.
    pub content: Monomial,
    /// The terms `(cᵢ, μᵢ, i)`: coefficient, monomial `(atom, exponent)` and the index of
    /// `Lᵢ` among the expressions given.
    pub terms: Vec<SplitTerm>,
    /// What is left (canonical; 0 if nothing).
    pub rest: Id,
}

impl Simplifier<'_> {
    /// Write the canonical polynomial `p` as `ν·(Σ cᵢ μᵢ Lᵢ + rest)`, taking out each
    /// time a scaled copy `c μ Lᵢ` whose terms all occur in what is left (greedy, the
    /// largest first). `lets` are canonical Laurent polynomials (no denominator
    /// factors); `None` if no copy is found.
    pub(crate) fn split_over(&mut self, p: Id, lets: &[Id]) -> Option<SumSplit> {
        let rp = self.rf(p);
        if !rp.den.is_empty() {
            return None;
        }
        let polys: Vec<Option<Poly>> = lets
            .iter()
            .map(|&l| {
                let r = self.rf(l);
                (r.den.is_empty() && r.num.len() >= 2).then_some(r.num)
            })
            .collect();
        let mut rest = rp.num;
        let mut terms: Vec<SplitTerm> = Vec::new();
        for _ in 0..16 {
            // (terms taken out, what is left, the term)
            let mut best: Option<(usize, Poly, SplitTerm)> = None;
            for (j, l) in polys.iter().enumerate() {
                let Some(l) = l else { continue };
                if l.len() > rest.len() {
                    continue;
                }
                let Some((ml, cl)) = l.terms.iter().next().map(|(m, c)| (m.clone(), c.clone()))
                else {
                    continue;
                };
                for (mp, cp) in &rest.terms {
                    let mu = super::poly::mono_div(mp, &ml);
                    let c = cp / &cl;
                    let r = rest.add(&l.mul_mono(&mu, &-c.clone()));
                    if r.len() + l.len() == rest.len()
                        && best.as_ref().is_none_or(|b| l.len() > b.0)
                    {
                        best = Some((l.len(), r, (c, mu, j)));
                    }
                }
            }
            let Some((_, r, term)) = best else { break };
            terms.push(term);
            rest = r;
        }
        if terms.is_empty() {
            return None;
        }
        let mut all = rest.clone();
        for (_, mu, _) in &terms {
            all.add_term(mu.clone(), Rational::one());
        }
        let content = all.mono_content();
        let inv: Monomial = content.iter().map(|&(x, e)| (x, -e)).collect();
        for t in terms.iter_mut() {
            t.1 = super::poly::mono_mul(&t.1, &inv);
        }
        let rest = rest.mul_mono(&inv, &Rational::one());
        let rest = self.build_poly(&rest);
        Some(SumSplit {
            content,
            terms,
            rest,
        })
    }

    /// Factor every expression of `exprs` over one basis. `None` for an expression that
    /// is zero, NaN or whose factors cannot be split exactly (then it has no factored
    /// form; the caller prints it as it is).
    pub(crate) fn common_factors(&mut self, exprs: &[Id]) -> (Basis, Vec<Option<Factored>>) {
        let mut raws: Vec<Option<(Rational, Vec<Raw>)>> = Vec::with_capacity(exprs.len());
        let mut polys: Vec<Poly> = Vec::new();
        for &e in exprs {
            let c = self.simplify(e);
            if self.is_nan(c) || self.is_zero(c) {
                raws.push(None);
                continue;
            }
            let r = self.rf(c);
            let mut coeff = Rational::one();
            let mut fs = Vec::new();
            let mut take = |s: &mut Self, p: &Poly, k: i32, coeff: &mut Rational| {
                let (c, m, g) = s.normalize_factor(p);
                *coeff *= pow_rat(&c, k);
                for (x, e) in m {
                    fs.push(Raw::Atom(x, e * k));
                }
                if let Some(c) = g.as_constant() {
                    *coeff *= pow_rat(&c, k);
                } else {
                    fs.push(Raw::Poly(g, k));
                }
            };
            take(self, &r.num, 1, &mut coeff);
            for (f, k) in &r.den {
                take(self, f, -(*k as i32), &mut coeff);
            }
            for f in &fs {
                if let Raw::Poly(p, _) = f
                    && !polys.contains(p)
                {
                    polys.push(p.clone());
                }
            }
            raws.push(Some((coeff, fs)));
        }
        let polys = self.refine(polys);
        let mut basis = Basis::default();
        let mut poly_index = Vec::new();
        for p in &polys {
            poly_index.push(basis.elems.len());
            let id = self.build_poly(p);
            basis.elems.push(id);
            basis.is_poly.push(true);
        }
        let mut out = Vec::with_capacity(raws.len());
        for raw in raws {
            let Some((mut coeff, fs)) = raw else {
                out.push(None);
                continue;
            };
            let mut exps = vec![0i32; basis.elems.len()];
            let mut ok = true;
            for f in fs {
                match f {
                    Raw::Atom(x, e) => {
                        let i = match basis.elems.iter().position(|&b| b == x) {
                            Some(i) => i,
                            None => {
                                basis.elems.push(x);
                                basis.is_poly.push(false);
                                basis.elems.len() - 1
                            }
                        };
                        if exps.len() <= i {
                            exps.resize(i + 1, 0);
                        }
                        exps[i] += e;
                    }
                    Raw::Poly(p, k) => {
                        let mut rest = p;
                        for (j, b) in polys.iter().enumerate() {
                            while let Some(q) = rest.div_exact(b) {
                                exps[poly_index[j]] += k;
                                rest = q;
                                if rest.as_constant().is_some() {
                                    break;
                                }
                            }
                        }
                        match rest.as_constant() {
                            Some(c) if !c.is_zero() => coeff *= pow_rat(&c, k),
                            _ => ok = false,
                        }
                    }
                }
            }
            out.push(ok.then_some(Factored { coeff, exps }));
        }
        (basis, out)
    }

    /// Split the polynomials until none divides another (each stays primitive); the
    /// products of the result reproduce every input up to a constant.
    fn refine(&mut self, mut polys: Vec<Poly>) -> Vec<Poly> {
        let mut changed = true;
        let mut rounds = 0;
        while changed && rounds < 64 {
            changed = false;
            rounds += 1;
            'outer: for i in 0..polys.len() {
                for j in 0..polys.len() {
                    if i == j || polys[i] == polys[j] {
                        continue;
                    }
                    if let Some(q) = polys[i].div_exact(&polys[j]) {
                        let (_, m, g) = self.normalize_factor(&q);
                        if !m.is_empty() {
                            continue;
                        }
                        if g.as_constant().is_some() || polys.contains(&g) {
                            polys.remove(i);
                        } else {
                            polys[i] = g;
                        }
                        changed = true;
                        break 'outer;
                    }
                }
            }
        }
        polys
    }
}

fn pow_rat(c: &Rational, k: i32) -> Rational {
    let p = num_traits::pow(c.clone(), k.unsigned_abs() as usize);
    if k < 0 { p.recip() } else { p }
}

#[cfg(test)]
mod tests {
    use crate::expr::{Arena, parse_expr};

    #[test]
    fn a_quotient_of_lets_is_found_over_the_common_basis() {
        let mut a = Arena::new();
        let srcs = [
            "m*a^2*(m + mc)/mc",
            "(2*m + mh)*(m + mc)^2/(3*mc)",
            "(m + mc)*(2*m + mh)",
        ];
        let ids: Vec<_> = srcs
            .iter()
            .map(|s| parse_expr(s, &mut a).unwrap())
            .collect();
        let (basis, f) = a.common_factors(&ids);
        let f: Vec<_> = f.into_iter().map(Option::unwrap).collect();
        // The product (m + mc)*(2*m + mh) is split into its two factors, so the
        // third expression is the second times 3*mc/(m + mc).
        let polys = basis.is_poly.iter().filter(|&&p| p).count();
        assert_eq!(
            polys,
            2,
            "{:?}",
            basis
                .elems
                .iter()
                .map(|&e| a.to_text(e))
                .collect::<Vec<_>>()
        );
        for i in 0..basis.elems.len() {
            let name = a.to_text(basis.elems[i]);
            let want = match name.as_str() {
                "m + mc" => -1,
                "mc" => 1,
                _ => 0,
            };
            assert_eq!(f[2].exp(i) - f[1].exp(i), want, "{name}");
        }
        assert_eq!(
            f[2].coeff.clone() / f[1].coeff.clone(),
            crate::expr::Rational::from_integer(3.into())
        );
    }

    #[test]
    fn a_sum_of_lets_times_monomials_is_split_off() {
        let mut a = Arena::new();
        let j = parse_expr("a^2*m + a^2*m^2/mc", &mut a).unwrap();
        let big_m = parse_expr("mh + 2*m + 2*mc", &mut a).unwrap();
        let (j, big_m) = (a.simplify(j), a.simplify(big_m));
        // mc*J + l^2*mc*M, expanded
        let p = parse_expr(
            "a^2*m^2 + a^2*m*mc + 2*l^2*m*mc + 2*l^2*mc^2 + l^2*mc*mh",
            &mut a,
        )
        .unwrap();
        let p = a.simplify(p);
        let sp = a.split_over(p, &[j, big_m]).unwrap();
        let mc = a.sym("mc");
        assert_eq!(sp.content, vec![(mc, 1)]);
        assert!(a.is_zero(sp.rest));
        let mut used: Vec<usize> = sp.terms.iter().map(|t| t.2).collect();
        used.sort();
        assert_eq!(used, vec![0, 1]);
        assert!(a.split_over(p, &[]).is_none());
    }
}
