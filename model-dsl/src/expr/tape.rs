//! Common-subexpression elimination into a flat evaluation tape.
//!
//! A [`Tape`] lists the nodes reachable from a set of roots once each,
//! children first, as a flat `Vec` of ops over slot indices: evaluation does
//! no hashing and no recursion, and [`Tape::to_rust`] prints one `let` per
//! shared node.

use super::node::{Func, Id, Node, rat_as_i64, rat_to_f64};
use super::nodes::Nodes;
use crate::runtime::Scalar;
use std::collections::HashMap;
use std::fmt::Write;

/// Why an evaluation failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EvalError {
    /// A symbol without a value.
    #[error("no value for symbol `{0}`")]
    Unbound(String),
    /// Wrong number of inputs given to a tape.
    #[error("tape expects {expected} inputs, got {got}")]
    Arity {
        /// Expected count.
        expected: usize,
        /// Given count.
        got: usize,
    },
}

/// One tape instruction; operands are slot indices.
#[derive(Clone, Debug, PartialEq)]
pub enum Op {
    /// The `i`-th input.
    Input(u32),
    /// A constant.
    Const(f64),
    /// Sum of two slots.
    Add2(u32, u32),
    /// Product of two slots.
    Mul2(u32, u32),
    /// Sum of `args[start..start + len]`.
    Add(u32, u32),
    /// Product of `args[start..start + len]`.
    Mul(u32, u32),
    /// Integer power.
    Powi(u32, i32),
    /// Real constant power.
    Powf(u32, f64),
    /// General power `a ^ b`.
    Pow(u32, u32),
    /// Function application.
    Func(Func, u32),
}

/// Topologically ordered shared nodes of several roots, one slot per node.
#[derive(Clone, Debug)]
pub struct Tape {
    ops: Vec<Op>,
    args: Vec<u32>,
    inputs: Vec<String>,
    outputs: Vec<u32>,
}

impl Tape {
    /// Tape of `roots`; its inputs are the free symbols in sorted order
    /// (see [`Tape::inputs`]).
    pub fn new(arena: &Nodes, roots: &[Id]) -> Self {
        let mut names = std::collections::BTreeSet::new();
        for &r in roots {
            names.extend(arena.free_symbols(r));
        }
        let names: Vec<String> = names.into_iter().collect();
        Self::build(arena, roots, &names)
    }

    /// Tape of `roots` with a fixed input order. Fails if some free symbol
    /// is not among `inputs` (unused inputs are fine).
    pub fn with_inputs(arena: &Nodes, roots: &[Id], inputs: &[&str]) -> Result<Self, EvalError> {
        for &r in roots {
            for s in arena.free_symbols(r) {
                if !inputs.contains(&s.as_str()) {
                    return Err(EvalError::Unbound(s));
                }
            }
        }
        let names: Vec<String> = inputs.iter().map(|s| s.to_string()).collect();
        Ok(Self::build(arena, roots, &names))
    }

    fn build(arena: &Nodes, roots: &[Id], names: &[String]) -> Self {
        let order = arena.reachable(roots);
        let mut slot: HashMap<Id, u32> = HashMap::with_capacity(order.len());
        let mut ops = Vec::with_capacity(order.len());
        let mut args = Vec::new();
        let input_ix: HashMap<&str, u32> = names
            .iter()
            .enumerate()
            .map(|(i, s)| (s.as_str(), i as u32))
            .collect();
        for id in order {
            let op = match arena.node(id) {
                Node::Num(r) => Op::Const(rat_to_f64(r)),
                Node::Float(b) => Op::Const(b.value()),
                Node::Sym(s) => match input_ix.get(s.as_str()) {
                    Some(&i) => Op::Input(i),
                    None => Op::Const(std::f64::consts::PI), // only `pi` is unbound here
                },
                Node::Add(v) if v.len() == 2 => Op::Add2(slot[&v[0]], slot[&v[1]]),
                Node::Mul(v) if v.len() == 2 => Op::Mul2(slot[&v[0]], slot[&v[1]]),
                Node::Add(v) | Node::Mul(v) => {
                    let start = args.len() as u32;
                    args.extend(v.iter().map(|c| slot[c]));
                    if matches!(arena.node(id), Node::Add(_)) {
                        Op::Add(start, v.len() as u32)
                    } else {
                        Op::Mul(start, v.len() as u32)
                    }
                }
                Node::Pow(a, b) => match arena.as_rational(*b) {
                    Some(r) => match rat_as_i64(r).and_then(|k| i32::try_from(k).ok()) {
                        Some(k) => Op::Powi(slot[a], k),
                        None if *r == num_rational::BigRational::new(1.into(), 2.into()) => {
                            Op::Func(Func::Sqrt, slot[a])
                        }
                        None => Op::Powf(slot[a], rat_to_f64(r)),
                    },
                    None => Op::Pow(slot[a], slot[b]),
                },
                Node::Func(f, a) => Op::Func(*f, slot[a]),
            };
            slot.insert(id, ops.len() as u32);
            ops.push(op);
        }
        let outputs = roots.iter().map(|r| slot[r]).collect();
        Tape {
            ops,
            args,
            inputs: names.to_vec(),
            outputs,
        }
    }

    /// Input names, in the order [`Tape::eval`] expects their values.
    pub fn inputs(&self) -> &[String] {
        &self.inputs
    }

    /// Number of slots (shared nodes).
    pub fn len(&self) -> usize {
        self.ops.len()
    }

    /// Whether the tape has no op.
    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }

    /// The ops, children first.
    pub fn ops(&self) -> &[Op] {
        &self.ops
    }

    /// The operand slots of an n-ary [`Op::Add`] or [`Op::Mul`] `(start, len)`.
    pub fn args(&self, start: u32, len: u32) -> &[u32] {
        &self.args[start as usize..(start + len) as usize]
    }

    /// The slot of each root, in the order given to [`Tape::new`].
    pub fn outputs(&self) -> &[u32] {
        &self.outputs
    }

    /// Evaluate all roots; `inputs[i]` is the value of `self.inputs()[i]`.
    pub fn eval<D: Scalar>(&self, inputs: &[D]) -> Result<Vec<D>, EvalError> {
        let mut slots = Vec::with_capacity(self.ops.len());
        let mut out = Vec::with_capacity(self.outputs.len());
        self.eval_into(inputs, &mut slots, &mut out)?;
        Ok(out)
    }

    /// Evaluate with values given by name (missing names are an error).
    pub fn eval_named<D: Scalar>(&self, values: &[(&str, D)]) -> Result<Vec<D>, EvalError> {
        let mut v = Vec::with_capacity(self.inputs.len());
        for name in &self.inputs {
            match values.iter().find(|(n, _)| n == name) {
                Some((_, x)) => v.push(*x),
                None => return Err(EvalError::Unbound(name.clone())),
            }
        }
        self.eval(&v)
    }

    /// Evaluate reusing the buffers `slots` and `out` (no allocation once
    /// they have grown).
    pub fn eval_into<D: Scalar>(
        &self,
        inputs: &[D],
        slots: &mut Vec<D>,
        out: &mut Vec<D>,
    ) -> Result<(), EvalError> {
        if inputs.len() != self.inputs.len() {
            return Err(EvalError::Arity {
                expected: self.inputs.len(),
                got: inputs.len(),
            });
        }
        slots.clear();
        for op in &self.ops {
            let s = |i: &u32| slots[*i as usize];
            let v = match op {
                Op::Input(i) => inputs[*i as usize],
                Op::Const(c) => D::from(*c),
                Op::Add2(x, y) => s(x) + s(y),
                Op::Mul2(x, y) => s(x) * s(y),
                Op::Add(st, n) => {
                    let a = &self.args[*st as usize..(*st + *n) as usize];
                    let mut acc = s(&a[0]);
                    for x in &a[1..] {
                        acc += s(x);
                    }
                    acc
                }
                Op::Mul(st, n) => {
                    let a = &self.args[*st as usize..(*st + *n) as usize];
                    let mut acc = s(&a[0]);
                    for x in &a[1..] {
                        acc *= s(x);
                    }
                    acc
                }
                Op::Powi(a, k) => s(a).powi(*k),
                Op::Powf(a, p) => s(a).powf(*p),
                Op::Pow(a, b) => s(a).powd(s(b)),
                Op::Func(f, a) => apply(*f, s(a)),
            };
            slots.push(v);
        }
        out.clear();
        out.extend(self.outputs.iter().map(|&o| slots[o as usize]));
        Ok(())
    }

    /// Rust source of the evaluation: one `let tN = …;` per slot, then the
    /// array of outputs `[tA, tB, …]`, to be used as a block body in a
    /// function generic over `D: Scalar` (constants as `D::from(..)`).
    /// `input(i, name)` gives the Rust expression of input `i` (e.g. `q[0]`).
    pub fn to_rust(&self, input: &dyn Fn(usize, &str) -> String) -> String {
        let (mut body, outs) = self.to_rust_parts(input);
        let _ = writeln!(body, "[{}]", outs.join(", "));
        body
    }

    /// Like [`Tape::to_rust`] but returns the `let` lines and the output
    /// slot names separately.
    pub fn to_rust_parts(&self, input: &dyn Fn(usize, &str) -> String) -> (String, Vec<String>) {
        let mut s = String::new();
        for (i, op) in self.ops.iter().enumerate() {
            let t = |j: &u32| format!("t{j}");
            let list = |st: &u32, n: &u32, sep: &str| {
                self.args[*st as usize..(*st + *n) as usize]
                    .iter()
                    .map(t)
                    .collect::<Vec<_>>()
                    .join(sep)
            };
            let rhs = match op {
                Op::Input(k) => input(*k as usize, &self.inputs[*k as usize]),
                Op::Const(c) => format!("D::from({})", rust_f64(*c)),
                Op::Add2(x, y) => format!("{} + {}", t(x), t(y)),
                Op::Mul2(x, y) => format!("{} * {}", t(x), t(y)),
                Op::Add(st, n) => list(st, n, " + "),
                Op::Mul(st, n) => list(st, n, " * "),
                Op::Powi(a, k) => format!("{}.powi({k})", t(a)),
                Op::Powf(a, p) => format!("{}.powf({})", t(a), rust_f64(*p)),
                Op::Pow(a, b) => format!("{}.powd({})", t(a), t(b)),
                Op::Func(f, a) => format!("{}.{}()", t(a), f.name()),
            };
            let _ = writeln!(s, "let t{i}: D = {rhs};");
        }
        let outs = self.outputs.iter().map(|o| format!("t{o}")).collect();
        (s, outs)
    }
}

/// A Rust `f64` literal that round-trips (`0.5`, `-2.0`, `f64::NAN`).
pub fn rust_f64(c: f64) -> String {
    if c.is_nan() {
        "f64::NAN".into()
    } else if c.is_infinite() {
        if c > 0.0 {
            "f64::INFINITY".into()
        } else {
            "f64::NEG_INFINITY".into()
        }
    } else {
        format!("{c:?}")
    }
}

/// Apply an elementary function to a scalar.
pub fn apply<D: Scalar>(f: Func, x: D) -> D {
    match f {
        Func::Sin => x.sin(),
        Func::Cos => x.cos(),
        Func::Tan => x.tan(),
        Func::Asin => x.asin(),
        Func::Acos => x.acos(),
        Func::Atan => x.atan(),
        Func::Sqrt => x.sqrt(),
        Func::Exp => x.exp(),
        Func::Ln => x.ln(),
    }
}

impl Nodes {
    /// Evaluate `e`, looking symbols up in `env` (`pi` defaults to π).
    pub fn eval<D: Scalar>(&self, e: Id, env: &dyn Fn(&str) -> Option<D>) -> Result<D, EvalError> {
        let tape = Tape::new(self, &[e]);
        let mut vals = Vec::with_capacity(tape.inputs().len());
        for name in tape.inputs() {
            vals.push(env(name).ok_or_else(|| EvalError::Unbound(name.clone()))?);
        }
        Ok(tape.eval(&vals)?[0])
    }
}
