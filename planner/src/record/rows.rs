//! One verification row's verdict, the same for every transcription.

use crate::collocation::RowCheck;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A verification row: what was checked, the worst violation found
/// (`value − bound`, so `≤ tol` passes), and the verdict.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RowVerdict {
    /// Row name (`normal_force`, `ydd_bound`, …).
    pub name: String,
    /// The report's equation number, if it has one.
    pub equation: Option<String>,
    /// How it was checked (`dense`, `solution`, `simulation`).
    pub check: String,
    /// Worst violation (`±∞` and NaN written as strings).
    #[serde(serialize_with = "ser_f64", deserialize_with = "de_f64")]
    pub worst: f64,
    /// Tolerance.
    pub tol: f64,
    /// `worst ≤ tol`.
    pub passed: bool,
}

impl RowVerdict {
    /// A row from its worst violation and tolerance (NaN never passes).
    pub fn new(name: &str, equation: Option<&str>, check: &str, worst: f64, tol: f64) -> Self {
        Self {
            name: name.into(),
            equation: equation.map(Into::into),
            check: check.into(),
            worst,
            tol,
            passed: worst <= tol,
        }
    }
}

impl RowVerdict {
    /// The same row with its verdict set by a check that is not a plain
    /// `worst ≤ tol` (a strict inequality, a yes/no condition).
    pub fn passing(mut self, ok: bool) -> Self {
        self.passed = ok;
        self
    }
}

impl From<&RowCheck> for RowVerdict {
    fn from(r: &RowCheck) -> Self {
        let check = serde_json::to_value(r.check)
            .ok()
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default();
        Self {
            name: r.name.into(),
            equation: r.equation.map(Into::into),
            check,
            worst: r.worst,
            tol: r.tol,
            passed: r.passed,
        }
    }
}

fn ser_f64<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
    if v.is_finite() {
        s.serialize_f64(*v)
    } else if v.is_nan() {
        s.serialize_str("nan")
    } else if *v > 0.0 {
        s.serialize_str("inf")
    } else {
        s.serialize_str("-inf")
    }
}

fn de_f64<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Num {
        F(f64),
        S(String),
    }
    match Num::deserialize(d)? {
        Num::F(v) => Ok(v),
        Num::S(s) => match s.as_str() {
            "nan" => Ok(f64::NAN),
            "inf" => Ok(f64::INFINITY),
            "-inf" => Ok(f64::NEG_INFINITY),
            other => Err(serde::de::Error::custom(format!(
                "`{other}` is not a number (nan, inf, -inf or a finite value)"
            ))),
        },
    }
}
