//! The flat map against its seed and its derivatives against differences.

use super::map;
use super::nlp::FlatNlp;
use crate::collocation::interp::Interpolant;
use crate::collocation::layout::{Layout, Scheme};
use crate::collocation::plan as cplan;
use crate::collocation::settings::CollocationSettings;
use model_dsl::Interpreted;
use model_dsl::runtime::Model;
use solver::Nlp;

fn torso() -> Interpreted {
    Interpreted::from_source(
        "torso_counterweight.model",
        include_str!("../../../models/torso_counterweight.model"),
    )
    .unwrap()
}

/// The flat NLP's Jacobian and gradient against central differences, and the
/// projection's start against its seed, on torso_counterweight from collocation's
/// stage c0 (at its iteration limit: a seed that is not dynamically consistent).
#[test]
fn flat_nlp_derivatives_match_differences_and_the_projection_nears_the_seed() {
    let m = torso();
    let s = cplan::resolve(&m, &CollocationSettings::default());
    let (seed, _period) = cplan::first_stage(&m, &s).unwrap();
    let ip = Interpolant::new(&m, seed.layout, &seed.x).unwrap();
    let fv = super::plan::vars(
        &m,
        m.flat_class().unwrap(),
        &ip.start()[..3],
        super::plan::SEGMENTS[0],
    )
    .unwrap();
    let fitted = super::plan::fit(&m, &fv, &ip).unwrap();
    let layout = Layout {
        dof: 3,
        inputs: 2,
        intervals: 40,
        scheme: Scheme::HermiteSimpson,
        reversal: 0,
    };
    let mut starts: Vec<Vec<f64>> = (0..layout.points())
        .map(|p| ip.jet(layout.time(p, ip.period(), ip.t_mid(), 0.0)).q)
        .collect();
    let gap = |x: &[f64], starts: &mut Vec<Vec<f64>>| {
        let b = map::blocks(&m, &fv, &layout, x, starts).unwrap();
        let mut worst = 0.0f64;
        for (p, bp) in b.iter().enumerate() {
            let j = ip.jet(layout.time(p, ip.period(), ip.t_mid(), 0.0));
            for (a, b) in bp.iter().zip(&j.q) {
                worst = worst.max((a - b).abs());
            }
        }
        worst
    };
    let before = gap(&fitted, &mut starts.clone());
    let x = super::plan::project(&m, &fv, &layout, &ip, fitted, &mut starts);
    let after = gap(&x, &mut starts.clone());
    // The fit alone misses the coordinates by radians (the inverse magnifies the
    // seed's inconsistency); the projection brings them within a few hundredths.
    assert!(after < 0.1 && after < 0.1 * before, "{before} → {after}");
    let nlp = FlatNlp::new(
        &m,
        &s,
        fv.clone(),
        layout,
        0,
        x.clone(),
        (vec![], vec![]),
        starts.clone(),
    );
    let f0 = nlp.eval_f(&x).unwrap();
    let mut grad = vec![0.0; nlp.n_vars()];
    nlp.eval_grad_f(&x, &mut grad).unwrap();
    // Jacobian against central differences.
    let nc = nlp.n_cons();
    let n = nlp.n_vars();
    let mut jv = vec![0.0; nc * n];
    nlp.eval_jac_g(&x, &mut jv).unwrap();
    let mut g = vec![0.0; nc];
    let (lo, hi) = nlp.con_bounds();
    nlp.eval_g(&x, &mut g).unwrap();
    let viol = (0..nc)
        .map(|i| (lo[i] - g[i]).max(g[i] - hi[i]).max(0.0))
        .fold(0.0, f64::max);
    assert!(
        viol < 0.1 && f0.is_finite(),
        "start: violation {viol}, objective {f0}"
    );
    let mut worstj = 0.0f64;
    for v in 0..n {
        let h = 1e-6 * (1.0 + x[v].abs());
        let (mut a, mut bb) = (x.clone(), x.clone());
        a[v] += h;
        bb[v] -= h;
        let (mut ga, mut gb) = (vec![0.0; nc], vec![0.0; nc]);
        nlp.eval_g(&a, &mut ga).unwrap();
        nlp.eval_g(&bb, &mut gb).unwrap();
        let fd = (nlp.eval_f(&a).unwrap() - nlp.eval_f(&bb).unwrap()) / (2.0 * h);
        let e = (fd - grad[v]).abs() / (1.0 + fd.abs());
        assert!(
            e < 1e-5,
            "objective gradient, variable {v}: {fd} by differences, {} exact",
            grad[v]
        );
        for r in 0..nc {
            let fd = (ga[r] - gb[r]) / (2.0 * h);
            let e = (fd - jv[r * n + v]).abs() / (1.0 + fd.abs());
            worstj = worstj.max(e);
        }
    }
    assert!(
        worstj < 1e-4,
        "constraint Jacobian against differences: {worstj:e}"
    );
}
