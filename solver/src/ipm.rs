//! The main interior-point loop (Wächter & Biegler 2006, Algorithm A), as a
//! resumable state machine: [`Loop::run`] iterates until a final status,
//! until restoration's target is reached, or until the line search fails
//! and the iterate needs a restoration phase, which the driver
//! (`driver.rs`) runs before it calls [`Loop::resume`]. One iteration is
//! [`Loop::iteration`]: log and test, update `μ`, factorise and search
//! ([`Loop::search`]), judge the watchdog's trial, detect creep, accept.

use std::time::Instant;

use crate::core::{Core, Ctx, Derivs, Iterate, Point};
use crate::filter::Filter;
use crate::inertia::factor_with_correction;
use crate::kkt::{KktSystem, LinearSolver};
use crate::lbfgs::Lbfgs;
use crate::linesearch::{self, Accepted, Dir, LsInput};
use crate::mu::{BarrierUpdate, Errors};
use crate::options::{HessianApprox, Regularization};
use crate::resto_target::RestoTarget;
use crate::solution::Status;
use crate::watchdog::{self, Verdict, Watch};
use crate::zstep;

mod stop;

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

/// Why [`Loop::run`] returned.
pub(crate) enum Outcome {
    /// A final status.
    Done(Status),
    /// Restoration reached its target (only with a `RestoTarget`).
    Restored,
    /// The line search failed on the original problem: the driver runs a
    /// restoration phase from [`Loop::point`] and then calls
    /// [`Loop::resume`] or [`Loop::fail`].
    NeedsRestoration,
}

/// The state a run ends with.
pub(crate) struct RunResult {
    pub(crate) outcome: Outcome,
    pub(crate) point: Option<Point>,
    /// Unscaled dual infeasibility at the last iterate.
    pub(crate) dual_inf: f64,
}

/// What one iteration leads to.
enum Next {
    /// Go on with the next iteration.
    Continue,
    /// Return from [`Loop::run`].
    Stop(Outcome),
}

/// The loop's state between iterations.
pub(crate) struct Loop<'c> {
    core: &'c Core,
    target: Option<&'c RestoTarget<'c>>,
    point: Point,
    derivs: Derivs,
    theta_max: f64,
    theta_min: f64,
    filter: Filter,
    mu_up: BarrierUpdate,
    lbfgs: Option<Lbfgs>,
    linsol: Box<dyn LinearSolver>,
    creep: usize,
    /// Shortened steps in a row (the watchdog's trigger count).
    shortened: usize,
    watch: Option<Watch>,
    /// The watchdog just failed: do not restart it at once.
    watch_blocked: bool,
    tiny_steps: usize,
    delta_w_last: f64,
    n_acceptable: usize,
    // IPOPT's filter-reset heuristic (`filter_reset_trigger`, `max_filter_resets`).
    filter_blocked: usize,
    filter_resets: usize,
    /// `(α_z, α, ‖d‖∞, trials, δw)` of the last step, for the log.
    last: (f64, f64, f64, usize, f64),
    /// Unscaled dual infeasibility of the last logged iterate.
    dual_inf: f64,
    /// `φ` at the current iterate for the current `μ`.
    phi: f64,
    /// The last factorisation's `δw` (the log's `lg(rg)` after a restart).
    reg: f64,
}

/// Lagrangian gradient in `x`: `∇f + J^T λ`.
fn grad_lag_x(core: &Core, d: &Derivs, lam: &[f64]) -> Vec<f64> {
    let a = core.at_lam(d, lam);
    (0..core.n()).map(|j| d.grad[j] + a[j]).collect()
}

fn max_step(dw: &[f64]) -> f64 {
    dw.iter().fold(0.0f64, |a, v| a.max(v.abs()))
}

impl<'c> Loop<'c> {
    /// Start from `it` with barrier parameter `mu0`; with a `target` this is
    /// a restoration run. `Err` when the start cannot be evaluated.
    pub(crate) fn new(
        ctx: &mut Ctx,
        core: &'c Core,
        it: &Iterate,
        mu0: f64,
        target: Option<&'c RestoTarget<'c>>,
    ) -> Result<Self, RunResult> {
        let failed = |point| RunResult {
            outcome: Outcome::Done(Status::EvaluationError),
            point,
            dual_inf: f64::NAN,
        };
        let Some(point) = core.eval_point(ctx, &it.w) else {
            return Err(failed(None));
        };
        let Some(derivs) = core.eval_derivs(ctx, &it.w) else {
            return Err(failed(Some(point)));
        };
        let theta0 = point.theta;
        let theta_max = 1e4 * theta0.max(1.0);
        let opt = ctx.opt;
        Ok(Self {
            core,
            target,
            point,
            derivs,
            theta_max,
            theta_min: 1e-4 * theta0.max(1.0),
            filter: Filter::new(theta_max),
            mu_up: BarrierUpdate::new(opt, mu0),
            lbfgs: match opt.hessian {
                HessianApprox::LimitedMemory { memory } => Some(Lbfgs::new(memory)),
                HessianApprox::Exact => None,
            },
            linsol: ctx.backend.solver(),
            creep: 0,
            shortened: 0,
            watch: None,
            watch_blocked: false,
            tiny_steps: 0,
            delta_w_last: 0.0,
            n_acceptable: 0,
            filter_blocked: 0,
            filter_resets: 0,
            last: (0.0, 0.0, 0.0, 0, 0.0),
            dual_inf: f64::NAN,
            phi: f64::NAN,
            reg: 0.0,
        })
    }

    /// Iterate until the loop stops or needs restoration.
    pub(crate) fn run(&mut self, ctx: &mut Ctx, it: &mut Iterate) -> Outcome {
        loop {
            if let Next::Stop(outcome) = self.iteration(ctx, it) {
                return outcome;
            }
        }
    }

    /// The current iterate's values.
    pub(crate) fn point(&self) -> &Point {
        &self.point
    }

    /// The current barrier parameter.
    pub(crate) fn mu(&self) -> f64 {
        self.mu_up.mu
    }

    /// The filter (the current point's corner already added when
    /// restoration was asked for).
    pub(crate) fn filter(&self) -> &Filter {
        &self.filter
    }

    /// Go on from the point a restoration phase returned (its iterate is
    /// already in `it`).
    pub(crate) fn resume(&mut self, point: Point, derivs: Derivs) {
        self.point = point;
        self.derivs = derivs;
        self.last = (0.0, 0.0, 0.0, 0, self.reg);
    }

    /// End after a failed restoration phase: its status, the last
    /// restoration point's values `p` and its `w` (original layout).
    pub(crate) fn fail(
        mut self,
        it: &mut Iterate,
        status: Status,
        p: Option<Point>,
        w: Vec<f64>,
    ) -> RunResult {
        it.w = w;
        if let Some(mut p) = p {
            p.r.truncate(self.core.lay.m);
            self.core.lay.residual(&p.g, &it.w, &mut p.r);
            p.theta = p.r.iter().map(|v| v.abs()).sum();
            self.point = p;
        }
        self.finish(Outcome::Done(status))
    }

    /// The result of a run that ended with `outcome`.
    pub(crate) fn finish(self, outcome: Outcome) -> RunResult {
        RunResult {
            outcome,
            point: Some(self.point),
            dual_inf: self.dual_inf,
        }
    }

    /// One iteration.
    fn iteration(&mut self, ctx: &mut Ctx, it: &mut Iterate) -> Next {
        let err = Errors::compute(self.core, it, &self.point, &self.derivs, ctx);
        self.dual_inf = err.dual_unscaled;
        self.log(ctx, &err);
        if let Some(outcome) = self.termination(ctx, it, &err) {
            return Next::Stop(outcome);
        }
        if self
            .mu_up
            .update(self.core, it, &self.point, &self.derivs, &err, ctx)
        {
            self.filter = Filter::new(self.theta_max);
        }
        let mu = self.mu_up.mu;
        let tau = (1.0 - mu).max(0.99);
        let Some(mut searched) = self.search(ctx, it, mu, tau) else {
            return Next::Stop(Outcome::Done(Status::EvaluationError));
        };
        if self.watch.is_some() {
            match watchdog::judge(&mut self.watch, &self.filter, self.core, &searched, mu) {
                Verdict::Succeeded => self.shortened = 0,
                Verdict::Trying => {}
                Verdict::Failed(wd) => {
                    let wd = *wd;
                    // Back to the stored iterate; search from it as usual.
                    *it = wd.it;
                    self.point = wd.point;
                    self.derivs = wd.derivs;
                    self.lbfgs = wd.lbfgs;
                    self.shortened = 0;
                    self.creep = 0;
                    self.watch_blocked = true;
                    self.last = (0.0, 0.0, 0.0, 0, self.reg);
                    return Next::Continue;
                }
            }
        } else {
            match &searched {
                Some(acc) if acc.ls > 1 => self.shortened += 1,
                _ => self.shortened = 0,
            }
        }
        // Creep detection: a run of heavily shortened steps at an infeasible
        // point is treated like a failed line search (restoration).
        match &searched {
            Some(acc) if acc.ls > CREEP_TRIALS => self.creep += 1,
            _ => self.creep = 0,
        }
        if self.creep >= CREEP_ITERS && self.point.theta > self.theta_min && self.target.is_none() {
            log::debug!(
                "creeping for {} iterations at theta {:e}",
                self.creep,
                self.point.theta
            );
            searched = None;
            self.creep = 0;
        }
        match searched {
            Some(acc) => {
                self.accept(it, acc, mu, tau);
                Next::Continue
            }
            None => self.search_failed(&err),
        }
    }

    /// Factorise the KKT system (with inertia correction), compute the
    /// direction, maybe start the watchdog, and search along it (the
    /// watchdog's full step while it is active). `None` when the Hessian
    /// cannot be evaluated; `Some(None)` when no step was found.
    fn search(
        &mut self,
        ctx: &mut Ctx,
        it: &Iterate,
        mu: f64,
        tau: f64,
    ) -> Option<Option<Accepted>> {
        let core = self.core;
        let n = core.n();
        let hess = match &self.lbfgs {
            None => core.hessian(ctx, &it.w[..n], &it.lam)?,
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
        let mut sys = KktSystem::new(&core.lay, &hess, &sigma, &self.derivs.jac);
        if ctx.opt.regularization == Regularization::Scaled {
            sys = sys.with_scaled_regularization();
        }
        let fac = factor_with_correction(
            &sys,
            self.linsol.as_mut(),
            mu,
            &mut self.delta_w_last,
            &mut ctx.ev.stats.n_factorizations,
        );
        let gphi = core.grad_phi(&it.w, &self.derivs, mu);
        let atl = core.at_lam(&self.derivs, &it.lam);
        let r_w: Vec<f64> = gphi.iter().zip(&atl).map(|(a, b)| a + b).collect();
        let dir = fac.as_ref().and_then(|(f, _)| f.solve(&r_w, &self.point.r));
        ctx.ev.add_linalg_time(t_la.elapsed());
        ctx.iter += 1;
        if ctx.in_restoration {
            ctx.ev.stats.restoration_iterations += 1;
        }
        self.reg = fac.as_ref().map_or(0.0, |(_, dw)| *dw);
        self.phi = core.phi(&it.w, &self.point, mu);
        if self.watch.as_ref().is_some_and(|w| w.mu != mu) {
            // The barrier problem changed: the reference no longer applies.
            self.watch = None;
        }
        if self.watch.is_none()
            && !self.watch_blocked
            && self.shortened >= watchdog::TRIGGER
            && self.target.is_none()
            && let Some((dw, _)) = &dir
        {
            log::debug!(
                "watchdog after {} shortened steps at theta {:e}",
                self.shortened,
                self.point.theta
            );
            let reference = linesearch::Reference {
                theta: self.point.theta,
                phi: self.phi,
                gphi_d: gphi.iter().zip(dw).map(|(g, d)| g * d).sum(),
                alpha: core.ftb_primal(&it.w, dw, tau),
                theta_min: self.theta_min,
            };
            self.watch = Some(Watch::new(
                it,
                &self.point,
                &self.derivs,
                reference,
                mu,
                self.lbfgs.as_ref(),
            ));
        }
        self.watch_blocked = false;
        let (Some((f, _)), Some((dw, dlam))) = (&fac, dir) else {
            return Some(None);
        };
        let inp = LsInput {
            it,
            point: &self.point,
            phi: self.phi,
            grad_phi: &gphi,
            r_w: &r_w,
            mu,
            tau,
            theta_min: self.theta_min,
        };
        let d = Dir { dw, dlam };
        Some(if self.watch.is_some() {
            linesearch::full_step(ctx, core, &inp, d)
        } else {
            linesearch::search(ctx, core, &inp, d, f, &mut self.filter).ok()
        })
    }

    /// No step: first leave the adaptive mode, then ask for restoration
    /// (in a restoration run: fail).
    fn search_failed(&mut self, err: &Errors) -> Next {
        if self.mu_up.leave_free_mode(err) {
            self.filter = Filter::new(self.theta_max);
            self.last = (0.0, 0.0, 0.0, 0, self.reg);
            return Next::Continue;
        }
        if self.target.is_some() {
            return Next::Stop(Outcome::Done(Status::RestorationFailed));
        }
        linesearch::add_current(&mut self.filter, self.point.theta, self.phi);
        Next::Stop(Outcome::NeedsRestoration)
    }

    /// Take the accepted step: primal, constraint multipliers, bound
    /// multipliers (with their own fraction to the boundary), the L-BFGS
    /// pair, the filter-reset and tiny-step counts.
    fn accept(&mut self, it: &mut Iterate, acc: Accepted, mu: f64, tau: f64) {
        let core = self.core;
        let n = core.n();
        if acc.filter_rejected {
            self.filter_blocked += 1;
            if self.filter_blocked >= FILTER_RESET_TRIGGER && self.filter_resets < MAX_FILTER_RESETS
            {
                self.filter = Filter::new(self.theta_max);
                self.filter_resets += 1;
                self.filter_blocked = 0;
            }
        } else {
            self.filter_blocked = 0;
        }
        let dw = &acc.dir.dw;
        let (dzl, dzu, alpha_z) = zstep::direction(core, it, dw, mu, tau);
        let new_lam: Vec<f64> = it
            .lam
            .iter()
            .zip(&acc.dir.dlam)
            .map(|(l, d)| l + acc.alpha * d)
            .collect();
        if let Some(l) = self.lbfgs.as_mut() {
            let g_old = grad_lag_x(core, &self.derivs, &new_lam);
            let g_new = grad_lag_x(core, &acc.derivs, &new_lam);
            let s: Vec<f64> = (0..n).map(|j| acc.w[j] - it.w[j]).collect();
            let y: Vec<f64> = (0..n).map(|j| g_new[j] - g_old[j]).collect();
            l.update(&s, &y);
        }
        it.w = acc.w;
        it.lam = new_lam;
        for j in 0..it.w.len() {
            it.zl[j] += alpha_z * dzl[j];
            it.zu[j] += alpha_z * dzu[j];
        }
        zstep::clamp(core, it, mu);
        let tiny = dw
            .iter()
            .zip(&it.w)
            .all(|(d, w)| d.abs() <= 10.0 * f64::EPSILON * (1.0 + w.abs()));
        self.tiny_steps = if tiny { self.tiny_steps + 1 } else { 0 };
        self.point = acc.point;
        self.derivs = acc.derivs;
        self.last = (alpha_z, acc.alpha, max_step(dw), acc.ls, self.reg);
    }
}
