//! `flatwalk sweep [--model FILE] [--config FILE.toml] --vary NAME=START:STOP:COUNT …
//! [--set NAME=VALUE]… [--out DIR] [--jobs N] [--chain NAME] [--shard K/N]` and
//! `flatwalk sweep merge DIR… --out DIR` (issue 9): the solution space over
//! model parameters and plan settings, through the `sweep` crate.

use super::outdir::{Lock, Staged};
use super::params::{Source, changed};
use super::{CliError, Outcome};
use crate::outln;
use model_dsl::runtime::Model;
use planner::PlanSettings;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use sweep::{Axis, RunOptions, Shard, Spec};

/// Arguments of `flatwalk sweep`.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct SweepArgs {
    /// `merge DIR… --out DIR`: merge the folders of a sharded sweep.
    #[command(subcommand)]
    pub command: Option<SweepCommand>,
    /// Model file, or the name of a shipped model (default: the embedded biped2).
    #[arg(long, value_name = "FILE")]
    pub model: Option<PathBuf>,
    /// Plan settings (TOML), the base of every point.
    #[arg(long, value_name = "FILE.toml")]
    pub config: Option<PathBuf>,
    /// A varied model parameter or plan setting: COUNT values from START to
    /// STOP inclusive; several give the Cartesian product (the last varies
    /// fastest).
    #[arg(long, value_name = "NAME=START:STOP:COUNT")]
    pub vary: Vec<String>,
    /// A fixed model parameter or plan setting for every point (a number,
    /// true/false, or a word such as `bspline`).
    #[arg(long, value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Output folder (resumed if it holds the same sweep).
    #[arg(long, value_name = "DIR", default_value = "sweep-out")]
    pub out: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    /// The varied NAME continuation runs along (each point warm-starts from
    /// its neighbour on that axis). Default: the last varied model
    /// parameter, else the last axis.
    #[arg(long, value_name = "NAME")]
    pub chain: Option<String>,
    /// Run only the K-th of N deterministic slices (1 ≤ K ≤ N).
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Also write each point's report-style figures (off: CSV and JSON only).
    #[arg(long)]
    pub figures: bool,
    /// Report a point the flat transcription does not verify as it is (by
    /// default it is planned again by collocation, N = 40 with the swing
    /// reversal, before it is reported; the `transcription` column says
    /// which found the gait).
    #[arg(long)]
    pub no_retry: bool,
}

/// Subcommands of `flatwalk sweep`.
#[derive(Debug, clap::Subcommand)]
pub enum SweepCommand {
    /// Merge the folders of one sweep's shards into one folder.
    Merge {
        /// The shard folders.
        #[arg(required = true, value_name = "DIR")]
        dirs: Vec<PathBuf>,
        /// The merged folder.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
}

fn failed(e: impl std::fmt::Display) -> CliError {
    CliError::Failed(e.to_string())
}

fn same_folder(a: &std::path::Path, b: &std::path::Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

/// Ctrl-C: the first stops starting points, the second quits at once.
static STOP: AtomicBool = AtomicBool::new(false);
static PRESSES: AtomicUsize = AtomicUsize::new(0);

fn install_ctrlc() {
    let _ = ctrlc::set_handler(|| {
        if PRESSES.fetch_add(1, Ordering::SeqCst) == 0 {
            STOP.store(true, Ordering::SeqCst);
            super::term::note(
                "flatwalk sweep: stopping after the points now running (Ctrl-C again quits at once; completed points are kept)",
            );
        } else {
            std::process::exit(130);
        }
    });
}

/// Run the subcommand.
pub fn run(args: &SweepArgs) -> Result<Outcome, CliError> {
    if let Some(SweepCommand::Merge { dirs, out }) = &args.command {
        // Like `plan --out`: locked, written beside, swapped in whole at the end
        // (a failed merge leaves `out` as it was).
        if dirs.iter().any(|d| same_folder(d, out)) {
            return Err(failed(format!(
                "sweep merge --out {}: is one of the folders being merged; give a new folder",
                out.display()
            )));
        }
        let staged = Staged::begin(out)?;
        // Errors name the folder the user gave, not the temporary set.
        let m = sweep::merge(dirs, staged.path()).map_err(|e| {
            let tmp = staged.path().display().to_string();
            failed(
                e.to_string()
                    .replace(&tmp, &staged.target().display().to_string()),
            )
        })?;
        staged.commit("sweep merge")?;
        outln!(
            "flatwalk sweep merge: {} folders → {}: {} points, {} verified ({:.0} %)",
            dirs.len(),
            out.display(),
            m.totals.points,
            m.totals.verified,
            100.0 * m.totals.verified_fraction
        );
        return Ok(Outcome::Done);
    }
    // A built-in name (no file of that name) is the compiled model, as in
    // `plan`; otherwise a model file, interpreted. Without `--model`: biped2.
    let mut loaded = match &args.model {
        None => super::walker::Loaded::Biped2(Default::default()),
        Some(p) if super::walker::means_builtin(p) => super::walker::load(p)?,
        Some(p) => super::walker::Loaded::File(Box::new(
            model_dsl::Interpreted::from_file(p)
                .map_err(|e| format!("--model {}: {e}", p.display()))?,
        )),
    };
    let (src, source) = match &args.model {
        None => (
            Source::embedded("biped2").ok_or_else(|| failed("no biped2 source"))?,
            planner::ModelSource::Builtin {
                name: "biped2".into(),
            },
        ),
        Some(p) => {
            let src = super::walker::source(p, &loaded)?;
            (src, super::walker::model_source(p))
        }
    };
    crate::with_model!(&mut loaded, m => {
        let m = m.clone();
        // A model that is not flat is swept by collocation (as `plan` plans
        // it), with the `[collocation]` table of the config.
        let flat = m.is_flat();
        let (settings, collocation) = match &args.config {
            Some(p) if !flat => {
                let text = super::input::read_config(p)?;
                let c = planner::PlanConfig::from_toml(&text)
                    .map_err(|e| e.in_file(p.display()).to_string())?;
                (c.flat, Some(c.collocation))
            }
            Some(p) => {
                let text = super::input::read_config(p)?;
                let s = PlanSettings::from_toml(&text)
                    .map_err(|e| e.in_file(p.display()).to_string())?;
                (s, None)
            }
            None if !flat => (PlanSettings::default(), Some(Default::default())),
            None => (PlanSettings::default(), None),
        };
        let r = super::gaitfile::model_ref(&m, source, &src);
        go(m, &src, r, settings, collocation, args)
    })
}

/// The model parameters of the base (`--set`) and of every point (the
/// varied ones), checked by the model's own rules as `plan` checks them:
/// once per distinct set of values, before anything runs.
fn check_parameters<M: Model + Clone>(
    spec: &Spec,
    defaults: &[(String, f64)],
    base: &M,
    src: &Source,
) -> Result<(), CliError> {
    let at_base = changed(&base.parameters(), defaults);
    src.check(&at_base)
        .map_err(|e| failed(format!("--set: {e}")))?;
    let mut seen = vec![at_base];
    for k in 0..spec.grid.len() {
        let (m, _) = spec.point(base, k).map_err(failed)?;
        let at = changed(&m.parameters(), defaults);
        if !seen.contains(&at) {
            src.check(&at)
                .map_err(|e| failed(format!("{}: {e}", spec.describe(k))))?;
            model_dsl::derive::regular::check_model(&m)
                .map_err(|e| failed(format!("{}: {e}", spec.describe(k))))?;
            seen.push(at);
        }
    }
    Ok(())
}

fn go<M: Model + Clone + Send>(
    model: M,
    src: &Source,
    model_ref: planner::ModelRef,
    settings: PlanSettings,
    collocation: Option<planner::collocation::CollocationSettings>,
    args: &SweepArgs,
) -> Result<Outcome, CliError> {
    let axes = args
        .vary
        .iter()
        .map(|v| Axis::parse(v))
        .collect::<Result<Vec<_>, _>>()
        .map_err(failed)?;
    let shard = args
        .shard
        .as_deref()
        .map(Shard::parse)
        .transpose()
        .map_err(failed)?;
    if args.jobs == Some(0) {
        return Err(failed("--jobs 0: give at least 1 worker thread"));
    }
    let defaults = model.parameters();
    let (spec, model) = Spec::new(&model, settings, &args.set, axes).map_err(failed)?;
    let spec = match &args.chain {
        Some(name) => spec.with_chain(name).map_err(failed)?,
        None => spec,
    };
    let spec = match collocation {
        Some(c) => spec.with_collocation(c).map_err(failed)?,
        None => spec
            .with_retry((!args.no_retry).then(sweep::point::default_retry))
            .map_err(failed)?,
    };
    check_parameters(&spec, &defaults, &model, src)?;
    // More workers than the machine has threads only cost memory (each holds
    // a plan's state): clamp, and say so.
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let jobs = match args.jobs {
        Some(j) if j > threads => {
            log::warn!("--jobs {j}: this machine has {threads} thread(s); using {threads}");
            eprintln!(
                "flatwalk: warning: --jobs {j} is more than this machine's {threads} thread(s); using {threads}"
            );
            threads
        }
        Some(j) => j,
        None => rayon::current_num_threads().min(threads),
    };
    outln!(
        "flatwalk sweep: model {} ({}{}), {} point(s) ({}), chains along {}{}, {jobs} thread(s) → {}",
        spec.model,
        if spec.collocation.is_some() && model_dsl::runtime::flat_class::is_vector(&model) {
            "flat, vector output, seeded by collocation"
        } else if spec.collocation.is_some() {
            "collocation"
        } else {
            "flat"
        },
        if spec.retry.is_some() {
            ", collocation retry of failed points"
        } else {
            ""
        },
        spec.grid.len(),
        spec.grid
            .axes
            .iter()
            .map(|a| format!("{} = {}..{} ×{}", a.name, a.start, a.stop, a.count))
            .collect::<Vec<_>>()
            .join(", "),
        spec.grid.axes[spec.chain()].name,
        shard.map_or(String::new(), |s| format!(", shard {}/{}", s.k, s.n)),
        args.out.display()
    );
    // The folder's lock, as `plan --out` and `sweep merge --out` take it
    // (the sweep itself writes in place, to be resumable).
    let _lock = Lock::take(&args.out)?;
    install_ctrlc();
    let opts = RunOptions {
        jobs: Some(jobs),
        shard,
        figures: args.figures,
        provenance: sweep::Provenance::here(jobs),
        model_ref: Some(model_ref),
    };
    let progress = sweep::progress::Progress::new();
    let s = sweep::run(&spec, &model, &args.out, &opts, &STOP, &progress).map_err(failed)?;
    let t = sweep::Totals::of(&s.rows);
    outln!(
        "{} of {} point(s) done ({} planned now, {} complete before); verified {} ({:.0} %); wall {:.1} s; per point {:.2} s, {:.0} iterations (mean); starts: {} warm, {} cold, {} cold after a failed warm start",
        s.rows.len(),
        s.owned,
        s.planned,
        s.skipped,
        t.verified,
        100.0 * t.verified_fraction,
        s.wall.as_secs_f64(),
        t.mean_point_s,
        t.mean_iterations,
        t.warm,
        t.cold,
        t.cold_after_warm
    );
    outln!(
        "wrote {0}/sweep.csv, {0}/sweep.json, {0}/points/",
        args.out.display()
    );
    if !s.complete {
        return Err(failed(format!(
            "stopped with {} of {} point(s) left; rerun the same command to resume",
            s.owned - s.rows.len(),
            s.owned
        )));
    }
    Ok(exit_of(&s.rows))
}

/// The exit code's rule for a finished sweep: 0 when every point verified
/// or ended with the solver's evidence that no gait was found there
/// (`LocallyInfeasible`: a stationary point of the violation); 3 when a
/// point ended otherwise (an iteration or time limit, a numerical failure,
/// converged but not verified) — as `plan` exits 3 when its gait is not
/// verified.
fn exit_of(rows: &[sweep::Row]) -> Outcome {
    let unsettled: Vec<&sweep::Row> = rows
        .iter()
        .filter(|r| !r.verified && !r.status.contains("LocallyInfeasible"))
        .collect();
    match unsettled.as_slice() {
        [] => Outcome::Done,
        [first, ..] => {
            crate::cli::term::note(&format!(
                "flatwalk sweep: {} point(s) ended neither verified nor locally infeasible \
                 (the first: point {}, {}); exit code 3",
                unsettled.len(),
                first.index,
                first.status
            ));
            Outcome::NotVerified
        }
    }
}
