//! The staged plan: feasibility, then the report's stages 1–3, then the
//! final stage with all of (34)–(41), each warm-started from the last and
//! each verified.

use crate::gait;
use crate::problem::GaitProblem;
use crate::samples::Sample;
use crate::settings::PlanSettings;
use crate::simulate::SimResult;
use crate::stage::Stage;
use crate::verify::{self, Verification};
use model_dsl::runtime::{Model, ModelError};
use solver::{AutoDiff, Options, Status};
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
}

impl StageResult {
    /// Converged and verified.
    pub fn feasible(&self) -> bool {
        self.status.is_success() && self.verification.passed
    }
}

/// Solver options for a stage.
pub fn solver_options(settings: &PlanSettings, stage: Stage) -> Options {
    Options {
        tol: settings.tol,
        max_iter: settings.max_iter,
        mu_init: if stage == Stage::Feasibility {
            0.1
        } else {
            1e-2
        },
        log: false,
        ..Options::default()
    }
}

/// Run every stage of `stages` on `model`.
pub fn plan<M: Model>(
    model: &M,
    settings: &PlanSettings,
    stages: &[Stage],
) -> Result<Vec<StageResult>, PlanError> {
    settings.validate()?;
    let gs = &settings.guess;
    let guess = gait::initial_guess(
        gs.period,
        gs.t_mid,
        gs.q_minus,
        gs.q_mid,
        settings.fourier_terms,
    );
    let mut x = guess.clone();
    let mut out = Vec::new();
    for &stage in stages {
        let problem = GaitProblem::new(model, settings, stage, x.clone(), guess.clone())
            .map_err(|e| PlanError::Setup(e.to_string()))?;
        let nlp = AutoDiff::new(problem);
        let t0 = Instant::now();
        let sol = solver::solve(&nlp, &solver_options(settings, stage), None);
        let solve_time = t0.elapsed();
        if sol.x.iter().all(|v| v.is_finite()) {
            x = sol.x.clone();
        }
        let (samples, sim, verification) = verify::verify(model, settings, stage, &x)?;
        out.push(StageResult {
            stage,
            status: sol.status.clone(),
            iterations: sol.stats.iterations,
            restoration_iterations: sol.stats.restoration_iterations,
            solve_time,
            eval_time: sol.stats.eval_time,
            linalg_time: sol.stats.linalg_time,
            objective: sol.objective,
            x: x.clone(),
            samples,
            sim,
            verification,
        });
    }
    Ok(out)
}
