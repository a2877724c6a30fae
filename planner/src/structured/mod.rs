//! Structured exact first derivatives of the flat transcription's NLP.
//!
//! Every grid row of [`GaitProblem`] is a function `φ(y(s))` of one sample
//! `y = (y, ẏ, ÿ, y⁽³⁾, y⁽⁴⁾)` of the flat output (`sample_rows.rs`), and
//! both trajectory families are linear in their coefficients `c` and in
//! their node data `D` (the seed family's Hermite part):
//! `y(s) = S_T[p(s; s_m, D) + Σ_i c_i B_i(s; s_m)]`, `S_T` the scaling
//! `dᵏ/dsᵏ → dᵏ/dtᵏ`. The first [`gait::FOURIER`] variables `a` (`T`,
//! `t_m`, the boundary states, `s_r`) enter only through `T`, `t_m`, the
//! sample's position `s(a)` (the swing grid moves with `s_r`, the
//! height grid with `s_m`) and `D(a)` (impact map and flat derivatives of
//! the boundary states). So, by the chain rule,
//!
//! ```text
//! ∂y/∂a_j   = ∂y/∂T δ_jT + ∂y/∂t_m δ_jt + ∂y/∂s ∂s/∂a_j + p(s; ∂D/∂a_j)
//! ∂y/∂c_i   = S_T B_i(s)                        (`coefficient_jets`)
//! ∂row/∂x   = ∇_y φ · ∂y/∂x                     (∇_y φ: a 5-direction dual of φ)
//! ```
//!
//! with `∂y/∂(T, t_m, s)` from one 3-direction dual evaluation of the
//! trajectory and `p(s; ∂D/∂a_j)` from the Hermite part alone. Rows that
//! are not grid rows come out of a 10-direction dual sweep of the boundary
//! quantities (impact map, node data: cheap, once per point); node rows
//! `y⁽ᵏ⁾(s) − data` get `B_i(s)` as their `c`-columns. The objective,
//! `factor(a) · Σ_j w_j term(y(s_j)) + extra(a)`, is chained the same way.
//! The Hessian of the Lagrangian follows the same chain one order higher
//! (`hessian.rs`). Results equal [`AutoDiff`]'s up to rounding
//! (`tests/integration/structured.rs`).

use crate::gait::{self, Gait, Trajectory};
use crate::problem::{GaitProblem, Row};
use crate::sample_rows::{Out, RowFlags, SampleRows};
use crate::seed_basis::SeedTrajectory;
use model_dsl::runtime::{Model, Scalar};
use num_dual::DualSVec64;
use solver::{AutoDiff, EvalError, Nlp, finite};

mod hessian;

/// Number of non-coefficient variables (the boundary sweep's directions).
const NA: usize = gait::FOURIER;
/// The boundary variables' dual.
type Da = DualSVec64<NA>;
/// The trajectory's dual in `(T, t_m, s)`.
type D3 = DualSVec64<3>;
/// A flat-output sample's dual (5 directions).
type Dy = DualSVec64<5>;

/// The derivative part of a vector dual.
fn eps<const N: usize>(d: &DualSVec64<N>) -> [f64; N] {
    match &d.eps.0 {
        Some(v) => std::array::from_fn(|i| v[i]),
        None => [0.0; N],
    }
}

/// `x` with the first [`NA`] variables as the directions of [`Da`].
fn lift(x: &[f64]) -> Vec<Da> {
    x.iter()
        .enumerate()
        .map(|(i, &v)| {
            let d = Da::from_re(v);
            if i < NA { d.derivative(i) } else { d }
        })
        .collect()
}

/// One sample with its derivatives in the decision variables.
pub(crate) struct Point {
    /// `y … y⁽⁴⁾`.
    y: [f64; 5],
    /// `∂y_k/∂a_j`.
    ya: [[f64; NA]; 5],
    /// `∂y_k/∂c_i` (one entry per coefficient).
    jets: Vec<[f64; 5]>,
}

/// What the trajectory's derivatives are built from, once per point `x`.
struct Directions {
    /// The trajectory in `f64` (values, coefficient jets).
    traj: Trajectory<f64>,
    /// The trajectory with `T`, `t_m` as dual directions 0, 1 (the sample
    /// position is direction 2).
    tr3: Trajectory<D3>,
    /// The seed family's Hermite part with node data `∂D/∂a_j`, for each
    /// `a_j` the node data depend on.
    data: Vec<(usize, SeedTrajectory<f64>)>,
}

/// The trajectory of `x` in the scalar `D`, with `T` and `t_m` given (the
/// caller seeds their directions) and node data and coefficients constant.
fn trajectory_in<D: Scalar>(
    basis: &gait::Basis,
    x: &[f64],
    nodes: [[f64; 4]; 3],
    t: D,
    tm: D,
) -> Trajectory<D> {
    let c: Vec<D> = x[NA..].iter().map(|&v| D::from(v)).collect();
    Trajectory::new(basis, t, tm, nodes.map(|d| d.map(D::from)), &c)
}

/// The seed family's Hermite part with node data `∂D/∂a_j` (from `d`, the
/// node data's derivatives in the boundary variables), for each `a_j` the
/// node data depend on; `T`, `t_m` in the scalar `D`.
fn data_directions<D: Scalar>(
    t: D,
    tm: D,
    d: [[[f64; NA]; 4]; 3],
) -> Vec<(usize, SeedTrajectory<D>)> {
    (0..NA)
        .filter_map(|j| {
            let dj = d.map(|n| n.map(|e| e[j]));
            dj.iter().flatten().any(|&v| v != 0.0).then(|| {
                let [a, b, e] = dj.map(|n| n.map(D::from));
                (j, SeedTrajectory::raw(t, tm, a, b, e, vec![], vec![]))
            })
        })
        .collect()
}

impl Directions {
    fn new(basis: &gait::Basis, x: &[f64], lifted: &Gait<Da>) -> Self {
        let nodes = lifted.nodes.map(|d| d.map(|v| v.re));
        let (t, tm) = (x[gait::PERIOD], x[gait::T_MID]);
        let traj = trajectory_in(basis, x, nodes, t, tm);
        let (t3, tm3) = (D3::from_re(t).derivative(0), D3::from_re(tm).derivative(1));
        let tr3 = trajectory_in(basis, x, nodes, t3, tm3);
        let data = match traj {
            Trajectory::Seed(_) => data_directions(t, tm, lifted.nodes.map(|d| d.map(|v| eps(&v)))),
            Trajectory::Spline(_) => Vec::new(),
        };
        Self { traj, tr3, data }
    }

    /// The sample at `s` (its `a`-derivatives say how the sample moves).
    fn point(&self, s: &Da) -> Point {
        let y3 = self.tr3.eval(D3::from_re(s.re).derivative(2));
        let ds = eps(s);
        let mut ya = [[0.0; NA]; 5];
        let mut y = [0.0; 5];
        for k in 0..5 {
            let [dt, dtm, dss] = eps(&y3[k]);
            y[k] = y3[k].re;
            for (j, v) in ya[k].iter_mut().enumerate() {
                *v = dss * ds[j];
            }
            ya[k][gait::PERIOD] += dt;
            ya[k][gait::T_MID] += dtm;
        }
        for (j, p) in &self.data {
            let yp = p.eval_polynomial(s.re);
            for k in 0..5 {
                ya[k][*j] += yp[k];
            }
        }
        Point {
            y,
            ya,
            jets: self.traj.coefficient_jets(s.re),
        }
    }
}

/// `Σ_k d_k (∂y_k/∂a, ∂y_k/∂c)`: one row of `∂/∂x` from `∇_y`.
fn chain(d: &[f64; 5], p: &Point, out: &mut Vec<f64>) {
    out.extend((0..NA).map(|j| (0..5).map(|k| d[k] * p.ya[k][j]).sum::<f64>()));
    out.extend(
        p.jets
            .iter()
            .map(|b| (0..5).map(|k| d[k] * b[k]).sum::<f64>()),
    );
}

/// The sample as a 5-direction dual.
fn seeded(p: &Point) -> [Dy; 5] {
    std::array::from_fn(|k| Dy::from_re(p.y[k]).derivative(k))
}

/// The chained destination: row values and dense Jacobian rows.
struct Chain<'t> {
    dirs: &'t Directions,
    nc: usize,
    values: Vec<f64>,
    /// Row-major, `n` entries per row.
    jac: Vec<f64>,
}

impl Out<Da> for Chain<'_> {
    type Sample = Point;
    fn at(&mut self, _tr: &Trajectory<Da>, s: Da) -> Point {
        self.dirs.point(&s)
    }
    fn push(&mut self, _row: Row, v: Da, _lo: f64, _hi: f64) {
        self.values.push(v.re);
        self.jac.extend(eps(&v));
        self.jac.extend(std::iter::repeat_n(0.0, self.nc));
    }
    fn sample<M: Model>(
        &mut self,
        model: &M,
        flags: &RowFlags,
        kind: SampleRows,
        p: &Point,
    ) -> Result<(), EvalError> {
        let (values, jac) = (&mut self.values, &mut self.jac);
        kind.eval(model, flags, &seeded(p), &mut |_, v, _, _| {
            values.push(v.re);
            chain(&eps(&v), p, jac);
        })
    }
    fn skip(&mut self, n: usize) {
        self.values.extend(std::iter::repeat_n(0.0, n));
        self.jac
            .extend(std::iter::repeat_n(0.0, n * (NA + self.nc)));
    }
    fn node(&mut self, v: Da, s: Da, k: usize) {
        self.values.push(v.re);
        self.jac.extend(eps(&v));
        let jets = self.dirs.traj.coefficient_jets(s.re);
        self.jac.extend(jets.iter().map(|b| b[k]));
    }
}

/// The gait NLP with structured exact derivatives (values: [`AutoDiff`]'s `f64` path).
pub struct StructuredGait<'a, M: Model> {
    ad: AutoDiff<GaitProblem<'a, M>>,
}

impl<'a, M: Model + Sync> StructuredGait<'a, M> {
    /// Wrap `problem`.
    pub fn new(problem: GaitProblem<'a, M>) -> Self {
        Self {
            ad: AutoDiff::new(problem),
        }
    }

    /// The wrapped problem.
    pub fn problem(&self) -> &GaitProblem<'a, M> {
        self.ad.problem()
    }

    /// Values and the dense Jacobian (row-major) of the constraints at `x`.
    pub fn constraint_jacobian(&self, x: &[f64]) -> Result<(Vec<f64>, Vec<f64>), EvalError> {
        let p = self.problem();
        let xa = lift(x);
        let dirs = Directions::new(p.basis(), x, &p.decode(&xa)?);
        let m = p.rows().len();
        let mut out = Chain {
            dirs: &dirs,
            nc: x.len() - NA,
            values: Vec::with_capacity(m),
            jac: Vec::with_capacity(m * x.len()),
        };
        p.emit(&xa, &mut out)?;
        if out.values.len() != m {
            return Err(EvalError(format!(
                "{} constraint rows, expected {m}",
                out.values.len()
            )));
        }
        Ok((out.values, out.jac))
    }

    /// The dense Hessian (row-major, both triangles) of
    /// `obj_factor · f + Σ_r λ_r g_r` at `x`.
    pub fn lagrangian_hessian(
        &self,
        x: &[f64],
        obj_factor: f64,
        lambda: &[f64],
    ) -> Result<Vec<f64>, EvalError> {
        hessian::hessian(self.problem(), x, obj_factor, lambda)
    }

    /// Objective value and gradient at `x`.
    pub fn objective_gradient(&self, x: &[f64]) -> Result<(f64, Vec<f64>), EvalError> {
        let p = self.problem();
        let xa = lift(x);
        let gait = p.decode(&xa)?;
        let dirs = Directions::new(p.basis(), x, &gait);
        let (term, w) = p.objective_terms_at();
        let n = w.len() - 1;
        let (mut acc, mut grad) = (0.0, vec![0.0; x.len()]);
        let mut row = Vec::with_capacity(x.len());
        for (j, wj) in w.iter().enumerate() {
            let pt = dirs.point(&Da::from_re(j as f64 / n as f64));
            let t = term.eval(p.model(), &seeded(&pt))?;
            acc += t.re * wj;
            row.clear();
            chain(&eps(&t), &pt, &mut row);
            grad.iter_mut().zip(&row).for_each(|(g, r)| *g += r * wj);
        }
        let (factor, extra) = p.objective_outer(&xa, &gait);
        let (fa, ea) = (eps(&factor), eps(&extra));
        for (i, g) in grad.iter_mut().enumerate() {
            *g *= factor.re;
            if i < NA {
                *g += acc * fa[i] + ea[i];
            }
        }
        Ok((factor.re * acc + extra.re, grad))
    }
}

impl<M: Model + Sync> Nlp for StructuredGait<'_, M> {
    fn n_vars(&self) -> usize {
        self.ad.n_vars()
    }
    fn n_cons(&self) -> usize {
        self.ad.n_cons()
    }
    fn var_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        self.ad.var_bounds()
    }
    fn con_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        self.ad.con_bounds()
    }
    fn initial_point(&self) -> Vec<f64> {
        self.ad.initial_point()
    }
    fn eval_f(&self, x: &[f64]) -> Result<f64, EvalError> {
        self.ad.eval_f(x)
    }
    fn eval_grad_f(&self, x: &[f64], grad: &mut [f64]) -> Result<(), EvalError> {
        let (_, g) = self.objective_gradient(x)?;
        finite(&g, "objective gradient")?;
        grad.copy_from_slice(&g);
        Ok(())
    }
    fn eval_g(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        self.ad.eval_g(x, g)
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        let (m, n) = (self.n_cons(), self.n_vars());
        (0..m).flat_map(|i| (0..n).map(move |j| (i, j))).collect()
    }
    fn eval_jac_g(&self, x: &[f64], values: &mut [f64]) -> Result<(), EvalError> {
        let (_, jac) = self.constraint_jacobian(x)?;
        finite(&jac, "constraint Jacobian")?;
        values.copy_from_slice(&jac);
        Ok(())
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        solver::dense_lower(self.n_vars())
    }
    fn eval_hess_lag(
        &self,
        x: &[f64],
        obj_factor: f64,
        lambda: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        let h = self.lagrangian_hessian(x, obj_factor, lambda)?;
        finite(&h, "Hessian of the Lagrangian")?;
        let n = x.len();
        for (v, (i, j)) in values.iter_mut().zip(solver::dense_lower(n)) {
            *v = h[i * n + j];
        }
        Ok(())
    }
}
