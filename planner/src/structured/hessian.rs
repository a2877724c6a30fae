//! The structured exact Hessian of the Lagrangian of the flat
//! transcription, by the same chain as the first derivatives (see the
//! parent module). For a grid sample `y(x)` with row weights
//! `g = Σ_r λ_r ∇_y φ_r`, `W = Σ_r λ_r ∇²_y φ_r`:
//!
//! ```text
//! ∇²_x Σ_r λ_r φ_r(y(x)) = J_yᵀ W J_y + Σ_k g_k ∇²_x y_k,
//! ```
//!
//! and `∇²_x y_k` is sparse in structure: zero in `c × c` (the trajectory is
//! linear in its coefficients); in `a × c` the `(T, t_m, s)`-derivatives of
//! the coefficient jets; in `a × a`
//!
//! ```text
//! Σ_{u,u'} ∂²y/∂u∂u' ∂u/∂a ∂u'/∂aᵀ + ∂y/∂s ∇²s                 u ∈ (T, t_m, s)
//! + Σ_j Σ_u ∂_u p(s; ∂D/∂a_j) (∂u/∂a e_jᵀ + e_j ∂u/∂aᵀ)         node data directions
//! + Σ_l ∂y/∂D_l ∇²D_l                                            (contracted once: Ω_l)
//! ```
//!
//! with `∂²y/∂u∂u'` from one second-order dual in `(T, t_m, s)` per sample.
//! Boundary rows and the node data `D(a)` come from one second-order dual
//! sweep in the 10 boundary variables (once per point).

use super::{D3, NA, data_directions, eps, trajectory_in};
use crate::gait::{self, Gait, Trajectory};
use crate::problem::{GaitProblem, Row};
use crate::sample_rows::{Out, RowFlags, SampleRows};
use crate::seed_basis::SeedTrajectory;
use model_dsl::runtime::Model;
use num_dual::Dual2SVec64;
use solver::EvalError;

/// Second-order dual in the boundary variables.
type H10 = Dual2SVec64<NA>;
/// Second-order dual in `(T, t_m, s)`.
type H3 = Dual2SVec64<3>;
/// Second-order dual in a sample `y … y⁽⁴⁾`.
type H5 = Dual2SVec64<5>;

/// Gradient part.
fn grad<const N: usize>(d: &Dual2SVec64<N>) -> [f64; N] {
    match &d.v1.0 {
        Some(v) => std::array::from_fn(|i| v[i]),
        None => [0.0; N],
    }
}

/// Hessian part.
fn hess<const N: usize>(d: &Dual2SVec64<N>) -> [[f64; N]; N] {
    match &d.v2.0 {
        Some(v) => std::array::from_fn(|i| std::array::from_fn(|j| v[(i, j)])),
        None => [[0.0; N]; N],
    }
}

/// `x` with the boundary variables as second-order directions.
fn lift2(x: &[f64]) -> Vec<H10> {
    x.iter()
        .enumerate()
        .map(|(i, &v)| {
            let d = H10::from_re(v);
            if i < NA { d.derivative(i) } else { d }
        })
        .collect()
}

/// Per point `x`: the trajectory's dual forms.
struct Dirs2 {
    /// Second order in `(T, t_m)` (directions 0, 1; `s` is 2).
    tr: Trajectory<H3>,
    /// First order in `(T, t_m, s)`, for the coefficient jets.
    coef: Trajectory<D3>,
    /// Hermite part with node data `∂D/∂a_j` (seed family), first order in `(T, t_m, s)`.
    data: Vec<(usize, SeedTrajectory<D3>)>,
    /// Hermite part with unit node data `e_l` and `∇²_a D_l` (seed family).
    cardinal: Vec<(SeedTrajectory<f64>, [[f64; NA]; NA])>,
}

impl Dirs2 {
    fn new(basis: &gait::Basis, x: &[f64], lifted: &Gait<H10>) -> Self {
        let nodes = lifted.nodes.map(|d| d.map(|v| v.re));
        let (t, tm) = (x[gait::PERIOD], x[gait::T_MID]);
        let tr = trajectory_in(
            basis,
            x,
            nodes,
            H3::from_re(t).derivative(0),
            H3::from_re(tm).derivative(1),
        );
        let (t3, tm3) = (D3::from_re(t).derivative(0), D3::from_re(tm).derivative(1));
        let coef = trajectory_in(basis, x, nodes, t3, tm3);
        let (mut data, mut cardinal) = (Vec::new(), Vec::new());
        if let Trajectory::Seed(_) = coef {
            data = data_directions(t3, tm3, lifted.nodes.map(|d| d.map(|v| grad(&v))));
            for l in 0..12 {
                let mut unit = [[0.0; 4]; 3];
                unit[l / 4][l % 4] = 1.0;
                let h = hess(&lifted.nodes[l / 4][l % 4]);
                if h.iter().flatten().any(|&v| v != 0.0) {
                    let [a, b, e] = unit;
                    cardinal.push((SeedTrajectory::raw(t, tm, a, b, e, vec![], vec![]), h));
                }
            }
        }
        Self {
            tr,
            coef,
            data,
            cardinal,
        }
    }

    /// Everything the Hessian needs about the sample at `s`.
    fn point(&self, s: &H10) -> Point2 {
        let (sre, ds, d2s) = (s.re, grad(s), hess(s));
        let mut du = [[0.0; NA]; 3];
        du[0][gait::PERIOD] = 1.0;
        du[1][gait::T_MID] = 1.0;
        du[2] = ds;
        let y2 = self.tr.eval(H3::from_re(sre).derivative(2));
        let s3 = D3::from_re(sre).derivative(2);
        let mut cols = vec![[0.0; 5]; NA];
        let mut yu = [[0.0; 3]; 5];
        let mut yuu = [[[0.0; 3]; 3]; 5];
        for k in 0..5 {
            yu[k] = grad(&y2[k]);
            yuu[k] = hess(&y2[k]);
            for (j, col) in cols.iter_mut().enumerate() {
                col[k] = (0..3).map(|u| yu[k][u] * du[u][j]).sum();
            }
        }
        let mut data = Vec::with_capacity(self.data.len());
        for (j, p) in &self.data {
            let pj = p.eval_polynomial(s3);
            for k in 0..5 {
                cols[*j][k] += pj[k].re;
            }
            data.push((*j, pj.map(|v| eps(&v))));
        }
        let jets = self.coef.coefficient_jets(s3);
        cols.extend(jets.iter().map(|b| b.map(|v| v.re)));
        let card = self
            .cardinal
            .iter()
            .map(|(c, _)| c.eval_polynomial(sre))
            .collect();
        Point2 {
            y: std::array::from_fn(|k| y2[k].re),
            cols,
            du,
            d2s,
            yu,
            yuu,
            data,
            jets: jets.iter().map(|b| b.map(|v| eps(&v))).collect(),
            card,
        }
    }
}

/// One sample's derivatives (see [`Dirs2::point`]).
pub(crate) struct Point2 {
    y: [f64; 5],
    /// `∂y/∂x_j` per column `j` (all `n` variables).
    cols: Vec<[f64; 5]>,
    /// `∂u/∂a` for `u = T, t_m, s`.
    du: [[f64; NA]; 3],
    /// `∇²_a s`.
    d2s: [[f64; NA]; NA],
    /// `∂y_k/∂u`.
    yu: [[f64; 3]; 5],
    /// `∂²y_k/∂u∂u'`.
    yuu: [[[f64; 3]; 3]; 5],
    /// `(j, ∂_u p_k(s; ∂D/∂a_j))`.
    data: Vec<(usize, [[f64; 3]; 5])>,
    /// `∂_u B_{k,i}` per coefficient `i`.
    jets: Vec<[[f64; 3]; 5]>,
    /// `p_k(s; e_l)` per cardinal direction.
    card: Vec<[f64; 5]>,
}

/// The dense Hessian being summed (`n × n`, both triangles) and `Ω`.
struct Acc {
    n: usize,
    h: Vec<f64>,
    omega: Vec<f64>,
}

impl Acc {
    fn add(&mut self, i: usize, j: usize, v: f64) {
        self.h[i * self.n + j] += v;
    }

    /// `J_yᵀ W J_y + Σ_k g_k ∇²y_k` of one sample (Ω for the node data part).
    fn sample(&mut self, p: &Point2, g: &[f64; 5], w: &[[f64; 5]; 5]) {
        let n = self.n;
        if w.iter().flatten().any(|&v| v != 0.0) {
            let wj: Vec<[f64; 5]> = p
                .cols
                .iter()
                .map(|c| std::array::from_fn(|k| (0..5).map(|l| w[k][l] * c[l]).sum()))
                .collect();
            for i in 0..n {
                let ci = &p.cols[i];
                let row = &mut self.h[i * n..(i + 1) * n];
                for (r, wc) in row.iter_mut().zip(&wj) {
                    *r += (0..5).map(|k| ci[k] * wc[k]).sum::<f64>();
                }
            }
        }
        let gk = |v: &[[f64; 3]; 5], u: usize| (0..5).map(|k| g[k] * v[k][u]).sum::<f64>();
        // (T, t_m, s) second order, and ∂y/∂s ∇²s.
        let m: [[f64; 3]; 3] = std::array::from_fn(|u| {
            std::array::from_fn(|v| (0..5).map(|k| g[k] * p.yuu[k][u][v]).sum())
        });
        let ys = gk(&p.yu, 2);
        for i in 0..NA {
            for j in 0..NA {
                let mut v = ys * p.d2s[i][j];
                for (u, mu) in m.iter().enumerate() {
                    for (w, muw) in mu.iter().enumerate() {
                        v += muw * p.du[u][i] * p.du[w][j];
                    }
                }
                self.add(i, j, v);
            }
        }
        // Node data directions × (T, t_m, s).
        for (j, d) in &p.data {
            let r: [f64; NA] = std::array::from_fn(|i| (0..3).map(|u| gk(d, u) * p.du[u][i]).sum());
            for (i, ri) in r.iter().enumerate() {
                self.add(i, *j, *ri);
                self.add(*j, i, *ri);
            }
        }
        // Coefficients × (T, t_m, s).
        for (ci, b) in p.jets.iter().enumerate() {
            let r: [f64; NA] = std::array::from_fn(|i| (0..3).map(|u| gk(b, u) * p.du[u][i]).sum());
            for (i, ri) in r.iter().enumerate() {
                self.add(i, NA + ci, *ri);
                self.add(NA + ci, i, *ri);
            }
        }
        for (o, c) in self.omega.iter_mut().zip(&p.card) {
            *o += (0..5).map(|k| g[k] * c[k]).sum::<f64>();
        }
    }

    /// `λ ∇²v` of a value computed in the boundary variables.
    fn direct(&mut self, v: &H10, lambda: f64) {
        if lambda == 0.0 {
            return;
        }
        let h = hess(v);
        for (i, hi) in h.iter().enumerate() {
            for (j, hij) in hi.iter().enumerate() {
                self.add(i, j, lambda * hij);
            }
        }
    }

    /// `Σ_l Ω_l ∇²D_l`.
    fn finish(&mut self, dirs: &Dirs2) {
        for ((_, h), o) in dirs.cardinal.iter().zip(self.omega.clone()) {
            for (i, hi) in h.iter().enumerate() {
                for (j, hij) in hi.iter().enumerate() {
                    self.add(i, j, o * hij);
                }
            }
        }
    }
}

/// The Hessian destination of one constraint evaluation.
struct HessChain<'t> {
    dirs: &'t Dirs2,
    lambda: &'t [f64],
    row: usize,
    acc: Acc,
}

impl Out<H10> for HessChain<'_> {
    type Sample = Point2;
    fn at(&mut self, _tr: &Trajectory<H10>, s: H10) -> Point2 {
        self.dirs.point(&s)
    }
    fn push(&mut self, _row: Row, v: H10, _lo: f64, _hi: f64) {
        self.acc.direct(&v, self.lambda[self.row]);
        self.row += 1;
    }
    fn sample<M: Model>(
        &mut self,
        model: &M,
        flags: &RowFlags,
        kind: SampleRows,
        p: &Point2,
    ) -> Result<(), EvalError> {
        let y: [H5; 5] = std::array::from_fn(|k| H5::from_re(p.y[k]).derivative(k));
        let (mut g, mut w) = ([0.0; 5], [[0.0; 5]; 5]);
        let (lambda, row) = (self.lambda, &mut self.row);
        kind.eval(model, flags, &y, &mut |_, v, _, _| {
            let l = lambda[*row];
            *row += 1;
            let (gv, hv) = (grad(&v), hess(&v));
            for k in 0..5 {
                g[k] += l * gv[k];
                for m in 0..5 {
                    w[k][m] += l * hv[k][m];
                }
            }
        })?;
        self.acc.sample(p, &g, &w);
        Ok(())
    }
    fn skip(&mut self, n: usize) {
        self.row += n;
    }
    fn node(&mut self, v: H10, s: H10, k: usize) {
        let l = self.lambda[self.row];
        self.row += 1;
        self.acc.direct(&v, l);
        // The coefficient columns' dependence on where the node is.
        let p = self.dirs.point(&s);
        for (ci, b) in p.jets.iter().enumerate() {
            for i in 0..NA {
                let r = l * (0..3).map(|u| b[k][u] * p.du[u][i]).sum::<f64>();
                self.acc.add(i, NA + ci, r);
                self.acc.add(NA + ci, i, r);
            }
        }
    }
}

/// The dense Hessian (row-major, symmetric) of
/// `obj_factor · f + Σ_r λ_r g_r` at `x`.
pub(crate) fn hessian<M: Model>(
    p: &GaitProblem<'_, M>,
    x: &[f64],
    obj_factor: f64,
    lambda: &[f64],
) -> Result<Vec<f64>, EvalError> {
    let n = x.len();
    let xa = lift2(x);
    let gait = p.decode(&xa)?;
    let dirs = Dirs2::new(p.basis(), x, &gait);
    let acc = Acc {
        n,
        h: vec![0.0; n * n],
        omega: vec![0.0; dirs.cardinal.len()],
    };
    let mut out = HessChain {
        dirs: &dirs,
        lambda,
        row: 0,
        acc,
    };
    if lambda.iter().any(|&l| l != 0.0) {
        p.emit(&xa, &mut out)?;
        if out.row != lambda.len() {
            return Err(EvalError(format!(
                "{} constraint rows, expected {}",
                out.row,
                lambda.len()
            )));
        }
    }
    let mut acc = out.acc;
    if obj_factor != 0.0 {
        objective(p, &xa, &gait, &dirs, obj_factor, &mut acc)?;
    }
    acc.finish(&dirs);
    Ok(acc.h)
}

/// `σ ∇²f`, `f = factor · Σ_j w_j term(y_j) + extra`.
fn objective<M: Model>(
    p: &GaitProblem<'_, M>,
    xa: &[H10],
    gait: &Gait<H10>,
    dirs: &Dirs2,
    sigma: f64,
    acc: &mut Acc,
) -> Result<(), EvalError> {
    let n = acc.n;
    let (factor, extra) = p.objective_outer(xa, gait);
    let (term, w) = p.objective_terms_at();
    let grid = w.len() - 1;
    let (mut sum, mut dsum) = (0.0, vec![0.0; n]);
    for (j, wj) in w.iter().enumerate() {
        let pt = dirs.point(&H10::from_re(j as f64 / grid as f64));
        let y: [H5; 5] = std::array::from_fn(|k| H5::from_re(pt.y[k]).derivative(k));
        let t = term.eval(p.model(), &y)?;
        let (gt, ht) = (grad(&t), hess(&t));
        sum += t.re * wj;
        for (d, c) in dsum.iter_mut().zip(&pt.cols) {
            *d += wj * (0..5).map(|k| gt[k] * c[k]).sum::<f64>();
        }
        let l = sigma * factor.re * wj;
        let g = gt.map(|v| l * v);
        let hw = ht.map(|r| r.map(|v| l * v));
        acc.sample(&pt, &g, &hw);
    }
    acc.direct(&factor, sigma * sum);
    acc.direct(&extra, sigma);
    let fa = grad(&factor);
    for (i, &fi) in fa.iter().enumerate() {
        for (j, &dj) in dsum.iter().enumerate() {
            acc.add(i, j, sigma * fi * dj);
            acc.add(j, i, sigma * fi * dj);
        }
    }
    Ok(())
}
