//! Two more Hock–Schittkowski problems towards the 105 of the standard
//! collection (hs013, hs025; see `hs_more_a.rs`). Formulas, bounds, starts
//! and optima from Hock & Schittkowski (1981) as distributed in
//! Schittkowski's collection; typed here.
//!
//! Typed and not kept (2026-12-21), because `transcription` rejected them:
//! hs070 (f at the published x* = (12.27695, 4.631788, 0.3128625, 2.029290)
//! evaluates to 1.078e-2, published f* 7.498464e-3; CUTEst's SIF header
//! calls the book's statement of problem 70 incorrect) and hs105 (with the
//! 235 observations, formula, x* and f* as in sif2jax's docstring and
//! OptimizationProblems.jl, f(x*) = 1136.670 against the published
//! 1138.416240, and the solver finds 1136.307 below both: the published pair
//! does not fit its own data). hs058's remembered x* is 2e-6
//! infeasible in x1² - x2 >= 0, so it was not typed. Not in the set at all:
//! hs067–hs069 (inner iterations, the normal distribution function), hs082,
//! hs094, hs115 (not in the collection as distributed), hs085, hs087–hs092
//! (non-smooth or defined by inner solves).
use crate::common;
use common::INF;

hs!(Hs013, x0: [-2, -2], xl: [0, 0], xu: [INF, INF], gl: [0], gu: [INF],
    f: |x| (x[0] - 2.0).powi(2) + x[1] * x[1],
    g: |x, g| { g[0] = (-x[0] + 1.0).powi(3) - x[1]; });

/// hs025's abscissae `u_i = 25 + (-50 ln(0.01 i))^(2/3)`, i = 1..99.
fn hs025_u(i: usize) -> f64 {
    25.0 + (-50.0 * (0.01 * i as f64).ln()).powf(2.0 / 3.0)
}
hs!(Hs025, x0: [100, 12.5, 3], xl: [0.1, 0, 0], xu: [100, 25.6, 5], gl: [], gu: [],
f: |x| {
    (1..=99).fold(x[0] * 0.0, |s, i| {
        // u_i - x2 > 0 on the box (u_99 = 25.63 > 25.6).
        let r = ((-x[1] + hs025_u(i)).powd(x[2]) / x[0]).neg().exp() - 0.01 * i as f64;
        s + r * r
    })
},
g: |x, g| {});

hs_set! {
    hs013: Hs013 => 1.0, [1, 0];
    hs025: Hs025 => 0.0, [50, 25, 1.5];
}

/// Problems of this file that reach f* with both back-ends (may only grow).
/// hs013 (MFCQ fails at the cusp (1, 0) of (1 - x1)³ >= x2) ends at
/// x1 = 1.0027, f = 0.99458: 1e-8-feasible in the relaxed bounds, since the
/// cube turns the 1e-8 relaxation into 2.7e-3 in x1; 5e-3 below f*, which
/// [`common::set::at_least_as_good`] does not count as a reach.
const EXPECTED: usize = 1;

#[test]
fn transcription() {
    let bad = common::set::transcription_failures(&entries());
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn reach_literature_optimum() {
    common::set::assert_reached(&entries(), EXPECTED);
}
