//! Register programs: a [`Tape`] lowered for fast evaluation in every scalar
//! the planner uses (`f64`, `Dual64`, `HyperDual64`, nested duals).
//!
//! The lowering, done once per model (and again when a parameter changes):
//!
//! * **parameters are constants**, and every subexpression of numbers and
//!   parameters only is folded into one `f64` (the mass matrix of a compass is
//!   then a handful of ops);
//! * **operands may be `f64` constants**: `x * c` and `x + c` scale or shift a
//!   dual number instead of multiplying two duals, one of them all zeros;
//! * **negation is lazy**: `a + (-1)·b·c` becomes `a − b·c` (a `Neg` is emitted
//!   only where a negated value is used as is);
//! * **`sin` and `cos` of one argument are one `sin_cos`**;
//! * n-ary sums and products become chains of binary ops, dead ops are removed;
//! * **registers are reused** once the value in them is dead (the file holds the
//!   most values live at once, not one register per instruction).
//!
//! Evaluation is one pass over a flat instruction list into one register
//! file (on the stack up to [`STACK`] registers, else one allocation per
//! call); the inputs are read from the caller's slices (`q`, `q̇`, `q̈`, the
//! flat output's derivatives), not copied.
//!
//! Every rewrite is exact in IEEE arithmetic for the real part and for every
//! derivative part (`(−a)·b = −(a·b)`, `a + (−b) = a − b`, `x·D(c) = x·c`
//! where `D(c)` has zero derivative parts) except for the sign of a zero and
//! for the folding of constants, which rounds like `f64` instead of like the
//! real part of a dual (`powi`, `powf`); results agree with
//! [`Tape::eval`] to the last bits (a test checks ≤ 1e-12 relative on every
//! model file).

use crate::expr::{Func, Op, Tape};
use crate::runtime::Scalar;
use std::collections::HashMap;

/// Where a tape input's value comes from when the program is lowered.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Input {
    /// Read at run time: `inputs[src][idx]`.
    Run {
        /// Which input slice.
        src: u32,
        /// Index within it.
        idx: u32,
    },
    /// A value fixed at lowering (a parameter).
    Value(f64),
}

/// One instruction; each pushes one register (`SinCos` two: sin, then cos).
/// Operands are register indices.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Ins {
    Load(u32, u32),
    Const(f64),
    Add(u32, u32),
    AddC(u32, f64),
    Sub(u32, u32),
    /// `c − x`.
    RSubC(u32, f64),
    Mul(u32, u32),
    MulC(u32, f64),
    Neg(u32),
    Sq(u32),
    Powi(u32, i32),
    Powf(u32, f64),
    Pow(u32, u32),
    SinCos(u32),
    Func(Func, u32),
    /// `c + Σ ±r`, left to right, over `args[start..start + len]` (the top bit
    /// of an argument negates it).
    Sum(u32, u16, f64),
    /// `Π r` over `args[start..start + len]`, two or more registers.
    Prod(u32, u16),
    /// `(Π r) · c`, one or more registers.
    ProdC(u32, u16, f64),
}

/// The top bit of a [`Ins::Sum`] argument: subtract it.
const NEG: u32 = 1 << 31;

impl Ins {
    fn operands(&self) -> [Option<u32>; 2] {
        use Ins::*;
        match *self {
            Load(..) | Const(_) => [None, None],
            Add(a, b) | Sub(a, b) | Mul(a, b) | Pow(a, b) => [Some(a), Some(b)],
            AddC(a, _)
            | RSubC(a, _)
            | MulC(a, _)
            | Neg(a)
            | Sq(a)
            | Powi(a, _)
            | Powf(a, _)
            | SinCos(a)
            | Func(_, a) => [Some(a), None],
            Sum(..) | Prod(..) | ProdC(..) => [None, None],
        }
    }

    fn operands_mut(&mut self) -> [Option<&mut u32>; 2] {
        use Ins::*;
        match self {
            Load(..) | Const(_) => [None, None],
            Add(a, b) | Sub(a, b) | Mul(a, b) | Pow(a, b) => [Some(a), Some(b)],
            AddC(a, _)
            | RSubC(a, _)
            | MulC(a, _)
            | Neg(a)
            | Sq(a)
            | Powi(a, _)
            | Powf(a, _)
            | SinCos(a)
            | Func(_, a) => [Some(a), None],
            Sum(..) | Prod(..) | ProdC(..) => [None, None],
        }
    }

    /// The argument range of an n-ary instruction.
    fn args(&self) -> Option<std::ops::Range<usize>> {
        match *self {
            Ins::Sum(st, n, _) | Ins::Prod(st, n) | Ins::ProdC(st, n, _) => {
                Some(st as usize..st as usize + n as usize)
            }
            _ => None,
        }
    }

    fn width(&self) -> u32 {
        if matches!(self, Ins::SinCos(_)) { 2 } else { 1 }
    }
}

/// An output: a register or a folded constant.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Out {
    Reg(u32),
    Const(f64),
}

/// A value during lowering.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Val {
    Const(f64),
    Reg(u32),
    /// The negation of a register, not yet emitted.
    Neg(u32),
}

/// A lowered tape (see the module documentation).
#[derive(Clone, Debug, Default)]
pub struct Program {
    code: Vec<Ins>,
    /// The register(s) each instruction writes (`SinCos`: sin, cos).
    dst: Vec<[u32; 2]>,
    args: Vec<u32>,
    regs: usize,
    outputs: Vec<Out>,
}

struct Lower {
    code: Vec<Ins>,
    args: Vec<u32>,
    regs: u32,
    negated: HashMap<u32, u32>,
}

impl Lower {
    fn emit(&mut self, i: Ins) -> u32 {
        let r = self.regs;
        self.regs += i.width();
        self.code.push(i);
        r
    }

    /// `v` in a register.
    fn reg(&mut self, v: Val) -> u32 {
        match v {
            Val::Reg(r) => r,
            Val::Const(c) => self.emit(Ins::Const(c)),
            Val::Neg(r) => match self.negated.get(&r) {
                Some(&n) => n,
                None => {
                    let n = self.emit(Ins::Neg(r));
                    self.negated.insert(r, n);
                    n
                }
            },
        }
    }

    fn add(&mut self, a: Val, b: Val) -> Val {
        use Val::*;
        match (a, b) {
            (Const(x), Const(y)) => Const(x + y),
            (Reg(r), Const(c)) | (Const(c), Reg(r)) => Reg(self.emit(Ins::AddC(r, c))),
            (Neg(r), Const(c)) | (Const(c), Neg(r)) => Reg(self.emit(Ins::RSubC(r, c))),
            (Reg(x), Reg(y)) => Reg(self.emit(Ins::Add(x, y))),
            (Reg(x), Neg(y)) | (Neg(y), Reg(x)) => Reg(self.emit(Ins::Sub(x, y))),
            (Neg(x), Neg(y)) => Neg(self.emit(Ins::Add(x, y))),
        }
    }

    fn mul(&mut self, a: Val, b: Val) -> Val {
        use Val::*;
        match (a, b) {
            (Const(x), Const(y)) => Const(x * y),
            (Reg(r), Const(c)) | (Const(c), Reg(r)) => self.scale(r, c),
            (Neg(r), Const(c)) | (Const(c), Neg(r)) => self.scale(r, -c),
            (Reg(x), Reg(y)) | (Neg(x), Neg(y)) => Reg(self.emit(Ins::Mul(x, y))),
            (Reg(x), Neg(y)) | (Neg(x), Reg(y)) => Neg(self.emit(Ins::Mul(x, y))),
        }
    }

    /// A sum, left to right as written (a constant only leading: otherwise
    /// binary ops, which keep the order).
    fn sum(&mut self, terms: &[Val]) -> Val {
        let lead = terms
            .iter()
            .take_while(|t| matches!(t, Val::Const(_)))
            .count();
        let rest = &terms[lead..];
        let interleaved = rest.iter().any(|t| matches!(t, Val::Const(_)));
        if interleaved || rest.len() <= 2 {
            let mut acc = terms[0];
            for &t in &terms[1..] {
                acc = self.add(acc, t);
            }
            return acc;
        }
        let c0 = terms[..lead]
            .iter()
            .fold(None, |acc: Option<f64>, t| match t {
                Val::Const(c) => Some(acc.map_or(*c, |a| a + c)),
                _ => acc,
            });
        let start = self.args.len() as u32;
        for t in rest {
            self.args.push(match *t {
                Val::Reg(r) => r,
                Val::Neg(r) => r | NEG,
                Val::Const(_) => unreachable!(),
            });
        }
        // With no constant the first term is added to 0 (exact up to the sign of a zero).
        Val::Reg(self.emit(Ins::Sum(start, rest.len() as u16, c0.unwrap_or(0.0))))
    }

    /// A product: the registers left to right, then the product of the
    /// constants (and signs) once.
    fn prod(&mut self, terms: &[Val]) -> Val {
        let mut c = 1.0;
        let mut regs = Vec::with_capacity(terms.len());
        for t in terms {
            match *t {
                Val::Const(k) => c *= k,
                Val::Reg(r) => regs.push(r),
                Val::Neg(r) => {
                    c = -c;
                    regs.push(r)
                }
            }
        }
        match regs.len() {
            0 => Val::Const(c),
            1 => self.scale(regs[0], c),
            2 if c == 1.0 => Val::Reg(self.emit(Ins::Mul(regs[0], regs[1]))),
            n => {
                // A sign goes into the constant (`(−a)·b = a·(−b)`), so that the
                // sums it feeds rarely subtract (a data-dependent branch).
                let start = self.args.len() as u32;
                self.args.extend(&regs);
                if c == 1.0 {
                    Val::Reg(self.emit(Ins::Prod(start, n as u16)))
                } else {
                    Val::Reg(self.emit(Ins::ProdC(start, n as u16, c)))
                }
            }
        }
    }

    fn scale(&mut self, r: u32, c: f64) -> Val {
        if c == 1.0 {
            Val::Reg(r)
        } else if c == -1.0 {
            Val::Neg(r)
        } else {
            Val::Reg(self.emit(Ins::MulC(r, c)))
        }
    }
}

impl Program {
    /// Lower `tape`; `input(i)` says where tape input `i` comes from.
    pub fn new(tape: &Tape, input: &dyn Fn(usize) -> Input) -> Program {
        let ops = tape.ops();
        // Arguments that have both a sine and a cosine.
        let mut trig = vec![(false, false); ops.len()];
        for op in ops {
            match *op {
                Op::Func(Func::Sin, a) => trig[a as usize].0 = true,
                Op::Func(Func::Cos, a) => trig[a as usize].1 = true,
                _ => {}
            }
        }
        let mut sincos: HashMap<u32, u32> = HashMap::new();
        let mut l = Lower {
            code: Vec::with_capacity(ops.len()),
            args: Vec::new(),
            regs: 0,
            negated: HashMap::new(),
        };
        let mut val: Vec<Val> = Vec::with_capacity(ops.len());
        for op in ops {
            let v = match *op {
                Op::Input(i) => match input(i as usize) {
                    Input::Value(c) => Val::Const(c),
                    Input::Run { src, idx } => Val::Reg(l.emit(Ins::Load(src, idx))),
                },
                Op::Const(c) => Val::Const(c),
                Op::Add2(x, y) => l.add(val[x as usize], val[y as usize]),
                Op::Mul2(x, y) => l.mul(val[x as usize], val[y as usize]),
                Op::Add(st, n) => {
                    let terms: Vec<Val> =
                        tape.args(st, n).iter().map(|&a| val[a as usize]).collect();
                    l.sum(&terms)
                }
                Op::Mul(st, n) => {
                    let terms: Vec<Val> =
                        tape.args(st, n).iter().map(|&a| val[a as usize]).collect();
                    l.prod(&terms)
                }
                Op::Powi(a, k) => match val[a as usize] {
                    Val::Const(c) => Val::Const(c.powi(k)),
                    x => match k {
                        0 => Val::Const(1.0),
                        1 => x,
                        2 => {
                            // (−x)² = x².
                            let r = match x {
                                Val::Neg(r) | Val::Reg(r) => r,
                                Val::Const(_) => unreachable!(),
                            };
                            Val::Reg(l.emit(Ins::Sq(r)))
                        }
                        _ => {
                            let r = l.reg(x);
                            Val::Reg(l.emit(Ins::Powi(r, k)))
                        }
                    },
                },
                Op::Powf(a, p) => match val[a as usize] {
                    Val::Const(c) => Val::Const(c.powf(p)),
                    x => {
                        let r = l.reg(x);
                        Val::Reg(l.emit(Ins::Powf(r, p)))
                    }
                },
                Op::Pow(a, b) => match (val[a as usize], val[b as usize]) {
                    (Val::Const(x), Val::Const(y)) => Val::Const(x.powf(y)),
                    (x, y) => {
                        let (x, y) = (l.reg(x), l.reg(y));
                        Val::Reg(l.emit(Ins::Pow(x, y)))
                    }
                },
                Op::Func(f, a) => match val[a as usize] {
                    Val::Const(c) => Val::Const(apply(f, c)),
                    x => {
                        let r = l.reg(x);
                        match f {
                            Func::Sin | Func::Cos if trig[a as usize] == (true, true) => {
                                let s = *sincos.entry(a).or_insert_with(|| l.emit(Ins::SinCos(r)));
                                Val::Reg(if f == Func::Sin { s } else { s + 1 })
                            }
                            _ => Val::Reg(l.emit(Ins::Func(f, r))),
                        }
                    }
                },
            };
            val.push(v);
        }
        let outputs: Vec<Out> = tape
            .outputs()
            .iter()
            .map(|&o| match val[o as usize] {
                Val::Const(c) => Out::Const(c),
                v => Out::Reg(l.reg(v)),
            })
            .collect();
        Program::compact(l.code, l.args, outputs)
    }

    /// Drop the instructions no output needs and renumber the registers.
    fn compact(code: Vec<Ins>, mut args: Vec<u32>, mut outputs: Vec<Out>) -> Program {
        // Register of the first value of each instruction.
        let mut first = Vec::with_capacity(code.len());
        let mut owner = Vec::new(); // register -> instruction
        for (k, i) in code.iter().enumerate() {
            first.push(owner.len() as u32);
            for _ in 0..i.width() {
                owner.push(k);
            }
        }
        let mut live = vec![false; code.len()];
        for o in &outputs {
            if let Out::Reg(r) = o {
                live[owner[*r as usize]] = true;
            }
        }
        for k in (0..code.len()).rev() {
            if live[k] {
                for r in code[k].operands().into_iter().flatten() {
                    live[owner[r as usize]] = true;
                }
                for &a in &args[code[k].args().unwrap_or(0..0)] {
                    live[owner[(a & !NEG) as usize]] = true;
                }
            }
        }
        let mut new_first = vec![0u32; code.len()];
        let mut kept = Vec::with_capacity(code.len());
        let mut regs = 0u32;
        for (k, mut i) in code.into_iter().enumerate() {
            if !live[k] {
                continue;
            }
            for r in i.operands_mut().into_iter().flatten() {
                let o = owner[*r as usize];
                *r = new_first[o] + (*r - first[o]);
            }
            for a in &mut args[i.args().unwrap_or(0..0)] {
                let (r, sign) = (*a & !NEG, *a & NEG);
                let o = owner[r as usize];
                *a = (new_first[o] + (r - first[o])) | sign;
            }
            new_first[k] = regs;
            regs += i.width();
            kept.push(i);
        }
        for o in &mut outputs {
            if let Out::Reg(r) = o {
                let k = owner[*r as usize];
                *r = new_first[k] + (*r - first[k]);
            }
        }
        let (dst, regs) = allocate(&mut kept, &mut args, &mut outputs);
        Program {
            code: kept,
            dst,
            args,
            regs,
            outputs,
        }
    }

    /// Size of the register file (the most values live at once).
    #[cfg(test)]
    pub fn registers(&self) -> usize {
        self.regs
    }

    /// Number of instructions.
    #[cfg(test)]
    pub fn len(&self) -> usize {
        self.code.len()
    }

    /// Evaluate, appending the outputs to `out`; `inputs[src][idx]` are the
    /// run-time inputs named by [`Input::Run`] (indices out of range panic).
    pub fn run<D: Scalar>(&self, inputs: &[&[D]], out: &mut Vec<D>) {
        self.with_regs(inputs, |r| {
            out.extend(self.outputs.iter().map(|o| output(r, o)));
        })
    }

    /// Evaluate the first `N` outputs into an array (no allocation for a
    /// program of at most [`STACK`] registers).
    pub fn eval_array<D: Scalar, const N: usize>(&self, inputs: &[&[D]]) -> [D; N] {
        self.with_regs(inputs, |r| {
            std::array::from_fn(|k| output(r, &self.outputs[k]))
        })
    }

    /// Run the program in a register file on the stack (small programs) or
    /// on the heap, then `f` on the registers.
    ///
    /// The file is sized to the program in steps (16, 32, 64, [`STACK`]): it is
    /// zeroed on every call, and for a short program in a wide scalar (a
    /// compass's contact point in `Dual<HyperDual64>`, 64 bytes a register)
    /// zeroing the largest file cost as much as the program.
    fn with_regs<D: Scalar, R>(&self, inputs: &[&[D]], f: impl FnOnce(&[D]) -> R) -> R {
        match self.regs {
            0..=16 => self.on_stack::<D, R, 16>(inputs, f),
            17..=32 => self.on_stack::<D, R, 32>(inputs, f),
            33..=64 => self.on_stack::<D, R, 64>(inputs, f),
            65..=STACK => self.on_stack::<D, R, STACK>(inputs, f),
            _ => {
                let mut r = vec![D::from(0.0); self.regs];
                self.exec(inputs, &mut r);
                f(&r)
            }
        }
    }

    /// [`Self::with_regs`] in a stack file of `N ≥ self.regs` registers.
    fn on_stack<D: Scalar, R, const N: usize>(
        &self,
        inputs: &[&[D]],
        f: impl FnOnce(&[D]) -> R,
    ) -> R {
        let mut r = [D::from(0.0); N];
        self.exec(inputs, &mut r);
        f(&r)
    }

    fn exec<D: Scalar>(&self, inputs: &[&[D]], r: &mut [D]) {
        for (ins, &[d, d2]) in self.code.iter().zip(&self.dst) {
            let v = match *ins {
                Ins::Load(s, i) => inputs[s as usize][i as usize],
                Ins::Const(c) => D::from(c),
                Ins::Add(a, b) => r[a as usize] + r[b as usize],
                Ins::AddC(a, c) => r[a as usize] + c,
                Ins::Sub(a, b) => r[a as usize] - r[b as usize],
                Ins::RSubC(a, c) => -r[a as usize] + c,
                Ins::Mul(a, b) => r[a as usize] * r[b as usize],
                Ins::MulC(a, c) => r[a as usize] * c,
                Ins::Neg(a) => -r[a as usize],
                Ins::Sq(a) => {
                    let x = r[a as usize];
                    x * x
                }
                Ins::Powi(a, k) => {
                    let x = r[a as usize];
                    // Literal exponents let the common cases inline.
                    match k {
                        -1 => x.powi(-1),
                        -2 => x.powi(-2),
                        3 => x.powi(3),
                        4 => x.powi(4),
                        _ => x.powi(k),
                    }
                }
                Ins::Powf(a, p) => r[a as usize].powf(p),
                Ins::Pow(a, b) => r[a as usize].powd(r[b as usize]),
                Ins::SinCos(a) => {
                    let (s, c) = r[a as usize].sin_cos();
                    r[d2 as usize] = c;
                    s
                }
                Ins::Func(f, a) => apply(f, r[a as usize]),
                Ins::Sum(st, n, c) => {
                    let a = &self.args[st as usize..st as usize + n as usize];
                    let term = |x: u32| {
                        let v = r[(x & !NEG) as usize];
                        if x & NEG != 0 { -v } else { v }
                    };
                    let mut acc = term(a[0]) + c;
                    for &x in &a[1..] {
                        let v = r[(x & !NEG) as usize];
                        if x & NEG != 0 {
                            acc -= v;
                        } else {
                            acc += v;
                        }
                    }
                    acc
                }
                Ins::Prod(st, n) => self.prod(r, st, n),
                Ins::ProdC(st, n, c) => self.prod(r, st, n) * c,
            };
            r[d as usize] = v;
        }
    }

    #[inline(always)]
    fn prod<D: Scalar>(&self, r: &[D], st: u32, n: u16) -> D {
        let a = &self.args[st as usize..st as usize + n as usize];
        let mut acc = r[a[0] as usize];
        for &x in &a[1..] {
            acc *= r[x as usize];
        }
        acc
    }

    /// Evaluate into a new vector.
    pub fn eval<D: Scalar>(&self, inputs: &[&[D]]) -> Vec<D> {
        let mut out = Vec::with_capacity(self.outputs.len());
        self.run(inputs, &mut out);
        out
    }
}

/// Programs of at most this many registers run in a register file on the stack.
pub const STACK: usize = 128;

/// Registers for straight-line code: value `v` (the sequential numbering,
/// one per instruction, two for `SinCos`) gets a register that is free when
/// it is defined, and its register is free again after the last instruction
/// that reads it (outputs stay to the end). Operands and destinations are
/// rewritten; returns each instruction's destination(s) and the file size,
/// the most values live at once. An instruction reads all its operands
/// before it writes, so a destination may reuse a register its operands
/// free; `SinCos`'s two destinations are distinct.
fn allocate(code: &mut [Ins], args: &mut [u32], outputs: &mut [Out]) -> (Vec<[u32; 2]>, usize) {
    let mut first = Vec::with_capacity(code.len());
    let mut n_vals = 0usize;
    for i in code.iter() {
        first.push(n_vals);
        n_vals += i.width() as usize;
    }
    // The last instruction reading each value (its own, if none does).
    let mut last = vec![0usize; n_vals];
    let operand_values = |i: &Ins, args: &[u32]| -> Vec<usize> {
        let mut v: Vec<usize> = i
            .operands()
            .into_iter()
            .flatten()
            .map(|r| r as usize)
            .collect();
        v.extend(
            args[i.args().unwrap_or(0..0)]
                .iter()
                .map(|&a| (a & !NEG) as usize),
        );
        v.sort_unstable();
        v.dedup();
        v
    };
    let reads: Vec<Vec<usize>> = code.iter().map(|i| operand_values(i, args)).collect();
    for (k, i) in code.iter().enumerate() {
        for w in 0..i.width() as usize {
            last[first[k] + w] = k;
        }
        for &v in &reads[k] {
            last[v] = k;
        }
    }
    for o in outputs.iter() {
        if let Out::Reg(r) = o {
            last[*r as usize] = usize::MAX;
        }
    }
    let mut reg = vec![u32::MAX; n_vals];
    let mut free: Vec<u32> = Vec::new();
    let mut size = 0u32;
    let mut dst = Vec::with_capacity(code.len());
    for k in 0..code.len() {
        let i = &mut code[k];
        for r in i.operands_mut().into_iter().flatten() {
            *r = reg[*r as usize];
        }
        for a in &mut args[i.args().unwrap_or(0..0)] {
            *a = reg[(*a & !NEG) as usize] | (*a & NEG);
        }
        for &v in &reads[k] {
            if last[v] == k {
                free.push(reg[v]);
            }
        }
        let mut d = [0u32; 2];
        for w in 0..i.width() as usize {
            let r = free.pop().unwrap_or_else(|| {
                size += 1;
                size - 1
            });
            reg[first[k] + w] = r;
            d[w] = r;
        }
        // A value nobody reads (the unused half of a `SinCos`) is dead at once.
        for w in 0..i.width() as usize {
            if last[first[k] + w] == k {
                free.push(d[w]);
            }
        }
        dst.push(d);
    }
    for o in outputs.iter_mut() {
        if let Out::Reg(r) = o {
            *r = reg[*r as usize];
        }
    }
    (dst, size as usize)
}

fn output<D: Scalar>(r: &[D], o: &Out) -> D {
    match *o {
        Out::Reg(i) => r[i as usize],
        Out::Const(c) => D::from(c),
    }
}

/// An elementary function in any scalar (as [`Tape::eval`] applies it).
fn apply<D: Scalar>(f: Func, x: D) -> D {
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
