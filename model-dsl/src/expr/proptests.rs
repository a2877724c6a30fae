//! Property tests over random expressions: print/parse round trip,
//! idempotence, value preservation, derivatives against finite differences
//! and num-dual, tape against eval, and a parser fuzz that must not panic.

use super::{Arena, Func, Id, Tape, parse_expr, parse_expr_at};
use num_dual::Dual64;

/// xorshift64*: deterministic, dependency-free randomness.
pub(crate) struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    pub fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    pub fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

const VARS: [&str; 3] = ["x", "y", "eps"];

/// A random expression of depth at most `d`.
pub(crate) fn random_expr(a: &mut Arena, r: &mut Rng, d: u32) -> Id {
    if d == 0 || r.below(4) == 0 {
        return match r.below(3) {
            0 => a.int(r.below(5) as i64 - 2),
            1 => a.rational(r.below(7) as i64 - 3, 1 + r.below(4) as i64),
            _ => a.sym(VARS[r.below(3) as usize]),
        };
    }
    match r.below(9) {
        0 | 1 => {
            let (x, y) = (random_expr(a, r, d - 1), random_expr(a, r, d - 1));
            a.add(x, y)
        }
        2 => {
            let (x, y) = (random_expr(a, r, d - 1), random_expr(a, r, d - 1));
            a.sub(x, y)
        }
        3 | 4 => {
            let (x, y) = (random_expr(a, r, d - 1), random_expr(a, r, d - 1));
            a.mul(x, y)
        }
        5 => {
            // divide by something that stays away from zero at our points
            let x = random_expr(a, r, d - 1);
            let y = random_expr(a, r, d - 1);
            let y2 = a.powi(y, 2);
            let two = a.int(2);
            let den = a.add(two, y2);
            a.div(x, den)
        }
        6 => {
            let x = random_expr(a, r, d - 1);
            a.powi(x, r.below(4) as i32 - 1)
        }
        _ => {
            let f = [
                Func::Sin,
                Func::Cos,
                Func::Atan,
                Func::Exp,
                Func::Sqrt,
                Func::Asin,
            ][r.below(6) as usize];
            let x = random_expr(a, r, d - 1);
            a.func(f, x)
        }
    }
}

fn point(r: &mut Rng) -> [f64; 3] {
    [
        0.1 + 0.5 * r.unit(),
        0.1 + 0.5 * r.unit(),
        0.05 + 0.2 * r.unit(),
    ]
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

#[test]
fn print_parse_round_trip_and_idempotence() {
    let mut r = Rng::new(1);
    for i in 0..1500 {
        let mut a = Arena::new();
        let e = random_expr(&mut a, &mut r, 4);
        let c = a.simplify(e);
        assert_eq!(a.simplify(c), c, "case {i}: not idempotent");
        let text = a.to_text(c);
        let back =
            parse_expr(&text, &mut a).unwrap_or_else(|err| panic!("case {i}: `{text}`: {err}"));
        let sb = a.simplify(back);
        assert_eq!(sb, c, "case {i}: `{text}` -> `{}`", a.to_text(sb));
        // raw (unsimplified) expressions round-trip by value
        let raw = a.to_text(e);
        let rb = parse_expr(&raw, &mut a).unwrap_or_else(|err| panic!("case {i}: `{raw}`: {err}"));
        assert_eq!(a.simplify(rb), c, "case {i}: raw `{raw}`");
    }
}

#[test]
fn simplify_preserves_values() {
    let mut r = Rng::new(2);
    let mut checked = 0;
    for i in 0..1500 {
        let mut a = Arena::new();
        let e = random_expr(&mut a, &mut r, 4);
        let c = a.simplify(e);
        for _ in 0..3 {
            let p = point(&mut r);
            let (u, v) = (a.eval(e, &env(p)).unwrap(), a.eval(c, &env(p)).unwrap());
            if usable(u) && usable(v) {
                assert!(
                    close(u, v, 1e-9),
                    "case {i}: {} = {u} but {} = {v}",
                    a.to_text(e),
                    a.to_text(c)
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 2000, "only {checked} finite comparisons");
}

#[test]
fn derivatives_match_finite_differences_and_dual_numbers() {
    let mut r = Rng::new(3);
    let mut checked = 0;
    for i in 0..1000 {
        let mut a = Arena::new();
        let e = random_expr(&mut a, &mut r, 3);
        let d = a.diff(e, "x");
        let p = point(&mut r);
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
            assert!(
                close(fd, sym, 1e-5),
                "case {i}: d/dx {} = {} : {sym} vs fd {fd}",
                a.to_text(e),
                a.to_text(d)
            );
            assert!(
                close(dual.eps, sym, 1e-9),
                "case {i}: dual {} vs {sym}",
                dual.eps
            );
            checked += 1;
        }
    }
    assert!(checked > 500, "only {checked} comparisons");
}

#[test]
fn tape_agrees_with_eval_and_shares_nodes() {
    let mut r = Rng::new(4);
    for _ in 0..200 {
        let mut a = Arena::new();
        let roots: Vec<Id> = (0..3).map(|_| random_expr(&mut a, &mut r, 4)).collect();
        let roots: Vec<Id> = roots.into_iter().map(|e| a.simplify(e)).collect();
        let tape = Tape::with_inputs(&a, &roots, &VARS).unwrap();
        assert!(tape.len() <= a.reachable(&roots).len());
        let p = point(&mut r);
        let vals = tape.eval(&p).unwrap();
        for (k, &e) in roots.iter().enumerate() {
            let v = a.eval(e, &env(p)).unwrap();
            assert!(
                v.to_bits() == vals[k].to_bits()
                    || close(v, vals[k], 1e-14)
                    || (v.is_nan() && vals[k].is_nan())
            );
        }
    }
}

#[test]
fn parser_fuzz_never_panics() {
    let alphabet: &[&str] = &[
        "x", "y1", "2", "0.5", "1e-3", "1e", ".", "+", "-", "*", "/", "^", "(", ")", ",", " ",
        "\n", "sin", "sqrt", "foo", "(", ";", "]", "}", "#c\n", "//", "é", "pi", "ln(", "e+", "__",
    ];
    let mut r = Rng::new(5);
    for _ in 0..20_000 {
        let n = r.below(12) as usize;
        let s: String = (0..n)
            .map(|_| alphabet[r.below(alphabet.len() as u64) as usize])
            .collect();
        let mut a = Arena::new();
        if let Ok(e) = parse_expr(&s, &mut a) {
            let c = a.simplify(e);
            let _ = a.to_text(c);
        }
        for start in 0..=s.len() {
            if let Ok((_, end)) = parse_expr_at(&s, start, &mut a) {
                assert!(end <= s.len() && end >= start);
            }
        }
    }
    // raw bytes (valid UTF-8 via lossy conversion)
    for _ in 0..5_000 {
        let bytes: Vec<u8> = (0..r.below(16)).map(|_| r.below(128) as u8).collect();
        let s = String::from_utf8_lossy(&bytes);
        let _ = parse_expr(&s, &mut Arena::new());
    }
}

#[test]
fn collect_preserves_canonical_form_and_round_trips() {
    let mut r = Rng::new(6);
    for i in 0..1000 {
        let mut a = Arena::new();
        let e = random_expr(&mut a, &mut r, 4);
        let c = a.simplify(e);
        let g = a.collect(e, &["eps"]);
        assert_eq!(a.simplify(g), c, "case {i}: {}", a.to_text(g));
        let t = a.to_text(g);
        let back = parse_expr(&t, &mut a).unwrap();
        assert_eq!(a.simplify(back), c, "case {i}: `{t}`");
    }
}

#[test]
fn trig_expansion_preserves_values() {
    let mut r = Rng::new(7);
    let mut checked = 0;
    for i in 0..1000 {
        let mut a = Arena::new();
        let e = random_expr(&mut a, &mut r, 3);
        let x = a.expand_trig(e);
        if a.is_nan(x) {
            continue;
        }
        let d = a.sub(e, x);
        assert!(a.is_identically_zero(d), "case {i}: {}", a.to_text(e));
        let p = point(&mut r);
        let (u, v) = (a.eval(e, &env(p)).unwrap(), a.eval(x, &env(p)).unwrap());
        if usable(u) && usable(v) {
            assert!(
                close(u, v, 1e-9),
                "case {i}: {} vs {}",
                a.to_text(e),
                a.to_text(x)
            );
            checked += 1;
        }
    }
    assert!(checked > 300);
}

#[test]
#[ignore = "extended search: cargo test --release -p model-dsl --lib extended -- --ignored"]
fn extended_many_seeds() {
    for seed in 100..140 {
        let mut r = Rng::new(seed);
        for i in 0..500 {
            let mut a = Arena::new();
            let e = random_expr(&mut a, &mut r, 5);
            let c = a.simplify(e);
            assert_eq!(a.simplify(c), c, "seed {seed} case {i}: not idempotent");
            let text = a.to_text(c);
            let back = parse_expr(&text, &mut a).unwrap();
            let sb = a.simplify(back);
            assert_eq!(
                sb,
                c,
                "seed {seed} case {i}: `{text}` -> `{}`",
                a.to_text(sb)
            );
            let g = a.collect(e, &["eps"]);
            assert_eq!(
                a.simplify(g),
                c,
                "seed {seed} case {i}: collect {}",
                a.to_text(g)
            );
            let p = point(&mut r);
            let (u, v) = (a.eval(e, &env(p)).unwrap(), a.eval(c, &env(p)).unwrap());
            if usable(u) && usable(v) {
                assert!(
                    close(u, v, 1e-8),
                    "seed {seed} case {i}: {} = {u} but {} = {v}",
                    a.to_text(e),
                    a.to_text(c)
                );
            }
        }
    }
}
