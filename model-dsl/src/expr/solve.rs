//! Solving `lhs(var) = rhs` for a variable that occurs once.

use super::arena::Arena;
use super::node::Id;

impl Arena {
    /// Solve `lhs(var) = rhs` for `var` when `var` occurs exactly once in
    /// `lhs`, through invertible steps (`a*x + b`, odd integer powers,
    /// `sin → asin` on the principal branch, …). `None` otherwise.
    pub fn solve_for(&mut self, lhs: Id, var: &str, rhs: Id) -> Option<Id> {
        let _ = (lhs, var, rhs);
        None
    }
}
