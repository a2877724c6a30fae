//! The interpolant of a collocation solution between its points: on an
//! interval of length `h` with `f = (q̇, q̈)` at the points,
//!
//! * Hermite–Simpson: `z(τ) = z_k + f_k τ + ½(−3f_k + 4f_m − f_{k+1}) τ²/h
//!   + ⅓(2f_k − 4f_m + 2f_{k+1}) τ³/h²` (the cubic whose derivative is the
//!   quadratic through `f_k, f_m, f_{k+1}`), `u` the quadratic through
//!   `u_k, u_m, u_{k+1}`;
//! * trapezoid: `z(τ) = z_k + f_k τ + (f_{k+1} − f_k) τ²/(2h)`, `u` linear.

use super::dynamics;
use super::layout::{Layout, PointVars, Scheme};
use model_dsl::runtime::Model;

/// Coordinates, their rates and accelerations, and inputs at one time.
#[derive(Clone, Debug, PartialEq)]
pub struct Jet<D> {
    /// Coordinates `q`.
    pub q: Vec<D>,
    /// `q̇ = dq/dt`.
    pub dq: Vec<D>,
    /// `q̈ = d²q/dt²`.
    pub ddq: Vec<D>,
    /// Inputs `u`.
    pub u: Vec<D>,
}

/// A solution's points with their dynamics, ready to interpolate.
#[derive(Clone, Debug)]
pub struct Interpolant {
    layout: Layout,
    period: f64,
    t_mid: f64,
    /// Swing reversal time (`0` without it).
    t_rev: f64,
    /// Per point: state `z = (q, q̇)`, `f = (q̇, q̈)`, `u`.
    pts: Vec<(Vec<f64>, Vec<f64>, Vec<f64>)>,
}

impl Interpolant {
    /// From a decision vector; `None` if a point's mass matrix is singular.
    pub fn new<M: Model>(model: &M, layout: Layout, x: &[f64]) -> Option<Self> {
        let n = layout.dof;
        let mut pts = Vec::new();
        for p in 0..layout.points() {
            let w = layout.point(p);
            let v = PointVars::from_block(&x[w..w + layout.width()], n);
            let ddq = dynamics::accelerations(model, &v.q, &v.dq, &v.u)?;
            let z: Vec<f64> = v.q.iter().chain(&v.dq).copied().collect();
            let f: Vec<f64> = v.dq.iter().chain(&ddq).copied().collect();
            pts.push((z, f, v.u));
        }
        let (period, t_mid, t_rev) = layout.times(x);
        Some(Self {
            layout,
            period,
            t_mid,
            t_rev,
            pts,
        })
    }

    /// Step period.
    pub fn period(&self) -> f64 {
        self.period
    }
    /// Feet-passing time.
    pub fn t_mid(&self) -> f64 {
        self.t_mid
    }
    /// Swing reversal time (`0` without the reversal).
    pub fn t_rev(&self) -> f64 {
        self.t_rev
    }
    /// Start and length of interval `k`.
    pub fn interval(&self, k: usize) -> (f64, f64) {
        let (h, t0) = self.layout.interval(k, self.period, self.t_mid, self.t_rev);
        (t0, h)
    }

    /// The interval holding `t` (the last one whose start is `≤ t`, by
    /// bisection over [`Layout::interval`]'s starts) and `t`'s offset in it.
    fn locate(&self, t: f64) -> (usize, f64) {
        let (mut lo, mut hi) = (0, self.layout.intervals - 1);
        while lo < hi {
            let mid = (lo + hi).div_ceil(2);
            if self.interval(mid).0 <= t {
                lo = mid;
            } else {
                hi = mid - 1;
            }
        }
        let (t0, _) = self.interval(lo);
        (lo, (t - t0).max(0.0))
    }

    /// State `z = (q, q̇)` and input `u` at time `t ∈ [0, T]` (clamped).
    pub fn eval(&self, t: f64) -> (Vec<f64>, Vec<f64>) {
        let t = t.clamp(0.0, self.period);
        let (k, tau) = self.locate(t);
        let (_, h) = self.interval(k);
        let a = self.layout.node(k);
        let s = tau / h;
        match self.layout.scheme {
            Scheme::HermiteSimpson => {
                let (za, fa, ua) = &self.pts[a];
                let (_, fm, um) = &self.pts[a + 1];
                let (_, fb, ub) = &self.pts[a + 2];
                let z = (0..za.len())
                    .map(|i| {
                        za[i]
                            + fa[i] * tau
                            + 0.5 * (-3.0 * fa[i] + 4.0 * fm[i] - fb[i]) * tau * s
                            + (2.0 * fa[i] - 4.0 * fm[i] + 2.0 * fb[i]) / 3.0 * tau * s * s
                    })
                    .collect();
                // Lagrange basis on 0, ½, 1.
                let (la, lm, lb) = (
                    2.0 * (s - 0.5) * (s - 1.0),
                    -4.0 * s * (s - 1.0),
                    2.0 * s * (s - 0.5),
                );
                let u = (0..ua.len())
                    .map(|i| la * ua[i] + lm * um[i] + lb * ub[i])
                    .collect();
                (z, u)
            }
            Scheme::Trapezoid => {
                let (za, fa, ua) = &self.pts[a];
                let (_, fb, ub) = &self.pts[a + 1];
                let z = (0..za.len())
                    .map(|i| za[i] + fa[i] * tau + (fb[i] - fa[i]) * tau * s * 0.5)
                    .collect();
                let u = (0..ua.len())
                    .map(|i| (1.0 - s) * ua[i] + s * ub[i])
                    .collect();
                (z, u)
            }
        }
    }

    /// The coordinates, their rates and accelerations, and the input at `t`
    /// in any scalar type (a dual `t` differentiates through the time): `q`
    /// and `q̇` are the state interpolant's two parts ([`Interpolant::eval`]),
    /// `q̈ = d q̇/dt` (the quadratic through the dynamics' `q̈` at the points,
    /// so it equals the dynamics there). `q̇` equals `dq/dt` at the points
    /// and to the scheme's order between them. Outside `[0, T]` the first or
    /// last interval's polynomials continue.
    pub fn jet<D: model_dsl::runtime::Scalar>(&self, t: D) -> Jet<D> {
        let n = self.layout.dof;
        let (k, _) = self.locate(t.re().clamp(0.0, self.period));
        let (t0, h) = self.interval(k);
        let tau = t - t0;
        let s = tau / h;
        let a = self.layout.node(k);
        let mut j = Jet {
            q: Vec::with_capacity(n),
            dq: Vec::with_capacity(n),
            ddq: Vec::with_capacity(n),
            u: Vec::new(),
        };
        match self.layout.scheme {
            Scheme::HermiteSimpson => {
                let (za, fa, ua) = &self.pts[a];
                let (_, fm, um) = &self.pts[a + 1];
                let (_, fb, ub) = &self.pts[a + 2];
                for i in 0..2 * n {
                    let c2 = 0.5 * (-3.0 * fa[i] + 4.0 * fm[i] - fb[i]) / h;
                    let c3 = (2.0 * fa[i] - 4.0 * fm[i] + 2.0 * fb[i]) / (3.0 * h * h);
                    let z = tau * (tau * (tau * c3 + c2) + fa[i]) + za[i];
                    if i < n {
                        j.q.push(z);
                    } else {
                        j.dq.push(z);
                        j.ddq.push(tau * (tau * (3.0 * c3) + 2.0 * c2) + fa[i]);
                    }
                }
                let la = (s - 0.5) * (s - 1.0) * 2.0;
                let lm = s * (s - 1.0) * (-4.0);
                let lb = s * (s - 0.5) * 2.0;
                j.u = (0..ua.len())
                    .map(|i| la * ua[i] + lm * um[i] + lb * ub[i])
                    .collect();
            }
            Scheme::Trapezoid => {
                let (za, fa, ua) = &self.pts[a];
                let (_, fb, ub) = &self.pts[a + 1];
                for i in 0..2 * n {
                    let c2 = 0.5 * (fb[i] - fa[i]) / h;
                    let z = tau * (tau * c2 + fa[i]) + za[i];
                    if i < n {
                        j.q.push(z);
                    } else {
                        j.dq.push(z);
                        j.ddq.push(tau * (2.0 * c2) + fa[i]);
                    }
                }
                j.u = (0..ua.len())
                    .map(|i| (-s + 1.0) * ua[i] + s * ub[i])
                    .collect();
            }
        }
        j
    }

    /// The post-impact state `z(0) = (q⁺, q̇⁺)` (the first point).
    pub fn start(&self) -> &[f64] {
        &self.pts[0].0
    }

    /// The dense grid: every interval cut into `m` pieces (nodes included once).
    pub fn dense_times(&self, m: usize) -> Vec<f64> {
        let mut t = vec![0.0];
        for k in 0..self.layout.intervals {
            let (t0, h) = self.interval(k);
            t.extend((1..=m).map(|j| t0 + h * j as f64 / m as f64));
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_simpson_interpolant_hits_the_points_and_integrates_f() {
        // A free particle under constant "acceleration" (u only enters through
        // the data here): build points on z = (t³, 3t²) by hand; with and
        // without the reversal phase (non-uniform intervals).
        for (reversal, t_rev) in [(0, 0.0), (1, 0.3)] {
            let layout = Layout {
                dof: 1,
                inputs: 1,
                intervals: 4,
                scheme: Scheme::HermiteSimpson,
                reversal,
            };
            let (period, t_mid) = (2.0, 1.0);
            let mut pts = Vec::new();
            for p in 0..layout.points() {
                let t = layout.time(p, period, t_mid, t_rev);
                pts.push((
                    vec![t * t * t, 3.0 * t * t],
                    vec![3.0 * t * t, 6.0 * t],
                    vec![t * t],
                ));
            }
            let ip = Interpolant {
                layout,
                period,
                t_mid,
                t_rev,
                pts,
            };
            for &t in &[0.0, 0.2, 0.3, 0.5, 0.77, 1.0, 1.6, 2.0] {
                let (z, u) = ip.eval(t);
                // Cubic in z and quadratic in u are reproduced exactly.
                assert!((z[0] - t * t * t).abs() < 1e-12, "t = {t}: {z:?}");
                assert!((z[1] - 3.0 * t * t).abs() < 1e-12);
                assert!((u[0] - t * t).abs() < 1e-12);
            }
            assert_eq!(ip.dense_times(3).len(), 13);
            if reversal > 0 {
                // Interval 0 is [0, t_r], interval 1 [t_r, t_m].
                assert_eq!(ip.interval(0), (0.0, 0.3));
                assert!((ip.interval(1).0 - 0.3).abs() < 1e-15);
                assert!((ip.interval(1).1 - 0.7).abs() < 1e-15);
            }
        }
    }
}
