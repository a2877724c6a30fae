//! The watchdog (IPOPT's `watchdog_shortened_iter_trigger`,
//! `watchdog_trial_iter_max`): after [`TRIGGER`] shortened steps in a row
//! the loop stores its iterate and takes up to [`TRIALS`] full
//! fraction-to-the-boundary steps without the acceptance tests; the first
//! one acceptable from the stored iterate ends it, else the loop goes back
//! to the stored iterate and searches from it as usual.

use crate::core::{Core, Derivs, Iterate, Point};
use crate::filter::Filter;
use crate::lbfgs::Lbfgs;
use crate::linesearch::{self, Accepted, Reference};

/// Shortened steps in a row (more than one trial) that start the watchdog.
pub(crate) const TRIGGER: usize = 10;
/// Full steps tried before the stored iterate is restored.
const TRIALS: usize = 3;

/// The watchdog's saved state.
pub(crate) struct Watch {
    pub(crate) it: Iterate,
    pub(crate) point: Point,
    pub(crate) derivs: Derivs,
    reference: Reference,
    /// The barrier parameter it was started with.
    pub(crate) mu: f64,
    trials: usize,
    /// The quasi-Newton memory at the stored iterate (the trial steps'
    /// pairs are discarded with them).
    pub(crate) lbfgs: Option<Lbfgs>,
}

impl Watch {
    /// Store the current iterate with its search `reference`.
    pub(crate) fn new(
        it: &Iterate,
        point: &Point,
        derivs: &Derivs,
        reference: Reference,
        mu: f64,
        lbfgs: Option<&Lbfgs>,
    ) -> Self {
        Self {
            it: it.clone(),
            point: point.clone(),
            derivs: derivs.clone(),
            reference,
            mu,
            trials: 0,
            lbfgs: lbfgs.cloned(),
        }
    }
}

/// The watchdog's judgement of one trial step.
pub(crate) enum Verdict {
    /// Acceptable from the stored iterate: the watchdog ends, the step is kept.
    Succeeded,
    /// Not yet acceptable; more trials left: the step is kept.
    Trying,
    /// No step or no trials left: the stored state to go back to.
    Failed(Box<Watch>),
}

/// Judge the trial step `searched` of the active watchdog in `watch` (which
/// is cleared unless the verdict is [`Verdict::Trying`]).
pub(crate) fn judge(
    watch: &mut Option<Watch>,
    filter: &Filter,
    core: &Core,
    searched: &Option<Accepted>,
    mu: f64,
) -> Verdict {
    let Some(wd) = watch.as_mut() else {
        return Verdict::Trying;
    };
    let ok = searched.as_ref().is_some_and(|acc| {
        let phi_t = core.phi(&acc.w, &acc.point, mu);
        linesearch::acceptable_from(filter, &wd.reference, acc.point.theta, phi_t)
    });
    wd.trials += 1;
    if ok {
        log::debug!("watchdog succeeded after {} trial steps", wd.trials);
        *watch = None;
        Verdict::Succeeded
    } else if searched.is_none() || wd.trials >= TRIALS {
        log::debug!("watchdog failed after {} trial steps", wd.trials);
        match watch.take() {
            Some(stored) => Verdict::Failed(Box::new(stored)),
            None => Verdict::Trying,
        }
    } else {
        Verdict::Trying
    }
}
