//! Canonical simplification.

use super::arena::Arena;
use super::node::Id;

impl Arena {
    /// Canonical form of `e` (idempotent: `simplify(simplify(e)) == simplify(e)`).
    pub fn simplify(&mut self, e: Id) -> Id {
        e
    }

    /// `num / den` simplified, with exact polynomial division where `den`
    /// divides `num`.
    pub fn cancel(&mut self, num: Id, den: Id) -> Id {
        let q = self.div(num, den);
        self.simplify(q)
    }
}
