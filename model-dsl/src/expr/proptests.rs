//! Property tests over random expressions (proptest, with shrinking): print/parse round
//! trip, idempotence, value preservation, derivatives against finite differences and
//! num-dual, tape against eval, and a parser fuzz that must not panic.
//!
//! Each property runs a bounded number of cases from a fixed seed, so CI is
//! reproducible; the ignored `extended_random_seeds` runs more cases from fresh seeds.
//! A failure prints the shrunk expression tree and the point.

use super::{Arena, Func, Id, Tape, parse_expr, parse_expr_at};
use num_dual::Dual64;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestCaseResult, TestRunner};
use std::cell::Cell;

const VARS: [&str; 3] = ["x", "y", "eps"];

/// An expression tree outside any arena: what proptest generates and shrinks.
#[derive(Clone, Debug)]
pub(crate) enum Tree {
    Int(i64),
    Rational(i64, i64),
    Var(usize),
    Add(Box<Tree>, Box<Tree>),
    Sub(Box<Tree>, Box<Tree>),
    Mul(Box<Tree>, Box<Tree>),
    /// `x / (2 + y²)`: a division whose denominator stays away from zero.
    Div(Box<Tree>, Box<Tree>),
    Pow(Box<Tree>, i32),
    Func(Func, Box<Tree>),
}

impl Tree {
    /// The tree built into `a`.
    pub(crate) fn build(&self, a: &mut Arena) -> Id {
        let two = |a: &mut Arena, x: &Tree, y: &Tree| (x.build(a), y.build(a));
        match self {
            Tree::Int(n) => a.int(*n),
            Tree::Rational(p, q) => a.rational(*p, *q),
            Tree::Var(i) => a.sym(VARS[*i]),
            Tree::Add(x, y) => {
                let (x, y) = two(a, x, y);
                a.add(x, y)
            }
            Tree::Sub(x, y) => {
                let (x, y) = two(a, x, y);
                a.sub(x, y)
            }
            Tree::Mul(x, y) => {
                let (x, y) = two(a, x, y);
                a.mul(x, y)
            }
            Tree::Div(x, y) => {
                let (x, y) = two(a, x, y);
                let y2 = a.powi(y, 2);
                let c = a.int(2);
                let den = a.add(c, y2);
                a.div(x, den)
            }
            Tree::Pow(x, k) => {
                let x = x.build(a);
                a.powi(x, *k)
            }
            Tree::Func(f, x) => {
                let x = x.build(a);
                a.func(*f, x)
            }
        }
    }
}

/// Random expressions of depth at most `depth` (the hand-written generator's distribution:
/// additions and products twice as likely as the other nodes).
pub(crate) fn tree(depth: u32) -> impl Strategy<Value = Tree> {
    let leaf = prop_oneof![
        (-2i64..3).prop_map(Tree::Int),
        (-3i64..4, 1i64..5).prop_map(|(p, q)| Tree::Rational(p, q)),
        (0usize..3).prop_map(Tree::Var),
    ];
    leaf.prop_recursive(depth, 64, 2, |inner| {
        let pair = || (inner.clone(), inner.clone());
        let b = Box::new;
        prop_oneof![
            2 => pair().prop_map(move |(x, y)| Tree::Add(b(x), b(y))),
            1 => pair().prop_map(move |(x, y)| Tree::Sub(b(x), b(y))),
            2 => pair().prop_map(move |(x, y)| Tree::Mul(b(x), b(y))),
            1 => pair().prop_map(move |(x, y)| Tree::Div(b(x), b(y))),
            1 => (inner.clone(), -1i32..3).prop_map(move |(x, k)| Tree::Pow(b(x), k)),
            2 => (
                prop::sample::select(vec![
                    Func::Sin,
                    Func::Cos,
                    Func::Atan,
                    Func::Exp,
                    Func::Sqrt,
                    Func::Asin
                ]),
                inner.clone()
            )
                .prop_map(move |(f, x)| Tree::Func(f, b(x))),
        ]
    })
}

/// A point `(x, y, eps)` inside the region where the generated expressions are tame.
fn point() -> impl Strategy<Value = [f64; 3]> {
    (0.1..0.6f64, 0.1..0.6f64, 0.05..0.25f64).prop_map(|(x, y, e)| [x, y, e])
}

/// Run `test` on `cases` values of `strategy` from a fixed seed; panics with the shrunk
/// counter-example.
pub(crate) fn check<S: Strategy>(
    cases: u32,
    seed: u64,
    strategy: S,
    test: impl Fn(S::Value) -> TestCaseResult,
) {
    if let Err(e) = TestRunner::new(config(cases, seed)).run(&strategy, test) {
        panic!("{e}");
    }
}

fn env(p: [f64; 3]) -> impl Fn(&str) -> Option<f64> {
    move |s| VARS.iter().position(|v| *v == s).map(|i| p[i])
}

fn close(u: f64, v: f64, tol: f64) -> bool {
    (u - v).abs() <= tol * (1.0 + u.abs().max(v.abs()))
}

fn usable(v: f64) -> bool {
    v.is_finite() && v.abs() < 1e6
}

/// Canonical form is idempotent and survives printing and parsing; so does the raw tree.
fn round_trip(t: &Tree) -> TestCaseResult {
    let mut a = Arena::new();
    let e = t.build(&mut a);
    let c = a.simplify(e);
    prop_assert_eq!(a.simplify(c), c, "not idempotent");
    let text = a.to_text(c);
    let back =
        parse_expr(&text, &mut a).map_err(|err| TestCaseError::fail(format!("`{text}`: {err}")))?;
    let sb = a.simplify(back);
    prop_assert_eq!(sb, c, "`{}` -> `{}`", text, a.to_text(sb));
    let raw = a.to_text(e);
    let rb =
        parse_expr(&raw, &mut a).map_err(|err| TestCaseError::fail(format!("`{raw}`: {err}")))?;
    prop_assert_eq!(a.simplify(rb), c, "raw `{}`", raw);
    Ok(())
}

#[test]
fn print_parse_round_trip_and_idempotence() {
    check(1000, 1, tree(4), |t| round_trip(&t));
}

#[test]
fn simplify_preserves_values() {
    let checked = Cell::new(0);
    check(
        1000,
        2,
        (tree(4), [point(), point(), point()]),
        |(t, ps)| {
            let mut a = Arena::new();
            let e = t.build(&mut a);
            let c = a.simplify(e);
            for p in ps {
                let (u, v) = (a.eval(e, &env(p)).unwrap(), a.eval(c, &env(p)).unwrap());
                if usable(u) && usable(v) {
                    prop_assert!(
                        close(u, v, 1e-9),
                        "{} = {} but {} = {}",
                        a.to_text(e),
                        u,
                        a.to_text(c),
                        v
                    );
                    checked.set(checked.get() + 1);
                }
            }
            Ok(())
        },
    );
    assert!(
        checked.get() > 1500,
        "only {} finite comparisons",
        checked.get()
    );
}

#[test]
fn derivatives_match_finite_differences_and_dual_numbers() {
    let checked = Cell::new(0);
    check(1000, 3, (tree(3), point()), |(t, p)| {
        let mut a = Arena::new();
        let e = t.build(&mut a);
        let d = a.diff(e, "x");
        let h = 1e-6;
        let f = |a: &Arena, x: f64| a.eval(e, &env([x, p[1], p[2]])).unwrap();
        let fd = (f(&a, p[0] + h) - f(&a, p[0] - h)) / (2.0 * h);
        let sym = a.eval(d, &env(p)).unwrap();
        // num-dual through the tape of the original expression
        let tape = Tape::with_inputs(&a, &[e], &VARS).unwrap();
        let dual = tape
            .eval(&[
                Dual64::new(p[0], 1.0),
                Dual64::from(p[1]),
                Dual64::from(p[2]),
            ])
            .unwrap()[0];
        if usable(fd) && usable(sym) && usable(dual.eps) && fd.abs() < 1e3 {
            prop_assert!(
                close(fd, sym, 1e-5),
                "d/dx {} = {} : {} vs fd {}",
                a.to_text(e),
                a.to_text(d),
                sym,
                fd
            );
            prop_assert!(close(dual.eps, sym, 1e-9), "dual {} vs {}", dual.eps, sym);
            checked.set(checked.get() + 1);
        }
        Ok(())
    });
    assert!(checked.get() > 500, "only {} comparisons", checked.get());
}

#[test]
fn tape_agrees_with_eval_and_shares_nodes() {
    check(
        200,
        4,
        (prop::collection::vec(tree(4), 3), point()),
        |(ts, p)| {
            let mut a = Arena::new();
            let roots: Vec<Id> = ts.iter().map(|t| t.build(&mut a)).collect();
            let roots: Vec<Id> = roots.into_iter().map(|e| a.simplify(e)).collect();
            let tape = Tape::with_inputs(&a, &roots, &VARS).unwrap();
            prop_assert!(tape.len() <= a.reachable(&roots).len());
            let vals = tape.eval(&p).unwrap();
            for (k, &e) in roots.iter().enumerate() {
                let v = a.eval(e, &env(p)).unwrap();
                prop_assert!(
                    v.to_bits() == vals[k].to_bits()
                        || close(v, vals[k], 1e-14)
                        || (v.is_nan() && vals[k].is_nan()),
                    "root {}: eval {} vs tape {}",
                    k,
                    v,
                    vals[k]
                );
            }
            Ok(())
        },
    );
}

const ALPHABET: &[&str] = &[
    "x", "y1", "2", "0.5", "1e-3", "1e", ".", "+", "-", "*", "/", "^", "(", ")", ",", " ", "\n",
    "sin", "sqrt", "foo", "(", ";", "]", "}", "#c\n", "//", "é", "pi", "ln(", "e+", "__",
];

#[test]
fn parser_fuzz_never_panics() {
    let words = prop::collection::vec(prop::sample::select(ALPHABET), 0..12);
    check(10_000, 5, words, |w| {
        let s: String = w.concat();
        let mut a = Arena::new();
        if let Ok(e) = parse_expr(&s, &mut a) {
            let c = a.simplify(e);
            let _ = a.to_text(c);
        }
        for start in 0..=s.len() {
            if let Ok((_, end)) = parse_expr_at(&s, start, &mut a) {
                prop_assert!(
                    end <= s.len() && end >= start,
                    "`{}` from {}: end {}",
                    s,
                    start,
                    end
                );
            }
        }
        Ok(())
    });
    // raw bytes (valid UTF-8 via lossy conversion)
    check(5_000, 6, prop::collection::vec(0u8..128, 0..16), |bytes| {
        let s = String::from_utf8_lossy(&bytes);
        let _ = parse_expr(&s, &mut Arena::new());
        Ok(())
    });
}

#[test]
fn collect_preserves_canonical_form_and_round_trips() {
    check(1000, 7, tree(4), |t| {
        let mut a = Arena::new();
        let e = t.build(&mut a);
        let c = a.simplify(e);
        let g = a.collect(e, &["eps"]);
        prop_assert_eq!(a.simplify(g), c, "{}", a.to_text(g));
        let text = a.to_text(g);
        let back = parse_expr(&text, &mut a).unwrap();
        prop_assert_eq!(a.simplify(back), c, "`{}`", text);
        Ok(())
    });
}

#[test]
fn trig_expansion_preserves_values() {
    let checked = Cell::new(0);
    check(1000, 8, (tree(3), point()), |(t, p)| {
        let mut a = Arena::new();
        let e = t.build(&mut a);
        let x = a.expand_trig(e);
        if a.is_nan(x) {
            return Ok(());
        }
        let d = a.sub(e, x);
        prop_assert!(a.is_identically_zero(d), "{}", a.to_text(e));
        let (u, v) = (a.eval(e, &env(p)).unwrap(), a.eval(x, &env(p)).unwrap());
        if usable(u) && usable(v) {
            prop_assert!(close(u, v, 1e-9), "{} vs {}", a.to_text(e), a.to_text(x));
            checked.set(checked.get() + 1);
        }
        Ok(())
    });
    assert!(checked.get() > 300, "only {} comparisons", checked.get());
}

#[test]
#[ignore = "extended search: cargo test --release -p model-dsl --lib extended -- --ignored"]
fn extended_random_seeds() {
    let config = Config {
        cases: 20_000,
        failure_persistence: None,
        ..Config::default()
    };
    let result = TestRunner::new(config).run(&(tree(5), point()), |(t, p)| {
        round_trip(&t)?;
        let mut a = Arena::new();
        let e = t.build(&mut a);
        let c = a.simplify(e);
        let g = a.collect(e, &["eps"]);
        prop_assert_eq!(a.simplify(g), c, "collect {}", a.to_text(g));
        let (u, v) = (a.eval(e, &env(p)).unwrap(), a.eval(c, &env(p)).unwrap());
        if usable(u) && usable(v) {
            prop_assert!(
                close(u, v, 1e-8),
                "{} = {} but {} = {}",
                a.to_text(e),
                u,
                a.to_text(c),
                v
            );
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
}

/// The runner configuration of [`check`].
fn config(cases: u32, seed: u64) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        ..Config::default()
    }
}

#[test]
fn a_false_property_fails_with_a_shrunk_counterexample() {
    // Failures are not swallowed: "no tree holds a sum" is false, and the reported
    // minimal input is one sum of two leaves.
    let result = TestRunner::new(config(500, 9)).run(&tree(4), |t| {
        prop_assert!(!matches!(t, Tree::Add(..)), "a sum");
        Ok(())
    });
    match result {
        Err(proptest::test_runner::TestError::Fail(_, Tree::Add(x, y))) => {
            let leaf = |t: &Tree| matches!(t, Tree::Int(_) | Tree::Rational(..) | Tree::Var(_));
            assert!(leaf(&x) && leaf(&y), "not shrunk: {x:?} + {y:?}");
        }
        other => panic!("expected a shrunk sum, got {other:?}"),
    }
}
