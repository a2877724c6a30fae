//! The structured first derivatives of the flat transcription
//! (`planner::structured`) against num-dual's sweep over every variable
//! (`solver::AutoDiff`), at a point where the flat inverse is finite,
//! for every stage, both trajectory families, every objective, with the
//! friction and speed rows on.

use planner::plan::{guess_vector, run_stage, solver_options};
use planner::structured::StructuredGait;
use planner::{BasisKind, GaitProblem, Objective, PlanSettings, Stage};
use solver::{AutoDiff, Nlp};

/// Stage 0 from the report's guess: a point where the states are real.
fn feasible_point(m: &models::Biped2, s: &PlanSettings) -> Vec<f64> {
    let g = guess_vector(s);
    let o = solver_options(s, Stage::Feasibility);
    let r = run_stage(m, s, Stage::Feasibility, &g, &g, &o, None, 0.0).unwrap();
    assert!(r.verification.passed, "{:?}", r.verification.failures);
    r.x
}

/// `|a − b| ≤ tol (1 + |b|)` entry by entry, with the worst entry named.
fn close(a: &[f64], b: &[f64], tol: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    let (i, e) = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / (1.0 + y.abs()))
        .enumerate()
        .fold((0, 0.0), |acc, (i, e)| if e > acc.1 { (i, e) } else { acc });
    assert!(
        e <= tol,
        "{what}: entry {i}: {} vs {} (rel {e:.2e})",
        a[i],
        b[i]
    );
}

fn compare(m: &models::Biped2, s: &PlanSettings, x: &[f64], label: &str) {
    for stage in Stage::ALL {
        let make = || GaitProblem::new(m, s, stage, x.to_vec(), x.to_vec()).unwrap();
        let (st, ad) = (StructuredGait::new(make()), AutoDiff::new(make()));
        let (n, mm) = (ad.n_vars(), ad.n_cons());
        let mut want = vec![0.0; n];
        ad.eval_grad_f(x, &mut want).unwrap();
        let (f, got) = st.objective_gradient(x).unwrap();
        assert!((f - ad.eval_f(x).unwrap()).abs() <= 1e-12 * (1.0 + f.abs()));
        close(
            &got,
            &want,
            1e-9,
            &format!("{label} stage {stage:?} gradient"),
        );
        // AutoDiff's Jacobian is dense too; compare through the pattern.
        let pat = ad.jacobian_structure();
        let mut vals = vec![0.0; pat.len()];
        ad.eval_jac_g(x, &mut vals).unwrap();
        let mut dense = vec![0.0; mm * n];
        for (&(i, j), v) in pat.iter().zip(&vals) {
            dense[i * n + j] += v;
        }
        let (g, jac) = st.constraint_jacobian(x).unwrap();
        let mut g_ad = vec![0.0; mm];
        ad.eval_g(x, &mut g_ad).unwrap();
        close(&g, &g_ad, 1e-13, &format!("{label} stage {stage:?} values"));
        close(
            &jac,
            &dense,
            1e-9,
            &format!("{label} stage {stage:?} Jacobian"),
        );
        // Hessian of the Lagrangian, multipliers of both signs and sizes.
        let lambda: Vec<f64> = (0..mm)
            .map(|i| (0.7 * i as f64 + 0.3).sin() * 2.0)
            .collect();
        // (Objective and constraint parts together: either wrong fails it.)
        for (sigma, lam) in [(0.8, lambda)] {
            let pat = ad.hessian_structure();
            let mut vals = vec![0.0; pat.len()];
            ad.eval_hess_lag(x, sigma, &lam, &mut vals).unwrap();
            let mut want = vec![0.0; n * n];
            for (&(i, j), v) in pat.iter().zip(&vals) {
                want[i * n + j] += v;
                if i != j {
                    want[j * n + i] += v;
                }
            }
            let got = st.lagrangian_hessian(x, sigma, &lam).unwrap();
            let what = format!("{label} stage {stage:?} Hessian σ={sigma}");
            close(&got, &want, 1e-8, &what);
        }
    }
}

#[test]
fn structured_derivatives_equal_the_full_sweep() {
    let m = models::Biped2::default();
    let mut s = PlanSettings::default();
    s.constraints.friction = Some(0.6);
    let x0 = feasible_point(&m, &s);
    // Off the optimum in every variable (s_r inside its bounds).
    let x: Vec<f64> = x0
        .iter()
        .enumerate()
        .map(|(i, v)| v + 1e-3 * (1.3 * i as f64 + 0.4).sin())
        .collect();
    for objective in [
        Objective::Energy,
        Objective::CostOfTransport,
        Objective::SampleSum,
    ] {
        s.stages.objective = objective;
        compare(&m, &s, &x, &format!("fourier {objective:?}"));
    }
    s.stages.objective = Objective::Energy;
    s.constraints.speed = Some(0.07);
    compare(&m, &s, &x, "fourier speed");
    // The B-spline family: the same curve, node conditions as rows.
    let mut sp = s.clone();
    sp.basis.kind = BasisKind::Bspline;
    let fourier = planner::seed_basis::FourierBasis::new(s.basis.fourier_terms);
    let planner::Basis::Spline(b) = planner::Basis::from_settings(&sp) else {
        panic!("bspline settings give a spline basis")
    };
    let xs = planner::gait::fit_spline(&m, &fourier, &b, &x).unwrap();
    compare(&m, &sp, &xs, "bspline");
}
