//! The model file as written: statements with their spans, expressions as arena ids.

use super::diag::Span;
use crate::expr::Id;

/// A name with the place it was written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Name {
    /// The identifier.
    pub text: String,
    /// Where it was written.
    pub span: Span,
}

/// An expression with the place it was written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Expr {
    /// The expression in the parse arena.
    pub id: Id,
    /// Where it was written.
    pub span: Span,
}

/// One term of a point expression: `[x, z]`, the name of a point, or a scalar times one.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum VecTerm {
    /// A literal `[x, z]`.
    Literal(Expr, Expr),
    /// A named point (or `origin`, the base point).
    Point(Name),
    /// `s * v`: a scalar expression times a vector term (`l*[sin(q1), cos(q1)]`, `2*hip`).
    Scaled(Expr, Box<VecTerm>),
}

/// A sum of vector terms, e.g. `hip + [sin(q1 + q2), cos(q1 + q2)]`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct VecExpr {
    /// `(negated, term)` pairs.
    pub terms: Vec<(bool, VecTerm)>,
    /// The whole expression.
    pub span: Span,
}

/// `param eps = 0.07`: a free parameter with its default value.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// Parameter name.
    pub name: Name,
    /// Default value (a constant expression).
    pub default: Expr,
}

/// `let m = 1/2 - eps`: a derived parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct Let {
    /// Its name.
    pub name: Name,
    /// Its value in terms of parameters and earlier `let`s.
    pub value: Expr,
}

/// `point hip = [sin(q1), cos(q1)]`, relative to the base point (the stance foot).
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// Point name.
    pub name: Name,
    /// Its position relative to the base point.
    pub position: VecExpr,
}

/// `body leg { mass = m, com = hip, inertia = I, angle = q1 }`.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Body name.
    pub name: Name,
    /// Mass.
    pub mass: Expr,
    /// Centre of mass relative to the base point.
    pub com: VecExpr,
    /// Moment of inertia about the centre of mass (0 if omitted: a point mass).
    pub inertia: Option<Expr>,
    /// Absolute orientation angle (needed when `inertia` is given).
    pub angle: Option<Expr>,
    /// The whole statement.
    pub span: Span,
}

/// What an input, spring or damper acts on.
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    /// `on EXPR`: a (generalised) coordinate expression, e.g. `q2` or `q2 - q1`.
    On(Expr),
    /// `between A B`: the angle of body `B` relative to body `A` (`angle_B - angle_A`).
    Between(Name, Name),
}

/// `input u on q2`, `input u on q2 - q1` or `input u between thigh shank`: a
/// generalised force `u` along the gradient of a coordinate combination, or a torque
/// applied by body `A` on body `B` (and its reaction on `A`).
#[derive(Clone, Debug, PartialEq)]
pub struct Input {
    /// Input name.
    pub name: Name,
    /// What it acts on.
    pub target: Target,
    /// The whole statement.
    pub span: Span,
}

/// `spring K on EXPR [rest R]` or `spring K between A B [rest R]`: potential
/// `K/2 (s - R)^2` with `s` the target's value; `potential EXPR` adds any `V(q)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Spring {
    /// Stiffness (parameters and constant lets).
    pub stiffness: Expr,
    /// What it stretches.
    pub target: Target,
    /// Rest value of the target (0 if omitted).
    pub rest: Option<Expr>,
    /// The whole statement.
    pub span: Span,
}

/// `damping C on EXPR` or `damping C between A B`: viscous, Rayleigh dissipation
/// `C/2 ṡ^2`, generalised force `-C (∂s/∂q) ṡ`.
#[derive(Clone, Debug, PartialEq)]
pub struct Damper {
    /// Damping coefficient (parameters and constant lets).
    pub coefficient: Expr,
    /// What it damps.
    pub target: Target,
    /// The whole statement.
    pub span: Span,
}

/// `relabel q1 = ..., q2 = ...`: coordinates after impact as functions of those before.
#[derive(Clone, Debug, PartialEq)]
pub struct Relabel {
    /// `(coordinate, new value)` pairs.
    pub maps: Vec<(Name, Expr)>,
    /// The whole statement.
    pub span: Span,
}

/// `pose q1 = -0.15, q4 = pi + 0.3`: a nominal configuration (coordinates not named
/// are 0), the planner's reference for the pre-impact pose.
#[derive(Clone, Debug, PartialEq)]
pub struct Pose {
    /// `(coordinate, value)` pairs (values: parameters, constant lets, numbers, `pi`).
    pub values: Vec<(Name, Expr)>,
    /// The whole statement.
    pub span: Span,
}

/// One end of a `limit` box: a constant expression or an infinite end.
#[derive(Clone, Debug, PartialEq)]
pub enum LimitEnd {
    /// A constant (numbers, `pi`, parameters, constant lets).
    Value(Expr),
    /// `-inf` (`negative`) or `inf`, written at `span`.
    Infinite {
        /// `-inf`.
        negative: bool,
        /// Where.
        span: Span,
    },
}

/// `limit q5 in [-2.5, 0]`: a coordinate's box, imposed by the planner.
#[derive(Clone, Debug, PartialEq)]
pub struct Limit {
    /// The coordinate.
    pub coordinate: Name,
    /// Lower end.
    pub lo: LimitEnd,
    /// Upper end.
    pub hi: LimitEnd,
    /// The whole statement.
    pub span: Span,
}

/// `swing_angle q1 + q2 - pi`: the swing leg's absolute angle from the vertical.
#[derive(Clone, Debug, PartialEq)]
pub struct SwingAngle {
    /// The `swing_angle` keyword (for "may appear only once").
    pub keyword: Span,
    /// Its definition in terms of the coordinates.
    pub value: Expr,
}

/// `flat y = q1 + eps*q2` (one component) or `flat y1 = …, y2 = q3` (a vector): the declared
/// flat output.
#[derive(Clone, Debug, PartialEq)]
pub struct Flat {
    /// The first component's name (its derivatives are `d<name>`, `dd<name>`, `<name>3`,
    /// `<name>4`).
    pub name: Name,
    /// The first component's definition in terms of the coordinates.
    pub value: Expr,
    /// The other components, in the order written (empty for a one-component output).
    pub others: Vec<(Name, Expr)>,
}

/// A parsed (not yet validated) model file.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ModelFile {
    /// `model NAME`.
    pub name: Option<Name>,
    /// `coordinates q1, q2`.
    pub coordinates: Vec<Name>,
    /// Where `coordinates` was written.
    pub coordinates_span: Span,
    /// Free parameters.
    pub params: Vec<Param>,
    /// Derived parameters.
    pub lets: Vec<Let>,
    /// `gravity g`: acceleration of gravity along −z.
    pub gravity: Option<Expr>,
    /// `gravity g slope gamma`: the ground's inclination (descending towards −x).
    pub slope: Option<Expr>,
    /// Named points.
    pub points: Vec<Point>,
    /// Bodies.
    pub bodies: Vec<Body>,
    /// Inputs.
    pub inputs: Vec<Input>,
    /// Springs.
    pub springs: Vec<Spring>,
    /// Extra potentials `potential EXPR`.
    pub potentials: Vec<Expr>,
    /// Viscous dampers.
    pub dampers: Vec<Damper>,
    /// `contact swing_foot` (optional: without it there is no impact).
    pub contact: Option<Name>,
    /// Impact relabelling.
    pub relabel: Option<Relabel>,
    /// Declared flat output.
    pub flat: Option<Flat>,
    /// Nominal pose (optional).
    pub pose: Option<Pose>,
    /// Joint limits, in the order written.
    pub limits: Vec<Limit>,
    /// The swing leg's absolute angle (optional).
    pub swing_angle: Option<SwingAngle>,
}
