//! The runtime face of a derived model.
//!
//! Both the code that the `codegen` proc-macro emits and the expression
//! interpreter implement [`Model`], so everything downstream (planner,
//! simulator, tests) is generic over it and the two can be checked against
//! each other.
//!
//! Conventions (the seed report's, see `DESIGN.md`):
//! * `q` are the generalised coordinates of the pinned (stance-foot) model,
//!   in the order the model file declares them; `dq` their time derivatives.
//! * Equations of motion: `D(q) q̈ + h(q, q̇) = B u`.
//! * Time is whatever the model file writes (biped2 is nondimensional, the
//!   seed's eq (5)).
//! * Planar: x horizontal, z vertical (up), origin at the stance foot.
//!
//! Every method is generic over `D: DualNum<Primitive = f64> + Copy`, so
//! num-dual gives exact derivatives of the very code that runs.

use num_dual::DualNum;

#[path = "runtime_figure.rs"]
mod figure;
pub use figure::{FigureLayout, FigureSegment, Limb, StickFigure};

#[path = "runtime_flat_class.rs"]
pub mod flat_class;
pub use flat_class::FlatClassOutput;

/// Scalars every model function accepts: `f64` and all num-dual types.
pub trait Scalar: DualNum<Primitive = f64> + Copy {}
impl<T: DualNum<Primitive = f64> + Copy> Scalar for T {}

/// What the impact map returns for a pre-impact state.
#[derive(Clone, Debug, PartialEq)]
pub struct Impact<D> {
    /// Coordinates just after impact, already relabelled (new stance leg).
    pub q_plus: Vec<D>,
    /// Velocities just after impact, relabelled.
    pub dq_plus: Vec<D>,
    /// Impulse on the landing foot from the ground, `[tangential (x), normal (z)]`.
    /// The impact model is valid only if the normal impulse is positive and
    /// `|tangential| <= mu * normal`.
    pub impulse: [D; 2],
    /// Velocity `[x, z]` of the trailing (old stance) foot just after impact.
    /// The model assumes it leaves the ground freely: `z`-velocity >= 0.
    pub trailing_foot_velocity: [D; 2],
}

/// The states, accelerations and input recovered from the flat output and
/// its derivatives.
#[derive(Clone, Debug, PartialEq)]
pub struct FlatPoint<D> {
    /// Generalised coordinates.
    pub q: Vec<D>,
    /// Generalised velocities.
    pub dq: Vec<D>,
    /// Generalised accelerations.
    pub ddq: Vec<D>,
    /// Actuator inputs (length = number of actuated coordinates).
    pub u: Vec<D>,
}

/// A derived planar walking model with a pinned stance foot.
///
/// `Sync` so that a solver may evaluate one model from several threads
/// (the derivative sweeps of `solver::AutoDiff` do).
pub trait Model: Sync {
    /// Model name as written in the model file.
    fn name(&self) -> &str;
    /// Names of the generalised coordinates, in order.
    fn coordinates(&self) -> Vec<String>;
    /// Names of the inputs, in order.
    fn inputs(&self) -> Vec<String>;
    /// Current values of the free parameters (name, value).
    fn parameters(&self) -> Vec<(String, f64)>;
    /// Set a free parameter by name.
    fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), crate::runtime::ModelError>;

    /// Number of generalised coordinates.
    fn dof(&self) -> usize {
        self.coordinates().len()
    }

    /// The declared nominal pose (`pose q1 = …` in the model file; coordinates not
    /// named are 0), the reference the planner's pre-impact configuration is chosen
    /// closest to; `None` when the model declares none (the planner then scans the
    /// first two coordinates with the others at 0).
    fn nominal_pose(&self) -> Option<Vec<f64>> {
        None
    }

    /// The declared joint limits (`limit q5 in [-2.5, 0]` in the model file), as
    /// `(coordinate index, lower, upper)` at the current parameters; an end may be
    /// infinite. Empty when the model declares none.
    fn joint_limits(&self) -> Vec<(usize, f64, f64)> {
        Vec::new()
    }

    /// Whether the model declares a swing angle (`swing_angle EXPR`).
    fn has_swing_angle(&self) -> bool {
        false
    }

    /// The swing leg's absolute angle from the vertical and its rate,
    /// `[φ(q), ∂φ/∂q · q̇]` (`swing_angle EXPR` in the model file; biped2's is
    /// `q1 + q2 − π`); `None` when the model declares none.
    fn swing_angle<D: Scalar>(&self, q: &[D], dq: &[D]) -> Option<[D; 2]> {
        let _ = (q, dq);
        None
    }

    /// The structure of the model's stick figure (see [`FigureLayout`]), derived
    /// from the declarations: every `point` is joined to the point its expression is
    /// built on (`point hip = knee + …` to `knee`; without one, to the stance foot),
    /// and every `body` adds what its `com` shows (see `model_dsl::derive::figure`).
    /// The default, for a model that declares no geometry, joins the stance foot to
    /// the contact point ([`FigureLayout::contact_only`]).
    fn figure_layout(&self) -> FigureLayout {
        FigureLayout::contact_only(self.has_contact())
    }

    /// The positions `[x, z]` of the nodes of [`Model::figure_layout`] at `q`, in the
    /// stance-foot frame (node 0, the stance foot, at `[0, 0]`). The default gives the
    /// stance foot and, with a contact, [`Model::swing_foot`].
    fn figure_nodes(&self, q: &[f64]) -> Result<Vec<[f64; 2]>, ModelError> {
        crate::numeric::check_len("q", q, self.dof())?;
        let mut v = vec![[0.0, 0.0]];
        if self.has_contact() {
            v.push(self.swing_foot(q));
        }
        Ok(v)
    }

    /// The stick figure at `q`: [`Model::figure_layout`] with the positions of
    /// [`Model::figure_nodes`]. An error for a `q` of the wrong length, or a layout
    /// and positions that do not fit together.
    fn stick_figure(&self, q: &[f64]) -> Result<StickFigure, ModelError> {
        let layout = self.figure_layout();
        let positions = self.figure_nodes(q)?;
        let n = layout.nodes.len();
        let bad = positions.len() != n
            || layout.segments.iter().any(|s| s.from >= n || s.to >= n)
            || layout.masses.iter().any(|(_, i)| *i >= n)
            || layout.contact.is_some_and(|i| i >= n);
        if bad {
            return Err(ModelError::Arity {
                what: format!("the stick figure of `{}` (layout nodes)", self.name()),
                expected: n,
                got: positions.len(),
            });
        }
        Ok(StickFigure { layout, positions })
    }

    /// Mass matrix `D(q)`, row-major `n × n`.
    fn mass_matrix<D: Scalar>(&self, q: &[D]) -> Vec<D>;
    /// Velocity and gravity terms `h(q, q̇)` with `D q̈ + h = B u`.
    fn bias<D: Scalar>(&self, q: &[D], dq: &[D]) -> Vec<D>;
    /// `(D(q), h(q, q̇))` in one evaluation, for callers that need both (the
    /// accelerations at a collocation point). By default the two calls; the
    /// interpreter runs one program for both, which shares their loads and
    /// `sin`/`cos`.
    fn mass_matrix_and_bias<D: Scalar>(&self, q: &[D], dq: &[D]) -> (Vec<D>, Vec<D>) {
        (self.mass_matrix(q), self.bias(q, dq))
    }
    /// Input map `B`, row-major `n × n_u` (constant for the models here).
    fn input_map(&self) -> Vec<f64>;
    /// Kinetic energy.
    fn kinetic_energy<D: Scalar>(&self, q: &[D], dq: &[D]) -> D;
    /// Potential energy.
    fn potential_energy<D: Scalar>(&self, q: &[D]) -> D;

    /// Position `[x, z]` of the contact point (swing foot) relative to the stance foot.
    fn swing_foot<D: Scalar>(&self, q: &[D]) -> [D; 2];
    /// Ground reaction `[tangential (x), normal (z)]` on the stance foot,
    /// given the full motion `(q, q̇, q̈)`.
    fn ground_reaction<D: Scalar>(&self, q: &[D], dq: &[D], ddq: &[D]) -> [D; 2];
    /// Whether the model declares a `contact` (and so has impacts). Without one,
    /// [`Model::impact`] is [`ModelError::NoContact`] and [`Model::swing_foot`] is NaN.
    fn has_contact(&self) -> bool {
        true
    }
    /// Impact map at a pre-impact state (on the switching surface).
    fn impact<D: Scalar>(&self, q: &[D], dq: &[D]) -> Result<Impact<D>, ModelError>;

    /// Whether the model declares a flat output that passed the flatness check.
    fn is_flat(&self) -> bool;
    /// The flat output `y(q)`.
    fn flat_output<D: Scalar>(&self, q: &[D]) -> Result<D, ModelError>;
    /// `(q, q̇) ↦ [y, ẏ, ÿ, y⁽³⁾]`.
    fn flat_derivatives<D: Scalar>(&self, q: &[D], dq: &[D]) -> Result<[D; 4], ModelError>;
    /// `[y, ẏ, ÿ, y⁽³⁾, y⁽⁴⁾] ↦ (q, q̇, q̈, u)`. Values outside the inverse's
    /// domain (for biped2, `|ÿ| ≥ 1`) give NaN, not an error, so that an
    /// optimiser can back off.
    fn flat_inverse<D: Scalar>(&self, y: &[D; 5]) -> Result<FlatPoint<D>, ModelError>;

    /// The flat output of the checked class for any number of coordinates
    /// ([`flat_class`]), when the model is in the class; `None` otherwise (and for
    /// the compiled models, which carry the two-coordinate output above).
    fn flat_class(&self) -> Option<FlatClassOutput> {
        None
    }
    /// `[φ(q), ÿ1(q)]` of the class's output (`y1 = φ`, `ÿ1 = −(∂V/∂q_u)/D_uu`):
    /// the two functions [`flat_class`]'s maps are written on.
    fn flat_class_values<D: Scalar>(&self, q: &[D]) -> Result<[D; 2], ModelError> {
        let _ = q;
        Err(ModelError::NotFlat {
            model: self.name().to_string(),
            reason: "outside the checked flatness class".into(),
        })
    }
}

/// Errors a model evaluation can report.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// The model has no (valid) flat output.
    #[error("model `{model}` has no flat output: {reason}")]
    NotFlat {
        /// Model name.
        model: String,
        /// Why the flatness check failed.
        reason: String,
    },
    /// The model declares no `contact`: it has no impacts (an acrobot, a cart-pole), so
    /// nothing that needs an impact map (walking, limit cycles) applies to it.
    #[error(
        "model `{model}` has no `contact` (and no `relabel`), so it has no impact map: \
         planning a step or a limit cycle needs a model that walks"
    )]
    NoContact {
        /// Model name.
        model: String,
    },
    /// A parameter name that the model does not declare.
    #[error("model `{model}` has no free parameter `{name}`")]
    UnknownParameter {
        /// Model name.
        model: String,
        /// The name asked for.
        name: String,
    },
    /// A linear system in the derivation (mass matrix, impact KKT) is singular here.
    #[error("singular {what} at this state")]
    Singular {
        /// Which system.
        what: String,
    },
    /// Slices of the wrong length.
    #[error("expected {expected} values for {what}, got {got}")]
    Arity {
        /// Which argument.
        what: String,
        /// Expected length.
        expected: usize,
        /// Given length.
        got: usize,
    },
}
