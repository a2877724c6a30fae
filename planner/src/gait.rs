//! The decision vector of the gait NLP and the trajectory it stands for.
//!
//! Layout (the report's variables, §3.2): `T, t_m, q1⁻, q̇1⁻, q̇2⁻,
//! q_m = (q1, q2, q̇1, q̇2), s_r`, then the trajectory's coefficients: the
//! Fourier coefficients (`a_0 … a_{n_c−1}`, `b_1 … b_{n_s}`) of the seed
//! family, or the B-spline coefficients `c_0 … c_{m+4}` (`basis =
//! "bspline"`, see [`Basis`]). `q2⁻` is not a variable: it solves the
//! switching surface `z_c(q1⁻, q2⁻) = 0` with the contact point ahead of
//! the stance foot (`x_c < 0`), see [`surface_q2`] (for biped2 this is
//! `q2⁻ = π − 2 q1⁻`). `s_r = t_r/T` is the swing-reversal time of the swing
//! constraint (see `problem.rs`); stages without that constraint ignore it.

use crate::bspline::{SplineBasis, SplineTrajectory};
use crate::seed_basis::{FourierBasis, NodeData, SeedTrajectory};
use crate::settings::{BasisKind, PlanSettings};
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
/// Index of the first trajectory coefficient (Fourier or B-spline).
pub const FOURIER: usize = 10;

/// Number of decision variables for `n_terms` trajectory coefficients.
pub fn n_vars(n_terms: usize) -> usize {
    FOURIER + n_terms
}

/// Which trajectory family the coefficients after [`S_REV`] parametrise.
#[derive(Clone, Debug, PartialEq)]
pub enum Basis {
    /// The seed report's family `y₁ + w F` (node data built in).
    Fourier(FourierBasis),
    /// `Σ c_i B_i(s)`, clamped uniform quintic B-splines (node data as
    /// equality rows of the NLP).
    Spline(SplineBasis),
}

impl Basis {
    /// The basis the settings ask for (`basis`, `fourier_terms`, `spline_segments`).
    pub fn from_settings(settings: &PlanSettings) -> Self {
        match settings.basis.kind {
            BasisKind::Fourier => Basis::Fourier(FourierBasis::new(settings.basis.fourier_terms)),
            BasisKind::Bspline => Basis::Spline(SplineBasis::new(settings.basis.spline_segments)),
        }
    }

    /// Number of coefficients.
    pub fn len(&self) -> usize {
        match self {
            Basis::Fourier(b) => b.len(),
            Basis::Spline(b) => b.len(),
        }
    }

    /// Whether there are no coefficients.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether the node conditions are rows of the NLP (not built in).
    pub fn has_node_rows(&self) -> bool {
        matches!(self, Basis::Spline(_))
    }
}

/// A flat-output trajectory over one step, in either basis; every user
/// (rows, objective, samples, simulation) reads it through [`Trajectory::eval`].
#[derive(Clone, Debug)]
pub enum Trajectory<D> {
    /// The seed report's family.
    Seed(SeedTrajectory<D>),
    /// The B-spline basis.
    Spline(SplineTrajectory<D>),
}

impl<D: Scalar> Trajectory<D> {
    /// `[y, ẏ, ÿ, y⁽³⁾, y⁽⁴⁾]` (time derivatives) at normalised time `s = t/T`.
    pub fn eval(&self, s: D) -> [D; 5] {
        match self {
            Trajectory::Seed(t) => t.eval(s),
            Trajectory::Spline(t) => t.eval(s),
        }
    }

    /// Step period `T`.
    pub fn period(&self) -> D {
        match self {
            Trajectory::Seed(t) => t.period(),
            Trajectory::Spline(t) => t.period(),
        }
    }

    /// Normalised mid time `s_m = t_m / T`.
    pub fn s_mid(&self) -> D {
        match self {
            Trajectory::Seed(t) => t.s_mid(),
            Trajectory::Spline(t) => t.s_mid(),
        }
    }
}

impl<D: Scalar> Trajectory<D> {
    /// The trajectory of `basis` with period `T`, mid time `t_m`, node
    /// data (post-impact, mid, pre-impact; used by the seed family only)
    /// and coefficients `c`.
    pub fn new(basis: &Basis, period: D, t_m: D, nodes: [NodeData<D>; 3], c: &[D]) -> Self {
        let [start, mid, end] = nodes;
        match basis {
            Basis::Fourier(b) => {
                Trajectory::Seed(SeedTrajectory::new(period, t_m, start, mid, end, b, c))
            }
            Basis::Spline(b) => Trajectory::Spline(SplineTrajectory::new(period, t_m, *b, c)),
        }
    }
}

impl<D: Scalar> Trajectory<D> {
    /// `∂y⁽ᵏ⁾/∂c_i` at `s` for every trajectory coefficient `c_i` (both
    /// families are linear in their coefficients).
    pub fn coefficient_jets(&self, s: D) -> Vec<[D; 5]> {
        match self {
            Trajectory::Seed(t) => t.coefficient_jets(s),
            Trajectory::Spline(t) => t.coefficient_jets(s),
        }
    }
}

/// The second coordinate that puts the contact point on the ground ahead
/// of the stance foot for a first coordinate `q1` (`f64`): a scan of
/// `q2 ∈ (0, 2π]` for sign changes of `z_c` with `x_c < 0`, each refined by
/// bisection; of several, the one farthest ahead (the longest step).
pub fn surface_root<M: Model>(model: &M, q1: f64) -> Option<f64> {
    let tau = 2.0 * PI;
    let m = 96;
    let h = |q2: f64| model.swing_foot(&[q1, q2]);
    let mut best: Option<(f64, f64)> = None;
    let mut prev = (1e-9, h(1e-9));
    for k in 1..=m {
        let q2 = tau * k as f64 / m as f64;
        let cur = (q2, h(q2));
        if (prev.1[1] > 0.0) != (cur.1[1] > 0.0) {
            let (mut a, mut b) = (prev.0, cur.0);
            for _ in 0..80 {
                let c = 0.5 * (a + b);
                if (h(c)[1] > 0.0) == (prev.1[1] > 0.0) {
                    a = c;
                } else {
                    b = c;
                }
            }
            let r = 0.5 * (a + b);
            let x = h(r)[0];
            if x < -1e-9 && best.is_none_or(|(_, bx)| x < bx) {
                best = Some((r, x));
            }
        }
        prev = cur;
    }
    best.map(|b| b.0)
}

/// [`surface_root`], but first Newton from `π − 2 q1` (the equal-leg
/// root, a start only): deterministic in `q1` and cheap on the solver's many
/// sweeps; the scan runs when Newton does not land ahead of the stance foot.
fn cached_root<M: Model>(model: &M, q1: f64) -> Option<f64> {
    let newton = |mut q2: f64| {
        for _ in 0..12 {
            let p = model.swing_foot(&[
                num_dual::Dual64::from_re(q1),
                num_dual::Dual64::new(q2, 1.0),
            ]);
            if p[1].eps == 0.0 {
                return None;
            }
            q2 -= p[1].re / p[1].eps;
            if p[1].re.abs() < 1e-14 {
                let x = model.swing_foot(&[q1, q2])[0];
                return (x < -1e-9).then_some(q2);
            }
        }
        None
    };
    newton(PI - 2.0 * q1).or_else(|| surface_root(model, q1))
}

/// [`surface_root`] in the scalar `D`: the `f64` root, then two Newton
/// steps on `z_c(q1, q2) = 0` in `D` (exact first and second derivatives
/// with respect to `q1` by the implicit function theorem).
pub fn surface_q2<M: Model, D: Scalar>(model: &M, q1: D) -> Result<D, ModelError> {
    let r = cached_root(model, q1.re()).ok_or_else(|| ModelError::Singular {
        what: format!(
            "switching surface of `{}`: no configuration with q1 = {:.4} puts the contact point on the ground ahead of the stance foot",
            model.name(),
            q1.re()
        ),
    })?;
    let mut q2 = D::from(r);
    for _ in 0..2 {
        let p = model.swing_foot(&[
            num_dual::Dual::from_re(q1),
            num_dual::Dual::new(q2, D::from(1.0)),
        ]);
        q2 -= p[1].re / p[1].eps;
    }
    Ok(q2)
}

/// Pre-impact state `(q⁻, q̇⁻)` from the decision vector (`q2⁻` from [`surface_q2`]).
pub fn pre_impact<M: Model, D: Scalar>(model: &M, x: &[D]) -> Result<([D; 2], [D; 2]), ModelError> {
    let q1 = x[Q1_MINUS];
    Ok(([q1, surface_q2(model, q1)?], [x[DQ1_MINUS], x[DQ2_MINUS]]))
}

/// Mid state `(q_m, q̇_m)` from the decision vector.
pub fn mid_state<D: Scalar>(x: &[D]) -> ([D; 2], [D; 2]) {
    ([x[Q1_MID], x[Q2_MID]], [x[DQ1_MID], x[DQ2_MID]])
}

/// A decoded decision vector: the trajectory and the impact that starts it.
#[derive(Clone, Debug)]
pub struct Gait<D> {
    /// The flat-output trajectory over one step.
    pub trajectory: Trajectory<D>,
    /// The impact map at the pre-impact state (its post-impact state is `t = 0`).
    pub impact: Impact<D>,
    /// Pre-impact state `(q⁻, q̇⁻)`.
    pub pre: ([D; 2], [D; 2]),
    /// Node data `y … y⁽³⁾` (time derivatives, from the states) at `t = 0`
    /// (post-impact), `t_m` and `T` (pre-impact).
    pub nodes: [NodeData<D>; 3],
}

impl<D: Scalar> Gait<D> {
    /// The 12 node conditions as residuals `y⁽ᵏ⁾(s) − node data`, `k = 0 … 3`
    /// at `s = 0, s_m, 1` (in that order). Zero up to rounding for the seed
    /// family; equality rows of the NLP for the B-spline basis.
    pub fn node_residuals(&self) -> [D; 12] {
        let tr = &self.trajectory;
        let at = [D::from(0.0), tr.s_mid(), D::from(1.0)];
        let y = at.map(|s| tr.eval(s));
        std::array::from_fn(|i| y[i / 4][i % 4] - self.nodes[i / 4][i % 4])
    }
}

/// Decode `x` on `model` (impact map and flat derivatives of the model).
pub fn decode<M: Model, D: Scalar>(
    model: &M,
    basis: &Basis,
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
    let (qm, dqm) = pre_impact(model, x)?;
    let impact = model.impact(&qm, &dqm)?;
    let start = model.flat_derivatives(&impact.q_plus, &impact.dq_plus)?;
    let (qmid, dqmid) = mid_state(x);
    let mid = model.flat_derivatives(&qmid, &dqmid)?;
    let end = model.flat_derivatives(&qm, &dqm)?;
    let trajectory = Trajectory::new(basis, x[PERIOD], x[T_MID], [start, mid, end], &x[FOURIER..]);
    Ok(Gait {
        trajectory,
        pre: (qm, dqm),
        impact,
        nodes: [start, mid, end],
    })
}

/// The decision vector `x` of the seed family (`fourier`) carried over to
/// `spline`: the first [`FOURIER`] entries kept, the B-spline coefficients a
/// least-squares fit (values and derivatives up to order 4, see
/// [`SplineBasis::fit`]) of `x`'s trajectory with the node conditions at
/// `0, s_m, 1` exact, so both start from the same curve and on the node rows.
pub fn fit_spline<M: Model>(
    model: &M,
    fourier: &FourierBasis,
    spline: &SplineBasis,
    x: &[f64],
) -> Result<Vec<f64>, ModelError> {
    let g = decode(model, &Basis::Fourier(fourier.clone()), x)?;
    let period = x[PERIOD];
    // s-derivatives: dᵏy/dsᵏ = Tᵏ y⁽ᵏ⁾.
    let nodes = [0.0, x[T_MID] / period, 1.0];
    let c = spline
        .fit(
            |s| {
                let y = g.trajectory.eval(s);
                std::array::from_fn(|k| y[k] * period.powi(k as i32))
            },
            &nodes,
        )
        .ok_or_else(|| ModelError::Singular {
            what: "B-spline least-squares fit".into(),
        })?;
    let mut out = x[..FOURIER].to_vec();
    out.extend(c);
    Ok(out)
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
