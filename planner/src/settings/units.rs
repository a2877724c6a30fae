//! The flat plan's settings in the model's own units.
//!
//! The defaults of `[guess]` and `[constraints]` are biped2's
//! nondimensional values: `T ≤ 3`, a guessed period of 2, rates of order
//! 0.1–10. A model in other units (`biped2_dim` in SI) needs them in its
//! own, so every time there is read in units of `constraints.time_scale`
//! and the (40) bound as a fraction of the flat inverse's domain
//! `constraints.ydd_max`; [`PlanSettings::for_model`] resolves both from
//! the model (when not given) and returns the settings in absolute units.

use super::PlanSettings;
use model_dsl::runtime::{Model, ModelError};
use std::f64::consts::PI;

/// Points per full turn of a coordinate in the scan for `ÿ_max` (includes
/// `±π/2` and `0` exactly).
const SCAN: usize = 720;

/// The largest `|ÿ|` at rest, `ÿ = −(∂V/∂q₁)/D₁₁` of the flat output, over a
/// full turn of each coordinate in turn (the others at `q`): the flat
/// inverse's domain is `|ÿ| < ÿ_max`. The flat check admits outputs whose
/// `ÿ` depends on one coordinate, so the scan of that one is exact up to
/// the grid, and the others' scans are constant.
pub fn flat_ydd_max<M: Model>(model: &M, q: &[f64]) -> Result<f64, ModelError> {
    let dq = vec![0.0; q.len()];
    let mut best = 0.0f64;
    for i in 0..q.len() {
        let mut qs = q.to_vec();
        for k in 0..SCAN {
            qs[i] = -PI + 2.0 * PI * k as f64 / SCAN as f64;
            let y = model.flat_derivatives(&qs, &dq)?;
            best = best.max(y[2].abs());
        }
    }
    Ok(best)
}

impl PlanSettings {
    /// These settings in `model`'s absolute units: `constraints.ydd_max`
    /// from [`flat_ydd_max`] when `None`, `constraints.time_scale` `τ` =
    /// `1/sqrt(ydd_max)` when `None` (the time in which the largest flat
    /// acceleration turns `y` by a radian; biped2: 1), then every time in
    /// `[guess]` and `[constraints]` multiplied by `τ` and every rate
    /// divided by it; `stages.energy_unit` `(D₁₁ ydd_max)² τ` when `None`.
    /// The result has `time_scale = 1`, `ydd_max` and `energy_unit` set, so
    /// resolving again changes nothing.
    ///
    /// An error if the model's flat output cannot be evaluated, or if the
    /// domain found is empty (no gravity on the flat output).
    pub fn for_model<M: Model>(&self, model: &M) -> Result<PlanSettings, ModelError> {
        let mut s = self.clone();
        let q: Vec<f64> = (0..model.dof())
            .map(|i| match i {
                0 => s.guess.q_mid[0],
                1 => s.guess.q_mid[2],
                _ => 0.0,
            })
            .collect();
        let ydd_max = match s.constraints.ydd_max {
            Some(v) => v,
            None => flat_ydd_max(model, &q)?,
        };
        if !(ydd_max.is_finite() && ydd_max > 0.0) {
            return Err(ModelError::NotFlat {
                model: model.name().to_string(),
                reason: format!(
                    "the flat output's acceleration at rest is {ydd_max} everywhere: the flat \
                     inverse has no domain (no gravity on the unactuated coordinate?)"
                ),
            });
        }
        let tau = s.constraints.time_scale.unwrap_or(1.0 / ydd_max.sqrt());
        if s.stages.energy_unit.is_none() {
            let torque = model.mass_matrix(&q)[0] * ydd_max;
            let unit = torque * torque * tau;
            s.stages.energy_unit = Some(if unit.is_finite() && unit > 0.0 {
                unit
            } else {
                1.0
            });
        }
        let (g, c) = (&mut s.guess, &mut s.constraints);
        g.period *= tau;
        g.t_mid *= tau;
        for x in [&mut g.q_minus, &mut g.q_mid] {
            x[1] /= tau;
            x[3] /= tau;
        }
        c.period_min *= tau;
        c.period_max *= tau;
        c.rate_max /= tau;
        c.pass_margin /= tau;
        if let Some(v) = c.speed.as_mut() {
            *v /= tau;
        }
        c.ydd_max = Some(ydd_max);
        c.time_scale = Some(1.0);
        Ok(s)
    }

    /// The factor on the objective the solver sees: `objective_scale /
    /// energy_unit` (`energy_unit` 1 until resolved).
    pub fn objective_factor(&self) -> f64 {
        self.stages.objective_scale / self.stages.energy_unit.unwrap_or(1.0)
    }

    /// The (40) bound `|ÿ| ≤ (1 − k · ydd_margin) ydd_max` (`k = 2` in the
    /// feasibility stage, which keeps its dense grid inside; `ydd_max` 1
    /// until [`PlanSettings::for_model`] has resolved it).
    pub fn ydd_limit(&self, k: f64) -> f64 {
        let c = &self.constraints;
        (1.0 - k * c.ydd_margin) * c.ydd_max.unwrap_or(1.0)
    }
}
