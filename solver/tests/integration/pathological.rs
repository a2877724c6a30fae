//! Infeasible, unbounded, degenerate and partly non-evaluable problems:
//! each must end with the right status and never panic.
use crate::common;
use common::{INF, run};
use solver::{AutoDiff, EvalError, Nlp, Options, Problem, Status, solve};

// Two parallel half-planes that do not meet: x1 + x2 >= 3 and x1 + x2 <= 1.
hs!(ParallelCuts, x0: [0, 0], xl: [-INF, -INF], xu: [INF, INF], gl: [3, -INF], gu: [INF, 1],
    f: |x| x[0] * x[0] + x[1] * x[1],
    g: |x, g| { g[0] = x[0] + x[1]; g[1] = x[0] + x[1]; });
// A circle of radius 1 and a box far away from it (x in [2, 3]^2).
hs!(CircleOutsideBox, x0: [2.5, 2.5], xl: [2, 2], xu: [3, 3], gl: [-INF], gu: [1],
    f: |x| x[0] + x[1],
    g: |x, g| { g[0] = x[0] * x[0] + x[1] * x[1]; });
// x^2 + 1 = 0 has no real solution (minimiser of the violation at x = 0).
hs!(NoRealRoot, x0: [3], xl: [-INF], xu: [INF], gl: [0], gu: [0],
    f: |x| x[0], g: |x, g| { g[0] = x[0] * x[0] + 1.0; });
// min -x1 - x2 over x >= 0 with x1 - x2 = 0: unbounded below.
hs!(Unbounded, x0: [1, 2], xl: [0, 0], xu: [INF, INF], gl: [0], gu: [0],
    f: |x| -x[0] - x[1], g: |x, g| { g[0] = x[0] - x[1]; });
// Unbounded and unconstrained: min x1 - x2^2... bounded by nothing.
hs!(UnboundedFree, x0: [0.5, 0.5], xl: [-INF, -INF], xu: [INF, INF], gl: [], gu: [],
    f: |x| x[0] * 0.01 - x[1], g: |x, g| {});
// HS013: MFCQ fails at the solution (1, 0) (cusp of (1-x1)^3 >= x2).
hs!(Hs013, x0: [-2, -2], xl: [0, 0], xu: [INF, INF], gl: [0], gu: [INF],
    f: |x| (x[0] - 2.0).powi(2) + x[1] * x[1],
    g: |x, g| { g[0] = (-x[0] + 1.0).powi(3) - x[1]; });
// min x s.t. x^2 <= 0: feasible set {0}, no constraint qualification holds.
hs!(SquareLeZero, x0: [1], xl: [-INF], xu: [INF], gl: [-INF], gu: [0],
    f: |x| x[0], g: |x, g| { g[0] = x[0] * x[0]; });
// e^x - 2x, minimiser ln 2; NaN for x > 3 (the first Newton step from -3
// lands near x = 36, deep in the NaN region).
hs!(NanObjective, x0: [-3], xl: [-INF], xu: [INF], gl: [], gu: [],
    f: |x| x[0].exp() - x[0] * 2.0 + (-x[0] + 3.0).sqrt() * 0.0, g: |x, g| {});

/// Like `NanObjective` but the constraint reports an error (as a model's flat
/// inverse does outside its domain) for x1 > 2.5.
struct ErrConstraint;
impl Problem for ErrConstraint {
    fn n_vars(&self) -> usize {
        2
    }
    fn n_cons(&self) -> usize {
        1
    }
    fn var_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![-INF; 2], vec![INF; 2])
    }
    fn con_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![-INF], vec![4.0])
    }
    fn initial_point(&self) -> Vec<f64> {
        vec![-3.0, 0.0]
    }
    fn objective<D: num_dual::DualNum<Primitive = f64> + Copy>(
        &self,
        x: &[D],
    ) -> Result<D, EvalError> {
        Ok(x[0].exp() - x[0] * 2.0 + (x[1] - 1.0).powi(2))
    }
    fn constraints<D: num_dual::DualNum<Primitive = f64> + Copy>(
        &self,
        x: &[D],
        g: &mut [D],
    ) -> Result<(), EvalError> {
        if x[0].re() > 2.5 {
            return Err(EvalError("outside the domain of the inverse".into()));
        }
        g[0] = x[0] * x[0] + x[1] * x[1];
        Ok(())
    }
}

#[test]
fn parallel_cuts_are_locally_infeasible() {
    assert_eq!(run(ParallelCuts).status, Status::LocallyInfeasible);
}
#[test]
fn circle_outside_box_is_locally_infeasible() {
    let s = run(CircleOutsideBox);
    assert_eq!(s.status, Status::LocallyInfeasible);
    // The minimiser of the violation over the box is its corner (2, 2).
    assert!(
        (s.x[0] - 2.0).abs() < 1e-3 && (s.x[1] - 2.0).abs() < 1e-3,
        "{:?}",
        s.x
    );
}
#[test]
fn no_real_root_is_locally_infeasible() {
    let s = run(NoRealRoot);
    assert_eq!(s.status, Status::LocallyInfeasible);
    assert!(s.x[0].abs() < 1e-3, "{:?}", s.x);
}
#[test]
fn unbounded_diverges() {
    assert_eq!(run(Unbounded).status, Status::Diverging);
    assert_eq!(run(UnboundedFree).status, Status::Diverging);
}
#[test]
fn degenerate_hs013_reaches_the_cusp() {
    let s = run(Hs013);
    assert!(
        s.status.is_success() || s.status.is_limit(),
        "{:?}",
        s.status
    );
    assert!((s.objective - 1.0).abs() < 1e-2, "f = {}", s.objective);
    assert!(
        (s.x[0] - 1.0).abs() < 1e-2 && s.x[1].abs() < 1e-2,
        "{:?}",
        s.x
    );
}
#[test]
fn degenerate_square_le_zero() {
    let s = run(SquareLeZero);
    assert!(s.status.is_success(), "{:?}", s.status);
    assert!(s.x[0].abs() < 1e-3, "{:?}", s.x);
}
#[test]
fn nan_objective_backs_off() {
    let s = run(NanObjective);
    assert!(s.status.is_solved(), "{:?}", s.status);
    assert!((s.x[0] - 2f64.ln()).abs() < 1e-6);
    assert!(
        s.log.iter().any(|l| l.ls > 1),
        "the line search never backtracked"
    );
}
#[test]
fn constraint_error_backs_off() {
    let s = run(ErrConstraint);
    assert!(s.status.is_solved(), "{:?}", s.status);
    assert!(
        (s.x[0] - 2f64.ln()).abs() < 1e-6 && (s.x[1] - 1.0).abs() < 1e-6,
        "{:?}",
        s.x
    );
}
#[test]
fn error_at_start_is_reported() {
    struct AtStart;
    impl Nlp for AtStart {
        fn n_vars(&self) -> usize {
            1
        }
        fn n_cons(&self) -> usize {
            0
        }
        fn var_bounds(&self) -> (Vec<f64>, Vec<f64>) {
            (vec![-INF], vec![INF])
        }
        fn con_bounds(&self) -> (Vec<f64>, Vec<f64>) {
            (vec![], vec![])
        }
        fn initial_point(&self) -> Vec<f64> {
            vec![0.0]
        }
        fn eval_f(&self, _: &[f64]) -> Result<f64, EvalError> {
            Ok(f64::NAN)
        }
        fn eval_grad_f(&self, _: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
            g[0] = 0.0;
            Ok(())
        }
        fn eval_g(&self, _: &[f64], _: &mut [f64]) -> Result<(), EvalError> {
            Ok(())
        }
        fn jacobian_structure(&self) -> Vec<(usize, usize)> {
            vec![]
        }
        fn eval_jac_g(&self, _: &[f64], _: &mut [f64]) -> Result<(), EvalError> {
            Ok(())
        }
        fn hessian_structure(&self) -> Vec<(usize, usize)> {
            vec![(0, 0)]
        }
        fn eval_hess_lag(
            &self,
            _: &[f64],
            _: f64,
            _: &[f64],
            v: &mut [f64],
        ) -> Result<(), EvalError> {
            v[0] = 1.0;
            Ok(())
        }
    }
    assert_eq!(
        solve(&AtStart, &Options::default(), None).status,
        Status::EvaluationError
    );
}
#[test]
fn bad_input_is_an_error_status() {
    // Crossed bounds.
    hs!(Crossed, x0: [0], xl: [1], xu: [0], gl: [], gu: [], f: |x| x[0], g: |x, g| {});
    assert!(matches!(run(Crossed).status, Status::InvalidInput(_)));
    let opt = Options {
        tol: -1.0,
        ..Options::default()
    };
    let s = solve(&AutoDiff::new(NanObjective), &opt, None);
    assert!(matches!(s.status, Status::InvalidInput(_)));
}

// Wächter & Biegler (2000)'s counter-example: Newton-type interior-point
// steps from this start are blocked by x2, x3 >= 0 and stall at an
// infeasible point (x1 ≈ -1.5). With the second row weighted by 3 the ℓ1
// infeasibility decreases monotonically towards the feasible set, so the
// restoration phase must carry the iterates over and the solve succeed.
hs!(WaechterBiegler3, x0: [-2, 1, 1], xl: [-INF, 0, 0], xu: [INF, INF, INF], gl: [0, 0], gu: [0, 0],
    f: |x| x[0],
    g: |x, g| { g[0] = x[0] * x[0] - x[1] - 1.0; g[1] = (x[0] - x[2] - 0.5) * 3.0; });
// The original weights: ‖c‖₁ has a local minimiser (x1 = -1, x2 = x3 = 0,
// ‖c‖₁ = 1.5) between the stall and the feasible set, which is where any
// local restoration ends: the right answer for a local method is
// `LocallyInfeasible` there (or, if the iterates happen to pass it, Solved).
hs!(WaechterBiegler, x0: [-2, 1, 1], xl: [-INF, 0, 0], xu: [INF, INF, INF], gl: [0, 0], gu: [0, 0],
    f: |x| x[0],
    g: |x, g| { g[0] = x[0] * x[0] - x[1] - 1.0; g[1] = x[0] - x[2] - 0.5; });

#[test]
fn waechter_biegler_recovers_through_restoration() {
    let s = run(WaechterBiegler3);
    assert!(s.status.is_success(), "{:?}", s.status);
    assert!(
        s.stats.restoration_iterations > 0,
        "restoration was not needed"
    );
    assert!((s.objective - 1.0).abs() < 1e-6, "f = {}", s.objective);
    assert!((s.x[0] - 1.0).abs() < 1e-6 && s.x[1].abs() < 1e-6 && (s.x[2] - 0.5).abs() < 1e-6);
}

#[test]
fn waechter_biegler_original_ends_at_a_stationary_point() {
    let s = run(WaechterBiegler);
    match s.status {
        Status::LocallyInfeasible => {
            assert!(
                (s.x[0] + 1.0).abs() < 1e-3 && s.x[1].abs() < 1e-3 && s.x[2].abs() < 1e-3,
                "{:?}",
                s.x
            );
        }
        Status::Solved => assert!((s.x[0] - 1.0).abs() < 1e-6),
        other => panic!("{other:?}"),
    }
}
