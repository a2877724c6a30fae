//! What a plan reports about each stage, as typed `Serialize` values: the
//! names of the decision variables and [`StageReport`], the content of a
//! stage's `stageK.json`. Nothing here writes files: the CLI's `output` crate
//! writes `stageK.csv` (from [`crate::Sample::values`]), `stageK.json` (from
//! [`StageReport`]), the figures and the animation.

use crate::plan::StageResult;
use crate::settings::{Objective, PlanSettings};
use crate::stage::Stage;
use crate::verify::Metrics;
use serde::Serialize;
use std::collections::BTreeMap;

/// Names of the decision variables, in order.
pub fn variable_names(n_terms: usize) -> Vec<String> {
    let mut v = variable_names_head();
    let nc = n_terms / 2;
    v.extend((0..nc).map(|k| format!("a{k}")));
    v.extend((1..=n_terms - nc).map(|k| format!("b{k}")));
    v
}

/// Names of the decision variables with `n` B-spline coefficients `c0 …`.
pub fn spline_variable_names(n: usize) -> Vec<String> {
    let mut v = variable_names_head();
    v.extend((0..n).map(|k| format!("c{k}")));
    v
}

fn variable_names_head() -> Vec<String> {
    [
        "T",
        "t_m",
        "q1_minus",
        "dq1_minus",
        "dq2_minus",
        "q1_mid",
        "q2_mid",
        "dq1_mid",
        "dq2_mid",
        "s_reversal",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}

/// The names of `settings`' decision vector.
pub fn names_for(settings: &PlanSettings) -> Vec<String> {
    match crate::gait::Basis::from_settings(settings) {
        crate::gait::Basis::Fourier(b) => variable_names(b.len()),
        crate::gait::Basis::Spline(b) => spline_variable_names(b.len()),
    }
}

/// What the re-simulation of a stage reports.
#[derive(Clone, Debug, Serialize)]
pub struct SimulationReport {
    /// Time of the simulated impact, if any.
    pub impact_time: Option<f64>,
    /// Times of contacts before the planned impact.
    pub early_contacts: Vec<f64>,
}

/// One stage of a plan as `stageK.json` holds it (the file adds the list
/// of figures written and what the caller adds, e.g. Floquet multipliers).
#[derive(Clone, Debug, Serialize)]
pub struct StageReport<'a> {
    /// The stage.
    pub stage: Stage,
    /// Its label (`4 all (34)-(41)`).
    pub label: &'static str,
    /// Solver status by its Rust name (`Solved`, `MaxIterations`, …).
    pub status: String,
    /// The solver converged.
    pub converged: bool,
    /// The gait passed verification (dense grid and re-simulation).
    pub verified: bool,
    /// Converged and verified.
    pub feasible: bool,
    /// Solver iterations.
    pub iterations: usize,
    /// Of which in restoration.
    pub restoration_iterations: usize,
    /// Solve time (s).
    pub solve_time_s: f64,
    /// Of which evaluating the NLP (s).
    pub eval_time_s: f64,
    /// Of which in linear algebra (s).
    pub linalg_time_s: f64,
    /// The objective's value.
    pub objective: f64,
    /// The homotopy steps `(weight, name, iterations)` (and any grid
    /// refinement, weight 0, named `grid N: status`).
    pub homotopy: &'a [(f64, String, usize)],
    /// The optimiser's grid the stage was solved on.
    pub grid: usize,
    /// Which objective.
    pub objective_kind: Objective,
    /// The decision variables by name.
    pub variables: BTreeMap<String, f64>,
    /// The pre-impact configuration.
    pub q_minus: [f64; 2],
    /// The verification's measurements.
    pub metrics: &'a Metrics,
    /// The checks that failed.
    pub failures: &'a [String],
    /// The re-simulation.
    pub simulation: SimulationReport,
    /// The settings the stage was planned with.
    pub settings: &'a PlanSettings,
    /// The model's parameters (model parameters are not plan settings).
    pub model_parameters: BTreeMap<String, f64>,
    /// The sample table beside it.
    pub csv: String,
}

impl<'a> StageReport<'a> {
    /// The report of `r`, planned with `settings` on a model with `parameters`.
    pub fn new(
        r: &'a StageResult,
        settings: &'a PlanSettings,
        parameters: &[(String, f64)],
    ) -> Self {
        let k = r.stage.index();
        Self {
            stage: r.stage,
            label: r.stage.label(),
            status: format!("{:?}", r.status),
            converged: r.status.is_success(),
            verified: r.verification.passed,
            feasible: r.feasible(),
            iterations: r.iterations,
            restoration_iterations: r.restoration_iterations,
            solve_time_s: r.solve_time.as_secs_f64(),
            eval_time_s: r.eval_time.as_secs_f64(),
            linalg_time_s: r.linalg_time.as_secs_f64(),
            objective: r.objective,
            homotopy: &r.homotopy,
            grid: r.grid,
            objective_kind: settings.stages.objective,
            variables: names_for(settings)
                .into_iter()
                .zip(r.x.iter().copied())
                .collect(),
            q_minus: r.verification.metrics.q_minus,
            metrics: &r.verification.metrics,
            failures: &r.verification.failures,
            simulation: SimulationReport {
                impact_time: r.sim.impact_time,
                early_contacts: r.sim.early_contacts.clone(),
            },
            settings,
            model_parameters: parameters.iter().cloned().collect(),
            csv: format!("stage{k}.csv"),
        }
    }
}
