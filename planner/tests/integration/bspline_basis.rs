//! The B-spline trajectory basis (`[basis] kind = "bspline"`) on the reference
//! model: its start reproduces the report's guess, and the staged plan
//! with it, verified like every other plan (release mode: ~10 s).

use planner::plan::{guess_vector, start_vector};
use planner::{Basis, BasisKind, PlanSettings, ReferenceBiped2, Stage};

fn spline_settings() -> PlanSettings {
    let mut s = PlanSettings::default();
    s.basis.kind = BasisKind::Bspline;
    s
}

/// `max_s |a⁽ᵏ⁾ − b⁽ᵏ⁾| / max_s |b⁽ᵏ⁾|` for `k = 0 … 4` on 801 points.
fn relative_errors(a: &planner::Trajectory<f64>, b: &planner::Trajectory<f64>) -> [f64; 5] {
    let pts: Vec<([f64; 5], [f64; 5])> = (0..=800)
        .map(|j| {
            let s = j as f64 / 800.0;
            (a.eval(s), b.eval(s))
        })
        .collect();
    std::array::from_fn(|k| {
        let err = pts
            .iter()
            .map(|p| (p.0[k] - p.1[k]).abs())
            .fold(0.0, f64::max);
        let size = pts.iter().map(|p| p.1[k].abs()).fold(0.0, f64::max);
        err / size
    })
}

#[test]
fn the_least_squares_start_reproduces_the_guess() {
    let m = ReferenceBiped2::default();
    let s = spline_settings();
    let fourier = guess_vector(&s);
    let spline = start_vector(&m, &s).unwrap();
    assert_eq!(spline.len(), 10 + s.basis.spline_segments + 5);
    assert_eq!(&spline[..10], &fourier[..10]);
    let f = planner::gait::decode(
        &m,
        &Basis::from_settings(&PlanSettings::default()),
        &fourier,
    )
    .unwrap();
    let g = planner::gait::decode(&m, &Basis::from_settings(&s), &spline).unwrap();
    let rel = relative_errors(&g.trajectory, &f.trajectory);
    // The guess is the degree-11 Hermite polynomial through the report's
    // states: wild (|ÿ| up to 2, |y⁽⁴⁾| up to 625). Measured at m = 16
    // (node conditions exact), relative to each order's maximum: y 7.9e-4,
    // ẏ 5.0e-3, ÿ 2.8e-2, y⁽³⁾ 9.9e-2, y⁽⁴⁾ 0.21; it falls with m.
    let tol = [2e-3, 1e-2, 5e-2, 0.2, 0.4];
    for k in 0..5 {
        assert!(rel[k] < tol[k], "order {k}: relative error {:.2e}", rel[k]);
    }
    // The node rows hold at the start (constrained fit).
    let r = g
        .node_residuals()
        .iter()
        .map(|v| v.abs())
        .fold(0.0, f64::max);
    assert!(r < 1e-8, "node residual at the start {r:.2e}");
    // And it converges with the number of segments (a wrong fit would not).
    let mut fine = s.clone();
    fine.basis.spline_segments = 64;
    let x = start_vector(&m, &fine).unwrap();
    let g64 = planner::gait::decode(&m, &Basis::from_settings(&fine), &x).unwrap();
    let rel64 = relative_errors(&g64.trajectory, &f.trajectory);
    assert!(rel64[2] < 0.02 * rel[2], "{rel64:?} vs {rel:?}");
    assert!(rel64[4] < 0.2 * rel[4], "{rel64:?} vs {rel:?}");
}

#[test]
fn bspline_stages_through_three_and_their_verification() {
    let m = ReferenceBiped2::default();
    let s = spline_settings();
    let res = planner::plan(
        &m,
        &s,
        &[
            Stage::Feasibility,
            Stage::First,
            Stage::Second,
            Stage::Third,
        ],
    )
    .unwrap();
    // What holds at the default settings: stages 0–2 verified (stage 0 may
    // stop at its limit, stages 1–2 converge), node rows to 1e-6 included.
    for r in &res[..3] {
        assert!(
            r.verification.passed,
            "stage {}: {:?} {:?}",
            r.stage.index(),
            r.status,
            r.verification.failures
        );
        assert!(r.verification.metrics.node_residual <= s.verify.tol);
    }
    for r in &res[1..3] {
        assert!(r.feasible(), "stage {}: {:?}", r.stage.index(), r.status);
    }
    // Stage 3 (not asserted to verify: it does not, see the report). Its
    // node rows are checked like every row: a residual above the tolerance
    // is a reported failure.
    for r in &res {
        let v = &r.verification;
        let node_fail = v.failures.iter().any(|f| f.starts_with("node conditions"));
        assert_eq!(node_fail, v.metrics.node_residual > s.verify.tol, "{v:?}");
        assert_eq!(v.passed, v.failures.is_empty());
    }
    // A verified stage-2 gait with one coefficient moved by 1e-4 breaks the
    // node rows at s = 0 (B_0(0) = 1): verification must say so.
    let mut x = res[2].x.clone();
    x[10] += 1e-4;
    let (_, _, v) = planner::verify(&m, &s, Stage::Second, &x).unwrap();
    assert!(!v.passed);
    assert!(
        v.failures.iter().any(|f| f.starts_with("node conditions")),
        "{:?}",
        v.failures
    );
    assert!(v.metrics.node_residual >= 1e-4 * (1.0 - 1e-6));
}
