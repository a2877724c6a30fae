//! The decision vector of the collocation NLP.
//!
//! `x = [T, t_m, w_0, w_1, …, w_{P−1}]` with one block
//! `w_p = (q, q̇, u)` (`2n + n_u` values) per collocation point. Hermite–
//! Simpson has `P = 2N + 1` points (node `k` at `p = 2k`, the midpoint of
//! interval `k` at `p = 2k + 1`); trapezoid has the `P = N + 1` nodes.
//! The step is two phases of uniform intervals: `N_a = N/2` intervals on
//! `[0, t_m]` (post-impact to the feet passing) and `N − N_a` on
//! `[t_m, T]` (feet passing to the pre-impact state), so the passing is
//! the node `N_a` and `t_m` is a variable.
//!
//! With the swing reversal (`reversal = N_r > 0`, the report's (41) as
//! meant) the first phase is split once more at a third time variable
//! `t_r`: `x = [T, t_m, t_r, w_0, …]`, `N_r` uniform intervals on
//! `[0, t_r]` and `N_a − N_r` on `[t_r, t_m]`, so the reversal is the node
//! `N_r`.

use serde::{Deserialize, Serialize};

/// The collocation scheme.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Scheme {
    /// Hermite–Simpson (separated form): states and inputs at nodes and
    /// midpoints, cubic state and quadratic input interpolants, local error `O(h⁵)`.
    HermiteSimpson,
    /// Trapezoid: nodes only, quadratic state and linear input interpolants, `O(h³)`.
    Trapezoid,
}

/// Index of `T` in `x`.
pub const PERIOD: usize = 0;
/// Index of `t_m` in `x`.
pub const T_MID: usize = 1;
/// Index of `t_r` in `x` (only with the swing reversal).
pub const T_REV: usize = 2;

/// Sizes and index arithmetic of one collocation NLP.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layout {
    /// Degrees of freedom `n`.
    pub dof: usize,
    /// Inputs `n_u`.
    pub inputs: usize,
    /// Intervals `N` (even, ≥ 4).
    pub intervals: usize,
    /// The scheme.
    pub scheme: Scheme,
    /// Intervals `N_r` on `[0, t_r]` before the swing reversal (`0`: no
    /// reversal variable; else `1 ≤ N_r < N/2`).
    pub reversal: usize,
}

impl Layout {
    /// Values per point: `q, q̇, u`.
    pub fn width(&self) -> usize {
        2 * self.dof + self.inputs
    }
    /// Points per interval step (`2` for Hermite–Simpson, `1` for trapezoid).
    pub fn stride(&self) -> usize {
        match self.scheme {
            Scheme::HermiteSimpson => 2,
            Scheme::Trapezoid => 1,
        }
    }
    /// Number of collocation points `P`.
    pub fn points(&self) -> usize {
        self.stride() * self.intervals + 1
    }
    /// Variables before the first point block: `T, t_m` (and `t_r`).
    pub fn head(&self) -> usize {
        if self.reversal > 0 { 3 } else { 2 }
    }
    /// Number of decision variables.
    pub fn n_vars(&self) -> usize {
        self.head() + self.points() * self.width()
    }
    /// First variable of point `p`.
    pub fn point(&self, p: usize) -> usize {
        self.head() + p * self.width()
    }
    /// `(T, t_m, t_r)` of a decision vector (`t_r = 0` without the reversal).
    pub fn times<D: Copy + From<f64>>(&self, x: &[D]) -> (D, D, D) {
        let t_rev = if self.reversal > 0 {
            x[T_REV]
        } else {
            D::from(0.0)
        };
        (x[PERIOD], x[T_MID], t_rev)
    }
    /// Point index of the swing reversal (node `N_r`; `None` without it).
    pub fn reversal_point(&self) -> Option<usize> {
        (self.reversal > 0).then(|| self.node(self.reversal))
    }
    /// Point index of node `k`.
    pub fn node(&self, k: usize) -> usize {
        self.stride() * k
    }
    /// Intervals of the first phase `[0, t_m]`.
    pub fn phase_a(&self) -> usize {
        self.intervals / 2
    }
    /// Point index of the feet passing (node `N_a`).
    pub fn pass_point(&self) -> usize {
        self.node(self.phase_a())
    }
    /// The last point (pre-impact state).
    pub fn last(&self) -> usize {
        self.points() - 1
    }
    /// Whether point `p` lies in the second phase `(t_m, T]`.
    pub fn in_phase_b(&self, p: usize) -> bool {
        p > self.pass_point()
    }
    /// Interval length `h` of interval `k` and its start time, from `T`,
    /// `t_m` and `t_r` (ignored without the reversal).
    pub fn interval<D: model_dsl::runtime::Scalar>(
        &self,
        k: usize,
        period: D,
        t_mid: D,
        t_rev: D,
    ) -> (D, D) {
        let (na, nr) = (self.phase_a(), self.reversal);
        if k < nr {
            let h = t_rev / nr as f64;
            (h, h * k as f64)
        } else if k < na {
            let t0 = if nr > 0 { t_rev } else { D::from(0.0) };
            let h = (t_mid - t0) / (na - nr) as f64;
            (h, t0 + h * (k - nr) as f64)
        } else {
            let h = (period - t_mid) / (self.intervals - na) as f64;
            (h, t_mid + h * (k - na) as f64)
        }
    }
    /// Time of point `p`.
    pub fn time<D: model_dsl::runtime::Scalar>(
        &self,
        p: usize,
        period: D,
        t_mid: D,
        t_rev: D,
    ) -> D {
        let k = (p / self.stride()).min(self.intervals - 1);
        let (h, t0) = self.interval(k, period, t_mid, t_rev);
        t0 + h * ((p - self.stride() * k) as f64 / self.stride() as f64)
    }
}

/// One point's values `(q, q̇, u)`, borrowed from a slice of `x`.
#[derive(Clone, Debug)]
pub struct PointVars<D> {
    /// Coordinates.
    pub q: Vec<D>,
    /// Velocities.
    pub dq: Vec<D>,
    /// Inputs.
    pub u: Vec<D>,
}

impl<D: Copy> PointVars<D> {
    /// Split one point block `w = (q, q̇, u)`.
    pub fn from_block(w: &[D], dof: usize) -> Self {
        Self {
            q: w[..dof].to_vec(),
            dq: w[dof..2 * dof].to_vec(),
            u: w[2 * dof..].to_vec(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indices_and_times() {
        let l = Layout {
            dof: 2,
            inputs: 1,
            intervals: 6,
            scheme: Scheme::HermiteSimpson,
            reversal: 0,
        };
        assert_eq!(l.points(), 13);
        assert_eq!(l.n_vars(), 2 + 13 * 5);
        assert_eq!(l.pass_point(), 6);
        // t_m = 1 over 3 intervals, then 2 over 3 intervals.
        assert!((l.time(6, 3.0f64, 1.0, 0.0) - 1.0).abs() < 1e-15);
        assert!((l.time(1, 3.0f64, 1.0, 0.0) - 1.0 / 6.0).abs() < 1e-15);
        assert!((l.time(7, 3.0f64, 1.0, 0.0) - 4.0 / 3.0).abs() < 1e-15);
        assert!((l.time(12, 3.0f64, 1.0, 0.0) - 3.0).abs() < 1e-15);
        let t = Layout {
            scheme: Scheme::Trapezoid,
            ..l
        };
        assert_eq!(t.points(), 7);
        assert!((t.time(6, 3.0f64, 1.0, 0.0) - 3.0).abs() < 1e-15);
        assert!(!t.in_phase_b(3) && t.in_phase_b(4));
        // With the reversal: t_r = 0.2 over 1 interval, then 0.8 over 2.
        let r = Layout { reversal: 1, ..l };
        assert_eq!(r.n_vars(), 3 + 13 * 5);
        assert_eq!(r.point(0), 3);
        assert_eq!(r.reversal_point(), Some(2));
        assert_eq!(l.reversal_point(), None);
        assert!((r.time(2, 3.0f64, 1.0, 0.2) - 0.2).abs() < 1e-15);
        assert!((r.time(1, 3.0f64, 1.0, 0.2) - 0.1).abs() < 1e-15);
        assert!((r.time(3, 3.0f64, 1.0, 0.2) - 0.4).abs() < 1e-15);
        assert!((r.time(6, 3.0f64, 1.0, 0.2) - 1.0).abs() < 1e-15);
        assert!((r.time(7, 3.0f64, 1.0, 0.2) - 4.0 / 3.0).abs() < 1e-15);
        assert_eq!(r.times(&[3.0, 1.0, 0.2]), (3.0, 1.0, 0.2));
        assert_eq!(l.times(&[3.0, 1.0, 0.2]), (3.0, 1.0, 0.0));
    }
}
