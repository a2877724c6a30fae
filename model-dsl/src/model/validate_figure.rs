//! What the stick figure needs from the way points and centres of mass are written:
//! the point each vector is built on (`hip + l*[…]` on `hip`), kept from the syntax
//! before the expressions are flattened into coordinates.

use crate::model::ast::{VecExpr, VecTerm};

/// How a vector (`point` or `com`) is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VecShape {
    /// The declared point it is built on: the one term that is a point, unscaled and
    /// added (`hip + l*[…]`, `hip - a*[…]`); `None` for the base point (the stance
    /// foot: no such term, or `origin`).
    pub base: Option<usize>,
    /// The vector is exactly that point (`com = hip`, `com = origin`).
    pub is_point: bool,
    /// The rest of the vector (its offset from `base`) names points too
    /// (`0.5*knee`, `hip - knee`).
    pub offset_uses_points: bool,
}

/// The figure's view of the declarations, one entry per point and per body.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct FigureDecl {
    /// Each `point`, in order.
    pub points: Vec<VecShape>,
    /// Each `body`'s `com`, in order, and whether the body declares an `inertia`
    /// (a rigid link; without one it is a point mass).
    pub bodies: Vec<(VecShape, bool)>,
}

/// The shape of `v`, whose points are looked up in `points` (names in order).
pub(super) fn vec_shape(v: &VecExpr, points: &[String]) -> VecShape {
    let is_base = |neg: bool, t: &VecTerm| !neg && matches!(t, VecTerm::Point(_));
    let bases: Vec<usize> = (0..v.terms.len())
        .filter(|&i| is_base(v.terms[i].0, &v.terms[i].1))
        .collect();
    let base_term = (bases.len() == 1).then(|| bases[0]);
    let base = base_term.and_then(|i| match &v.terms[i].1 {
        VecTerm::Point(n) => points.iter().position(|p| *p == n.text),
        _ => None,
    });
    let offset_uses_points = v
        .terms
        .iter()
        .enumerate()
        .any(|(i, (_, t))| Some(i) != base_term && names_point(t));
    VecShape {
        base,
        is_point: v.terms.len() == 1 && base_term.is_some(),
        offset_uses_points,
    }
}

fn names_point(t: &VecTerm) -> bool {
    match t {
        VecTerm::Literal(..) => false,
        VecTerm::Point(n) => n.text != "origin",
        VecTerm::Scaled(_, t) => names_point(t),
    }
}
