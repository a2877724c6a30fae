//! The loop's log line and its stopping tests (convergence, the acceptable
//! level and the tiny-step stop, restoration's target, divergence, limits):
//! the part of `Loop::iteration` that runs before any step is computed.

use super::{Loop, Outcome};
use crate::core::{Ctx, Iterate, Obj};
use crate::mu::Errors;
use crate::solution::{IterLog, Status};

/// Consecutive steps below `10 ε (1 + |w|)` in every component that end the
/// run at an acceptable point once `μ` is at its floor.
const TINY_STEPS_STOP: usize = 2;

impl Loop<'_> {
    /// Append the iteration's log line.
    pub(super) fn log(&self, ctx: &mut Ctx, err: &Errors) {
        let in_resto = !matches!(self.core.obj, Obj::Original);
        let (ad, ap, dn, ls, rg) = self.last;
        let objective = if in_resto {
            self.point.fx
        } else {
            self.point.fx / ctx.ev.obj_scale
        };
        ctx.push_log(IterLog {
            iter: ctx.iter,
            restoration: in_resto,
            objective,
            inf_pr: err.primal_unscaled,
            inf_du: err.dual_unscaled,
            mu: self.mu_up.mu,
            d_norm: dn,
            regularization: rg,
            alpha_du: ad,
            alpha_pr: ap,
            ls,
        });
    }

    /// Restoration's target, convergence, the acceptable level, divergence
    /// and the limits.
    pub(super) fn termination(
        &mut self,
        ctx: &mut Ctx,
        it: &Iterate,
        err: &Errors,
    ) -> Option<Outcome> {
        let opt = ctx.opt;
        if let Some(t) = self.target
            && t.reached(ctx, &it.w, &self.point)
        {
            return Some(Outcome::Restored);
        }
        let converged = err.e0 <= opt.tol
            && err.primal_unscaled <= opt.constr_viol_tol
            && err.dual_unscaled <= opt.dual_inf_tol
            && err.compl_unscaled <= opt.compl_inf_tol;
        if converged {
            return Some(Outcome::Done(Status::Solved));
        }
        if err.e0 <= opt.acceptable_tol {
            self.n_acceptable += 1;
            // Tiny steps at the μ floor: no further progress is possible
            // (IPOPT stops there too, "search direction becomes too small").
            let stalled = self.tiny_steps >= TINY_STEPS_STOP && self.mu_up.at_floor();
            if self.n_acceptable >= opt.acceptable_iter || stalled {
                return Some(Outcome::Done(Status::SolvedToAcceptableLevel));
            }
        } else {
            self.n_acceptable = 0;
        }
        let n = self.core.n();
        let status = if it.w[..n]
            .iter()
            .any(|v| v.abs() > opt.diverging_iterates_tol)
        {
            Status::Diverging
        } else if ctx.iter >= opt.max_iter {
            Status::MaxIterations
        } else if ctx.start.elapsed() >= opt.max_wall_time {
            Status::MaxTime
        } else {
            return None;
        };
        Some(Outcome::Done(status))
    }
}
