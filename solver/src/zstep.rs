//! The bound-multiplier step (Wächter & Biegler 2006, (11) and (15)): the
//! primal-dual direction of `z_L`, `z_U` for a primal step `dw`, its own
//! fraction-to-the-boundary step, and the safeguard that keeps each `z`
//! within a factor `κ_Σ` of its primal-dual value `μ/s`.

use crate::core::{Core, Iterate};

/// `κ_Σ`: bound multipliers stay within `[μ/(κ_Σ s), κ_Σ μ/s]`.
const KAPPA_SIGMA: f64 = 1e10;

/// `(dz_L, dz_U, α_z)`: `dz_L = μ/s_L - z_L - z_L/s_L dw` (and the mirror
/// for upper bounds), with the largest `α_z <= 1` that keeps
/// `z + α_z dz >= (1 - τ) z`.
pub(crate) fn direction(
    core: &Core,
    it: &Iterate,
    dw: &[f64],
    mu: f64,
    tau: f64,
) -> (Vec<f64>, Vec<f64>, f64) {
    let (sl, su) = core.slacks(&it.w);
    let mut dzl = vec![0.0; it.w.len()];
    let mut dzu = vec![0.0; it.w.len()];
    let mut alpha_z: f64 = 1.0;
    for j in 0..it.w.len() {
        if core.has_l[j] {
            dzl[j] = mu / sl[j] - it.zl[j] - it.zl[j] / sl[j] * dw[j];
            if dzl[j] < 0.0 {
                alpha_z = alpha_z.min(-tau * it.zl[j] / dzl[j]);
            }
        }
        if core.has_u[j] {
            dzu[j] = mu / su[j] - it.zu[j] + it.zu[j] / su[j] * dw[j];
            if dzu[j] < 0.0 {
                alpha_z = alpha_z.min(-tau * it.zu[j] / dzu[j]);
            }
        }
    }
    (dzl, dzu, alpha_z)
}

/// Clamp every bound multiplier into `[μ/(κ_Σ s), κ_Σ μ/s]`.
pub(crate) fn clamp(core: &Core, it: &mut Iterate, mu: f64) {
    let (sl, su) = core.slacks(&it.w);
    for j in 0..it.w.len() {
        if core.has_l[j] {
            it.zl[j] = it.zl[j].clamp(mu / (KAPPA_SIGMA * sl[j]), KAPPA_SIGMA * mu / sl[j]);
        }
        if core.has_u[j] {
            it.zu[j] = it.zu[j].clamp(mu / (KAPPA_SIGMA * su[j]), KAPPA_SIGMA * mu / su[j]);
        }
    }
}
