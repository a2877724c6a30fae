//! The flat NLP: the collocation table's rows composed with the flat map.
//!
//! `g(x) = g_c(z(x))` and `f(x) = f_c(z(x))`, with `z(x)` the collocation vector
//! the flat trajectory gives on a Hermite–Simpson layout ([`super::map`]) and
//! `g_c`, `f_c` the rows and objective of [`CollocationNlp`] on that layout
//! (one table, stated once). The defect rows are dropped: the dynamics hold
//! exactly along the flat trajectory, not only to the scheme's order.
//! The Jacobian is the chain rule `∂g_c/∂z · ∂z/∂x` (both exact: num-dual);
//! the Hessian is the collocation Lagrangian's exact one carried through that
//! Jacobian (the flat map's own curvature left out).

use super::map::{self, FlatVars, PointMap};
use crate::collocation::layout::{Layout, PERIOD, T_MID};
use crate::collocation::nlp::CollocationNlp;
use crate::collocation::settings::CollocationSettings;
use crate::collocation::table::Func;
use model_dsl::runtime::Model;
use solver::{EvalError, Nlp};
use std::sync::Mutex;

/// The flat NLP of one stage.
pub struct FlatNlp<'a, M: Model> {
    model: &'a M,
    vars: FlatVars,
    layout: Layout,
    inner: CollocationNlp<'a, M>,
    /// Inner rows kept (every row but the defects), in order.
    keep: Vec<usize>,
    x0: Vec<f64>,
    bounds: (Vec<f64>, Vec<f64>),
    /// The Newton starts and the last point's evaluation.
    state: Mutex<State>,
    /// The inner Jacobian's pattern.
    inner_jac: Vec<(usize, usize)>,
}

/// The flat inverse's Newton starts per point (the last configurations found)
/// and the evaluation at the last `x`.
struct State {
    starts: Vec<Vec<f64>>,
    x: Vec<f64>,
    blocks: Option<Vec<Vec<f64>>>,
    maps: Option<Vec<PointMap>>,
}

impl State {
    /// Forget the cached evaluation unless it is of `x`.
    fn at(&mut self, x: &[f64]) {
        if self.x != x {
            self.x = x.to_vec();
            self.blocks = None;
            self.maps = None;
        }
    }
}

fn err(e: impl std::fmt::Display) -> EvalError {
    EvalError(e.to_string())
}

impl<'a, M: Model> FlatNlp<'a, M> {
    /// The NLP of `stage` on `layout`'s points, from `x0` with `starts` the
    /// configurations of `x0`'s points (the flat inverse's Newton starts).
    #[allow(clippy::too_many_arguments)] // the stage's whole context, once
    pub fn new(
        model: &'a M,
        settings: &'a CollocationSettings,
        vars: FlatVars,
        layout: Layout,
        stage: usize,
        x0: Vec<f64>,
        bounds: (Vec<f64>, Vec<f64>),
        starts: Vec<Vec<f64>>,
    ) -> Self {
        let nz = layout.n_vars();
        let inf = (vec![f64::NEG_INFINITY; nz], vec![f64::INFINITY; nz]);
        let inner = CollocationNlp::new(model, settings, layout, stage, vec![0.0; nz], inf);
        let keep = (0..inner.n_cons())
            .filter(|&r| inner.table()[inner.rows()[r].spec].func != Func::Defect)
            .collect();
        let inner_jac = inner.jacobian_structure();
        Self {
            model,
            vars,
            layout,
            inner,
            keep,
            x0,
            bounds,
            state: Mutex::new(State {
                starts,
                x: Vec::new(),
                blocks: None,
                maps: None,
            }),
            inner_jac,
        }
    }

    /// The collocation vector of `x` on this NLP's layout.
    pub fn collocation_vector(&self, x: &[f64]) -> Result<Vec<f64>, EvalError> {
        let b = self.blocks(x)?;
        Ok(map::collocation_vector(&self.layout, x, &b))
    }

    /// The point blocks at `x` (from the cache when `x` was the last point).
    fn blocks(&self, x: &[f64]) -> Result<Vec<Vec<f64>>, EvalError> {
        let mut st = self.state.lock().map_err(err)?;
        st.at(x);
        if let Some(m) = &st.maps {
            return Ok(m.iter().map(|m| m.block.clone()).collect());
        }
        if st.blocks.is_none() {
            let State { starts, .. } = &mut *st;
            let b = map::blocks(self.model, &self.vars, &self.layout, x, starts).map_err(err)?;
            st.blocks = Some(b);
        }
        Ok(st.blocks.clone().unwrap_or_default())
    }

    /// The point maps at `x`, computed once per point: the solver asks for the
    /// gradient, the Jacobian and the Hessian at the same `x`.
    fn maps(&self, x: &[f64]) -> Result<Vec<PointMap>, EvalError> {
        let mut st = self.state.lock().map_err(err)?;
        st.at(x);
        if st.maps.is_none() {
            let State { starts, .. } = &mut *st;
            let m =
                map::point_maps(self.model, &self.vars, &self.layout, x, starts).map_err(err)?;
            st.maps = Some(m);
        }
        Ok(st.maps.clone().unwrap_or_default())
    }

    /// `∂z/∂x` as, per `z` index, the list `(x index, value)`.
    fn z_jacobian(&self, maps: &[PointMap]) -> Vec<Vec<(usize, f64)>> {
        let mut dz = vec![Vec::new(); self.layout.n_vars()];
        dz[PERIOD].push((PERIOD, 1.0));
        dz[T_MID].push((T_MID, 1.0));
        for (p, m) in maps.iter().enumerate() {
            let w = self.layout.point(p);
            for (i, &v) in m.vars.iter().enumerate() {
                for (k, &val) in m.d[i].iter().enumerate() {
                    if val != 0.0 {
                        dz[w + k].push((v, val));
                    }
                }
            }
        }
        dz
    }
}

impl<M: Model> Nlp for FlatNlp<'_, M> {
    fn n_vars(&self) -> usize {
        self.vars.n_vars()
    }
    fn n_cons(&self) -> usize {
        self.keep.len()
    }
    fn var_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        self.bounds.clone()
    }
    fn con_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let (lo, hi) = self.inner.con_bounds();
        (
            self.keep.iter().map(|&r| lo[r]).collect(),
            self.keep.iter().map(|&r| hi[r]).collect(),
        )
    }
    fn initial_point(&self) -> Vec<f64> {
        self.x0.clone()
    }
    fn eval_f(&self, x: &[f64]) -> Result<f64, EvalError> {
        self.inner.eval_f(&self.collocation_vector(x)?)
    }
    fn eval_grad_f(&self, x: &[f64], grad: &mut [f64]) -> Result<(), EvalError> {
        let maps = self.maps(x)?;
        let blocks: Vec<Vec<f64>> = maps.iter().map(|m| m.block.clone()).collect();
        let z = map::collocation_vector(&self.layout, x, &blocks);
        let mut gz = vec![0.0; z.len()];
        self.inner.eval_grad_f(&z, &mut gz)?;
        grad.iter_mut().for_each(|g| *g = 0.0);
        for (zi, list) in self.z_jacobian(&maps).iter().enumerate() {
            for &(v, d) in list {
                grad[v] += gz[zi] * d;
            }
        }
        Ok(())
    }
    fn eval_g(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        let z = self.collocation_vector(x)?;
        let mut all = vec![0.0; self.inner.n_cons()];
        self.inner.eval_g(&z, &mut all)?;
        for (o, &r) in g.iter_mut().zip(&self.keep) {
            *o = all[r];
        }
        Ok(())
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        // Dense: which coefficients a point reads moves with T and t_m.
        let n = self.n_vars();
        (0..self.keep.len())
            .flat_map(|r| (0..n).map(move |c| (r, c)))
            .collect()
    }
    fn eval_jac_g(&self, x: &[f64], values: &mut [f64]) -> Result<(), EvalError> {
        let maps = self.maps(x)?;
        let blocks: Vec<Vec<f64>> = maps.iter().map(|m| m.block.clone()).collect();
        let z = map::collocation_vector(&self.layout, x, &blocks);
        let mut jv = vec![0.0; self.inner_jac.len()];
        self.inner.eval_jac_g(&z, &mut jv)?;
        let dz = self.z_jacobian(&maps);
        let n = self.n_vars();
        let mut slot = vec![usize::MAX; self.inner.n_cons()];
        for (i, &r) in self.keep.iter().enumerate() {
            slot[r] = i;
        }
        values.iter_mut().for_each(|v| *v = 0.0);
        for (&(r, zc), &val) in self.inner_jac.iter().zip(&jv) {
            let i = slot[r];
            if i == usize::MAX || val == 0.0 {
                continue;
            }
            for &(v, d) in &dz[zc] {
                values[i * n + v] += val * d;
            }
        }
        solver::problem::finite(values, "constraint Jacobian")
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        solver::dense_lower(self.n_vars())
    }
    /// `∂zᵀ ∇²_z L_c ∂z`: the collocation Lagrangian's exact Hessian carried
    /// through the flat map's Jacobian, without the map's own curvature
    /// (`Σ_k ∂L_c/∂z_k ∇²z_k`), as in a Gauss–Newton step.
    fn eval_hess_lag(
        &self,
        x: &[f64],
        obj_factor: f64,
        lambda: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        let maps = self.maps(x)?;
        let blocks: Vec<Vec<f64>> = maps.iter().map(|m| m.block.clone()).collect();
        let z = map::collocation_vector(&self.layout, x, &blocks);
        let mut lam = vec![0.0; self.inner.n_cons()];
        for (&r, &l) in self.keep.iter().zip(lambda) {
            lam[r] = l;
        }
        let hs = self.inner.hessian_structure();
        let mut hv = vec![0.0; hs.len()];
        self.inner.eval_hess_lag(&z, obj_factor, &lam, &mut hv)?;
        let dz = self.z_jacobian(&maps);
        let n = self.n_vars();
        let mut full = vec![0.0; n * n];
        for (&(i, j), &h) in hs.iter().zip(&hv) {
            if h == 0.0 {
                continue;
            }
            for &(a, da) in &dz[i] {
                for &(b, db) in &dz[j] {
                    full[a * n + b] += h * da * db;
                    if i != j {
                        full[b * n + a] += h * da * db;
                    }
                }
            }
        }
        for (v, (i, j)) in values.iter_mut().zip(solver::dense_lower(n)) {
            *v = full[i * n + j];
        }
        solver::problem::finite(values, "Hessian")
    }
}
