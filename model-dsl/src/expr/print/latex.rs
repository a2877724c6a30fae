//! LaTeX printer.

use super::text::{P_ADD, P_ATOM, P_MUL, P_POW, reading_order};
use super::{Fraction, PrintOptions, fraction};
use crate::expr::node::{Func, Id, Node, Rational};
use crate::expr::nodes::Nodes;
use num_traits::{One, Signed};

pub(super) fn print(a: &Nodes, e: Id, o: &PrintOptions) -> String {
    node(a, e, o).0
}

const GREEK: [&str; 24] = [
    "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa",
    "lambda", "mu", "nu", "xi", "pi", "rho", "sigma", "tau", "upsilon", "phi", "chi", "psi",
    "omega", "Omega",
];

/// LaTeX of a symbol name: `eps` → `\varepsilon`, `q1` → `q_1`, `dq1` →
/// `\dot q_1`, `ddq1` → `\ddot q_1`, `y3` → `y^{(3)}` (derivative bases).
pub fn symbol(name: &str, o: &PrintOptions) -> String {
    let split = name
        .find(|c: char| c.is_ascii_digit())
        .unwrap_or(name.len());
    let (base, digits) = name.split_at(split);
    let all_digits = !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit());
    if all_digits && o.derivative_bases.iter().any(|b| b == base) {
        return match digits {
            "0" => plain(base),
            "1" => format!("\\dot {}", plain(base)),
            "2" => format!("\\ddot {}", plain(base)),
            k => format!("{}^{{({k})}}", plain(base)),
        };
    }
    let dots = name.bytes().take_while(|&b| b == b'd').count();
    if (1..=3).contains(&dots) {
        let rest = &name[dots..];
        let mut ch = rest.chars();
        let simple = ch.next().is_some_and(|c| c.is_ascii_alphabetic())
            && ch.all(|c| c.is_ascii_digit())
            && GREEK.iter().all(|g| !name.starts_with(g));
        if simple {
            let acc = ["", "\\dot", "\\ddot", "\\dddot"][dots];
            return format!("{acc} {}", symbol(rest, o));
        }
    }
    // Velocities and accelerations of any coordinate name (`dth_s` → `\dot \theta_{s}`).
    for (prefix, acc) in [("dd", "\\ddot"), ("d", "\\dot")] {
        if let Some(c) = name.strip_prefix(prefix)
            && o.coordinates.iter().any(|k| k == c)
        {
            return format!("{acc} {}", symbol(c, o));
        }
    }
    if all_digits {
        return format!("{}{}", plain(base), sub(digits));
    }
    if let Some((b, s)) = name.split_once('_')
        && !b.is_empty()
        && !s.is_empty()
    {
        return format!("{}_{{{}}}", plain(b), s.replace('_', "\\_"));
    }
    plain(name)
}

fn sub(d: &str) -> String {
    if d.len() == 1 {
        format!("_{d}")
    } else {
        format!("_{{{d}}}")
    }
}

fn plain(s: &str) -> String {
    match s {
        "eps" | "epsilon" => "\\varepsilon".into(),
        "th" => "\\theta".into(),
        _ if GREEK.contains(&s) => format!("\\{s}"),
        _ if s.chars().count() == 1 => s.into(),
        _ => format!("\\mathrm{{{s}}}"),
    }
}

fn paren(s: (String, u8), min: u8) -> String {
    if s.1 < min {
        format!("\\left({}\\right)", s.0)
    } else {
        s.0
    }
}

fn rat(r: &Rational) -> (String, u8) {
    if r.is_integer() {
        (
            r.numer().to_string(),
            if r.is_negative() { P_MUL } else { P_ATOM },
        )
    } else {
        let s = format!("\\frac{{{}}}{{{}}}", r.numer().abs(), r.denom());
        if r.is_negative() {
            (format!("-{s}"), P_MUL)
        } else {
            (s, P_ATOM)
        }
    }
}

fn fname(f: Func) -> &'static str {
    match f {
        Func::Sin => "\\sin",
        Func::Cos => "\\cos",
        Func::Tan => "\\tan",
        Func::Asin => "\\arcsin",
        Func::Acos => "\\arccos",
        Func::Atan => "\\arctan",
        Func::Ln => "\\ln",
        Func::Sqrt | Func::Exp => "",
    }
}

fn func(a: &Nodes, f: Func, x: Id, pow: Option<String>, o: &PrintOptions) -> (String, u8) {
    let arg = node(a, x, o);
    match f {
        Func::Sqrt => {
            let s = format!("\\sqrt{{{}}}", arg.0);
            match pow {
                Some(p) => (format!("{s}^{{{p}}}"), P_POW),
                None => (s, P_ATOM),
            }
        }
        Func::Exp => {
            let s = format!("e^{{{}}}", arg.0);
            match pow {
                Some(p) => (format!("\\left({s}\\right)^{{{p}}}"), P_POW),
                None => (s, P_POW),
            }
        }
        _ => {
            let name = match pow {
                Some(p) => format!("{}^{{{p}}}", fname(f)),
                None => fname(f).to_string(),
            };
            let simple = matches!(a.node(x), Node::Sym(_) | Node::Num(_)) && arg.1 == P_ATOM;
            if simple {
                (format!("{name} {}", arg.0), P_POW)
            } else {
                (format!("{name}\\left({}\\right)", arg.0), P_ATOM)
            }
        }
    }
}

fn node(a: &Nodes, e: Id, o: &PrintOptions) -> (String, u8) {
    match a.node(e) {
        Node::Num(r) => rat(r),
        Node::Float(b) => (format!("{}", b.value()).replace("inf", "\\infty"), P_ATOM),
        Node::Sym(s) => (symbol(s, o), P_ATOM),
        Node::Func(f, x) => func(a, *f, *x, None, o),
        Node::Add(v) => {
            let mut s = String::new();
            for (i, &t) in reading_order(a, v).iter().enumerate() {
                let fr = fraction(a, t);
                if i == 0 {
                    s += &paren(node(a, t, o), P_ADD);
                } else if fr.negative {
                    s += " - ";
                    s += &paren(frac(a, &fr, false, o), P_MUL);
                } else {
                    s += " + ";
                    s += &paren(node(a, t, o), P_MUL);
                }
            }
            (s, P_ADD)
        }
        Node::Pow(_, k) if a.as_rational(*k).is_some_and(|r| r.is_negative()) => {
            frac(a, &fraction(a, e), true, o)
        }
        Node::Mul(_) => frac(a, &fraction(a, e), true, o),
        Node::Pow(b, k) => power(a, *b, node(a, *k, o).0, o),
    }
}

fn power(a: &Nodes, b: Id, k: String, o: &PrintOptions) -> (String, u8) {
    if let Node::Func(f, x) = a.node(b) {
        return func(a, *f, *x, Some(k), o);
    }
    let base = paren(node(a, b, o), P_ATOM);
    if base.contains('^') {
        // `y^{(3)}` or `e^{x}` as a base: braces avoid a double superscript
        return (format!("{{{base}}}^{{{k}}}"), P_POW);
    }
    (format!("{base}^{{{k}}}"), P_POW)
}

fn frac(a: &Nodes, fr: &Fraction, signed: bool, o: &PrintOptions) -> (String, u8) {
    let mut num: Vec<(String, u8)> = Vec::new();
    if !fr.coeff_num.is_one() || fr.num.is_empty() {
        num.push(rat(&fr.coeff_num));
    }
    num.extend(fr.num.iter().map(|&x| node(a, x, o)));
    let mut den: Vec<(String, u8)> = Vec::new();
    if !fr.coeff_den.is_one() {
        den.push(rat(&fr.coeff_den));
    }
    for (b, k) in &fr.den {
        if k.is_one() {
            den.push(node(a, *b, o));
        } else {
            den.push(power(a, *b, rat(k).0, o));
        }
    }
    let join = |v: Vec<(String, u8)>| {
        let n = v.len();
        v.into_iter()
            .map(|x| {
                if n > 1 {
                    paren(x, P_POW.min(P_MUL + 1))
                } else {
                    x.0
                }
            })
            .collect::<Vec<_>>()
            .join(" ")
    };
    let mut out = if den.is_empty() {
        if num.len() == 1 {
            num.pop().unwrap_or_default()
        } else {
            (join(num), P_MUL)
        }
    } else {
        (format!("\\frac{{{}}}{{{}}}", join(num), join(den)), P_ATOM)
    };
    if signed && fr.negative {
        out = (format!("-{}", paren(out, P_MUL)), P_MUL);
    }
    out
}
