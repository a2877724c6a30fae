//! `flatwalk plan [--model FILE.model] [--set NAME=VALUE]... [--transcription
//! flat|collocation] [--config FILE.toml] [--out DIR]`: plan a cyclic gait of
//! the embedded compiled biped2 (no `--model`) or of any model file (loaded
//! at run time), by the flat transcription (default when the model passes
//! the flat check) or by direct collocation (default otherwise), print the
//! stage table, and write CSV, JSON, figures (and, for the flat
//! transcription, an animation) as one output set ([`super::outdir`]).

use super::gaitfile;
use super::outdir::Staged;
use super::params::Source;
use super::{CliError, Outcome};
use crate::{out, outln};
use model_dsl::runtime::Model;
use planner::{GaitRecord, ModelRef, ModelSource, PlanConfig, PlanSettings, Stage, Transcription};
use std::path::{Path, PathBuf};

/// Transcription on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum TranscriptionArg {
    /// Flat-output parametrisation (flat models only).
    Flat,
    /// Direct collocation (any model).
    Collocation,
}

/// Arguments of `flatwalk plan`.
#[derive(Debug, clap::Args)]
pub struct PlanArgs {
    /// A `.model` file, or the name of a shipped model (every file of
    /// `models/`; biped2, biped2_dim, compass, simplest_walker and
    /// compass_slope compiled, the others interpreted from the embedded
    /// source); default: the compiled biped2.
    #[arg(long, value_name = "FILE.model|NAME")]
    pub model: Option<PathBuf>,
    /// Override a model parameter (repeatable; after the config's `[model]` table).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Transcription (default: flat when the model passes the flat check, else collocation).
    #[arg(long, value_enum)]
    pub transcription: Option<TranscriptionArg>,
    /// Plan settings (TOML; every key optional, unknown keys are errors).
    #[arg(long, value_name = "FILE.toml")]
    pub config: Option<PathBuf>,
    /// Output folder (replaced as a whole at the end of the run).
    #[arg(long, value_name = "DIR", default_value = "plan-out")]
    pub out: PathBuf,
}

/// `NAME=VALUE` pairs of `--set`, each value a finite number.
pub fn parse_sets(sets: &[String]) -> Result<Vec<(String, f64)>, CliError> {
    sets.iter()
        .map(|s| {
            let (k, v) = s.split_once('=').ok_or_else(|| {
                CliError::Failed(format!(
                    "--set {s}: expected NAME=VALUE (e.g. --set eps=0.1)"
                ))
            })?;
            let x: f64 = v
                .trim()
                .parse()
                .ok()
                .filter(|x: &f64| x.is_finite())
                .ok_or_else(|| {
                    CliError::Failed(format!("--set {s}: `{v}` is not a finite number"))
                })?;
            Ok((k.trim().to_string(), x))
        })
        .collect()
}

/// Run the subcommand.
pub fn run(args: &PlanArgs) -> Result<Outcome, CliError> {
    let config = match &args.config {
        Some(p) => {
            let text = super::input::read_config(p)?;
            PlanConfig::from_toml(&text).map_err(|e| e.in_file(p.display()).to_string())?
        }
        None => PlanConfig::default(),
    };
    let mut params = config.model.clone();
    params.extend(parse_sets(&args.set)?);
    let asked = args
        .transcription
        .map(|t| match t {
            TranscriptionArg::Flat => Transcription::Flat,
            TranscriptionArg::Collocation => Transcription::Collocation,
        })
        .or(config.transcription);
    match &args.model {
        None => {
            let mut m = models::Biped2::default();
            set_params(&mut m, &params)?;
            if let Some(src) = Source::embedded("biped2") {
                src.check(&params)?;
            }
            let src = Source::embedded("biped2")
                .ok_or_else(|| CliError::Failed("no source for biped2".into()))?;
            let r = gaitfile::model_ref(
                &m,
                ModelSource::Builtin {
                    name: "biped2".into(),
                },
                &src,
            );
            run_model(&m, r, "embedded, compiled", asked, &config, &args.out)
        }
        // A built-in name (and no file of that name): the compiled model,
        // as `derive`, `simulate` and `limit-cycle` take it.
        Some(path) if super::walker::means_builtin(path) => {
            let mut loaded = super::walker::load(path)?;
            let src = super::walker::source(path, &loaded)?;
            let name = path.display().to_string();
            let how = format!("built-in, {}", super::walker::kind(&loaded));
            crate::with_model!(&mut loaded, m => {
                set_params(m, &params)?;
                src.check(&params)?;
                let r = gaitfile::model_ref(&*m, ModelSource::Builtin { name }, &src);
                run_model(&*m, r, &how, asked, &config, &args.out)
            })
        }
        Some(path) => {
            let mut m = model_dsl::Interpreted::from_file(path)
                .map_err(|e| CliError::Failed(e.to_string()))?;
            set_params(&mut m, &params)?;
            let src = Source::file(path)?;
            if !params.is_empty() {
                src.check(&params)?;
            }
            let source = ModelSource::File {
                path: path.display().to_string(),
            };
            let r = gaitfile::model_ref(&m, source, &src);
            run_model(
                &m,
                r,
                &format!("{}, interpreted", path.display()),
                asked,
                &config,
                &args.out,
            )
        }
    }
}

/// Set `params` (a config's `[model]` and `--set`), then check the mass
/// matrix with them: a value the file's own checks allow can still make it
/// singular (biped2's `eps = 0`: no inertia on q2). The error names the values.
fn set_params<M: Model>(m: &mut M, params: &[(String, f64)]) -> Result<(), CliError> {
    for (k, v) in params {
        m.set_parameter(k, *v).map_err(|e| {
            let known: Vec<String> = m.parameters().into_iter().map(|p| p.0).collect();
            CliError::Failed(format!("{e} (free parameters: {})", known.join(", ")))
        })?;
    }
    if !params.is_empty() {
        model_dsl::derive::regular::check_model(m).map_err(|e| {
            let shown: Vec<String> = params.iter().map(|(k, v)| format!("{k} = {v}")).collect();
            CliError::Failed(format!(
                "model parameters {} (from [model] or --set): {e}",
                shown.join(", ")
            ))
        })?;
    }
    Ok(())
}

/// Why `model` is not flat, if it is not.
fn flat_reason<M: Model>(m: &M) -> Option<String> {
    if m.is_flat() {
        return None;
    }
    Some(match m.flat_output(&vec![0.0; m.dof()]) {
        Err(e) => e.to_string(),
        Ok(_) => format!("model `{}` has no flat output", m.name()),
    })
}

fn run_model<M: Model + Sync>(
    model: &M,
    model_ref: ModelRef,
    origin: &str,
    asked: Option<Transcription>,
    config: &PlanConfig,
    out_dir: &Path,
) -> Result<Outcome, CliError> {
    let params: Vec<String> = model
        .parameters()
        .iter()
        .map(|(k, v)| format!("{k} = {v}"))
        .collect();
    outln!(
        "flatwalk plan: model {} ({origin}; {})",
        model.name(),
        if params.is_empty() {
            "no free parameters".into()
        } else {
            params.join(", ")
        }
    );
    if !model.has_contact() {
        return Err(CliError::Failed(format!(
            "model `{}` cannot be planned: it has no contact point (`contact POINT` and \
             `relabel …`), so it has no impacts and cannot walk",
            model.name()
        )));
    }
    if model.inputs().is_empty() {
        return Err(CliError::Failed(format!(
            "model `{}` cannot be planned: it has no input (declare one with `input NAME on COORD`)",
            model.name()
        )));
    }
    // A flat output of the checked class with more than two coordinates: the flat
    // transcription of vector outputs (planner::flatvec).
    let vector_flat = model_dsl::runtime::flat_class::is_vector(model);
    if vector_flat && asked != Some(Transcription::Collocation) {
        outln!(
            "transcription: flat, vector output of the checked class ({}; --transcription collocation for the other)",
            if asked.is_some() {
                "asked for"
            } else {
                "the model is in the class"
            }
        );
        return run_collocation(model, model_ref, config, out_dir, true);
    }
    let reason = flat_reason(model);
    let transcription = match (asked, &reason) {
        (Some(Transcription::Flat), Some(why)) => {
            return Err(CliError::Failed(format!(
                "the flat transcription needs a flat model: {why}; use --transcription collocation"
            )));
        }
        (Some(Transcription::Flat), None) if model.dof() != 2 || model.inputs().len() != 1 => {
            return Err(CliError::Failed(format!(
                "the flat transcription plans two coordinates and one input; model `{}` has {} and {}: use --transcription collocation",
                model.name(),
                model.dof(),
                model.inputs().len()
            )));
        }
        (Some(t), _) => {
            outln!("transcription: {} (asked for)", name(t));
            t
        }
        (None, None) => {
            outln!(
                "transcription: flat (the model passes the flat check; --transcription collocation for the other)"
            );
            Transcription::Flat
        }
        (None, Some(why)) => {
            outln!("transcription: collocation (not flat: {why})");
            Transcription::Collocation
        }
    };
    match transcription {
        Transcription::Flat => run_flat(model, model_ref, &config.flat, out_dir),
        Transcription::Collocation => run_collocation(model, model_ref, config, out_dir, false),
    }
}

fn name(t: Transcription) -> &'static str {
    match t {
        Transcription::Flat => "flat",
        Transcription::Collocation => "collocation",
    }
}

/// `flat`: plan by the flat transcription of the model's vector output
/// (`planner::flatvec`), which writes the same files as collocation.
fn run_collocation<M: Model + Sync>(
    model: &M,
    model_ref: ModelRef,
    config: &PlanConfig,
    out_dir: &Path,
    flat: bool,
) -> Result<Outcome, CliError> {
    use planner::collocation;
    let s = collocation::plan::resolve(model, &config.collocation);
    let staged = Staged::begin(out_dir)?;
    let out = staged.path().to_path_buf();
    outln!(
        "collocation: {:?}, {} intervals (refined up to {} where verification fails only between the points; verification: {} dense points per interval, re-simulation), step length {:.4}{}, objective {:?}",
        s.scheme,
        s.intervals,
        s.max_intervals,
        s.verify.factor,
        s.constraints.step_length.unwrap_or(f64::NAN),
        if s.constraints.free_step {
            " (guess; free)"
        } else {
            " (fixed)"
        },
        s.objective
    );
    let t0 = std::time::Instant::now();
    if flat {
        outln!(
            "flat output: {} spline segments per component (if the stage does not verify, solved again on {}), rows at the points of {} intervals, verified on {}; seed: the collocation plan's gait",
            planner::flatvec::plan::SEGMENTS[0],
            planner::flatvec::plan::SEGMENTS[1..]
                .iter()
                .map(|k| k.to_string())
                .collect::<Vec<_>>()
                .join(", then "),
            planner::flatvec::plan::NLP_REFINE * s.intervals,
            planner::flatvec::plan::NLP_REFINE
                * planner::flatvec::plan::VERIFY_REFINE
                * s.intervals
        );
    }
    let plan = if flat {
        planner::flatvec::plan(model, &s)
    } else {
        collocation::plan(model, &s)
    }
    .map_err(|e| CliError::Failed(e.to_string()))?;
    out!("{}", output::collocation_table(&plan));
    outln!("total plan time {:.2}s", t0.elapsed().as_secs_f64());
    let stab = super::plan_stability::collocation(model, &plan.stages)?;
    for r in &plan.stages {
        let rec = GaitRecord::from_collocation(model_ref.clone(), r);
        let mut extra = super::plan_stability::stage_fields(&stab, r.stage);
        gait_fields(&mut extra, &rec)?;
        output::collocation::write_stage(&out, &plan, r, &extra, true)
            .map_err(|e| CliError::Failed(e.to_string()))?;
        for f in &r.verification.failures {
            outln!("  stage {}: {f}", r.label());
        }
        if r.status == solver::Status::MaxTime {
            outln!(
                "  stage {}: {}",
                r.label(),
                time_limit("collocation.solver.max_time", s.solver.max_time)
            );
        }
    }
    out!("{}", super::plan_stability::table(&stab));
    let text = serde_json::to_string_pretty(&stab).map_err(|e| e.to_string())?;
    output::write(&out.join("stability.json"), text.as_bytes()).map_err(|e| e.to_string())?;
    // As for the flat transcription: the last verified stage (converged or
    // at its limit: every row holds), drawn with the model's own stick figure.
    match plan.stages.iter().rev().find(|r| r.verification.passed) {
        None => super::term::note("no stage verified: no animation written"),
        Some(r) => {
            let gif = output::write_collocation_animation(&out, model, r, 4)
                .map_err(|e| e.to_string())?;
            let m = &r.verification.metrics;
            outln!(
                "gait shown: stage {} — T = {:.4}, L = {:.4}",
                r.label(),
                m.period,
                m.step_length
            );
            outln!("animation: {}/{gif}", staged.target().display());
        }
    }
    outln!(
        "wrote {}/stage*.{{csv,json,svg,png}}",
        staged.target().display()
    );
    staged.commit("plan")?;
    Ok(if plan.stages.last().is_some_and(|r| r.feasible()) {
        Outcome::Done
    } else {
        Outcome::NotVerified
    })
}

/// The flat transcription's staged plan.
fn run_flat<M: Model + Sync>(
    model: &M,
    model_ref: ModelRef,
    settings: &PlanSettings,
    out_dir: &Path,
) -> Result<Outcome, CliError> {
    // The settings in the model's units (the defaults are biped2's nondimensional values).
    let tau = settings.constraints.time_scale;
    let settings = &settings.for_model(model).map_err(|e| e.to_string())?;
    // Check and lock the output folder before any work.
    let staged = Staged::begin(out_dir)?;
    let out = staged.path().to_path_buf();
    outln!(
        "flat transcription: {}, grid {} (refined up to {} when a converged stage fails verification; verification {}x), objective {:?}",
        match settings.basis.kind {
            planner::BasisKind::Fourier =>
                format!("{} Fourier terms", settings.basis.fourier_terms),
            planner::BasisKind::Bspline => format!(
                "B-spline basis ({} quintic segments, node data as 12 equality rows)",
                settings.basis.spline_segments
            ),
        },
        settings.stages.grid,
        settings.stages.max_grid,
        settings.verify.factor,
        settings.stages.objective
    );
    outln!("{}", describe_defaults(model, settings));
    outln!(
        "  units: times of [guess] and [constraints] in {} (resolved above), (40) as a fraction of the flat inverse's domain |ydd| < {:.6}",
        match tau {
            Some(t) => format!("units of the given time_scale {t}"),
            None => "units of the flat output's time scale tau = 1/sqrt(max|ydd|)".to_string(),
        },
        settings.constraints.ydd_max.unwrap_or(1.0)
    );
    let t0 = std::time::Instant::now();
    let results = planner::plan::plan_with(model, settings, &Stage::ALL, |r| {
        super::term::note(&format!(
            "  stage {} done: {:?} in {:.2}s",
            r.stage.index(),
            r.status,
            r.solve_time.as_secs_f64()
        ));
    })
    .map_err(|e| e.to_string())?;
    let total = t0.elapsed().as_secs_f64();
    out!("{}", output::table(&results));
    outln!("total plan time {total:.2}s");
    // Floquet multipliers of every verified stage, open loop and flat tracking
    // (also written into that stage's `stageK.json`).
    let stab = super::plan_stability::stabilities(model, &results, settings)?;
    for r in &results {
        let mut extra = super::plan_stability::stage_fields(&stab, r.stage.index());
        let rec = GaitRecord::from_flat(model_ref.clone(), settings, r);
        gait_fields(&mut extra, &rec)?;
        output::write_stage(&out, r, settings, &model.parameters(), &extra, true)
            .map_err(|e| e.to_string())?;
        for f in &r.verification.failures {
            outln!("  stage {}: {f}", r.stage.index());
        }
        if r.status == solver::Status::MaxTime {
            outln!(
                "  stage {}: {}",
                r.stage.index(),
                time_limit("solver.max_time", settings.solver.max_time)
            );
        }
    }
    out!("{}", super::plan_stability::table(&stab));
    let text = serde_json::to_string_pretty(&stab).map_err(|e| e.to_string())?;
    output::write(&out.join("stability.json"), text.as_bytes()).map_err(|e| e.to_string())?;
    // The animation shows the last verified stage; without one there is no
    // gait to show (the CSV/JSON/figures of every stage are still written).
    match results.iter().rev().find(|r| r.verification.passed) {
        None => super::term::note("no stage verified: no animation written"),
        Some(r) => {
            let gif = output::write_animation(&out, model, r, 4).map_err(|e| e.to_string())?;
            let m = &r.verification.metrics;
            outln!(
                "gait shown: stage {} — T = {:.4}, L = {:.4}, back-swing left {:.4} rad, t_r = {:.4}, required friction {:.3}, impact friction {:.3}, sim deviation {:.1e}, periodicity error {:.1e}",
                r.stage.index(),
                m.period,
                m.step_length,
                m.back_swing,
                m.t_reversal,
                m.required_friction,
                m.impact_friction,
                m.sim_max_deviation,
                m.sim_periodicity_error
            );
            outln!("animation: {}/{gif}", staged.target().display());
        }
    }
    outln!(
        "wrote {}/stage*.{{csv,json,svg,png}}",
        staged.target().display()
    );
    staged.commit("plan")?;
    let last_verified = results.last().is_some_and(|r| r.feasible());
    if !results.last().is_some_and(|r| r.verification.passed) {
        super::term::note(
            "the flat transcription did not verify the final stage: the same command with \
             `--transcription collocation` plans this model by collocation (another local \
             method on the same rows; `flatwalk sweep` retries its failed points that way)",
        );
    }
    Ok(if last_verified {
        Outcome::Done
    } else {
        Outcome::NotVerified
    })
}

/// The `schema` and `gait` keys of a `stageK.json` ([`GaitRecord`]).
fn gait_fields(extra: &mut output::Extra, rec: &GaitRecord) -> Result<(), CliError> {
    let v = serde_json::to_value(rec).map_err(|e| CliError::Failed(e.to_string()))?;
    extra.insert(
        "schema".into(),
        serde_json::Value::from(planner::record::SCHEMA),
    );
    extra.insert("gait".into(), v);
    Ok(())
}

/// What a stage stopped by its wall-clock limit prints.
fn time_limit(key: &str, seconds: f64) -> String {
    let seconds = planner::settings::validate::Num(seconds);
    format!(
        "the solver stopped at its time limit ({key} = {seconds} s) before converging; \
         raise `{key}` for a longer solve"
    )
}

fn describe_defaults<M: Model>(model: &M, settings: &PlanSettings) -> String {
    let s = &settings.constraints;
    let step = match (s.q1_minus_fixed, s.speed) {
        // The step from the contact point on the switching surface at q1-.
        (Some(q), _) => match planner::gait::surface_q2(model, q) {
            Ok(q2) => format!(
                "step length fixed by q1- = {q} (L = {:.4}, the contact point's distance ahead at impact)",
                planner::problem::step_length(model, &[q, q2])
            ),
            Err(e) => format!("step length fixed by q1- = {q} (no impact pose there: {e})"),
        },
        (None, Some(v)) => format!("average speed fixed at {v}"),
        (None, None) => {
            "step length and speed free (the energy objective then prefers short steps)".into()
        }
    };
    format!(
        "  {step}; T <= {:.4}; |ydd| <= {:.4}; swing: back until t_r, then forward (t_r {}); scuffing: in the final stage the feet pass at t_m (contact point x_c = 0, dz_c/dx_c = 0, -dx_c >= l*margin, ddz_c >= margin*(-dx_c), margin {:.4}), h >= 0 elsewhere (dense tolerance {:.0e})",
        s.period_max,
        settings.ydd_limit(1.0),
        if settings.stages.swing_reversal_free {
            "a variable"
        } else {
            "fixed from the previous stage"
        },
        s.pass_margin,
        settings.verify.tol
    )
}
