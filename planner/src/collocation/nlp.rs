//! The collocation NLP as a [`solver::Nlp`] with block-local exact
//! derivatives.
//!
//! Every row reads the variables of one *block*: `T, t_m` and the points
//! of one location (an interval's two nodes and midpoint, one point, or the
//! two ends). Gradient, Jacobian and Hessian of the Lagrangian come from
//! num-dual sweeps over a block's own variables only (`O(17)` for an
//! interval of a two-link model instead of the whole vector), so the exact
//! Hessian costs about as much as one dense Jacobian of the flat
//! transcription. The objective `∫|u|² dt` is a sum of interval terms and
//! lives in the interval blocks.

use super::layout::{Layout, PERIOD, Scheme, T_MID, T_REV};
use super::settings::{CollocationObjective, CollocationSettings};
use super::table::{self, PointState, RowError, RowSpec, Where};
use model_dsl::runtime::{Model, Scalar};
use num_dual::{Dual64, HyperDual64};
use solver::{EvalError, Nlp};
use std::collections::HashMap;

/// Which location a block covers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Loc {
    /// `T, t_m` only.
    Global,
    /// Interval `k`.
    Interval(usize),
    /// The first and the last point.
    Boundary,
    /// Point `p`.
    Point(usize),
}

/// One block: a location, the points it reads, its table rows.
#[derive(Clone, Debug)]
pub struct Block {
    /// The location.
    pub loc: Loc,
    /// Point indices read (in local order).
    pub points: Vec<usize>,
    /// Global indices of the local variables (`T, t_m`, then each point's block).
    pub vars: Vec<usize>,
    /// Table rows evaluated here (indices into the table).
    pub specs: Vec<usize>,
    /// First NLP row.
    pub row0: usize,
    /// Number of NLP rows.
    pub n_rows: usize,
    /// Whether the block carries an objective term.
    pub objective: bool,
}

/// Which table row and value an NLP row is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RowInfo {
    /// Index into the table.
    pub spec: usize,
    /// The block's location.
    pub loc: Loc,
    /// Value index within the spec's values at that location.
    pub value: usize,
}

/// The NLP of one collocation stage.
pub struct CollocationNlp<'a, M: Model> {
    model: &'a M,
    settings: &'a CollocationSettings,
    layout: Layout,
    table: Vec<RowSpec>,
    stage: usize,
    blocks: Vec<Block>,
    rows: Vec<RowInfo>,
    x0: Vec<f64>,
    bounds: (Vec<f64>, Vec<f64>),
    jac: Vec<(usize, usize)>,
    hess: Vec<(usize, usize)>,
    /// Per block, per local lower-triangle pair (row-major), the Hessian entry.
    hess_map: Vec<Vec<usize>>,
}

fn matches(at: Where, loc: Loc, l: &Layout) -> bool {
    match (at, loc) {
        (Where::Global, Loc::Global) => true,
        (Where::Intervals, Loc::Interval(_)) => true,
        (Where::Boundary, Loc::Boundary) => true,
        (Where::Grid, Loc::Point(_)) => true,
        (Where::Interior, Loc::Point(p)) => p != 0 && p != l.last() && p != l.pass_point(),
        (Where::AfterPass, Loc::Point(p)) => l.in_phase_b(p),
        (Where::Pass, Loc::Point(p)) => p == l.pass_point(),
        (Where::Impact, Loc::Point(p)) => p == l.last(),
        (Where::BeforeReversal, Loc::Point(p)) => l.reversal_point().is_some_and(|r| p <= r),
        (Where::AfterReversal, Loc::Point(p)) => l.reversal_point().is_some_and(|r| p >= r),
        _ => false,
    }
}

impl<'a, M: Model> CollocationNlp<'a, M> {
    /// The NLP of `stage` (rows of later stages get infinite bounds) from `x0`.
    pub fn new(
        model: &'a M,
        settings: &'a CollocationSettings,
        layout: Layout,
        stage: usize,
        x0: Vec<f64>,
        bounds: (Vec<f64>, Vec<f64>),
    ) -> Self {
        let table = table::table(settings, &table::ModelRows::of(model));
        let mut locs = vec![Loc::Global];
        locs.extend((0..layout.intervals).map(Loc::Interval));
        locs.push(Loc::Boundary);
        locs.extend((0..layout.points()).map(Loc::Point));
        let free_step_cot = settings.objective == CollocationObjective::CostOfTransport
            && settings.constraints.free_step;
        let (mut blocks, mut rows) = (Vec::new(), Vec::new());
        let hs = layout.scheme == Scheme::HermiteSimpson;
        for loc in locs {
            let specs: Vec<usize> = (0..table.len())
                .filter(|&i| matches(table[i].at, loc, &layout))
                .collect();
            let objective = matches!(loc, Loc::Interval(_));
            if specs.is_empty() && !objective {
                continue;
            }
            let mut points = match loc {
                Loc::Global => vec![],
                Loc::Interval(k) => {
                    let a = layout.node(k);
                    (a..=a + layout.stride()).collect()
                }
                Loc::Boundary => vec![0, layout.last()],
                Loc::Point(p) => vec![p],
            };
            if objective && free_step_cot && !points.contains(&layout.last()) {
                points.push(layout.last());
            }
            let mut vars = vec![PERIOD, T_MID];
            if layout.reversal > 0 {
                vars.push(T_REV);
            }
            for &p in &points {
                let s = layout.point(p);
                vars.extend(s..s + layout.width());
            }
            let row0 = rows.len();
            for &i in &specs {
                for value in 0..table[i].func.width(layout.dof, hs) {
                    rows.push(RowInfo {
                        spec: i,
                        loc,
                        value,
                    });
                }
            }
            blocks.push(Block {
                loc,
                points,
                vars,
                specs,
                row0,
                n_rows: rows.len() - row0,
                objective,
            });
        }
        let mut jac = Vec::new();
        for b in &blocks {
            for r in b.row0..b.row0 + b.n_rows {
                jac.extend(b.vars.iter().map(|&v| (r, v)));
            }
        }
        let mut index: HashMap<(usize, usize), usize> = HashMap::new();
        let mut hess = Vec::new();
        let mut hess_map = Vec::new();
        for b in &blocks {
            let mut map = Vec::new();
            for a in 0..b.vars.len() {
                for c in 0..=a {
                    let (i, j) = (b.vars[a].max(b.vars[c]), b.vars[a].min(b.vars[c]));
                    let k = *index.entry((i, j)).or_insert_with(|| {
                        hess.push((i, j));
                        hess.len() - 1
                    });
                    map.push(k);
                }
            }
            hess_map.push(map);
        }
        Self {
            model,
            settings,
            layout,
            table,
            stage,
            blocks,
            rows,
            x0,
            bounds,
            jac,
            hess,
            hess_map,
        }
    }

    /// The table the rows come from.
    pub fn table(&self) -> &[RowSpec] {
        &self.table
    }
    /// Which table row each NLP row is.
    pub fn rows(&self) -> &[RowInfo] {
        &self.rows
    }
    /// The blocks.
    pub fn blocks(&self) -> &[Block] {
        &self.blocks
    }
    /// The layout.
    pub fn layout(&self) -> Layout {
        self.layout
    }

    fn point_state<D: Scalar>(
        &self,
        b: &Block,
        local: &[D],
        p: usize,
    ) -> Result<PointState<D>, RowError> {
        let pos = b.points.iter().position(|&q| q == p).unwrap_or(0);
        let n = self.layout.dof;
        let (head, width) = (self.layout.head(), self.layout.width());
        let w = &local[head + pos * width..head + (pos + 1) * width];
        PointState::new(
            self.model,
            w[..n].to_vec(),
            w[n..2 * n].to_vec(),
            w[2 * n..].to_vec(),
        )
    }

    /// Rows and objective term of block `b` at its local variables.
    pub fn eval_block<D: Scalar>(&self, b: &Block, local: &[D]) -> Result<(Vec<D>, D), RowError> {
        let (period, t_mid, t_rev) = self.layout.times(local);
        let mut out = Vec::with_capacity(b.n_rows);
        let mut obj = D::from(0.0);
        let l = &self.layout;
        match b.loc {
            Loc::Global => {
                for &i in &b.specs {
                    out.push(match self.table[i].func {
                        table::Func::MidFraction => t_mid / period,
                        table::Func::ReversalFraction => t_rev / t_mid,
                        f => return Err(RowError(format!("{f:?} is not a global row"))),
                    });
                }
            }
            Loc::Interval(k) => {
                let (h, _) = l.interval(k, period, t_mid, t_rev);
                let a = self.point_state(b, local, l.node(k))?;
                let e = self.point_state(b, local, l.node(k + 1))?;
                let m = match l.scheme {
                    Scheme::HermiteSimpson => Some(self.point_state(b, local, l.node(k) + 1)?),
                    Scheme::Trapezoid => None,
                };
                for &i in &b.specs {
                    match self.table[i].func {
                        table::Func::Defect => table::defects(h, &a, m.as_ref(), &e, &mut out),
                        table::Func::JointLimitBetween(c) => table::between(h, &a, &e, c, &mut out),
                        f => return Err(RowError(format!("{f:?} is not an interval row"))),
                    }
                }
                let u2 = |p: &PointState<D>| p.u.iter().fold(D::from(0.0), |s, &v| s + v * v);
                obj = match &m {
                    Some(m) => h * (u2(&a) + u2(m) * 4.0 + u2(&e)) / 6.0,
                    None => h * (u2(&a) + u2(&e)) * 0.5,
                };
                if self.settings.objective == CollocationObjective::CostOfTransport {
                    let len = match (
                        self.settings.constraints.free_step,
                        self.settings.constraints.step_length,
                    ) {
                        (false, Some(len)) => D::from(len),
                        _ => {
                            let last = self.point_state(b, local, l.last())?;
                            -self.model.swing_foot(&last.q)[0]
                        }
                    };
                    obj /= len;
                }
                if self.settings.input_rate > 0.0 {
                    obj += input_rate(h, &a, m.as_ref(), &e) * self.settings.input_rate;
                }
            }
            Loc::Boundary => {
                let s = self.point_state(b, local, 0)?;
                let e = self.point_state(b, local, l.last())?;
                table::periodic(self.model, &s, &e, &mut out)?;
            }
            Loc::Point(p) => {
                let s = self.point_state(b, local, p)?;
                for &i in &b.specs {
                    self.table[i]
                        .func
                        .eval_point(self.model, self.settings, &s, &mut out)?;
                }
            }
        }
        if out.len() != b.n_rows {
            return Err(RowError(format!(
                "block {:?}: {} values, expected {}",
                b.loc,
                out.len(),
                b.n_rows
            )));
        }
        Ok((out, obj))
    }

    /// Whether every row and the objective term of block `b` is a sum of
    /// functions of one point's variables each (with coefficients of the time
    /// variables only), so that the second derivative in two variables of
    /// different points is zero: the defects (linear in each point's `f`),
    /// `joint_limit_between` (linear in each node's `q, q̇, q̈`), the periodicity
    /// (`z_0 − Δ(z_N)`) and the Simpson objective are; the input-rate term
    /// (`(u_a − u_m)²` couples points) and the cost of transport over a free step
    /// (divided by the last point's step) are not.
    fn point_separable(&self, b: &Block) -> bool {
        match b.loc {
            Loc::Interval(_) => {
                self.settings.input_rate == 0.0
                    && !(self.settings.objective == CollocationObjective::CostOfTransport
                        && self.settings.constraints.free_step)
            }
            Loc::Boundary | Loc::Point(_) | Loc::Global => true,
        }
    }

    fn local<D: Scalar>(b: &Block, x: &[f64]) -> Vec<D> {
        b.vars.iter().map(|&v| D::from(x[v])).collect()
    }
}

/// `∫ |u̇|² dt` over one interval of length `h` of its input polynomial
/// (Hermite–Simpson: the quadratic through `u_k, u_m, u_{k+1}`,
/// `u = u_k + b s + c s²`, `∫₀¹ (b + 2cs)² ds = b² + 2bc + 4c²/3`; trapezoid:
/// the line, `(u_{k+1} − u_k)²`), over `h` (`dt = h ds`, `u̇ = u'(s)/h`).
pub fn input_rate<D: Scalar>(
    h: D,
    a: &PointState<D>,
    m: Option<&PointState<D>>,
    e: &PointState<D>,
) -> D {
    let mut sum = D::from(0.0);
    for i in 0..a.u.len() {
        sum += match m {
            Some(m) => {
                let b = a.u[i] * (-3.0) + m.u[i] * 4.0 - e.u[i];
                let c = (a.u[i] - m.u[i] * 2.0 + e.u[i]) * 2.0;
                b * b + b * c * 2.0 + c * c * (4.0 / 3.0)
            }
            None => (e.u[i] - a.u[i]) * (e.u[i] - a.u[i]),
        };
    }
    sum / h
}

fn err(e: RowError) -> EvalError {
    EvalError(e.0)
}

fn finite(v: f64, what: &str) -> Result<f64, EvalError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(EvalError(format!("{what} is not finite")))
    }
}

impl<M: Model> Nlp for CollocationNlp<'_, M> {
    fn n_vars(&self) -> usize {
        self.layout.n_vars()
    }
    fn n_cons(&self) -> usize {
        self.rows.len()
    }
    fn var_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        self.bounds.clone()
    }
    fn con_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let (mut lo, mut hi) = (Vec::new(), Vec::new());
        for r in &self.rows {
            let spec = &self.table[r.spec];
            let (a, b) = if spec.from_stage <= self.stage {
                table::bounds_of(spec, r.value)
            } else {
                (f64::NEG_INFINITY, f64::INFINITY)
            };
            lo.push(a);
            hi.push(b);
        }
        (lo, hi)
    }
    fn initial_point(&self) -> Vec<f64> {
        self.x0.clone()
    }
    fn eval_f(&self, x: &[f64]) -> Result<f64, EvalError> {
        let mut f = 0.0;
        for b in self.blocks.iter().filter(|b| b.objective) {
            f += self
                .eval_block(b, &Self::local::<f64>(b, x))
                .map_err(err)?
                .1;
        }
        finite(f, "objective")
    }
    fn eval_grad_f(&self, x: &[f64], grad: &mut [f64]) -> Result<(), EvalError> {
        grad.iter_mut().for_each(|g| *g = 0.0);
        for b in self.blocks.iter().filter(|b| b.objective) {
            let mut xd: Vec<Dual64> = Self::local(b, x);
            for j in 0..b.vars.len() {
                xd[j].eps = 1.0;
                let (_, o) = self.eval_block(b, &xd).map_err(err)?;
                xd[j].eps = 0.0;
                grad[b.vars[j]] += finite(o.eps, "objective gradient")?;
            }
        }
        Ok(())
    }
    fn eval_g(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        for b in &self.blocks {
            let (v, _) = self.eval_block(b, &Self::local::<f64>(b, x)).map_err(err)?;
            for (k, val) in v.into_iter().enumerate() {
                g[b.row0 + k] = finite(val, "constraint")?;
            }
        }
        Ok(())
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        self.jac.clone()
    }
    fn eval_jac_g(&self, x: &[f64], values: &mut [f64]) -> Result<(), EvalError> {
        let mut at = 0;
        for b in &self.blocks {
            let nv = b.vars.len();
            let mut xd: Vec<Dual64> = Self::local(b, x);
            for j in 0..nv {
                xd[j].eps = 1.0;
                let (v, _) = self.eval_block(b, &xd).map_err(err)?;
                xd[j].eps = 0.0;
                for (r, val) in v.iter().enumerate() {
                    values[at + r * nv + j] = finite(val.eps, "constraint Jacobian")?;
                }
            }
            at += b.n_rows * nv;
        }
        Ok(())
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        self.hess.clone()
    }
    fn eval_hess_lag(
        &self,
        x: &[f64],
        obj_factor: f64,
        lambda: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        values.iter_mut().for_each(|v| *v = 0.0);
        for (b, map) in self.blocks.iter().zip(&self.hess_map) {
            let lam = &lambda[b.row0..b.row0 + b.n_rows];
            let use_obj = b.objective && obj_factor != 0.0;
            if !use_obj && lam.iter().all(|&l| l == 0.0) {
                continue;
            }
            let mut xd: Vec<HyperDual64> = Self::local(b, x);
            let separable = self.point_separable(b);
            let (head, width) = (self.layout.head(), self.layout.width());
            let point_of = |a: usize| (a >= head).then(|| (a - head) / width);
            let mut k = 0;
            for a in 0..b.vars.len() {
                for c in 0..=a {
                    // Two variables of different points: a structural zero of a
                    // point-separable block (see `point_separable`); skip its
                    // evaluation (the entry stays 0).
                    if separable
                        && let (Some(pa), Some(pc)) = (point_of(a), point_of(c))
                        && pa != pc
                    {
                        k += 1;
                        continue;
                    }
                    xd[a].eps1 = 1.0;
                    xd[c].eps2 = 1.0;
                    let (v, o) = self.eval_block(b, &xd).map_err(err)?;
                    xd[a].eps1 = 0.0;
                    xd[c].eps2 = 0.0;
                    let mut h: f64 = v.iter().zip(lam).map(|(g, l)| l * g.eps1eps2).sum();
                    if use_obj {
                        h += obj_factor * o.eps1eps2;
                    }
                    values[map[k]] += finite(h, "Hessian of the Lagrangian")?;
                    k += 1;
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collocation::plan;

    /// Jacobian and Hessian of the block-local sweeps against central
    /// differences of the values (and of the Lagrangian's gradient), with
    /// and without the swing reversal's third time variable.
    #[test]
    fn block_derivatives_match_finite_differences() {
        derivatives_match(false);
        derivatives_match(true);
    }

    /// The Hessian's skipped cross-point pairs (`point_separable`) on a five-link
    /// model with joint limits (the `joint_limit_between` rows), and the
    /// non-separable objectives (input rate, cost of transport over a free step),
    /// against differences of the gradient.
    #[test]
    fn block_hessians_of_separable_and_coupled_blocks_match_differences() {
        let mut s = CollocationSettings {
            intervals: 2,
            ..CollocationSettings::default()
        };
        derivatives_match_on(models::KneedBiped::default(), s.clone(), false);
        s.intervals = 4;
        s.input_rate = 0.3;
        derivatives_match_on(models::Compass::default(), s.clone(), false);
        s.input_rate = 0.0;
        s.objective = CollocationObjective::CostOfTransport;
        s.constraints.free_step = true;
        derivatives_match_on(models::Compass::default(), s, false);
    }

    fn derivatives_match(reversal: bool) {
        let mut s = CollocationSettings {
            intervals: 4,
            ..CollocationSettings::default()
        };
        s.constraints.friction = Some(0.8);
        derivatives_match_on(models::Compass::default(), s, reversal);
    }

    fn derivatives_match_on<M: Model>(m: M, mut s: CollocationSettings, reversal: bool) {
        s.constraints.swing_reversal = reversal;
        let s = plan::resolve(&m, &s);
        let (x0, period) = plan::start(&m, &s).unwrap();
        let l = plan::layout(&m, &s);
        let bounds = plan::var_bounds(&l, &s, period);
        // A generic point: the guess plus a deterministic perturbation.
        let x: Vec<f64> = x0
            .iter()
            .enumerate()
            .map(|(i, v)| v + 0.01 * ((i as f64) * 0.7).sin())
            .collect();
        let nlp = CollocationNlp::new(&m, &s, l, 1, x.clone(), bounds);
        let (n, mc) = (nlp.n_vars(), nlp.n_cons());
        if reversal {
            // t_r is a variable and the swing rows are there.
            assert_eq!(n, l.n_vars());
            assert_eq!(l.head(), 3);
            assert!(
                nlp.rows()
                    .iter()
                    .any(|r| nlp.table()[r.spec].name == "swing_back")
            );
        }
        let jac_s = nlp.jacobian_structure();
        let mut jv = vec![0.0; jac_s.len()];
        nlp.eval_jac_g(&x, &mut jv).unwrap();
        let mut dense = vec![0.0; mc * n];
        for (&(r, c), v) in jac_s.iter().zip(&jv) {
            dense[r * n + c] += v;
        }
        let e = 1e-6;
        let g_at = |x: &[f64]| {
            let mut g = vec![0.0; mc];
            nlp.eval_g(x, &mut g).unwrap();
            g
        };
        let mut worst: f64 = 0.0;
        for c in 0..n {
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[c] += e;
            xm[c] -= e;
            let (gp, gm) = (g_at(&xp), g_at(&xm));
            for r in 0..mc {
                let fd = (gp[r] - gm[r]) / (2.0 * e);
                worst = worst.max((fd - dense[r * n + c]).abs() / (1.0 + fd.abs()));
            }
        }
        assert!(worst < 1e-6, "Jacobian vs central differences: {worst:e}");
        // Hessian of L = 0.7 f + λᵀg against differences of ∇L.
        let lambda: Vec<f64> = (0..mc).map(|i| ((i as f64) * 1.3).cos()).collect();
        let grad_l = |x: &[f64]| {
            let mut gf = vec![0.0; n];
            nlp.eval_grad_f(x, &mut gf).unwrap();
            let mut jv = vec![0.0; jac_s.len()];
            nlp.eval_jac_g(x, &mut jv).unwrap();
            let mut out: Vec<f64> = gf.iter().map(|v| 0.7 * v).collect();
            for (&(r, c), v) in jac_s.iter().zip(&jv) {
                out[c] += lambda[r] * v;
            }
            out
        };
        let hs = nlp.hessian_structure();
        let mut hv = vec![0.0; hs.len()];
        nlp.eval_hess_lag(&x, 0.7, &lambda, &mut hv).unwrap();
        let mut h = vec![0.0; n * n];
        for (&(i, j), v) in hs.iter().zip(&hv) {
            h[i * n + j] += v;
            if i != j {
                h[j * n + i] += v;
            }
        }
        let mut worst: f64 = 0.0;
        for c in 0..n {
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[c] += e;
            xm[c] -= e;
            let (gp, gm) = (grad_l(&xp), grad_l(&xm));
            for r in 0..n {
                let fd = (gp[r] - gm[r]) / (2.0 * e);
                worst = worst.max((fd - h[r * n + c]).abs() / (1.0 + fd.abs()));
            }
        }
        assert!(
            worst < 1e-5,
            "Hessian vs differences of the gradient: {worst:e}"
        );
    }
}
