//! One point of a sweep: the only place that calls the planner.
//!
//! A point with a seed (the final gait of a solved neighbour along its
//! continuation chain) first solves only the final stage, warm, through the
//! planner's warm-start API ([`planner::plan::run_stage`] with a
//! [`solver::WarmStart`]): natural-parameter continuation with an
//! exact-Hessian corrector. The predictor is the secant through the seed
//! and the seed's own predecessor when the seed carries one (first order in
//! the chain's parameter), else the seed itself (zero order); if the first
//! does not verify, the other is tried. Each solve is at most
//! [`warm_iterations`] iterations from a small barrier parameter. If no warm
//! solve ends verified (dense grid and re-simulation; a verified gait at an
//! iteration limit is kept, its row says `converged = false`), the whole
//! staged plan runs cold from the report's guess. Which one was kept is
//! recorded ([`Start`]).
//!
//! Measured (the `warm_probe` numbers in `docs/sweep.md`): along the step
//! length the zero-order start fails in 150 iterations where the secant one
//! converges in 47; along ε the zero-order one converges in 18. L-BFGS
//! warm solves (the earlier corrector) converged in neither direction
//! within 150.

use model_dsl::runtime::Model;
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
    /// The chain parameter (the last axis's value) of point `from`
    /// (absent in folders written before the secant predictor).
    #[serde(default)]
    pub at: Option<f64>,
    /// The solved gait one link further back along the chain, for the
    /// secant predictor.
    #[serde(default)]
    pub prior: Option<Prior>,
}

/// An earlier gait of the chain: where it was solved and its decision vector.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Prior {
    /// Its chain parameter.
    pub at: f64,
    /// Its decision vector.
    pub x: Vec<f64>,
}

impl Seed {
    /// The seed point `from` (chain parameter `at`) hands on after solving
    /// `x` (final primal-dual point `warm`), having been offered `given`.
    fn of(from: usize, at: f64, x: &[f64], warm: &WarmStart, given: Option<&Seed>) -> Self {
        Self {
            from,
            x: x.to_vec(),
            lambda: warm.lambda.clone(),
            z_l: warm.z_l.clone(),
            z_u: warm.z_u.clone(),
            at: Some(at),
            prior: given.and_then(|g| {
                g.at.filter(|&a| a != at).map(|a| Prior {
                    at: a,
                    x: g.x.clone(),
                })
            }),
        }
    }

    /// The secant prediction at chain parameter `at`: `x + (x − x_prior) t`
    /// with `t = (at − a_seed)/(a_seed − a_prior)`, `None` without a prior
    /// (or lengths that differ). `t` is capped at 2: further than twice the
    /// last step a straight line is no better than the seed itself.
    pub fn secant(&self, at: f64) -> Option<Vec<f64>> {
        let (a, p) = (self.at?, self.prior.as_ref()?);
        if p.x.len() != self.x.len() || a == p.at {
            return None;
        }
        let t = ((at - a) / (a - p.at)).clamp(-2.0, 2.0);
        Some(
            self.x
                .iter()
                .zip(&p.x)
                .map(|(x, xp)| x + t * (x - xp))
                .collect(),
        )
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
    /// The kept stages (all five after a cold start, the final stage after a warm one).
    pub stages: Vec<StageResult>,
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

    /// The seed this point hands on: its own final gait if verified, else
    /// the seed it was given (so a failed point does not cut its branch).
    /// `at` is this point's chain parameter (the last axis's value).
    pub fn seed_out(&self, k: usize, at: f64, given: Option<&Seed>) -> Option<Seed> {
        match self.last() {
            Some(r) if r.stage == Stage::Final && r.verification.passed => {
                Some(Seed::of(k, at, &r.x, &r.warm, given))
            }
            _ => given.cloned(),
        }
    }
}

/// Initial barrier parameter of a warm solve: the seed is (near) optimal
/// for a neighbouring problem, so the barrier starts near its end.
const WARM_MU: f64 = 1e-5;

/// The final stage solved warm from `seed` at chain parameter `at`: the
/// secant predictor first when there is one, then the seed itself; the first
/// verified result is kept, else the best (converged, then verified) with
/// the iterations of every solve. `None` if the seed does not fit.
fn final_from_seed<M: Model>(
    model: &M,
    settings: &PlanSettings,
    seed: &Seed,
    at: f64,
) -> Result<Option<(StageResult, usize)>, PlanError> {
    let guess = plan::start_vector(model, settings)?;
    if seed.x.len() != guess.len() {
        return Ok(None);
    }
    let mut starts: Vec<Vec<f64>> = seed.secant(at).into_iter().collect();
    starts.push(seed.x.clone());
    let mut opts = plan::solver_options(settings, Stage::Final);
    opts.mu_init = WARM_MU;
    opts.hessian = HessianApprox::Exact;
    opts.max_iter = warm_iterations(settings);
    let mut iterations = 0;
    let mut best: Option<StageResult> = None;
    let rank = |s: &StageResult| 2 * u8::from(s.verification.passed) + u8::from(s.feasible());
    for mut x in starts {
        if let Some(q) = settings.q1_minus_fixed {
            x[gait::Q1_MINUS] = q;
        }
        let warm = WarmStart {
            x: x.clone(),
            lambda: seed.lambda.clone(),
            z_l: seed.z_l.clone(),
            z_u: seed.z_u.clone(),
        };
        let r = plan::run_stage(
            model,
            settings,
            Stage::Final,
            &x,
            &guess,
            &opts,
            Some(&warm),
            0.0,
        )?;
        iterations += r.iterations;
        let done = r.verification.passed;
        if best.as_ref().is_none_or(|b| rank(&r) > rank(b)) {
            best = Some(r);
        }
        if done {
            break;
        }
    }
    Ok(best.map(|r| (r, iterations)))
}

/// Iteration limit of each warm solve: the planner's polish limit
/// (`polish_iter`), or `max_iter` if that is 0.
pub fn warm_iterations(settings: &PlanSettings) -> usize {
    if settings.polish_iter > 0 {
        settings.polish_iter.min(settings.max_iter)
    } else {
        settings.max_iter
    }
}

/// Plan one point: warm from `seed` if given (final stage only), cold (all
/// stages from the guess) otherwise or if no warm solve ends verified.
/// `settings` must already hold this point's values (and `model` its
/// parameters); `at` is the point's chain parameter (the last axis's value).
pub fn run_point<M: Model>(
    model: &M,
    settings: &PlanSettings,
    seed: Option<&Seed>,
    at: f64,
) -> Result<PointResult, PlanError> {
    let t0 = Instant::now();
    let mut iterations = 0;
    let mut warm_tried = false;
    if let Some(s) = seed
        && let Some((r, it)) = final_from_seed(model, settings, s, at)?
    {
        iterations += it;
        // A verified gait (dense grid and re-simulation) is kept even at an
        // iteration limit; the row says whether it converged.
        if r.verification.passed {
            return Ok(PointResult {
                stages: vec![r],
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
        start,
        seed_from: seed.map(|s| s.from),
        iterations,
        time: t0.elapsed(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seed(at: Option<f64>, x: Vec<f64>, prior: Option<Prior>) -> Seed {
        Seed {
            from: 1,
            x,
            lambda: vec![],
            z_l: vec![],
            z_u: vec![],
            at,
            prior,
        }
    }

    #[test]
    fn secant_extends_the_line_through_seed_and_prior() {
        let p = Prior {
            at: 0.0,
            x: vec![1.0, 2.0],
        };
        let s = seed(Some(0.5), vec![2.0, 1.0], Some(p));
        // t = (1.0 - 0.5) / (0.5 - 0.0) = 1: one more step along the line.
        assert_eq!(s.secant(1.0), Some(vec![3.0, 0.0]));
        // Backwards along the chain works too (t = -1 gives the prior).
        assert_eq!(s.secant(0.0), Some(vec![1.0, 2.0]));
        // Far along, the step is capped at twice the last one.
        assert_eq!(s.secant(10.0), Some(vec![4.0, -1.0]));
    }

    #[test]
    fn no_secant_without_a_prior_or_position() {
        assert_eq!(seed(Some(0.5), vec![2.0], None).secant(1.0), None);
        let p = Prior {
            at: 0.0,
            x: vec![1.0],
        };
        assert_eq!(seed(None, vec![2.0], Some(p.clone())).secant(1.0), None);
        // A prior of another length (another basis) is not used.
        assert_eq!(seed(Some(0.5), vec![2.0, 3.0], Some(p)).secant(1.0), None);
    }

    #[test]
    fn a_verified_gait_hands_on_its_predecessor_as_prior() {
        let given = seed(Some(0.25), vec![7.0], None);
        let w = WarmStart {
            x: vec![8.0],
            lambda: vec![],
            z_l: vec![],
            z_u: vec![],
        };
        let g = Seed::of(4, 0.5, &w.x, &w, Some(&given));
        assert_eq!(g.at, Some(0.5));
        assert_eq!(
            g.prior,
            Some(Prior {
                at: 0.25,
                x: vec![7.0]
            })
        );
        // A root (no seed given) has no prior.
        assert_eq!(Seed::of(0, 0.5, &w.x, &w, None).prior, None);
        // Nor does a gait whose seed sat at the same parameter.
        let same = seed(Some(0.5), vec![7.0], None);
        assert_eq!(Seed::of(4, 0.5, &w.x, &w, Some(&same)).prior, None);
    }
}
