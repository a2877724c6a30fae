//! The structured exact Hessian of the Lagrangian (`planner::structured`)
//! against central differences of the structured gradient of the
//! Lagrangian, at the points and multipliers the solver itself asks for
//! along an exact-Hessian solve of every flat stage.
//!
//! The solver's convention (`solver::Nlp::eval_hess_lag`, and its dual
//! residual `∇f + Jᵀλ`) is `L = σ f + λᵀ g`; the finite differences are
//! taken of exactly that, so a Hessian with the multipliers' sign flipped,
//! or a block missing, fails here (checked: the same comparison with `−λ`
//! and with the coefficient–boundary block dropped must fail).

use planner::plan::{guess_vector, solver_options};
use planner::structured::StructuredGait;
use planner::{GaitProblem, PlanSettings, Stage};
use solver::{EvalError, HessianApprox, Nlp};
use std::sync::Mutex;

/// One Hessian request: `(x, σ, λ)`.
type HessianCall = (Vec<f64>, f64, Vec<f64>);

/// An [`Nlp`] that records every `(x, σ, λ)` the solver evaluates the
/// Hessian of the Lagrangian at.
struct Recorder<N> {
    inner: N,
    calls: Mutex<Vec<HessianCall>>,
}

impl<N: Nlp> Nlp for Recorder<N> {
    fn n_vars(&self) -> usize {
        self.inner.n_vars()
    }
    fn n_cons(&self) -> usize {
        self.inner.n_cons()
    }
    fn var_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        self.inner.var_bounds()
    }
    fn con_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        self.inner.con_bounds()
    }
    fn initial_point(&self) -> Vec<f64> {
        self.inner.initial_point()
    }
    fn eval_f(&self, x: &[f64]) -> Result<f64, EvalError> {
        self.inner.eval_f(x)
    }
    fn eval_grad_f(&self, x: &[f64], grad: &mut [f64]) -> Result<(), EvalError> {
        self.inner.eval_grad_f(x, grad)
    }
    fn eval_g(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        self.inner.eval_g(x, g)
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        self.inner.jacobian_structure()
    }
    fn eval_jac_g(&self, x: &[f64], values: &mut [f64]) -> Result<(), EvalError> {
        self.inner.eval_jac_g(x, values)
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        self.inner.hessian_structure()
    }
    fn eval_hess_lag(
        &self,
        x: &[f64],
        obj_factor: f64,
        lambda: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        self.calls
            .lock()
            .unwrap()
            .push((x.to_vec(), obj_factor, lambda.to_vec()));
        self.inner.eval_hess_lag(x, obj_factor, lambda, values)
    }
}

/// `σ ∇f + Jᵀ λ` at `x`.
fn grad_lagrangian<M: model_dsl::runtime::Model + Sync>(
    st: &StructuredGait<'_, M>,
    x: &[f64],
    sigma: f64,
    lambda: &[f64],
) -> Option<Vec<f64>> {
    let n = x.len();
    let (_, gf) = st.objective_gradient(x).ok()?;
    let (_, jac) = st.constraint_jacobian(x).ok()?;
    let mut g: Vec<f64> = gf.iter().map(|v| sigma * v).collect();
    for (r, l) in lambda.iter().enumerate() {
        for j in 0..n {
            g[j] += l * jac[r * n + j];
        }
    }
    g.iter().all(|v| v.is_finite()).then_some(g)
}

/// Central differences of [`grad_lagrangian`], column by column (`n × n`,
/// row-major); `None` where a perturbed point cannot be evaluated.
fn fd_hessian<M: model_dsl::runtime::Model + Sync>(
    st: &StructuredGait<'_, M>,
    x: &[f64],
    sigma: f64,
    lambda: &[f64],
) -> Option<Vec<f64>> {
    let n = x.len();
    let mut h = vec![0.0; n * n];
    for j in 0..n {
        let step = 1e-5 * x[j].abs().max(1e-1);
        let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
        xp[j] += step;
        xm[j] -= step;
        let (gp, gm) = (
            grad_lagrangian(st, &xp, sigma, lambda)?,
            grad_lagrangian(st, &xm, sigma, lambda)?,
        );
        for i in 0..n {
            h[i * n + j] = (gp[i] - gm[i]) / (2.0 * step);
        }
    }
    Some(h)
}

/// The blocks of ∇²L: boundary variables `a` (the first
/// [`planner::gait::FOURIER`]) and coefficients `c`, each compared on its own
/// scale (their entries differ by up to twelve orders of magnitude).
fn blocks(n: usize) -> [(&'static str, Vec<(usize, usize)>); 3] {
    let na = planner::gait::FOURIER;
    let pairs = |r: std::ops::Range<usize>, c: std::ops::Range<usize>| {
        r.flat_map(|i| c.clone().map(move |j| (i, j)))
            .collect::<Vec<_>>()
    };
    [
        ("a×a", pairs(0..na, 0..na)),
        ("a×c", pairs(0..na, na..n)),
        ("c×c", pairs(na..n, na..n)),
    ]
}

/// Largest entry of `a − b` over `block`, relative to the largest entry of
/// `b` there.
fn block_err(a: &[f64], b: &[f64], n: usize, block: &[(usize, usize)]) -> f64 {
    let (mut d, mut scale) = (0.0f64, 1e-300f64);
    for &(i, j) in block {
        d = d.max((a[i * n + j] - b[i * n + j]).abs());
        scale = scale.max(b[i * n + j].abs());
    }
    d / scale
}

/// Eigenvalues and diagonal of `h` (the `FD_TRACE` diagnostic).
fn trace_point(h: &[f64], n: usize, x: &[f64]) {
    let hm = nalgebra::DMatrix::from_row_slice(n, n, h);
    let mut ev: Vec<f64> = hm.symmetric_eigen().eigenvalues.iter().copied().collect();
    ev.sort_by(f64::total_cmp);
    let e = |v: &[f64]| v.iter().map(|v| format!("{v:.1e}")).collect::<Vec<_>>();
    let diag: Vec<f64> = (0..n).map(|i| h[i * n + i]).collect();
    println!("  eigenvalues {:?}", e(&ev));
    println!("  diagonal {:?}", e(&diag));
    println!("  x {:?}", e(x));
}

/// Checked points per stage (spread over the recorded calls).
const POINTS: usize = 4;
/// Relative tolerance of each block of the exact Hessian against the differences.
const TOL: f64 = 1e-4;

/// With `FD_TRACE` set, each stage's solve runs to 500 iterations with the
/// solver's log printed, and the eigenvalues and diagonal of ∇²L are printed
/// at the checked points (docs/flat-plan-iterations.md).
#[test]
fn exact_hessian_equals_differences_of_the_lagrangian_gradient_along_each_solve() {
    let trace = std::env::var_os("FD_TRACE").is_some();
    let m = models::Biped2::default();
    let s = PlanSettings::default();
    // Each stage's start: the previous stage's result (default settings).
    let res = planner::plan(&m, &s, &Stage::ALL).unwrap();
    let guess = guess_vector(&s);
    let (mut checked, mut sign_checked, mut cut_checked) = (0, 0, 0);
    for (k, stage) in Stage::ALL.into_iter().enumerate() {
        let (x0, warm) = match k {
            0 => (guess.clone(), None),
            _ => (res[k - 1].x.clone(), Some(res[k - 1].warm.clone())),
        };
        let problem = GaitProblem::new(&m, &s, stage, x0, guess.clone()).unwrap();
        let rec = Recorder {
            inner: StructuredGait::new(problem),
            calls: Mutex::new(Vec::new()),
        };
        // As the planner does: multipliers only when the rows are the same.
        let warm = warm.filter(|w| w.lambda.len() == rec.n_cons());
        let mut opts = solver_options(&s, stage);
        opts.hessian = HessianApprox::Exact;
        opts.max_iter = if trace { 500 } else { 30 };
        opts.print = trace;
        if warm.is_some() {
            opts.mu_init = 1e-4;
        }
        let sol = solver::solve(&rec, &opts, warm.as_ref());
        println!(
            "stage {stage:?}: {:?} after {} iterations",
            sol.status, sol.stats.iterations
        );
        let calls = rec.calls.into_inner().unwrap();
        assert!(!calls.is_empty(), "stage {stage:?}: no Hessian evaluated");
        let st = rec.inner;
        let n = st.n_vars();
        let picks: Vec<usize> = (0..POINTS)
            .map(|i| i * (calls.len() - 1) / (POINTS - 1))
            .collect();
        for &c in &picks {
            let (x, sigma, lambda) = &calls[c];
            let Some(fd) = fd_hessian(&st, x, *sigma, lambda) else {
                continue;
            };
            let h = st.lagrangian_hessian(x, *sigma, lambda).unwrap();
            if trace {
                trace_point(&h, n, x);
            }
            let neg: Vec<f64> = lambda.iter().map(|l| -l).collect();
            let h_neg = st.lagrangian_hessian(x, *sigma, &neg).unwrap();
            for (name, block) in blocks(n) {
                let e = block_err(&h, &fd, n, &block);
                let e_neg = block_err(&h_neg, &fd, n, &block);
                println!(
                    "stage {stage:?} call {c}/{}: {name} exact vs differences {e:.1e}, with −λ {e_neg:.1e}",
                    calls.len()
                );
                assert!(
                    e <= TOL,
                    "stage {stage:?}, Hessian call {c}, block {name}: exact vs differences {e:.2e}"
                );
                // The check discriminates: the wrong sign of λ fails it
                // wherever the constraints' curvature shows in the block …
                if block_err(&h_neg, &h, n, &block) > 100.0 * TOL {
                    assert!(
                        e_neg > 10.0 * TOL,
                        "stage {stage:?}, call {c}, {name}: −λ passes"
                    );
                    sign_checked += 1;
                }
                // … and so does the block left out, wherever it is not zero.
                let mut cut = h.clone();
                for &(i, j) in &block {
                    cut[i * n + j] = 0.0;
                }
                if block.iter().any(|&(i, j)| fd[i * n + j] != 0.0) {
                    assert!(block_err(&cut, &fd, n, &block) > 10.0 * TOL);
                    cut_checked += 1;
                }
            }
            checked += 1;
        }
    }
    assert!(
        checked >= 4 * Stage::ALL.len() - 2,
        "only {checked} points checked"
    );
    assert!(
        sign_checked >= Stage::ALL.len(),
        "sign check at {sign_checked} blocks only"
    );
    assert!(
        cut_checked >= 3 * checked - 2,
        "block check at {cut_checked} blocks only"
    );
}
