//! The staged plan: feasibility, then the report's stages 1–3, then the
//! final stage with all of (34)–(41), each warm-started from the last and
//! each verified.

use crate::gait;
use crate::problem::GaitProblem;
use crate::samples::Sample;
use crate::settings::Derivatives;
use crate::settings::PlanSettings;
use crate::simulate::SimResult;
use crate::stage::Stage;
use crate::structured::StructuredGait;
use crate::verify::{self, Verification};
use model_dsl::runtime::{Model, ModelError};
use solver::{AutoDiff, HessianApprox, Options, Status, WarmStart};
use std::time::{Duration, Instant};

/// Why a plan could not run at all (a failed stage is a result, not an error).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// Settings do not validate.
    #[error(transparent)]
    Settings(#[from] crate::settings::SettingsError),
    /// The model failed to evaluate.
    #[error("model: {0}")]
    Model(#[from] ModelError),
    /// The NLP could not be set up.
    #[error("problem setup: {0}")]
    Setup(String),
}

/// The outcome of one stage.
#[derive(Clone, Debug)]
pub struct StageResult {
    /// Which stage.
    pub stage: Stage,
    /// Solver status.
    pub status: Status,
    /// Solver iterations.
    pub iterations: usize,
    /// Of which in restoration.
    pub restoration_iterations: usize,
    /// Wall time of the solve.
    pub solve_time: Duration,
    /// Of which in function/derivative evaluation.
    pub eval_time: Duration,
    /// Of which in linear algebra.
    pub linalg_time: Duration,
    /// Objective at the end.
    pub objective: f64,
    /// Final decision vector.
    pub x: Vec<f64>,
    /// Dense samples.
    pub samples: Vec<Sample>,
    /// Simulation.
    pub sim: SimResult,
    /// Verification.
    pub verification: Verification,
    /// The solver's final primal-dual point (the next stage's warm start).
    pub warm: WarmStart,
    /// Homotopy solves before the stage proper: `(relaxation, status, iterations)`.
    pub homotopy: Vec<(f64, String, usize)>,
    /// The optimiser's grid this stage was solved on (`stages.grid`, or
    /// finer after a grid refinement).
    pub grid: usize,
    /// The model's coordinate names (CSV columns, figure labels).
    pub coordinates: Vec<String>,
    /// The model's input names.
    pub inputs: Vec<String>,
}

impl StageResult {
    /// Converged and verified.
    pub fn feasible(&self) -> bool {
        self.status.is_success() && self.verification.passed
    }
}

/// Solver options for a stage.
pub fn solver_options(settings: &PlanSettings, stage: Stage) -> Options {
    let s = &settings.solver;
    Options {
        tol: s.tol,
        acceptable_tol: s.acceptable_tol,
        acceptable_iter: 5,
        max_iter: s.max_iter,
        max_wall_time: crate::settings::wall_time(s.max_time),
        mu_init: if stage == Stage::Feasibility {
            0.1
        } else {
            1e-2
        },
        hessian: s.hessian,
        mu_strategy: if stage == Stage::Final {
            s.barrier_final
        } else {
            s.barrier
        },
        log: false,
        ..Options::default()
    }
}

/// Solve and verify one stage from `x0` with explicit solver `options`,
/// an optional primal-dual `warm` start and a relaxation (0 = exact) of the
/// stage's new rows (swing in stage 3, contact in the final stage).
#[allow(clippy::too_many_arguments)] // each argument is one plain input of a solve
pub fn run_stage<M: Model>(
    model: &M,
    settings: &PlanSettings,
    stage: Stage,
    x0: &[f64],
    guess: &[f64],
    options: &Options,
    warm: Option<&WarmStart>,
    relax: f64,
) -> Result<StageResult, PlanError> {
    // In the model's units (a no-op on settings already resolved).
    let resolved = settings.for_model(model)?;
    let settings = &resolved;
    let mut problem = GaitProblem::new(model, settings, stage, x0.to_vec(), guess.to_vec())
        .map_err(|e| PlanError::Setup(e.to_string()))?;
    if stage.contact() {
        problem.relax_contact(relax);
    } else {
        problem.relax_swing(relax);
    }
    let t0 = Instant::now();
    let warm = warm.filter(|w| w.lambda.len() == problem.rows().len() && w.x.len() == x0.len());
    let sol = match settings.solver.derivatives {
        Derivatives::Structured => solver::solve(&StructuredGait::new(problem), options, warm),
        Derivatives::Autodiff => solver::solve(&AutoDiff::new(problem), options, warm),
    };
    let solve_time = t0.elapsed();
    let x = if sol.x.iter().all(|v| v.is_finite()) {
        sol.x.clone()
    } else {
        x0.to_vec()
    };
    let (samples, sim, verification) = verify::verify(model, settings, stage, &x)?;
    Ok(StageResult {
        stage,
        status: sol.status.clone(),
        iterations: sol.stats.iterations,
        restoration_iterations: sol.stats.restoration_iterations,
        solve_time,
        eval_time: sol.stats.eval_time,
        linalg_time: sol.stats.linalg_time,
        // Reported unscaled (the solver saw `objective_factor() ×` it).
        objective: if stage.has_objective() {
            sol.objective / settings.objective_factor()
        } else {
            sol.objective
        },
        x,
        samples,
        sim,
        verification,
        warm: sol.warm_start(),
        homotopy: Vec::new(),
        grid: settings.stages.grid,
        coordinates: model.coordinates(),
        inputs: model.inputs(),
    })
}

/// Whether a (not converged) homotopy iterate still satisfies, on the dense
/// grid, everything the stages before `stage` imposed: then it is a safe
/// start for the next, less relaxed solve.
fn keeps_earlier_rows(stage: Stage, r: &StageResult, s: &PlanSettings, relax: f64) -> bool {
    let m = &r.verification.metrics;
    let tol = s.verify.tol;
    let base = r.samples.iter().all(|p| p.u.is_finite())
        && m.max_ydd <= s.ydd_limit(1.0) + tol
        && m.max_dq1 <= tol
        && m.sim_max_deviation <= verify::SIM_TOL
        && m.node_residual <= tol
        && s.constraints
            .q1_minus_fixed
            .is_none_or(|q| (r.x[gait::Q1_MINUS] - q).abs() <= tol);
    // Stage 3: its own (relaxed) swing rows must hold too.
    let swing = if stage == Stage::Third {
        relax + tol
    } else {
        tol
    };
    base && (!stage.swing() || (m.min_swing_rate >= -swing && m.max_back_rate <= swing))
}

/// Exact-Hessian polish of a stage's solve `r` that stopped at its iteration
/// limit, from its own primal-dual point (logged in `log`), under the
/// monotone (Fiacco–McCormick) barrier rule from the stage's `mu_init`: the
/// adaptive rule sends μ to its floor within a few iterations and, on the
/// flat transcription's grid rows, the Newton steps then creep through
/// shallow local minima (ε = 0.12, q1⁻ = −0.1, stage 1: 300 iterations at
/// the limit, 779 to converge, and outcomes that depend on rounding;
/// monotone: 278).
/// Returns the result to keep first (the polish if it converges and
/// verifies at least as well as `r`) and the discarded one second, whose
/// work still counts.
fn polish<M: Model>(
    model: &M,
    settings: &PlanSettings,
    stage: Stage,
    r: StageResult,
    guess: &[f64],
    opts: &Options,
    log: &mut Vec<(f64, String, usize)>,
) -> Result<(StageResult, StageResult), PlanError> {
    let popts = Options {
        hessian: HessianApprox::Exact,
        max_iter: settings.solver.polish_iter,
        mu_strategy: solver::MuStrategy::Monotone,
        ..opts.clone()
    };
    let p = run_stage(
        model,
        settings,
        stage,
        &r.x,
        guess,
        &popts,
        Some(&r.warm),
        0.0,
    )?;
    log.push((
        0.0,
        format!("polish (exact Hessian): {:?}", p.status),
        p.iterations,
    ));
    Ok(
        if p.status.is_success() && (p.verification.passed || !r.verification.passed) {
            (p, r)
        } else {
            (r, p)
        },
    )
}

/// Grid refinement: a stage that converged holds every row at the
/// optimiser's grid points, so a failed verification (the dense grid
/// between them, the re-simulation) is a discretisation error. Such a stage
/// is solved again from its own point on a grid twice as fine, while the
/// grid stays within `stages.max_grid`; a refined solve is kept only if it
/// converges and verifies.
#[allow(clippy::too_many_arguments)] // the inputs of `run_stage` plus the stage's log and work
fn refine_grid<M: Model>(
    model: &M,
    settings: &PlanSettings,
    stage: Stage,
    mut r: StageResult,
    guess: &[f64],
    opts: &Options,
    log: &mut Vec<(f64, String, usize)>,
    work: &mut Work,
) -> Result<StageResult, PlanError> {
    let mut s = settings.clone();
    // The latest converged, unverified solve: the next refinement's start.
    let mut from: Option<StageResult> = None;
    while r.status.is_success()
        && !r.verification.passed
        && 2 * s.stages.grid <= settings.stages.max_grid
    {
        s.stages.grid *= 2;
        // From a converged point: Newton steps (as the polish takes).
        let o = Options {
            mu_init: opts.mu_init.min(1e-4),
            hessian: HessianApprox::Exact,
            ..opts.clone()
        };
        let x0 = from.as_ref().map_or(&r.x, |f| &f.x).clone();
        let f = run_stage(model, &s, stage, &x0, guess, &o, None, 0.0)?;
        log.push((
            0.0,
            format!("grid {}: {:?}", s.stages.grid, f.status),
            f.iterations,
        ));
        if let Some(old) = from.take() {
            work.add(&old);
        }
        if f.feasible() {
            work.add(&r);
            r = f;
        } else if f.status.is_success() {
            from = Some(f);
        } else {
            work.add(&f);
            break;
        }
    }
    if let Some(old) = from {
        work.add(&old);
    }
    Ok(r)
}

/// Work done by solves whose results were not kept, added to a stage's totals.
#[derive(Default)]
struct Work {
    iterations: usize,
    restoration: usize,
    solve: Duration,
    eval: Duration,
    linalg: Duration,
}

impl Work {
    /// Add the work of `r`, a discarded solve.
    fn add(&mut self, r: &StageResult) {
        self.iterations += r.iterations;
        self.restoration += r.restoration_iterations;
        self.solve += r.solve_time;
        self.eval += r.eval_time;
        self.linalg += r.linalg_time;
    }
    /// Charge this work to `r`, the kept result.
    fn charge(&self, r: &mut StageResult) {
        r.iterations += self.iterations;
        r.restoration_iterations += self.restoration;
        r.solve_time += self.solve;
        r.eval_time += self.eval;
        r.linalg_time += self.linalg;
    }
}

/// The report's initial guess as a decision vector of the seed family
/// (Fourier coefficients zero, whatever `settings.basis.kind`; see [`start_vector`]).
pub fn guess_vector(settings: &PlanSettings) -> Vec<f64> {
    let gs = &settings.guess;
    gait::initial_guess(
        gs.period,
        gs.t_mid,
        gs.q_minus,
        gs.q_mid,
        settings.basis.fourier_terms,
    )
}

/// The report's initial guess in the layout of `settings.basis.kind`: the
/// [`guess_vector`] itself for `fourier`; for `bspline` the same first
/// entries and the least-squares B-spline fit of its curve (the polynomial
/// `y₁`), so both bases start stage 0 from the same trajectory.
pub fn start_vector<M: Model>(model: &M, settings: &PlanSettings) -> Result<Vec<f64>, ModelError> {
    let x = guess_vector(settings);
    match gait::Basis::from_settings(settings) {
        gait::Basis::Fourier(_) => Ok(x),
        gait::Basis::Spline(b) => gait::fit_spline(
            model,
            &crate::seed_basis::FourierBasis::new(settings.basis.fourier_terms),
            &b,
            &x,
        ),
    }
}

/// Run every stage of `stages` on `model`, each from the last one's result.
pub fn plan<M: Model>(
    model: &M,
    settings: &PlanSettings,
    stages: &[Stage],
) -> Result<Vec<StageResult>, PlanError> {
    plan_with(model, settings, stages, |_| {})
}

/// [`plan`], calling `progress` after each stage.
pub fn plan_with<M: Model>(
    model: &M,
    settings: &PlanSettings,
    stages: &[Stage],
    mut progress: impl FnMut(&StageResult),
) -> Result<Vec<StageResult>, PlanError> {
    settings.validate()?;
    // The defaults are biped2's nondimensional values: read in the model's units.
    let resolved = settings.for_model(model)?;
    let settings = &resolved;
    settings.validate()?;
    let mut fine = settings.clone();
    let guess = start_vector(model, settings)?;
    let mut x = guess.clone();
    if let Some(q) = settings.constraints.q1_minus_fixed {
        // The step length is a fixed variable: start on it.
        x[gait::Q1_MINUS] = q;
    }
    let mut out = Vec::new();
    let mut warm: Option<WarmStart> = None;
    for &stage in stages {
        // A stage solved on a refined grid passes it on to the next.
        let settings = &fine;
        let mut opts = solver_options(settings, stage);
        if warm.is_some() {
            opts.mu_init = 1e-4;
        }
        if stage.swing() && !out.iter().any(|r: &StageResult| r.stage.swing()) {
            // Start t_r where the previous gait's swing first turns forward.
            if let Some(prev) = out.last() {
                let t = prev
                    .samples
                    .iter()
                    .find(|s| s.swing_rate() >= 0.0)
                    .map_or(0.3 * x[gait::PERIOD], |s| s.t);
                x[gait::S_REV] = (t / x[gait::PERIOD]).clamp(0.05, 0.95);
                if let Some(w) = warm.as_mut() {
                    w.x[gait::S_REV] = x[gait::S_REV];
                }
            }
        }
        let mut work = Work::default();
        let mut log = Vec::new();
        // Homotopy on the stage's new rows (swing in stage 3, contact in the
        // final stage): from the previous gait's violation down to zero, each
        // solve warm-started from the last.
        let r0 = out.last().map_or(0.0, |p: &StageResult| {
            let m = &p.verification.metrics;
            if stage == Stage::Third {
                -m.min_swing_rate.min(0.0)
            } else if stage.contact() {
                // The feet passing: `x_c` and `ż_c / v` at `t_m`, the pass
                // rows' pins as the stage's problem scales them (its `v` from
                // this same start; `leg_length` is its `ℓ`).
                let [pos, vel, _] = m.contact_at_mid;
                let v = crate::problem::pass_speed(
                    vel[0],
                    m.leg_length,
                    settings.constraints.pass_margin,
                );
                [-m.min_h, -m.min_normal, pos[0].abs(), (vel[1] / v).abs()]
                    .into_iter()
                    .fold(0.0, f64::max)
            } else {
                0.0
            }
        });
        let steps = if stage == Stage::Third {
            settings.stages.swing_homotopy
        } else {
            settings.stages.contact_homotopy
        };
        // Adaptive continuation: a failed solve halves the step (and is
        // not accepted), a successful one lengthens it; the last accepted
        // point at relaxation 0 is the stage's result.
        let mut done: Option<StageResult> = None;
        if r0 > 0.0 && (stage == Stage::Third || stage.contact()) {
            let mut cur = r0;
            let mut dr = r0 / (steps + 1) as f64;
            let budget = 3 * steps;
            for _ in 0..budget {
                let relax = if cur - dr < 0.05 * r0 { 0.0 } else { cur - dr };
                let h = run_stage(
                    model,
                    settings,
                    stage,
                    &x,
                    &guess,
                    &opts,
                    warm.as_ref(),
                    relax,
                )?;
                log.push((relax, format!("{:?}", h.status), h.iterations));
                // A limit iterate is accepted when it keeps, on the dense
                // grid, every row of the earlier stages (and, in stage 3,
                // its own relaxed swing rows): a feasible start for the next.
                let accept = h.status.is_success()
                    || (h.status.is_limit() && keeps_earlier_rows(stage, &h, settings, relax));
                if accept {
                    x = h.x.clone();
                    warm = Some(h.warm.clone());
                    cur = relax;
                    dr *= 1.5;
                    if relax == 0.0 {
                        done = Some(h);
                        break;
                    }
                    work.add(&h);
                } else {
                    work.add(&h);
                    dr *= 0.5;
                    if dr < 1e-3 * r0 {
                        break;
                    }
                }
            }
        }
        let mut r = match done {
            Some(h) if h.status.is_success() || h.verification.passed => h,
            other => {
                if let Some(h) = &other {
                    work.add(h);
                }
                run_stage(
                    model,
                    settings,
                    stage,
                    &x,
                    &guess,
                    &opts,
                    warm.as_ref(),
                    0.0,
                )?
            }
        };
        // Polish: a stage that stopped at its iteration limit gets a short
        // exact-Hessian solve from its own primal-dual point; kept only if it
        // converges and verifies.
        if settings.solver.polish_iter > 0 && stage != Stage::Feasibility && !r.status.is_success()
        {
            let (keep, drop) = polish(model, settings, stage, r, &guess, &opts, &mut log)?;
            r = if !keep.feasible() && drop.status.is_success() && !drop.verification.passed {
                // The polish converged but failed verification (kept was
                // the verified, unconverged iterate): refine the polish's grid.
                let p = refine_grid(
                    model, settings, stage, drop, &guess, &opts, &mut log, &mut work,
                )?;
                if p.feasible() {
                    work.add(&keep);
                    p
                } else {
                    work.add(&p);
                    keep
                }
            } else {
                work.add(&drop);
                keep
            };
        }
        r = refine_grid(
            model, settings, stage, r, &guess, &opts, &mut log, &mut work,
        )?;
        fine.stages.grid = r.grid;
        r.homotopy = log;
        work.charge(&mut r);
        // A stage that ends where the NLP does not evaluate (a NaN objective:
        // the flat inverse is not real somewhere on the grid) hands on the
        // point it started from: the next stage could not start at its end.
        // (Seen with `hessian = "exact"`: stage 1 ended RestorationFailed at
        // such a point and every later stage was an EvaluationError.)
        let handed_on = r.objective.is_finite();
        if handed_on {
            x = r.x.clone();
        }
        // Stage 0 has fewer rows: its multipliers do not carry over.
        warm = (handed_on
            && stage != Stage::Feasibility
            && (r.status.is_success() || r.status.is_limit()))
        .then(|| r.warm.clone());
        progress(&r);
        out.push(r);
    }
    Ok(out)
}
