//! The model language: grammar ([`parse()`]), AST ([`ast`]), diagnostics ([`Diagnostic`])
//! and validation into a [`Mechanism`] ([`validate()`]). The grammar is documented in
//! `models/README.md`.

pub mod ast;
mod diag;
mod parse;
mod validate;

pub use diag::{Diagnostic, Span};
pub use parse::parse;
pub use validate::{
    FigureDecl, LetDef, Mechanism, PI_NAME, ResolvedBody, ResolvedDamper, ResolvedInput,
    ResolvedLimit, ResolvedSwing, VecShape, eval_const, validate,
};

use crate::expr::Arena;

/// Parse and validate a model file's source.
pub fn load(file: &str, src: &str, arena: &mut Arena) -> Result<Mechanism, Diagnostic> {
    let m = parse(file, src, arena)?;
    validate(file, src, &m, arena)
}
