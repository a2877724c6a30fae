//! The second-order check (`common/second_order.rs`) used by
//! `examples/second_order.rs` to classify the points the solver reaches.
use crate::common;
use common::INF;
use common::second_order::analyse;

// A saddle the iterates cannot leave: ∂f/∂x2 = -2 x2 vanishes on x2 = 0,
// where they start, so Newton steps go straight to the origin.
hs!(Saddle, x0: [1, 0], xl: [-INF, -INF], xu: [INF, INF], gl: [], gu: [],
    f: |x| x[0] * x[0] - x[1] * x[1], g: |x, g| {});
// The same saddle with x2 fixed by an equality: now a strict minimiser on
// the constraint (reduced Hessian = ∂²f/∂x1² = 2).
hs!(SaddleFixed, x0: [1, 0], xl: [-INF, -INF], xu: [INF, INF], gl: [0], gu: [0],
    f: |x| x[0] * x[0] - x[1] * x[1], g: |x, g| { g[0] = x[1]; });
// A vertex: min -x1 - x2 on the box [0, 1]², both bounds active at (1, 1).
hs!(Vertex, x0: [0.5, 0.5], xl: [0, 0], xu: [1, 1], gl: [], gu: [],
    f: |x| -x[0] - x[1], g: |x, g| {});

#[test]
fn saddle_is_reported() {
    let s = common::run(Saddle);
    assert!(s.status.is_success(), "{:?}", s.status);
    let r = analyse(&solver::AutoDiff::new(Saddle), &s, 1e-6);
    assert!(r.is_saddle(), "{}", r.describe());
    assert!((r.eigenvalues[0] + 2.0).abs() < 1e-8, "{:?}", r.eigenvalues);
}

#[test]
fn equality_removes_the_negative_curvature() {
    let s = common::run(SaddleFixed);
    let r = analyse(&solver::AutoDiff::new(SaddleFixed), &s, 1e-6);
    assert!(r.is_strict_minimiser(), "{}", r.describe());
    assert_eq!((r.rank, r.eigenvalues.len()), (1, 1));
    assert!((r.eigenvalues[0] - 2.0).abs() < 1e-8);
}

#[test]
fn vertex_has_empty_null_space() {
    let s = common::run(Vertex);
    let r = analyse(&solver::AutoDiff::new(Vertex), &s, 1e-6);
    assert_eq!(r.active.len(), 2, "{}", r.describe());
    assert!(r.eigenvalues.is_empty() && r.is_strict_minimiser());
}
