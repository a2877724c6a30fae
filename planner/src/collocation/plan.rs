//! The staged collocation plan: the periodic hybrid step first
//! (dynamics, impact map, switching surface, step), then every row of the
//! table; each stage warm-starts the next and each is verified.

use super::guess::{self, GuessError};
use super::interp::Interpolant;
use super::layout::{Layout, PERIOD, Scheme, T_MID, T_REV};
use super::nlp::CollocationNlp;
use super::settings::CollocationSettings;
use super::table::{Check, STAGES};
use super::verify::{self, CollocationVerification, DenseSample};
use crate::settings::SettingsError;
use model_dsl::runtime::Model;
use serde::Serialize;
use solver::{MuStrategy, Nlp, Options, Status, WarmStart};
use std::time::{Duration, Instant};

/// Why a collocation plan could not run (a failed stage is a result).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CollocationError {
    /// Settings do not validate.
    #[error(transparent)]
    Settings(#[from] SettingsError),
    /// The model cannot be planned.
    #[error("model `{model}` cannot be planned: {reason}")]
    Model {
        /// Model name.
        model: String,
        /// Why.
        reason: String,
    },
    /// No starting configuration.
    #[error(transparent)]
    Guess(#[from] GuessError),
    /// Verification could not evaluate the solution.
    #[error("verification: {0}")]
    Verify(String),
}

/// The outcome of one collocation stage.
#[derive(Clone, Debug, Serialize)]
pub struct CollocationStageResult {
    /// Stage index into [`STAGES`].
    pub stage: usize,
    /// Stage name.
    pub name: &'static str,
    /// Solver status.
    #[serde(serialize_with = "status_text")]
    pub status: Status,
    /// Solver iterations.
    pub iterations: usize,
    /// Wall time of the solve.
    pub solve_time: Duration,
    /// Of which in function and derivative evaluation.
    pub eval_time: Duration,
    /// Of which in linear algebra.
    pub linalg_time: Duration,
    /// Objective at the end.
    pub objective: f64,
    /// Final decision vector.
    pub x: Vec<f64>,
    /// Verification.
    pub verification: CollocationVerification,
    /// Dense samples of the interpolant.
    pub dense: Vec<DenseSample>,
    /// The solver's final primal-dual point.
    #[serde(skip)]
    pub warm: WarmStart,
    /// The grid this stage was solved on (finer than the settings' after
    /// a mesh refinement).
    #[serde(skip)]
    pub layout: Layout,
    /// How many times the grid was doubled for this stage (one refinement
    /// may double it more than once).
    pub refinements: usize,
}

fn status_text<S: serde::Serializer>(s: &Status, ser: S) -> Result<S::Ok, S::Error> {
    ser.serialize_str(&format!("{s:?}"))
}

impl CollocationStageResult {
    /// Converged and verified.
    pub fn feasible(&self) -> bool {
        self.status.is_success() && self.verification.passed
    }

    /// The stage's label, the first word of its name: `c0`, `c1`, or `f1` for the flat
    /// transcription of a vector output ([`crate::flatvec`]), whose gait is held on
    /// collocation's grid.
    pub fn label(&self) -> &'static str {
        self.name.split_whitespace().next().unwrap_or(self.name)
    }

    /// The stage was planned by the flat transcription of a vector output
    /// ([`crate::flatvec`]), not by collocation.
    pub fn is_flat_output(&self) -> bool {
        self.name == crate::flatvec::plan::STAGE_NAME
    }

    /// What planned the stage: `"collocation"`, or `"flat (vector output)"` for
    /// [`crate::flatvec`] (its trajectory is still written as collocation nodes).
    pub fn transcription(&self) -> &'static str {
        if self.is_flat_output() {
            "flat (vector output)"
        } else {
            "collocation"
        }
    }
}

/// A whole collocation plan.
#[derive(Clone, Debug, Serialize)]
pub struct CollocationPlan {
    /// Model name.
    pub model: String,
    /// Coordinate names.
    pub coordinates: Vec<String>,
    /// Input names.
    pub inputs: Vec<String>,
    /// The grid of the last stage (after any mesh refinement).
    #[serde(skip)]
    pub layout: Layout,
    /// Stages in order.
    pub stages: Vec<CollocationStageResult>,
}

/// Checks that make a model plannable at all.
pub fn check_model<M: Model>(model: &M) -> Result<(), CollocationError> {
    let bad = |reason: String| CollocationError::Model {
        model: model.name().to_string(),
        reason,
    };
    let (n, nu) = (model.dof(), model.inputs().len());
    if nu == 0 {
        return Err(bad(
            "it has no input: nothing can replace the energy lost at impact on level ground".into(),
        ));
    }
    if n < 2 {
        return Err(bad(format!(
            "it has {n} coordinate(s); a step needs at least 2"
        )));
    }
    if model.input_map().len() != n * nu {
        return Err(bad("its input map has the wrong size".into()));
    }
    Ok(())
}

/// The layout of `settings` on `model` (with the swing reversal: `N/8`
/// intervals, at least one, on `[0, t_r]`).
pub fn layout<M: Model>(model: &M, settings: &CollocationSettings) -> Layout {
    Layout {
        dof: model.dof(),
        inputs: model.inputs().len(),
        intervals: settings.intervals,
        scheme: settings.scheme,
        reversal: if settings.constraints.swing_reversal {
            (settings.intervals / 8).max(1)
        } else {
            0
        },
    }
}

/// The swing reversal row is defined on two-coordinate bipeds only.
fn check_reversal<M: Model>(
    model: &M,
    settings: &CollocationSettings,
) -> Result<(), CollocationError> {
    if settings.constraints.swing_reversal && model.dof() != 2 {
        return Err(CollocationError::Model {
            model: model.name().to_string(),
            reason: format!(
                "`swing_reversal` ((41) as meant) is defined on φ = q₀ + q₁ − π, the swing leg's \
                 absolute angle of a two-coordinate biped; this model has {} coordinates",
                model.dof()
            ),
        });
    }
    Ok(())
}

/// The straight-line start of `settings` on `model` and the period bounds.
pub fn start<M: Model>(
    model: &M,
    settings: &CollocationSettings,
) -> Result<(Vec<f64>, (f64, f64)), CollocationError> {
    let (q_minus, tau) = pre_impact(model, settings)?;
    let (tmin, tmax) = period_bounds(settings, tau)?;
    let period = settings.guess.period.unwrap_or(2.5 * tau).clamp(tmin, tmax);
    let x = guess::straight_line(model, &layout(model, settings), &q_minus, period)?;
    Ok((x, (tmin, tmax)))
}

/// The bounds `(T_min, T_max)` on the period that [`start`] returns, without its
/// straight-line start.
pub fn period<M: Model>(
    model: &M,
    settings: &CollocationSettings,
) -> Result<(f64, f64), CollocationError> {
    let (_, tau) = pre_impact(model, settings)?;
    period_bounds(settings, tau)
}

/// The start's pre-impact configuration at the settings' step and the model's time
/// scale `τ` there; the model and the reversal setting checked.
fn pre_impact<M: Model>(
    model: &M,
    settings: &CollocationSettings,
) -> Result<(Vec<f64>, f64), CollocationError> {
    check_model(model)?;
    check_reversal(model, settings)?;
    let n = model.dof();
    let step = settings
        .constraints
        .step_length
        .unwrap_or_else(|| 0.15 * guess::reach(model));
    let q_minus = guess::pre_impact_configuration(model, step)?;
    let imp = model
        .impact(&q_minus, &vec![0.0; n])
        .map_err(|e| GuessError::SingularImpact {
            model: model.name().to_string(),
            reason: e.to_string(),
        })?;
    let tau = guess::time_scale(model, &imp.q_plus, &q_minus);
    Ok((q_minus, tau))
}

/// The settings' period bounds, or `0.2 τ … 4 τ`, checked.
fn period_bounds(settings: &CollocationSettings, tau: f64) -> Result<(f64, f64), CollocationError> {
    let (tmin, tmax) = (
        settings.constraints.period_min.unwrap_or(0.2 * tau),
        settings.constraints.period_max.unwrap_or(4.0 * tau),
    );
    settings.check_period_bounds(tmin, tmax)?;
    Ok((tmin, tmax))
}

/// Variable bounds: `T` in its bounds, `t_m` inside them, velocities and inputs boxed.
pub fn var_bounds(
    layout: &Layout,
    settings: &CollocationSettings,
    period: (f64, f64),
) -> (Vec<f64>, Vec<f64>) {
    let nv = layout.n_vars();
    let (mut lo, mut hi) = (vec![f64::NEG_INFINITY; nv], vec![f64::INFINITY; nv]);
    (lo[PERIOD], hi[PERIOD]) = period;
    (lo[T_MID], hi[T_MID]) = (0.15 * period.0, 0.85 * period.1);
    if layout.reversal > 0 {
        (lo[T_REV], hi[T_REV]) = (0.0, hi[T_MID]);
    }
    let n = layout.dof;
    for p in 0..layout.points() {
        let w = layout.point(p);
        for i in w + n..w + 2 * n {
            (lo[i], hi[i]) = (
                -settings.constraints.rate_max,
                settings.constraints.rate_max,
            );
        }
        if let Some(u) = settings.constraints.input_max {
            for i in w + 2 * n..w + layout.width() {
                (lo[i], hi[i]) = (-u, u);
            }
        }
    }
    (lo, hi)
}

/// Solver options of a collocation stage.
pub fn options(settings: &CollocationSettings, warm: bool) -> Options {
    Options {
        tol: settings.solver.tol,
        acceptable_tol: settings.solver.acceptable_tol,
        acceptable_iter: 5,
        max_iter: settings.solver.max_iter,
        max_wall_time: crate::settings::wall_time(settings.solver.max_time),
        mu_init: if warm { 1e-4 } else { 0.1 },
        mu_strategy: MuStrategy::Adaptive,
        hessian: settings.solver.hessian,
        log: false,
        print: settings.solver.print,
        linear_solver: settings.solver.kkt,
        ..Options::default()
    }
}

/// `settings` with the step length resolved (`None` → `0.15 ×` the contact point's reach).
pub fn resolve<M: Model>(model: &M, settings: &CollocationSettings) -> CollocationSettings {
    let mut s = settings.clone();
    if s.constraints.step_length.is_none() {
        s.constraints.step_length = Some(0.15 * guess::reach(model));
    }
    s
}

/// Plan `model` by collocation from the straight-line start.
pub fn plan<M: Model>(
    model: &M,
    settings: &CollocationSettings,
) -> Result<CollocationPlan, CollocationError> {
    settings.validate()?;
    let settings = resolve(model, settings);
    let (x0, period) = start(model, &settings)?;
    plan_from(model, &settings, x0, period)
}

/// Plan `model` by collocation from `x0` (a vector of `settings`' layout).
pub fn plan_from<M: Model>(
    model: &M,
    settings: &CollocationSettings,
    x0: Vec<f64>,
    period: (f64, f64),
) -> Result<CollocationPlan, CollocationError> {
    settings.validate()?;
    check_model(model)?;
    check_reversal(model, settings)?;
    let resolved = resolve(model, settings);
    let settings = &resolved;
    let mut layout = layout(model, settings);
    let mut x = x0;
    let mut warm: Option<WarmStart> = None;
    let mut stages = Vec::new();
    for k in 0..STAGES.len() {
        let mut r = solve_stage(model, settings, layout, period, k, &x, warm.as_ref(), false)?;
        // Mesh refinement: a converged stage whose every row holds at the
        // NLP's points but fails between them (dense rows, the dynamics
        // residual, re-simulation) has a discretisation error, not an
        // infeasibility: refine the grid by the doublings the errors' orders
        // predict (at least one, within `max_intervals`), carry the solution
        // onto it and solve again.
        while needs_refinement(&r) {
            let mut d = doublings_needed(&r.verification, layout.scheme);
            while d > 0 && layout.intervals << d > settings.max_intervals {
                d -= 1;
            }
            if d == 0 {
                break;
            }
            let finer = Layout {
                intervals: layout.intervals << d,
                reversal: layout.reversal << d,
                ..layout
            };
            let Some(xr) = refine(model, layout, &r.x, finer) else {
                break;
            };
            let (iterations, time, refinements) = (r.iterations, r.solve_time, r.refinements);
            // The start of the next stage is on the grid it is solved on,
            // whether or not this refined solve converges.
            layout = finer;
            x = xr.clone();
            warm = None;
            // The carried solution is a converged point of the coarser grid:
            // start the barrier small (as from a warm start), or the solver's
            // first iterations leave it for another local optimum.
            r = solve_stage(model, settings, layout, period, k, &xr, None, true)?;
            r.refinements = refinements + d;
            r.iterations += iterations;
            r.solve_time += time;
        }
        if r.status.is_success() || r.status.is_limit() {
            x = r.x.clone();
            warm = Some(r.warm.clone());
        }
        stages.push(r);
    }
    Ok(CollocationPlan {
        model: model.name().to_string(),
        coordinates: model.coordinates(),
        inputs: model.inputs(),
        layout,
        stages,
    })
}

/// Stage c0 alone (the periodic hybrid step) from the straight-line start, on
/// `settings`' grid without refinement, and the period bounds: a gait that is
/// not dynamically consistent where c0 stops at its limit (the flat
/// transcription's tests start from it; [`crate::flatvec`] itself seeds from
/// the whole plan).
pub fn first_stage<M: Model>(
    model: &M,
    settings: &CollocationSettings,
) -> Result<(CollocationStageResult, (f64, f64)), CollocationError> {
    settings.validate()?;
    let settings = resolve(model, settings);
    let (x0, period) = start(model, &settings)?;
    let layout = layout(model, &settings);
    let r = solve_stage(model, &settings, layout, period, 0, &x0, None, false)?;
    Ok((r, period))
}

/// Converged, and every row evaluated at the NLP's own points holds, but a
/// check between the points (a dense row or the re-simulation) fails: the
/// grid is too coarse for the verification, not the constraints too tight.
fn needs_refinement(r: &CollocationStageResult) -> bool {
    let v = &r.verification;
    r.status.is_success()
        && !v.passed
        && v.rows
            .iter()
            .all(|row| row.passed || row.check != Check::Solution)
        && v.rows.iter().any(|row| !row.passed)
}

/// The grid doublings that bring every failing check between the points
/// within its tolerance if its error falls as `h^p`: the smallest `d ≥ 1`
/// with `worst / 2^(p d) ≤ tol` over the failing rows. Orders `p`
/// (Hermite–Simpson, trapezoid): the dynamics residual 3, 1 (the quintic's
/// `q̈` error, see [`super::interp`]); the re-simulation and the path rows 4, 2.
fn doublings_needed(v: &CollocationVerification, scheme: Scheme) -> usize {
    let hs = scheme == Scheme::HermiteSimpson;
    let mut d = 1;
    for row in v
        .rows
        .iter()
        .filter(|r| !r.passed && r.check != Check::Solution)
    {
        let p = match (row.name, hs) {
            ("dynamics_residual", true) => 3.0,
            ("dynamics_residual", false) => 1.0,
            (_, true) => 4.0,
            (_, false) => 2.0,
        };
        let ratio = row.worst / row.tol;
        let need = if ratio.is_finite() {
            (ratio.log2() / p).ceil().max(1.0) as usize
        } else {
            usize::MAX / 2
        };
        d = d.max(need.min(16));
    }
    d
}

/// Solve stage `k` on `layout` from `x` (with the multipliers of `warm`
/// when they fit; `near`: `x` is a converged point, start the barrier small
/// even without multipliers) and verify the result.
#[allow(clippy::too_many_arguments)] // the stage's whole context, once
fn solve_stage<M: Model>(
    model: &M,
    settings: &CollocationSettings,
    layout: Layout,
    period: (f64, f64),
    k: usize,
    x: &[f64],
    warm: Option<&WarmStart>,
    near: bool,
) -> Result<CollocationStageResult, CollocationError> {
    let bounds = var_bounds(&layout, settings, period);
    let nlp = CollocationNlp::new(model, settings, layout, k, x.to_vec(), bounds);
    let warm_ok = warm.filter(|w| w.x.len() == nlp.n_vars() && w.lambda.len() == nlp.n_cons());
    let t0 = Instant::now();
    let sol = solver::solve(&nlp, &options(settings, warm_ok.is_some() || near), warm_ok);
    let solve_time = t0.elapsed();
    let xs = if sol.x.iter().all(|v| v.is_finite()) {
        sol.x.clone()
    } else {
        x.to_vec()
    };
    let (verification, dense) =
        verify::verify(model, settings, layout, k, &xs).map_err(CollocationError::Verify)?;
    Ok(CollocationStageResult {
        stage: k,
        name: STAGES[k].name,
        status: sol.status.clone(),
        iterations: sol.stats.iterations,
        solve_time,
        eval_time: sol.stats.eval_time,
        linalg_time: sol.stats.linalg_time,
        objective: sol.objective,
        x: xs,
        verification,
        dense,
        warm: sol.warm_start(),
        layout,
        refinements: 0,
    })
}

/// A solution `x` of layout `from` carried onto layout `to` (its interpolant
/// sampled at the new points): the start of a refined grid.
pub fn refine<M: Model>(model: &M, from: Layout, x: &[f64], to: Layout) -> Option<Vec<f64>> {
    let ip = Interpolant::new(model, from, x)?;
    let mut y = vec![0.0; to.n_vars()];
    let (period, t_mid, t_rev) = from.times(x);
    y[PERIOD] = period;
    y[T_MID] = t_mid;
    let t_rev = match (to.reversal > 0, from.reversal > 0) {
        (false, _) => 0.0,
        (true, true) => t_rev,
        (true, false) => guess::REVERSAL_GUESS * period,
    };
    if to.reversal > 0 {
        y[T_REV] = t_rev;
    }
    for p in 0..to.points() {
        let t = to.time(p, period, t_mid, t_rev);
        let (z, u) = ip.eval(t);
        let w = to.point(p);
        y[w..w + z.len()].copy_from_slice(&z);
        y[w + z.len()..w + to.width()].copy_from_slice(&u);
    }
    Some(y)
}
