//! The stability of a planned gait as a planner reports it: the Floquet
//! multipliers of the gait open loop (the planned `u(t)`, `t` since the last
//! impact), under flat tracking (flat gaits; default gains: the four error
//! poles at [`Gains::default_for`] the period, −12/T) and under joint tracking (any gait; both poles at
//! [`JointGains::default_for`] the period), each found by Newton shooting from
//! the planned post-impact state. The same
//! computation as `flatwalk stability STAGE.json` with its default options, so a
//! plan's `stability.json`, its `stageK.json` and a sweep's rows agree with it.

use crate::control::{ControlError, ControllerKind, Controllers, Gains, JointGains};
use crate::shooting::{LimitCycle, ShootingOptions, Status, find_limit_cycle};
use model_dsl::runtime::Model;
use planner::record::{GaitTrajectory, TrajectoryData, TrajectoryError};
use serde::Serialize;

/// One multiplier as `{re, im}`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

/// The part of a limit-cycle search a plan reports.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// `converged`, `not-converged`, `no-step`.
    pub status: Status,
    /// Multipliers `[re, im]`, largest modulus first (empty unless converged).
    pub multipliers: Vec<[f64; 2]>,
    /// Largest modulus (NaN unless converged).
    pub spectral_radius: f64,
    /// Converged and inside the unit circle.
    pub stable: bool,
    /// `|P(x) − x|∞`.
    pub residual: f64,
}

impl From<LimitCycle> for Summary {
    fn from(l: LimitCycle) -> Self {
        Self {
            status: l.status,
            multipliers: l.multipliers,
            spectral_radius: l.spectral_radius,
            stable: l.stable,
            residual: l.residual,
        }
    }
}

impl Summary {
    /// The largest |multiplier| if the cycle was found.
    pub fn radius(&self) -> Option<f64> {
        (self.status == Status::Converged && self.spectral_radius.is_finite())
            .then_some(self.spectral_radius)
    }

    /// The multipliers as `{re, im}` if the cycle was found.
    pub fn complex(&self) -> Option<Vec<Complex>> {
        self.radius()?;
        Some(
            self.multipliers
                .iter()
                .map(|&[re, im]| Complex { re, im })
                .collect(),
        )
    }

    /// Why there is no radius (`None` when there is one): the status and residual.
    pub fn why_not(&self) -> Option<String> {
        if self.radius().is_some() {
            return None;
        }
        let status = match self.status {
            Status::Converged => "converged",
            Status::NotConverged => "not-converged",
            Status::NoStep => "no-step",
        };
        Some(format!("{status} at residual {:.1e}", self.residual))
    }
}

/// One stage's multipliers under every controller that applies.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StageStability {
    /// Stage index.
    pub stage: usize,
    /// Open loop.
    pub open_loop: Summary,
    /// Flat tracking with the default gains (flat gaits only).
    pub flat_tracking: Option<Summary>,
    /// Joint tracking with the default gains.
    pub joint_tracking: Summary,
    /// Virtual constraints (phase: the first coordinate) with the joint
    /// gains; `None` when the phase is not monotone along the gait.
    pub virtual_constraints: Option<Summary>,
    /// The restricted Poincaré map's multiplier `δ_zero²` (one degree of
    /// underactuation, a monotone phase).
    pub delta_zero_sq: Option<f64>,
    /// Why there are no virtual constraints.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub phase_note: Option<String>,
}

impl StageStability {
    /// Every search for the trajectory `data` (stage `stage`) on `model`,
    /// with the default shooting options.
    pub fn of<M: Model>(
        model: &M,
        stage: usize,
        data: &TrajectoryData,
    ) -> Result<Self, ControlError> {
        let flat = matches!(data, TrajectoryData::Flat { .. })
            || model_dsl::runtime::flat_class::is_vector(model);
        let (virtual_constraints, delta_zero_sq, phase_note) =
            match summary(model, data, ControllerKind::VirtualConstraints) {
                Ok(s) => {
                    let tr = GaitTrajectory::<f64>::new(model, data)?;
                    let c = crate::virtual_constraints::default_phase(model);
                    let d = crate::virtual_constraints::delta_zero_squared(model, &tr, &c)
                        .map_err(TrajectoryError::from)?;
                    (Some(s), d, None)
                }
                Err(ControlError::Phase(e)) => (None, None, Some(e.to_string())),
                Err(e) => return Err(e),
            };
        Ok(Self {
            stage,
            open_loop: summary(model, data, ControllerKind::OpenLoop)?,
            flat_tracking: if flat {
                Some(summary(model, data, ControllerKind::FlatTracking)?)
            } else {
                None
            },
            joint_tracking: summary(model, data, ControllerKind::JointTracking)?,
            virtual_constraints,
            delta_zero_sq,
            phase_note,
        })
    }

    /// The feedback controller's search: flat tracking when the gait is
    /// flat, else joint tracking.
    pub fn tracking(&self) -> &Summary {
        self.flat_tracking.as_ref().unwrap_or(&self.joint_tracking)
    }

    /// Why one of the radii is missing (`None` when all are there).
    pub fn note(&self) -> Option<String> {
        let mut all = vec![("open loop", &self.open_loop)];
        if let Some(f) = &self.flat_tracking {
            all.push(("flat tracking", f));
        }
        all.push(("joint tracking", &self.joint_tracking));
        if let Some(v) = &self.virtual_constraints {
            all.push(("virtual constraints", v));
        }
        let mut parts: Vec<String> = all
            .iter()
            .filter_map(|(name, s)| Some(format!("{name}: no cycle ({})", s.why_not()?)))
            .collect();
        if let Some(p) = &self.phase_note {
            parts.push(format!("virtual constraints: {p}"));
        }
        (!parts.is_empty()).then(|| parts.join("; "))
    }
}

/// The search under one controller (default gains).
pub fn summary<M: Model>(
    model: &M,
    data: &TrajectoryData,
    kind: ControllerKind,
) -> Result<Summary, ControlError> {
    let r = GaitTrajectory::<f64>::new(model, data)?;
    let c = Controllers::planned(
        model,
        kind,
        data,
        Gains::default_for(r.period()),
        JointGains::default_of(kind, r.period()),
    )?;
    let x0 = r.start();
    Ok(find_limit_cycle(model, &c, &x0, &ShootingOptions::default()).into())
}

/// The keys a verified stage's `stageK.json` gets: `floquet_open_loop`,
/// `floquet_tracking` (multipliers `{re, im}`, largest modulus first; `null`
/// when the cycle was not found) and `floquet_note` (why one is `null`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StageFloquet {
    /// Open loop.
    pub floquet_open_loop: Option<Vec<Complex>>,
    /// Flat tracking, poles at −12/T (`null` for a gait that is not flat).
    pub floquet_tracking: Option<Vec<Complex>>,
    /// Joint tracking, default gains.
    pub floquet_joint_tracking: Option<Vec<Complex>>,
    /// Virtual constraints, default gains (`null` without a monotone phase).
    pub floquet_virtual_constraints: Option<Vec<Complex>>,
    /// `δ_zero²` of the virtual constraints' zero dynamics.
    pub delta_zero_sq: Option<f64>,
    /// Why one of them is missing.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub floquet_note: Option<String>,
}

impl StageFloquet {
    /// From both searches.
    pub fn of(s: &StageStability) -> Self {
        Self {
            floquet_open_loop: s.open_loop.complex(),
            floquet_tracking: s.flat_tracking.as_ref().and_then(Summary::complex),
            floquet_joint_tracking: s.joint_tracking.complex(),
            floquet_virtual_constraints: s.virtual_constraints.as_ref().and_then(Summary::complex),
            delta_zero_sq: s.delta_zero_sq,
            floquet_note: s.note(),
        }
    }

    /// The computation could not run (`why`).
    pub fn failed(why: &str) -> Self {
        Self {
            floquet_open_loop: None,
            floquet_tracking: None,
            floquet_joint_tracking: None,
            floquet_virtual_constraints: None,
            delta_zero_sq: None,
            floquet_note: Some(why.to_string()),
        }
    }
}
