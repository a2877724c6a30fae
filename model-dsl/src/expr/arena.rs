//! The arena the crate works in: the hash-consed [`Nodes`] plus the caches of a
//! [`Simplifier`], kept between calls so that repeated simplification of shared
//! subexpressions is not redone (a derivation simplifies the same subterms many times).
//!
//! The store itself knows nothing of simplification; the simplifier owns its caches and
//! borrows the store. Everything on [`Nodes`] (builders, printers, evaluation) is reached
//! through `Deref`.

use super::node::Id;
use super::nodes::Nodes;
use super::simplify::{Basis, Factored, Simplifier, SimplifyCache, SumSplit};
use std::collections::HashMap;
use std::ops::{Deref, DerefMut};

/// A hash-consed store of expression nodes with canonical simplification.
///
/// Inserting a node that already exists returns its [`Id`], so equal expressions have
/// equal ids and common subexpressions are shared for free; see [`Nodes`] for the
/// builders. [`Arena::simplify`] brings an expression into canonical form.
#[derive(Clone, Debug, Default)]
pub struct Arena {
    nodes: Nodes,
    cache: SimplifyCache,
}

impl Deref for Arena {
    type Target = Nodes;
    fn deref(&self) -> &Nodes {
        &self.nodes
    }
}

impl DerefMut for Arena {
    fn deref_mut(&mut self) -> &mut Nodes {
        &mut self.nodes
    }
}

impl Arena {
    /// An empty arena.
    pub fn new() -> Self {
        Self::default()
    }

    /// Run `f` with a simplifier over this arena's nodes that resumes from (and leaves
    /// behind) the arena's cache.
    fn simplifier<R>(&mut self, f: impl FnOnce(&mut Simplifier<'_>) -> R) -> R {
        let cache = std::mem::take(&mut self.cache);
        let mut s = Simplifier::with_cache(&mut self.nodes, cache);
        let r = f(&mut s);
        self.cache = s.into_cache();
        r
    }

    /// Canonical form of `e`: idempotent, and equal (same [`Id`]) for
    /// expressions that are equal as rational functions of their atoms
    /// after the reduction rules. Results are memoised in the arena.
    pub fn simplify(&mut self, e: Id) -> Id {
        self.simplifier(|s| s.simplify(e))
    }

    /// `num / den` simplified; polynomial factors of `den` that divide
    /// `num` exactly cancel (same as `simplify(div(num, den))`).
    pub fn cancel(&mut self, num: Id, den: Id) -> Id {
        self.simplifier(|s| s.cancel(num, den))
    }

    /// A display form of `e` grouped by the parameters `params`: the canonical
    /// numerator's terms collected over their parameter coefficients
    /// (`(1 - 2*eps)*(1 + cos(q2))/(1 - eps)`). It simplifies back to `simplify(e)`.
    pub fn collect(&mut self, e: Id, params: &[&str]) -> Id {
        self.simplifier(|s| s.collect(e, params))
    }

    /// The grouped form of `e` for compact printing: a sum over state monomials (atoms
    /// that are not all in `params`), each with one canonical constant coefficient, over
    /// state denominators with leading constant 1. It simplifies back to `simplify(e)`.
    /// `memo` (canonical id → grouped id) is shared by the caller across expressions.
    pub fn grouped_form(&mut self, e: Id, params: &[&str], memo: &mut HashMap<Id, Id>) -> Id {
        self.simplifier(|s| s.grouped_form(e, params, memo))
    }

    /// Factor each expression as `c · Π bᵢ^eᵢ` over one basis of atoms and primitive
    /// polynomials (none dividing another); `None` for zero, NaN, or an expression whose
    /// factors do not split exactly.
    pub fn common_factors(&mut self, exprs: &[Id]) -> (Basis, Vec<Option<Factored>>) {
        self.simplifier(|s| s.common_factors(exprs))
    }

    /// The polynomial `p` written as `ν·(Σ cᵢ μᵢ Lᵢ + rest)` over the expressions `lets`
    /// (Laurent polynomials in the parameters), each copy `c μ Lᵢ` taken out only when
    /// all its terms occur in `p`; `None` if there is none.
    pub fn split_over(&mut self, p: Id, lets: &[Id]) -> Option<SumSplit> {
        self.simplifier(|s| s.split_over(p, lets))
    }

    /// Whether the canonical form of `e` reads as negative (its first term's
    /// coefficient is negative).
    pub fn reads_negative(&mut self, e: Id) -> bool {
        self.simplifier(|s| {
            let c = s.simplify(e);
            s.reads_negative(c)
        })
    }

    /// `e` with every `sin`/`cos` of a sum or of a small integer multiple
    /// expanded by the angle-addition formulas down to single terms
    /// (`sin(q1 + q2) → sin(q1)*cos(q2) + cos(q1)*sin(q2)`). The result is
    /// built with the plain builders; `simplify` would contract it again.
    pub fn expand_trig(&mut self, e: Id) -> Id {
        self.simplifier(|s| s.expand_trig(e))
    }

    /// Whether `e` is identically zero after trigonometric expansion (a
    /// stronger, slower test than `is_zero(simplify(e))`).
    pub fn is_identically_zero(&mut self, e: Id) -> bool {
        self.simplifier(|s| s.is_identically_zero(e))
    }

    /// `e` with the symbol `var` replaced by `by`, simplified.
    pub fn subst(&mut self, e: Id, var: &str, by: Id) -> Id {
        let r = self.replace_symbols(e, &|s| (s == var).then_some(by));
        self.simplify(r)
    }

    /// `e` with every symbol in `map` replaced (simultaneously), simplified.
    pub fn subst_map(&mut self, e: Id, map: &HashMap<String, Id>) -> Id {
        let r = self.replace_symbols(e, &|s| map.get(s).copied());
        self.simplify(r)
    }
}
