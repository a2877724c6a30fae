//! Options: L-BFGS, adaptive barrier, warm start, limits, user derivatives.
use crate::common;
use common::INF;
use solver::{
    AutoDiff, EvalError, HessianApprox, MuStrategy, Nlp, Options, Problem, Status, solve,
};

hs!(Hs071, x0: [1, 5, 5, 1], xl: [1, 1, 1, 1], xu: [5, 5, 5, 5], gl: [25, 40], gu: [INF, 40],
f: |x| x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2],
g: |x, g| {
    g[0] = x[0] * x[1] * x[2] * x[3];
    g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
});
hs!(Hs043, x0: [0, 0, 0, 0], xl: [-INF, -INF, -INF, -INF], xu: [INF, INF, INF, INF],
gl: [0, 0, 0], gu: [INF, INF, INF],
f: |x| x[0] * x[0] + x[1] * x[1] + x[2] * x[2] * 2.0 + x[3] * x[3]
    - x[0] * 5.0 - x[1] * 5.0 - x[2] * 21.0 + x[3] * 7.0,
g: |x, g| {
    g[0] = -(x[0] * x[0]) - x[1] * x[1] - x[2] * x[2] - x[3] * x[3] - x[0] + x[1] - x[2] + x[3] + 8.0;
    g[1] = -(x[0] * x[0]) - x[1] * x[1] * 2.0 - x[2] * x[2] - x[3] * x[3] * 2.0 + x[0] + x[3] + 10.0;
    g[2] = -(x[0] * x[0] * 2.0) - x[1] * x[1] - x[2] * x[2] - x[0] * 2.0 + x[1] + x[3] + 5.0;
});
hs!(Hs038, x0: [-3, -1, -3, -1], xl: [-10, -10, -10, -10], xu: [10, 10, 10, 10], gl: [], gu: [],
    f: |x| (x[1] - x[0] * x[0]).powi(2) * 100.0 + (x[0] - 1.0).powi(2)
        + (x[3] - x[2] * x[2]).powi(2) * 90.0 + (x[2] - 1.0).powi(2)
        + ((x[1] - 1.0).powi(2) + (x[3] - 1.0).powi(2)) * 10.1
        + (x[1] - 1.0) * (x[3] - 1.0) * 19.8,
    g: |x, g| {});

const F071: f64 = 17.0140173;

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1.0)
}

#[test]
fn lbfgs_solves_without_hessian() {
    let opt = Options {
        hessian: HessianApprox::LimitedMemory { memory: 6 },
        ..Options::default()
    };
    for (sol, f) in [
        (solve(&AutoDiff::new(Hs071), &opt, None), F071),
        (solve(&AutoDiff::new(Hs043), &opt, None), -44.0),
        (solve(&AutoDiff::new(Hs038), &opt, None), 0.0),
    ] {
        assert!(sol.status.is_success(), "{:?}", sol.status);
        assert!(close(sol.objective, f, 1e-6), "{} vs {f}", sol.objective);
        assert_eq!(sol.stats.n_eval_hess, 0);
    }
}

#[test]
fn adaptive_mu_solves() {
    let opt = Options {
        mu_strategy: MuStrategy::Adaptive,
        ..Options::default()
    };
    for (sol, f) in [
        (solve(&AutoDiff::new(Hs071), &opt, None), F071),
        (solve(&AutoDiff::new(Hs043), &opt, None), -44.0),
        (solve(&AutoDiff::new(Hs038), &opt, None), 0.0),
    ] {
        assert!(sol.status.is_success(), "{:?}", sol.status);
        assert!(close(sol.objective, f, 1e-6), "{} vs {f}", sol.objective);
    }
}

#[test]
fn warm_start_from_solution_is_fast() {
    let nlp = AutoDiff::new(Hs071);
    let cold = solve(&nlp, &Options::default(), None);
    let opt = Options {
        mu_init: 1e-7,
        ..Options::default()
    };
    let warm = solve(&nlp, &opt, Some(&cold.warm_start()));
    assert!(warm.status.is_solved(), "{:?}", warm.status);
    assert!(close(warm.objective, F071, 1e-7));
    assert!(
        warm.stats.iterations <= 3,
        "{} iterations",
        warm.stats.iterations
    );
    assert!(cold.stats.iterations > warm.stats.iterations);
}

#[test]
fn limits_stop_the_solve() {
    let nlp = AutoDiff::new(Hs071);
    let s = solve(
        &nlp,
        &Options {
            max_iter: 2,
            ..Options::default()
        },
        None,
    );
    assert_eq!(s.status, Status::MaxIterations);
    assert_eq!(s.stats.iterations, 2);
    let s = solve(
        &nlp,
        &Options {
            max_wall_time: std::time::Duration::ZERO,
            ..Options::default()
        },
        None,
    );
    assert_eq!(s.status, Status::MaxTime);
}

#[test]
fn validate_rejects_bad_settings() {
    assert!(Options::default().validate().is_ok());
    assert!(
        Options {
            tol: 0.0,
            ..Options::default()
        }
        .validate()
        .is_err()
    );
    assert!(
        Options {
            bound_frac: 0.9,
            ..Options::default()
        }
        .validate()
        .is_err()
    );
    assert!(
        Options {
            mu_init: f64::NAN,
            ..Options::default()
        }
        .validate()
        .is_err()
    );
    let lb = Options {
        hessian: HessianApprox::LimitedMemory { memory: 0 },
        ..Options::default()
    };
    assert_eq!(lb.validate().unwrap_err().field, "hessian");
}

/// HS071 with hand-written derivatives and a sparse Hessian pattern.
struct Hs071Manual;
impl Nlp for Hs071Manual {
    fn n_vars(&self) -> usize {
        4
    }
    fn n_cons(&self) -> usize {
        2
    }
    fn var_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        Hs071.var_bounds()
    }
    fn con_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        Hs071.con_bounds()
    }
    fn initial_point(&self) -> Vec<f64> {
        Hs071.initial_point()
    }
    fn eval_f(&self, x: &[f64]) -> Result<f64, EvalError> {
        Ok(x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2])
    }
    fn eval_grad_f(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        g[0] = x[3] * (2.0 * x[0] + x[1] + x[2]);
        g[1] = x[0] * x[3];
        g[2] = x[0] * x[3] + 1.0;
        g[3] = x[0] * (x[0] + x[1] + x[2]);
        Ok(())
    }
    fn eval_g(&self, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        g[0] = x[0] * x[1] * x[2] * x[3];
        g[1] = x.iter().map(|v| v * v).sum();
        Ok(())
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        (0..2).flat_map(|i| (0..4).map(move |j| (i, j))).collect()
    }
    fn eval_jac_g(&self, x: &[f64], v: &mut [f64]) -> Result<(), EvalError> {
        v[..4].copy_from_slice(&[
            x[1] * x[2] * x[3],
            x[0] * x[2] * x[3],
            x[0] * x[1] * x[3],
            x[0] * x[1] * x[2],
        ]);
        v[4..].copy_from_slice(&[2.0 * x[0], 2.0 * x[1], 2.0 * x[2], 2.0 * x[3]]);
        Ok(())
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        (0..4).flat_map(|i| (0..=i).map(move |j| (i, j))).collect()
    }
    fn eval_hess_lag(&self, x: &[f64], s: f64, l: &[f64], v: &mut [f64]) -> Result<(), EvalError> {
        // Order: (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) (3,0) (3,1) (3,2) (3,3).
        v.copy_from_slice(&[
            s * 2.0 * x[3] + l[1] * 2.0,
            s * x[3] + l[0] * x[2] * x[3],
            l[1] * 2.0,
            s * x[3] + l[0] * x[1] * x[3],
            l[0] * x[0] * x[3],
            l[1] * 2.0,
            s * (2.0 * x[0] + x[1] + x[2]) + l[0] * x[1] * x[2],
            s * x[0] + l[0] * x[0] * x[2],
            s * x[0] + l[0] * x[0] * x[1],
            l[1] * 2.0,
        ]);
        Ok(())
    }
}

/// num-dual's derivatives agree with hand-written ones (an independent check
/// of `AutoDiff`), and both paths reach the same solution.
#[test]
fn autodiff_matches_manual_derivatives() {
    let ad = AutoDiff::new(Hs071);
    let x = [1.3, 2.1, 3.7, 0.9];
    let lam = [0.7, -1.9];
    let (mut g1, mut g2) = ([0.0; 4], [0.0; 4]);
    ad.eval_grad_f(&x, &mut g1).unwrap();
    Hs071Manual.eval_grad_f(&x, &mut g2).unwrap();
    let (mut j1, mut j2) = ([0.0; 8], [0.0; 8]);
    ad.eval_jac_g(&x, &mut j1).unwrap();
    Hs071Manual.eval_jac_g(&x, &mut j2).unwrap();
    let (mut h1, mut h2) = ([0.0; 10], [0.0; 10]);
    ad.eval_hess_lag(&x, 0.6, &lam, &mut h1).unwrap();
    Hs071Manual.eval_hess_lag(&x, 0.6, &lam, &mut h2).unwrap();
    for (a, b) in g1
        .iter()
        .zip(&g2)
        .chain(j1.iter().zip(&j2))
        .chain(h1.iter().zip(&h2))
    {
        assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    }
    let s1 = solve(&ad, &Options::default(), None);
    let s2 = solve(&Hs071Manual, &Options::default(), None);
    assert!(s2.status.is_solved());
    assert!(close(s1.objective, s2.objective, 1e-10));
    assert_eq!(s1.stats.iterations, s2.stats.iterations);
}

/// Multipliers satisfy the sign convention `∇f + J^T λ - z_L + z_U = 0`.
#[test]
fn multipliers_satisfy_stationarity() {
    let s = solve(&AutoDiff::new(Hs071), &Options::default(), None);
    let mut grad = [0.0; 4];
    Hs071Manual.eval_grad_f(&s.x, &mut grad).unwrap();
    let mut jac = [0.0; 8];
    Hs071Manual.eval_jac_g(&s.x, &mut jac).unwrap();
    for j in 0..4 {
        let r = grad[j] + jac[j] * s.lambda[0] + jac[4 + j] * s.lambda[1] - s.z_l[j] + s.z_u[j];
        assert!(r.abs() < 1e-6, "component {j}: {r}");
    }
    // g_0 >= 25 is active at its lower bound: λ_0 <= 0 in this convention.
    assert!(s.lambda[0] < 0.0);
}

/// A chain whose rows touch two neighbours; `sparse` declares the pattern.
struct Chain {
    sparse: bool,
}
impl Problem for Chain {
    fn n_vars(&self) -> usize {
        6
    }
    fn n_cons(&self) -> usize {
        5
    }
    fn var_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![-INF; 6], vec![INF; 6])
    }
    fn con_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![1.0; 5], vec![1.0; 5])
    }
    fn initial_point(&self) -> Vec<f64> {
        vec![1.5; 6]
    }
    fn objective<D: num_dual::DualNum<Primitive = f64> + Copy>(
        &self,
        x: &[D],
    ) -> Result<D, EvalError> {
        Ok(x.iter().map(|&v| v * v).sum::<D>() + x[0] * x[5])
    }
    fn constraints<D: num_dual::DualNum<Primitive = f64> + Copy>(
        &self,
        x: &[D],
        g: &mut [D],
    ) -> Result<(), EvalError> {
        for i in 0..5 {
            g[i] = x[i] * x[i] * x[i + 1] + x[i + 1].sin();
        }
        Ok(())
    }
    fn jacobian_structure(&self) -> Option<Vec<(usize, usize)>> {
        self.sparse
            .then(|| (0..5).flat_map(|i| [(i, i), (i, i + 1)]).collect())
    }
}

/// Coloured sweeps (2 colours here; the objective is dense, so its entries
/// get their own sweeps) give the dense Hessian up to rounding.
#[test]
fn sparse_jacobian_pattern_gives_the_same_hessian() {
    let (dense, sparse) = (
        AutoDiff::new(Chain { sparse: false }),
        AutoDiff::new(Chain { sparse: true }),
    );
    let x = [0.3, -1.2, 0.8, 2.0, -0.4, 1.1];
    let lam = [0.5, -1.0, 2.0, 0.25, -0.75];
    let (mut h1, mut h2) = ([0.0; 21], [0.0; 21]);
    dense.eval_hess_lag(&x, 0.7, &lam, &mut h1).unwrap();
    sparse.eval_hess_lag(&x, 0.7, &lam, &mut h2).unwrap();
    assert_eq!(sparse.hessian_structure(), dense.hessian_structure());
    for (a, b) in h1.iter().zip(&h2) {
        assert!(close(*a, *b, 1e-14), "{h1:?} vs {h2:?}");
    }
    assert!(h1.iter().filter(|v| **v != 0.0).count() >= 11);
    assert_eq!(sparse.jacobian_structure().len(), 10);
    assert_eq!(sparse.jacobian_sweeps(), 2);
    let (s1, s2) = (
        solve(&dense, &Options::default(), None),
        solve(&sparse, &Options::default(), None),
    );
    assert!(s1.status.is_solved() && s2.status.is_solved());
    assert!(close(s1.objective, s2.objective, 1e-10));
}

/// `Options` round-trips through serde with snake_case enums; unknown
/// fields are refused by name; missing ones take their defaults.
#[cfg(feature = "serde")]
#[test]
fn options_serde_round_trip_and_unknown_fields() {
    let o = Options {
        hessian: HessianApprox::LimitedMemory { memory: 6 },
        linear_solver: solver::LinearSolverChoice::Sparse,
        max_wall_time: std::time::Duration::from_millis(2500),
        ..Options::default()
    };
    let json = serde_json::to_string(&o).unwrap();
    assert!(json.contains("\"limited_memory\":{\"memory\":6}"), "{json}");
    assert!(
        json.contains("\"linear_solver\":\"sparse\"") && json.contains("2.5"),
        "{json}"
    );
    let back: Options = serde_json::from_str(&json).unwrap();
    assert_eq!(back, o);
    let partial: Options =
        serde_json::from_str(r#"{"tol": 1e-6, "mu_strategy": "adaptive"}"#).unwrap();
    assert_eq!(partial.tol, 1e-6);
    assert_eq!(partial.max_iter, Options::default().max_iter);
    let err = serde_json::from_str::<Options>(r#"{"tolerance": 1e-6}"#).unwrap_err();
    assert!(err.to_string().contains("tolerance"), "{err}");
    let err = serde_json::from_str::<Options>(r#"{"max_wall_time": -1}"#).unwrap_err();
    assert!(err.to_string().contains("max_wall_time"), "{err}");
}

/// `validate` names the offending field.
#[test]
fn validate_names_the_field() {
    let bad = [
        (
            Options {
                tol: f64::NAN,
                ..Options::default()
            },
            "tol",
        ),
        (
            Options {
                max_iter: 0,
                ..Options::default()
            },
            "max_iter",
        ),
        (
            Options {
                acceptable_tol: 1e-12,
                ..Options::default()
            },
            "acceptable_tol",
        ),
        (
            Options {
                bound_frac: 0.9,
                ..Options::default()
            },
            "bound_frac",
        ),
    ];
    for (o, field) in bad {
        assert_eq!(o.validate().unwrap_err().field, field);
    }
    assert!(Options::default().validate().is_ok());
}
