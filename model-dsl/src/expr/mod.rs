//! The symbolic engine: expressions in a hash-consed arena, canonical
//! simplification, differentiation, solving for one variable, common
//! subexpression elimination ([`Tape`]) and printers (text, LaTeX, Rust).
//!
//! * Build with [`parse_expr`] / [`parse_expr_at`] or the builders of [`Nodes`]
//!   (through an [`Arena`]) (`add`, `mul`, `div`, `pow`, `func`, …), which only fold
//!   numbers and flatten.
//! * [`Arena::simplify`] gives the canonical form: an expanded numerator over
//!   primitive polynomial factors, exact cancellation, `sin² → 1 - cos²`,
//!   `sqrt`/root normal forms, named function rules ([`SIMPLIFY_RULES`],
//!   [`POWER_RULES`]) and angle-sum contraction. Equal ids mean equal
//!   canonical forms; `simplify(parse(to_text(e))) == e` for canonical `e`.
//!   [`Arena::is_identically_zero`] additionally expands angle sums.
//! * [`Arena::diff`] ([`DIFF_RULES`]), [`Arena::subst`], [`Arena::solve_for`],
//!   [`Arena::cancel`] return canonical results.
//! * [`Nodes::display`] (reached from an [`Arena`]) prints text (the model language), LaTeX or Rust;
//!   [`Arena::collect`] gives a display form grouped by parameters
//!   (`(1 - 2*eps)*(1 + cos(q2))/(1 - eps)`).
//! * [`Tape`] evaluates many roots at once from a flat op list (generic over
//!   num-dual scalars) and prints them as Rust `let`s.
//!
//! ```
//! use model_dsl::expr::{Arena, parse_expr};
//! let mut a = Arena::new();
//! let e = parse_expr("cos(q1 + q2)", &mut a).unwrap();
//! let d = a.diff(e, "q1");
//! assert_eq!(a.to_text(d), "-sin(q1 + q2)");
//! ```

mod arena;
mod diff;
mod node;
mod nodes;
mod parse;
mod print;
mod simplify;
mod solve;
mod tape;

#[cfg(test)]
mod proptests;
#[cfg(test)]
mod tests;

pub use arena::Arena;
pub use diff::{DIFF_RULES, DiffRule};
pub use node::{FloatBits, Func, Id, Node, Rational, parse_decimal, rat_from_f64, rat_to_f64};
pub use nodes::Nodes;
pub use parse::{MAX_NESTING, ParseError, parse_expr, parse_expr_at};
pub use print::{PrintMode, PrintOptions, Printed, latex_symbol};
pub use simplify::rules::{FUNC_RULES as SIMPLIFY_RULES, FuncRule, POWER_RULES, PowerRule};
pub use simplify::{Basis, Factored, SumSplit};
pub use tape::{EvalError, Op, Tape};
