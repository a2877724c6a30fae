//! The node types of the expression arena.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::ToPrimitive;
use std::fmt;

/// Exact rational numbers (arbitrary precision) used for every constant.
pub type Rational = BigRational;

/// Index of a node in an [`super::Arena`]. Children always have smaller ids
/// than their parents.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id(pub(crate) u32);

impl Id {
    /// The raw index.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// The elementary functions of the model language.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Func {
    /// Sine.
    Sin,
    /// Cosine.
    Cos,
    /// Tangent.
    Tan,
    /// Arc sine (principal branch, `[-π/2, π/2]`).
    Asin,
    /// Arc cosine (principal branch, `[0, π]`).
    Acos,
    /// Arc tangent.
    Atan,
    /// Square root.
    Sqrt,
    /// Exponential.
    Exp,
    /// Natural logarithm.
    Ln,
}

impl Func {
    /// All functions, in declaration order.
    pub const ALL: [Func; 9] = [
        Func::Sin,
        Func::Cos,
        Func::Tan,
        Func::Asin,
        Func::Acos,
        Func::Atan,
        Func::Sqrt,
        Func::Exp,
        Func::Ln,
    ];

    /// The name in the model language (`sin`, `asin`, …).
    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Asin => "asin",
            Func::Acos => "acos",
            Func::Atan => "atan",
            Func::Sqrt => "sqrt",
            Func::Exp => "exp",
            Func::Ln => "ln",
        }
    }

    /// Look a function up by its model-language name.
    pub fn from_name(name: &str) -> Option<Func> {
        Func::ALL.into_iter().find(|f| f.name() == name)
    }

    /// Evaluate on `f64`.
    pub fn apply_f64(self, x: f64) -> f64 {
        match self {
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
}

impl fmt::Display for Func {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A non-finite float constant (NaN or ±∞), stored by its bits so nodes
/// can be hashed. Finite numbers are always exact [`Rational`]s.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FloatBits(pub u64);

impl FloatBits {
    /// The value.
    pub fn value(self) -> f64 {
        f64::from_bits(self.0)
    }
}

/// One expression node. Children are [`Id`]s of nodes inserted earlier.
///
/// Canonical (simplified) expressions use only: `Num`, `Sym`, `Add` of at
/// least two terms, `Mul` of at least two factors with at most one leading
/// `Num` coefficient, `Pow(base, exponent)` and `Func`. Division is
/// `Pow(x, -k)`, subtraction a term with a negative coefficient.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// An exact rational constant.
    Num(Rational),
    /// A non-finite float constant.
    Float(FloatBits),
    /// A named symbol (coordinate, parameter, …). `pi` is the constant π.
    Sym(String),
    /// Sum of the children.
    Add(Vec<Id>),
    /// Product of the children.
    Mul(Vec<Id>),
    /// `base ^ exponent`.
    Pow(Id, Id),
    /// Function application.
    Func(Func, Id),
}

/// Build a rational from an integer.
pub fn rat_int(v: i64) -> Rational {
    Rational::from_integer(BigInt::from(v))
}

/// Exact rational of a finite `f64`, via its shortest round-trip decimal
/// (so `0.07` becomes `7/100`). `None` for NaN and infinities.
pub fn rat_from_f64(v: f64) -> Option<Rational> {
    if !v.is_finite() {
        return None;
    }
    if v == v.trunc() && v.abs() < 1e18 {
        return Some(rat_int(v as i64));
    }
    parse_decimal(&format!("{v:e}"))
}

/// Exact rational of a decimal literal such as `0.07`, `1e-3`, `2.5E4`.
pub fn parse_decimal(s: &str) -> Option<Rational> {
    let (mant, exp) = match s.find(['e', 'E']) {
        Some(i) => (&s[..i], s[i + 1..].parse::<i64>().ok()?),
        None => (s, 0),
    };
    let (neg, mant) = match mant.strip_prefix('-') {
        Some(m) => (true, m),
        None => (false, mant),
    };
    let (int, frac) = match mant.find('.') {
        Some(i) => (&mant[..i], &mant[i + 1..]),
        None => (mant, ""),
    };
    if int.is_empty() && frac.is_empty() {
        return None;
    }
    if !int.bytes().chain(frac.bytes()).all(|b| b.is_ascii_digit()) {
        return None;
    }
    let digits = format!("{int}{frac}");
    let mut n: BigInt = digits.parse().ok()?;
    if neg {
        n = -n;
    }
    let e = exp.checked_sub(frac.len() as i64)?;
    if e.abs() > 4000 {
        return None;
    }
    let ten = BigInt::from(10);
    let p = num_traits::pow(ten, e.unsigned_abs() as usize);
    Some(if e >= 0 {
        Rational::from_integer(n * p)
    } else {
        Rational::new(n, p)
    })
}

/// `f64` value of a rational (nearest; huge values saturate to ±∞).
pub fn rat_to_f64(r: &Rational) -> f64 {
    r.to_f64().unwrap_or_else(|| {
        let n = r.numer().to_f64().unwrap_or(f64::NAN);
        let d = r.denom().to_f64().unwrap_or(f64::NAN);
        n / d
    })
}

/// The rational as a small integer, if it is one.
pub fn rat_as_i64(r: &Rational) -> Option<i64> {
    if r.is_integer() {
        r.numer().to_i64()
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimal_literals_are_exact() {
        assert_eq!(
            parse_decimal("0.07"),
            Some(Rational::new(7.into(), 100.into()))
        );
        assert_eq!(
            parse_decimal("1e-3"),
            Some(Rational::new(1.into(), 1000.into()))
        );
        assert_eq!(parse_decimal("2.5E1"), Some(rat_int(25)));
        assert_eq!(rat_from_f64(0.07), parse_decimal("0.07"));
        assert_eq!(parse_decimal("."), None);
    }
}
