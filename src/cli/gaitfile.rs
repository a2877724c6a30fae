//! Gait files as every command reads them: a `stageK.json` of `flatwalk plan`
//! (any model, any transcription) gives its [`GaitRecord`], and the model it
//! names is loaded again — a built-in name compiled, a file interpreted after
//! its sha256 is compared with the record's — with the record's parameter
//! values, checked by the model's own rules and the mass-matrix check. A flat
//! stage file of schema 1 (biped2 only, before the `gait` object) is still
//! read, through [`walker::load_stage`].

use super::CliError;
use super::params::Source;
use super::walker::{self, Loaded};
use model_dsl::runtime::Model;
use planner::{GaitRecord, ModelRef, ModelSource, TrajectoryData};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::Path;

/// sha256 of a model text, hex.
pub fn sha256(text: &str) -> String {
    Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The record's reference to `model`, loaded from `source` with text `src`.
pub fn model_ref<M: Model>(model: &M, source: ModelSource, src: &Source) -> ModelRef {
    ModelRef {
        name: model.name().to_string(),
        source,
        sha256: sha256(&src.text),
        parameters: model.parameters().into_iter().collect::<BTreeMap<_, _>>(),
    }
}

/// A gait read from a file, with its model loaded.
pub struct LoadedGait {
    /// The stage label (`4`, `c1`, …).
    pub stage: String,
    /// The trajectory.
    pub data: TrajectoryData,
    /// The whole record (`None` for a schema-1 flat file).
    pub record: Option<GaitRecord>,
    /// The model with the gait's parameters.
    pub model: Loaded,
}

/// Read a gait file and load its model.
pub fn load(path: &Path) -> Result<LoadedGait, CliError> {
    let at = |e: &dyn std::fmt::Display| CliError::Failed(format!("{}: {e}", path.display()));
    let text = super::input::read_text(path, "stage result", super::input::MAX_STAGE_BYTES)?;
    let doc: serde_json::Value = serde_json::from_str(&text).map_err(|e| at(&e))?;
    if doc.get("gait").is_none() && doc.get("settings").is_some() {
        let (g, m) = walker::load_stage(path)?;
        return Ok(LoadedGait {
            stage: g.stage.to_string(),
            data: g.data(),
            record: None,
            model: Loaded::Biped2(m),
        });
    }
    let rec = GaitRecord::from_json(&text).map_err(|e| at(&e))?;
    let (mut model, src) = match &rec.model.source {
        ModelSource::Builtin { name } => {
            let l = walker::builtin(name).ok_or_else(|| {
                at(&format!(
                    "`gait.model.source`: `{name}` is not a built-in model ({})",
                    walker::EMBEDDED
                ))
            })?;
            let src = Source::embedded(name)
                .ok_or_else(|| at(&format!("no source for the built-in model `{name}`")))?;
            (l, src)
        }
        ModelSource::File { path: file } => {
            let p = Path::new(file);
            let src = Source::file(p).map_err(|e| {
                at(&format!(
                    "the gait's model file `{file}` cannot be read ({e}); run from the folder \
                     `plan` ran in, or plan again"
                ))
            })?;
            let m = model_dsl::Interpreted::from_file(p).map_err(|e| at(&e))?;
            (Loaded::File(Box::new(m)), src)
        }
    };
    let now = sha256(&src.text);
    if now != rec.model.sha256 {
        return Err(at(&format!(
            "the model `{}` changed since this gait was planned (sha256 {} then, {} now); \
             plan it again",
            src.file,
            short(&rec.model.sha256),
            short(&now)
        )));
    }
    let params: Vec<(String, f64)> = rec
        .model
        .parameters
        .iter()
        .map(|(k, v)| (k.clone(), *v))
        .collect();
    crate::with_model!(&mut model, m => {
        if m.name() != rec.model.name {
            return Err(at(&format!(
                "`gait.model.name` is `{}`, but its source declares `{}`",
                rec.model.name,
                m.name()
            )));
        }
        let defaults = m.parameters();
        for (k, _) in &params {
            if !defaults.iter().any(|(d, _)| d == k) {
                return Err(at(&format!(
                    "`gait.model.parameters.{k}`: model `{}` has no parameter `{k}`",
                    m.name()
                )));
            }
        }
        let changed = super::params::changed(&params, &defaults);
        src.check(&changed)
            .map_err(|e| at(&format!("`gait.model.parameters`: {e}")))?;
        for (k, v) in &params {
            m.set_parameter(k, *v).map_err(|e| at(&e))?;
        }
        model_dsl::derive::regular::check_model(&*m)
            .map_err(|e| at(&format!("`gait.model.parameters`: {e}")))?;
        rec.trajectory
            .layout(m.dof(), m.inputs().len())
            .map_err(|e| at(&e))?;
    });
    Ok(LoadedGait {
        stage: rec.stage.clone(),
        data: rec.trajectory.clone(),
        record: Some(rec),
        model,
    })
}

impl LoadedGait {
    /// One line on what the gait is (printed to stderr by the commands that take it).
    pub fn describe(&self) -> String {
        match &self.record {
            None => format!(
                "gait: stage {} of biped2 (flat; a schema-1 file: no verification recorded)",
                self.stage
            ),
            Some(r) => format!(
                "gait: stage {} of `{}` ({}; {}; T = {:.6}, step length {:.6})",
                r.stage,
                r.model.name,
                r.trajectory.kind(),
                if r.verified {
                    "verified".to_string()
                } else {
                    format!("NOT verified: {} failed check(s)", r.failures.len())
                },
                r.period,
                r.step_length
            ),
        }
    }
}

fn short(h: &str) -> &str {
    &h[..h.len().min(12)]
}
