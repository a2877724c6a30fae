//! The flat transcription's decision vector and its map onto the points of a
//! collocation grid.
//!
//! `x = [T, t_m, c_1, …, c_r]`: the period, the feet-passing time and the
//! coefficients of one clamped quintic B-spline ([`SplineBasis`], `C⁴`) per
//! component of the flat output `y = (y1, y_k …)` on normalised time `s = t/T`.
//! At a point of a Hermite–Simpson [`Layout`] (time `t_p(T, t_m)`) the splines give
//! `y1 … y1⁽⁴⁾` and `y_k, ẏ_k, ÿ_k`; the model's flat inverse
//! ([`model_dsl::runtime::flat_class`]) gives `(q, q̇, q̈, u)` exactly, so the
//! dynamics hold at every `t` by construction. The point block `(q, q̇, u)` is what a
//! collocation vector holds there: the collocation table's rows evaluate on it
//! unchanged, and a finer layout gives the verification's grid.

use crate::bspline::SplineBasis;
use crate::collocation::layout::{Layout, PERIOD, T_MID};
use model_dsl::runtime::flat_class::{self, FlatJet};
use model_dsl::runtime::{FlatClassOutput, Model, ModelError, Scalar};
use num_dual::Dual64;

/// Sizes of the flat decision vector.
#[derive(Clone, Debug, PartialEq)]
pub struct FlatVars {
    /// The spline basis of every component.
    pub basis: SplineBasis,
    /// Which coordinates the flat output is made of.
    pub output: FlatClassOutput,
    /// Per component, the scale of its coefficients: a component's spline is
    /// `scale × x[its coefficients]`. `y1`'s is `|∂φ/∂q_j|` (the pair coordinate
    /// moves by `1/|∂φ/∂q_j|` per unit of `y1`: 62 for torso_counterweight), so a
    /// unit step of any variable moves the coordinates by about one radian.
    pub scale: Vec<f64>,
}

impl FlatVars {
    /// Coefficients per component.
    pub fn per_component(&self) -> usize {
        self.basis.len()
    }
    /// Number of decision variables: `T, t_m` and every component's coefficients.
    pub fn n_vars(&self) -> usize {
        2 + self.output.components() * self.per_component()
    }
    /// First coefficient of component `c`.
    pub fn component(&self, c: usize) -> usize {
        2 + c * self.per_component()
    }
}

/// One point's block `(q, q̇, u)` and its derivatives: `d[i]` is the block's
/// derivative with respect to `x[vars[i]]`.
#[derive(Clone, Debug)]
pub struct PointMap {
    /// `(q, q̇, u)` at the point.
    pub block: Vec<f64>,
    /// The variables the block depends on.
    pub vars: Vec<usize>,
    /// `∂block/∂x[vars[i]]`.
    pub d: Vec<Vec<f64>>,
}

/// `(q, q̇, u)` at normalised time `s` from the components' coefficients, in `D`.
fn block_at<M: Model, D: Scalar>(
    model: &M,
    fv: &FlatVars,
    period: D,
    s: D,
    x: &[D],
    start: &[f64],
) -> Result<(Vec<D>, Vec<D>), ModelError> {
    let k = fv.per_component();
    let jet_of = |c: usize| {
        let c0 = fv.component(c);
        let coef: Vec<D> = x[c0..c0 + k].iter().map(|v| *v * fv.scale[c]).collect();
        crate::jet::to_time(fv.basis.eval(&coef, s), period)
    };
    let y1 = jet_of(0);
    let others = (1..fv.output.components())
        .map(|c| {
            let j = jet_of(c);
            [j[0], j[1], j[2]]
        })
        .collect();
    let p = flat_class::inverse(model, &FlatJet { y1, others }, start)?;
    let mut block = p.q.clone();
    block.extend(&p.dq);
    block.extend(&p.u);
    Ok((block, p.q))
}

/// The normalised time of point `p` of `layout` (no swing reversal).
fn s_of<D: Scalar>(layout: &Layout, p: usize, period: D, t_mid: D) -> D {
    layout.time(p, period, t_mid, D::from(0.0)) / period
}

/// The blocks of every point of `layout` at `x` (the Newton starts: `starts[p]`,
/// updated to the configurations found), without derivatives.
pub fn blocks<M: Model>(
    model: &M,
    fv: &FlatVars,
    layout: &Layout,
    x: &[f64],
    starts: &mut [Vec<f64>],
) -> Result<Vec<Vec<f64>>, ModelError> {
    let (period, t_mid) = (x[PERIOD], x[T_MID]);
    let mut out = Vec::with_capacity(layout.points());
    for p in 0..layout.points() {
        let s = s_of(layout, p, period, t_mid);
        let start = if p > 0 && starts[p].is_empty() {
            starts[p - 1].clone()
        } else {
            starts[p].clone()
        };
        let (b, q) = block_at(model, fv, period, s, x, &start)?;
        starts[p] = q;
        out.push(b);
    }
    Ok(out)
}

/// The blocks with their derivatives (forward mode: one dual sweep per variable the
/// point depends on: `T`, `t_m` and the six coefficients per component whose
/// basis functions are non-zero there).
pub fn point_maps<M: Model>(
    model: &M,
    fv: &FlatVars,
    layout: &Layout,
    x: &[f64],
    starts: &mut [Vec<f64>],
) -> Result<Vec<PointMap>, ModelError> {
    let values = blocks(model, fv, layout, x, starts)?;
    let (period, t_mid) = (x[PERIOD], x[T_MID]);
    let mut out = Vec::with_capacity(values.len());
    for (p, block) in values.into_iter().enumerate() {
        let s = s_of(layout, p, period, t_mid);
        let first = fv.basis.local(s).first;
        let mut vars = vec![PERIOD, T_MID];
        for c in 0..fv.output.components() {
            vars.extend((0..=crate::bspline::DEGREE).map(|j| fv.component(c) + first + j));
        }
        let mut xd: Vec<Dual64> = x.iter().map(|&v| Dual64::from(v)).collect();
        let mut d = Vec::with_capacity(vars.len());
        for &v in &vars {
            xd[v].eps = 1.0;
            let s = s_of(layout, p, xd[PERIOD], xd[T_MID]);
            // Started at the root just found: Newton converges at once.
            let (b, _) = block_at(model, fv, xd[PERIOD], s, &xd, &starts[p])?;
            xd[v].eps = 0.0;
            d.push(b.iter().map(|v| v.eps).collect());
        }
        out.push(PointMap { block, vars, d });
    }
    Ok(out)
}

/// The collocation vector of `layout` that holds the flat trajectory's blocks.
pub fn collocation_vector(layout: &Layout, x: &[f64], blocks: &[Vec<f64>]) -> Vec<f64> {
    let mut z = vec![0.0; layout.n_vars()];
    z[PERIOD] = x[PERIOD];
    z[T_MID] = x[T_MID];
    for (p, b) in blocks.iter().enumerate() {
        let w = layout.point(p);
        z[w..w + b.len()].copy_from_slice(b);
    }
    z
}
