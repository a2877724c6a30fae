//! A planner-shaped problem: 30 variables, 600 nonlinear inequalities, NaN
//! outside part of the box. Checked by KKT conditions computed here.
#[path = "common/semi_infinite.rs"]
mod semi_infinite;

use semi_infinite::SemiInfinite;
use solver::{AutoDiff, HessianApprox, Nlp, Options, solve};

fn check_kkt(nlp: &AutoDiff<SemiInfinite>, s: &solver::Solution) {
    let (n, m) = (nlp.n_vars(), nlp.n_cons());
    let mut grad = vec![0.0; n];
    nlp.eval_grad_f(&s.x, &mut grad).unwrap();
    let mut jac = vec![0.0; n * m];
    nlp.eval_jac_g(&s.x, &mut jac).unwrap();
    let (gl, gu) = nlp.con_bounds();
    for j in 0..n {
        let r: f64 = grad[j] + (0..m).map(|i| jac[i * n + j] * s.lambda[i]).sum::<f64>() - s.z_l[j]
            + s.z_u[j];
        assert!(r.abs() < 1e-5, "stationarity {j}: {r}");
    }
    for i in 0..m {
        assert!(
            s.g[i] <= gu[i] + 1e-6 && s.g[i] >= gl[i] - 1e-6,
            "row {i}: {}",
            s.g[i]
        );
        // Complementarity and multiplier sign (λ >= 0 at an upper bound).
        if gu[i].is_finite() {
            assert!(s.lambda[i] >= -1e-8 && s.lambda[i] * (gu[i] - s.g[i]) < 1e-6);
        }
    }
}

#[test]
fn semi_infinite_exact_hessian() {
    let nlp = AutoDiff::new(SemiInfinite::new(30, 300));
    let s = solve(&nlp, &Options::default(), None);
    assert!(s.status.is_success(), "{:?}", s.status);
    check_kkt(&nlp, &s);
    // Active constraints: the bound |p| <= 1 is binding somewhere.
    assert!(s.g[..300].iter().any(|&v| v > 1.0 - 1e-6));
}

#[test]
fn semi_infinite_lbfgs_agrees() {
    let nlp = AutoDiff::new(SemiInfinite::new(30, 300));
    let exact = solve(&nlp, &Options::default(), None);
    let opt = Options {
        hessian: HessianApprox::LimitedMemory { memory: 10 },
        max_iter: 500,
        ..Options::default()
    };
    let s = solve(&nlp, &opt, None);
    assert!(s.status.is_success(), "{:?}", s.status);
    assert!((s.objective - exact.objective).abs() < 1e-5 * exact.objective.abs().max(1.0));
}
