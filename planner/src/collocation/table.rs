//! The collocation constraints as one table: each [`RowSpec`] is one
//! constraint (name, report equation, first stage, where it holds, its
//! function, bounds, verification tolerance). The NLP rows
//! (`collocation::nlp`), the verification (`collocation::verify`) and the
//! reports all iterate over [`table`]; a constraint is written once, in
//! [`Func::eval_point`] (or the interval/boundary functions).
//!
//! Sign conventions: the walker moves towards `−x`; "ahead of the stance
//! foot" is `x < 0`. `p = (x_c, z_c)` is the model's contact point
//! relative to the stance foot, `ṗ` its velocity.

use super::dynamics;
use super::settings::CollocationSettings;
use model_dsl::runtime::{Model, Scalar};
use serde::Serialize;

/// Where a row holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Where {
    /// Once, on `T` and `t_m` only.
    Global,
    /// Every interval (the collocation defects).
    Intervals,
    /// The two ends of the step (the periodic boundary condition).
    Boundary,
    /// Every collocation point (nodes and midpoints).
    Grid,
    /// Every point but the ends and the feet passing.
    Interior,
    /// Points after the feet passing, `t ∈ (t_m, T]`.
    AfterPass,
    /// The feet passing (node `N/2`, at `t_m`).
    Pass,
    /// The pre-impact state (last point).
    Impact,
    /// Points up to the swing reversal, `t ∈ [0, t_r]` (with the reversal only).
    BeforeReversal,
    /// Points from the swing reversal on, `t ∈ [t_r, T]` (with the reversal only).
    AfterReversal,
    /// Every dense sample of the interpolant and nowhere in the NLP (whose
    /// defects stand for the row at the points): a check of verification only.
    Dense,
}

/// How verification checks a row.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Check {
    /// On the dense grid of the interpolant (between the nodes).
    Dense,
    /// At the solution's own point (pass, impact, global rows).
    Solution,
    /// Through re-simulation of the nonlinear dynamics (defects, periodicity).
    Simulation,
}

/// The function of a row.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Func {
    /// `t_m / T`.
    MidFraction,
    /// `t_r / t_m` (the swing reversal before the feet pass).
    ReversalFraction,
    /// Hermite–Simpson defects (`4n` per interval; trapezoid `2n`).
    Defect,
    /// `z(0) − Δ(z(T))`: post-impact state of the step's end = start state (`2n`).
    Periodic,
    /// Contact height `z_c`.
    Height,
    /// Normal ground reaction `N`.
    Normal,
    /// `μ N − F_T`, `μ N + F_T`.
    Friction,
    /// First coordinate's rate `q̇₀`.
    StanceRate,
    /// Contact point's horizontal velocity `ẋ_c`.
    SwingForward,
    /// Swing leg's absolute rate `φ̇ = ∂φ/∂q · q̇`, `φ` the model's declared
    /// `swing_angle` ([`Model::swing_angle`]).
    SwingRate,
    /// Coordinate `i` (its `limit` box from [`Model::joint_limits`] is the row's bounds).
    JointLimit(usize),
    /// Coordinate `i` on the interval's quintic ([`super::interp`], the
    /// written trajectory) at the [`BETWEEN`] fractions of every interval: the
    /// nodes and midpoints hold the box, and the quintic through the nodes'
    /// `q, q̇, q̈` can still leave it in between (a node on the bound with a
    /// rate across it, or an arc on the bound entered between two nodes).
    JointLimitBetween(usize),
    /// Flat output's second derivative `ÿ`.
    Ydd,
    /// Contact point beside the stance foot: `x_c` (the feet pass).
    PassFoot,
    /// `ż_c` (tangential touch) and `−ẋ_c − margin` (moving forward).
    PassRate,
    /// Switching surface `z_c`.
    Surface,
    /// `−x_c − L = 0` (fixed step) or `−x_c ≥ min_step` (free step): contact ahead.
    Step,
    /// Normal impulse at impact.
    ImpactNormal,
    /// Vertical velocity of the trailing foot right after impact.
    LiftOff,
    /// `μ I_N − I_T`, `μ I_N + I_T`.
    ImpactFriction,
    /// The equations of motion's residual `D(q) q̈ + h(q, q̇) − B u` (`n`
    /// values) with the point's own `q̈` (on the dense grid the
    /// interpolant's `d²q/dt²`), in the model's units; verification divides
    /// it by the model's weight × length ([`super::dynamics::Scales`]).
    DynamicsResidual,
}

/// One constraint of the table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RowSpec {
    /// Short name (reports, tests).
    pub name: &'static str,
    /// The seed report's equation, where there is one.
    pub equation: Option<&'static str>,
    /// First stage index that imposes it (all later stages keep it).
    pub from_stage: usize,
    /// Where it holds.
    pub at: Where,
    /// Its function.
    pub func: Func,
    /// Lower bound of every value.
    pub lo: f64,
    /// Upper bound of every value.
    pub hi: f64,
    /// How verification checks it.
    pub check: Check,
    /// Verification tolerance (absolute, on the bounds).
    pub tol: f64,
}

/// A collocation stage: rows with `from_stage ≤ index` hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct StageSpec {
    /// Name in reports.
    pub name: &'static str,
    /// What it adds.
    pub adds: &'static str,
}

/// The stages, in order; each warm-starts the next.
pub const STAGES: [StageSpec; 2] = [
    StageSpec {
        name: "c0 periodic hybrid step",
        adds: "dynamics, impact map + relabelling, switching surface, step, (34), objective",
    },
    StageSpec {
        name: "c1 all rows",
        adds: "contact (36, 37), mid-step pinning, swing, impact validity, friction, (38), (40)",
    },
];

const INF: f64 = f64::INFINITY;

/// Fractions `s = (t − t_k)/h` of every interval at which
/// [`Func::JointLimitBetween`] holds the joint limits on the quintic.
pub const BETWEEN: [f64; 3] = [0.25, 0.5, 0.75];

/// What of a model the table reads: whether it is flat, its joint limits and
/// whether it declares a swing angle.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelRows {
    /// It has a flat output (row (40)): the two-coordinate one, or the checked
    /// class's for any number of coordinates.
    pub flat: bool,
    /// The flat inverse's domain `|ÿ| < ÿ_max` in the model's units
    /// ([`crate::settings::units::flat_ydd_max`] at rest; biped2: 1), the
    /// scale of row (40); 1 when the model is not flat.
    pub ydd_max: f64,
    /// `(coordinate, lo, hi)`: one `joint_limit` row each.
    pub limits: Vec<(usize, f64, f64)>,
    /// It declares a `swing_angle` (the swing rows (41)).
    pub swing_angle: bool,
}

impl ModelRows {
    /// What `model` declares.
    pub fn of<M: Model>(model: &M) -> Self {
        let flat = model.is_flat() || model.flat_class().is_some();
        let rest = vec![0.0; model.coordinates().len()];
        let ydd_max = if model_dsl::runtime::flat_class::is_vector(model) {
            model_dsl::runtime::flat_class::ydd_max(model, &rest)
                .ok()
                .filter(|v| v.is_finite() && *v > 0.0)
                .unwrap_or(1.0)
        } else if flat {
            crate::settings::units::flat_ydd_max(model, &rest)
                .ok()
                .filter(|v| v.is_finite() && *v > 0.0)
                .unwrap_or(1.0)
        } else {
            1.0
        };
        Self {
            flat,
            ydd_max,
            limits: model.joint_limits(),
            swing_angle: model.has_swing_angle(),
        }
    }
}

/// Why rows the settings ask for are not imposed on this model (one line each).
pub fn notes(s: &CollocationSettings, m: &ModelRows, model_name: &str) -> Vec<String> {
    let mut out = Vec::new();
    if s.constraints.swing_reversal && !m.swing_angle {
        out.push(format!(
            "swing rows (41) swing_back/swing_ahead not imposed: model `{model_name}` declares no \
             `swing_angle`"
        ));
    }
    out
}

/// The table for `settings` on a model (what it declares: `decl`).
#[rustfmt::skip] // one constraint per line
pub fn table(s: &CollocationSettings, decl: &ModelRows) -> Vec<RowSpec> {
    use Check::{Dense, Simulation, Solution};
    let row = |name, equation, from_stage, at, func, (lo, hi), check, tol| RowSpec {
        name, equation, from_stage, at, func, lo, hi, check, tol,
    };
    let (t, sim, m) = (s.verify.tol, s.verify.sim_tol, s.constraints.ydd_margin.unwrap_or(0.0));
    let on = |b: bool| b;
    let (flat, swing) = (decl.flat, decl.swing_angle);
    // At the points (dense-checked on the written trajectory) and on the
    // quintic between the nodes (checked at its own values).
    let limits = decl.limits.iter().flat_map(|&(i, lo, hi)| {
        [
            row("joint_limit", None, 0, Where::Grid, Func::JointLimit(i), (lo, hi), Dense, t),
            row("joint_limit_between", None, 0, Where::Intervals, Func::JointLimitBetween(i), (lo, hi), Solution, t),
        ]
    });
    [
        (on(true), row("mid_fraction", None, 0, Where::Global, Func::MidFraction, (0.15, 0.85), Solution, t)),
        (on(true), row("defects", None, 0, Where::Intervals, Func::Defect, (0.0, 0.0), Simulation, sim)),
        (on(true), row("periodic", None, 0, Where::Boundary, Func::Periodic, (0.0, 0.0), Simulation, sim)),
        // The written trajectory satisfies the dynamics between the points too.
        (on(true), row("dynamics_residual", None, 0, Where::Dense, Func::DynamicsResidual, (0.0, 0.0), Dense, t)),
        (on(true), row("switching_surface", None, 0, Where::Impact, Func::Surface, (0.0, 0.0), Solution, t)),
        (!s.constraints.free_step, row("step_length", Some("35"), 0, Where::Impact, Func::Step, (0.0, 0.0), Solution, t)),
        (s.constraints.free_step, row("contact_ahead", Some("35"), 0, Where::Impact, Func::Step, (s.constraints.min_step, INF), Solution, t)),
        (s.constraints.no_scuffing, row("no_scuffing", Some("37"), 0, Where::Interior, Func::Height, (0.0, INF), Dense, t)),
        (s.constraints.no_scuffing, row("pass_foot", Some("39"), 0, Where::Pass, Func::PassFoot, (0.0, 0.0), Solution, t)),
        // Two values: `ż_c = 0` and `−ẋ_c − margin ≥ 0` (see `bounds_of`).
        (s.constraints.no_scuffing, row("pass_rate", Some("37"), 0, Where::Pass, Func::PassRate, (0.0, 0.0), Solution, t)),
        (s.constraints.stance_rate, row("stance_rate", Some("38"), 0, Where::Grid, Func::StanceRate, (-INF, 0.0), Dense, t)),
        (s.constraints.swing_forward, row("swing_forward", Some("41"), 0, Where::AfterPass, Func::SwingForward, (-INF, 0.0), Dense, t)),
        // (41) as meant: φ̇ ≤ 0 on [0, t_r], φ̇ ≥ 0 on [t_r, T], t_r free.
        (s.constraints.swing_reversal, row("reversal_fraction", Some("41"), 0, Where::Global, Func::ReversalFraction, (0.02, 0.9), Solution, t)),
        (s.constraints.swing_reversal && swing, row("swing_back", Some("41"), 1, Where::BeforeReversal, Func::SwingRate, (-INF, 0.0), Dense, t)),
        (s.constraints.swing_reversal && swing, row("swing_ahead", Some("41"), 1, Where::AfterReversal, Func::SwingRate, (0.0, INF), Dense, t)),
        (flat && s.constraints.ydd_margin.is_some(), row("ydd_bound", Some("40"), 0, Where::Grid, Func::Ydd, ((m - 1.0) * decl.ydd_max, (1.0 - m) * decl.ydd_max), Dense, t)),
        (on(true), row("normal_reaction", Some("36"), 1, Where::Grid, Func::Normal, (0.0, INF), Dense, t)),
        (on(true), row("impact_normal", None, 1, Where::Impact, Func::ImpactNormal, (0.0, INF), Solution, t)),
        (on(true), row("lift_off", None, 1, Where::Impact, Func::LiftOff, (0.0, INF), Solution, t)),
        (s.constraints.friction.is_some(), row("friction", None, 1, Where::Grid, Func::Friction, (0.0, INF), Dense, t)),
        (s.constraints.friction.is_some(), row("impact_friction", None, 1, Where::Impact, Func::ImpactFriction, (0.0, INF), Solution, t)),
    ]
    .into_iter()
    .filter_map(|(keep, r)| keep.then_some(r))
    .chain(limits)
    .collect()
}

/// Bounds of value `i` of `spec` (all values share the spec's bounds except
/// the pass rate's second value, a `≥ 0` row).
pub fn bounds_of(spec: &RowSpec, i: usize) -> (f64, f64) {
    if spec.func == Func::PassRate && i == 1 {
        (0.0, INF)
    } else {
        (spec.lo, spec.hi)
    }
}

/// One point's state, input and accelerations, in the solver's scalar.
#[derive(Clone, Debug)]
pub struct PointState<D> {
    /// Coordinates.
    pub q: Vec<D>,
    /// Velocities.
    pub dq: Vec<D>,
    /// Inputs.
    pub u: Vec<D>,
    /// Accelerations from the dynamics.
    pub ddq: Vec<D>,
}

/// A row function failed (singular mass matrix or impact, or no flat output).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct RowError(pub String);

impl<D: Scalar> PointState<D> {
    /// `q̈` from the dynamics.
    pub fn new<M: Model>(model: &M, q: Vec<D>, dq: Vec<D>, u: Vec<D>) -> Result<Self, RowError> {
        let ddq = dynamics::accelerations(model, &q, &dq, &u)
            .ok_or_else(|| RowError(format!("singular mass matrix of `{}`", model.name())))?;
        Ok(Self { q, dq, u, ddq })
    }
}

impl Func {
    /// Values per location (`n` degrees of freedom; `midpoints`: Hermite–Simpson).
    pub fn width(self, n: usize, midpoints: bool) -> usize {
        match self {
            Func::Defect if midpoints => 4 * n,
            Func::Defect => 2 * n,
            Func::Periodic => 2 * n,
            Func::DynamicsResidual => n,
            Func::JointLimitBetween(_) => BETWEEN.len(),
            Func::Friction | Func::PassRate | Func::ImpactFriction => 2,
            _ => 1,
        }
    }

    /// Values of a point row at `p` (pass margin and friction from `s`).
    pub fn eval_point<M: Model, D: Scalar>(
        self,
        model: &M,
        s: &CollocationSettings,
        p: &PointState<D>,
        out: &mut Vec<D>,
    ) -> Result<(), RowError> {
        let mu = s.constraints.friction.unwrap_or(0.0);
        match self {
            Func::Height | Func::Surface => out.push(model.swing_foot(&p.q)[1]),
            Func::Normal => out.push(model.ground_reaction(&p.q, &p.dq, &p.ddq)[1]),
            Func::Friction => {
                let f = model.ground_reaction(&p.q, &p.dq, &p.ddq);
                out.push(f[1] * mu - f[0]);
                out.push(f[1] * mu + f[0]);
            }
            Func::StanceRate => out.push(p.dq[0]),
            Func::DynamicsResidual => {
                let n = p.q.len();
                let ((d, h), b) = (model.mass_matrix_and_bias(&p.q, &p.dq), model.input_map());
                let nu = p.u.len();
                for i in 0..n {
                    let mut r = h[i];
                    for j in 0..n {
                        r += d[i * n + j] * p.ddq[j];
                    }
                    for (j, &uj) in p.u.iter().enumerate() {
                        r -= uj * b[i * nu + j];
                    }
                    out.push(r);
                }
            }
            Func::SwingForward => out.push(dynamics::contact_motion(model, &p.q, &p.dq).1[0]),
            Func::SwingRate => {
                let phi = model.swing_angle(&p.q, &p.dq).ok_or_else(|| {
                    RowError(format!(
                        "model `{}` declares no `swing_angle`",
                        model.name()
                    ))
                })?;
                out.push(phi[1]);
            }
            Func::JointLimit(i) => out.push(p.q[i]),
            // The two-coordinate output where there is one, else the class's `ÿ1(q)`.
            Func::Ydd if model.is_flat() => {
                let y = model
                    .flat_derivatives(&p.q, &p.dq)
                    .map_err(|e| RowError(e.to_string()))?;
                out.push(y[2]);
            }
            Func::Ydd => {
                let y = model
                    .flat_class_values(&p.q)
                    .map_err(|e| RowError(e.to_string()))?;
                out.push(y[1]);
            }
            Func::PassFoot => out.push(model.swing_foot(&p.q)[0]),
            Func::PassRate => {
                let v = dynamics::contact_motion(model, &p.q, &p.dq).1;
                out.push(v[1]);
                out.push(-v[0] - s.constraints.pass_margin);
            }
            Func::Step if s.constraints.free_step => out.push(-model.swing_foot(&p.q)[0]),
            Func::Step => {
                out.push(-model.swing_foot(&p.q)[0] - s.constraints.step_length.unwrap_or(0.0))
            }
            Func::ImpactNormal | Func::LiftOff | Func::ImpactFriction => {
                let imp = model
                    .impact(&p.q, &p.dq)
                    .map_err(|e| RowError(format!("impact map of `{}`: {e}", model.name())))?;
                match self {
                    Func::ImpactNormal => out.push(imp.impulse[1]),
                    Func::LiftOff => out.push(imp.trailing_foot_velocity[1]),
                    _ => {
                        out.push(imp.impulse[1] * mu - imp.impulse[0]);
                        out.push(imp.impulse[1] * mu + imp.impulse[0]);
                    }
                }
            }
            Func::MidFraction
            | Func::ReversalFraction
            | Func::Defect
            | Func::Periodic
            | Func::JointLimitBetween(_) => {
                return Err(RowError(format!("{self:?} is not a point row")));
            }
        }
        Ok(())
    }
}

/// `z(0) − Δ(z⁻)`: the start state minus the relabelled post-impact state of `end`.
pub fn periodic<M: Model, D: Scalar>(
    model: &M,
    start: &PointState<D>,
    end: &PointState<D>,
    out: &mut Vec<D>,
) -> Result<(), RowError> {
    let imp = model
        .impact(&end.q, &end.dq)
        .map_err(|e| RowError(format!("impact map of `{}`: {e}", model.name())))?;
    for (a, b) in start.q.iter().zip(&imp.q_plus) {
        out.push(*a - *b);
    }
    for (a, b) in start.dq.iter().zip(&imp.dq_plus) {
        out.push(*a - *b);
    }
    Ok(())
}

/// Coordinate `i` of the interval's quintic ([`super::interp`]: through
/// `q, q̇, q̈` of the nodes `a` and `b`, interval length `h`) at every
/// fraction of [`BETWEEN`].
pub fn between<D: Scalar>(h: D, a: &PointState<D>, b: &PointState<D>, i: usize, out: &mut Vec<D>) {
    let c = super::interp::quintic_coefficients(
        h,
        [a.q[i], a.dq[i], a.ddq[i]],
        [b.q[i], b.dq[i], b.ddq[i]],
    );
    for s in BETWEEN {
        let mut v = c[5];
        for j in (0..5).rev() {
            v = v * s + c[j];
        }
        out.push(v);
    }
}

/// Hermite–Simpson defects of one interval of length `h`: the midpoint
/// `z_m − (z_k + z_{k+1})/2 − h/8 (f_k − f_{k+1})` and the Simpson
/// `z_{k+1} − z_k − h/6 (f_k + 4 f_m + f_{k+1})`, `f = (q̇, q̈)`.
/// `mid = None` gives the trapezoid `z_{k+1} − z_k − h/2 (f_k + f_{k+1})`
/// (`2n` rows: trapezoid has no midpoint).
pub fn defects<D: Scalar>(
    h: D,
    a: &PointState<D>,
    mid: Option<&PointState<D>>,
    b: &PointState<D>,
    out: &mut Vec<D>,
) {
    let z = |p: &PointState<D>| -> Vec<D> { p.q.iter().chain(&p.dq).copied().collect() };
    let f = |p: &PointState<D>| -> Vec<D> { p.dq.iter().chain(&p.ddq).copied().collect() };
    let (za, zb, fa, fb) = (z(a), z(b), f(a), f(b));
    match mid {
        Some(m) => {
            let (zm, fm) = (z(m), f(m));
            for i in 0..za.len() {
                out.push(zm[i] - (za[i] + zb[i]) * 0.5 - h * (fa[i] - fb[i]) * 0.125);
            }
            for i in 0..za.len() {
                out.push(zb[i] - za[i] - h * (fa[i] + fm[i] * 4.0 + fb[i]) / 6.0);
            }
        }
        None => {
            for i in 0..za.len() {
                out.push(zb[i] - za[i] - h * (fa[i] + fb[i]) * 0.5);
            }
        }
    }
}
