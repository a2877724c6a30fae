//! Model parameters given on the command line (`--set`, a config's `[model]`
//! table, a sweep's axes) checked by the model's own rules — finite derived
//! parameters, masses and inertias ≥ 0, a regular impact … — as its file is:
//! the model source is validated again with those values as its defaults.
//! `plan`, `sweep`, `simulate` and `limit-cycle` all check this way.

use super::CliError;
use std::path::Path;

/// A model's source and the name its errors are reported under.
pub struct Source {
    /// The file name shown in errors (`biped2.model`, a path).
    pub file: String,
    /// The model text.
    pub text: String,
}

impl Source {
    /// The source of a model file.
    pub fn file(path: &Path) -> Result<Self, CliError> {
        Ok(Self {
            file: path.display().to_string(),
            text: model_dsl::derive::read_model_file(path).map_err(CliError::Failed)?,
        })
    }

    /// The source of an embedded (compiled) model by name.
    pub fn embedded(name: &str) -> Option<Self> {
        let text = super::walker::shipped_source(name)?;
        Some(Self {
            file: format!("{name}.model"),
            text: text.to_string(),
        })
    }

    /// The model's checks with `params` as its defaults (nothing to check
    /// when `params` is empty: the file itself was checked when loaded).
    pub fn check(&self, params: &[(String, f64)]) -> Result<(), CliError> {
        if params.is_empty() {
            return Ok(());
        }
        let with = super::derive::apply_sets(&self.text, params)?;
        let shown: Vec<String> = params.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        model_dsl::model::load(&self.file, &with, &mut model_dsl::expr::Arena::new())
            .map(|_| ())
            .map_err(|e| CliError::Failed(format!("with {}: {e}", shown.join(", "))))
    }
}

/// The entries of `params` whose value differs from `defaults` (by name).
pub fn changed(params: &[(String, f64)], defaults: &[(String, f64)]) -> Vec<(String, f64)> {
    params
        .iter()
        .filter(|(k, v)| {
            defaults
                .iter()
                .find(|(d, _)| d == k)
                .is_none_or(|(_, dv)| dv.to_bits() != v.to_bits())
        })
        .cloned()
        .collect()
}
