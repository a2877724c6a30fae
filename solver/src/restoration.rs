//! Feasibility restoration (Wächter & Biegler 2006, Section 3.3).
//!
//! From the current `(x_R, s_R)` solve, with the same interior-point loop
//! (run by the driver, `driver.rs`: this module builds the problem,
//! [`Phase::new`], and reads its result, [`Phase::finish`]),
//! ```text
//! min  ρ Σ (p_i + n_i) + ζ/2 ‖D_R (x - x_R)‖²   s.t.  r_i(w) - p_i + n_i = 0,  p, n >= 0
//! ```
//! (`ζ = √μ`, `D_R = diag(min(1, 1/|x_R|))`, `ρ = 1000`). `p` and `n` are
//! elementary variables, so every row of the restoration KKT system is
//! condensed and its size stays `n`. Restoration stops as soon as the original
//! problem's infeasibility has dropped to `0.9 θ_R` and the point is
//! acceptable to the original filter. If instead the restoration problem
//! itself converges, its solution is a local minimiser of the infeasibility:
//! the problem is declared `LocallyInfeasible`.

use crate::core::{Core, Ctx, Derivs, Iterate, Obj, Point};
use crate::ipm::{Outcome, RunResult};
use crate::multipliers::ls_multipliers;
use crate::solution::Status;

const RHO: f64 = 1000.0;
const BOUND_MULT_RESET: f64 = 1e3;

/// Result of a restoration phase.
pub(crate) enum RestoOutcome {
    /// A point acceptable to the original problem.
    Success {
        it: Iterate,
        point: Point,
        derivs: Derivs,
    },
    /// A final status (infeasible, limits, failure), the last restoration
    /// point's values and its `w` in the original layout.
    Failed(Status, Option<Point>, Vec<f64>),
}

/// One restoration problem: its layout and objective, its start and `μ_R`.
pub(crate) struct Phase {
    pub(crate) core: Core,
    pub(crate) it: Iterate,
    pub(crate) mu: f64,
}

impl Phase {
    /// The restoration problem at `it` (original layout `orig`, values
    /// `point`, barrier parameter `mu`).
    pub(crate) fn new(orig: &Core, it: &Iterate, point: &Point, mu: f64) -> Self {
        let n = orig.n();
        let m = orig.lay.m;
        let c_inf = point.r.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let mu_r = mu.max(c_inf);
        let mut lay = orig.lay.clone();
        let mut w = it.w.clone();
        let mut zl: Vec<f64> = it.zl.iter().map(|z| z.min(RHO)).collect();
        let mut zu: Vec<f64> = it.zu.iter().map(|z| z.min(RHO)).collect();
        // p - n = r, with p, n the minimisers of ρ(p+n) - μ ln p - μ ln n on that line.
        let mut nv = vec![0.0; m];
        let mut pv = vec![0.0; m];
        for i in 0..m {
            let c = point.r[i];
            let a = (mu_r - RHO * c) / (2.0 * RHO);
            nv[i] = a + (a * a + mu_r * c / (2.0 * RHO)).sqrt();
            pv[i] = c + nv[i];
        }
        for i in 0..m {
            lay.push_e(i, -1.0, RHO, 0.0, f64::INFINITY);
            w.push(pv[i]);
            zl.push(mu_r / pv[i]);
            zu.push(0.0);
        }
        for i in 0..m {
            lay.push_e(i, 1.0, RHO, 0.0, f64::INFINITY);
            w.push(nv[i]);
            zl.push(mu_r / nv[i]);
            zu.push(0.0);
        }
        let xr = it.w[..n].to_vec();
        let dr2 = xr
            .iter()
            .map(|x| (1.0 / x.abs().max(1.0)).powi(2))
            .collect();
        let core = Core::new(
            lay,
            Obj::Proximal {
                zeta: mu_r.sqrt(),
                dr2,
                xr,
            },
        );
        log::debug!(
            "restoration: theta {:e} mu {mu:e} mu_r {mu_r:e}",
            point.theta
        );
        Self {
            core,
            it: Iterate {
                w,
                lam: vec![0.0; m],
                zl,
                zu,
            },
            mu: mu_r,
        }
    }

    /// What the restoration run `res` (ended at `self.it`) means for the
    /// original problem `orig`.
    pub(crate) fn finish(&self, ctx: &mut Ctx, orig: &Core, res: RunResult) -> RestoOutcome {
        let nw = orig.lay.nw();
        let m = orig.lay.m;
        let rit = &self.it;
        if log::log_enabled!(log::Level::Debug) {
            let o = match &res.outcome {
                Outcome::Done(s) => format!("{s:?}"),
                _ => "restored".to_string(),
            };
            log::debug!("restoration ended: {o}");
        }
        let back = |ctx: &mut Ctx| -> Option<(Iterate, Point, Derivs)> {
            let mut it = Iterate {
                w: rit.w[..nw].to_vec(),
                lam: vec![0.0; m],
                zl: rit.zl[..nw].to_vec(),
                zu: rit.zu[..nw].to_vec(),
            };
            if it.zl.iter().chain(&it.zu).any(|&z| z > BOUND_MULT_RESET) {
                for j in 0..nw {
                    it.zl[j] = if orig.has_l[j] { 1.0 } else { 0.0 };
                    it.zu[j] = if orig.has_u[j] { 1.0 } else { 0.0 };
                }
            }
            let p = orig.eval_point(ctx, &it.w)?;
            let d = orig.eval_derivs(ctx, &it.w)?;
            it.lam = ls_multipliers(ctx, orig, &it, &d);
            Some((it, p, d))
        };
        let w_orig = || rit.w[..nw].to_vec();
        let success_or_failure = |ctx: &mut Ctx, point: Option<Point>| match back(ctx) {
            Some((it, point, derivs)) => RestoOutcome::Success { it, point, derivs },
            None => RestoOutcome::Failed(Status::RestorationFailed, point, w_orig()),
        };
        match res.outcome {
            Outcome::Restored => success_or_failure(ctx, res.point),
            Outcome::Done(Status::Solved | Status::SolvedToAcceptableLevel) => {
                // A minimiser of the infeasibility: feasible means restoration
                // merely could not satisfy the filter.
                let feasible = res.point.as_ref().is_some_and(|p| {
                    let mut r = vec![0.0; m];
                    orig.lay.residual(&p.g, &rit.w[..nw], &mut r);
                    r.iter()
                        .zip(&ctx.ev.row_scale)
                        .all(|(r, s)| r.abs() / s <= ctx.opt.constr_viol_tol)
                });
                if feasible {
                    success_or_failure(ctx, res.point)
                } else {
                    RestoOutcome::Failed(Status::LocallyInfeasible, res.point, w_orig())
                }
            }
            Outcome::Done(s @ (Status::MaxIterations | Status::MaxTime | Status::Diverging)) => {
                RestoOutcome::Failed(s, res.point, w_orig())
            }
            Outcome::Done(_) | Outcome::NeedsRestoration => {
                RestoOutcome::Failed(Status::RestorationFailed, res.point, w_orig())
            }
        }
    }
}
