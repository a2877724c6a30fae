//! The flat plan of a vector output: a seed, the collocation table's last stage
//! (every row), and the verification of the gait on a finer grid than the NLP's.
//!
//! * Seed: the collocation plan's last verified stage (else its last), whose
//!   flat output `y(t)` the splines fit in least squares on its values and
//!   derivatives, then projected onto the flat trajectories nearest it in the
//!   coordinates (`project`). The flat stages then solve their own NLP; they
//!   share no variable with collocation. (Seeded from collocation's c0 alone, at
//!   its iteration limit on torso_counterweight, the flat stages did not
//!   converge: the seed's dynamics residual, magnified by the flat inverse, put
//!   the start far from feasible.)
//! * Verification: the gait's blocks on a Hermite–Simpson grid of
//!   [`VERIFY_REFINE`] times the NLP's intervals, through collocation's
//!   verification (dense rows between the points, the dynamics residual, the
//!   re-simulation of every interval, periodicity through the impact map). The
//!   stage result is that grid's vector: what `stability`, `simulate`, figures and
//!   the gait record read.

use super::map::{self, FlatVars};
use super::nlp::FlatNlp;
use crate::bspline::SplineBasis;
use crate::collocation::interp::Interpolant;
use crate::collocation::layout::{Layout, PERIOD, Scheme, T_MID};
use crate::collocation::plan::{self as cplan, CollocationError, CollocationPlan};
use crate::collocation::settings::CollocationSettings;
use crate::collocation::verify;
use crate::collocation::{CollocationStageResult, STAGES};
use model_dsl::runtime::flat_class;
use model_dsl::runtime::{FlatClassOutput, Model};
use solver::WarmStart;
use std::time::Instant;

/// Spline segments per component: the first basis tried, then the others in turn while
/// the stage does not verify. The flat stage is erratic in the basis size: on
/// torso_counterweight and its neighbours (mt = 8…12, It = 0.6, I2 = 0.8) each of
/// 10, 12, 14 and 16 segments diverges from a verified seed at one point or more
/// (RestorationFailed or MaxIterations, the objective ×1e4), and no point failed all
/// of 10, 14 and 12 (docs/results.md, "Vector flat outputs").
pub const SEGMENTS: [usize; 3] = [10, 14, 12];
/// The NLP's grid: this many times the settings' intervals.
pub const NLP_REFINE: usize = 2;
/// The verification grid: this many times the NLP's intervals.
pub const VERIFY_REFINE: usize = 32;
/// The (40)-type margin on the inverse's domain when the settings give none.
pub const DEFAULT_MARGIN: f64 = 0.05;
/// Iterations of the stage at least (the settings' limit if larger).
pub const MIN_ITER: usize = 600;

/// The one flat stage: the collocation table's last (every row). The seed is
/// already a gait of every row, and the relaxed first stage would leave it for
/// its own optimum.
pub const STAGE: usize = STAGES.len() - 1;
/// Its name in reports.
pub const STAGE_NAME: &str = "f1 all rows (flat output)";

fn model_error<M: Model>(model: &M, reason: impl Into<String>) -> CollocationError {
    CollocationError::Model {
        model: model.name().to_string(),
        reason: reason.into(),
    }
}

/// The output of a model the flat transcription of vector outputs plans.
pub fn output_of<M: Model>(model: &M) -> Result<FlatClassOutput, CollocationError> {
    model.flat_class().ok_or_else(|| {
        model_error(
            model,
            "it is outside the checked flatness class (`flatwalk derive NAME --flatness` says why)",
        )
    })
}

/// The spline coefficients that fit the flat output of the gait `ip` (values
/// and derivatives, [`SplineBasis::fit`]).
pub(crate) fn fit<M: Model>(
    model: &M,
    fv: &FlatVars,
    ip: &Interpolant,
) -> Result<Vec<f64>, CollocationError> {
    let period = ip.period();
    let comps = fv.output.components();
    // The flat jet at t; the other components' third and fourth derivatives by
    // central differences of their q̈ (the interpolant gives q̈ at most).
    let at = |t: f64| -> Result<Vec<[f64; 5]>, String> {
        let t = t.clamp(0.0, period);
        let j = ip.jet(t);
        let y = flat_class::motion_jet(model, &j.q, &j.dq, &j.ddq).map_err(|e| e.to_string())?;
        let h = 1e-3 * period;
        let (ta, tb) = ((t - h).max(0.0), (t + h).min(period));
        let (ja, jb) = (ip.jet(ta), ip.jet(tb));
        let mut out = vec![y.y1];
        for (c, &k) in fv.output.others.iter().enumerate() {
            let d3 = (jb.ddq[k] - ja.ddq[k]) / (tb - ta);
            let d4 = (jb.ddq[k] - 2.0 * j.ddq[k] + ja.ddq[k]) / (0.25 * (tb - ta) * (tb - ta));
            let o = y.others[c];
            out.push([o[0], o[1], o[2], d3, d4]);
        }
        Ok(out)
    };
    let mut x = vec![0.0; fv.n_vars()];
    x[PERIOD] = period;
    x[T_MID] = ip.t_mid();
    for c in 0..comps {
        // s-derivatives: dᵏy/dsᵏ = Tᵏ y⁽ᵏ⁾.
        let f = |s: f64| -> [f64; 5] {
            let y = at(s * period).map(|v| v[c]).unwrap_or([f64::NAN; 5]);
            std::array::from_fn(|k| y[k] * period.powi(k as i32))
        };
        let coef = fv
            .basis
            .fit(f, &[])
            .filter(|v| v.iter().all(|x| x.is_finite()))
            .ok_or_else(|| {
                model_error(
                    model,
                    "the flat output of the seed gait could not be fitted (outside the inverse's domain)",
                )
            })?;
        let c0 = fv.component(c);
        for (xi, ci) in x[c0..c0 + coef.len()].iter_mut().zip(&coef) {
            *xi = ci / fv.scale[c];
        }
    }
    Ok(x)
}

/// Levenberg–Marquardt iterations of [`project`].
const PROJECT_ITER: usize = 40;

/// The flat trajectory nearest the seed gait `ip` at the points of `layout`:
/// Levenberg–Marquardt on the coefficients (`T`, `t_m` held) for
/// `Σ_p |q_p − q_seed|² + τ² |q̇_p − q̇_seed|²`, `τ = T/20`, from the fit `x`.
/// A seed that is not dynamically consistent (a stage at its limit) fits the
/// flat output only roughly, and the flat inverse magnifies the misfit (by
/// `1/|∂φ/∂q_j|` in the pair coordinate); projecting in the coordinates instead
/// starts the NLP at the consistent motion closest to the seed.
pub(crate) fn project<M: Model>(
    model: &M,
    fv: &FlatVars,
    layout: &Layout,
    ip: &Interpolant,
    mut x: Vec<f64>,
    starts: &mut Vec<Vec<f64>>,
) -> Vec<f64> {
    let n = model.dof();
    let tau = ip.period() / 20.0;
    let targets: Vec<Vec<f64>> = (0..layout.points())
        .map(|p| {
            let j = ip.jet(layout.time(p, ip.period(), ip.t_mid(), 0.0));
            j.q.iter().chain(&j.dq).copied().collect()
        })
        .collect();
    let weight = |k: usize| if k < n { 1.0 } else { tau };
    let cost = |x: &[f64], st: &mut Vec<Vec<f64>>| -> Option<f64> {
        let b = map::blocks(model, fv, layout, x, st).ok()?;
        Some(
            b.iter()
                .zip(&targets)
                .map(|(b, t)| {
                    (0..2 * n)
                        .map(|k| (weight(k) * (b[k] - t[k])).powi(2))
                        .sum::<f64>()
                })
                .sum(),
        )
    };
    let nv = fv.n_vars();
    let Some(mut c0) = cost(&x, starts) else {
        return x;
    };
    let mut lambda = 1e-3;
    for _ in 0..PROJECT_ITER {
        let mut st = starts.clone();
        let Ok(maps) = map::point_maps(model, fv, layout, &x, &mut st) else {
            break;
        };
        // Normal equations over the coefficients (variables 2…).
        let m = nv - 2;
        let (mut a, mut g) = (vec![0.0; m * m], vec![0.0; m]);
        for (pm, t) in maps.iter().zip(&targets) {
            for k in 0..2 * n {
                let w = weight(k);
                let r = w * (pm.block[k] - t[k]);
                let row: Vec<(usize, f64)> = pm
                    .vars
                    .iter()
                    .zip(&pm.d)
                    .filter(|(v, _)| **v >= 2)
                    .map(|(v, d)| (*v - 2, w * d[k]))
                    .collect();
                for &(i, ji) in &row {
                    g[i] += ji * r;
                    for &(j, jj) in &row {
                        a[i * m + j] += ji * jj;
                    }
                }
            }
        }
        let mut improved = false;
        for _ in 0..8 {
            let mut al = a.clone();
            for i in 0..m {
                al[i * m + i] += lambda * (a[i * m + i] + 1e-12);
            }
            let Some(step) = crate::linalg::solve(m, al, g.iter().map(|v| -v).collect()) else {
                lambda *= 10.0;
                continue;
            };
            let mut xt = x.clone();
            for i in 0..m {
                xt[i + 2] += step[i];
            }
            let mut st2 = starts.clone();
            match cost(&xt, &mut st2) {
                Some(c) if c < c0 => {
                    x = xt;
                    *starts = st2;
                    lambda = (lambda / 3.0).max(1e-9);
                    improved = c0 - c > 1e-12 * c0;
                    c0 = c;
                    break;
                }
                _ => lambda *= 4.0,
            }
        }
        if !improved {
            break;
        }
    }
    x
}

/// The flat variables of `output` with the coefficients' scales taken at `q`.
pub fn vars<M: Model>(
    model: &M,
    output: FlatClassOutput,
    q: &[f64],
    segments: usize,
) -> Result<FlatVars, CollocationError> {
    use num_dual::Dual64;
    let qd: Vec<Dual64> = q
        .iter()
        .enumerate()
        .map(|(i, &v)| Dual64::new(v, if i == output.pair { 1.0 } else { 0.0 }))
        .collect();
    let dphi = model
        .flat_class_values(&qd)
        .map_err(|e| model_error(model, e.to_string()))?[0]
        .eps
        .abs();
    if !(dphi.is_finite() && dphi > 0.0) {
        return Err(model_error(
            model,
            format!("∂φ/∂q_j = {dphi} at the start: the flat inverse is singular there"),
        ));
    }
    let mut scale = vec![1.0; output.components()];
    scale[0] = dphi;
    Ok(FlatVars {
        basis: SplineBasis::new(segments),
        output,
        scale,
    })
}

/// The settings the flat transcription of a vector output plans with: `settings`
/// validated and resolved in the model's units, with the (40)-type margin
/// [`DEFAULT_MARGIN`] if none is given; an error for a model outside the class or
/// for the swing reversal, which this transcription does not have.
pub fn settings<M: Model>(
    model: &M,
    settings: &CollocationSettings,
) -> Result<CollocationSettings, CollocationError> {
    settings.validate()?;
    output_of(model)?;
    if settings.constraints.swing_reversal {
        return Err(model_error(
            model,
            "the flat transcription of a vector output has no swing reversal ((41) as meant); \
             use --transcription collocation",
        ));
    }
    let mut s = cplan::resolve(model, settings);
    if s.constraints.ydd_margin.is_none() {
        s.constraints.ydd_margin = Some(DEFAULT_MARGIN);
    }
    Ok(s)
}

/// The flat stage seeded from a collocation plan's `stages` of `model`: from the
/// last that verified, else the last ([`from_seed`]). `settings` as [`settings`]
/// returns them.
pub fn from_stages<M: Model>(
    model: &M,
    settings: &CollocationSettings,
    stages: &[CollocationStageResult],
) -> Result<CollocationStageResult, CollocationError> {
    let seed = stages
        .iter()
        .rev()
        .find(|r| r.verification.passed)
        .or(stages.last())
        .ok_or_else(|| model_error(model, "the collocation seed has no stage"))?;
    from_seed(model, settings, seed)
}

/// Plan a model in the checked flatness class by the flat transcription of its
/// vector output: a collocation plan on the same rows, then the flat stage from
/// its gait ([`from_stages`]). The plan holds the flat stage only.
pub fn plan<M: Model>(
    model: &M,
    settings: &CollocationSettings,
) -> Result<CollocationPlan, CollocationError> {
    let s = self::settings(model, settings)?;
    let (x0, period) = cplan::start(model, &s)?;
    let seeded = cplan::plan_from(model, &s, x0, period)?;
    let stage = from_stages(model, &s, &seeded.stages)?;
    Ok(CollocationPlan {
        model: model.name().to_string(),
        coordinates: model.coordinates(),
        inputs: model.inputs(),
        layout: stage.layout,
        stages: vec![stage],
    })
}

/// The flat stage from a collocation gait `seed` of `model` (any grid):
/// fitted, projected onto the nearest flat motion, solved and verified on the
/// fine grid. `settings` as [`settings`] returns them.
pub fn from_seed<M: Model>(
    model: &M,
    settings: &CollocationSettings,
    seed: &CollocationStageResult,
) -> Result<CollocationStageResult, CollocationError> {
    let period = cplan::period(model, settings)?;
    let ip = Interpolant::new(model, seed.layout, &seed.x)
        .ok_or_else(|| model_error(model, "the seed gait has a singular mass matrix"))?;
    let mut tried = Vec::new();
    for &segments in &SEGMENTS {
        let r = solve_basis(model, settings, &ip, period, segments)?;
        let verified = r.feasible();
        tried.push(r);
        if verified {
            break;
        }
    }
    // The basis that verified, else the first; with every try's iterations and time.
    let iterations = tried.iter().map(|t| t.iterations).sum();
    let solve_time = tried.iter().map(|t| t.solve_time).sum();
    let keep = if tried.last().is_some_and(|r| r.feasible()) {
        tried.len() - 1
    } else {
        0
    };
    let mut r = tried.swap_remove(keep);
    r.iterations = iterations;
    r.solve_time = solve_time;
    Ok(r)
}

/// The flat stage on a basis of `segments` spline segments per component.
fn solve_basis<M: Model>(
    model: &M,
    settings: &CollocationSettings,
    ip: &Interpolant,
    period: (f64, f64),
    segments: usize,
) -> Result<CollocationStageResult, CollocationError> {
    let output = output_of(model)?;
    let fv = vars(model, output, &ip.start()[..model.dof()], segments)?;
    let x = fit(model, &fv, ip)?;
    let layout = Layout {
        dof: model.dof(),
        inputs: model.inputs().len(),
        intervals: NLP_REFINE * settings.intervals,
        scheme: Scheme::HermiteSimpson,
        reversal: 0,
    };
    let fine = Layout {
        intervals: VERIFY_REFINE * layout.intervals,
        ..layout
    };
    let mut starts: Vec<Vec<f64>> = (0..layout.points())
        .map(|p| ip.jet(layout.time(p, ip.period(), ip.t_mid(), 0.0)).q)
        .collect();
    let mut fine_starts: Vec<Vec<f64>> = (0..fine.points())
        .map(|p| ip.jet(fine.time(p, ip.period(), ip.t_mid(), 0.0)).q)
        .collect();
    let x = project(model, &fv, &layout, ip, x, &mut starts);
    let nv = fv.n_vars();
    let (mut lo, mut hi) = (vec![f64::NEG_INFINITY; nv], vec![f64::INFINITY; nv]);
    (lo[PERIOD], hi[PERIOD]) = period;
    (lo[T_MID], hi[T_MID]) = (0.15 * period.0, 0.85 * period.1);
    let nlp = FlatNlp::new(
        model,
        settings,
        fv.clone(),
        layout,
        STAGE,
        x.clone(),
        (lo, hi),
        starts,
    );
    // Started next to a solution: a small barrier, decreased monotonically
    // (the adaptive rule, with no multipliers to start from, raised μ to
    // about 50 on torso_counterweight's SI-unit rows and left the start).
    let mut opts = cplan::options(settings, true);
    opts.mu_strategy = solver::MuStrategy::Monotone;
    opts.max_iter = opts.max_iter.max(MIN_ITER);
    let t0 = Instant::now();
    let sol = solver::solve(&nlp, &opts, None);
    let solve_time = t0.elapsed();
    let xs = if sol.x.iter().all(|v| v.is_finite()) {
        sol.x.clone()
    } else {
        x
    };
    let blocks = map::blocks(model, &fv, &fine, &xs, &mut fine_starts).map_err(|e| {
        CollocationError::Verify(format!("the flat gait on the verification grid: {e}"))
    })?;
    let z = map::collocation_vector(&fine, &xs, &blocks);
    let (verification, dense) =
        verify::verify(model, settings, fine, STAGE, &z).map_err(CollocationError::Verify)?;
    Ok(CollocationStageResult {
        stage: STAGE,
        name: STAGE_NAME,
        status: sol.status.clone(),
        iterations: sol.stats.iterations,
        solve_time,
        eval_time: sol.stats.eval_time,
        linalg_time: sol.stats.linalg_time,
        objective: sol.objective,
        x: z,
        verification,
        dense,
        // The flat NLP's primal-dual point does not fit a collocation vector:
        // nothing to warm-start a collocation solve from.
        warm: WarmStart::default(),
        layout: fine,
        refinements: 0,
    })
}
