//! The driver: runs the interior-point loop on the original problem and,
//! whenever its line search fails, a restoration phase (the same loop on
//! the problem `restoration` builds, stopped by a [`RestoTarget`]), then
//! resumes the original loop from the restored point. `ipm` knows nothing
//! of `restoration` and `restoration` runs no loop: no import circle.

use crate::core::{Core, Ctx, Iterate, Point};
use crate::filter::Filter;
use crate::ipm::{Loop, Outcome, RunResult};
use crate::resto_target::RestoTarget;
use crate::restoration::{Phase, RestoOutcome};

/// Solve the (scaled) problem `core` from `it` with barrier parameter `mu0`.
pub(crate) fn optimise(ctx: &mut Ctx, core: &Core, it: &mut Iterate, mu0: f64) -> RunResult {
    let mut lp = match Loop::new(ctx, core, it, mu0, None) {
        Ok(lp) => lp,
        Err(res) => return res,
    };
    loop {
        match lp.run(ctx, it) {
            Outcome::NeedsRestoration => {
                match restore(ctx, core, it, lp.point(), lp.mu(), lp.filter()) {
                    RestoOutcome::Success {
                        it: new_it,
                        point,
                        derivs,
                    } => {
                        *it = new_it;
                        lp.resume(point, derivs);
                    }
                    RestoOutcome::Failed(status, p, w) => return lp.fail(it, status, p, w),
                }
            }
            outcome => return lp.finish(outcome),
        }
    }
}

/// One restoration phase from `it` (values `point`) of the original problem
/// `orig`, with its barrier parameter `mu` and `filter`.
fn restore(
    ctx: &mut Ctx,
    orig: &Core,
    it: &Iterate,
    point: &Point,
    mu: f64,
    filter: &Filter,
) -> RestoOutcome {
    let mut phase = Phase::new(orig, it, point, mu);
    let target = RestoTarget::new(orig, filter, mu, point.theta);
    let was = ctx.in_restoration;
    ctx.in_restoration = true;
    // With a target the loop never asks for restoration: a failed
    // restoration line search ends it with `RestorationFailed`.
    let res = match Loop::new(ctx, &phase.core, &phase.it, phase.mu, Some(&target)) {
        Ok(mut lp) => {
            let outcome = lp.run(ctx, &mut phase.it);
            lp.finish(outcome)
        }
        Err(res) => res,
    };
    ctx.in_restoration = was;
    phase.finish(ctx, orig, res)
}
