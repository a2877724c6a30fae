//! The interpreter's tapes of the statements the gait planner reads: the joint limits'
//! ends (parameters only) and the swing angle with its rate.

use super::Compiled;
use crate::derive::Derivation;
use crate::runtime::Scalar;

/// One box: coordinate, and where each finite end sits in the ends' tape.
#[derive(Clone, Copy, Debug)]
struct Slots {
    coordinate: usize,
    lo: Option<usize>,
    hi: Option<usize>,
}

/// Tapes of the `limit`s and of the `swing_angle`.
#[derive(Clone, Debug)]
pub(super) struct GaitTapes {
    limits: Vec<Slots>,
    ends: Option<Compiled>,
    swing: Option<Compiled>,
}

impl GaitTapes {
    pub(super) fn new(d: &Derivation) -> Self {
        let m = &d.mechanism;
        let mut roots = Vec::new();
        let mut slot = |e: Option<crate::expr::Id>| {
            e.map(|id| {
                roots.push(id);
                roots.len() - 1
            })
        };
        let limits = m
            .limits
            .iter()
            .map(|l| Slots {
                coordinate: l.coordinate,
                lo: slot(l.lo),
                hi: slot(l.hi),
            })
            .collect();
        GaitTapes {
            limits,
            ends: (!roots.is_empty()).then(|| Compiled::new(d, &roots)),
            swing: m
                .swing_angle
                .as_ref()
                .map(|s| Compiled::new(d, &[s.angle, s.rate])),
        }
    }

    /// The compiled programs, for re-lowering at new parameter values.
    pub(super) fn compiled_mut(&mut self) -> impl Iterator<Item = &mut Compiled> {
        self.ends.iter_mut().chain(self.swing.iter_mut())
    }

    pub(super) fn joint_limits(&self) -> Vec<(usize, f64, f64)> {
        let v = self
            .ends
            .as_ref()
            .map(|c| c.eval::<f64>(&[], &[], &[], &[]))
            .unwrap_or_default();
        let at = |i: Option<usize>, inf: f64| i.map_or(inf, |i| v[i]);
        self.limits
            .iter()
            .map(|s| {
                (
                    s.coordinate,
                    at(s.lo, f64::NEG_INFINITY),
                    at(s.hi, f64::INFINITY),
                )
            })
            .collect()
    }

    pub(super) fn has_swing_angle(&self) -> bool {
        self.swing.is_some()
    }

    pub(super) fn swing_angle<D: Scalar>(&self, q: &[D], dq: &[D]) -> Option<[D; 2]> {
        Some(self.swing.as_ref()?.eval_n::<D, 2>(q, dq, &[], &[]))
    }
}
