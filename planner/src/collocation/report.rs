//! What a collocation plan shows, as typed values: the CSV columns (the
//! model's coordinate and input names) and one row of numbers per dense
//! sample, [`CollocationReport`] (the content of `collocationK.json`) and
//! figures labelled with the model's names. Nothing here writes files: the
//! CLI's `output` crate writes them (CSV through the csv crate, JSON
//! through serde) and prints the stage table.

use super::layout::Scheme;
use super::plan::{CollocationPlan, CollocationStageResult};
use super::sim::SimReport;
use super::verify::{CollocationMetrics, DenseSample, RowCheck};
use serde::Serialize;
use viz::{Figure, Plot, Series};

/// CSV columns: `t`, each coordinate, `d<coord>`, `dd<coord>`, each input,
/// `contact_x, contact_z, F_T, N`.
pub fn csv_columns(coordinates: &[String], inputs: &[String]) -> Vec<String> {
    let mut h = vec!["t".to_string()];
    h.extend(coordinates.iter().cloned());
    h.extend(coordinates.iter().map(|c| format!("d{c}")));
    h.extend(coordinates.iter().map(|c| format!("dd{c}")));
    h.extend(inputs.iter().cloned());
    h.extend(["contact_x", "contact_z", "F_T", "N"].map(String::from));
    h
}

/// One dense sample as a CSV row, in the order of [`csv_columns`].
pub fn csv_row(d: &DenseSample) -> Vec<f64> {
    std::iter::once(d.t)
        .chain(d.q.iter().copied())
        .chain(d.dq.iter().copied())
        .chain(d.ddq.iter().copied())
        .chain(d.u.iter().copied())
        .chain(d.contact)
        .chain(d.reaction)
        .collect()
}

/// One collocation stage as `collocationK.json` holds it (everything but the
/// dense samples, which are in `collocationK.csv`).
#[derive(Clone, Debug, Serialize)]
pub struct CollocationReport<'a> {
    /// What planned the stage ([`CollocationStageResult::transcription`]).
    pub transcription: &'static str,
    /// Model name.
    pub model: &'a str,
    /// Coordinate names.
    pub coordinates: &'a [String],
    /// Input names.
    pub inputs: &'a [String],
    /// Collocation scheme.
    pub scheme: Scheme,
    /// Intervals of the grid the stage was solved on.
    pub intervals: usize,
    /// How many times the grid was doubled (mesh refinement) for this stage.
    pub refinements: usize,
    /// Stage index.
    pub stage: usize,
    /// Stage name.
    pub name: &'static str,
    /// Solver status by its Rust name (`Solved`, `MaxIterations`, …).
    pub status: String,
    /// The solver converged.
    pub converged: bool,
    /// The gait passed verification.
    pub verified: bool,
    /// Converged and verified.
    pub feasible: bool,
    /// Solver iterations.
    pub iterations: usize,
    /// Solve time (s).
    pub solve_time_s: f64,
    /// The objective's value.
    pub objective: f64,
    /// Measured numbers.
    pub metrics: &'a CollocationMetrics,
    /// Every table row's verification.
    pub rows: &'a [RowCheck],
    /// The re-simulation.
    pub simulation: &'a SimReport,
    /// The checks that failed.
    pub failures: &'a [String],
    /// The decision vector.
    pub x: &'a [f64],
}

impl<'a> CollocationReport<'a> {
    /// The report of stage `r` of `plan`.
    pub fn new(plan: &'a CollocationPlan, r: &'a CollocationStageResult) -> Self {
        let v = &r.verification;
        Self {
            transcription: r.transcription(),
            model: &plan.model,
            coordinates: &plan.coordinates,
            inputs: &plan.inputs,
            scheme: r.layout.scheme,
            intervals: r.layout.intervals,
            refinements: r.refinements,
            stage: r.stage,
            name: r.name,
            status: format!("{:?}", r.status),
            converged: r.status.is_success(),
            verified: v.passed,
            feasible: r.feasible(),
            iterations: r.iterations,
            solve_time_s: r.solve_time.as_secs_f64(),
            objective: r.objective,
            metrics: &v.metrics,
            rows: &v.rows,
            simulation: &v.sim,
            failures: &v.failures,
            x: &r.x,
        }
    }
}
/// Figures of one stage, `(stem, figure)`: coordinates, rates, inputs,
/// contact point and reaction, each series named after the model's names.
pub fn figures(plan: &CollocationPlan, r: &CollocationStageResult) -> Vec<(String, Figure)> {
    let (k, label) = (r.stage, r.label());
    let t: Vec<f64> = r.dense.iter().map(|d| d.t).collect();
    let s = |name: String, f: &dyn Fn(&super::verify::DenseSample) -> f64| {
        Series::new(name, t.clone(), r.dense.iter().map(f).collect())
    };
    let mut q = Plot::new("coordinates", "t", "q");
    let mut dq = Plot::new("rates", "t", "dq/dt");
    for (i, c) in plan.coordinates.iter().enumerate() {
        q = q.with_series(s(c.clone(), &|d| d.q[i]));
        dq = dq.with_series(s(format!("d{c}"), &|d| d.dq[i]));
    }
    let mut u = Plot::new("inputs", "t", "u");
    for (i, c) in plan.inputs.iter().enumerate() {
        u = u.with_series(s(c.clone(), &|d| d.u[i]));
    }
    let contact = Plot::new("contact point", "t", "position")
        .with_series(s("contact_x".into(), &|d| d.contact[0]))
        .with_series(s("contact_z".into(), &|d| d.contact[1]))
        .with_hline(0.0, "0");
    let force = Plot::new("ground reaction", "t", "force")
        .with_series(s("F_T".into(), &|d| d.reaction[0]))
        .with_series(s("N".into(), &|d| d.reaction[1]))
        .with_hline(0.0, "0");
    vec![
        (
            format!("stage{k}_q"),
            Figure::new(
                format!("{} stage {label}: coordinates and rates", plan.model),
                vec![q, dq],
                2,
            ),
        ),
        (
            format!("stage{k}_u"),
            Figure::new(format!("{} stage {label}: inputs", plan.model), vec![u], 1),
        ),
        (
            format!("stage{k}_contact"),
            Figure::new(
                format!(
                    "{} stage {label}: contact point and ground reaction",
                    plan.model
                ),
                vec![contact, force],
                2,
            ),
        ),
    ]
}
