//! What a sweep is: the model, the base settings (after `--config` and
//! `--set`), the grid and what each varied name refers to. Two runs with
//! the same [`Spec`] compute the same points; its [`Spec::id`] ties a
//! folder's points to it (resume, shards, merge).

use crate::error::SweepError;
use crate::grid::{Axis, Grid};
use crate::target::Target;
use model_dsl::runtime::Model;
use planner::PlanSettings;
use serde::{Deserialize, Serialize};

/// A sweep's definition.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Spec {
    /// Model name.
    pub model: String,
    /// Model parameters of the base point (after `--set`).
    pub parameters: Vec<(String, f64)>,
    /// Plan settings of the base point (after `--config` and `--set`).
    pub settings: PlanSettings,
    /// The `--set NAME=VALUE` arguments, in order.
    pub sets: Vec<String>,
    /// The grid.
    pub grid: Grid,
    /// What each axis's name refers to (same order as the axes).
    pub targets: Vec<Target>,
    /// The axis continuation chains run along, when it is not the last one
    /// (`None`: the last; so specs written before the choice keep their id).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub chain: Option<usize>,
    /// Plan every point by direct collocation with these settings (a model
    /// that is not flat); `None`: the flat transcription with `settings`.
    /// Only model parameters are varied then.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub collocation: Option<planner::collocation::CollocationSettings>,
    /// A flat sweep's retry: a point the flat transcription does not verify
    /// is planned again by collocation with these settings (each point's
    /// step and bounds filled in by [`crate::point::retry_settings`]) before
    /// it is reported; `None`: no retry.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub retry: Option<planner::collocation::CollocationSettings>,
}

/// FNV-1a, 64 bit (a stable fingerprint; not for security).
fn fnv1a(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

impl Spec {
    /// Build a spec from a model, base settings, `--set` arguments and axes;
    /// returns it with the base model (its parameters set). Every name is
    /// resolved and every point's settings validated here, so a bad input
    /// is one error before anything runs.
    pub fn new<M: Model + Clone>(
        model: &M,
        settings: PlanSettings,
        sets: &[String],
        axes: Vec<Axis>,
    ) -> Result<(Self, M), SweepError> {
        let grid = Grid::new(axes)?;
        let mut model = model.clone();
        let mut settings = settings;
        // A model parameter that is also a plan setting (today `eps`) starts
        // from the settings' value, as `flatwalk plan` does.
        for (name, _) in model.parameters() {
            if let Ok(Some(path)) = crate::target::setting_path(&settings, &name)
                && let Some(v) = (Target {
                    name: name.clone(),
                    model: false,
                    setting: Some(path),
                })
                .current(&model, &settings)
            {
                let _ = model.set_parameter(&name, v);
            }
        }
        for arg in sets {
            let bad = |reason: String| SweepError::Set {
                arg: arg.clone(),
                reason,
            };
            let (name, value) = arg
                .split_once('=')
                .ok_or_else(|| bad("expected NAME=VALUE".into()))?;
            let t = Target::resolve(name.trim(), &model, &settings)?;
            t.apply_text(value, &mut model, &mut settings)
                .map_err(bad)?;
        }
        let targets = grid
            .axes
            .iter()
            .map(|a| Target::resolve(&a.name, &model, &settings))
            .collect::<Result<Vec<_>, _>>()?;
        // Chains along the last model parameter by default: a neighbour's gait
        // stays nearly feasible when the dynamics change a little, while a
        // plan setting that fixes a variable (a step length) moves the start
        // off the feasible set (measured in `docs/sweep.md`).
        let last = grid.axes.len() - 1;
        let chain = targets.iter().rposition(|t| t.model).unwrap_or(last);
        let spec = Self {
            model: model.name().to_string(),
            parameters: model.parameters(),
            settings,
            sets: sets.to_vec(),
            grid,
            targets,
            chain: (chain != last).then_some(chain),
            collocation: None,
            retry: None,
        };
        for k in 0..spec.grid.len() {
            spec.point(&model, k)?;
        }
        Ok((spec, model))
    }

    /// A stable fingerprint of the spec (16 hex digits).
    pub fn id(&self) -> String {
        format!(
            "{:016x}",
            fnv1a(&serde_json::to_string(self).unwrap_or_default())
        )
    }

    /// `point 0004 (eps = 0.1, q1_minus_fixed = -0.2)`.
    pub fn describe(&self, k: usize) -> String {
        let vals: Vec<String> = self
            .grid
            .axes
            .iter()
            .zip(self.grid.values(k))
            .map(|(a, v)| format!("{} = {v}", a.name))
            .collect();
        format!("point {k} ({})", vals.join(", "))
    }

    /// The model and settings of point `k`, validated.
    pub fn point<M: Model + Clone>(
        &self,
        base: &M,
        k: usize,
    ) -> Result<(M, PlanSettings), SweepError> {
        let mut model = base.clone();
        let mut settings = self.settings.clone();
        let at = || self.describe(k);
        for (t, v) in self.targets.iter().zip(self.grid.values(k)) {
            t.apply(v, &mut model, &mut settings)
                .map_err(|reason| SweepError::Settings { at: at(), reason })?;
        }
        settings.validate().map_err(|e| SweepError::Settings {
            at: at(),
            reason: e.to_string(),
        })?;
        Ok((model, settings))
    }

    /// `self` planned by collocation with `settings` (every varied name must
    /// be a model parameter).
    pub fn with_collocation(
        mut self,
        settings: planner::collocation::CollocationSettings,
    ) -> Result<Self, SweepError> {
        if let Some(t) = self.targets.iter().find(|t| !t.model) {
            return Err(SweepError::Settings {
                at: format!("--vary {}", t.name),
                reason: format!(
                    "a collocation sweep varies model parameters; `{}` is a flat plan \
                     setting, not a parameter of model `{}`",
                    t.name, self.model
                ),
            });
        }
        settings.validate().map_err(|e| SweepError::Settings {
            at: "collocation settings".into(),
            reason: e.to_string(),
        })?;
        self.collocation = Some(settings);
        self.retry = None;
        Ok(self)
    }

    /// `self` (a flat sweep) with its failed points retried by collocation
    /// with `settings` ([`crate::point::retry_by_collocation`]); `None`: no
    /// retry. A collocation sweep has none.
    pub fn with_retry(
        mut self,
        settings: Option<planner::collocation::CollocationSettings>,
    ) -> Result<Self, SweepError> {
        if let Some(s) = &settings {
            s.validate().map_err(|e| SweepError::Settings {
                at: "collocation retry settings".into(),
                reason: e.to_string(),
            })?;
        }
        self.retry = if self.collocation.is_some() {
            None
        } else {
            settings
        };
        Ok(self)
    }

    /// The axis continuation chains run along.
    pub fn chain(&self) -> usize {
        self.chain.unwrap_or(self.grid.axes.len() - 1)
    }

    /// `self` with chains along the axis named `name` (`--chain NAME`).
    pub fn with_chain(mut self, name: &str) -> Result<Self, SweepError> {
        let i = self
            .grid
            .axes
            .iter()
            .position(|a| a.name == name)
            .ok_or_else(|| SweepError::Chain {
                name: name.to_string(),
                axes: self
                    .grid
                    .axes
                    .iter()
                    .map(|a| format!("`{}`", a.name))
                    .collect::<Vec<_>>()
                    .join(", "),
            })?;
        self.chain = (i + 1 != self.grid.axes.len()).then_some(i);
        Ok(self)
    }

    /// The base value of the chain axis's name (where its chains start).
    pub fn base_of_chain<M: Model>(&self, base: &M) -> Option<f64> {
        self.targets
            .get(self.chain())?
            .current(base, &self.settings)
    }

    /// Why `other` is not the same sweep, if it is not.
    pub fn difference(&self, other: &Spec) -> Option<String> {
        let axes = |g: &Grid| {
            g.axes
                .iter()
                .map(|a| format!("{}={}:{}:{}", a.name, a.start, a.stop, a.count))
                .collect::<Vec<_>>()
                .join(" ")
        };
        if self.grid != other.grid {
            Some(format!(
                "different grids: {} vs {}",
                axes(&self.grid),
                axes(&other.grid)
            ))
        } else if self.model != other.model || self.parameters != other.parameters {
            Some(format!(
                "different models: {} {:?} vs {} {:?}",
                self.model, self.parameters, other.model, other.parameters
            ))
        } else if self != other {
            Some(format!(
                "different settings (--config / --set): {:?} vs {:?}",
                self.sets, other.sets
            ))
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(axes: &[&str]) -> Spec {
        let axes = axes.iter().map(|a| Axis::parse(a).unwrap()).collect();
        Spec::new(
            &models::Biped2::default(),
            PlanSettings::default(),
            &[],
            axes,
        )
        .unwrap()
        .0
    }

    #[test]
    fn chains_run_along_the_last_model_parameter_unless_told() {
        let s = spec(&["eps=0.05:0.1:2", "q1_minus_fixed=-0.2:-0.1:2"]);
        assert_eq!(s.chain(), 0);
        let t = s.clone().with_chain("q1_minus_fixed").unwrap();
        assert_eq!((t.chain(), t.chain), (1, None));
        assert_ne!(s.id(), t.id(), "the chain axis is part of the sweep");
        // No model parameter varied: the last axis.
        let p = spec(&["period_max=2.5:3:2", "q1_minus_fixed=-0.2:-0.1:2"]);
        assert_eq!((p.chain(), p.chain), (1, None));
        let e = s.with_chain("nope").unwrap_err().to_string();
        assert!(
            e.contains("`nope`") && e.contains("`eps`, `q1_minus_fixed`"),
            "{e}"
        );
    }
}
