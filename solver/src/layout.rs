//! The solver's internal problem form.
//!
//! Variables `w = (x, e)`: the user's `x` and "elementary" variables `e`, each
//! appearing in exactly one constraint row with coefficient `±1`, linear cost
//! and zero curvature (slacks of inequalities; `p`, `n` in restoration). Rows:
//! ```text
//! r_i(w) = g_i(x) + Σ_{e in row i} coef_e e - b_i = 0
//! ```
//! Such variables can be eliminated from the KKT system exactly (see `kkt`).

/// Internal problem form; indices of `e` start at `n`.
#[derive(Clone, Debug)]
pub(crate) struct Layout {
    /// Number of user variables.
    pub(crate) n: usize,
    /// Number of rows.
    pub(crate) m: usize,
    /// Row of each elementary variable.
    pub(crate) e_row: Vec<usize>,
    /// Coefficient (`±1`) of each elementary variable.
    pub(crate) e_coef: Vec<f64>,
    /// Linear cost of each elementary variable.
    pub(crate) e_cost: Vec<f64>,
    /// Lower bounds of `w` (`-inf` when none).
    pub(crate) wl: Vec<f64>,
    /// Upper bounds of `w` (`+inf` when none).
    pub(crate) wu: Vec<f64>,
    /// Right-hand side of each row.
    pub(crate) b: Vec<f64>,
    /// Whether a row has at least one elementary variable.
    pub(crate) has_e: Vec<bool>,
}

/// Relax a bound outwards by `factor * max(1, |v|)` (IPOPT's `bound_relax_factor`).
pub(crate) fn relax(v: f64, factor: f64, up: bool) -> f64 {
    if !v.is_finite() {
        return v;
    }
    let d = factor * v.abs().max(1.0);
    if up { v + d } else { v - d }
}

impl Layout {
    /// From (scaled, kept) constraint bounds and variable bounds.
    pub(crate) fn new(xl: &[f64], xu: &[f64], gl: &[f64], gu: &[f64], relax_factor: f64) -> Self {
        let n = xl.len();
        let m = gl.len();
        let mut wl: Vec<f64> = xl.iter().map(|&v| relax(v, relax_factor, false)).collect();
        let mut wu: Vec<f64> = xu.iter().map(|&v| relax(v, relax_factor, true)).collect();
        for j in 0..n {
            if xl[j] == xu[j] {
                // Fixed variable: keep the relaxed box (it stays strictly feasible).
                wl[j] = relax(xl[j], relax_factor.max(1e-10), false);
                wu[j] = relax(xu[j], relax_factor.max(1e-10), true);
            }
        }
        let mut lay = Layout {
            n,
            m,
            e_row: Vec::new(),
            e_coef: Vec::new(),
            e_cost: Vec::new(),
            wl,
            wu,
            b: vec![0.0; m],
            has_e: vec![false; m],
        };
        for i in 0..m {
            if gl[i] == gu[i] {
                lay.b[i] = gl[i];
            } else {
                lay.push_e(
                    i,
                    -1.0,
                    0.0,
                    relax(gl[i], relax_factor, false),
                    relax(gu[i], relax_factor, true),
                );
            }
        }
        lay
    }

    /// Add an elementary variable.
    pub(crate) fn push_e(&mut self, row: usize, coef: f64, cost: f64, lo: f64, hi: f64) {
        self.e_row.push(row);
        self.e_coef.push(coef);
        self.e_cost.push(cost);
        self.wl.push(lo);
        self.wu.push(hi);
        self.has_e[row] = true;
    }

    /// Total number of variables `n + n_e`.
    pub(crate) fn nw(&self) -> usize {
        self.wl.len()
    }

    /// Row residuals `r(w)` from constraint values `g`.
    pub(crate) fn residual(&self, g: &[f64], w: &[f64], r: &mut [f64]) {
        for i in 0..self.m {
            r[i] = g[i] - self.b[i];
        }
        for (k, (&row, &c)) in self.e_row.iter().zip(&self.e_coef).enumerate() {
            r[row] += c * w[self.n + k];
        }
    }

    /// `out += A^T lam` for the elementary part (`out` has length `nw`).
    pub(crate) fn add_e_transpose(&self, lam: &[f64], out: &mut [f64]) {
        for (k, (&row, &c)) in self.e_row.iter().zip(&self.e_coef).enumerate() {
            out[self.n + k] += c * lam[row];
        }
    }
}
