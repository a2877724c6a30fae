//! Joint tracking (collocated partial feedback linearisation of `Bᵀq`): on
//! the planned orbit the error is zero and its input is the planned input;
//! off it, the joint error obeys `ë + k_d ė + k_p e = 0`; and it closes the
//! loop of a flat gait and of a collocation gait alike.

use cycles::{ControllerKind, Controllers, Gains, JointGains, PlannedGait, ShootingOptions};
use model_dsl::runtime::Model;
use planner::collocation::{self, CollocationSettings};
use planner::{GaitTrajectory, TrajectoryData};

fn flat() -> (models::Biped2, TrajectoryData) {
    let g = PlannedGait::from_json(include_str!("fixtures/biped2_stage4.json")).unwrap();
    let mut m = models::Biped2::default();
    m.set_parameter("eps", 0.07).unwrap();
    (m, g.data())
}

fn compass() -> (models::Compass, TrajectoryData) {
    let m = models::Compass::default();
    let plan = collocation::plan(&m, &CollocationSettings::default()).unwrap();
    let r = plan.stages.last().unwrap();
    assert!(r.feasible());
    let data = TrajectoryData::Collocation {
        scheme: r.layout.scheme,
        intervals: r.layout.intervals,
        reversal: r.layout.reversal,
        x: r.x.clone(),
    };
    (m, data)
}

/// At planned states the joint-tracking input is the planned input (to the
/// plan's own dynamic consistency `tol`), and off them the joint error's
/// acceleration is `−k_p e − k_d ė`.
fn on_and_off_the_orbit<M: Model>(
    m: &M,
    data: &TrajectoryData,
    tol: f64,
    times: impl Fn(usize) -> f64,
) {
    let tr = GaitTrajectory::<f64>::new(m, data).unwrap();
    let jg = JointGains { kp: 30.0, kd: 7.0 };
    let c =
        Controllers::planned(m, ControllerKind::JointTracking, data, Gains::default(), jg).unwrap();
    let n = m.dof();
    let b = m.input_map();
    let nu = b.len() / n;
    for k in 1..12 {
        let t = times(k);
        let p = tr.jet(m, t).unwrap();
        let u = c.f.input(m, t, &p.q, &p.dq).unwrap();
        for (a, w) in u.iter().zip(&p.u) {
            assert!(
                (a - w).abs() <= tol * (1.0 + w.abs()),
                "t = {t}: {u:?} vs {:?}",
                p.u
            );
        }
        // Off the orbit: perturb the state, and check ÿ = ÿ_d − k_p e − k_d ė.
        let q: Vec<f64> =
            p.q.iter()
                .enumerate()
                .map(|(i, v)| v + 0.01 * (i as f64 + 1.0))
                .collect();
        let dq: Vec<f64> = p.dq.iter().map(|v| v - 0.02).collect();
        let u = c.f.input(m, t, &q, &dq).unwrap();
        let ddq = collocation::dynamics::accelerations(m, &q, &dq, &u).unwrap();
        for j in 0..nu {
            let bt = |v: &[f64]| (0..n).map(|i| b[i * nu + j] * v[i]).sum::<f64>();
            let e = bt(&p.q) - bt(&q);
            let de = bt(&p.dq) - bt(&dq);
            let want = bt(&p.ddq) + jg.kd * de + jg.kp * e;
            assert!(
                (bt(&ddq) - want).abs() < 1e-9 * (1.0 + want.abs()),
                "t = {t}"
            );
        }
    }
}

#[test]
fn on_the_orbit_joint_tracking_applies_the_planned_input() {
    let (m, data) = flat();
    let period = GaitTrajectory::<f64>::new(&m, &data).unwrap().period();
    on_and_off_the_orbit(&m, &data, 1e-7, |k| period * k as f64 / 12.0);
    // Collocation satisfies the dynamics at its points (the nodes, here).
    let (m, data) = compass();
    let TrajectoryData::Collocation { x, intervals, .. } = &data else {
        unreachable!()
    };
    let (period, t_mid) = (x[0], x[1]);
    let half = intervals / 2;
    let node = move |k: usize| {
        if k <= half {
            t_mid * k as f64 / half as f64
        } else {
            t_mid + (period - t_mid) * (k - half) as f64 / half as f64
        }
    };
    on_and_off_the_orbit(&m, &data, 1e-9, node);
}

#[test]
fn joint_tracking_closes_the_loop_of_flat_and_collocation_gaits() {
    for (name, radius) in [
        ("biped2", {
            let (m, d) = flat();
            radius(&m, &d)
        }),
        ("compass", {
            let (m, d) = compass();
            radius(&m, &d)
        }),
    ] {
        assert!(radius.is_finite() && radius > 0.0, "{name}: {radius}");
    }
}

fn radius<M: Model>(m: &M, data: &TrajectoryData) -> f64 {
    let tr = GaitTrajectory::<f64>::new(m, data).unwrap();
    let c = Controllers::planned(
        m,
        ControllerKind::JointTracking,
        data,
        Gains::default(),
        JointGains::default_for(tr.period()),
    )
    .unwrap();
    let lc = cycles::find_limit_cycle(m, &c, &tr.start(), &ShootingOptions::default());
    assert_eq!(lc.status, cycles::Status::Converged, "{}", m.name());
    // The cycle is the planned one (the plan's own start, to the
    // re-simulation's accuracy).
    let d = lc
        .state
        .iter()
        .zip(tr.start())
        .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
    assert!(d < 1e-2, "{}: {d}", m.name());
    lc.spectral_radius
}
