//! A gait's trajectory evaluated at any time and in any scalar type: the
//! planned coordinates with their first two derivatives, the planned input,
//! and (flat gaits) the flat output's derivatives. Time runs from the
//! post-impact state; past the planned period the trajectory continues
//! (Taylor polynomial of the flat output at `T`, or the last interval's
//! polynomials), so a late impact still has a reference.

use super::{RecordError, TrajectoryData};
use crate::collocation::interp::{Interpolant, Jet};
use crate::gait::{self, Basis, Trajectory};
use model_dsl::runtime::{Model, ModelError, Scalar};

/// Why a record's trajectory cannot be built on a model.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TrajectoryError {
    /// The record does not fit the model.
    #[error(transparent)]
    Record(#[from] RecordError),
    /// The model rejected the planned state.
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// The evaluable trajectory of a [`GaitRecord`](super::GaitRecord).
#[derive(Clone, Debug)]
pub enum GaitTrajectory<D> {
    /// A flat output `y(t)` (its five derivatives at `T` for the continuation).
    Flat {
        /// The flat-output trajectory.
        trajectory: Trajectory<D>,
        /// `T`.
        period: f64,
        /// `[y, …, y⁽⁴⁾]` at `T`.
        end: [D; 5],
        /// The post-impact state `(q⁺, q̇⁺)`.
        start: Vec<f64>,
    },
    /// Collocation points and their interpolant.
    Collocation(Box<Interpolant>),
}

impl<D: Scalar> GaitTrajectory<D> {
    /// Build the trajectory `data` on `model` (the model its record names,
    /// with its parameters set).
    pub fn new<M: Model>(model: &M, data: &TrajectoryData) -> Result<Self, TrajectoryError> {
        match data {
            TrajectoryData::Flat { settings, x } => {
                let basis = Basis::from_settings(settings);
                let xd: Vec<D> = x.iter().map(|&v| D::from(v)).collect();
                let trajectory = gait::decode(model, &basis, &xd)?.trajectory;
                let g = gait::decode(model, &basis, x)?;
                let start = g.impact.q_plus.iter().chain(&g.impact.dq_plus).copied();
                let end = trajectory.eval(D::from(1.0));
                Ok(Self::Flat {
                    period: trajectory.period().re(),
                    trajectory,
                    end,
                    start: start.collect(),
                })
            }
            TrajectoryData::Collocation { x, .. } => {
                let layout = data
                    .layout(model.dof(), model.inputs().len())?
                    .expect("a collocation record has a layout");
                let ip =
                    Interpolant::new(model, layout, x).ok_or_else(|| ModelError::Singular {
                        what: format!("mass matrix of `{}` on the planned points", model.name()),
                    })?;
                Ok(Self::Collocation(Box::new(ip)))
            }
        }
    }

    /// The planned period `T`.
    pub fn period(&self) -> f64 {
        match self {
            Self::Flat { period, .. } => *period,
            Self::Collocation(ip) => ip.period(),
        }
    }

    /// The planned post-impact state `(q⁺, q̇⁺)`.
    pub fn start(&self) -> Vec<f64> {
        match self {
            Self::Flat { start, .. } => start.clone(),
            Self::Collocation(ip) => ip.start().to_vec(),
        }
    }

    /// `[y_d, ẏ_d, ÿ_d, y_d⁽³⁾, y_d⁽⁴⁾]` at `t` since the impact (flat gaits).
    pub fn flat(&self, t: D) -> Option<[D; 5]> {
        let Self::Flat {
            trajectory,
            period,
            end,
            ..
        } = self
        else {
            return None;
        };
        if t.re() <= *period {
            return Some(trajectory.eval(t / *period));
        }
        let d = t - *period;
        Some(std::array::from_fn(|k| {
            let mut acc = D::from(0.0);
            let mut fac = D::from(1.0);
            for j in 0..(5 - k) {
                if j > 0 {
                    fac = fac * d / (j as f64);
                }
                acc += end[k + j] * fac;
            }
            acc
        }))
    }

    /// The planned `q, q̇, q̈, u` at `t` since the impact.
    pub fn jet<M: Model>(&self, model: &M, t: D) -> Result<Jet<D>, ModelError> {
        match self {
            Self::Flat { .. } => {
                let y = self.flat(t).expect("a flat trajectory");
                let p = model.flat_inverse(&y)?;
                Ok(Jet {
                    q: p.q,
                    dq: p.dq,
                    ddq: p.ddq,
                    u: p.u,
                })
            }
            Self::Collocation(ip) => Ok(ip.jet(t)),
        }
    }

    /// The planned input `u_d(t)`.
    pub fn input<M: Model>(&self, model: &M, t: D) -> Result<Vec<D>, ModelError> {
        Ok(self.jet(model, t)?.u)
    }
}
