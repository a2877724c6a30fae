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
    /// The flat transcription did not verify this point and collocation was
    /// tried after it ([`retry_by_collocation`]): how the flat plan ended
    /// (and, when collocation failed too and the flat result is kept, how
    /// collocation ended).
    pub retried: Option<String>,
}

impl PointResult {
    /// The last stage (the point's gait).
    pub fn last(&self) -> Option<&StageResult> {
        self.stages.last()
    }

    /// The point's final stage verified (whichever transcription made it).
    pub fn verified(&self) -> bool {
        match self.last_collocation() {
            Some(c) => c.feasible() && c.stage + 1 == collocation::STAGES.len(),
            None => self
                .last()
                .is_some_and(|s| s.stage == Stage::Final && s.verification.passed),
        }
    }

    /// How the kept final stage ended, in a few words (`MaxIterations`,
    /// `not verified: …`).
    pub fn outcome(&self) -> String {
        let (status, failure) = match (self.last_collocation(), self.last()) {
            (Some(c), _) => (
                format!("{:?}", c.status),
                c.verification.failures.first().cloned(),
            ),
            (None, Some(s)) => (
                format!("stage {} {:?}", s.stage.index(), s.status),
                s.verification.failures.first().cloned(),
            ),
            (None, None) => ("no stage".into(), None),
        };
        match failure {
            Some(f) if !self.verified() => format!("{status}, not verified: {f}"),
            _ => status,
        }
    }

    /// The last collocation stage, if this is a collocation point.
    pub fn last_collocation(&self) -> Option<&CollocationStageResult> {
        self.collocation.last()
    }

    /// The seed this point hands on: its own final gait if verified, else
    /// the seed it was given (so a failed point does not cut its branch).
    pub fn seed_out(&self, k: usize, given: Option<&Seed>) -> Option<Seed> {
        // A flat vector point hands on its collocation seed's gait (on the
        // collocation grid a neighbour's collocation plan starts from), not the
        // flat stage's fine verification grid.
        let seed = self.collocation.iter().rev().find(|r| !r.is_flat_output());
        if let Some(r) = seed.or(self.last_collocation()) {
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
                retried: None,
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
        retried: None,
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

/// `settings` on the grid a neighbour's vector `x` is on, when that is this
/// point's grid refined `2^d`-fold (`1 ≤ d ≤ 4`) within `max_intervals`.
fn refined_settings<M: Model>(
    model: &M,
    settings: &CollocationSettings,
    x: &[f64],
) -> Option<CollocationSettings> {
    let base = collocation::plan::layout(model, settings);
    (1..=4).find_map(|d| {
        let fine = CollocationSettings {
            intervals: base.intervals << d,
            ..settings.clone()
        };
        if fine.intervals > fine.max_intervals {
            return None;
        }
        let l = collocation::plan::layout(model, &fine);
        (l.n_vars() == x.len() && l.reversal == base.reversal << d).then_some(fine)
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
    // A neighbour's gait on a refined grid starts this point on that grid (its
    // vector as it is), so the point is not solved again from the coarse grid up.
    let warm = seed.and_then(|s| match refined_settings(model, &resolved, &s.x) {
        Some(fine) => Some((s, fine, s.x.clone())),
        None => on_grid(model, &resolved, &s.x).map(|xs| (s, resolved.clone(), xs)),
    });
    if let Some((s, warm_settings, xs)) = warm {
        let p = collocation::plan_from(model, &warm_settings, xs, period)?;
        iterations += p.stages.iter().map(|r| r.iterations).sum::<usize>();
        if p.stages.last().is_some_and(|r| r.feasible()) {
            return Ok(PointResult {
                stages: Vec::new(),
                collocation: p.stages,
                start: Start::Warm,
                seed_from: Some(s.from),
                iterations,
                time: t0.elapsed(),
                retried: None,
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
        retried: None,
    })
}

/// Plan one point of a model in the checked flatness class with a vector flat
/// output, as `flatwalk plan` does: by collocation (warm from `seed` as in
/// [`run_point_collocation`]), then the flat stage from that gait
/// ([`planner::flatvec::plan::from_stages`]), kept after the collocation stages.
pub fn run_point_flat_vector<M: Model>(
    model: &M,
    settings: &CollocationSettings,
    seed: Option<&Seed>,
) -> Result<PointResult, CollocationError> {
    let t0 = Instant::now();
    let s = planner::flatvec::plan::settings(model, settings)?;
    let mut p = run_point_collocation(model, &s, seed)?;
    let flat = planner::flatvec::plan::from_stages(model, &s, &p.collocation)?;
    p.iterations += flat.iterations;
    p.collocation.push(flat);
    p.time = t0.elapsed();
    Ok(p)
}

/// The collocation settings a point the flat transcription did not verify
/// is retried with: `base` (the sweep's retry settings: N = 40, the swing
/// reversal (41) as meant for a model with a swing angle), with the flat
/// point's own step, period bounds, friction and (40) margin, in the
/// model's units. The step is the flat plan's fixed `q1⁻` carried to the
/// contact point, `L = −x_c(q⁻)` on the switching surface; without a fixed
/// `q1⁻` the step is left free.
pub fn retry_settings<M: Model>(
    model: &M,
    flat: &PlanSettings,
    base: &CollocationSettings,
) -> Result<CollocationSettings, PlanError> {
    let flat = flat.for_model(model)?;
    let c = &flat.constraints;
    let mut s = base.clone();
    match c.q1_minus_fixed {
        Some(q1) => {
            let q2 = gait::surface_q2(model, q1)?;
            s.constraints.step_length = Some(planner::problem::step_length(model, &[q1, q2]));
            s.constraints.free_step = false;
        }
        None => s.constraints.free_step = true,
    }
    s.constraints.period_min = Some(c.period_min);
    s.constraints.period_max = Some(c.period_max);
    s.constraints.friction = c.friction;
    s.constraints.ydd_margin = Some(c.ydd_margin);
    s.constraints.swing_reversal = base.constraints.swing_reversal && model.has_swing_angle();
    Ok(s)
}

/// The default retry settings of a flat sweep ([`retry_settings`] fills in
/// each point's step and bounds): Hermite–Simpson on N = 40 intervals with
/// the swing reversal (41) as meant, the setting under which collocation
/// verifies the gaits the flat transcription misses (issue 20's points).
pub fn default_retry() -> CollocationSettings {
    let mut s = CollocationSettings {
        intervals: 40,
        ..Default::default()
    };
    s.constraints.swing_reversal = true;
    s
}

/// A flat point's result `flat` (or its error) followed, when it did not
/// verify, by a collocation plan with `retry` settings
/// ([`retry_settings`]); the verified one is kept, else the flat one with
/// the collocation outcome noted in [`PointResult::retried`].
pub fn retry_by_collocation<M: Model>(
    model: &M,
    flat_settings: &PlanSettings,
    retry: &CollocationSettings,
    seed: Option<&Seed>,
    flat: Result<PointResult, String>,
) -> Result<PointResult, String> {
    if flat.as_ref().is_ok_and(PointResult::verified) {
        return flat;
    }
    let flat_outcome = match &flat {
        Ok(r) => format!("flat: {}", r.outcome()),
        Err(e) => format!("flat: error: {e}"),
    };
    let colloc = retry_settings(model, flat_settings, retry)
        .map_err(|e| e.to_string())
        .and_then(|s| run_point_collocation(model, &s, seed).map_err(|e| e.to_string()));
    let (its, time) = flat
        .as_ref()
        .map_or((0, Duration::ZERO), |r| (r.iterations, r.time));
    match (colloc, flat) {
        (Ok(mut c), flat) if c.verified() => {
            c.iterations += its;
            c.time += time;
            if let Ok(f) = flat {
                c.stages = f.stages;
            }
            c.retried = Some(flat_outcome);
            Ok(c)
        }
        (c, Ok(mut f)) => {
            let how = match c {
                Ok(c) => {
                    f.iterations += c.iterations;
                    f.time += c.time;
                    c.outcome()
                }
                Err(e) => format!("error: {e}"),
            };
            f.retried = Some(format!("{flat_outcome}; collocation retry: {how}"));
            Ok(f)
        }
        (Ok(c), Err(e)) => Err(format!("{e}; collocation retry: {}", c.outcome())),
        (Err(ce), Err(e)) => Err(format!("{e}; collocation retry: error: {ce}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_retry_takes_the_flat_points_step_and_bounds() {
        let m = models::Biped2::default();
        let mut flat = PlanSettings::default();
        flat.constraints.q1_minus_fixed = Some(-0.06);
        flat.constraints.friction = Some(0.8);
        let s = retry_settings(&m, &flat, &default_retry()).unwrap();
        // biped2 with unit legs: the swing foot at impact is 2 |sin q1⁻| ahead.
        let l = s.constraints.step_length.unwrap();
        assert!((l - 2.0 * 0.06f64.sin()).abs() < 1e-12, "{l}");
        assert!(!s.constraints.free_step);
        // biped2 is nondimensional (τ = 1): the flat bounds as they are.
        assert_eq!(s.constraints.period_min, Some(0.5));
        assert_eq!(s.constraints.period_max, Some(3.0));
        assert_eq!(s.constraints.friction, Some(0.8));
        assert_eq!(s.constraints.ydd_margin, Some(0.02));
        assert!(
            s.constraints.swing_reversal,
            "biped2 declares a swing angle"
        );
        assert_eq!(s.intervals, 40);
        // A free step stays free; a model without a swing angle gets no (41).
        flat.constraints.q1_minus_fixed = None;
        assert!(
            retry_settings(&m, &flat, &default_retry())
                .unwrap()
                .constraints
                .free_step
        );
    }

    /// A flat plan cut short (3 iterations a stage: not verified) at issue 20's
    /// (ε, q1⁻) = (0.1, −0.06) is replaced by the collocation retry's verified gait
    /// (N = 40, swing reversal; ≈ 4 s in all). The short cut keeps the test from
    /// depending on how the flat plan of that point ends.
    #[test]
    fn a_failed_flat_point_is_replaced_by_a_verified_collocation_gait() {
        let mut m = models::Biped2::default();
        m.set_parameter("eps", 0.1).unwrap();
        let mut flat = PlanSettings::default();
        flat.constraints.q1_minus_fixed = Some(-0.06);
        flat.solver.max_iter = 3;
        flat.solver.polish_iter = 0;
        let first = run_point(&m, &flat, None).map_err(|e| e.to_string());
        assert!(first.as_ref().is_ok_and(|r| !r.verified()));
        let retry = default_retry();
        let r = retry_by_collocation(&m, &flat, &retry, None, first.clone()).unwrap();
        assert!(r.verified(), "{}", r.outcome());
        assert!(r.last_collocation().is_some() && !r.stages.is_empty());
        let how = r.retried.clone().unwrap();
        assert!(how.starts_with("flat: stage "), "{how}");
        let none = crate::stability::RowFigures::none("-");
        let row = crate::Row::new(0, vec![], String::new(), &r, none.clone());
        assert_eq!(row.transcription, "collocation retry");
        assert!(row.verified);
        assert!(
            (row.step_length - 2.0 * 0.06f64.sin()).abs() < 1e-5,
            "{}",
            row.step_length
        );
        // A retry that fails too keeps the flat result, saying how both ended.
        let mut short = retry.clone();
        short.solver.max_iter = 2;
        short.max_intervals = short.intervals;
        let r = retry_by_collocation(&m, &flat, &short, None, first).unwrap();
        assert!(!r.verified() && r.last_collocation().is_none());
        let row = crate::Row::new(0, vec![], String::new(), &r, none);
        assert_eq!(row.transcription, "flat");
        assert!(
            row.failure.starts_with("flat: stage ")
                && row.failure.contains("; collocation retry: "),
            "{}",
            row.failure
        );
    }
}
