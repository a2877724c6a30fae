//! Which subexpressions of the grouped roots get a name.
//!
//! 1. The maximal constant subexpressions get their printed form ([`super::consts`]), the
//!    subexpressions equal to a `let` over the coordinates that let's name; the result is
//!    a hash-consed "pre-tree" DAG, so equal printed forms are one node.
//! 2. For each item of the report (the roots printed together, one `where` block), on
//!    that DAG: a constant whose form prints longer than [`INLINE_CONST`] is named, and
//!    a node printed at least twice in the item (counting a named node's subtree once)
//!    is named when that shortens the item ([`worth_naming`]). A node has one name in the
//!    whole report; an item where it prints once prints it inline.
//! 3. Names are numbered in the order a reader meets them, definitions before use.

use super::consts::const_forms;
use super::product_tree;
use crate::expr::{Arena, Id, Node};
use crate::model::Mechanism;
use std::collections::{HashMap, HashSet};

/// A constant longer than this (printed) is named.
const INLINE_CONST: usize = 24;
/// A subexpression shorter than this is never named for being shared.
const MIN_SHARED: usize = 16;

/// Whether naming a subexpression of printed length `len` that prints `occ` times shortens
/// the item: `occ` uses of the name plus one `where` line (name, ` = `, the value and the
/// indentation, 11 characters) against `occ` copies.
fn worth_naming(occ: usize, len: usize, name_len: usize) -> bool {
    len >= MIN_SHARED && occ * len > occ * name_len + len + name_len + 11
}

/// The naming state for one report.
pub(super) struct Builder {
    /// Constant form trees (leaves of the state DAG) → printed length.
    const_trees: HashMap<Id, usize>,
    /// Grouped node → pre-tree node.
    pre: HashMap<Id, Id>,
    /// Pre-tree nodes named in some item → name (one name per node in the report).
    names: HashMap<Id, String>,
    /// The nodes named in the item being emitted.
    local: HashSet<Id>,
    /// Nodes whose definition is in `temps`.
    defined: HashSet<Id>,
    /// Names given so far.
    count: usize,
    /// (order, name, value) of every temporary emitted so far.
    pub temps: Vec<(usize, String, Id)>,
    prefix: String,
    /// Printed trees of the item being emitted.
    emitted: HashMap<Id, Id>,
}

impl Builder {
    pub fn new(arena: &mut Arena, m: &Mechanism, params: &[&str], roots: &[Id]) -> Builder {
        let mut is_const: HashMap<Id, bool> = HashMap::new();
        let mut taken: HashSet<String> = HashSet::new();
        let order = arena.reachable(roots);
        for &id in &order {
            let c = match arena.node(id) {
                Node::Num(_) | Node::Float(_) => true,
                Node::Sym(s) => {
                    taken.insert(s.clone());
                    s == crate::model::PI_NAME || params.contains(&s.as_str())
                }
                _ => arena.children(id).iter().all(|c| is_const[c]),
            };
            is_const.insert(id, c);
        }
        taken.extend(m.lets.iter().map(|l| l.name.clone()));
        taken.extend(m.params.iter().map(|p| p.0.clone()));
        taken.extend(m.coords.iter().cloned());
        let clash = |p: &str| {
            taken.iter().any(|t| {
                t.strip_prefix(p)
                    .is_some_and(|d| !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit()))
            })
        };
        let prefix = ["w", "v", "z", "tmp"]
            .into_iter()
            .find(|p| !clash(p))
            .unwrap_or("tmp_w")
            .to_string();
        let trivial =
            |a: &Arena, id: Id| matches!(a.node(id), Node::Num(_) | Node::Float(_) | Node::Sym(_));
        // Maximal constants: constant roots and constant children of state nodes.
        let mut maximal = Vec::new();
        let mut seen = HashSet::new();
        for &r in roots {
            if is_const[&r] && !trivial(arena, r) && seen.insert(r) {
                maximal.push(r);
            }
        }
        for &id in &order {
            if is_const[&id] {
                continue;
            }
            for c in arena.children(id) {
                if is_const[&c] && !trivial(arena, c) && seen.insert(c) {
                    maximal.push(c);
                }
            }
        }
        let forms = const_forms(arena, m, &maximal);
        let mut b = Builder {
            const_trees: HashMap::new(),
            pre: HashMap::new(),
            names: HashMap::new(),
            local: HashSet::new(),
            defined: HashSet::new(),
            count: 0,
            temps: Vec::new(),
            prefix,
            emitted: HashMap::new(),
        };
        for (c, f) in maximal.iter().zip(&forms) {
            b.const_trees.insert(f.tree, f.len);
            let t = if f.negated {
                let m1 = arena.int(-1);
                arena.insert(Node::Mul(vec![m1, f.tree]))
            } else {
                f.tree
            };
            b.pre.insert(*c, t);
        }
        // Lets over the coordinates: a node equal to one prints as its name.
        for l in m.lets.iter().filter(|l| !l.constant) {
            if trivial(arena, l.value) {
                continue;
            }
            let want = arena.children(l.value).len();
            for &id in &order {
                let same_kind = std::mem::discriminant(arena.node(id))
                    == std::mem::discriminant(arena.node(l.value))
                    && arena.children(id).len() == want;
                if same_kind
                    && !is_const[&id]
                    && !b.pre.contains_key(&id)
                    && arena.simplify(id) == l.value
                {
                    let s = arena.sym(&l.name);
                    b.pre.insert(id, s);
                }
            }
        }
        b
    }

    /// The printed trees of one item's grouped roots; names what is long or prints at
    /// least twice in the item (defining each name on first use in the report).
    pub fn emit_item(&mut self, arena: &mut Arena, grouped: &[Id]) -> Vec<Id> {
        let roots: Vec<Id> = grouped.iter().map(|&g| self.pre_tree(arena, g)).collect();
        self.local = self.choose(arena, &roots);
        self.number(arena, &roots);
        self.emitted.clear();
        roots.iter().map(|&r| self.emit(arena, r)).collect()
    }

    /// The pre-tree of a grouped node: constants and shorthands replaced, rebuilt
    /// hash-consed (products flattened, except into constant trees).
    fn pre_tree(&mut self, arena: &mut Arena, id: Id) -> Id {
        if let Some(&t) = self.pre.get(&id) {
            return t;
        }
        let t = match arena.node(id).clone() {
            Node::Add(v) => {
                let c: Vec<Id> = v.iter().map(|&x| self.pre_tree(arena, x)).collect();
                arena.insert(Node::Add(c))
            }
            Node::Mul(v) => {
                let mut c = Vec::with_capacity(v.len());
                for &x in &v {
                    let p = self.pre_tree(arena, x);
                    match arena.node(p).clone() {
                        Node::Mul(inner) if !self.const_trees.contains_key(&p) => c.extend(inner),
                        _ => c.push(p),
                    }
                }
                let (nums, rest): (Vec<Id>, Vec<Id>) = c
                    .into_iter()
                    .partition(|&x| matches!(arena.node(x), Node::Num(_)));
                let k = product_tree(arena, &nums);
                let mut fs = Vec::new();
                if !arena.is_one(k) || rest.is_empty() {
                    fs.push(k);
                }
                fs.extend(rest);
                if fs.len() == 1 {
                    fs[0]
                } else {
                    arena.insert(Node::Mul(fs))
                }
            }
            Node::Pow(b, k) => {
                let pb = self.pre_tree(arena, b);
                let pk = self.pre_tree(arena, k);
                arena.insert(Node::Pow(pb, pk))
            }
            Node::Func(f, x) => {
                let px = self.pre_tree(arena, x);
                arena.insert(Node::Func(f, px))
            }
            _ => id,
        };
        self.pre.insert(id, t);
        t
    }

    fn children(&self, arena: &Arena, id: Id) -> Vec<Id> {
        if self.const_trees.contains_key(&id) {
            return vec![];
        }
        arena.children(id)
    }

    /// Parents before children, over the state part (constant trees are leaves).
    fn order(&self, arena: &Arena, roots: &[Id]) -> Vec<Id> {
        let mut seen = HashSet::new();
        let mut post = Vec::new();
        let mut stack: Vec<(Id, bool)> = roots.iter().rev().map(|&r| (r, false)).collect();
        while let Some((id, done)) = stack.pop() {
            if done {
                post.push(id);
                continue;
            }
            if !seen.insert(id) {
                continue;
            }
            stack.push((id, true));
            for c in self.children(arena, id).into_iter().rev() {
                stack.push((c, false));
            }
        }
        post.reverse();
        post
    }

    /// How often each node prints when the `named` ones print once.
    fn occurrences(
        &self,
        arena: &Arena,
        roots: &[Id],
        order: &[Id],
        named: &HashSet<Id>,
    ) -> HashMap<Id, usize> {
        let mut occ: HashMap<Id, usize> = HashMap::new();
        for r in roots {
            *occ.entry(*r).or_default() += 1;
        }
        for &id in order {
            let o = occ.get(&id).copied().unwrap_or(0);
            let o = if named.contains(&id) { o.min(1) } else { o };
            for c in self.children(arena, id) {
                *occ.entry(c).or_default() += o;
            }
        }
        occ
    }

    fn nameable(&self, arena: &Arena, id: Id) -> bool {
        match arena.node(id) {
            Node::Sym(_) | Node::Num(_) | Node::Float(_) => false,
            // name the base of `x^k`, and not a term that reads `- …` in a sum
            Node::Pow(_, k) => arena.as_rational(*k).is_none(),
            Node::Mul(_) => arena.negative_coeff(id).is_none(),
            _ => true,
        }
    }

    fn choose(&self, arena: &Arena, roots: &[Id]) -> HashSet<Id> {
        let order = self.order(arena, roots);
        let name_len = self.prefix.len() + 2;
        let occ0 = self.occurrences(arena, roots, &order, &HashSet::new());
        let mut size: HashMap<Id, usize> = HashMap::new();
        let mut cand = HashSet::new();
        for &id in order.iter().rev() {
            if let Some(&len) = self.const_trees.get(&id) {
                let shared = worth_naming(occ0.get(&id).copied().unwrap_or(0), len, name_len);
                if len > INLINE_CONST || shared {
                    cand.insert(id);
                    size.insert(id, name_len);
                } else {
                    size.insert(id, len);
                }
                continue;
            }
            let inner: usize = arena.children(id).iter().map(|c| size[c]).sum();
            let own = match arena.node(id) {
                Node::Sym(s) => s.len(),
                Node::Num(_) | Node::Float(_) => arena.to_text(id).len(),
                Node::Add(v) => 3 * v.len().saturating_sub(1) + inner,
                Node::Mul(v) => v.len().saturating_sub(1) + inner,
                Node::Pow(..) => 1 + inner,
                Node::Func(f, _) => f.name().len() + 2 + inner,
            };
            if worth_naming(occ0.get(&id).copied().unwrap_or(0), own, name_len)
                && self.nameable(arena, id)
            {
                cand.insert(id);
                size.insert(id, name_len);
            } else {
                size.insert(id, own);
            }
        }
        // A state node that prints once when its named parents print once keeps no name.
        loop {
            let occ = self.occurrences(arena, roots, &order, &cand);
            let drop: Vec<Id> = cand
                .iter()
                .copied()
                .filter(|c| {
                    !self.const_trees.contains_key(c) && occ.get(c).copied().unwrap_or(0) < 2
                })
                .collect();
            if drop.is_empty() {
                break;
            }
            for d in drop {
                cand.remove(&d);
            }
        }
        cand
    }

    /// Name the item's new names in the order a reader meets them (a definition before
    /// its use).
    fn number(&mut self, arena: &Arena, roots: &[Id]) {
        let mut seen = HashSet::new();
        for &r in roots {
            self.visit(arena, r, &mut seen);
        }
    }

    fn visit(&mut self, arena: &Arena, id: Id, seen: &mut HashSet<Id>) {
        if !seen.insert(id) {
            return;
        }
        for c in self.children(arena, id) {
            self.visit(arena, c, seen);
        }
        if self.local.contains(&id) && !self.names.contains_key(&id) {
            self.count += 1;
            self.names
                .insert(id, format!("{}{}", self.prefix, self.count));
        }
    }

    /// The printed tree of pre-tree node `id`: named nodes as their names (defining them
    /// on first use), inline constants spliced into products.
    fn emit(&mut self, arena: &mut Arena, id: Id) -> Id {
        if let Some(&t) = self.emitted.get(&id) {
            return t;
        }
        let t = match self.names.get(&id).cloned() {
            Some(name) if self.local.contains(&id) => {
                if self.defined.insert(id) {
                    let value = self.emit_body(arena, id);
                    let order = name[self.prefix.len()..].parse().unwrap_or(0);
                    self.temps.push((order, name.clone(), value));
                }
                arena.sym(&name)
            }
            _ => self.emit_body(arena, id),
        };
        self.emitted.insert(id, t);
        t
    }

    fn emit_body(&mut self, arena: &mut Arena, id: Id) -> Id {
        if self.const_trees.contains_key(&id) {
            return id;
        }
        match arena.node(id).clone() {
            Node::Add(v) => {
                let t: Vec<Id> = v.iter().map(|&c| self.emit(arena, c)).collect();
                arena.insert(Node::Add(t))
            }
            Node::Mul(v) => {
                let t: Vec<Id> = v.iter().map(|&c| self.emit(arena, c)).collect();
                product_tree(arena, &t)
            }
            Node::Pow(b, k) => {
                let tb = self.emit(arena, b);
                let tk = self.emit(arena, k);
                arena.insert(Node::Pow(tb, tk))
            }
            Node::Func(f, x) => {
                let tx = self.emit(arena, x);
                arena.insert(Node::Func(f, tx))
            }
            _ => id,
        }
    }
}
