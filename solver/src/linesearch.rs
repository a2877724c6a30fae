//! Backtracking filter line search with second-order corrections
//! (Wächter & Biegler 2006, Algorithm A steps ).
//! Trial points whose evaluation fails (error, NaN, Inf) are treated as
//! rejected, so the search backs off out of the region where the problem
//! cannot be evaluated.

use crate::core::{Core, Ctx, Derivs, Iterate, Point};
use crate::filter::Filter;
use crate::kkt::Factor;

const GAMMA_THETA: f64 = 1e-5;
const GAMMA_PHI: f64 = 1e-8;
const DELTA: f64 = 1.0;
const S_THETA: f64 = 1.1;
const S_PHI: f64 = 2.3;
const ETA_PHI: f64 = 1e-8;
const GAMMA_ALPHA: f64 = 0.05;
const KAPPA_SOC: f64 = 0.99;
const MAX_SOC: usize = 4;
/// `θ <= NEGLIGIBLE θ_min` counts as essentially feasible (see `accept`).
const NEGLIGIBLE: f64 = 1e-2;
/// Backtracking steps before giving up (`α` has then shrunk by `2^-60`).
const MAX_TRIALS: usize = 60;

/// A search direction.
pub(crate) struct Dir {
    pub(crate) dw: Vec<f64>,
    pub(crate) dlam: Vec<f64>,
}

/// An accepted trial point.
pub(crate) struct Accepted {
    pub(crate) w: Vec<f64>,
    pub(crate) point: Point,
    pub(crate) derivs: Derivs,
    pub(crate) alpha: f64,
    /// The direction actually taken (the SOC one after a correction).
    pub(crate) dir: Dir,
    pub(crate) ls: usize,
    /// Whether the last rejected trial (if any) was rejected by the filter
    /// rather than by the sufficient-decrease tests.
    pub(crate) filter_rejected: bool,
}

/// Why the line search ended without a step.
pub(crate) enum LsFailure {
    /// Step size fell below `α_min`.
    TooSmall,
}

/// Current-point data the search needs.
pub(crate) struct LsInput<'a> {
    pub(crate) it: &'a Iterate,
    pub(crate) point: &'a Point,
    pub(crate) phi: f64,
    pub(crate) grad_phi: &'a [f64],
    pub(crate) r_w: &'a [f64],
    pub(crate) mu: f64,
    pub(crate) tau: f64,
    pub(crate) theta_min: f64,
}

fn trial_w(w: &[f64], dw: &[f64], a: f64) -> Vec<f64> {
    w.iter().zip(dw).map(|(w, d)| w + a * d).collect()
}

/// `Some(f_type)` when the trial is accepted.
#[allow(clippy::too_many_arguments)]
fn accept(
    filter: &Filter,
    theta: f64,
    phi: f64,
    gphi_d: f64,
    theta_t: f64,
    phi_t: f64,
    alpha: f64,
    theta_min: f64,
) -> Option<bool> {
    if !phi_t.is_finite() || !filter.acceptable(theta_t, phi_t) {
        return None;
    }
    let switching = gphi_d < 0.0 && alpha * (-gphi_d).powf(S_PHI) > DELTA * theta.powf(S_THETA);
    // Extension: at an essentially feasible point (θ <= 1e-2 θ_min) a descent
    // direction must give Armijo decrease; a tiny θ reduction alone must not
    // buy an arbitrary increase of the barrier objective.
    let negligible = theta <= NEGLIGIBLE * theta_min && gphi_d < 0.0;
    if (theta <= theta_min && switching) || negligible {
        (phi_t <= phi + ETA_PHI * alpha * gphi_d).then_some(true)
    } else if theta_t <= (1.0 - GAMMA_THETA) * theta || phi_t <= phi - GAMMA_PHI * theta {
        Some(false)
    } else {
        None
    }
}

/// Search along `dir` from `inp.it`, adding to `filter` on h-type steps.
pub(crate) fn search(
    ctx: &mut Ctx,
    core: &Core,
    inp: &LsInput,
    dir: Dir,
    factor: &Factor,
    filter: &mut Filter,
) -> Result<Accepted, LsFailure> {
    let w = &inp.it.w;
    let theta = inp.point.theta;
    let gphi_d: f64 = inp.grad_phi.iter().zip(&dir.dw).map(|(g, d)| g * d).sum();
    let alpha_min = if gphi_d < 0.0 {
        GAMMA_ALPHA
            * GAMMA_THETA
                .min(-GAMMA_PHI * theta / gphi_d)
                .min(DELTA * theta.powf(S_THETA) / (-gphi_d).powf(S_PHI))
    } else {
        GAMMA_ALPHA * GAMMA_THETA
    };
    let alpha_max = core.ftb_primal(w, &dir.dw, inp.tau);
    // Tiny step: accept without line search (IPOPT's `tiny_step_tol`).
    let tiny = w
        .iter()
        .zip(&dir.dw)
        .all(|(w, d)| d.abs() <= 10.0 * f64::EPSILON * (1.0 + w.abs()));
    let mut alpha = alpha_max;
    let mut ls = 0;
    log::trace!(
        "ls: theta {theta:e} phi {:e} gphi_d {gphi_d:e} alpha_max {alpha_max:e} alpha_min {alpha_min:e}",
        inp.phi
    );
    let mut filter_rejected = false;
    loop {
        ls += 1;
        let wt = trial_w(w, &dir.dw, alpha);
        if let Some(pt) = core.eval_point(ctx, &wt) {
            let phi_t = core.phi(&wt, &pt, inp.mu);
            if ls < 5 {
                log::trace!("  trial alpha {alpha:e} theta {:e} phi {phi_t:e}", pt.theta);
            }
            let verdict = if tiny {
                Some(true)
            } else {
                accept(
                    filter,
                    theta,
                    inp.phi,
                    gphi_d,
                    pt.theta,
                    phi_t,
                    alpha,
                    inp.theta_min,
                )
            };
            if let Some(f_type) = verdict {
                if let Some(derivs) = core.eval_derivs(ctx, &wt) {
                    if !f_type {
                        filter.add((1.0 - GAMMA_THETA) * theta, inp.phi - GAMMA_PHI * theta);
                    }
                    return Ok(Accepted {
                        w: wt,
                        point: pt,
                        derivs,
                        alpha,
                        dir,
                        ls,
                        filter_rejected,
                    });
                }
            } else {
                filter_rejected = !filter.acceptable(pt.theta, phi_t);
                if ls == 1
                    && pt.theta >= theta
                    && let Some(acc) = soc(ctx, core, inp, factor, filter, alpha, &pt, gphi_d, ls)
                {
                    return Ok(Accepted {
                        filter_rejected,
                        ..acc
                    });
                }
            }
        }
        alpha *= 0.5;
        if alpha < alpha_min || ls >= MAX_TRIALS {
            return Err(LsFailure::TooSmall);
        }
    }
}

/// Second-order corrections after a rejected full step.
#[allow(clippy::too_many_arguments)]
fn soc(
    ctx: &mut Ctx,
    core: &Core,
    inp: &LsInput,
    factor: &Factor,
    filter: &mut Filter,
    alpha0: f64,
    first: &Point,
    gphi_d: f64,
    ls: usize,
) -> Option<Accepted> {
    let w = &inp.it.w;
    let theta = inp.point.theta;
    let mut c_soc: Vec<f64> = inp
        .point
        .r
        .iter()
        .zip(&first.r)
        .map(|(r0, r1)| alpha0 * r0 + r1)
        .collect();
    let mut theta_old = first.theta;
    for _ in 0..MAX_SOC {
        let (dw, dlam) = factor.solve(inp.r_w, &c_soc)?;
        let a_soc = core.ftb_primal(w, &dw, inp.tau);
        let wt = trial_w(w, &dw, a_soc);
        let pt = core.eval_point(ctx, &wt)?;
        let phi_t = core.phi(&wt, &pt, inp.mu);
        if let Some(f_type) = accept(
            filter,
            theta,
            inp.phi,
            gphi_d,
            pt.theta,
            phi_t,
            alpha0,
            inp.theta_min,
        ) {
            let derivs = core.eval_derivs(ctx, &wt)?;
            if !f_type {
                filter.add((1.0 - GAMMA_THETA) * theta, inp.phi - GAMMA_PHI * theta);
            }
            return Some(Accepted {
                w: wt,
                point: pt,
                derivs,
                alpha: a_soc,
                dir: Dir { dw, dlam },
                ls,
                filter_rejected: true,
            });
        }
        if pt.theta > KAPPA_SOC * theta_old {
            return None;
        }
        theta_old = pt.theta;
        for (c, r) in c_soc.iter_mut().zip(&pt.r) {
            *c = a_soc * *c + r;
        }
    }
    None
}

/// The watchdog's reference: the iterate where it started, with the data the
/// acceptance tests need.
#[derive(Clone, Debug)]
pub(crate) struct Reference {
    pub(crate) theta: f64,
    pub(crate) phi: f64,
    /// `∇φ · d` of the direction computed there.
    pub(crate) gphi_d: f64,
    /// That direction's fraction-to-the-boundary step.
    pub(crate) alpha: f64,
    pub(crate) theta_min: f64,
}

/// The watchdog's trial step: the full fraction-to-the-boundary step along
/// `dir`, taken without the filter and sufficient-decrease tests (only the
/// evaluation must succeed).
pub(crate) fn full_step(ctx: &mut Ctx, core: &Core, inp: &LsInput, dir: Dir) -> Option<Accepted> {
    let alpha = core.ftb_primal(&inp.it.w, &dir.dw, inp.tau);
    let wt = trial_w(&inp.it.w, &dir.dw, alpha);
    let point = core.eval_point(ctx, &wt)?;
    if !core.phi(&wt, &point, inp.mu).is_finite() {
        return None;
    }
    let derivs = core.eval_derivs(ctx, &wt)?;
    Some(Accepted {
        w: wt,
        point,
        derivs,
        alpha,
        dir,
        ls: 1,
        filter_rejected: false,
    })
}

/// Whether a point `(theta_t, phi_t)` passes the usual acceptance tests as a
/// trial point of the reference iterate's line search (the watchdog's
/// success test).
pub(crate) fn acceptable_from(filter: &Filter, r: &Reference, theta_t: f64, phi_t: f64) -> bool {
    accept(
        filter,
        r.theta,
        r.phi,
        r.gphi_d,
        theta_t,
        phi_t,
        r.alpha,
        r.theta_min,
    )
    .is_some()
}

/// Add the current point's corner to the filter (before restoration).
pub(crate) fn add_current(filter: &mut Filter, theta: f64, phi: f64) {
    filter.add((1.0 - GAMMA_THETA) * theta, phi - GAMMA_PHI * theta);
}
