//! A planned gait read back from a planner stage result (`stageK.json` of
//! `flatwalk plan`): its settings (trajectory basis, ε) and its decision vector,
//! decoded on the model into the flat-output trajectory `y_d(t)` over one step.

use model_dsl::runtime::{Model, ModelError, Scalar};
use planner::gait::{self, Basis, Trajectory};
use planner::report::{spline_variable_names, variable_names};
use planner::{BasisKind, PlanSettings};
use serde::Serialize;

/// Why a stage file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum GaitError {
    /// Not JSON, or not a stage result.
    #[error("{0}")]
    Format(String),
    /// The model rejected the planned state.
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// The planner's decision vector with the settings that give it meaning.
#[derive(Clone, Debug, Serialize)]
pub struct PlannedGait {
    /// Stage index (from the file).
    pub stage: usize,
    /// Plan settings (basis, number of terms, ε).
    pub settings: PlanSettings,
    /// Decision vector (layout of `planner::gait`).
    pub x: Vec<f64>,
}

impl PlannedGait {
    /// Parse a `stageK.json` written by `flatwalk plan`: `settings` and `variables`
    /// (decision variables by name) are required, and `settings` must pass
    /// [`PlanSettings::validate`] (the same caps as a config file).
    pub fn from_json(text: &str) -> Result<Self, GaitError> {
        let doc: serde_json::Value =
            serde_json::from_str(text).map_err(|e| GaitError::Format(format!("not JSON: {e}")))?;
        let raw = doc
            .get("settings")
            .ok_or_else(|| GaitError::Format("no `settings` object (not a stage file)".into()))?;
        // A stage file of a flatwalk before the nested settings tables.
        if let Some((old, new)) = planner::settings::MOVED
            .iter()
            .find(|(old, _)| raw.get(old).is_some_and(|v| !v.is_object()))
        {
            return Err(GaitError::Format(format!(
                "`settings` has the old flat layout (`{old}` is now `{new}`): plan it again \
                 with this flatwalk"
            )));
        }
        let settings: PlanSettings = serde_json::from_value(raw.clone())
            .map_err(|e| GaitError::Format(format!("`settings`: {e}")))?;
        // Checked as the config that made it was, before anything is built
        // from it (a basis of a million terms is refused, not built).
        settings
            .validate()
            .map_err(|e| GaitError::Format(format!("stage file `settings`: {e}")))?;
        let vars = doc
            .get("variables")
            .and_then(|v| v.as_object())
            .ok_or_else(|| GaitError::Format("no `variables` object (not a stage file)".into()))?;
        let names = match Basis::from_settings(&settings) {
            Basis::Fourier(b) => variable_names(b.len()),
            Basis::Spline(b) => spline_variable_names(b.len()),
        };
        let x = names
            .iter()
            .map(|n| {
                vars.get(n).and_then(|v| v.as_f64()).ok_or_else(|| {
                    GaitError::Format(format!("`variables.{n}` missing or not a number"))
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        // `stage` is the planner's stage name (`"final"`); an index is accepted too.
        let stage = match doc.get("stage") {
            Some(v) => match (
                v.as_u64(),
                serde_json::from_value::<planner::Stage>(v.clone()),
            ) {
                (Some(k), _) => k as usize,
                (None, Ok(s)) => s.index(),
                (None, Err(e)) => return Err(GaitError::Format(format!("`stage`: {e}"))),
            },
            None => 0,
        };
        Ok(Self { stage, settings, x })
    }

    /// The trajectory as a gait record holds it.
    pub fn data(&self) -> planner::TrajectoryData {
        planner::TrajectoryData::Flat {
            settings: Box::new(self.settings.clone()),
            x: self.x.clone(),
        }
    }

    /// The gait's basis.
    pub fn basis(&self) -> Basis {
        Basis::from_settings(&self.settings)
    }

    /// Planned step period `T`.
    pub fn period(&self) -> f64 {
        self.x[gait::PERIOD]
    }

    /// Which basis (for reports).
    pub fn basis_kind(&self) -> BasisKind {
        self.settings.basis.kind
    }

    /// The flat-output trajectory in scalar type `D` (constant coefficients).
    pub fn trajectory<M: Model, D: Scalar>(&self, model: &M) -> Result<Trajectory<D>, ModelError> {
        let x: Vec<D> = self.x.iter().map(|&v| D::from(v)).collect();
        Ok(gait::decode(model, &self.basis(), &x)?.trajectory)
    }

    /// The planned post-impact state `(q⁺, q̇⁺)` (the start of the step).
    pub fn post_impact<M: Model>(&self, model: &M) -> Result<Vec<f64>, ModelError> {
        let g = gait::decode(model, &self.basis(), &self.x)?;
        Ok(g.impact
            .q_plus
            .iter()
            .chain(&g.impact.dq_plus)
            .copied()
            .collect())
    }
}
