//! What the interior-point loop needs to know about restoration, without
//! depending on it: when a restoration run may stop ([`RestoTarget`]).
//! `ipm` depends on this module only; `restoration` builds the problem and
//! reads the run's result; `driver` runs the loop on either.

use crate::core::{Core, Ctx, Point};
use crate::filter::Filter;

/// Restoration may stop once `θ <= KAPPA_RESTO θ_R` (and the filter agrees).
const KAPPA_RESTO: f64 = 0.9;

/// When restoration may stop.
pub(crate) struct RestoTarget<'a> {
    orig: &'a Core,
    filter: &'a Filter,
    mu: f64,
    theta_start: f64,
}

impl<'a> RestoTarget<'a> {
    /// Stop on the original problem `orig` with its `filter` and `mu`, once
    /// the infeasibility is below `0.9 theta_start`.
    pub(crate) fn new(orig: &'a Core, filter: &'a Filter, mu: f64, theta_start: f64) -> Self {
        Self {
            orig,
            filter,
            mu,
            theta_start,
        }
    }

    /// Whether the restoration iterate `w` (restoration layout) is good
    /// enough for the original problem.
    pub(crate) fn reached(&self, ctx: &mut Ctx, w: &[f64], p: &Point) -> bool {
        let nw = self.orig.lay.nw();
        let wo = &w[..nw];
        let mut r = vec![0.0; self.orig.lay.m];
        self.orig.lay.residual(&p.g, wo, &mut r);
        let theta: f64 = r.iter().map(|v| v.abs()).sum();
        if theta > KAPPA_RESTO * self.theta_start {
            return false;
        }
        let Ok(f) = ctx.ev.f(&w[..self.orig.n()]) else {
            return false;
        };
        let pt = Point {
            fx: f,
            g: p.g.clone(),
            r,
            theta,
        };
        let phi = self.orig.phi(wo, &pt, self.mu);
        self.filter.acceptable(theta, phi)
    }
}
