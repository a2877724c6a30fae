//! The symbolic engine: expressions in a hash-consed arena, canonical
//! simplification, differentiation, solving for one variable, common
//! subexpression elimination ([`Tape`]) and printers (text, LaTeX, Rust).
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
pub use parse::{MAX_NESTING, ParseError, parse_expr, parse_expr_at};
pub use print::{PrintMode, PrintOptions, Printed};
pub use simplify::rules::{FUNC_RULES as SIMPLIFY_RULES, FuncRule, POWER_RULES, PowerRule};
pub use tape::{EvalError, Op, Tape};
