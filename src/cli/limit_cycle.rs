//! `flatwalk limit-cycle MODEL [--set NAME=VALUE]… [--guess STATE] [--format text|json]`:
//! the periodic orbit of the passive walker (`u = 0`) by Newton shooting on the
//! stride map with its exact Jacobian, and its Floquet multipliers. From `--guess`:
//! Newton from there (`cycles::find_limit_cycle`); without: the guess-free search
//! (`cycles::search_limit_cycle`: a grid of post-impact starts walked passively, Newton
//! from the best, continuation in the slope), and the report says how the cycle was
//! found. Exit code 3 when no cycle is found.

use super::walker::{self, Loaded};
use super::{CliError, Outcome};
use crate::{outln, with_model};
use cycles::search::Other;
use cycles::{Controllers, FoundBy, LimitCycle, SearchOptions, ShootingOptions, Status};
use model_dsl::runtime::Model;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FormatArg {
    /// Human-readable.
    Text,
    /// JSON (`fixed_point`, `period`, `step_length`, `multipliers`, `stable`, `residual`, …).
    Json,
}

/// Arguments of `flatwalk limit-cycle`.
#[derive(Debug, clap::Args)]
pub struct LimitCycleArgs {
    /// A `.model` file, or a built-in model (biped2, biped2_dim, compass, simplest_walker, compass_slope).
    pub model: PathBuf,
    /// Set a model parameter (repeatable), e.g. `--set gamma=0.01`.
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = walker::name_value)]
    pub set: Vec<(String, f64)>,
    /// Post-impact start state for Newton, `q1=…,q2=…,dq1=…,dq2=…` or `v1,v2,v3,v4`.
    /// Without it the cycle is searched for: a grid of post-impact starts built from the
    /// model, walked passively for 3 strides, Newton from the best; failing a stable
    /// cycle, continuation in the slope parameter (`gamma`) from gentler slopes. The
    /// stable cycle is reported if one is found, else the least unstable.
    #[arg(long, value_name = "STATE")]
    pub guess: Option<String>,
    /// RK4 step of the stride map (model time units).
    #[arg(long, default_value_t = 2e-3)]
    pub dt: f64,
    /// Newton tolerance on `|P(x) − x|∞`.
    #[arg(long, default_value_t = 1e-10)]
    pub tol: f64,
    /// Output format.
    #[arg(long, value_enum, default_value_t = FormatArg::Text)]
    pub format: FormatArg,
}

/// The printed report (JSON keys as issue 10 names them, plus context).
#[derive(Debug, Serialize)]
pub struct Report {
    /// Model name.
    pub model: String,
    /// Its parameters.
    pub parameters: BTreeMap<String, f64>,
    /// Controller (`none`, `open-loop`, `flat-tracking`).
    pub controller: String,
    /// `converged`, `not-converged` or `no-step`.
    pub status: Status,
    /// What happened.
    pub message: String,
    /// Post-impact state by coordinate name.
    pub fixed_point: BTreeMap<String, f64>,
    /// Impact-to-impact time.
    pub period: f64,
    /// Step length along the ground.
    pub step_length: f64,
    /// Floquet multipliers `[re, im]`, largest modulus first.
    pub multipliers: Vec<[f64; 2]>,
    /// Largest modulus.
    pub spectral_radius: f64,
    /// Converged with every multiplier inside the unit circle.
    pub stable: bool,
    /// `|P(x) − x|∞`.
    pub residual: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// How the cycle was found (`method`: `guess`, `grid`, `continuation`, `not-found`,
    /// with the search's counts); absent for `stability` (Newton from the planned gait).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub found_by: Option<FoundBy>,
    /// The same in words.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub found_by_text: Option<String>,
    /// Other cycles the search converged to (`state`, `period`, `spectral_radius`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub other_cycles: Option<Vec<Other>>,
}

impl Report {
    /// From a Newton result.
    pub fn new<M: Model>(m: &M, controller: &str, lc: LimitCycle) -> Self {
        Self::found(m, controller, lc, None)
    }

    /// From a result with how it was found and the other cycles on the way.
    pub fn found<M: Model>(
        m: &M,
        controller: &str,
        lc: LimitCycle,
        how: Option<(FoundBy, Vec<Other>)>,
    ) -> Self {
        let (found_by, other_cycles) = how.unzip();
        Self {
            found_by_text: found_by.as_ref().map(|f| f.to_string()),
            found_by,
            other_cycles,
            model: m.name().to_string(),
            parameters: m.parameters().into_iter().collect(),
            controller: controller.to_string(),
            status: lc.status,
            message: lc.message,
            fixed_point: lc.fixed_point,
            period: lc.period,
            step_length: lc.step_length,
            multipliers: lc.multipliers,
            spectral_radius: lc.spectral_radius,
            stable: lc.stable,
            residual: lc.residual,
            iterations: lc.iterations,
        }
    }

    /// Print in the chosen format; the outcome follows the status.
    pub fn print(&self, format: FormatArg) -> Result<Outcome, CliError> {
        match format {
            FormatArg::Json => outln!(
                "{}",
                serde_json::to_string_pretty(self).map_err(|e| CliError::Failed(e.to_string()))?
            ),
            FormatArg::Text => {
                let params: Vec<String> = self
                    .parameters
                    .iter()
                    .map(|(k, v)| format!("{k} = {v}"))
                    .collect();
                outln!(
                    "model {} ({}), controller {}",
                    self.model,
                    params.join(", "),
                    self.controller
                );
                outln!("status: {:?} — {}", self.status, self.message);
                if let Some(t) = &self.found_by_text {
                    outln!("found by: {t}");
                }
                let fp: Vec<String> = self
                    .fixed_point
                    .iter()
                    .map(|(k, v)| format!("{k} = {v:.10}"))
                    .collect();
                outln!("post-impact state: {}", fp.join(", "));
                outln!(
                    "period {:.8}, step length {:.8}, residual {:.2e}, {} Newton iterations",
                    self.period,
                    self.step_length,
                    self.residual,
                    self.iterations
                );
                if !self.multipliers.is_empty() {
                    let mu: Vec<String> = self
                        .multipliers
                        .iter()
                        .map(|[re, im]| {
                            if *im == 0.0 {
                                format!("{re:.6}")
                            } else {
                                format!(
                                    "{re:.6} {} {:.6}i",
                                    if *im < 0.0 { '-' } else { '+' },
                                    im.abs()
                                )
                            }
                        })
                        .collect();
                    outln!(
                        "multipliers: {} (|max| = {:.6}): {}",
                        mu.join(", "),
                        self.spectral_radius,
                        if self.stable { "stable" } else { "unstable" }
                    );
                }
                for o in self.other_cycles.iter().flatten() {
                    let x: Vec<String> = o.state.iter().map(|v| format!("{v:.6}")).collect();
                    outln!(
                        "also found: period {:.6}, |max multiplier| {:.4} ({}), post-impact ({})",
                        o.period,
                        o.spectral_radius,
                        if o.spectral_radius < 1.0 {
                            "stable"
                        } else {
                            "unstable"
                        },
                        x.join(", ")
                    );
                }
            }
        }
        Ok(if self.status == Status::Converged {
            Outcome::Done
        } else {
            Outcome::NotVerified
        })
    }
}

/// Run the subcommand.
pub fn run(args: &LimitCycleArgs) -> Result<Outcome, CliError> {
    let mut loaded: Loaded = walker::load(&args.model)?;
    let src = walker::source(&args.model, &loaded)?;
    with_model!(&mut loaded, m => {
        walker::set_parameters(m, &args.set)?;
        src.check(&args.set)?;
        let mut opts = ShootingOptions { tol: args.tol, ..Default::default() };
        opts.hybrid.dt = args.dt;
        if !(1e-4..=0.1).contains(&args.dt) {
            return Err(CliError::Failed(format!("--dt {}: must be in [1e-4, 0.1]", args.dt)));
        }
        if !(1e-15..=1e-3).contains(&args.tol) {
            return Err(CliError::Failed(format!("--tol {}: must be in [1e-15, 1e-3]", args.tol)));
        }
        match &args.guess {
            Some(g) => {
                let guess = walker::parse_state(m, "--guess", g)?;
                let lc = cycles::find_limit_cycle(m, &Controllers::none(), &guess, &opts);
                Report::found(m, "none", lc, Some((FoundBy::Guess, Vec::new())))
                    .print(args.format)
            }
            None => {
                let s = cycles::search_limit_cycle(
                    m,
                    &SearchOptions { shooting: opts, ..Default::default() },
                );
                Report::found(m, "none", s.cycle, Some((s.found_by, s.others)))
                    .print(args.format)
            }
        }
    })
}
