//! Sparse Laurent polynomials over canonical atoms with exact rational
//! coefficients, and exact division.

use crate::expr::node::{Id, Rational};
use num_integer::Integer;
use num_traits::{One, Signed, Zero};
use std::cmp::Ordering;
use std::collections::BTreeMap;

/// A monomial: atoms (sorted by id) with non-zero integer exponents.
pub(crate) type Mono = Vec<(Id, i32)>;

/// A sum of `coefficient * monomial`, no zero coefficient stored.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub(crate) struct Poly {
    pub terms: BTreeMap<Mono, Rational>,
}

/// Merges two monomials atom by atom, combining exponents with `f` (an absent
/// atom has exponent 0) and dropping atoms whose combined exponent is 0.
fn merge_exponents(a: &Mono, b: &Mono, f: impl Fn(i32, i32) -> i32) -> Mono {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() || j < b.len() {
        let (x, e) = if j == b.len() || (i < a.len() && a[i].0 < b[j].0) {
            let (x, e) = a[i];
            i += 1;
            (x, f(e, 0))
        } else if i == a.len() || b[j].0 < a[i].0 {
            let (x, e) = b[j];
            j += 1;
            (x, f(0, e))
        } else {
            let (x, e) = (a[i].0, f(a[i].1, b[j].1));
            i += 1;
            j += 1;
            (x, e)
        };
        if e != 0 {
            out.push((x, e));
        }
    }
    out
}

/// Product of two monomials.
pub(crate) fn mono_mul(a: &Mono, b: &Mono) -> Mono {
    merge_exponents(a, b, i32::saturating_add)
}

/// `1 / m` as a Laurent monomial.
fn mono_recip(m: &Mono) -> Mono {
    m.iter().map(|&(x, e)| (x, -e)).collect()
}

/// `a / b` as a Laurent monomial.
pub(crate) fn mono_div(a: &Mono, b: &Mono) -> Mono {
    mono_mul(a, &mono_recip(b))
}

/// Lexicographic monomial order (smallest atom id most significant).
fn lex(a: &Mono, b: &Mono) -> Ordering {
    let (mut i, mut j) = (0, 0);
    loop {
        match (a.get(i), b.get(j)) {
            (None, None) => return Ordering::Equal,
            (Some(&(_, e)), None) => return e.cmp(&0),
            (None, Some(&(_, e))) => return 0.cmp(&e),
            (Some(&(x, e)), Some(&(y, f))) => {
                if x == y {
                    if e != f {
                        return e.cmp(&f);
                    }
                    i += 1;
                    j += 1;
                } else if x < y {
                    return e.cmp(&0);
                } else {
                    return 0.cmp(&f);
                }
            }
        }
    }
}

impl Poly {
    pub fn zero() -> Self {
        Poly::default()
    }

    pub fn constant(c: Rational) -> Self {
        let mut p = Poly::zero();
        if !c.is_zero() {
            p.terms.insert(Vec::new(), c);
        }
        p
    }

    pub fn monomial(m: Mono, c: Rational) -> Self {
        let mut p = Poly::zero();
        if !c.is_zero() {
            p.terms.insert(m, c);
        }
        p
    }

    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// The value if the polynomial is a constant.
    pub fn as_constant(&self) -> Option<Rational> {
        match self.terms.len() {
            0 => Some(Rational::zero()),
            1 => self.terms.get(&Vec::new()).cloned(),
            _ => None,
        }
    }

    pub fn add_term(&mut self, m: Mono, c: Rational) {
        if c.is_zero() {
            return;
        }
        match self.terms.get_mut(&m) {
            Some(v) => {
                *v += c;
                if v.is_zero() {
                    self.terms.remove(&m);
                }
            }
            None => {
                self.terms.insert(m, c);
            }
        }
    }

    pub fn add(&self, o: &Poly) -> Poly {
        let mut r = self.clone();
        for (m, c) in &o.terms {
            r.add_term(m.clone(), c.clone());
        }
        r
    }

    pub fn scale(&self, c: &Rational) -> Poly {
        if c.is_zero() {
            return Poly::zero();
        }
        Poly {
            terms: self.terms.iter().map(|(m, v)| (m.clone(), v * c)).collect(),
        }
    }

    pub fn mul_mono(&self, m: &Mono, c: &Rational) -> Poly {
        Poly {
            terms: self
                .terms
                .iter()
                .map(|(k, v)| (mono_mul(k, m), v * c))
                .collect(),
        }
    }

    pub fn mul(&self, o: &Poly) -> Poly {
        let mut r = Poly::zero();
        for (m1, c1) in &self.terms {
            for (m2, c2) in &o.terms {
                r.add_term(mono_mul(m1, m2), c1 * c2);
            }
        }
        r
    }

    pub fn pow(&self, n: u32) -> Poly {
        let mut r = Poly::constant(Rational::one());
        for _ in 0..n {
            r = r.mul(self);
        }
        r
    }

    /// The lex-leading term, cloned.
    fn leading_term(&self) -> Option<(Mono, Rational)> {
        let (m, c) = self.terms.iter().max_by(|a, b| lex(a.0, b.0))?;
        Some((m.clone(), c.clone()))
    }

    /// The smallest monomial whose product with `self` has no negative exponents.
    fn clearing_mono(&self) -> Mono {
        self.mono_content()
            .into_iter()
            .filter(|&(_, e)| e < 0)
            .map(|(x, e)| (x, -e))
            .collect()
    }

    /// Monomial gcd: the smallest exponent of each atom over all terms
    /// (atoms absent from some term count as exponent 0).
    pub fn mono_content(&self) -> Mono {
        let mut it = self.terms.keys();
        let Some(first) = it.next() else {
            return Vec::new();
        };
        let mut g: Mono = first.clone();
        for m in it {
            g = merge_exponents(&g, m, i32::min);
        }
        g
    }

    /// Rational content: gcd of numerators over lcm of denominators
    /// (positive), so `self / content` has coprime integer coefficients.
    pub fn content(&self) -> Rational {
        let mut n = num_bigint::BigInt::zero();
        let mut d = num_bigint::BigInt::one();
        for c in self.terms.values() {
            n = n.gcd(c.numer());
            d = d.lcm(c.denom());
        }
        if n.is_zero() {
            Rational::one()
        } else {
            Rational::new(n.abs(), d)
        }
    }

    /// `self / d` if `d` (a polynomial without negative exponents and
    /// without monomial content) divides it exactly.
    pub fn div_exact(&self, d: &Poly) -> Option<Poly> {
        if self.is_zero() {
            return Some(Poly::zero());
        }
        if let Some(c) = d.as_constant() {
            return (!c.is_zero()).then(|| self.scale(&c.recip()));
        }
        // Clear negative exponents so the dividend is a proper polynomial.
        let clear = self.clearing_mono();
        let mut r = self.mul_mono(&clear, &Rational::one());
        let (lm, lc) = d.leading_term()?;
        let mut q = Poly::zero();
        let mut steps = 0usize;
        while let Some((rm, rc)) = r.leading_term() {
            steps += 1;
            if steps > 20_000 {
                return None;
            }
            let m = mono_div(&rm, &lm);
            if m.iter().any(|&(_, e)| e < 0) {
                return None;
            }
            let c = &rc / &lc;
            r = r.add(&d.mul_mono(&m, &(-c.clone())));
            q.add_term(m, c);
        }
        let unclear = mono_recip(&clear);
        Some(q.mul_mono(&unclear, &Rational::one()))
    }

    /// Whether some coefficient is negative (helper for sign checks).
    pub fn coeff_of(&self, m: &Mono) -> Option<&Rational> {
        self.terms.get(m)
    }

    /// Multivariate division with remainder in lex order:
    /// `self = q * d + r` where no term of `r` is divisible by the leading
    /// monomial of `d` (a proper polynomial). `None` if `d` is zero.
    pub fn div_rem(&self, d: &Poly) -> Option<(Poly, Poly)> {
        let (lm, lc) = d.leading_term()?;
        let clear = self.clearing_mono();
        let mut p = self.mul_mono(&clear, &Rational::one());
        let (mut q, mut r) = (Poly::zero(), Poly::zero());
        let mut steps = 0usize;
        while let Some((pm, pc)) = p.leading_term() {
            steps += 1;
            if steps > 20_000 {
                return None;
            }
            let m = mono_div(&pm, &lm);
            if m.iter().any(|&(_, e)| e < 0) {
                p.terms.remove(&pm);
                r.add_term(pm, pc);
            } else {
                let c = &pc / &lc;
                p = p.add(&d.mul_mono(&m, &(-c.clone())));
                q.add_term(m, c);
            }
        }
        let unclear = mono_recip(&clear);
        Some((
            q.mul_mono(&unclear, &Rational::one()),
            r.mul_mono(&unclear, &Rational::one()),
        ))
    }

    /// Number of terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    /// Negation.
    pub fn neg(&self) -> Poly {
        self.scale(&-Rational::one())
    }

    /// Whether the leading coefficient is negative in the given term order.
    pub fn first_is_negative(&self, first: &Mono) -> bool {
        self.terms.get(first).is_some_and(|c| c.is_negative())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(terms: &[(&[(u32, i32)], i64)]) -> Poly {
        let mut r = Poly::zero();
        for (m, c) in terms {
            r.add_term(
                m.iter().map(|&(x, e)| (Id(x), e)).collect(),
                Rational::from_integer((*c).into()),
            );
        }
        r
    }

    #[test]
    fn exact_division() {
        // (x^2 - y^2) / (x - y) = x + y
        let n = p(&[(&[(0, 2)], 1), (&[(1, 2)], -1)]);
        let d = p(&[(&[(0, 1)], 1), (&[(1, 1)], -1)]);
        assert_eq!(n.div_exact(&d), Some(p(&[(&[(0, 1)], 1), (&[(1, 1)], 1)])));
        assert_eq!(d.div_exact(&n), None);
        // Laurent dividend: (x - y)/z divided by (x - y)
        let nz = d.mul_mono(&vec![(Id(2), -1)], &Rational::one());
        assert_eq!(nz.div_exact(&d), Some(p(&[(&[(2, -1)], 1)])));
    }

    #[test]
    fn content_and_monomial_content() {
        let n = p(&[(&[(0, 2), (1, 1)], 4), (&[(0, 1)], 6)]);
        assert_eq!(n.content(), Rational::from_integer(2.into()));
        assert_eq!(n.mono_content(), vec![(Id(0), 1)]);
    }
}
