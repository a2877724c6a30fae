//! Coloured sparse derivatives equal the dense ones (and finite differences),
//! with a number of sweeps that does not grow with the problem size.
#[path = "common/chain.rs"]
mod chain;

use chain::Chain;
use solver::{AutoDiff, Nlp, Options, Problem, solve};

/// Dense `m x n` Jacobian from an [`Nlp`]'s triplets.
fn jac_dense(nlp: &dyn Nlp, x: &[f64]) -> Vec<Vec<f64>> {
    let s = nlp.jacobian_structure();
    let mut v = vec![0.0; s.len()];
    nlp.eval_jac_g(x, &mut v).unwrap();
    let mut d = vec![vec![0.0; nlp.n_vars()]; nlp.n_cons()];
    for (&(i, j), v) in s.iter().zip(&v) {
        d[i][j] += v;
    }
    d
}

/// Dense lower-triangle Hessian of the Lagrangian.
fn hess_dense(nlp: &dyn Nlp, x: &[f64], sigma: f64, lambda: &[f64]) -> Vec<Vec<f64>> {
    let s = nlp.hessian_structure();
    let mut v = vec![0.0; s.len()];
    nlp.eval_hess_lag(x, sigma, lambda, &mut v).unwrap();
    let n = nlp.n_vars();
    let mut d = vec![vec![0.0; n]; n];
    for (&(i, j), v) in s.iter().zip(&v) {
        d[i][j] += v;
    }
    d
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(1.0)
}

#[test]
fn coloured_derivatives_equal_dense_ones() {
    let dense = AutoDiff::new(Chain {
        intervals: 12,
        sparse: false,
        terms: false,
    });
    let n = dense.n_vars();
    // A point off the start's symmetry, so every entry is exercised.
    let x: Vec<f64> = (0..n)
        .map(|j| 0.3 + 0.7 * ((j * 7919) % 13) as f64 / 13.0)
        .collect();
    let lambda: Vec<f64> = (0..dense.n_cons())
        .map(|i| ((i * 31) % 7) as f64 - 3.0)
        .collect();
    let (gd, jd, hd) = {
        let mut g = vec![0.0; n];
        dense.eval_grad_f(&x, &mut g).unwrap();
        (
            g,
            jac_dense(&dense, &x),
            hess_dense(&dense, &x, 0.7, &lambda),
        )
    };
    for terms in [false, true] {
        let sp = AutoDiff::new(Chain {
            intervals: 12,
            sparse: true,
            terms,
        });
        assert!(sp.jacobian_sweeps() < dense.jacobian_sweeps() / 4);
        assert!(sp.hessian_structure().len() < dense.hessian_structure().len() / 4);
        let mut g = vec![0.0; n];
        sp.eval_grad_f(&x, &mut g).unwrap();
        let f = (sp.eval_f(&x).unwrap(), dense.eval_f(&x).unwrap());
        assert!(close(f.0, f.1, 1e-14), "{f:?}");
        for j in 0..n {
            assert!(close(g[j], gd[j], 1e-13), "grad {j}: {} vs {}", g[j], gd[j]);
        }
        let js = jac_dense(&sp, &x);
        let hs = hess_dense(&sp, &x, 0.7, &lambda);
        for i in 0..jd.len() {
            for j in 0..n {
                assert!(close(js[i][j], jd[i][j], 1e-13), "J[{i}][{j}]");
            }
        }
        for i in 0..n {
            for j in 0..=i {
                assert!(
                    close(hs[i][j], hd[i][j], 1e-12),
                    "terms {terms}: H[{i}][{j}] = {} vs {}",
                    hs[i][j],
                    hd[i][j]
                );
            }
        }
    }
    // Independent check of one curvature entry by central differences of
    // the Jacobian: d/dp_k of the v-defect's derivative wrt p_k.
    let k = 5;
    let row = 2 * k + 1;
    let e = 1e-5;
    let (mut xp, mut xm) = (x.clone(), x.clone());
    xp[3 * k] += e;
    xm[3 * k] -= e;
    let fd = (jac_dense(&dense, &xp)[row][3 * k] - jac_dense(&dense, &xm)[row][3 * k]) / (2.0 * e);
    let mut only = vec![0.0; lambda.len()];
    only[row] = 1.0;
    let h = hess_dense(&dense, &x, 0.0, &only)[3 * k][3 * k];
    assert!((fd - h).abs() < 1e-7, "fd {fd} vs {h}");
}

#[test]
fn sweeps_do_not_grow_with_the_chain() {
    let counts: Vec<(usize, usize)> = [50, 700]
        .iter()
        .map(|&nn| {
            let ad = AutoDiff::new(Chain {
                intervals: nn,
                sparse: true,
                terms: true,
            });
            (ad.jacobian_sweeps(), ad.hessian_sweeps())
        })
        .collect();
    assert_eq!(counts[0], counts[1], "sweep counts depend on N: {counts:?}");
    let (j, h) = counts[1];
    assert!(
        j <= 8 && h <= 40,
        "2103 variables: {j} Jacobian, {h} Hessian sweeps"
    );
}

#[test]
fn sparse_chain_solves_like_dense() {
    // 150 variables: big enough for `auto` to pick the sparse back-end.
    let p = Chain {
        intervals: 49,
        sparse: true,
        terms: true,
    };
    let opts = Options::default();
    let s = solve(&AutoDiff::new(p), &opts, None);
    assert!(s.status.is_success(), "{:?}", s.status);
    assert!(
        s.stats.sparse_kkt,
        "auto should pick sparse for n = {}",
        p.n_vars()
    );
    let dense = Options {
        linear_solver: solver::LinearSolverChoice::Dense,
        ..Options::default()
    };
    let d = solve(&AutoDiff::new(p), &dense, None);
    assert!(d.status.is_success() && !d.stats.sparse_kkt);
    assert!(
        (s.objective - d.objective).abs() <= 1e-7 * d.objective.abs().max(1.0),
        "{} vs {}",
        s.objective,
        d.objective
    );
    // Boundary conditions hold.
    let nd = 2 * p.intervals;
    assert!((s.g[nd] - 1.0).abs() < 1e-7 && s.g[nd + 2].abs() < 1e-7);
}
