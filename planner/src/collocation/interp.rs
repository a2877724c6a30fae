//! The one interpolant of a collocation solution: the trajectory the CSV
//! holds, verification checks, the re-simulation compares with, mesh
//! refinement carries over and the gait record differentiates.
//!
//! * `q`: per coordinate and interval `[t_k, t_{k+1}]` of length `h`, the
//!   quintic Hermite polynomial matching `q`, `q̇` and `q̈` at both nodes,
//!   `q̈` from the model's forward dynamics at the node's state and input.
//!   In `s = (t − t_k)/h`, with `Δ₀ = q_{k+1} − c₀ − c₁ − c₂`,
//!   `Δ₁ = h q̇_{k+1} − c₁ − 2c₂`, `Δ₂ = h² q̈_{k+1} − 2c₂`:
//!   `q(s) = Σ c_j s^j`, `c₀ = q_k`, `c₁ = h q̇_k`, `c₂ = h² q̈_k / 2`,
//!   `c₃ = 10Δ₀ − 4Δ₁ + Δ₂/2`, `c₄ = −15Δ₀ + 7Δ₁ − Δ₂`, `c₅ = 6Δ₀ − 3Δ₁ + Δ₂/2`
//!   (the solution of `c₃ + c₄ + c₅ = Δ₀`, `3c₃ + 4c₄ + 5c₅ = Δ₁`,
//!   `6c₃ + 12c₄ + 20c₅ = Δ₂`). `q̇ = dq/dt` and `q̈ = d²q/dt²` are its
//!   derivatives, so the three are one trajectory; it is C² across the nodes
//!   (both sides match the node's `q, q̇, q̈`) and equals the dynamics at every
//!   node.
//! * `u`: the scheme's own interpolant: Hermite–Simpson the quadratic through
//!   `u_k, u_m, u_{k+1}`, trapezoid linear.
//!
//! The Hermite–Simpson midpoint state does not enter `q`. It is the cubic
//! Hermite interpolant of the nodes' `(z, ż)` (the midpoint defect), accurate
//! to `O(h⁴)` only, while the nodes are accurate to the scheme's local
//! `O(h⁵)`; a degree-8 polynomial forced through the midpoint's `q, q̇, q̈`
//! as well turns that `O(h⁴)` into an `O(h²)` error of `q̈`. The quintic's
//! `q̈` error is `O(h³)` (the `O(h⁵)` mismatch of the node values over
//! `h²`). Measured on the default compass plan, the scaled dynamics residual
//! (`dynamics_residual`) at N = 20, 40, 80: 3.7e-4, 4.7e-5, 5.5e-6 with the
//! quintic, 4.3e-3, 1.1e-3, 2.7e-4 through the midpoints (whose per-interval
//! re-simulation deviation is also 10 to 100 times larger); see
//! `docs/results.md`, "Collocation accuracy".

use super::dynamics;
use super::layout::{Layout, PointVars, Scheme};
use model_dsl::runtime::{Model, Scalar};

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

/// One collocation point's data.
#[derive(Clone, Debug, PartialEq)]
struct Point {
    q: Vec<f64>,
    dq: Vec<f64>,
    /// From the forward dynamics at `(q, q̇, u)`.
    ddq: Vec<f64>,
    u: Vec<f64>,
}

/// A solution's points with their dynamics, ready to interpolate.
#[derive(Clone, Debug)]
pub struct Interpolant {
    layout: Layout,
    period: f64,
    t_mid: f64,
    /// Swing reversal time (`0` without it).
    t_rev: f64,
    pts: Vec<Point>,
    /// `(t_k, h_k)` per interval.
    spans: Vec<(f64, f64)>,
    /// Per interval, per coordinate: `c₀ … c₅` of `q(s)`.
    quintic: Vec<Vec<[f64; 6]>>,
    /// `(q, q̇)` at the start.
    start: Vec<f64>,
}

/// The quintic's coefficients in `s ∈ [0, 1]` on an interval of length `h`
/// from `(q, q̇, q̈)` at its ends (module docs), in any scalar type (the NLP
/// differentiates them in [`super::table::between`]).
pub fn quintic_coefficients<D: Scalar>(h: D, a: [D; 3], b: [D; 3]) -> [D; 6] {
    let (c0, c1, c2) = (a[0], h * a[1], h * h * a[2] * 0.5);
    let d0 = b[0] - c0 - c1 - c2;
    let d1 = h * b[1] - c1 - c2 * 2.0;
    let d2 = h * h * b[2] - c2 * 2.0;
    [
        c0,
        c1,
        c2,
        d0 * 10.0 - d1 * 4.0 + d2 * 0.5,
        d0 * (-15.0) + d1 * 7.0 - d2,
        d0 * 6.0 - d1 * 3.0 + d2 * 0.5,
    ]
}

/// `q, dq/dt, d²q/dt²` of `Σ c_j s^j` at `s = τ/h` (Horner).
fn quintic<D: Scalar>(c: &[f64; 6], s: D, h: f64) -> [D; 3] {
    let mut q = D::from(c[5]);
    for j in (0..5).rev() {
        q = q * s + c[j];
    }
    let mut d1 = D::from(5.0 * c[5]);
    for j in (1..5).rev() {
        d1 = d1 * s + j as f64 * c[j];
    }
    let mut d2 = D::from(20.0 * c[5]);
    for j in (2..5).rev() {
        d2 = d2 * s + (j * (j - 1)) as f64 * c[j];
    }
    [q, d1 / h, d2 / (h * h)]
}

impl Interpolant {
    /// From a decision vector; `None` if a point's mass matrix is singular.
    /// `None` too if `x` is not of `layout`'s size.
    pub fn new<M: Model>(model: &M, layout: Layout, x: &[f64]) -> Option<Self> {
        if x.len() != layout.n_vars() {
            return None;
        }
        let n = layout.dof;
        let mut pts = Vec::new();
        for p in 0..layout.points() {
            let w = layout.point(p);
            let v = PointVars::from_block(&x[w..w + layout.width()], n);
            let ddq = dynamics::accelerations(model, &v.q, &v.dq, &v.u)?;
            pts.push(Point {
                q: v.q,
                dq: v.dq,
                ddq,
                u: v.u,
            });
        }
        let (period, t_mid, t_rev) = layout.times(x);
        Some(Self::from_points(layout, (period, t_mid, t_rev), pts))
    }

    fn from_points(layout: Layout, times: (f64, f64, f64), pts: Vec<Point>) -> Self {
        let (period, t_mid, t_rev) = times;
        let n = layout.dof;
        let mut spans = Vec::with_capacity(layout.intervals);
        let mut quintic = Vec::with_capacity(layout.intervals);
        for k in 0..layout.intervals {
            let (h, t0) = layout.interval(k, period, t_mid, t_rev);
            let (a, b) = (&pts[layout.node(k)], &pts[layout.node(k) + layout.stride()]);
            quintic.push(
                (0..n)
                    .map(|i| {
                        quintic_coefficients(
                            h,
                            [a.q[i], a.dq[i], a.ddq[i]],
                            [b.q[i], b.dq[i], b.ddq[i]],
                        )
                    })
                    .collect(),
            );
            spans.push((t0, h));
        }
        let start = pts[0].q.iter().chain(&pts[0].dq).copied().collect();
        Self {
            layout,
            period,
            t_mid,
            t_rev,
            pts,
            spans,
            quintic,
            start,
        }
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
        self.spans[k]
    }

    /// The interval holding `t` (the last one whose start is `≤ t`, by
    /// bisection over the interval starts).
    fn locate(&self, t: f64) -> usize {
        let (mut lo, mut hi) = (0, self.layout.intervals - 1);
        while lo < hi {
            let mid = (lo + hi).div_ceil(2);
            if self.spans[mid].0 <= t {
                lo = mid;
            } else {
                hi = mid - 1;
            }
        }
        lo
    }

    /// State `z = (q, q̇)` and input `u` at time `t ∈ [0, T]` (clamped): the
    /// value parts of [`Interpolant::jet`].
    pub fn eval(&self, t: f64) -> (Vec<f64>, Vec<f64>) {
        let j = self.jet(t.clamp(0.0, self.period));
        (j.q.into_iter().chain(j.dq).collect(), j.u)
    }

    /// The coordinates, their rates and accelerations, and the input at `t`
    /// in any scalar type (a dual `t` differentiates through the time): `q`
    /// the quintic, `q̇ = dq/dt`, `q̈ = d²q/dt²` (module docs), `u` the
    /// scheme's polynomial. At the points `q̈` is the dynamics'. Outside
    /// `[0, T]` the first or last interval's polynomials continue.
    pub fn jet<D: Scalar>(&self, t: D) -> Jet<D> {
        let n = self.layout.dof;
        let k = self.locate(t.re().clamp(0.0, self.period));
        let (t0, h) = self.spans[k];
        let s = (t - t0) / h;
        let mut j = Jet {
            q: Vec::with_capacity(n),
            dq: Vec::with_capacity(n),
            ddq: Vec::with_capacity(n),
            u: Vec::new(),
        };
        for c in &self.quintic[k] {
            let [q, dq, ddq] = quintic(c, s, h);
            j.q.push(q);
            j.dq.push(dq);
            j.ddq.push(ddq);
        }
        let a = self.layout.node(k);
        j.u = match self.layout.scheme {
            Scheme::HermiteSimpson => {
                let (ua, um, ub) = (&self.pts[a].u, &self.pts[a + 1].u, &self.pts[a + 2].u);
                // Lagrange basis on 0, ½, 1.
                let la = (s - 0.5) * (s - 1.0) * 2.0;
                let lm = s * (s - 1.0) * (-4.0);
                let lb = s * (s - 0.5) * 2.0;
                (0..ua.len())
                    .map(|i| la * ua[i] + lm * um[i] + lb * ub[i])
                    .collect()
            }
            Scheme::Trapezoid => {
                let (ua, ub) = (&self.pts[a].u, &self.pts[a + 1].u);
                (0..ua.len())
                    .map(|i| (-s + 1.0) * ua[i] + s * ub[i])
                    .collect()
            }
        };
        j
    }

    /// The post-impact state `z(0) = (q⁺, q̇⁺)` (the first point).
    pub fn start(&self) -> &[f64] {
        &self.start
    }

    /// The dense grid: every interval cut into `m` pieces (nodes included once).
    pub fn dense_times(&self, m: usize) -> Vec<f64> {
        let mut t = vec![0.0];
        for &(t0, h) in &self.spans {
            t.extend((1..=m).map(|j| t0 + h * j as f64 / m as f64));
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual64;

    /// `p(t) = Σ a_j t^j` and its first two derivatives.
    fn poly(a: &[f64], t: f64) -> [f64; 3] {
        let mut r = [0.0; 3];
        for (j, &c) in a.iter().enumerate() {
            let j = j as i32;
            r[0] += c * t.powi(j);
            if j >= 1 {
                r[1] += c * j as f64 * t.powi(j - 1);
            }
            if j >= 2 {
                r[2] += c * (j * (j - 1)) as f64 * t.powi(j - 2);
            }
        }
        r
    }

    /// An interpolant on points sampled from the polynomials `qs` (one per
    /// coordinate, `q̈` their second derivative) and `u(t) = t²`.
    fn sampled(scheme: Scheme, reversal: usize, t_rev: f64, qs: &[&[f64]]) -> Interpolant {
        let layout = Layout {
            dof: qs.len(),
            inputs: 1,
            intervals: 4,
            scheme,
            reversal,
        };
        let (period, t_mid) = (2.0, 1.0);
        let pts = (0..layout.points())
            .map(|p| {
                let t = layout.time(p, period, t_mid, t_rev);
                let d: Vec<[f64; 3]> = qs.iter().map(|a| poly(a, t)).collect();
                Point {
                    q: d.iter().map(|v| v[0]).collect(),
                    dq: d.iter().map(|v| v[1]).collect(),
                    ddq: d.iter().map(|v| v[2]).collect(),
                    u: vec![t * t],
                }
            })
            .collect();
        Interpolant::from_points(layout, (period, t_mid, t_rev), pts)
    }

    const QUINTIC: [f64; 6] = [0.3, -1.2, 0.7, 0.9, -0.45, 0.11];
    const CUBIC: [f64; 4] = [-0.2, 0.5, 1.5, -0.4];

    #[test]
    fn a_quintic_is_reproduced_with_its_derivatives_on_uniform_and_uneven_grids() {
        for scheme in [Scheme::HermiteSimpson, Scheme::Trapezoid] {
            for (reversal, t_rev) in [(0, 0.0), (1, 0.3)] {
                let ip = sampled(scheme, reversal, t_rev, &[&QUINTIC, &CUBIC]);
                for &t in &[0.0, 0.2, 0.3, 0.5, 0.77, 1.0, 1.31, 1.6, 1.99, 2.0] {
                    let j = ip.jet(t);
                    for (i, a) in [&QUINTIC[..], &CUBIC[..]].iter().enumerate() {
                        let want = poly(a, t);
                        assert!((j.q[i] - want[0]).abs() < 1e-12, "t = {t}: {j:?}");
                        assert!((j.dq[i] - want[1]).abs() < 1e-11, "t = {t}: {j:?}");
                        assert!((j.ddq[i] - want[2]).abs() < 1e-10, "t = {t}: {j:?}");
                    }
                    let (z, u) = ip.eval(t);
                    assert_eq!(z, [j.q.clone(), j.dq.clone()].concat());
                    assert_eq!(u, j.u);
                    // u: the quadratic (Hermite–Simpson) is exact; linear is
                    // exact at the nodes only.
                    if scheme == Scheme::HermiteSimpson {
                        assert!((u[0] - t * t).abs() < 1e-12, "t = {t}: {u:?}");
                    }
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

    #[test]
    fn a_sextic_is_not_reproduced_between_the_nodes_only_at_them() {
        // The interpolant is degree 5: t⁶ is matched at the nodes (value and
        // two derivatives) and missed in between.
        let sextic = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
        let ip = sampled(Scheme::HermiteSimpson, 0, 0.0, &[&sextic]);
        let node = ip.jet(1.5);
        assert!((node.q[0] - 1.5f64.powi(6)).abs() < 1e-12);
        assert!((node.ddq[0] - 30.0 * 1.5f64.powi(4)).abs() < 1e-9);
        // On [1.5, 2]: f − p = f⁽⁶⁾/6! (t − t_k)³ (t − t_{k+1})³ with
        // f⁽⁶⁾ = 720, so p − f = s³ (1 − s)³ h⁶.
        let (t, h): (f64, f64) = (1.75, 0.5);
        let s: f64 = 0.5;
        let e = ip.jet(t).q[0] - t.powi(6);
        let want = s * s * s * (1.0 - s).powi(3) * h.powi(6);
        assert!((e - want).abs() < 1e-12, "error {e} vs {want}");
    }

    /// Points not on one polynomial (a generic solution): each interval's
    /// quintic is its own, joined at the nodes.
    fn generic(scheme: Scheme) -> Interpolant {
        let layout = Layout {
            dof: 2,
            inputs: 1,
            intervals: 6,
            scheme,
            reversal: 0,
        };
        let (period, t_mid): (f64, f64) = (1.3, 0.6);
        let pts = (0..layout.points())
            .map(|p| {
                let t = layout.time(p, period, t_mid, 0.0);
                Point {
                    q: vec![(2.0 * t).sin(), t.exp() - 0.1 * p as f64],
                    dq: vec![(3.0 * t).cos(), 0.3 * (p % 3) as f64],
                    ddq: vec![-t, 1.0 + 0.2 * p as f64],
                    u: vec![(p as f64).sqrt()],
                }
            })
            .collect();
        Interpolant::from_points(layout, (period, t_mid, 0.0), pts)
    }

    #[test]
    fn rates_and_accelerations_are_the_time_derivatives_by_dual_numbers() {
        for scheme in [Scheme::HermiteSimpson, Scheme::Trapezoid] {
            let ip = generic(scheme);
            for k in 0..40 {
                let t = ip.period() * (k as f64 + 0.5) / 40.0;
                let j = ip.jet(Dual64::new(t, 1.0));
                let f = ip.jet(t);
                for i in 0..2 {
                    assert!((j.q[i].eps - f.dq[i]).abs() < 1e-10, "t = {t}");
                    assert!((j.dq[i].eps - f.ddq[i]).abs() < 1e-9, "t = {t}");
                    assert_eq!(j.q[i].re, f.q[i]);
                }
                assert!((j.u[0].re - f.u[0]).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn the_interpolant_is_c2_across_nodes_and_hits_the_point_data() {
        let ip = generic(Scheme::HermiteSimpson);
        for k in 1..ip.layout.intervals {
            let (t0, h) = ip.interval(k);
            let a = &ip.pts[ip.layout.node(k)];
            let left = ip.quintic[k - 1]
                .iter()
                .map(|c| quintic(c, 1.0, ip.interval(k - 1).1));
            let right = ip.quintic[k].iter().map(|c| quintic(c, 0.0, h));
            for (i, (l, r)) in left.zip(right).enumerate() {
                let want = [a.q[i], a.dq[i], a.ddq[i]];
                for d in 0..3 {
                    assert!((l[d] - want[d]).abs() < 1e-10, "node {k}, q{i}, d{d}");
                    assert!((r[d] - want[d]).abs() < 1e-12, "node {k}, q{i}, d{d}");
                }
            }
            assert_eq!(ip.jet(t0).ddq, a.ddq);
        }
        assert_eq!(
            ip.start(),
            [ip.pts[0].q.clone(), ip.pts[0].dq.clone()].concat()
        );
    }
}
