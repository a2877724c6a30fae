//! Subcommands (clap derive) and the exit-code policy (see `main.rs`).

pub mod derive;
pub mod gaitfile;
pub mod input;
pub mod limit_cycle;
pub mod outdir;
pub mod params;
pub mod plan;
pub mod plan_stability;
pub mod simulate;
pub mod simulate_figures;
pub mod stability;
pub mod sweep;
pub mod term;
pub mod walker;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Gait planning for underactuated walking robots by differential flatness.
#[derive(Debug, Parser)]
#[command(
    name = "flatwalk",
    version,
    about,
    long_about = None,
    propagate_version = true,
    after_help = "Exit codes: 0 done (plan: the final stage verified; sweep: every point \
verified or locally infeasible; limit-cycle: a cycle found); 1 error (bad input, I/O); \
2 usage; 3 ran to the end but not verified (plan), a sweep point that ended otherwise \
(iteration or time limit, numerical failure), or no limit cycle found."
)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print every derived quantity of a model (dynamics, impact map, contact, flat inverse).
    Derive(derive::DeriveArgs),
    /// Plan a cyclic gait, verify it, and write CSV, JSON, figures and an animation.
    Plan(plan::PlanArgs),
    /// Hybrid simulation over many steps (impacts, relabelling), with a controller.
    Simulate(simulate::SimulateArgs),
    /// Find the passive periodic gait of a model by Newton shooting (from `--guess`, or
    /// searched: a grid of post-impact starts, continuation in the slope); Floquet multipliers.
    LimitCycle(limit_cycle::LimitCycleArgs),
    /// Floquet multipliers of a planned gait (any model), open loop or under a controller.
    Stability(stability::StabilityArgs),
    /// Plan over a grid of model parameters and plan settings (parallel, resumable, sharded);
    /// exit 0 when every point verified or ended locally infeasible, 3 otherwise.
    Sweep(sweep::SweepArgs),
}

/// How a subcommand ended when it did not fail.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// Everything asked for was done (and, where it applies, verified).
    Done,
    /// The run completed but its final result is not verified (exit code 3).
    NotVerified,
}

/// Why a subcommand failed.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The run could not be done (exit code 1).
    #[error("{0}")]
    Failed(String),
}

impl From<String> for CliError {
    fn from(s: String) -> Self {
        CliError::Failed(s)
    }
}

/// Parse the command line, run, map the outcome to an exit code.
pub fn main() -> ExitCode {
    init_logging();
    // clap reads `args_os`, so arguments that are not UTF-8 reach the
    // commands as paths instead of panicking; usage errors exit with 2.
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return usage_or_help(e),
    };
    let result = match &cli.command {
        Command::Derive(a) => derive::run(a),
        Command::Plan(a) => plan::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::LimitCycle(a) => limit_cycle::run(a),
        Command::Stability(a) => stability::run(a),
        Command::Sweep(a) => sweep::run(a),
    };
    let stdout_error = term::finish();
    let code = match result {
        Ok(Outcome::Done) => 0,
        Ok(Outcome::NotVerified) => 3,
        Err(CliError::Failed(message)) => {
            term::note(&format!("flatwalk: {message}"));
            1
        }
    };
    match stdout_error {
        Some(message) if code == 0 || code == 3 => {
            term::note(&format!("flatwalk: {message}"));
            ExitCode::from(1)
        }
        _ => ExitCode::from(code),
    }
}

/// `--help`/`--version` (exit 0) and usage errors (exit 2) as clap words
/// them, but a help text that cannot be written (`--help > /dev/full`) is an
/// error (exit 1), not a silent success.
fn usage_or_help(e: clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    use std::io::Write;
    match e.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
            let text = e.render().to_string();
            let mut out = std::io::stdout().lock();
            match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
                Ok(()) => ExitCode::SUCCESS,
                // A closed pipe (`flatwalk --help | head -1`) is the reader's choice.
                Err(err) if err.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                Err(err) => {
                    term::note(&format!("flatwalk: writing the help text: {err}"));
                    ExitCode::from(1)
                }
            }
        }
        _ => {
            let _ = e.print();
            ExitCode::from(2)
        }
    }
}

/// `RUST_LOG` selects what is logged (default: warnings), on stderr.
fn init_logging() {
    let env = env_logger::Env::default().default_filter_or("warn");
    // A second initialisation (never here) would only be refused.
    let _ = env_logger::Builder::from_env(env)
        .format_timestamp(None)
        .try_init();
}
