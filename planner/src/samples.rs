//! Dense samples of a planned step: everything the CSV, the figures and the
//! verification need, from the model's flat inverse.

use crate::gait::{self, Basis, Gait};
use model_dsl::runtime::{Model, ModelError};

/// One dense sample.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// Time.
    pub t: f64,
    /// `y, ẏ, ÿ, y⁽³⁾, y⁽⁴⁾`.
    pub y: [f64; 5],
    /// Coordinates.
    pub q: [f64; 2],
    /// Velocities.
    pub dq: [f64; 2],
    /// Accelerations.
    pub ddq: [f64; 2],
    /// Hip torque.
    pub u: f64,
    /// Swing-foot height `h`.
    pub h: f64,
    /// Swing-foot horizontal position (relative to the stance foot).
    pub foot_x: f64,
    /// Normal ground reaction `N`.
    pub normal: f64,
    /// Tangential ground reaction `F_T`.
    pub tangential: f64,
    /// The model's swing angle and its rate, `[φ, φ̇]` (`swing_angle` in the model
    /// file; NaN when it declares none).
    pub swing: [f64; 2],
}

impl Sample {
    /// The swing leg's absolute rate `φ̇` (forward is `> 0`; biped2: `q̇1 + q̇2`).
    pub fn swing_rate(&self) -> f64 {
        self.swing[1]
    }
    /// The swing leg's absolute angle `φ` from the downward vertical, as the model
    /// declares it (biped2: `q1 + q2 − π`).
    pub fn swing_angle(&self) -> f64 {
        self.swing[0]
    }
    /// The columns of a stage's sample table (`stageK.csv`), in the order of
    /// [`Sample::values`].
    pub const COLUMNS: [&'static str; 19] = [
        "t", "q1", "q2", "dq1", "dq2", "ddq1", "ddq2", "u", "y", "dy", "ddy", "d3y", "d4y", "h",
        "foot_x", "N", "F_T", "phi", "dphi",
    ];
    /// [`Sample::COLUMNS`] with the model's names: `q1, q2` → its two
    /// coordinates (and `dq1`, `ddq1`, … after them), `u` → its input.
    pub fn columns(coordinates: &[String], inputs: &[String]) -> Vec<String> {
        let name = |i: usize, default: &str| {
            coordinates
                .get(i)
                .cloned()
                .unwrap_or_else(|| default.to_string())
        };
        let (a, b) = (name(0, "q1"), name(1, "q2"));
        let u = inputs.first().cloned().unwrap_or_else(|| "u".into());
        Self::COLUMNS
            .iter()
            .map(|c| match *c {
                "q1" => a.clone(),
                "q2" => b.clone(),
                "dq1" => format!("d{a}"),
                "dq2" => format!("d{b}"),
                "ddq1" => format!("dd{a}"),
                "ddq2" => format!("dd{b}"),
                "u" => u.clone(),
                other => other.to_string(),
            })
            .collect()
    }
    /// The sample's values in the order of [`Sample::COLUMNS`].
    pub fn values(&self) -> [f64; 19] {
        [
            self.t,
            self.q[0],
            self.q[1],
            self.dq[0],
            self.dq[1],
            self.ddq[0],
            self.ddq[1],
            self.u,
            self.y[0],
            self.y[1],
            self.y[2],
            self.y[3],
            self.y[4],
            self.h,
            self.foot_x,
            self.normal,
            self.tangential,
            self.swing_angle(),
            self.swing_rate(),
        ]
    }
}

/// Evaluate the gait of `x` at normalised time `s`.
pub fn sample_at<M: Model>(model: &M, g: &Gait<f64>, s: f64) -> Result<Sample, ModelError> {
    let tr = &g.trajectory;
    let y = tr.eval(s);
    let p = model.flat_inverse(&y)?;
    let foot = model.swing_foot(&p.q);
    let f = model.ground_reaction(&p.q, &p.dq, &p.ddq);
    let swing = model.swing_angle(&p.q, &p.dq).unwrap_or([f64::NAN; 2]);
    Ok(Sample {
        t: s * tr.period(),
        y,
        q: [p.q[0], p.q[1]],
        dq: [p.dq[0], p.dq[1]],
        ddq: [p.ddq[0], p.ddq[1]],
        u: p.u[0],
        h: foot[1],
        foot_x: foot[0],
        normal: f[1],
        tangential: f[0],
        swing,
    })
}

/// `n + 1` uniform samples over the step, plus the exact nodes `t_m`.
pub fn dense<M: Model>(
    model: &M,
    basis: &Basis,
    x: &[f64],
    n: usize,
) -> Result<(Gait<f64>, Vec<Sample>), ModelError> {
    let g = gait::decode(model, basis, x)?;
    let mut s: Vec<f64> = (0..=n).map(|j| j as f64 / n as f64).collect();
    s.push(g.trajectory.s_mid());
    s.sort_by(f64::total_cmp);
    s.dedup();
    let out = s
        .iter()
        .map(|&s| sample_at(model, &g, s))
        .collect::<Result<_, _>>()?;
    Ok((g, out))
}
