//! A plan's configuration file: the flat transcription's settings as
//! tables by concern (`[basis]`, `[guess]`, `[constraints]`, `[stages]`,
//! `[solver]`, `[verify]`: [`PlanSettings`]), `[collocation]` for the
//! collocation transcription, `[model]` for model parameters (`NAME = VALUE`,
//! the same as `--set NAME=VALUE`), and `transcription = "flat" | "collocation"`.
//!
//! ```
//! let c = planner::PlanConfig::from_toml(
//!     "transcription = \"collocation\"\n[model]\neps = 0.1\n[collocation]\nintervals = 16\n",
//! ).unwrap();
//! assert_eq!(c.model, vec![("eps".to_string(), 0.1)]);
//! assert_eq!(c.collocation.intervals, 16);
//! assert_eq!(c.transcription, Some(planner::Transcription::Collocation));
//! let c = planner::PlanConfig::from_toml("[stages]\ngrid = 44\n[solver]\ntol = 1e-6\n").unwrap();
//! assert_eq!((c.flat.stages.grid, c.flat.solver.tol), (44, 1e-6));
//! let e = planner::PlanConfig::from_toml("grid = 44").unwrap_err();
//! assert!(e.to_string().contains("`grid` is now `stages.grid`"), "{e}");
//! let e = planner::PlanConfig::from_toml("eps = 0.1").unwrap_err();
//! assert!(e.to_string().contains("--set eps="), "{e}");
//! ```

use crate::collocation::CollocationSettings;
use crate::settings::{PlanSettings, SettingsError};
use serde::{Deserialize, Serialize};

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

fn parse(e: impl std::fmt::Display) -> SettingsError {
    SettingsError::Parse(e.to_string())
}

impl PlanConfig {
    /// Parse and validate.
    pub fn from_toml(text: &str) -> Result<Self, SettingsError> {
        let mut table: toml::Table = toml::from_str(text).map_err(parse)?;
        let mut model = Vec::new();
        if let Some(v) = table.remove("model") {
            let t = v
                .as_table()
                .ok_or_else(|| parse("`model` must be a table of NAME = number"))?;
            for (k, v) in t {
                let x = v
                    .as_float()
                    .or_else(|| v.as_integer().map(|i| i as f64))
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| parse(format!("model.{k} must be a finite number, got {v}")))?;
                model.push((k.clone(), x));
            }
        }
        let collocation: CollocationSettings = match table.remove("collocation") {
            Some(v) => v
                .try_into()
                .map_err(|e: toml::de::Error| parse(format!("[collocation]: {e}")))?,
            None => CollocationSettings::default(),
        };
        collocation.validate()?;
        let transcription = match table.remove("transcription") {
            Some(v) => Some(v.try_into().map_err(|e: toml::de::Error| {
                parse(format!(
                    "transcription: {e} (use \"flat\" or \"collocation\")"
                ))
            })?),
            None => None,
        };
        let flat = PlanSettings::from_table(table)?;
        Ok(Self {
            flat,
            collocation,
            model,
            transcription,
        })
    }
}
