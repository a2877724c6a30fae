//! Virtual constraints from a planned gait: the planned orbit is the closed
//! loop's cycle, its dominant multiplier is the zero dynamics' `δ_zero²`
//! (computed independently, by the momentum formula) and the others shrink
//! as the gains grow; `t(θ)` inverts the plan's phase with the exact
//! derivative; a gait whose phase turns is refused with the time.

use cycles::virtual_constraints::{VirtualConstraints, default_phase};
use cycles::{
    ControlError, ControllerKind, Controllers, Gains, JointGains, PhaseError, PlannedGait,
    ShootingOptions, delta_zero_squared,
};
use model_dsl::runtime::Model;
use num_dual::Dual64;
use planner::{GaitTrajectory, TrajectoryData};

fn biped2() -> (models::Biped2, TrajectoryData) {
    let g = PlannedGait::from_json(include_str!("fixtures/biped2_stage4.json")).unwrap();
    let mut m = models::Biped2::default();
    m.set_parameter("eps", 0.07).unwrap();
    (m, g.data())
}

#[test]
fn the_dominant_multiplier_is_delta_zero_squared_and_the_rest_shrink_with_the_gains() {
    let (m, data) = biped2();
    let tr = GaitTrajectory::<f64>::new(&m, &data).unwrap();
    let d2 = delta_zero_squared(&m, &tr, &default_phase(&m))
        .unwrap()
        .unwrap();
    assert!(d2 > 0.5 && d2 < 1.0, "δ_zero² = {d2}");
    let mut rest = Vec::new();
    for pole in [2.0, 20.0] {
        let c = Controllers::planned(
            &m,
            ControllerKind::VirtualConstraints,
            &data,
            Gains::default(),
            JointGains::from_pole(pole),
        )
        .unwrap();
        let lc = cycles::find_limit_cycle(&m, &c, &tr.start(), &ShootingOptions::default());
        assert_eq!(lc.status, cycles::Status::Converged);
        // The planned post-impact state is the cycle's.
        let d = lc
            .state
            .iter()
            .zip(tr.start())
            .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
        assert!(d < 1e-6, "pole {pole}: the cycle is {d} from the plan");
        let mods: Vec<f64> = lc
            .multipliers
            .iter()
            .map(|[re, im]| re.hypot(*im))
            .collect();
        assert!(
            (mods[0] - d2).abs() < 1e-4,
            "pole {pole}: {mods:?} vs δ_zero² {d2}"
        );
        rest.push(mods[1]);
    }
    assert!(rest[1] < 0.1 * rest[0], "{rest:?}");
}

#[test]
fn the_phase_is_inverted_with_its_exact_derivative() {
    let (m, data) = biped2();
    let tr = GaitTrajectory::<Dual64>::new(&m, &data).unwrap();
    let vc = VirtualConstraints::new(
        &m,
        tr.clone(),
        default_phase(&m),
        JointGains::from_pole(4.0),
    )
    .unwrap();
    for s in [0.1, 0.45, 0.9] {
        let t = s * tr.period();
        let p = tr.jet(&m, Dual64::from(t)).unwrap();
        let theta = Dual64::new(p.q[0].re, 1.0);
        let j = vc.at_phase(&m, theta).unwrap();
        assert!((j.q[0].re - p.q[0].re).abs() < 1e-12);
        assert!((j.q[1].re - p.q[1].re).abs() < 1e-9, "t = {t}");
        // d q₂/dθ = q̇₂ / θ̇.
        let want = p.dq[1].re / p.dq[0].re;
        assert!((j.q[1].eps - want).abs() < 1e-8 * (1.0 + want.abs()));
    }
}

#[test]
fn a_gait_whose_phase_turns_is_refused_with_the_time() {
    let m = models::Compass::default();
    let plan = planner::collocation::plan(&m, &Default::default()).unwrap();
    let r = plan.stages.last().unwrap();
    let data = TrajectoryData::Collocation {
        scheme: r.layout.scheme,
        intervals: r.layout.intervals,
        reversal: r.layout.reversal,
        x: r.x.clone(),
    };
    // The default compass plan's stance leg stops mid-step (q̇1 changes sign).
    let turns = r
        .dense
        .windows(2)
        .find(|w| w[0].dq[0].signum() != w[1].dq[0].signum());
    let at = turns.expect("the stance rate changes sign")[0].t;
    let e = Controllers::planned(
        &m,
        ControllerKind::VirtualConstraints,
        &data,
        Gains::default(),
        JointGains::from_pole(4.0),
    )
    .unwrap_err();
    let ControlError::Phase(PhaseError::NotMonotone { t, .. }) = &e else {
        panic!("{e}")
    };
    assert!((t - at).abs() < 0.02 * r.x[0], "{t} vs {at}");
    assert!(e.to_string().contains("θ = q1"), "{e}");
}
