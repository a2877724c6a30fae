//! A passive limit cycle without a guess: a grid of post-impact starts built from the
//! model itself, each walked passively for a few strides; Newton shooting
//! ([`find_limit_cycle`]) from the starts that came closest to repeating themselves;
//! failing a stable cycle, continuation in the slope parameter from a gentler slope where
//! the grid finds one.
//!
//! # Why this method
//!
//! A period-one gait is a fixed point of the stride map `P` on the post-impact surface
//! `S⁺` (dimension `2n − 1`). Newton on `P(x) − x` converges from near the cycle but
//! has a small basin (the simplest walker's is famously thin), and a start that does
//! not even complete one step gives it nothing to work with. Every start here is
//! therefore a state the model can really be in just after an impact:
//!
//! 1. **Pre-impact configurations on the switching surface.** The stance angle
//!    `q1⁻ = −α` (hip ahead of the stance foot; every model here walks towards −x with
//!    `q1` positive when the hip is behind the foot) for `α` in a range; `q2` solved so
//!    that the swing foot (the model's `contact` point) is on the ground at least
//!    `min_ahead` ahead; coordinates beyond the second at 0.
//! 2. **Pre-impact velocities** `q̇⁻ = c · (1, r, 0, …)` for a few ratios `r`, with `c < 0`
//!    (the stance leg rotating forward) scaled so that the post-impact stance velocity
//!    is `q̇1⁺ = −s · ω₀` for `s` in a range. `ω₀` is the model's own time scale: the
//!    swing leg's pendulum frequency `√(∂²V/∂q2² / D₂₂)` about its hanging equilibrium
//!    (`q1 = 0`, `q2` minimising the potential energy `V`); for the simplest
//!    walker it is `√(g/l)`, for Goswami's compass 4.43 rad/s. Walking gaits have
//!    `α ≈ 0.2–0.3` and `|q̇1⁺|/ω₀ ≈ 0.2–0.25`.
//! 3. **The model's impact map** (with its relabelling) turns each pre-impact state into
//!    a post-impact start, so every start lies exactly on `S⁺`.
//!
//! Each start is walked passively (`u = 0`) for `walk_steps` strides with a coarser
//! screening step `dt_screen = 0.01/ω₀` (the Newton step keeps the caller's `dt`) and a
//! step time limit of two swing periods. Starts that complete every stride are kept (if
//! none does, those that walked furthest, at least one stride); each contributes the
//! state `x_j` of its walk with the smallest `|P(x_j) − x_j|∞` (a walker drawn towards a
//! stable cycle repeats itself more and more closely). Newton runs from the best of
//! these, then the next distinct ones (more than 1e-2 apart), up to `newton_tries`.
//!
//! When the grid finds no *stable* cycle and the model has a slope parameter (`gamma`
//! or `slope`), the grid is tried at gentler slopes `γ·f` (`f` = 0.8, 0.6, 0.4, 0.25)
//! and the first stable cycle found there is followed to the requested slope by
//! natural continuation (Newton at each slope, warm-started from the last cycle
//! extrapolated linearly; the slope step grows by 1.5 after a success and halves after a
//! failure). This reaches the walking gait's branch where it has lost stability (the
//! simplest walker beyond its period doubling at γ ≈ 0.0151) or where the grid's
//! starts miss it.
//!
//! Of all distinct cycles found at the requested parameters the one reported is the one
//! with the smallest spectral radius: the stable one if any (the gait a passive walker
//! settles on), else the least unstable; the others are listed ([`Search::others`]).
//! The result says how the cycle was found ([`FoundBy`]); without one, Newton's best
//! failed attempt (status `not-converged`/`no-step`) and how many starts were tried.

use crate::control::Controllers;
use crate::hybrid::HybridOptions;
use crate::shooting::{LimitCycle, ShootingOptions, Status, find_limit_cycle};
use crate::stride::stride;
use model_dsl::runtime::Model;
use num_dual::Dual2_64;
use serde::Serialize;
use std::fmt;

/// Settings of the guess-free search.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SearchOptions {
    /// Newton settings (tolerance, iterations, the stride map's `dt`).
    pub shooting: ShootingOptions,
    /// Pre-impact stance angles `α` (`q1⁻ = −α`), radians.
    pub angles: Vec<f64>,
    /// Post-impact stance speeds `s` (`q̇1⁺ = −s · ω₀`).
    pub speeds: Vec<f64>,
    /// Pre-impact velocity ratios `r = q̇2⁻ / q̇1⁻`.
    pub ratios: Vec<f64>,
    /// Strides each start must walk without falling.
    pub walk_steps: usize,
    /// Newton runs from the best distinct candidates, at most this many.
    pub newton_tries: usize,
    /// Try continuation in the slope parameter when the grid finds nothing.
    pub continuation: bool,
}

fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| a + (b - a) * i as f64 / (n.max(2) - 1) as f64)
        .collect()
}

impl Default for SearchOptions {
    fn default() -> Self {
        Self {
            shooting: ShootingOptions::default(),
            angles: linspace(0.05, 0.5, 10),
            speeds: linspace(0.05, 0.6, 12),
            ratios: vec![-1.0, 0.0, 1.0],
            walk_steps: 3,
            newton_tries: 4,
            continuation: true,
        }
    }
}

/// What the grid did.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GridSummary {
    /// Starts built (pre-impact states whose impact map worked).
    pub starts: usize,
    /// Of those, how many walked `steps` strides without falling (the candidates).
    pub walked: usize,
    /// Strides the candidates walked: `walk_steps`, or fewer when no start walked that
    /// far (then the starts that walked furthest are the candidates).
    pub steps: usize,
    /// Newton runs made.
    pub newton_runs: usize,
    /// Which candidate converged (1 = the one with the smallest `|P(x) − x|`), 0 if none.
    pub converged_from: usize,
    /// Distinct cycles the Newton runs converged to.
    pub cycles_found: usize,
    /// The time scale `ω₀` used.
    pub omega0: f64,
}

/// How a cycle was found (or not).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "method", rename_all = "kebab-case")]
pub enum FoundBy {
    /// Newton from the user's guess.
    Guess,
    /// Newton from a candidate of the start grid at the requested parameters.
    Grid(GridSummary),
    /// A grid at another slope, then continuation to the requested one.
    Continuation {
        /// The slope parameter's name.
        parameter: String,
        /// Where the grid found the cycle.
        from: f64,
        /// The requested value.
        to: f64,
        /// Continuation steps (converged Newton runs after the first).
        steps: usize,
        /// The grid at `from`.
        grid: GridSummary,
    },
    /// Nothing converged.
    NotFound {
        /// The grid at the requested parameters.
        grid: GridSummary,
        /// Other slopes whose grid was tried (continuation), if any.
        slopes_tried: Vec<f64>,
    },
}

/// `n` and the noun, plural unless `n == 1`.
fn count(n: usize, noun: &str) -> String {
    format!("{n} {noun}{}", if n == 1 { "" } else { "s" })
}

/// A parameter value as written, without the binary's tail (0.0136, not 0.013600000000000001).
fn short(v: f64) -> f64 {
    (v * 1e9).round() / 1e9
}

/// `"3 walked 3 steps"`, or that none completed a stride.
fn walked(g: &GridSummary) -> String {
    if g.steps == 0 {
        "none completed a step".into()
    } else {
        format!("{} walked {}", g.walked, count(g.steps, "step"))
    }
}

impl fmt::Display for FoundBy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let grid = |f: &mut fmt::Formatter<'_>, g: &GridSummary| {
            write!(
                f,
                "grid of {} starts, {}, Newton from the {} best: {}, this one from candidate {}",
                g.starts,
                walked(g),
                g.newton_runs,
                count(g.cycles_found, "distinct cycle"),
                g.converged_from
            )
        };
        match self {
            FoundBy::Guess => write!(f, "Newton from the given guess"),
            FoundBy::Grid(g) => grid(f, g),
            FoundBy::Continuation {
                parameter,
                from,
                to,
                steps,
                grid: g,
            } => {
                write!(
                    f,
                    "by continuation in {parameter} from {} to {} in {}, after a ",
                    short(*from),
                    short(*to),
                    count(*steps, "step")
                )?;
                grid(f, g)?;
                write!(f, " at {parameter} = {}", short(*from))
            }
            FoundBy::NotFound {
                grid: g,
                slopes_tried,
            } => {
                write!(
                    f,
                    "no passive cycle found from {} starts ({}, {} from them)",
                    g.starts,
                    walked(g),
                    count(g.newton_runs, "Newton run")
                )?;
                if !slopes_tried.is_empty() {
                    let s: Vec<String> = slopes_tried.iter().map(|v| format!("{v:.5}")).collect();
                    write!(
                        f,
                        "; nor on the gentler slopes {} for continuation",
                        s.join(", ")
                    )?;
                }
                Ok(())
            }
        }
    }
}

/// Another cycle the search converged to (not the one reported).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Other {
    /// Post-impact state `(q, q̇)`.
    pub state: Vec<f64>,
    /// Impact-to-impact time.
    pub period: f64,
    /// Largest `|multiplier|`.
    pub spectral_radius: f64,
}

impl Other {
    fn of(lc: &LimitCycle) -> Self {
        Self {
            state: lc.state.clone(),
            period: lc.period,
            spectral_radius: lc.spectral_radius,
        }
    }
}

/// The outcome of the guess-free search.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Search {
    /// The cycle (or the best failed attempt).
    pub cycle: LimitCycle,
    /// How.
    pub found_by: FoundBy,
    /// Other cycles found on the way (the reported one is the stable one if any, else
    /// the one Newton reached from the best candidate).
    pub others: Vec<Other>,
}

/// The slope parameter's name and value, if the model has one (`gamma` or `slope`).
pub fn slope_parameter<M: Model>(model: &M) -> Option<(String, f64)> {
    model
        .parameters()
        .into_iter()
        .find(|(n, _)| n == "gamma" || n == "slope")
}

fn inf_dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

/// `q2` putting the swing foot on the ground, at least `min_ahead` ahead (`x < 0`),
/// with `q1` and the rest of `q` given (`q[1]` is overwritten).
fn solve_swing<M: Model>(model: &M, q: &mut [f64], min_ahead: f64) -> Option<()> {
    let h = |q: &mut [f64], v: f64| {
        q[1] = v;
        model.swing_foot(&*q)
    };
    let n = 720;
    let step = std::f64::consts::TAU / n as f64;
    let mut best: Option<f64> = None;
    let mut prev = h(q, 0.0)[1];
    for k in 1..=n {
        let b = k as f64 * step;
        let hb = h(q, b)[1];
        if prev.signum() != hb.signum() && prev.is_finite() && hb.is_finite() {
            let (mut lo, mut hi, mut hlo) = (b - step, b, prev);
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                let hm = h(q, mid)[1];
                if hm.signum() == hlo.signum() {
                    lo = mid;
                    hlo = hm;
                } else {
                    hi = mid;
                }
            }
            let root = 0.5 * (lo + hi);
            let x = h(q, root)[0];
            if x < -min_ahead && best.is_none_or(|b| x > h(q, b)[0]) {
                // The nearest root ahead (the shortest step for this stance angle).
                best = Some(root);
            }
        }
        prev = hb;
    }
    q[1] = best?;
    Some(())
}

/// The model's time scale: the swing leg's pendulum frequency `√(V'' / D₂₂)` about its
/// hanging equilibrium (`q1 = 0`, `q2` minimising the potential energy `V`), else `1`.
pub fn time_scale<M: Model>(model: &M) -> f64 {
    let n = model.dof();
    if n < 2 {
        return 1.0;
    }
    let q = vec![0.0; n];
    let v = |x: f64| {
        let mut p = q.clone();
        p[1] = x;
        model.potential_energy(&p)
    };
    // Coarse scan, then golden section on the bracket around the smallest value.
    let k = 360;
    let step = std::f64::consts::TAU / k as f64;
    let Some(i) = (0..k)
        .filter(|&i| v(i as f64 * step).is_finite())
        .min_by(|&a, &b| v(a as f64 * step).total_cmp(&v(b as f64 * step)))
    else {
        return 1.0;
    };
    let (mut lo, mut hi) = ((i as f64 - 1.0) * step, (i as f64 + 1.0) * step);
    let r = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..100 {
        let (c, d) = (hi - r * (hi - lo), lo + r * (hi - lo));
        if v(c) < v(d) { hi = d } else { lo = c }
    }
    let x = 0.5 * (lo + hi);
    // V'' exactly (a second-order dual number): finite differences lose the swing leg's
    // share when it is tiny (the simplest walker's foot mass, 1e-6 of the hip's).
    let mut qd: Vec<Dual2_64> = q.iter().map(|&v| Dual2_64::from(v)).collect();
    qd[1] = Dual2_64::new(x, 1.0, 0.0);
    let k22 = model.potential_energy(&qd).v2;
    let mut p = q.clone();
    p[1] = x;
    let d22 = model.mass_matrix(&p)[n + 1];
    let w = (k22 / d22).sqrt();
    if w.is_finite() && w > 0.0 { w } else { 1.0 }
}

/// One start of the grid: the post-impact state from pre-impact `(q⁻, q̇⁻)`.
fn start<M: Model>(
    model: &M,
    alpha: f64,
    speed: f64,
    ratio: f64,
    omega0: f64,
    min_ahead: f64,
) -> Option<Vec<f64>> {
    let n = model.dof();
    let mut q = vec![0.0; n];
    q[0] = -alpha;
    solve_swing(model, &mut q, min_ahead)?;
    let mut dq = vec![0.0; n];
    dq[0] = 1.0;
    dq[1] = ratio;
    let unit = model.impact(&q, &dq).ok()?;
    let c = -speed * omega0 / unit.dq_plus[0];
    if !(c < 0.0 && c.is_finite()) {
        return None;
    }
    dq.iter_mut().for_each(|v| *v *= c);
    let imp = model.impact(&q, &dq).ok()?;
    let x: Vec<f64> = imp.q_plus.iter().chain(&imp.dq_plus).copied().collect();
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// A passive walk: strides completed, and among them the state `x_j` with the smallest
/// `|P(x_j) − x_j|∞` (with that residual).
type Walk = (usize, Option<(Vec<f64>, f64)>);

/// Walk up to `steps` strides from `x`.
fn walk<M: Model>(model: &M, x: &[f64], steps: usize, h: &HybridOptions) -> Walk {
    let ctrls = Controllers::none();
    let mut x = x.to_vec();
    let mut best: Option<(Vec<f64>, f64)> = None;
    for k in 0..steps {
        let Ok(s) = stride(model, &ctrls, &x, h) else {
            return (k, best);
        };
        let r = inf_dist(&s.post, &x);
        if best.as_ref().is_none_or(|b| r < b.1) {
            best = Some((x.clone(), r));
        }
        x = s.post;
    }
    (steps, best)
}

/// The grid search at the model's current parameters: every distinct cycle found (with the rank of the candidate it came from), what the
/// grid did, and the best failed Newton run (for the report when nothing converged).
fn grid<M: Model>(
    model: &M,
    opts: &SearchOptions,
) -> (Vec<(usize, LimitCycle)>, GridSummary, LimitCycle) {
    let omega0 = time_scale(model);
    let base = &opts.shooting.hybrid;
    let screen = HybridOptions {
        dt: base.dt.max(0.01 / omega0),
        max_time: 4.0 * std::f64::consts::PI / omega0,
        ..base.clone()
    };
    let mut summary = GridSummary {
        starts: 0,
        walked: 0,
        steps: opts.walk_steps,
        newton_runs: 0,
        converged_from: 0,
        cycles_found: 0,
        omega0,
    };
    // Per start: strides completed, and its best state with that state's residual.
    let mut walks: Vec<Walk> = Vec::new();
    let mut starts: Vec<Vec<f64>> = Vec::new();
    let mut first: Option<Vec<f64>> = None;
    for &a in &opts.angles {
        for &s in &opts.speeds {
            for &r in &opts.ratios {
                let Some(x0) = start(model, a, s, r, omega0, base.min_ahead) else {
                    continue;
                };
                // Ratios can be degenerate (a massless swing leg forgets its velocity).
                if starts.iter().any(|y| inf_dist(y, &x0) < 1e-6) {
                    continue;
                }
                starts.push(x0.clone());
                first.get_or_insert_with(|| x0.clone());
                summary.starts += 1;
                walks.push(walk(model, &x0, opts.walk_steps, &screen));
            }
        }
    }
    // The candidates: the starts that walked `walk_steps` strides; if none did, those
    // that walked furthest (at least one stride).
    let furthest = walks.iter().map(|w| w.0).max().unwrap_or(0);
    summary.steps = furthest;
    let mut cands: Vec<(Vec<f64>, f64)> = walks
        .into_iter()
        .filter(|w| w.0 == furthest)
        .filter_map(|w| w.1)
        .collect();
    summary.walked = cands.len();
    cands.sort_by(|a, b| a.1.total_cmp(&b.1));
    let mut tried: Vec<Vec<f64>> = Vec::new();
    let mut last: Option<LimitCycle> = None;
    let mut found: Vec<(usize, LimitCycle)> = Vec::new();
    for (x, _) in &cands {
        if tried.len() >= opts.newton_tries {
            break;
        }
        if tried.iter().any(|t| inf_dist(t, x) < 1e-2) {
            continue;
        }
        tried.push(x.clone());
        summary.newton_runs += 1;
        let lc = find_limit_cycle(model, &Controllers::none(), x, &opts.shooting);
        if lc.status == Status::Converged {
            if !found
                .iter()
                .any(|(_, f)| inf_dist(&f.state, &lc.state) < 1e-6)
            {
                found.push((summary.newton_runs, lc));
            }
        } else if last.as_ref().is_none_or(|l| lc.residual < l.residual) {
            last = Some(lc);
        }
    }
    summary.cycles_found = found.len();
    if !found.is_empty() {
        let lc = found[0].1.clone();
        return (found, summary, lc);
    }
    let fallback = last.unwrap_or_else(|| {
        // Not one stride from any start: Newton's own report from the first.
        let x = first.unwrap_or_else(|| vec![0.0; 2 * model.dof()]);
        find_limit_cycle(model, &Controllers::none(), &x, &opts.shooting)
    });
    (found, summary, fallback)
}

/// Follow a cycle at `param = from` (state `x`) to `param = to`; the cycle there and the
/// number of continuation steps.
pub fn continue_in<M: Model + Clone>(
    model: &M,
    param: &str,
    from: f64,
    to: f64,
    x: &[f64],
    opts: &ShootingOptions,
) -> Option<(LimitCycle, usize)> {
    let mut m = model.clone();
    let (mut p0, mut x0) = (from, x.to_vec());
    let mut prev: Option<(f64, Vec<f64>)> = None;
    let mut h = (to - from) / 4.0;
    let mut steps = 0;
    while steps < 200 && h.abs() > 1e-6 * (to - from).abs() {
        let p1 = if (to - p0) / h <= 1.0 + 1e-12 {
            to
        } else {
            p0 + h
        };
        // Secant predictor from the last two cycles.
        let guess: Vec<f64> = match &prev {
            Some((pp, xp)) => x0
                .iter()
                .zip(xp)
                .map(|(a, b)| a + (a - b) * (p1 - p0) / (p0 - pp))
                .collect(),
            None => x0.clone(),
        };
        m.set_parameter(param, p1).ok()?;
        let lc = find_limit_cycle(&m, &Controllers::none(), &guess, opts);
        if lc.status == Status::Converged {
            steps += 1;
            if p1 == to {
                return Some((lc, steps));
            }
            prev = Some((p0, x0));
            (p0, x0) = (p1, lc.state);
            h *= 1.5;
        } else {
            h *= 0.5;
        }
    }
    None
}

/// Find a passive (`u = 0`) period-one cycle of `model` at its current parameters, with
/// no guess (see the module docs).
pub fn search_limit_cycle<M: Model + Clone>(model: &M, opts: &SearchOptions) -> Search {
    let (found, summary, fallback) = grid(model, opts);
    // (cycle, how) for every distinct cycle at the requested parameters.
    let mut all: Vec<(LimitCycle, FoundBy)> = found
        .into_iter()
        .map(|(rank, lc)| {
            let mut g = summary.clone();
            g.converged_from = rank;
            (lc, FoundBy::Grid(g))
        })
        .collect();
    let mut slopes_tried = Vec::new();
    let stable_found = all.iter().any(|(c, _)| c.stable);
    if let (true, false, Some((name, target))) =
        (opts.continuation, stable_found, slope_parameter(model))
    {
        // No stable cycle here: follow the stable cycle of a gentler slope (where
        // walkers walk most easily) to this one.
        for f in [0.8, 0.6, 0.4, 0.25] {
            let p = target * f;
            let mut m = model.clone();
            if target == 0.0 || m.set_parameter(&name, p).is_err() {
                break;
            }
            slopes_tried.push(p);
            let (mut there, mut g, _) = grid(&m, opts);
            // Only a stable cycle there is worth following (the walking gait's branch).
            let Some(best) = (0..there.len())
                .filter(|&i| there[i].1.stable)
                .min_by(|&a, &b| {
                    there[a]
                        .1
                        .spectral_radius
                        .total_cmp(&there[b].1.spectral_radius)
                })
            else {
                continue;
            };
            let (rank, start) = there.swap_remove(best);
            g.converged_from = rank;
            if let Some((cycle, steps)) =
                continue_in(model, &name, p, target, &start.state, &opts.shooting)
            {
                if !all
                    .iter()
                    .any(|(c, _)| inf_dist(&c.state, &cycle.state) < 1e-6)
                {
                    all.push((
                        cycle,
                        FoundBy::Continuation {
                            parameter: name.clone(),
                            from: p,
                            to: target,
                            steps,
                            grid: g,
                        },
                    ));
                }
                break;
            }
        }
    }
    // Report the cycle with the smallest spectral radius: the stable one if any (the
    // gait a passive walker settles on), else the least unstable.
    let Some(pick) = (0..all.len()).min_by(|&a, &b| {
        all[a]
            .0
            .spectral_radius
            .total_cmp(&all[b].0.spectral_radius)
    }) else {
        let found_by = FoundBy::NotFound {
            grid: summary,
            slopes_tried,
        };
        let mut cycle = fallback;
        cycle.message = format!("{found_by}; the closest attempt: {}", cycle.message);
        return Search {
            cycle,
            found_by,
            others: Vec::new(),
        };
    };
    let (cycle, found_by) = all.remove(pick);
    Search {
        cycle,
        found_by,
        others: all.iter().map(|(c, _)| Other::of(c)).collect(),
    }
}

#[cfg(test)]
mod tests;
