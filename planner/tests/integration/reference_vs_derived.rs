//! The hand-derived reference biped2 and the derived `models::Biped2` agree.

use model_dsl::runtime::Model;
use planner::ReferenceBiped2;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};

fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-10 * (1.0 + a.abs().max(b.abs())),
        "{what}: reference {a} vs derived {b}"
    );
}

/// One random state: `q, q̇, q̈`, a fourth flat derivative and a pre-impact `q1`.
type State = ([f64; 2], [f64; 2], [f64; 2], f64, f64);

fn states() -> impl Strategy<Value = State> {
    (
        (-0.8..0.8f64, 2.0..4.2f64),
        (-2.0..2.0f64, -3.0..3.0f64),
        (-2.0..2.0f64, -3.0..3.0f64),
        -1.0..1.0f64,
        -0.6..-0.05f64,
    )
        .prop_map(|(q, dq, ddq, y4, q1)| ([q.0, q.1], [dq.0, dq.1], [ddq.0, ddq.1], y4, q1))
}

#[test]
fn agree_at_random_states() {
    let r = ReferenceBiped2::default();
    let d = models::Biped2::default();
    assert_eq!(d.parameters(), r.parameters());
    let config = Config {
        cases: 200,
        rng_seed: RngSeed::Fixed(7),
        failure_persistence: None,
        ..Config::default()
    };
    // A failure is shrunk to the smallest state found and reported.
    let run = TestRunner::new(config).run(&states(), |(q, dq, ddq, y4, q1)| {
        for (a, b) in r.mass_matrix(&q).iter().zip(d.mass_matrix(&q)) {
            close(*a, b, "D");
        }
        for (a, b) in r.bias(&q, &dq).iter().zip(d.bias(&q, &dq)) {
            close(*a, b, "bias");
        }
        close(r.kinetic_energy(&q, &dq), d.kinetic_energy(&q, &dq), "T");
        let (fr, fd) = (r.swing_foot(&q), d.swing_foot(&q));
        close(fr[0], fd[0], "foot x");
        close(fr[1], fd[1], "foot z");
        let (gr, gd) = (
            r.ground_reaction(&q, &dq, &ddq),
            d.ground_reaction(&q, &dq, &ddq),
        );
        close(gr[0], gd[0], "F_T");
        close(gr[1], gd[1], "N");
        let (yr, yd) = (
            r.flat_derivatives(&q, &dq).unwrap(),
            d.flat_derivatives(&q, &dq).unwrap(),
        );
        for k in 0..4 {
            close(yr[k], yd[k], "flat derivatives");
        }
        let y = [yr[0], yr[1], yr[2], yr[3], y4];
        let (pr, pd) = (r.flat_inverse(&y).unwrap(), d.flat_inverse(&y).unwrap());
        for i in 0..2 {
            close(pr.q[i], pd.q[i], "q");
            close(pr.dq[i], pd.dq[i], "dq");
            close(pr.ddq[i], pd.ddq[i], "ddq");
        }
        close(pr.u[0], pd.u[0], "u");
        // Impact on the switching surface.
        let qs = [q1, std::f64::consts::PI - 2.0 * q1];
        let (ir, id) = (r.impact(&qs, &dq).unwrap(), d.impact(&qs, &dq).unwrap());
        for i in 0..2 {
            close(ir.q_plus[i], id.q_plus[i], "q+");
            close(ir.dq_plus[i], id.dq_plus[i], "dq+");
            close(ir.impulse[i], id.impulse[i], "impulse");
            close(
                ir.trailing_foot_velocity[i],
                id.trailing_foot_velocity[i],
                "trailing foot",
            );
        }
        Ok(())
    });
    if let Err(e) = run {
        panic!("{e}");
    }
}
