//! Contact quantities: swing-foot height and the ground reaction at the stance foot.
//!
//! The ground reaction follows from the floating-base model's `z` rows (the stance foot
//! held fixed): `F = d/dt Σ m_b ṗ_b + (Σ m_b) g e_z = Σ m_b p̈_b + [0, M g]`, a function of
//! `(q, q̇, q̈)`.

use super::calc::dt;
use crate::expr::{Arena, Id};
use crate::model::Mechanism;

/// Contact quantities, symbolically.
#[derive(Clone, Debug)]
pub struct Contact {
    /// Contact point (swing foot) `[x, z]` relative to the stance foot.
    pub swing_foot: [Id; 2],
    /// Swing-foot height `z` (seed eq 27).
    pub height: Id,
    /// Ground reaction on the stance foot `[tangential, normal]` in `(q, q̇, q̈)` (seed eq 26).
    pub ground_reaction: [Id; 2],
}

/// Derive the contact quantities.
pub fn contact(arena: &mut Arena, m: &Mechanism) -> Contact {
    let mut f = [arena.int(0), arena.int(0)];
    for b in &m.bodies {
        for (k, fk) in f.iter_mut().enumerate() {
            let v = dt(arena, b.com[k], &m.coords);
            let a = dt(arena, v, &m.coords);
            let t = arena.mul(b.mass, a);
            *fk = arena.add(*fk, t);
        }
        let w = arena.mul(b.mass, m.gravity);
        f[1] = arena.add(f[1], w);
    }
    Contact {
        swing_foot: m.contact.1,
        height: m.contact.1[1],
        ground_reaction: [arena.simplify(f[0]), arena.simplify(f[1])],
    }
}
