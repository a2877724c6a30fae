//! The hash-consed node store and its builders. It knows nothing of simplification:
//! [`super::Arena`] pairs it with the simplifier's caches.

use super::node::{FloatBits, Func, Id, Node, Rational, rat_from_f64, rat_int, rat_to_f64};
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::collections::{BTreeSet, HashMap};

/// A hash-consed store of expression nodes: inserting a node that already
/// exists returns its [`Id`], so equal expressions have equal ids and common
/// subexpressions are shared for free.
///
/// The builders (`add`, `mul`, …) only fold numbers, drop neutral elements
/// and flatten nested sums/products; [`Arena::simplify`](super::Arena::simplify) brings
/// an expression into canonical form.
#[derive(Clone, Debug, Default)]
pub struct Nodes {
    nodes: Vec<Node>,
    map: HashMap<Node, Id>,
}

impl Nodes {
    /// An empty store.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of nodes stored.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether no node is stored.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Insert a node as is (hash-consed). Children must already exist.
    pub fn insert(&mut self, node: Node) -> Id {
        if let Some(&id) = self.map.get(&node) {
            return id;
        }
        let id = Id(self.nodes.len() as u32);
        self.nodes.push(node.clone());
        self.map.insert(node, id);
        id
    }

    /// The node behind an id.
    pub fn node(&self, id: Id) -> &Node {
        &self.nodes[id.index()]
    }

    /// A constant. Finite values become exact rationals of their shortest
    /// decimal form (`0.07` → `7/100`).
    pub fn num(&mut self, v: f64) -> Id {
        match rat_from_f64(v) {
            Some(r) => self.insert(Node::Num(r)),
            None => self.insert(Node::Float(FloatBits(v.to_bits()))),
        }
    }

    /// An integer constant.
    pub fn int(&mut self, v: i64) -> Id {
        self.insert(Node::Num(rat_int(v)))
    }

    /// The rational `p/q`. `q = 0` gives the non-finite float `p/0`.
    pub fn rational(&mut self, p: i64, q: i64) -> Id {
        if q == 0 {
            return self.num(p as f64 / 0.0);
        }
        self.insert(Node::Num(Rational::new(p.into(), q.into())))
    }

    /// An exact rational constant.
    pub fn rat(&mut self, r: Rational) -> Id {
        self.insert(Node::Num(r))
    }

    /// The undefined value (`x/0`), a NaN that absorbs every operation
    /// in `simplify`; prints as `(0/0)`.
    pub fn nan(&mut self) -> Id {
        self.insert(Node::Float(FloatBits(f64::NAN.to_bits())))
    }

    /// Whether `e` is the NaN constant.
    pub fn is_nan(&self, e: Id) -> bool {
        matches!(self.node(e), Node::Float(b) if b.value().is_nan())
    }

    /// A symbol.
    pub fn sym(&mut self, name: &str) -> Id {
        self.insert(Node::Sym(name.to_string()))
    }

    /// The rational value of a `Num` node.
    pub fn as_rational(&self, e: Id) -> Option<&Rational> {
        match self.node(e) {
            Node::Num(r) => Some(r),
            _ => None,
        }
    }

    /// `a + b` (numbers folded, zeros dropped, sums flattened).
    pub fn add(&mut self, a: Id, b: Id) -> Id {
        self.add_all(&[a, b])
    }

    /// Sum of many terms (numbers folded, zeros dropped, sums flattened).
    pub fn add_all(&mut self, terms: &[Id]) -> Id {
        if let Some(&n) = terms.iter().find(|&&t| self.is_nan(t)) {
            return n;
        }
        let mut out = Vec::with_capacity(terms.len());
        let mut c = Rational::zero();
        for &t in terms {
            match self.node(t) {
                Node::Num(r) => c += r,
                Node::Add(ch) => {
                    for &x in ch {
                        match self.node(x) {
                            Node::Num(r) => c += r,
                            _ => out.push(x),
                        }
                    }
                }
                _ => out.push(t),
            }
        }
        if !c.is_zero() {
            let n = self.rat(c);
            out.insert(0, n);
        }
        match out.len() {
            0 => self.int(0),
            1 => out[0],
            _ => self.insert(Node::Add(out)),
        }
    }

    /// `a - b`.
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        let nb = self.neg(b);
        self.add(a, nb)
    }

    /// `-a`.
    pub fn neg(&mut self, a: Id) -> Id {
        let m1 = self.int(-1);
        self.mul(m1, a)
    }

    /// `a * b` (numbers folded, ones dropped, zero absorbs, products flattened).
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        self.mul_all(&[a, b])
    }

    /// Product of many factors.
    pub fn mul_all(&mut self, factors: &[Id]) -> Id {
        if let Some(&n) = factors.iter().find(|&&t| self.is_nan(t)) {
            return n;
        }
        let mut out = Vec::with_capacity(factors.len());
        let mut c = Rational::one();
        for &t in factors {
            match self.node(t) {
                Node::Num(r) => c *= r,
                Node::Mul(ch) => {
                    for &x in ch {
                        match self.node(x) {
                            Node::Num(r) => c *= r,
                            _ => out.push(x),
                        }
                    }
                }
                _ => out.push(t),
            }
        }
        if c.is_zero() {
            return self.int(0);
        }
        if !c.is_one() || out.is_empty() {
            let n = self.rat(c);
            out.insert(0, n);
        }
        match out.len() {
            1 => out[0],
            _ => self.insert(Node::Mul(out)),
        }
    }

    /// `a / b`.
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        if let Some(r) = self.as_rational(b) {
            if r.is_zero() {
                return self.nan();
            }
            let inv = self.rat(r.recip());
            return self.mul(a, inv);
        }
        let m1 = self.int(-1);
        let ib = self.pow(b, m1);
        self.mul(a, ib)
    }

    /// `a ^ b` (`x^0 = 1`, `x^1 = x`, exact integer powers of numbers folded).
    pub fn pow(&mut self, a: Id, b: Id) -> Id {
        if let Some(e) = self.as_rational(b) {
            if e.is_zero() {
                return self.int(1);
            }
            if e.is_one() {
                return a;
            }
            if let (Some(base), true) = (self.as_rational(a), e.is_integer())
                && let Some(k) = e.numer().to_i32()
                && k.unsigned_abs() <= 64
            {
                if base.is_zero() && k < 0 {
                    return self.nan();
                }
                let v = num_traits::pow(base.clone(), k.unsigned_abs() as usize);
                let v = if k < 0 { v.recip() } else { v };
                return self.rat(v);
            }
        }
        self.insert(Node::Pow(a, b))
    }

    /// `a ^ k` for an integer `k`.
    pub fn powi(&mut self, a: Id, k: i32) -> Id {
        let e = self.int(k as i64);
        self.pow(a, e)
    }

    /// `f(a)`.
    pub fn func(&mut self, f: Func, a: Id) -> Id {
        self.insert(Node::Func(f, a))
    }

    /// The free symbols of `e` (the constant `pi` excluded).
    pub fn free_symbols(&self, e: Id) -> BTreeSet<String> {
        let mut out = BTreeSet::new();
        for id in self.reachable(&[e]) {
            if let Node::Sym(s) = self.node(id)
                && s != "pi"
            {
                out.insert(s.clone());
            }
        }
        out
    }

    /// Whether `e` contains the symbol `var`.
    pub fn depends_on(&self, e: Id, var: &str) -> bool {
        self.reachable(&[e])
            .into_iter()
            .any(|id| matches!(self.node(id), Node::Sym(s) if s == var))
    }

    /// Whether `e` is the constant 0 (structurally; simplify first).
    pub fn is_zero(&self, e: Id) -> bool {
        matches!(self.node(e), Node::Num(r) if r.is_zero())
    }

    /// Whether `e` is the constant 1 (structurally).
    pub fn is_one(&self, e: Id) -> bool {
        matches!(self.node(e), Node::Num(r) if r.is_one())
    }

    /// The value of a constant expression (no free symbols; `pi` allowed).
    pub fn as_f64(&self, e: Id) -> Option<f64> {
        if !self.free_symbols(e).is_empty() {
            return None;
        }
        self.eval::<f64>(e, &|_| None).ok()
    }

    /// All ids reachable from `roots`, children before parents, each once.
    pub fn reachable(&self, roots: &[Id]) -> Vec<Id> {
        let mut seen = vec![false; self.nodes.len()];
        let mut order = Vec::new();
        let mut stack: Vec<(Id, bool)> = roots.iter().rev().map(|&r| (r, false)).collect();
        while let Some((id, expanded)) = stack.pop() {
            if expanded {
                order.push(id);
                continue;
            }
            if seen[id.index()] {
                continue;
            }
            seen[id.index()] = true;
            stack.push((id, true));
            for c in self.children(id).into_iter().rev() {
                if !seen[c.index()] {
                    stack.push((c, false));
                }
            }
        }
        order
    }

    /// The children of a node.
    pub fn children(&self, id: Id) -> Vec<Id> {
        match self.node(id) {
            Node::Num(_) | Node::Float(_) | Node::Sym(_) => vec![],
            Node::Add(v) | Node::Mul(v) => v.clone(),
            Node::Pow(a, b) => vec![*a, *b],
            Node::Func(_, a) => vec![*a],
        }
    }

    /// Rebuild `e` bottom-up with the plain builders (not simplified). For
    /// each node, with its children already rebuilt, `hook` may return a
    /// replacement; otherwise the node is rebuilt as it was.
    pub(crate) fn rebuild(
        &mut self,
        e: Id,
        hook: &mut dyn FnMut(&mut Nodes, &Node) -> Option<Id>,
    ) -> Id {
        let order = self.reachable(&[e]);
        let mut new: HashMap<Id, Id> = HashMap::with_capacity(order.len());
        for id in order {
            let m = |x: &Id| new[x];
            let node = match self.node(id).clone() {
                Node::Add(v) => Node::Add(v.iter().map(m).collect()),
                Node::Mul(v) => Node::Mul(v.iter().map(m).collect()),
                Node::Pow(a, b) => Node::Pow(m(&a), m(&b)),
                Node::Func(g, a) => Node::Func(g, m(&a)),
                leaf => leaf,
            };
            let r = match hook(self, &node) {
                Some(r) => r,
                None => match node {
                    Node::Add(v) => self.add_all(&v),
                    Node::Mul(v) => self.mul_all(&v),
                    Node::Pow(a, b) => self.pow(a, b),
                    Node::Func(g, a) => self.func(g, a),
                    Node::Num(_) | Node::Float(_) | Node::Sym(_) => id,
                },
            };
            new.insert(id, r);
        }
        new[&e]
    }

    /// Rebuild `e` bottom-up, replacing each symbol for which `f` returns
    /// `Some` (builders only, not simplified).
    pub fn replace_symbols(&mut self, e: Id, f: &dyn Fn(&str) -> Option<Id>) -> Id {
        self.rebuild(e, &mut |_, node| match node {
            Node::Sym(s) => f(s),
            _ => None,
        })
    }

    /// Whether the node is a negative number or a product with a negative
    /// leading coefficient (used by printers for ` - `).
    pub(crate) fn negative_coeff(&self, e: Id) -> Option<Rational> {
        match self.node(e) {
            Node::Num(r) if r.is_negative() => Some(r.clone()),
            Node::Mul(v) => match self.node(v[0]) {
                Node::Num(r) if r.is_negative() => Some(r.clone()),
                _ => None,
            },
            _ => None,
        }
    }

    /// `f64` of a `Num` or `Float` node.
    pub(crate) fn const_value(&self, e: Id) -> Option<f64> {
        match self.node(e) {
            Node::Num(r) => Some(rat_to_f64(r)),
            Node::Float(b) => Some(b.value()),
            _ => None,
        }
    }
}
