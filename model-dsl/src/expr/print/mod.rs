//! Printers: plain text (the model language, parseable), LaTeX and Rust,
//! as [`std::fmt::Display`] adapters.

mod latex;
mod rust;
mod text;

use super::node::{Id, Node, Rational};
use super::nodes::Nodes;
use num_traits::{One, Signed};
use std::fmt;

/// Output language of a printer.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PrintMode {
    /// The model language's infix syntax; [`super::parse_expr`] reads it back.
    #[default]
    Text,
    /// LaTeX math (`\sin q_1`, `\varepsilon`, `\dot q_1`, `\frac{…}{…}`).
    Latex,
    /// A Rust expression generic over `D: Scalar` (`x.sin()`, `D::from(0.5)`).
    Rust,
}

/// Printer settings.
#[derive(Clone, Debug, PartialEq)]
pub struct PrintOptions {
    /// Output language.
    pub mode: PrintMode,
    /// LaTeX only: symbols `NAMEk` with one of these bases stand for the
    /// k-th time derivative of `NAME` (`y1` → `\dot y`, `y3` → `y^{(3)}`).
    pub derivative_bases: Vec<String>,
    /// LaTeX only: the model's coordinates, so that `d<c>` / `dd<c>` print as
    /// `\dot{c}` / `\ddot{c}` for any coordinate name (`dth_s` → `\dot\theta_{s}`).
    pub coordinates: Vec<String>,
}

impl Default for PrintOptions {
    fn default() -> Self {
        PrintOptions {
            mode: PrintMode::Text,
            derivative_bases: vec!["y".into()],
            coordinates: Vec::new(),
        }
    }
}

impl PrintOptions {
    /// Options for a mode, other settings default.
    pub fn mode(mode: PrintMode) -> Self {
        PrintOptions {
            mode,
            ..Self::default()
        }
    }

    /// Check the settings: every derivative base is an identifier without
    /// digits (`y`, `theta`).
    pub fn validate(&self) -> Result<(), String> {
        for b in &self.derivative_bases {
            let ok = !b.is_empty() && b.chars().all(|c| c.is_ascii_alphabetic() || c == '_');
            if !ok {
                return Err(format!("derivative base `{b}` must be letters or `_` only"));
            }
        }
        Ok(())
    }
}

/// LaTeX of a symbol name with the given options (`w3` → `w_3`, `eps` →
/// `\varepsilon`, `dq1` → `\dot q_1`), as the LaTeX printer writes it.
pub fn latex_symbol(name: &str, opts: &PrintOptions) -> String {
    latex::symbol(name, opts)
}

/// Display adapter returned by [`Nodes::display`].
pub struct Printed<'a> {
    arena: &'a Nodes,
    id: Id,
    opts: PrintOptions,
}

impl Nodes {
    /// A [`fmt::Display`] adapter printing `e` in the given mode.
    pub fn display(&self, e: Id, opts: PrintOptions) -> Printed<'_> {
        Printed {
            arena: self,
            id: e,
            opts,
        }
    }

    /// `e` in the model language's infix syntax.
    pub fn to_text(&self, e: Id) -> String {
        self.display(e, PrintOptions::default()).to_string()
    }

    /// `e` as LaTeX.
    pub fn to_latex(&self, e: Id) -> String {
        self.display(e, PrintOptions::mode(PrintMode::Latex))
            .to_string()
    }

    /// `e` as a Rust expression generic over `D: Scalar`.
    pub fn to_rust_expr(&self, e: Id) -> String {
        self.display(e, PrintOptions::mode(PrintMode::Rust))
            .to_string()
    }
}

impl fmt::Display for Printed<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match self.opts.mode {
            PrintMode::Text => text::print(self.arena, self.id),
            PrintMode::Latex => latex::print(self.arena, self.id, &self.opts),
            PrintMode::Rust => rust::print(self.arena, self.id),
        };
        f.write_str(&s)
    }
}

/// A product split for printing: `sign * coeff_num * num / (coeff_den * den)`.
pub(crate) struct Fraction {
    pub negative: bool,
    pub coeff_num: Rational,
    pub coeff_den: Rational,
    /// Numerator factors.
    pub num: Vec<Id>,
    /// Denominator factors as `(base, positive exponent)`.
    pub den: Vec<(Id, Rational)>,
}

/// Split a node into a fraction; `Pow(b, -k)` with a numeric negative
/// exponent goes to the denominator.
pub(crate) fn fraction(a: &Nodes, e: Id) -> Fraction {
    let factors = match a.node(e) {
        Node::Mul(v) => v.clone(),
        _ => vec![e],
    };
    let mut c = Rational::one();
    let mut num = Vec::new();
    let mut den = Vec::new();
    for x in factors {
        match a.node(x) {
            Node::Num(r) => c *= r,
            Node::Pow(b, k) if a.as_rational(*k).is_some_and(|r| r.is_negative()) => {
                let r = -a.as_rational(*k).cloned().unwrap_or_else(Rational::one);
                den.push((*b, r));
            }
            _ => num.push(x),
        }
    }
    Fraction {
        negative: c.is_negative(),
        coeff_num: Rational::from_integer(c.numer().abs()),
        coeff_den: Rational::from_integer(c.denom().clone()),
        num,
        den,
    }
}
