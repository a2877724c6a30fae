//! One point of a sweep: the only place that calls the planner.
//!
//! A point with a seed (the final gait of a solved neighbour) first solves
//! only the final stage from it — the seed's primal-dual point, its step
//! length replaced by this point's when that is fixed — through the
//! planner's warm-start API ([`planner::plan::run_stage`] with a
//! [`solver::WarmStart`]): L-BFGS, then an exact-Hessian solve from there
//! (each at most `polish_iter` iterations). If neither ends verified (dense
//! grid and re-simulation; a verified gait at an iteration limit is kept,
//! its row says `converged = false`), the whole staged plan runs cold from
//! the report's guess. Which one was kept is recorded ([`Start`]).

use model_dsl::runtime::Model;
use planner::collocation::{self, CollocationError, CollocationSettings, CollocationStageResult};
use planner::plan::{self, PlanError, StageResult};
use planner::{PlanSettings, Stage, gait};
use serde::{Deserialize, Serialize};
use solver::{HessianApprox, WarmStart};
use std::time::{Duration, Instant};

/// A solved neighbour's final gait: primal-dual point to warm-start from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Seed {
    /// The point it comes from.
    pub from: usize,
    /// Decision vector.
    pub x: Vec<f64>,
    /// Constraint multipliers.
    pub lambda: Vec<f64>,
    /// Lower-bound multipliers.
    pub z_l: Vec<f64>,
    /// Upper-bound multipliers.
    pub z_u: Vec<f64>,
}

impl Seed {
    fn of(from: usize, r: &StageResult) -> Self {
        Self {
            from,
            x: r.x.clone(),
            lambda: r.warm.lambda.clone(),
            z_l: r.warm.z_l.clone(),
            z_u: r.warm.z_u.clone(),
        }
    }
}

/// How a point's kept result was started.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Start {
    /// The staged plan from the report's guess (no seed).
    Cold,
    /// The final stage from the seed of point `from`.
    Warm,
    /// The warm solve failed; the staged plan from the guess was kept.
    ColdAfterWarm,
}

impl Start {
    /// `cold`, `warm`, `cold_after_warm`.
    pub fn as_str(self) -> &'static str {
        match self {
            Start::Cold => "cold",
            Start::Warm => "warm",
            Start::ColdAfterWarm => "cold_after_warm",
        }
    }
}

/// The outcome of one point.
#[derive(Clone, Debug)]
pub struct PointResult {
    /// The kept flat stages (all five after a cold start, the final stage
    /// after a warm one; none for a collocation sweep).
    pub stages: Vec<StageResult>,
    /// The kept collocation stages (none for a flat sweep).
    pub collocation: Vec<CollocationStageResult>,
    /// How the kept result was started.
    pub start: Start,
    /// The seed offered (its point number), whether kept or not.
    pub seed_from: Option<usize>,
    /// Solver iterations of every solve of this point (discarded ones included).
    pub iterations: usize,
    /// Wall time of the point.
    pub time: Duration,
}

impl PointResult {
    /// The last stage (the point's gait).
    pub fn last(&self) -> Option<&StageResult> {
        self.stages.last()
    }

    /// The last collocation stage, if this is a collocation point.
    pub fn last_collocation(&self) -> Option<&CollocationStageResult> {
        self.collocation.last()
    }

    /// The seed this point hands on: its own final gait if verified, else
    /// the seed it was given (so a failed point does not cut its branch).
    pub fn seed_out(&self, k: usize, given: Option<&Seed>) -> Option<Seed> {
        if let Some(r) = self.last_collocation() {
            return if r.feasible() && r.stage + 1 == collocation::STAGES.len() {
                Some(Seed {
                    from: k,
                    x: r.x.clone(),
                    lambda: Vec::new(),
                    z_l: Vec::new(),
                    z_u: Vec::new(),
                })
            } else {
                given.cloned()
            };
        }
        match self.last() {
            Some(r) if r.stage == Stage::Final && r.verification.passed => Some(Seed::of(k, r)),
            _ => given.cloned(),
        }
    }
}

fn final_from_seed<M: Model>(
    model: &M,
    settings: &PlanSettings,
    seed: &Seed,
) -> Result<Option<(StageResult, usize)>, PlanError> {
    let guess = plan::start_vector(model, settings)?;
    if seed.x.len() != guess.len() {
        return Ok(None);
    }
    let mut warm = WarmStart {
        x: seed.x.clone(),
        lambda: seed.lambda.clone(),
        z_l: seed.z_l.clone(),
        z_u: seed.z_u.clone(),
    };
    if let Some(q) = settings.constraints.q1_minus_fixed {
        warm.x[gait::Q1_MINUS] = q;
    }
    // L-BFGS first (cheap iterations), then, unless that ended converged and
    // verified, an exact-Hessian solve from its primal-dual point (as the
    // planner polishes a stage). The better one is kept: converged and
    // verified, else verified.
    let mut opts = plan::solver_options(settings, Stage::Final);
    opts.mu_init = 1e-4;
    opts.max_iter = warm_iterations(settings);
    let x0 = warm.x.clone();
    let r = plan::run_stage(
        model,
        settings,
        Stage::Final,
        &x0,
        &guess,
        &opts,
        Some(&warm),
        0.0,
    )?;
    let mut iterations = r.iterations;
    if r.feasible() || settings.solver.polish_iter == 0 {
        return Ok(Some((r, iterations)));
    }
    let popts = solver::Options {
        hessian: HessianApprox::Exact,
        max_iter: settings.solver.polish_iter,
        ..opts
    };
    let p = plan::run_stage(
        model,
        settings,
        Stage::Final,
        &r.x,
        &guess,
        &popts,
        Some(&r.warm),
        0.0,
    )?;
    iterations += p.iterations;
    let rank = |s: &StageResult| 2 * u8::from(s.feasible()) + u8::from(s.verification.passed);
    let keep = if rank(&p) >= rank(&r) { p } else { r };
    Ok(Some((keep, iterations)))
}

/// Iteration limit of each warm solve: the planner's polish limit
/// (`polish_iter`), or `max_iter` if that is 0.
pub fn warm_iterations(settings: &PlanSettings) -> usize {
    if settings.solver.polish_iter > 0 {
        settings.solver.polish_iter.min(settings.solver.max_iter)
    } else {
        settings.solver.max_iter
    }
}

/// Plan one point: warm from `seed` if given (final stage only), cold (all
/// stages from the guess) otherwise or if the warm solve does not end
/// converged and verified. `settings` must already hold this point's values
/// (and `model` its parameters).
pub fn run_point<M: Model>(
    model: &M,
    settings: &PlanSettings,
    seed: Option<&Seed>,
) -> Result<PointResult, PlanError> {
    let t0 = Instant::now();
    // In the model's units, as the planner reads them.
    let resolved = settings.for_model(model)?;
    let settings = &resolved;
    let mut iterations = 0;
    let mut warm_tried = false;
    if let Some(s) = seed
        && let Some((r, it)) = final_from_seed(model, settings, s)?
    {
        iterations += it;
        // A verified gait (dense grid and re-simulation) is kept even at an
        // iteration limit; the row says whether it converged.
        if r.verification.passed {
            return Ok(PointResult {
                stages: vec![r],
                collocation: Vec::new(),
                start: Start::Warm,
                seed_from: Some(s.from),
                iterations,
                time: t0.elapsed(),
            });
        }
        warm_tried = true;
    }
    let cold = plan::plan(model, settings, &Stage::ALL)?;
    iterations += cold.iter().map(|r| r.iterations).sum::<usize>();
    let start = if warm_tried {
        Start::ColdAfterWarm
    } else {
        Start::Cold
    };
    let stages = cold;
    Ok(PointResult {
        stages,
        collocation: Vec::new(),
        start,
        seed_from: seed.map(|s| s.from),
        iterations,
        time: t0.elapsed(),
    })
}

/// A neighbour's final decision vector `x` carried onto the grid of
/// `settings`: as it is if it has that grid's size, else its interpolant
/// sampled at that grid's points if it is of that grid refined `2^d`-fold
/// (mesh refinement, `d ≤ 4`, found by the vector's size), else `None`.
fn on_grid<M: Model>(model: &M, settings: &CollocationSettings, x: &[f64]) -> Option<Vec<f64>> {
    let base = collocation::plan::layout(model, settings);
    (0..=4).find_map(|d| {
        let finer = collocation::Layout {
            intervals: base.intervals << d,
            reversal: base.reversal << d,
            ..base
        };
        (finer.n_vars() == x.len()).then(|| {
            if d == 0 {
                Some(x.to_vec())
            } else {
                collocation::plan::refine(model, finer, x, base)
            }
        })?
    })
}

/// Plan one point by collocation: from `seed`'s gait if given and of this
/// grid or a refinement of it (the neighbour's final decision vector,
/// carried onto this grid), else (or if that does not end verified) from
/// the model's straight-line start. `settings` and
/// `model` hold this point's values.
pub fn run_point_collocation<M: Model>(
    model: &M,
    settings: &CollocationSettings,
    seed: Option<&Seed>,
) -> Result<PointResult, CollocationError> {
    let t0 = Instant::now();
    let resolved = collocation::plan::resolve(model, settings);
    let (x0, period) = collocation::plan::start(model, &resolved)?;
    let mut iterations = 0;
    let mut warm_tried = false;
    if let Some(s) = seed
        && let Some(xs) = on_grid(model, &resolved, &s.x)
    {
        let p = collocation::plan_from(model, &resolved, xs, period)?;
        iterations += p.stages.iter().map(|r| r.iterations).sum::<usize>();
        if p.stages.last().is_some_and(|r| r.feasible()) {
            return Ok(PointResult {
                stages: Vec::new(),
                collocation: p.stages,
                start: Start::Warm,
                seed_from: Some(s.from),
                iterations,
                time: t0.elapsed(),
            });
        }
        warm_tried = true;
    }
    let p = collocation::plan_from(model, &resolved, x0, period)?;
    iterations += p.stages.iter().map(|r| r.iterations).sum::<usize>();
    Ok(PointResult {
        stages: Vec::new(),
        collocation: p.stages,
        start: if warm_tried {
            Start::ColdAfterWarm
        } else {
            Start::Cold
        },
        seed_from: seed.filter(|_| warm_tried).map(|s| s.from),
        iterations,
        time: t0.elapsed(),
    })
}
