//! The main interior-point loop (Wächter & Biegler 2006, Algorithm A).

use std::time::Instant;

use crate::core::{Core, Ctx, Derivs, Iterate, Obj, Point};
use crate::filter::Filter;
use crate::inertia::factor_with_correction;
use crate::kkt::KktSystem;
use crate::lbfgs::Lbfgs;
use crate::linesearch::{self, Dir, LsInput};
use crate::mu::{BarrierUpdate, Errors};
use crate::options::HessianApprox;
use crate::resto_target::{RestoOutcome, RestoTarget, Restorer};
use crate::solution::{IterLog, Status};

/// `κ_Σ`: bound multipliers stay within `[μ/(κ_Σ s), κ_Σ μ/s]`.
const KAPPA_SIGMA: f64 = 1e10;

/// Successive filter-blocked iterations that trigger a filter reset.
const FILTER_RESET_TRIGGER: usize = 5;
/// Filter resets allowed per run.
const MAX_FILTER_RESETS: usize = 5;
/// A step found after more than this many trials (`α <= α_max / 2^7`) is
/// heavily shortened ...
const CREEP_TRIALS: usize = 8;
/// ... and this many such steps in a row at an infeasible point (`θ > θ_min`)
/// send the iterate to restoration (the count of IPOPT's watchdog trigger).
const CREEP_ITERS: usize = 10;
/// Watchdog (IPOPT's `watchdog_shortened_iter_trigger`): after this many
/// shortened steps in a row (more than one trial) ...
const WATCHDOG_TRIGGER: usize = 10;
/// ... up to this many full steps are taken without the acceptance tests
/// (`watchdog_trial_iter_max`); if none of them is acceptable from the
/// iterate where the watchdog started, that iterate is restored and searched
/// from as usual.
const WATCHDOG_TRIALS: usize = 3;
/// Consecutive steps below `10 ε (1 + |w|)` in every component that end the
/// run at an acceptable point once `μ` is at its floor.
const TINY_STEPS_STOP: usize = 2;

/// How a run of the loop ended.
pub(crate) enum Outcome {
    /// A final status.
    Done(Status),
    /// Restoration reached its target (only with a `RestoTarget`).
    Restored,
}

/// The state the loop ends with.
pub(crate) struct RunResult {
    pub(crate) outcome: Outcome,
    pub(crate) point: Option<Point>,
    /// Unscaled dual infeasibility at the last iterate.
    pub(crate) dual_inf: f64,
}

fn reset_z(core: &Core, it: &mut Iterate, mu: f64) {
    let (sl, su) = core.slacks(&it.w);
    for j in 0..it.w.len() {
        if core.has_l[j] {
            it.zl[j] = it.zl[j].clamp(mu / (KAPPA_SIGMA * sl[j]), KAPPA_SIGMA * mu / sl[j]);
        }
        if core.has_u[j] {
            it.zu[j] = it.zu[j].clamp(mu / (KAPPA_SIGMA * su[j]), KAPPA_SIGMA * mu / su[j]);
        }
    }
}

fn max_step(dw: &[f64]) -> f64 {
    dw.iter().fold(0.0f64, |a, v| a.max(v.abs()))
}

/// The watchdog's saved state.
struct Watch {
    it: Iterate,
    point: Point,
    derivs: Derivs,
    reference: linesearch::Reference,
    mu: f64,
    trials: usize,
    /// The quasi-Newton memory at the stored iterate (the trial steps'
    /// pairs are discarded with them).
    lbfgs: Option<Lbfgs>,
}

/// Lagrangian gradient in `x`: `∇f + J^T λ`.
fn grad_lag_x(core: &Core, d: &Derivs, lam: &[f64]) -> Vec<f64> {
    let a = core.at_lam(d, lam);
    (0..core.n()).map(|j| d.grad[j] + a[j]).collect()
}

/// Run the loop from `it` with barrier parameter `mu0`.
pub(crate) fn run(
    ctx: &mut Ctx,
    core: &Core,
    it: &mut Iterate,
    mu0: f64,
    target: Option<&RestoTarget>,
    restore: Restorer,
) -> RunResult {
    let opt = ctx.opt;
    let n = core.n();
    let Some(mut point) = core.eval_point(ctx, &it.w) else {
        return RunResult {
            outcome: Outcome::Done(Status::EvaluationError),
            point: None,
            dual_inf: f64::NAN,
        };
    };
    let Some(mut derivs) = core.eval_derivs(ctx, &it.w) else {
        return RunResult {
            outcome: Outcome::Done(Status::EvaluationError),
            point: Some(point),
            dual_inf: f64::NAN,
        };
    };
    let theta0 = point.theta;
    let theta_max = 1e4 * theta0.max(1.0);
    let theta_min = 1e-4 * theta0.max(1.0);
    let mut filter = Filter::new(theta_max);
    let mut mu_up = BarrierUpdate::new(opt, mu0);
    let mut lbfgs = match opt.hessian {
        HessianApprox::LimitedMemory { memory } => Some(Lbfgs::new(memory)),
        HessianApprox::Exact => None,
    };
    let mut linsol = ctx.backend.solver();
    let mut creep = 0usize;
    let (mut shortened, mut watch, mut watch_blocked) = (0usize, None::<Watch>, false);
    let mut tiny_steps = 0usize;
    let mut delta_w_last = 0.0;
    let mut n_acceptable = 0;
    // IPOPT's filter-reset heuristic (`filter_reset_trigger`, `max_filter_resets`).
    let (mut filter_blocked, mut filter_resets) = (0usize, 0usize);
    let mut last = (0.0, 0.0, 0.0, 0usize, 0.0);
    let done = |outcome, point, dual_inf: f64| RunResult {
        outcome,
        point: Some(point),
        dual_inf,
    };
    loop {
        let err = Errors::compute(core, it, &point, &derivs, ctx);
        let in_resto = !matches!(core.obj, Obj::Original);
        let (ad, ap, dn, ls, rg) = last;
        let objective = if in_resto {
            point.fx
        } else {
            point.fx / ctx.ev.obj_scale
        };
        ctx.push_log(IterLog {
            iter: ctx.iter,
            restoration: in_resto,
            objective,
            inf_pr: err.primal_unscaled,
            inf_du: err.dual_unscaled,
            mu: mu_up.mu,
            d_norm: dn,
            regularization: rg,
            alpha_du: ad,
            alpha_pr: ap,
            ls,
        });
        if let Some(t) = target
            && t.reached(ctx, &it.w, &point)
        {
            return done(Outcome::Restored, point, err.dual_unscaled);
        }
        // Termination tests.
        let converged = err.e0 <= opt.tol
            && err.primal_unscaled <= opt.constr_viol_tol
            && err.dual_unscaled <= opt.dual_inf_tol
            && err.compl_unscaled <= opt.compl_inf_tol;
        if converged {
            return done(Outcome::Done(Status::Solved), point, err.dual_unscaled);
        }
        if err.e0 <= opt.acceptable_tol {
            n_acceptable += 1;
            // Tiny steps at the μ floor: no further progress is possible
            // (IPOPT stops there too, "search direction becomes too small").
            let stalled = tiny_steps >= TINY_STEPS_STOP && mu_up.at_floor();
            if n_acceptable >= opt.acceptable_iter || stalled {
                return done(
                    Outcome::Done(Status::SolvedToAcceptableLevel),
                    point,
                    err.dual_unscaled,
                );
            }
        } else {
            n_acceptable = 0;
        }
        if it.w[..n]
            .iter()
            .any(|v| v.abs() > opt.diverging_iterates_tol)
        {
            return done(Outcome::Done(Status::Diverging), point, err.dual_unscaled);
        }
        if ctx.iter >= opt.max_iter {
            return done(
                Outcome::Done(Status::MaxIterations),
                point,
                err.dual_unscaled,
            );
        }
        if ctx.start.elapsed() >= opt.max_wall_time {
            return done(Outcome::Done(Status::MaxTime), point, err.dual_unscaled);
        }
        // Barrier parameter.
        if mu_up.update(core, it, &point, &derivs, &err, ctx) {
            filter = Filter::new(theta_max);
        }
        let mu = mu_up.mu;
        let tau = (1.0 - mu).max(0.99);
        // Hessian and KKT factorisation.
        let hess = match &lbfgs {
            None => match core.hessian(ctx, &it.w[..n], &it.lam) {
                Some(h) => h,
                None => {
                    return done(
                        Outcome::Done(Status::EvaluationError),
                        point,
                        err.dual_unscaled,
                    );
                }
            },
            Some(l) => {
                let mut b = l.matrix(n);
                for (j, d) in core.known_hessian_diag().iter().enumerate() {
                    b[(j, j)] += d;
                }
                ctx.backend.dense_hessian(&b)
            }
        };
        let t_la = Instant::now();
        let sigma = core.sigma(it);
        let sys = KktSystem::new(&core.lay, &hess, &sigma, &derivs.jac);
        let fac = factor_with_correction(
            &sys,
            linsol.as_mut(),
            mu,
            &mut delta_w_last,
            &mut ctx.ev.stats.n_factorizations,
        );
        let gphi = core.grad_phi(&it.w, &derivs, mu);
        let atl = core.at_lam(&derivs, &it.lam);
        let r_w: Vec<f64> = gphi.iter().zip(&atl).map(|(a, b)| a + b).collect();
        let dir = fac.as_ref().and_then(|(f, _)| f.solve(&r_w, &point.r));
        ctx.ev.add_linalg_time(t_la.elapsed());
        ctx.iter += 1;
        if ctx.in_restoration {
            ctx.ev.stats.restoration_iterations += 1;
        }
        let phi = core.phi(&it.w, &point, mu);
        if watch.as_ref().is_some_and(|w| w.mu != mu) {
            // The barrier problem changed: the reference no longer applies.
            watch = None;
        }
        if watch.is_none()
            && !watch_blocked
            && shortened >= WATCHDOG_TRIGGER
            && target.is_none()
            && let Some((dw, _)) = &dir
        {
            log::debug!(
                "watchdog after {shortened} shortened steps at theta {:e}",
                point.theta
            );
            watch = Some(Watch {
                it: it.clone(),
                point: point.clone(),
                derivs: derivs.clone(),
                reference: linesearch::Reference {
                    theta: point.theta,
                    phi,
                    gphi_d: gphi.iter().zip(dw).map(|(g, d)| g * d).sum(),
                    alpha: core.ftb_primal(&it.w, dw, tau),
                    theta_min,
                },
                mu,
                trials: 0,
                lbfgs: lbfgs.clone(),
            });
        }
        watch_blocked = false;
        let mut searched = match (&fac, dir) {
            (Some((f, _)), Some((dw, dlam))) => {
                let inp = LsInput {
                    it,
                    point: &point,
                    phi,
                    grad_phi: &gphi,
                    r_w: &r_w,
                    mu,
                    tau,
                    theta_min,
                };
                let d = Dir { dw, dlam };
                if watch.is_some() {
                    linesearch::full_step(ctx, core, &inp, d)
                } else {
                    linesearch::search(ctx, core, &inp, d, f, &mut filter).ok()
                }
            }
            _ => None,
        };
        if let Some(wd) = watch.as_mut() {
            let ok = searched.as_ref().is_some_and(|acc| {
                let phi_t = core.phi(&acc.w, &acc.point, mu);
                linesearch::acceptable_from(&filter, &wd.reference, acc.point.theta, phi_t)
            });
            wd.trials += 1;
            if ok {
                log::debug!("watchdog succeeded after {} trial steps", wd.trials);
                watch = None;
                shortened = 0;
            } else if searched.is_none() || wd.trials >= WATCHDOG_TRIALS {
                // Back to the stored iterate; search from it as usual.
                log::debug!("watchdog failed after {} trial steps", wd.trials);
                let reg = fac.as_ref().map_or(0.0, |(_, dw)| *dw);
                let wd = watch.take().expect("watchdog active");
                *it = wd.it;
                point = wd.point;
                derivs = wd.derivs;
                lbfgs = wd.lbfgs;
                shortened = 0;
                creep = 0;
                watch_blocked = true;
                last = (0.0, 0.0, 0.0, 0, reg);
                continue;
            }
        } else {
            match &searched {
                Some(acc) if acc.ls > 1 => shortened += 1,
                _ => shortened = 0,
            }
        }
        let reg = fac.as_ref().map_or(0.0, |(_, dw)| *dw);
        // Creep detection: a run of heavily shortened steps at an infeasible
        // point is treated like a failed line search (restoration).
        match &searched {
            Some(acc) if acc.ls > CREEP_TRIALS => creep += 1,
            _ => creep = 0,
        }
        if creep >= CREEP_ITERS && point.theta > theta_min && target.is_none() {
            log::debug!("creeping for {creep} iterations at theta {:e}", point.theta);
            searched = None;
            creep = 0;
        }
        let Some(acc) = searched else {
            // Line search failed: first leave the adaptive mode, then
            // feasibility restoration.
            if mu_up.leave_free_mode(&err) {
                filter = Filter::new(theta_max);
                last = (0.0, 0.0, 0.0, 0, reg);
                continue;
            }
            if target.is_some() {
                return done(
                    Outcome::Done(Status::RestorationFailed),
                    point,
                    err.dual_unscaled,
                );
            }
            linesearch::add_current(&mut filter, point.theta, phi);
            match restore(ctx, core, it, &point, mu, &filter) {
                RestoOutcome::Success {
                    it: new_it,
                    point: p,
                    derivs: d,
                } => {
                    *it = new_it;
                    point = p;
                    derivs = d;
                    last = (0.0, 0.0, 0.0, 0, reg);
                    continue;
                }
                RestoOutcome::Failed(status, p, w) => {
                    it.w = w;
                    if let Some(mut p) = p {
                        p.r.truncate(core.lay.m);
                        core.lay.residual(&p.g, &it.w, &mut p.r);
                        p.theta = p.r.iter().map(|v| v.abs()).sum();
                        point = p;
                    }
                    return done(Outcome::Done(status), point, err.dual_unscaled);
                }
            }
        };
        if acc.filter_rejected {
            filter_blocked += 1;
            if filter_blocked >= FILTER_RESET_TRIGGER && filter_resets < MAX_FILTER_RESETS {
                filter = Filter::new(theta_max);
                filter_resets += 1;
                filter_blocked = 0;
            }
        } else {
            filter_blocked = 0;
        }
        // Accept: primal, constraint multipliers, bound multipliers.
        let (sl, su) = core.slacks(&it.w);
        let dw = &acc.dir.dw;
        let mut dzl = vec![0.0; it.w.len()];
        let mut dzu = vec![0.0; it.w.len()];
        let mut alpha_z: f64 = 1.0;
        for j in 0..it.w.len() {
            if core.has_l[j] {
                dzl[j] = mu / sl[j] - it.zl[j] - it.zl[j] / sl[j] * dw[j];
                if dzl[j] < 0.0 {
                    alpha_z = alpha_z.min(-tau * it.zl[j] / dzl[j]);
                }
            }
            if core.has_u[j] {
                dzu[j] = mu / su[j] - it.zu[j] + it.zu[j] / su[j] * dw[j];
                if dzu[j] < 0.0 {
                    alpha_z = alpha_z.min(-tau * it.zu[j] / dzu[j]);
                }
            }
        }
        let old_x = it.w[..n].to_vec();
        let new_lam: Vec<f64> = it
            .lam
            .iter()
            .zip(&acc.dir.dlam)
            .map(|(l, d)| l + acc.alpha * d)
            .collect();
        if let Some(l) = lbfgs.as_mut() {
            let g_old = grad_lag_x(core, &derivs, &new_lam);
            let g_new = grad_lag_x(core, &acc.derivs, &new_lam);
            let s: Vec<f64> = (0..n).map(|j| acc.w[j] - old_x[j]).collect();
            let y: Vec<f64> = (0..n).map(|j| g_new[j] - g_old[j]).collect();
            l.update(&s, &y);
        }
        it.w = acc.w;
        it.lam = new_lam;
        for j in 0..it.w.len() {
            it.zl[j] += alpha_z * dzl[j];
            it.zu[j] += alpha_z * dzu[j];
        }
        reset_z(core, it, mu);
        let tiny = acc
            .dir
            .dw
            .iter()
            .zip(&it.w)
            .all(|(d, w)| d.abs() <= 10.0 * f64::EPSILON * (1.0 + w.abs()));
        tiny_steps = if tiny { tiny_steps + 1 } else { 0 };
        point = acc.point;
        derivs = acc.derivs;
        last = (alpha_z, acc.alpha, max_step(dw), acc.ls, reg);
    }
}
