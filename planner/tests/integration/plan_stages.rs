//! The staged plan from the report's guess, on the reference model
//! (release mode: a few seconds).

use model_dsl::runtime::Model;
use planner::plan::{guess_vector, run_stage, solver_options};
use planner::{GaitProblem, PlanSettings, ReferenceBiped2, Row, Stage};

#[test]
fn report_guess_is_nan_and_feasibility_makes_it_real() {
    let s = PlanSettings::default();
    let m = ReferenceBiped2::default();
    let g = guess_vector(&s);
    // At the report's guess the polynomial leaves |ÿ| < 1: states are NaN.
    let (_, dense) =
        planner::samples::dense(&m, &planner::Basis::from_settings(&s), &g, 400).unwrap();
    let max_ydd = dense.iter().map(|p| p.y[2].abs()).fold(0.0, f64::max);
    assert!(max_ydd > 1.5, "max |ydd| at the guess = {max_ydd}");
    assert!(dense.iter().any(|p| p.q[0].is_nan()));
    let r = run_stage(
        &m,
        &s,
        Stage::Feasibility,
        &g,
        &g,
        &solver_options(&s, Stage::Feasibility),
        None,
        0.0,
    )
    .unwrap();
    assert!(r.status.is_success(), "{:?}", r.status);
    assert!(r.verification.passed, "{:?}", r.verification.failures);
    assert!(
        r.samples
            .iter()
            .all(|p| p.q[0].is_finite() && p.u.is_finite())
    );
}

#[test]
fn stages_one_and_two_end_verified() {
    // At the default step (q1⁻ = −0.1) stages 0–2 converge and verify. (At
    // −0.2 stage 2 currently stops at its iteration limit, verified: the
    // outcome there depends on rounding, see the README's Planning section.)
    let s = PlanSettings::default();
    let m = ReferenceBiped2::default();
    let res = planner::plan(&m, &s, &[Stage::Feasibility, Stage::First, Stage::Second]).unwrap();
    for r in &res {
        assert!(
            r.feasible(),
            "stage {}: {:?} {:?}",
            r.stage.index(),
            r.status,
            r.verification.failures
        );
        let v = &r.verification.metrics;
        assert!(
            v.sim_max_deviation < 1e-6 && v.sim_periodicity_error < 1e-6,
            "{v:?}"
        );
        assert!(v.dense_intervals >= 10 * s.stages.grid);
    }
    // (38) is satisfied on the dense grid in stage 2.
    assert!(res[2].verification.metrics.max_dq1 <= 0.0);
}

#[test]
fn each_constraint_row_is_satisfied_or_active_at_stage_two() {
    // Stage 2's own rows hold at its solution (satisfied, some active); the
    // rows stage 2 does not impose are free (infinite bounds).
    let mut s = PlanSettings::default();
    s.constraints.q1_minus_fixed = Some(-0.2);
    let m = ReferenceBiped2::default();
    let res = planner::plan(&m, &s, &[Stage::Feasibility, Stage::First, Stage::Second]).unwrap();
    let x = &res[2].x;
    let p = GaitProblem::new(&m, &s, Stage::Second, x.clone(), guess_vector(&s)).unwrap();
    let mut g = vec![0.0; p.rows().len()];
    solver::Problem::constraints(&p, x.as_slice(), &mut g).unwrap();
    let mut imposed = std::collections::HashSet::new();
    for ((row, lo, hi), v) in p.rows().iter().zip(&g) {
        if lo.is_finite() || hi.is_finite() {
            imposed.insert(*row);
            assert!(
                *v >= lo - 1e-6 && *v <= hi + 1e-6,
                "{row:?}: {v} not in [{lo}, {hi}]"
            );
        }
    }
    for r in [Row::YddBound, Row::StanceRate, Row::MidFraction] {
        assert!(imposed.contains(&r), "{r:?} should be imposed in stage 2");
    }
    for r in [Row::SwingForward, Row::Normal, Row::Height, Row::PassFoot] {
        assert!(!imposed.contains(&r), "{r:?} should be free in stage 2");
    }
    // The step length is a fixed variable.
    assert!((x[planner::gait::Q1_MINUS] - s.constraints.q1_minus_fixed.unwrap()).abs() < 1e-6);
    // The model is the reference one.
    assert_eq!(m.name(), "biped2");
}

#[test]
fn bad_settings_are_errors_not_panics() {
    let m = ReferenceBiped2::default();
    let mut s = PlanSettings::default();
    s.constraints.period_max = -1.0;
    assert!(planner::plan(&m, &s, &Stage::ALL).is_err());
    let e = PlanSettings::from_toml("[guess]\nperiod = 0.0\n").unwrap_err();
    assert!(e.to_string().contains("guess.period"), "{e}");
    let e = PlanSettings::from_toml("[constraints]\nq1_minus_min = 0.2\nq1_minus_max = 0.1\n")
        .unwrap_err();
    assert!(e.to_string().contains("`constraints.q1_minus_max`"), "{e}");
    let e = PlanSettings::from_toml("unknown = 1\n").unwrap_err();
    assert!(e.to_string().contains("unknown"), "{e}");
}

#[test]
fn stage_three_and_the_final_stage_end_verified_on_the_derived_model() {
    // The default plan on the derived `models::Biped2`. Verified = every row
    // of the stage on the 20× dense grid, the re-simulation and the
    // periodicity check; the solver itself may stop at its iteration limit
    // (reported as such, never as converged).
    let s = PlanSettings::default();
    let m = models::Biped2::default();
    let res = planner::plan(&m, &s, &Stage::ALL).unwrap();
    for r in &res[3..] {
        assert!(
            r.verification.passed,
            "stage {}: {:?} {:?}",
            r.stage.index(),
            r.status,
            r.verification.failures
        );
        let v = &r.verification.metrics;
        assert!(
            v.min_swing_rate >= -s.verify.tol && v.max_back_rate <= s.verify.tol,
            "{v:?}"
        );
        assert!(
            v.swing_rate_after_impact < 0.0,
            "the swing leg starts backwards (momentum)"
        );
        assert!(v.back_swing >= 0.0);
        assert!(v.dense_intervals >= 10 * s.stages.grid);
        assert!(
            v.sim_max_deviation < 1e-6 && v.sim_periodicity_error < 1e-5,
            "{v:?}"
        );
        assert!(
            (r.x[planner::gait::Q1_MINUS] - s.constraints.q1_minus_fixed.unwrap()).abs() < 1e-6
        );
    }
    // Both converged (status Solved / SolvedToAcceptableLevel) and verified.
    assert!(res[3].feasible(), "{:?}", res[3].status);
    assert!(res[4].feasible(), "{:?}", res[4].status);
    // The final stage: all of (34)-(41) on the dense grid.
    let v = &res[4].verification.metrics;
    assert!(v.min_h >= -s.verify.tol, "{v:?}");
    assert!(v.min_normal >= 0.0, "{v:?}");
    assert!(v.max_dq1 <= s.verify.tol, "{v:?}");
    assert!(v.impulse[1] > 0.0 && v.lift_off_velocity >= 0.0, "{v:?}");
}

#[test]
fn swing_continuation_when_asked_ends_at_zero_relaxation_verified() {
    // The continuation is off by default (slower on the default gait); when
    // asked for it must relax the swing rows and end at the rows themselves.
    let mut s = PlanSettings::default();
    s.stages.swing_homotopy = 3;
    let m = ReferenceBiped2::default();
    let res = planner::plan(&m, &s, &Stage::ALL[..4]).unwrap();
    let third = &res[3];
    assert_eq!(third.stage, Stage::Third);
    let log = &third.homotopy;
    assert!(log.len() >= 2, "{log:?}");
    assert!(log[0].0 > 0.0, "first solve is relaxed: {log:?}");
    assert!(log.iter().any(|h| h.0 == 0.0), "reaches zero: {log:?}");
    assert!(
        third.verification.passed,
        "{:?}",
        third.verification.failures
    );
}

#[test]
fn a_plan_the_dynamics_cannot_follow_stops_the_simulation_with_a_reason() {
    // At the report's guess the states are not real for part of the step
    // (|ÿ| > 1): the planned input is NaN there and the integrator cannot
    // go on. It must stop and say where, not shrink its step forever.
    use planner::{SimOptions, simulate};
    let s = PlanSettings::default();
    let m = ReferenceBiped2::default();
    let g = guess_vector(&s);
    let gait = planner::gait::decode(&m, &planner::Basis::from_settings(&s), &g).unwrap();
    let r = simulate(&m, &gait, &SimOptions::default()).unwrap();
    let (t, why) = r.stopped.clone().expect("the simulation must stop early");
    assert!(t > 0.0 && t < gait.trajectory.period(), "t = {t}");
    assert!(why.contains("below"), "{why}");
    let few = SimOptions {
        max_steps: 3,
        ..SimOptions::default()
    };
    let r = simulate(&m, &gait, &few).unwrap();
    assert!(r.stopped.expect("budget").1.contains("attempts"));
}

#[test]
fn a_converged_stage_that_fails_between_the_points_is_solved_again_on_a_finer_grid() {
    // On 12 grid intervals the final stage converges, but (41) fails on the
    // dense grid between the points; doubling the grid (from the converged
    // point) removes it.
    let m = models::Biped2::default();
    let mut s = PlanSettings::default();
    s.stages.grid = 12;
    s.stages.max_grid = 12;
    let coarse = planner::plan(&m, &s, &Stage::ALL).expect("plan runs");
    let last = coarse.last().expect("stages");
    assert!(last.status.is_success(), "{:?}", last.status);
    assert!(
        !last.verification.passed,
        "the 12-interval final stage verified"
    );
    assert_eq!(last.grid, 12);
    s.stages.max_grid = 64;
    let fine = planner::plan(&m, &s, &Stage::ALL).expect("plan runs");
    let last = fine.last().expect("stages");
    assert!(
        last.feasible(),
        "{:?} {:?}",
        last.status,
        last.verification.failures
    );
    assert!(last.grid >= 24 && last.grid <= 64, "grid {}", last.grid);
    assert!(
        last.homotopy
            .iter()
            .any(|(_, what, _)| what.starts_with("grid ")),
        "{:?}",
        last.homotopy
    );
}

#[test]
fn a_stage_at_its_iteration_limit_is_polished_to_convergence() {
    // ε = 0.12, q1⁻ = −0.1: stage 1's L-BFGS solve stops at its limit; the
    // exact-Hessian polish under the monotone barrier converges (under the
    // adaptive rule it needed 779 iterations, more than `polish_iter`).
    let mut m = models::Biped2::default();
    m.set_parameter("eps", 0.12).unwrap();
    let mut s = PlanSettings::default();
    s.constraints.q1_minus_fixed = Some(-0.1);
    let r = planner::plan(&m, &s, &[Stage::Feasibility, Stage::First]).unwrap();
    let one = &r[1];
    let polish = one
        .homotopy
        .iter()
        .find(|(_, what, _)| what.starts_with("polish"))
        .expect("stage 1 stopped at its limit and was polished");
    assert!(polish.1.ends_with("Solved"), "{polish:?}");
    assert!(polish.2 < s.solver.polish_iter, "{polish:?}");
    assert!(
        one.status.is_success() && one.feasible(),
        "{:?}",
        one.status
    );
}

#[test]
fn a_stage_that_ends_where_the_nlp_does_not_evaluate_hands_on_its_start() {
    // With the exact Hessian, stage 1 of the default plan ends RestorationFailed
    // at a point where the flat inverse is not real on part of the grid (a NaN
    // objective). The next stage must start from a point that evaluates, not
    // fail at once with EvaluationError as every later stage did before.
    // (If the solver one day ends stage 1 elsewhere, the first assertion says so.)
    let m = models::Biped2::default();
    let mut s = PlanSettings::default();
    s.solver.hessian = solver::HessianApprox::Exact;
    let res = planner::plan(&m, &s, &[Stage::Feasibility, Stage::First, Stage::Second]).unwrap();
    assert!(
        res[1].objective.is_nan(),
        "stage 1 now ends at {}",
        res[1].objective
    );
    let r = &res[2];
    assert!(
        r.objective.is_finite() && r.iterations > 0,
        "stage 2: {:?}, {} iterations, objective {}",
        r.status,
        r.iterations,
        r.objective
    );
    assert!(r.verification.passed, "{:?}", r.verification.failures);
}
