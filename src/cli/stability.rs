//! `flatwalk stability STAGE.json --controller open-loop|flat-tracking|joint-tracking
//! [--pole P | --gains K…] [--format text|json]`: the Floquet multipliers of a
//! planned gait of any model and transcription under its planned input (open
//! loop, time since the last impact), under flat tracking of its flat output
//! (flat gaits), or under joint tracking of its actuated joints (same JSON
//! keys as `limit-cycle`).

use super::gaitfile;
use super::limit_cycle::{FormatArg, Report};
use super::{CliError, Outcome};
use crate::with_model;
use cycles::{ControllerKind, Controllers, Gains, JointGains, ShootingOptions};
use planner::{GaitTrajectory, TrajectoryData};
use std::path::PathBuf;

/// Controllers that use a planned gait.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PlannedController {
    /// The planned `u(t)`, `t` since the last impact.
    OpenLoop,
    /// Exact linearisation through the flat output, tracking the plan (flat gaits).
    FlatTracking,
    /// Partial feedback linearisation of the actuated joints `Bᵀq`, tracking the plan.
    JointTracking,
    /// Virtual constraints `Bᵀq = h_d(θ)` of the phase θ = the first coordinate
    /// (hybrid zero dynamics; the gait must move θ one way).
    VirtualConstraints,
}

impl From<PlannedController> for ControllerKind {
    fn from(c: PlannedController) -> Self {
        match c {
            PlannedController::OpenLoop => ControllerKind::OpenLoop,
            PlannedController::FlatTracking => ControllerKind::FlatTracking,
            PlannedController::JointTracking => ControllerKind::JointTracking,
            PlannedController::VirtualConstraints => ControllerKind::VirtualConstraints,
        }
    }
}

/// Gain arguments shared with `simulate`.
#[derive(Debug, Clone, clap::Args)]
pub struct GainArgs {
    /// Every error pole at −P: flat tracking `(s + P)⁴` (default P = 4),
    /// joint tracking and virtual constraints `(s + P)²` (default P = 8/T and 40/T, T
    /// the planned period).
    #[arg(long, value_name = "P", conflicts_with = "gains")]
    pub pole: Option<f64>,
    /// Gains instead of `--pole`: flat tracking `k0,k1,k2,k3` on `e, ė, ë, e⁽³⁾`;
    /// joint tracking and virtual constraints `kp,kd`.
    #[arg(long, value_name = "K0,K1,K2,K3|KP,KD")]
    pub gains: Option<String>,
}

impl GainArgs {
    fn pole(&self) -> Result<Option<f64>, CliError> {
        match self.pole {
            Some(p) if !(p > 0.0 && p.is_finite()) => {
                Err(CliError::Failed(format!("--pole {p}: must be positive")))
            }
            p => Ok(p),
        }
    }

    fn numbers<const N: usize>(s: &str, what: &str) -> Result<[f64; N], CliError> {
        let k: Vec<f64> = s
            .split(',')
            .map(|p| p.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
            .collect::<Option<_>>()
            .ok_or_else(|| CliError::Failed(format!("--gains `{s}`: expected {what}")))?;
        k.try_into()
            .map_err(|_| CliError::Failed(format!("--gains `{s}`: expected {what}")))
    }

    /// The flat-tracking gains asked for, for a gait of period `period`.
    pub fn gains(&self, period: f64) -> Result<Gains, CliError> {
        match &self.gains {
            None => Ok(match self.pole()? {
                Some(p) => Gains::from_pole(p),
                None => Gains::default_for(period),
            }),
            Some(s) => Ok(Gains {
                k: Self::numbers::<4>(s, "four numbers k0,k1,k2,k3 (flat tracking)")?,
            }),
        }
    }

    /// The joint-tracking gains asked for, for a gait of period `period`.
    pub fn joint(&self, kind: ControllerKind, period: f64) -> Result<JointGains, CliError> {
        match &self.gains {
            None => Ok(match self.pole()? {
                Some(p) => JointGains::from_pole(p),
                None => JointGains::default_of(kind, period),
            }),
            Some(s) => {
                let [kp, kd] = Self::numbers::<2>(s, "two numbers kp,kd (joint tracking)")?;
                Ok(JointGains { kp, kd })
            }
        }
    }

    /// The controller of `kind` for the trajectory `data` on `m`, and its name
    /// with the gains as printed.
    pub fn controller<M: model_dsl::runtime::Model>(
        &self,
        m: &M,
        kind: ControllerKind,
        data: &TrajectoryData,
    ) -> Result<(Controllers, String), CliError> {
        let fail = |e: &dyn std::fmt::Display| CliError::Failed(e.to_string());
        let period = GaitTrajectory::<f64>::new(m, data)
            .map_err(|e| fail(&e))?
            .period();
        let (g, j) = match kind {
            ControllerKind::FlatTracking => (self.gains(period)?, JointGains::default_for(period)),
            ControllerKind::JointTracking | ControllerKind::VirtualConstraints => {
                (Gains::default(), self.joint(kind, period)?)
            }
            _ => (Gains::default(), JointGains::default_for(period)),
        };
        let c = Controllers::planned(m, kind, data, g, j).map_err(|e| fail(&e))?;
        let name = match kind {
            ControllerKind::FlatTracking => format!("flat-tracking (k = {:?})", g.k),
            ControllerKind::JointTracking => {
                format!("joint-tracking (kp = {:.4}, kd = {:.4})", j.kp, j.kd)
            }
            ControllerKind::VirtualConstraints => format!(
                "virtual-constraints (phase {}, kp = {:.4}, kd = {:.4})",
                cycles::virtual_constraints::phase_text(
                    m,
                    &cycles::virtual_constraints::default_phase(m)
                ),
                j.kp,
                j.kd
            ),
            ControllerKind::OpenLoop => "open-loop".into(),
            ControllerKind::None => "none".into(),
        };
        Ok((c, name))
    }
}

/// Arguments of `flatwalk stability`.
#[derive(Debug, clap::Args)]
pub struct StabilityArgs {
    /// A planned gait (`stageK.json` of `flatwalk plan`, any model and transcription).
    pub stage: PathBuf,
    /// Which controller closes the loop.
    #[arg(long, value_enum)]
    pub controller: PlannedController,
    /// Gains.
    #[command(flatten)]
    pub gains: GainArgs,
    /// RK4 step of the stride map (model time units).
    #[arg(long, default_value_t = 2e-3)]
    pub dt: f64,
    /// Output format.
    #[arg(long, value_enum, default_value_t = FormatArg::Text)]
    pub format: FormatArg,
}

/// Run the subcommand.
pub fn run(args: &StabilityArgs) -> Result<Outcome, CliError> {
    if !(1e-4..=0.1).contains(&args.dt) {
        return Err(CliError::Failed(format!(
            "--dt {} must be in [1e-4, 0.1]",
            args.dt
        )));
    }
    let mut g = gaitfile::load(&args.stage)?;
    super::term::note(&g.describe());
    let at = |e: &dyn std::fmt::Display| CliError::Failed(format!("{}: {e}", args.stage.display()));
    let kind: ControllerKind = args.controller.into();
    with_model!(&mut g.model, m => {
        let (ctrl, name) = args.gains.controller(&*m, kind, &g.data).map_err(|e| at(&e))?;
        let guess = GaitTrajectory::<f64>::new(&*m, &g.data)
            .map_err(|e| at(&e))?
            .start();
        let mut opts = ShootingOptions::default();
        opts.hybrid.dt = args.dt;
        let lc = cycles::find_limit_cycle(&*m, &ctrl, &guess, &opts);
        if kind == ControllerKind::VirtualConstraints {
            let tr = GaitTrajectory::<f64>::new(&*m, &g.data).map_err(|e| at(&e))?;
            let c = cycles::virtual_constraints::default_phase(&*m);
            match cycles::delta_zero_squared(&*m, &tr, &c).map_err(|e| at(&e))? {
                Some(d) => super::term::note(&format!(
                    "δ_zero² = {d:.6}: the zero dynamics' multiplier, which the closed loop's \
                     tends to as the gains grow ({})",
                    if d < 1.0 { "stable" } else { "unstable" }
                )),
                None => super::term::note("δ_zero²: not defined (more than one unactuated direction)"),
            }
        }
        Report::new(&*m, &name, lc).print(args.format)
    })
}
