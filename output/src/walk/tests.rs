//! Walk frames of a hand-made collocation gait of the compass walker: a straight-line
//! path in `q` from the post-impact configuration to the pre-impact one on the ground
//! (Hermite–Simpson represents a path linear in `t` with constant `q̇` exactly).

use super::*;
use planner::collocation::Scheme;

/// Half the angle between the legs at impact, and the legs' length (compass.model).
const ALPHA: f64 = 0.3;
const LEG: f64 = 1.0;

/// The collocation decision vector `[T, t_m, w_0..w_8]` of 4 Hermite–Simpson intervals.
fn straight_gait(period: f64) -> TrajectoryData {
    use std::f64::consts::PI;
    let q_minus = [-ALPHA, PI + 2.0 * ALPHA];
    // The relabelling of compass.model: q1 = q1 + q2 - pi, q2 = 2 pi - q2.
    let q_plus = [q_minus[0] + q_minus[1] - PI, 2.0 * PI - q_minus[1]];
    let dq: Vec<f64> = (0..2).map(|i| (q_minus[i] - q_plus[i]) / period).collect();
    let mut x = vec![period, period / 2.0];
    for p in 0..9 {
        let s = p as f64 / 8.0;
        x.extend((0..2).map(|i| q_plus[i] + s * (q_minus[i] - q_plus[i])));
        x.extend(&dq);
        x.push(0.0);
    }
    TrajectoryData::Collocation {
        scheme: Scheme::HermiteSimpson,
        intervals: 4,
        reversal: 0,
        x,
    }
}

#[test]
fn each_step_ends_with_the_swing_foot_on_the_ground_a_step_ahead() {
    let m = models::Compass::default();
    let gait = GaitTrajectory::<f64>::new(&m, &straight_gait(0.8)).unwrap();
    let (steps, per_step) = (3, 10);
    let frames = trajectory_frames(&m, &gait, steps, per_step).unwrap();
    assert_eq!(frames.len(), steps * (per_step + 1));
    // The legs' opening 2 alpha puts the feet 2 l sin(alpha) apart; mirrored: +x.
    let step = 2.0 * LEG * ALPHA.sin();
    for k in 0..steps {
        let first = &frames[k * (per_step + 1)];
        let last = &frames[(k + 1) * (per_step + 1) - 1];
        assert!((first.t - 0.8 * k as f64).abs() < 1e-12);
        assert!((last.t - 0.8 * (k + 1) as f64).abs() < 1e-12);
        // The stance foot where the previous step's swing foot landed.
        assert!(
            (first.feet[0][0] - step * k as f64).abs() < 1e-9,
            "{first:?}"
        );
        let [x, z] = last.feet[1];
        assert!((x - step * (k + 1) as f64).abs() < 1e-9, "step {k}: {x}");
        assert!(z.abs() < 1e-9, "step {k}: swing foot at height {z}");
        // The model's figure: two legs, three mass dots (hip, two leg masses).
        assert_eq!(last.segments.len(), 2);
        assert_eq!(last.masses.len(), 3);
        // At the start of a step the swing foot is a step behind, on the ground.
        let [x0, z0] = first.feet[1];
        assert!((x0 - step * (k as f64 - 1.0)).abs() < 1e-9 && z0.abs() < 1e-9);
    }
    // Mid-step (q = (0, pi)) the hip is straight above the stance foot.
    let mid = &frames[per_step / 2];
    let hip = mid.masses[0];
    assert!(
        (hip[0] - 0.0).abs() < 1e-9 && (hip[1] - LEG).abs() < 1e-9,
        "{hip:?}"
    );
    // The figure renders.
    let gif = viz::animate_gif(&frames, &AnimationOptions::default()).unwrap();
    assert_eq!(&gif[..6], b"GIF89a");
}

#[test]
fn a_kneed_gait_draws_five_links_and_bad_input_is_an_error() {
    let m = models::KneedBiped::default();
    // A standing pose held for a step (constant q, zero velocity).
    let q = [-0.15, 0.0, 0.15, std::f64::consts::PI + 0.3, 0.0];
    let mut x = vec![0.6, 0.3];
    for _ in 0..9 {
        x.extend(q);
        x.extend([0.0; 5]);
        x.extend([0.0; 4]);
    }
    let data = TrajectoryData::Collocation {
        scheme: Scheme::HermiteSimpson,
        intervals: 4,
        reversal: 0,
        x,
    };
    let gait = GaitTrajectory::<f64>::new(&m, &data).unwrap();
    let frames = trajectory_frames(&m, &gait, 2, 4).unwrap();
    let f = &frames[0];
    assert_eq!(f.segments.len(), 5);
    use viz::Part::*;
    let parts: Vec<Part> = f.segments.iter().map(|s| s.part).collect();
    assert_eq!(parts, [Stance, Stance, Swing, Swing, Other]);
    // The stance knee at ls (sin q1, cos q1), mirrored.
    let knee = f.segments[0].to;
    assert!(
        (knee[0] + 0.4 * q[0].sin()).abs() < 1e-12 && (knee[1] - 0.4 * q[0].cos()).abs() < 1e-12
    );
    // The second step starts at the first one's swing foot.
    let foot = m.swing_foot(&q);
    assert!((frames[5].feet[0][0] + foot[0]).abs() < 1e-12);
    // A gait of another model (two coordinates on a five-coordinate model) is an error.
    let other = models::Compass::default();
    let g2 = GaitTrajectory::<f64>::new(&other, &straight_gait(0.8)).unwrap();
    let e = trajectory_frames(&m, &g2, 1, 4).unwrap_err().to_string();
    assert!(e.contains("expected 5 values for q, got 2"), "{e}");
}
