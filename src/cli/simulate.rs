//! `flatwalk simulate MODEL|STAGE.json --steps N [--controller none|open-loop|flat-tracking|joint-tracking|virtual-constraints]
//! [--perturb NAME=VALUE]… [--out DIR]`: hybrid simulation over many steps (continuous
//! phase, impact event, impact map and relabelling; `cycles::simulate`). Prints one line
//! per step with the step-to-step change of the post-impact state (→ 0 when the walker
//! converges to a cycle); with `--out`, writes `simulate.csv` (every fifth RK4 state and each pre-impact state),
//! `simulate.json` (the steps), `phase.svg/png` (phase portraits `q` vs `q̇` over the
//! steps) and `walk.gif` (stick figure in the ground's frame) as one output set.

use super::outdir::Staged;
use super::stability::GainArgs;
use super::walker::{self, Loaded};
use super::{CliError, Outcome};
use crate::{outln, with_model};
use cycles::{ControllerKind, Controllers, HybridOptions, Simulation};
use model_dsl::runtime::Model;
use planner::{GaitTrajectory, TrajectoryData};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Controllers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ControllerArg {
    /// `u = 0`.
    None,
    /// The planned `u(t)` (needs a STAGE.json).
    OpenLoop,
    /// Flat tracking of the plan (needs a flat STAGE.json).
    FlatTracking,
    /// Joint tracking of the plan (needs a STAGE.json).
    JointTracking,
    /// Virtual constraints from the plan (needs a STAGE.json).
    VirtualConstraints,
}

/// Arguments of `flatwalk simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// A `.model` file or built-in model name, or a planner stage result (`stageK.json`).
    pub target: PathBuf,
    /// Number of steps.
    #[arg(long, default_value_t = 10)]
    pub steps: usize,
    /// Controller (default: none for a model, open-loop for a stage).
    #[arg(long, value_enum)]
    pub controller: Option<ControllerArg>,
    /// Gains of flat or joint tracking.
    #[command(flatten)]
    pub gains: GainArgs,
    /// Set a model parameter (repeatable; models only).
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = walker::name_value)]
    pub set: Vec<(String, f64)>,
    /// Post-impact start state (default: the stage's planned one, or the default
    /// guess of `limit-cycle` for a model).
    #[arg(long, value_name = "STATE")]
    pub start: Option<String>,
    /// Add to one start-state component (repeatable), e.g. `--perturb dq1=0.01`.
    #[arg(long, value_name = "NAME=VALUE", value_parser = walker::name_value)]
    pub perturb: Vec<(String, f64)>,
    /// RK4 step (model time units).
    #[arg(long, default_value_t = 2e-3)]
    pub dt: f64,
    /// Output folder (replaced as a whole at the end).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

#[derive(Serialize)]
struct Summary<'a> {
    model: String,
    parameters: BTreeMap<String, f64>,
    controller: ControllerKind,
    state_names: Vec<String>,
    initial: &'a [f64],
    steps: &'a [cycles::hybrid::StepRecord],
    step_change: Vec<f64>,
    stopped: Option<String>,
}

/// Run the subcommand.
pub fn run(args: &SimulateArgs) -> Result<Outcome, CliError> {
    // The written path holds ~300 states per step of biped2: bound it.
    let max_steps = if args.out.is_some() { 1000 } else { 100_000 };
    if args.steps == 0 || args.steps > max_steps {
        return Err(CliError::Failed(format!(
            "--steps {}: must be in 1..={max_steps}{}",
            args.steps,
            if args.out.is_some() {
                " with --out"
            } else {
                ""
            }
        )));
    }
    if !(1e-4..=0.1).contains(&args.dt) {
        return Err(CliError::Failed(format!(
            "--dt {} must be in [1e-4, 0.1]",
            args.dt
        )));
    }
    let staged = match &args.out {
        Some(o) => Some(Staged::begin(o)?),
        None => None,
    };
    let outcome = if walker::is_stage(&args.target) {
        if !args.set.is_empty() {
            return Err(CliError::Failed(
                "--set applies to models; a stage fixes its biped2".into(),
            ));
        }
        let mut g = super::gaitfile::load(&args.target)?;
        super::term::note(&g.describe());
        let kind = args.controller.unwrap_or(ControllerArg::OpenLoop);
        with_model!(&mut g.model, m => {
            go(m, Some(&g.data), kind, args, staged.as_ref().map(Staged::path))?
        })
    } else {
        let kind = args.controller.unwrap_or(ControllerArg::None);
        if kind != ControllerArg::None {
            return Err(CliError::Failed(
                "--controller open-loop, flat-tracking, joint-tracking and virtual-constraints follow a planned gait: give a STAGE.json"
                    .into(),
            ));
        }
        let mut loaded: Loaded = walker::load(&args.target)?;
        let src = walker::source(&args.target, &loaded)?;
        with_model!(&mut loaded, m => {
            walker::set_parameters(m, &args.set)?;
            src.check(&args.set)?;
            go(m, None, kind, args, staged.as_ref().map(Staged::path))?
        })
    };
    if let Some(s) = staged {
        outln!(
            "wrote {}/{{simulate.csv,simulate.json,phase.svg,phase.png,walk.gif}}",
            s.target().display()
        );
        s.commit("simulate")?;
    }
    Ok(outcome)
}

fn go<M: Model>(
    m: &mut M,
    gait: Option<&TrajectoryData>,
    kind: ControllerArg,
    args: &SimulateArgs,
    out: Option<&Path>,
) -> Result<Outcome, CliError> {
    let fail = |e: String| CliError::Failed(e);
    let (ctrl, kind, planned_start) = match (gait, kind) {
        (Some(g), k) => {
            let kind = match k {
                ControllerArg::None => ControllerKind::None,
                ControllerArg::OpenLoop => ControllerKind::OpenLoop,
                ControllerArg::FlatTracking => ControllerKind::FlatTracking,
                ControllerArg::JointTracking => ControllerKind::JointTracking,
                ControllerArg::VirtualConstraints => ControllerKind::VirtualConstraints,
            };
            let (c, _) = args.gains.controller(&*m, kind, g)?;
            let start = GaitTrajectory::<f64>::new(&*m, g)
                .map_err(|e| fail(e.to_string()))?
                .start();
            (c, kind, Some(start))
        }
        (None, _) => (Controllers::none(), ControllerKind::None, None),
    };
    let mut z = match (&args.start, planned_start) {
        (Some(s), _) => walker::parse_state(m, "--start", s)?,
        (None, Some(p)) => p,
        (None, None) => walker::default_guess(m.dof()),
    };
    let names = walker::state_names(m);
    for (n, v) in &args.perturb {
        let i = names.iter().position(|k| k == n).ok_or_else(|| {
            fail(format!(
                "--perturb {n}={v}: unknown state `{n}` (state: {})",
                names.join(", ")
            ))
        })?;
        z[i] += v;
    }
    let opts = HybridOptions {
        dt: args.dt,
        ..Default::default()
    };
    let sim = cycles::simulate(
        m,
        &ctrl,
        &z,
        args.steps,
        &opts,
        if out.is_some() { 5 } else { 0 },
    );
    let mut change = Vec::new();
    let mut prev = z.clone();
    outln!("model {}, controller {:?}, start {:?}", m.name(), kind, z);
    outln!(
        "{:>5} {:>12} {:>12} {:>14}",
        "step",
        "duration",
        "step length",
        "|x+ - x+prev|"
    );
    for s in &sim.steps {
        let d = s
            .post_impact
            .iter()
            .zip(&prev)
            .fold(0.0f64, |a, (p, q)| a.max((p - q).abs()));
        outln!(
            "{:>5} {:>12.6} {:>12.6} {:>14.3e}",
            s.step,
            s.duration,
            s.step_length,
            d
        );
        change.push(d);
        prev = s.post_impact.clone();
    }
    if let Some(e) = &sim.stopped {
        outln!("stopped after {} steps: {e}", sim.steps.len());
    }
    if let Some(dir) = out {
        write_files(dir, m, kind, &sim, &change)?;
    }
    Ok(if sim.stopped.is_none() {
        Outcome::Done
    } else {
        Outcome::NotVerified
    })
}

fn io(path: &Path, e: impl std::fmt::Display) -> CliError {
    CliError::Failed(format!("writing {}: {e}", path.display()))
}

fn write_files<M: Model>(
    dir: &Path,
    m: &M,
    kind: ControllerKind,
    sim: &Simulation,
    change: &[f64],
) -> Result<(), CliError> {
    let names = walker::state_names(m);
    let p = dir.join("simulate.csv");
    let mut w = csv::Writer::from_writer(Vec::new());
    let head = ["step", "t_step", "t"].into_iter().map(String::from);
    w.write_record(head.chain(names.iter().cloned()))
        .map_err(|e| io(&p, e))?;
    let mut t0 = 0.0;
    let mut last_step = 0;
    let starts: Vec<f64> = std::iter::once(0.0)
        .chain(sim.steps.iter().scan(0.0, |acc, s| {
            *acc += s.duration;
            Some(*acc)
        }))
        .collect();
    for (k, t, z) in &sim.path {
        if *k != last_step {
            last_step = *k;
            t0 = starts[*k];
        }
        let fields = [k.to_string(), format!("{t:.9}"), format!("{:.9}", t0 + t)];
        let zs = z.iter().map(|v| format!("{v:.12e}"));
        w.write_record(fields.into_iter().chain(zs))
            .map_err(|e| io(&p, e))?;
    }
    let bytes = w.into_inner().map_err(|e| io(&p, e.error()))?;
    output::write(&p, &bytes).map_err(|e| CliError::Failed(e.to_string()))?;
    let summary = Summary {
        model: m.name().to_string(),
        parameters: m.parameters().into_iter().collect(),
        controller: kind,
        state_names: names.clone(),
        initial: &sim.initial,
        steps: &sim.steps,
        step_change: change.to_vec(),
        stopped: sim.stopped.as_ref().map(|e| e.to_string()),
    };
    let p = dir.join("simulate.json");
    let text = serde_json::to_string_pretty(&summary).map_err(|e| io(&p, e))?;
    output::write(&p, text.as_bytes()).map_err(|e| CliError::Failed(e.to_string()))?;
    super::simulate_figures::write(dir, m, sim)
}
