//! The decision vector of the gait NLP and the trajectory it stands for.
//!
//! Layout (the report's variables, §3.2): `T, t_m, q1⁻, q̇1⁻, q̇2⁻,
//! q_m = (q1, q2, q̇1, q̇2), s_r`, then the Fourier coefficients
//! (`a_0 … a_{n_c−1}`, `b_1 … b_{n_s}`). `q2⁻ = π − 2 q1⁻` puts the
//! pre-impact state on the switching surface `2 q1 + q2 = π` by
//! construction. `s_r = t_r/T` is the swing-reversal time of the swing
//! constraint (see `problem.rs`); stages without that constraint ignore it.

use crate::seed_basis::{FourierBasis, SeedTrajectory};
use model_dsl::runtime::{Impact, Model, ModelError, Scalar};
use std::f64::consts::PI;

/// Index of `T`.
pub const PERIOD: usize = 0;
/// Index of `t_m`.
pub const T_MID: usize = 1;
/// Index of `q1⁻`.
pub const Q1_MINUS: usize = 2;
/// Index of `q̇1⁻`.
pub const DQ1_MINUS: usize = 3;
/// Index of `q̇2⁻`.
pub const DQ2_MINUS: usize = 4;
/// Index of `q_m1`.
pub const Q1_MID: usize = 5;
/// Index of `q_m2`.
pub const Q2_MID: usize = 6;
/// Index of `q̇_m1`.
pub const DQ1_MID: usize = 7;
/// Index of `q̇_m2`.
pub const DQ2_MID: usize = 8;
/// Index of `s_r`.
pub const S_REV: usize = 9;
/// Index of the first Fourier coefficient.
pub const FOURIER: usize = 10;

/// Number of decision variables for `n_terms` Fourier terms.
pub fn n_vars(n_terms: usize) -> usize {
    FOURIER + n_terms
}

/// Pre-impact state `(q⁻, q̇⁻)` from the decision vector.
pub fn pre_impact<D: Scalar>(x: &[D]) -> ([D; 2], [D; 2]) {
    let q1 = x[Q1_MINUS];
    ([q1, -(q1 * 2.0) + PI], [x[DQ1_MINUS], x[DQ2_MINUS]])
}

/// Mid state `(q_m, q̇_m)` from the decision vector.
pub fn mid_state<D: Scalar>(x: &[D]) -> ([D; 2], [D; 2]) {
    ([x[Q1_MID], x[Q2_MID]], [x[DQ1_MID], x[DQ2_MID]])
}

/// A decoded decision vector: the trajectory and the impact that starts it.
#[derive(Clone, Debug)]
pub struct Gait<D> {
    /// The flat-output trajectory over one step.
    pub trajectory: SeedTrajectory<D>,
    /// The impact map at the pre-impact state (its post-impact state is `t = 0`).
    pub impact: Impact<D>,
}

/// Decode `x` on `model` (impact map and flat derivatives of the model).
pub fn decode<M: Model, D: Scalar>(
    model: &M,
    basis: &FourierBasis,
    x: &[D],
) -> Result<Gait<D>, ModelError> {
    let n_terms = basis.len();
    if x.len() != n_vars(n_terms) {
        return Err(ModelError::Arity {
            what: "decision vector".into(),
            expected: n_vars(n_terms),
            got: x.len(),
        });
    }
    let (qm, dqm) = pre_impact(x);
    let impact = model.impact(&qm, &dqm)?;
    let start = model.flat_derivatives(&impact.q_plus, &impact.dq_plus)?;
    let (qmid, dqmid) = mid_state(x);
    let mid = model.flat_derivatives(&qmid, &dqmid)?;
    let end = model.flat_derivatives(&qm, &dqm)?;
    let trajectory =
        SeedTrajectory::new(x[PERIOD], x[T_MID], start, mid, end, basis, &x[FOURIER..]);
    Ok(Gait { trajectory, impact })
}

/// The report's initial guess (eqs 28, 29) in flatwalk's layout: states are
/// written `(q1, q̇1, q2, q̇2)` as in the report; Fourier coefficients zero.
pub fn initial_guess(
    period: f64,
    t_mid: f64,
    q_minus: [f64; 4],
    q_mid: [f64; 4],
    n_terms: usize,
) -> Vec<f64> {
    let mut x = vec![0.0; n_vars(n_terms)];
    x[PERIOD] = period;
    x[T_MID] = t_mid;
    x[Q1_MINUS] = q_minus[0];
    x[DQ1_MINUS] = q_minus[1];
    x[DQ2_MINUS] = q_minus[3];
    x[Q1_MID] = q_mid[0];
    x[DQ1_MID] = q_mid[1];
    x[Q2_MID] = q_mid[2];
    x[DQ2_MID] = q_mid[3];
    x[S_REV] = 0.3;
    x
}
