//! A plan's configuration file: the flat transcription's settings as
//! tables by concern (`[basis]`, `[guess]`, `[constraints]`, `[stages]`,
//! `[solver]`, `[verify]`: [`PlanSettings`]), `[collocation]` (with its own
//! `[collocation.guess]`, `.constraints`, `.solver`, `.verify`:
//! [`CollocationSettings`]) for the collocation transcription, `[model]` for
//! model parameters (`NAME = VALUE`, the same as `--set NAME=VALUE`), and
//! `transcription = "flat" | "collocation"`. Errors point at the line and
//! column ([`ConfigError`]).
//!
//! ```
//! let c = planner::PlanConfig::from_toml(
//!     "transcription = \"collocation\"\n[model]\neps = 0.1\n[collocation]\nintervals = 16\n\
//!      [collocation.solver]\ntol = 1e-7\n",
//! ).unwrap();
//! assert_eq!(c.model, vec![("eps".to_string(), 0.1)]);
//! assert_eq!((c.collocation.intervals, c.collocation.solver.tol), (16, 1e-7));
//! assert_eq!(c.transcription, Some(planner::Transcription::Collocation));
//! let c = planner::PlanConfig::from_toml("[stages]\ngrid = 44\n[solver]\ntol = 1e-6\n").unwrap();
//! assert_eq!((c.flat.stages.grid, c.flat.solver.tol), (44, 1e-6));
//! let e = planner::PlanConfig::from_toml("grid = 44").unwrap_err();
//! assert!(e.to_string().contains("`grid` is now `stages.grid`"), "{e}");
//! let e = planner::PlanConfig::from_toml("[collocation]\ntol = 1e-7").unwrap_err();
//! assert!(e.to_string().contains("`collocation.tol` is now `collocation.solver.tol`"), "{e}");
//! let e = planner::PlanConfig::from_toml("eps = 0.1").unwrap_err();
//! assert!(e.to_string().contains("--set eps="), "{e}");
//! ```

use crate::collocation::{COLLOCATION_MOVED, CollocationSettings};
use crate::settings::source::{self, ConfigError};
use crate::settings::{PlanSettings, SettingsError};
use serde::{Deserialize, Serialize};
use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// Which transcription plans the gait.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Transcription {
    /// The flat-output parametrisation (flat models only).
    Flat,
    /// Direct collocation (any model).
    Collocation,
}

/// Everything a config file sets.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct PlanConfig {
    /// Flat-transcription settings (the tables `[basis]` … `[verify]`).
    pub flat: PlanSettings,
    /// `[collocation]`.
    pub collocation: CollocationSettings,
    /// `[model]`: parameter overrides, in file order.
    pub model: Vec<(String, f64)>,
    /// `transcription = …` (`None`: flat when the model passes the flat check).
    pub transcription: Option<Transcription>,
}

/// A parse error at `span` of `text`.
fn parse_at(text: &str, span: std::ops::Range<usize>, message: String) -> ConfigError {
    ConfigError::at(SettingsError::Parse(message), text, Some(span))
}

/// `[model]`: `NAME = number` pairs in file order.
fn model_table(v: Spanned<DeValue<'_>>, text: &str) -> Result<Vec<(String, f64)>, ConfigError> {
    let span = v.span();
    let DeValue::Table(t) = v.into_inner() else {
        return Err(parse_at(
            text,
            span,
            "`model` must be a table of NAME = number".into(),
        ));
    };
    let mut model = Vec::new();
    for (k, v) in t {
        let at = v.span();
        let x: f64 = source::deserialize(v, text, &format!("model.{}", k.get_ref()))?;
        if !x.is_finite() {
            let m = format!("model.{} must be a finite number, got {x}", k.get_ref());
            return Err(parse_at(text, at, m));
        }
        model.push((at.start, k.get_ref().to_string(), x));
    }
    model.sort_by_key(|(start, ..)| *start);
    Ok(model.into_iter().map(|(_, k, x)| (k, x)).collect())
}

/// `[collocation]`, refusing the keys of its old flat layout.
fn collocation(v: Spanned<DeValue<'_>>, text: &str) -> Result<CollocationSettings, ConfigError> {
    if let DeValue::Table(t) = v.get_ref() {
        for (k, _) in t {
            if let Some((old, new)) = COLLOCATION_MOVED.iter().find(|(o, _)| o == k.get_ref()) {
                let e = SettingsError::Moved {
                    old: format!("collocation.{old}"),
                    new,
                };
                return Err(ConfigError::at(e, text, Some(k.span())));
            }
        }
    }
    source::deserialize(v, text, "collocation.")
}

impl PlanConfig {
    /// Parse and validate; an error points at its line and column.
    pub fn from_toml(text: &str) -> Result<Self, ConfigError> {
        let doc = source::parse(text)?;
        let span = doc.span();
        let all = doc.get_ref().clone();
        let mut flat = DeTable::new();
        let mut config = PlanConfig::default();
        let mut colloc = None;
        for (k, v) in doc.into_inner() {
            match k.get_ref().as_ref() {
                "model" => config.model = model_table(v, text)?,
                "collocation" => colloc = Some(v),
                "transcription" => {
                    let t = source::deserialize(v, text, "transcription")?;
                    config.transcription = Some(t);
                }
                _ => {
                    flat.insert(k, v);
                }
            }
        }
        if let Some(v) = colloc {
            config.collocation = collocation(v, text)?;
            config
                .collocation
                .validate()
                .map_err(|e| source::locate(e, text, &all))?;
        }
        config.flat = PlanSettings::from_document(Spanned::new(span, flat), text)?;
        Ok(config)
    }
}
