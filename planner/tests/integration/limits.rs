//! The model's own rows in the collocation table: joint limits (`limit q in [lo, hi]`)
//! at every point and checked between them, the swing rows (41) on the declared
//! `swing_angle` (not imposed without one, and the verification says so), and the
//! per-interval re-simulation that decides the defects.

use model_dsl::Interpreted;
use model_dsl::runtime::Model;
use planner::collocation::table::{self, Func, ModelRows, PointState};
use planner::collocation::{self, CollocationNlp, CollocationSettings};
use solver::Nlp;

fn start<M: Model>(
    m: &M,
    s: &CollocationSettings,
) -> (CollocationSettings, collocation::Layout, Vec<f64>) {
    let s = collocation::plan::resolve(m, s);
    let (x, _) = collocation::plan::start(m, &s).expect("start");
    (s.clone(), collocation::plan::layout(m, &s), x)
}

#[test]
fn joint_limits_are_rows_at_every_point_and_checked_between_them() {
    let m = models::KneedBiped::default();
    let (s, l, mut x) = start(&m, &CollocationSettings::default());
    let nlp = CollocationNlp::new(&m, &s, l, 0, x.clone(), (vec![], vec![]));
    let (lo, hi) = nlp.con_bounds();
    let limits: Vec<(f64, f64)> = nlp
        .rows()
        .iter()
        .enumerate()
        .filter(|(_, r)| nlp.table()[r.spec].name == "joint_limit")
        .map(|(i, _)| (lo[i], hi[i]))
        .collect();
    // Two boxes (stance knee q2 ≥ 0, swing knee q5 ≤ 0) at every point, from stage 0.
    assert_eq!(limits.len(), 2 * l.points());
    assert_eq!(
        limits.iter().filter(|b| **b == (0.0, 2.5)).count(),
        l.points()
    );
    assert_eq!(
        limits.iter().filter(|b| **b == (-2.5, 0.0)).count(),
        l.points()
    );
    // The straight-legged start holds them at its points; between them the
    // quintic through its `q̈` (the dynamics', which the straight line is no
    // motion of) bends the knees by O(h² q̈), a little. A swing knee bent
    // backwards at one node fails the dense check by the amount, named with
    // its coordinate and box.
    let mut g = vec![0.0; nlp.n_cons()];
    nlp.eval_g(&x, &mut g).unwrap();
    for (r, info) in nlp.rows().iter().enumerate() {
        if nlp.table()[info.spec].name == "joint_limit" {
            assert!(lo[r] <= g[r] && g[r] <= hi[r], "row {r}: {}", g[r]);
        }
    }
    let (v, _) = collocation::verify::verify(&m, &s, l, 0, &x).unwrap();
    assert!(
        v.rows
            .iter()
            .filter(|r| r.name == "joint_limit")
            .all(|r| r.worst < 1e-2)
    );
    let node = l.node(l.intervals / 4);
    x[l.point(node) + 4] = 0.1;
    let (v, _) = collocation::verify::verify(&m, &s, l, 0, &x).unwrap();
    let worst = v
        .rows
        .iter()
        .filter(|r| r.name == "joint_limit")
        .map(|r| r.worst)
        .fold(f64::NEG_INFINITY, f64::max);
    // At least the node's excess (the quintic around it may add a little).
    assert!((0.1 - 1e-12..0.101).contains(&worst), "{worst}");
    assert!(
        v.failures
            .iter()
            .any(|f| f.starts_with("joint_limit q5 in [-2.5, 0]: violated by 1.000e-1")),
        "{:?}",
        v.failures
    );
    // A model without limits has no such row.
    let c = models::Compass::default();
    assert!(ModelRows::of(&c).limits.is_empty());
    let t = table::table(&CollocationSettings::default(), &ModelRows::of(&c));
    assert!(t.iter().all(|r| r.name != "joint_limit"));
}

/// The `joint_limit_between` rows are the written trajectory (the quintic
/// of [`collocation::interp`]) at the fractions [`table::BETWEEN`] of every
/// interval, with exact derivatives; a node on the bound with a rate across
/// it holds every point row and breaks the rows between.
#[test]
fn joint_limits_hold_on_the_quintic_between_the_nodes() {
    let m = models::KneedBiped::default();
    let (s, l, x0) = start(&m, &CollocationSettings::default());
    // Swing knee q5 (index 4) straight at node N/4 and at both neighbouring
    // midpoints, moving at +1 rad/s across its bound `q5 ≤ 0`.
    let k = l.intervals / 4;
    let mut x = x0.clone();
    for p in [l.node(k) - 1, l.node(k), l.node(k) + 1] {
        x[l.point(p) + 4] = 0.0;
    }
    x[l.point(l.node(k)) + l.dof + 4] = 1.0;
    let nlp = CollocationNlp::new(&m, &s, l, 0, x.clone(), (vec![], vec![]));
    let (lo, hi) = nlp.con_bounds();
    let between: Vec<usize> = (0..nlp.n_cons())
        .filter(|&r| nlp.table()[nlp.rows()[r].spec].name == "joint_limit_between")
        .collect();
    // Two limited coordinates, every interval, every fraction.
    assert_eq!(between.len(), 2 * l.intervals * table::BETWEEN.len());
    // (interval, coordinate) of the broken rows between the nodes of `x`,
    // each row checked against the interpolant.
    let broken = |x: &[f64]| {
        let mut g = vec![0.0; nlp.n_cons()];
        nlp.eval_g(x, &mut g).unwrap();
        let ip = collocation::interp::Interpolant::new(&m, l, x).unwrap();
        let mut out = Vec::new();
        for &r in &between {
            let info = nlp.rows()[r];
            let collocation::nlp::Loc::Interval(iv) = info.loc else {
                panic!("{info:?} is not on an interval");
            };
            let Func::JointLimitBetween(c) = nlp.table()[info.spec].func else {
                panic!("{info:?}");
            };
            let (t0, h) = ip.interval(iv);
            let q = ip.jet(t0 + table::BETWEEN[info.value] * h).q[c];
            assert!((g[r] - q).abs() < 1e-12, "row {r}: {} vs {q}", g[r]);
            if g[r] > hi[r] || g[r] < lo[r] {
                out.push((iv, c));
            }
        }
        // Every point row holds.
        for (r, info) in nlp.rows().iter().enumerate() {
            if nlp.table()[info.spec].name == "joint_limit" {
                assert!(lo[r] <= g[r] && g[r] <= hi[r], "row {r}: {}", g[r]);
            }
        }
        out
    };
    // The straight-legged start already bends its knees between some nodes
    // (O(h² q̈)); the moving node adds rows on q5 beside it, and only there.
    let (before, after) = (broken(&x0), broken(&x));
    let new: Vec<_> = after.iter().filter(|b| !before.contains(b)).collect();
    assert!(new.contains(&&(k, 4)), "{new:?}");
    assert!(
        new.iter()
            .all(|&&(iv, c)| c == 4 && (iv == k || iv + 1 == k)),
        "{new:?}"
    );
    let (v, _) = collocation::verify::verify(&m, &s, l, 0, &x).unwrap();
    assert!(
        v.failures
            .iter()
            .any(|f| f.starts_with("joint_limit_between q5 in [-2.5, 0]: violated by")),
        "{:?}",
        v.failures
    );
    // The rows' Jacobian against central differences.
    let jac_s = nlp.jacobian_structure();
    let mut jv = vec![0.0; jac_s.len()];
    nlp.eval_jac_g(&x, &mut jv).unwrap();
    let mut checked = 0;
    for (&(r, c), &d) in jac_s.iter().zip(&jv) {
        if !between.contains(&r) || nlp.rows()[r].loc != collocation::nlp::Loc::Interval(k) {
            continue;
        }
        let e = 1e-6;
        let (mut xp, mut xm) = (x.clone(), x.clone());
        xp[c] += e;
        xm[c] -= e;
        let (mut gp, mut gm) = (vec![0.0; nlp.n_cons()], vec![0.0; nlp.n_cons()]);
        nlp.eval_g(&xp, &mut gp).unwrap();
        nlp.eval_g(&xm, &mut gm).unwrap();
        let fd = (gp[r] - gm[r]) / (2.0 * e);
        assert!(
            (fd - d).abs() < 1e-6 * (1.0 + fd.abs()),
            "row {r} col {c}: {d} vs {fd}"
        );
        checked += 1;
    }
    assert!(checked > 0);
}

#[test]
fn the_swing_rows_use_the_declared_swing_angle_or_are_not_imposed() {
    let mut s = CollocationSettings::default();
    s.constraints.swing_reversal = true;
    // compass declares φ = q1 + q2 − π: the row's value is its rate q̇1 + q̇2.
    let m = models::Compass::default();
    let p = PointState::new(&m, vec![-0.2, 3.4], vec![0.7, -1.9], vec![0.0]).unwrap();
    let mut out: Vec<f64> = Vec::new();
    Func::SwingRate.eval_point(&m, &s, &p, &mut out).unwrap();
    assert!((out[0] - (0.7 - 1.9)).abs() < 1e-15, "{out:?}");
    let names = |t: &[collocation::RowSpec]| t.iter().map(|r| r.name).collect::<Vec<_>>();
    let with = table::table(&s, &ModelRows::of(&m));
    assert!(names(&with).contains(&"swing_back") && names(&with).contains(&"swing_ahead"));
    // The same walker without a `swing_angle`: no swing rows, and a note saying so.
    let src = model_dsl::COMPASS_SOURCE
        .lines()
        .filter(|l| !l.starts_with("swing_angle"))
        .collect::<Vec<_>>()
        .join("\n");
    let bare = Interpreted::from_source("compass.model", &src).unwrap();
    assert!(!bare.has_swing_angle());
    let without = table::table(&s, &ModelRows::of(&bare));
    assert!(!names(&without).contains(&"swing_back"));
    assert!(!names(&without).contains(&"swing_ahead"));
    assert!(names(&without).contains(&"reversal_fraction"));
    let (s, l, x) = start(&bare, &s);
    let (v, _) = collocation::verify::verify(&bare, &s, l, 1, &x).unwrap();
    assert!(
        v.notes
            .iter()
            .any(|n| n.contains("not imposed") && n.contains("declares no `swing_angle`")),
        "{:?}",
        v.notes
    );
    // Without the setting, no note.
    let (s0, l0, x0) = start(&bare, &CollocationSettings::default());
    let (v0, _) = collocation::verify::verify(&bare, &s0, l0, 1, &x0).unwrap();
    assert!(v0.notes.iter().all(|n| !n.contains("swing_angle")));
}

#[test]
fn the_defects_are_decided_interval_by_interval() {
    // The straight-line start is no motion of the dynamics: every interval
    // re-simulated from it leaves it, and the defects row fails by that amount.
    let m = models::Compass::default();
    let (s, l, x) = start(&m, &CollocationSettings::default());
    let (v, _) = collocation::verify::verify(&m, &s, l, 0, &x).unwrap();
    let defects = v.rows.iter().find(|r| r.name == "defects").unwrap();
    assert!(!defects.passed);
    assert!(v.shooting.max_deviation > 1e-2, "{:?}", v.shooting);
    assert_eq!(defects.worst, v.shooting.max_deviation);
    let periodic = v.rows.iter().find(|r| r.name == "periodic").unwrap();
    assert_eq!(periodic.worst, v.shooting.periodicity_error);
    assert!(v.shooting.worst_interval < l.intervals);
}
