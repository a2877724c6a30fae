//! Compact printing of derived expressions: named subexpressions kept.
//!
//! The derivation works on canonical (fully expanded) expressions; for printing, every
//! root is rewritten in its grouped form ([`Arena::grouped_form`]: a sum over state
//! monomials with one constant coefficient each), then
//!
//! * each constant coefficient is written through the user's constant `let`s where that
//!   prints shorter (`consts`), and named (`w3`) when it is still long;
//! * a state subexpression that would be printed twice or more and is not short is named
//!   (common-subexpression elimination on the printed tree);
//! * a subexpression equal to a `let` over the coordinates prints as that let's name.
//!
//! The names are defined once, in dependency order ([`Compact::defs`]): the lets as the
//! user wrote them (in declaration order), then the temporaries. Evaluating the
//! definitions in that order and then a root gives the root's value (tested at random
//! points against the expanded form).

mod consts;
mod naming;
#[cfg(test)]
mod tests;

use naming::Builder;

use crate::expr::{Arena, Id, Node};
use crate::model::Mechanism;
use std::collections::{BTreeSet, HashMap, HashSet};

/// What a name stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DefKind {
    /// A `let` of the model, as written.
    Let,
    /// A temporary introduced by the printer.
    Temporary,
}

/// One named subexpression.
#[derive(Clone, Debug)]
pub struct Definition {
    /// The name (`w3`, or the let's name).
    pub name: String,
    /// Let or temporary.
    pub kind: DefKind,
    /// The value, in terms of parameters, coordinates and earlier definitions.
    pub value: Id,
}

/// The compact form of the items of a report: printed trees per item and the
/// definitions they use.
#[derive(Clone, Debug, Default)]
pub struct Compact {
    /// The definitions in dependency order.
    pub defs: Vec<Definition>,
    /// Per item, the printed tree of each of its roots.
    trees: Vec<Vec<Id>>,
    /// Names each definition uses directly (indices into `defs`).
    deps: Vec<Vec<usize>>,
    index: HashMap<String, usize>,
}

impl Compact {
    /// The compact forms of `items`, each a list of roots (canonical expressions of the
    /// derivation of `m`) printed together: a subexpression is named when it is long, or
    /// when it prints at least twice within one item.
    pub fn new(arena: &mut Arena, m: &Mechanism, items: &[Vec<Id>]) -> Compact {
        let params: Vec<&str> = m.params.iter().map(|(p, _)| p.as_str()).collect();
        let mut memo = HashMap::new();
        let grouped: Vec<Vec<Id>> = items
            .iter()
            .map(|roots| {
                roots
                    .iter()
                    .map(|&r| arena.grouped_form(r, &params, &mut memo))
                    .collect()
            })
            .collect();
        let all: Vec<Id> = grouped.iter().flatten().copied().collect();
        let mut b = Builder::new(arena, m, &params, &all);
        let mut c = Compact::default();
        for g in &grouped {
            c.trees.push(b.emit_item(arena, g));
        }
        c.finish(arena, m, b.temps);
        c
    }

    /// The printed trees of item `i` (in the order of its roots).
    pub fn item(&self, i: usize) -> &[Id] {
        &self.trees[i]
    }

    /// Indices of the definitions `trees` need (directly or through other definitions),
    /// in dependency order.
    pub fn uses(&self, arena: &Arena, trees: &[Id]) -> Vec<usize> {
        let mut need = BTreeSet::new();
        let mut stack: Vec<usize> = Vec::new();
        for &t in trees {
            stack.extend(self.direct(arena, t));
        }
        while let Some(i) = stack.pop() {
            if need.insert(i) {
                stack.extend(self.deps[i].iter().copied());
            }
        }
        need.into_iter().collect()
    }

    fn direct(&self, arena: &Arena, t: Id) -> Vec<usize> {
        arena
            .free_symbols(t)
            .iter()
            .filter_map(|s| self.index.get(s).copied())
            .collect()
    }

    /// Lets (as used, with the lets they use) first, then the temporaries.
    fn finish(&mut self, arena: &mut Arena, m: &Mechanism, mut temps: Vec<(usize, String, Id)>) {
        temps.sort_by_key(|t| t.0);
        let temp_defs: Vec<Definition> = temps
            .into_iter()
            .map(|(_, name, value)| Definition {
                name,
                kind: DefKind::Temporary,
                value,
            })
            .collect();
        // The lets any tree or temporary mentions, closed over the lets they use.
        let let_names: HashSet<&str> = m.lets.iter().map(|l| l.name.as_str()).collect();
        let mut used: HashSet<String> = HashSet::new();
        let mut stack: Vec<Id> = self.trees.iter().flatten().copied().collect();
        stack.extend(temp_defs.iter().map(|d| d.value));
        while let Some(t) = stack.pop() {
            for s in arena.free_symbols(t) {
                if let_names.contains(s.as_str())
                    && used.insert(s.clone())
                    && let Some(l) = m.lets.iter().find(|l| l.name == s)
                {
                    stack.push(l.written);
                }
            }
        }
        for l in &m.lets {
            if used.contains(&l.name) {
                self.defs.push(Definition {
                    name: l.name.clone(),
                    kind: DefKind::Let,
                    value: l.written,
                });
            }
        }
        self.defs.extend(temp_defs);
        for (i, d) in self.defs.iter().enumerate() {
            self.index.insert(d.name.clone(), i);
        }
        self.deps = self
            .defs
            .iter()
            .map(|d| self.direct(arena, d.value))
            .collect();
    }
}

/// `Π fs` as a printed tree: nested products flattened, numbers multiplied into one
/// leading coefficient (no other folding).
pub(super) fn product_tree(arena: &mut Arena, fs: &[Id]) -> Id {
    let mut c = crate::expr::Rational::from_integer(1.into());
    let mut out = Vec::with_capacity(fs.len());
    let mut stack: Vec<Id> = fs.iter().rev().copied().collect();
    while let Some(f) = stack.pop() {
        match arena.node(f) {
            Node::Num(r) => c *= r,
            Node::Mul(v) => stack.extend(v.iter().rev().copied()),
            _ => out.push(f),
        }
    }
    if num_traits::Zero::is_zero(&c) {
        return arena.int(0);
    }
    if !num_traits::One::is_one(&c) || out.is_empty() {
        out.insert(0, arena.rat(c));
    }
    match out.len() {
        1 => out[0],
        _ => arena.insert(Node::Mul(out)),
    }
}
