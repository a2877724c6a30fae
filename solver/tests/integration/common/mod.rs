//! Tiny data builders for the Hock–Schittkowski tests.
#![allow(dead_code, unused_macros)]

use solver::{AutoDiff, Options, Problem, Solution, WarmStart, solve};

#[macro_use]
pub mod set;
pub mod second_order;

/// `f64::INFINITY`.
pub const INF: f64 = f64::INFINITY;

/// Define a [`Problem`] from its data and formulas.
macro_rules! hs {
    ($name:ident,
     x0: [$($x0:expr),* $(,)?],
     xl: [$($xl:expr),* $(,)?],
     xu: [$($xu:expr),* $(,)?],
     gl: [$($gl:expr),* $(,)?],
     gu: [$($gu:expr),* $(,)?],
     f: |$x:ident| $f:expr,
     g: |$gx:ident, $g:ident| $gb:block) => {
        #[derive(Clone, Copy, Debug)]
        struct $name;
        impl solver::Problem for $name {
            fn n_vars(&self) -> usize { self.initial_point().len() }
            fn n_cons(&self) -> usize { self.con_bounds().0.len() }
            fn var_bounds(&self) -> (Vec<f64>, Vec<f64>) {
                (vec![$($xl as f64),*], vec![$($xu as f64),*])
            }
            fn con_bounds(&self) -> (Vec<f64>, Vec<f64>) {
                let l: Vec<f64> = vec![$($gl as f64),*];
                let u: Vec<f64> = vec![$($gu as f64),*];
                (l, u)
            }
            fn initial_point(&self) -> Vec<f64> { vec![$($x0 as f64),*] }
            #[allow(unused_variables)]
            fn objective<D: num_dual::DualNum<Primitive = f64> + Copy>(
                &self, $x: &[D],
            ) -> Result<D, solver::EvalError> {
                Ok($f)
            }
            #[allow(unused_variables)]
            fn constraints<D: num_dual::DualNum<Primitive = f64> + Copy>(
                &self, $gx: &[D], $g: &mut [D],
            ) -> Result<(), solver::EvalError> {
                $gb
                Ok(())
            }
        }
    };
}

/// Solve from the standard start with default options.
pub fn run<P: Problem + Sync>(p: P) -> Solution {
    solve(&AutoDiff::new(p), &Options::default(), None)
}

/// Solve from the primal point `x0` (multipliers left to the solver).
pub fn run_from<P: Problem + Sync>(p: P, x0: &[f64]) -> Solution {
    let (n, m) = (p.n_vars(), p.n_cons());
    let warm = WarmStart {
        x: x0.to_vec(),
        lambda: vec![0.0; m],
        z_l: vec![0.0; n],
        z_u: vec![0.0; n],
    };
    let opt = Options {
        warm_start_bound_push: 1e-2,
        ..Options::default()
    };
    solve(&AutoDiff::new(p), &opt, Some(&warm))
}

/// Solve and check status, feasibility and the literature optimum `f_star`
/// (relative `1e-6`), and `x_star` when given (absolute `1e-4`).
pub fn check<P: Problem + Clone + Sync>(p: P, f_star: f64, x_star: Option<&[f64]>) -> Solution {
    let (xl, xu) = p.var_bounds();
    let (gl, gu) = p.con_bounds();
    let sol = run(p.clone());
    assert!(
        sol.status.is_success(),
        "status {:?} (f = {})",
        sol.status,
        sol.objective
    );
    // The sparse back-end (augmented system, faer LBLᵀ) must reach the same point.
    let sparse = Options {
        linear_solver: solver::LinearSolverChoice::Sparse,
        ..Options::default()
    };
    let sp = solve(&AutoDiff::new(p), &sparse, None);
    assert!(sp.stats.sparse_kkt && !sol.stats.sparse_kkt);
    assert!(
        sp.status.is_success(),
        "sparse: status {:?} (f = {})",
        sp.status,
        sp.objective
    );
    assert!(
        (sp.objective - sol.objective).abs() <= 1e-6 * sol.objective.abs().max(1.0),
        "sparse f = {:.10}, dense {:.10}",
        sp.objective,
        sol.objective
    );
    if sp.stats.iterations != sol.stats.iterations {
        eprintln!(
            "iterations differ: dense {}, sparse {}",
            sol.stats.iterations, sp.stats.iterations
        );
    }
    let tol = 1e-6 * f_star.abs().max(1.0);
    assert!(
        (sol.objective - f_star).abs() <= tol,
        "f = {:.10}, literature {f_star:.10}",
        sol.objective
    );
    for j in 0..xl.len() {
        assert!(
            // Bounds are relaxed by 1e-8 max(1, |b|) (`bound_relax_factor`).
            sol.x[j] >= xl[j] - 1e-6 * xl[j].abs().max(1.0)
                && sol.x[j] <= xu[j] + 1e-6 * xu[j].abs().clamp(1.0, 1e6),
            "x[{j}] = {} out of bounds",
            sol.x[j]
        );
    }
    for i in 0..gl.len() {
        let s = 1e-6 * gl[i].abs().max(gu[i].abs().min(1e6)).max(1.0);
        assert!(
            sol.g[i] >= gl[i] - s && sol.g[i] <= gu[i] + s,
            "g[{i}] = {} violates [{}, {}]",
            sol.g[i],
            gl[i],
            gu[i]
        );
    }
    if let Some(xs) = x_star {
        for (a, b) in sol.x.iter().zip(xs) {
            assert!(
                (a - b).abs() <= 1e-4 * b.abs().max(1.0),
                "x = {:?}, literature {xs:?}",
                sol.x
            );
        }
    }
    sol
}

/// One `#[test]` per problem (checked by [`check`]) plus `all()`, the table
/// the benchmark runs; `extra` entries have hand-written tests.
macro_rules! hs_table {
    ($($t:ident: $p:expr => $f:expr, $x:expr;)* $(; extra: $($et:ident: $ep:expr => $ef:expr;)*)?) => {
        $(
            #[test]
            fn $t() {
                common::check($p, $f, $x);
            }
        )*
        /// Every problem of this file: `(name, problem, optimum)`.
        #[allow(dead_code)]
        pub fn all() -> Vec<(&'static str, Box<dyn solver::Nlp>, f64)> {
            vec![
                $((stringify!($t), Box::new(solver::AutoDiff::new($p)) as Box<dyn solver::Nlp>, $f),)*
                $($((stringify!($et), Box::new(solver::AutoDiff::new($ep)) as Box<dyn solver::Nlp>, $ef),)*)?
            ]
        }
    };
}
