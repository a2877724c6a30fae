//! Controllers of the continuous phase, all generic over the scalar type so that
//! the stride map's Jacobian differentiates through them. Every planned
//! controller takes its reference from a [`planner::GaitRecord`] of any transcription
//! (flat or collocation), through [`GaitTrajectory`].
//!
//! * `none`: `u = 0` (passive walkers).
//! * `open-loop`: the planned `u_d(t)`, `t` the time since the last impact.
//! * `flat-tracking` (flat gaits): exact feedback linearisation through the flat
//!   output. With `(y, ẏ, ÿ, y⁽³⁾)` of the current state (the model's
//!   `flat_derivatives`) the input is the one the model's flat inverse gives for
//!   `y⁽⁴⁾ = v = y_d⁽⁴⁾ + Σᵢ kᵢ (y_d⁽ⁱ⁾ − y⁽ⁱ⁾)`, so the tracking error obeys
//!   `e⁽⁴⁾ + k₃ e⁽³⁾ + k₂ ë + k₁ ė + k₀ e = 0` exactly (while `|ÿ| < 1`, the flat
//!   inverse's domain for biped2).
//!   For a vector output of the checked class (more than two coordinates), every
//!   component is linearised exactly, with the reference from any gait's motion
//!   (`vector_flat_tracking`).
//! * `joint-tracking` (any actuated model): collocated partial feedback
//!   linearisation of the actuated joints `y = Bᵀq` (`B` the input map, so
//!   `Bᵀq` are the joint angles the inputs do work on). From `D q̈ + h = B u`,
//!   `ÿ = Bᵀ D⁻¹ (B u − h)`; the input
//!   `u = (Bᵀ D⁻¹ B)⁻¹ (v + Bᵀ D⁻¹ h)` with
//!   `v = ÿ_d + k_d (ẏ_d − ẏ) + k_p (y_d − y)` gives `ë + k_d ė + k_p e = 0`
//!   (`Bᵀ D⁻¹ B` is positive definite when `B` has full column rank). The
//!   unactuated coordinates follow from the dynamics.
//! * `virtual-constraints` (any actuated model, a gait along which the phase
//!   moves one way): the actuated joints as functions of a phase instead of
//!   time ([`crate::virtual_constraints`]).
//!
//! The reference is indexed by **time since the last impact** and reset at every
//! impact. Why time and not a phase variable: with time the closed loop is exactly
//! the linear error dynamics above (a state-dependent phase would put the phase's
//! own dynamics into the loop). The cost is that a late or early impact leaves a
//! timing error for the next step; the multipliers measure it. Beyond the planned
//! period `T` (a late impact) the reference continues ([`GaitTrajectory`]).

use crate::virtual_constraints::{PhaseError, VirtualConstraints};
use model_dsl::runtime::{Model, ModelError, Scalar, flat_class};
use num_dual::Dual64;
use planner::linalg;
use planner::record::{GaitTrajectory, TrajectoryData, TrajectoryError};
use serde::{Deserialize, Serialize};

/// Which controller.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerKind {
    /// `u = 0`.
    None,
    /// The planned input, open loop.
    OpenLoop,
    /// Exact linearisation through the flat output, tracking the planned `y_d`.
    FlatTracking,
    /// Partial feedback linearisation of the actuated joints `Bᵀq`, tracking the plan.
    JointTracking,
    /// Virtual constraints `Bᵀq = h_d(θ)` from the plan, phase θ (hybrid zero dynamics).
    VirtualConstraints,
}

impl std::str::FromStr for ControllerKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "none" => Ok(Self::None),
            "open-loop" => Ok(Self::OpenLoop),
            "flat-tracking" => Ok(Self::FlatTracking),
            "joint-tracking" => Ok(Self::JointTracking),
            "virtual-constraints" => Ok(Self::VirtualConstraints),
            other => Err(format!(
                "unknown controller `{other}`; expected none, open-loop, flat-tracking, \
                 joint-tracking or virtual-constraints"
            )),
        }
    }
}

/// Gains `k₀ … k₃` of the flat-tracking error dynamics.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Gains {
    /// `[k₀, k₁, k₂, k₃]` (on `e, ė, ë, e⁽³⁾`).
    pub k: [f64; 4],
}

impl Gains {
    /// All four poles at `−p`: `(s + p)⁴ = s⁴ + 4p s³ + 6p² s² + 4p³ s + p⁴`.
    pub fn from_pole(p: f64) -> Self {
        Self {
            k: [p.powi(4), 4.0 * p.powi(3), 6.0 * p * p, 4.0 * p],
        }
    }
}

impl Default for Gains {
    /// Poles at `−4`: [`Gains::default_for`] biped2's step `T = 3`.
    fn default() -> Self {
        Self::from_pole(4.0)
    }
}

impl Gains {
    /// The default for a gait of period `T`: all four poles at `−12/T`, so that a
    /// tracking error decays by `e^{−12} ≈ 6e−6` over one step whatever the model's
    /// units (biped2, `T = 3`: `−4`). Measured on the SI `torso_counterweight` gait
    /// (T = 1.313 s): poles at `−4` leave a 10 % push of the stance rate at a
    /// step-to-step change of 4.5e-3 after ten steps; at `−12/T = −9.1` it is 4.4e-9,
    /// 2.6e-7 from the orbit's post-impact state
    /// (`flatwalk simulate … --perturb dq1=0.046`, with `--pole 4` for the first).
    pub fn default_for(period: f64) -> Self {
        Self::from_pole(12.0 / period)
    }
}

/// Gains `k_p, k_d` of the joint-tracking error dynamics `ë + k_d ė + k_p e = 0`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointGains {
    /// Position gain `k_p`.
    pub kp: f64,
    /// Rate gain `k_d`.
    pub kd: f64,
}

impl JointGains {
    /// The default for a gait of period `T`: both poles at `−8/T` (the
    /// error shrinks by `e^{−8} ≈ 3e−4` over one step, whatever the model's
    /// time unit).
    pub fn default_for(period: f64) -> Self {
        Self::from_pole(8.0 / period)
    }

    /// The default of virtual constraints for a gait of period `T`: both
    /// poles at `−40/T`. Under virtual constraints the closed loop's dominant
    /// multiplier tends to the zero dynamics' `δ_zero²` as the output
    /// dynamics get faster; slow outputs leave the transverse error of one
    /// step to the next impact, and the impact can amplify it. Measured on the
    /// shipped five-link `kneed_biped` gait (T = 0.648): poles −8 → |μ| 6699,
    /// −20 → 4.32, −40 → 0.841, −80 → 0.806 against δ_zero² = 0.804; on
    /// biped2 every pole from −2 to −100 gives δ_zero².
    pub fn virtual_constraints_default(period: f64) -> Self {
        Self::from_pole(40.0 / period)
    }

    /// The default of `kind` for a gait of period `T`:
    /// [`JointGains::virtual_constraints_default`] for virtual constraints,
    /// [`JointGains::default_for`] otherwise.
    pub fn default_of(kind: crate::ControllerKind, period: f64) -> Self {
        match kind {
            crate::ControllerKind::VirtualConstraints => Self::virtual_constraints_default(period),
            _ => Self::default_for(period),
        }
    }

    /// Both poles at `−p`: `(s + p)² = s² + 2p s + p²`.
    pub fn from_pole(p: f64) -> Self {
        Self {
            kp: p * p,
            kd: 2.0 * p,
        }
    }
}

/// The planned trajectory's reference for a controller in scalar `D`.
pub type Reference<D> = GaitTrajectory<D>;

/// A controller in scalar type `D`.
#[derive(Clone, Debug)]
pub enum Controller<D> {
    /// `u = 0`.
    None,
    /// `u = u_d(t)`.
    OpenLoop(Reference<D>),
    /// Flat tracking of the reference with gains.
    FlatTracking(Reference<D>, Gains),
    /// Joint tracking of the reference with gains.
    JointTracking(Reference<D>, JointGains),
    /// Virtual constraints from the reference.
    VirtualConstraints(Box<VirtualConstraints<D>>),
}

/// Why a planned controller could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// The gait's trajectory could not be built on the model.
    #[error(transparent)]
    Trajectory(#[from] TrajectoryError),
    /// The gait has no monotone phase.
    #[error(transparent)]
    Phase(#[from] PhaseError),
}

impl<D: Scalar> Controller<D> {
    /// Input at time `t` since the impact and state `(q, q̇)` (length = number of inputs).
    pub fn input<M: Model>(
        &self,
        model: &M,
        t: D,
        q: &[D],
        dq: &[D],
    ) -> Result<Vec<D>, ModelError> {
        match self {
            Controller::None => Ok(vec![D::from(0.0); model.inputs().len()]),
            Controller::OpenLoop(r) => r.input(model, t),
            // A vector output of the checked class: the reference's flat jet from
            // its motion (q, q̇, q̈), whatever transcription planned it.
            Controller::FlatTracking(r, g) if flat_class::is_vector(model) => {
                vector_flat_tracking(model, r, g, t, q, dq)
            }
            Controller::FlatTracking(r, g) => {
                let yd = r.flat(t).ok_or_else(|| ModelError::NotFlat {
                    model: model.name().to_string(),
                    reason: "flat tracking needs a gait planned by the flat transcription".into(),
                })?;
                let y = model.flat_derivatives(q, dq)?;
                let mut v = yd[4];
                for i in 0..4 {
                    v += (yd[i] - y[i]) * g.k[i];
                }
                Ok(model.flat_inverse(&[y[0], y[1], y[2], y[3], v])?.u)
            }
            Controller::JointTracking(r, g) => {
                let d = r.jet(model, t)?;
                joint_tracking(model, q, dq, &d.q, &d.dq, &d.ddq, g)
            }
            Controller::VirtualConstraints(v) => v.input(model, q, dq),
        }
    }
}

/// The joint-tracking input (module docs) at `(q, q̇)` for the desired
/// `q_d, q̇_d, q̈_d`.
fn joint_tracking<M: Model, D: Scalar>(
    model: &M,
    q: &[D],
    dq: &[D],
    qd: &[D],
    dqd: &[D],
    ddqd: &[D],
    g: &JointGains,
) -> Result<Vec<D>, ModelError> {
    let n = q.len();
    let b = model.input_map();
    let nu = b.len() / n.max(1);
    let singular = || ModelError::Singular {
        what: format!("mass matrix of `{}` (joint tracking)", model.name()),
    };
    let (dm, h) = model.mass_matrix_and_bias(q, dq);
    let bt = |v: &[D], j: usize| -> D {
        let mut acc = D::from(0.0);
        for i in 0..n {
            let bij = b[i * nu + j];
            if bij != 0.0 {
                acc += v[i] * bij;
            }
        }
        acc
    };
    // W = D⁻¹ B (columns), w = D⁻¹ h.
    let mut cols = Vec::with_capacity(nu);
    for j in 0..nu {
        let col: Vec<D> = (0..n).map(|i| D::from(b[i * nu + j])).collect();
        cols.push(linalg::solve(n, dm.clone(), col).ok_or_else(singular)?);
    }
    let w = linalg::solve(n, dm, h).ok_or_else(singular)?;
    // A = Bᵀ W, r = v + Bᵀ w.
    let mut a = vec![D::from(0.0); nu * nu];
    let mut rhs = Vec::with_capacity(nu);
    for i in 0..nu {
        for (j, col) in cols.iter().enumerate() {
            a[i * nu + j] = bt(col, i);
        }
        let e = bt(qd, i) - bt(q, i);
        let de = bt(dqd, i) - bt(dq, i);
        rhs.push(bt(ddqd, i) + de * g.kd + e * g.kp + bt(&w, i));
    }
    linalg::solve(nu, a, rhs).ok_or_else(|| ModelError::Singular {
        what: format!(
            "joint-space inertia Bᵀ D⁻¹ B of `{}` (its input map lacks full column rank)",
            model.name()
        ),
    })
}

/// The same controller in `f64` (values) and `Dual64` (Jacobian passes).
#[derive(Clone, Debug)]
pub struct Controllers {
    /// For the values.
    pub f: Controller<f64>,
    /// For the derivative passes.
    pub d: Controller<Dual64>,
}

/// Flat tracking of a vector output `y = (y1, y_k …)`: exact feedback
/// linearisation of every component. With the state's `y1 … y1⁽³⁾`, `y_k, ẏ_k` and
/// the reference's jet `y_d` (from its `q, q̇, q̈`), the outputs' highest derivatives
/// are set to `v1 = y1d⁽⁴⁾ + Σᵢ kᵢ (y1d⁽ⁱ⁾ − y1⁽ⁱ⁾)` (the four poles of `g`) and
/// `v_k = ÿ_kd + 2p (ẏ_kd − ẏ_k) + p² (y_kd − y_k)` (a double pole at the same
/// `−p = −k₃/4`); the accelerations that give them and the inputs that give those
/// come from [`flat_class::accelerations`] and [`flat_class::inputs`]. Every
/// component's error then obeys its linear equation exactly (while `J` is regular).
fn vector_flat_tracking<M: Model, D: Scalar>(
    model: &M,
    r: &Reference<D>,
    g: &Gains,
    t: D,
    q: &[D],
    dq: &[D],
) -> Result<Vec<D>, ModelError> {
    let d = r.jet(model, t)?;
    let yd = flat_class::motion_jet(model, &d.q, &d.dq, &d.ddq)?;
    let y = flat_class::state_jet(model, q, dq)?;
    let mut v1 = yd.y1[4];
    for i in 0..4 {
        v1 += (yd.y1[i] - y.y1[i]) * g.k[i];
    }
    let p = g.k[3] / 4.0;
    let vk: Vec<D> = yd
        .others
        .iter()
        .zip(&y.others)
        .map(|(a, b)| a[2] + (a[1] - b[1]) * (2.0 * p) + (a[0] - b[0]) * (p * p))
        .collect();
    let ddq = flat_class::accelerations(model, q, dq, v1, &vk)?;
    flat_class::inputs(model, q, dq, &ddq)
}

impl Controllers {
    /// `u = 0`.
    pub fn none() -> Self {
        Self {
            f: Controller::None,
            d: Controller::None,
        }
    }

    /// A controller that uses the planned trajectory `data` on `model` (the
    /// model its gait names, with its parameters): open loop, flat tracking
    /// (flat gaits only) with `gains`, or joint tracking or virtual
    /// constraints (phase: the first coordinate) with `joint`.
    pub fn planned<M: Model>(
        model: &M,
        kind: ControllerKind,
        data: &TrajectoryData,
        gains: Gains,
        joint: JointGains,
    ) -> Result<Self, ControlError> {
        if kind == ControllerKind::None {
            return Ok(Self::none());
        }
        let rf = GaitTrajectory::<f64>::new(model, data)?;
        let rd = GaitTrajectory::<Dual64>::new(model, data)?;
        if kind == ControllerKind::FlatTracking
            && rf.flat(0.0).is_none()
            && !flat_class::is_vector(model)
        {
            return Err(ControlError::Trajectory(TrajectoryError::Model(
                ModelError::NotFlat {
                    model: model.name().to_string(),
                    reason: format!(
                        "flat tracking follows a flat output's plan; this gait was planned by {} \
                     (use --controller joint-tracking or open-loop)",
                        data.kind()
                    ),
                },
            )));
        }
        Ok(match kind {
            ControllerKind::None => Self::none(),
            ControllerKind::OpenLoop => Self {
                f: Controller::OpenLoop(rf),
                d: Controller::OpenLoop(rd),
            },
            ControllerKind::FlatTracking => Self {
                f: Controller::FlatTracking(rf, gains),
                d: Controller::FlatTracking(rd, gains),
            },
            ControllerKind::JointTracking => Self {
                f: Controller::JointTracking(rf, joint),
                d: Controller::JointTracking(rd, joint),
            },
            ControllerKind::VirtualConstraints => {
                let c = crate::virtual_constraints::default_phase(model);
                Self {
                    f: Controller::VirtualConstraints(Box::new(VirtualConstraints::new(
                        model,
                        rf,
                        c.clone(),
                        joint,
                    )?)),
                    d: Controller::VirtualConstraints(Box::new(VirtualConstraints::new(
                        model, rd, c, joint,
                    )?)),
                }
            }
        })
    }
}
