//! The statements and vector forms added for real designs (kept apart from `parse.rs`
//! so that grammar extensions merge cleanly): inputs on coordinate combinations and
//! between bodies, springs, potentials, dampers, and scalar × vector terms.

use super::{PResult, Parser};
use crate::expr::parse_expr_at;
use crate::model::ast::*;
use crate::model::diag::Span;

impl Parser<'_> {
    /// The statements of this file; `None` if `kw` is none of them.
    pub(super) fn extended_statement(
        &mut self,
        kw: &Name,
        m: &mut ModelFile,
    ) -> Option<PResult<()>> {
        let start = kw.span.start;
        Some(match kw.text.as_str() {
            "input" => self.input_stmt(start).map(|i| m.inputs.push(i)),
            "spring" => self.spring_stmt(start).map(|s| m.springs.push(s)),
            "potential" => self.expr().map(|e| m.potentials.push(e)),
            "damping" => self.damping_stmt(start).map(|d| m.dampers.push(d)),
            "limit" => self.limit_stmt(start).map(|l| m.limits.push(l)),
            "swing_angle" => self.swing_angle_stmt(kw, m),
            _ => return None,
        })
    }

    /// `on EXPR` or `between A B`, after the statement's leading part.
    fn target(&mut self, what: &str) -> PResult<Target> {
        let kw = self.ident(&format!(
            "`on` or `between` ({what} acts on a coordinate combination, `on q2 - q1`, \
             or between two bodies, `between thigh shank`)"
        ))?;
        match kw.text.as_str() {
            "on" => Ok(Target::On(self.expr()?)),
            "between" => {
                let a = self.ident("a body name (`between BODY BODY`)")?;
                let b = self.ident("a second body name (`between BODY BODY`)")?;
                Ok(Target::Between(a, b))
            }
            other => self.err(
                kw.span,
                format!(
                    "expected `on` or `between`, found `{other}` ({what} acts `on` a coordinate \
                     combination or `between` two bodies)"
                ),
            ),
        }
    }

    fn input_stmt(&mut self, start: usize) -> PResult<Input> {
        let name = self.ident("an input name")?;
        let target = self.target("an input")?;
        Ok(Input {
            name,
            target,
            span: Span::new(start, self.pos),
        })
    }

    fn spring_stmt(&mut self, start: usize) -> PResult<Spring> {
        let stiffness = self.scalar_before_keyword("a stiffness")?;
        let target = self.target("a spring")?;
        self.skip_blank();
        let rest = if self.src[self.pos..].starts_with("rest")
            && !self.src[self.pos + 4..]
                .starts_with(|c: char| c.is_ascii_alphanumeric() || c == '_')
        {
            self.pos += 4;
            Some(self.expr()?)
        } else {
            None
        };
        Ok(Spring {
            stiffness,
            target,
            rest,
            span: Span::new(start, self.pos),
        })
    }

    fn damping_stmt(&mut self, start: usize) -> PResult<Damper> {
        let coefficient = self.scalar_before_keyword("a damping coefficient")?;
        let target = self.target("a damper")?;
        Ok(Damper {
            coefficient,
            target,
            span: Span::new(start, self.pos),
        })
    }

    /// An expression ending before the keyword `on` or `between` (which the
    /// expression parser would otherwise read as a juxtaposed name).
    fn scalar_before_keyword(&mut self, what: &str) -> PResult<Expr> {
        self.skip_blank();
        let line_end = self.src[self.pos..]
            .find(['\n', ';'])
            .map_or(self.src.len(), |i| self.pos + i);
        let line = &self.src[self.pos..line_end];
        let end = [" on ", " between ", "\ton ", "\tbetween "]
            .iter()
            .filter_map(|k| line.find(k))
            .min()
            .map(|i| self.pos + i);
        let Some(end) = end else {
            return self.err(
                Span::new(self.pos, line_end),
                format!("expected {what} followed by `on EXPR` or `between BODY BODY`"),
            );
        };
        let start = self.pos;
        let trimmed = self.src[start..end].trim_end().len();
        match parse_expr_at(&self.src[..end], start, self.arena) {
            Ok((id, stop)) if self.src[stop..end].trim().is_empty() => {
                self.pos = end;
                Ok(Expr {
                    id,
                    span: Span::new(start, start + trimmed),
                })
            }
            Ok((_, stop)) => {
                self.pos = stop;
                let found = self.found();
                self.err(
                    Span::new(stop, stop + 1),
                    format!("expected `on` or `between` after {what}, found {found}"),
                )
            }
            Err(e) => self.err(Span::new(e.offset, e.offset + e.len.max(1)), e.message),
        }
    }

    /// Where `s * v` puts its `*`: a top-level `*` of the current vector term that is
    /// followed by a vector (`[`, a name). `None`: the term is not scaled.
    pub(super) fn scale_star(&self) -> Option<usize> {
        let bytes = self.src.as_bytes();
        let (mut depth, mut star, mut prev) = (0i32, None, b' ');
        let mut i = self.pos;
        while i < bytes.len() {
            let c = bytes[i];
            match c {
                b'(' | b'[' => depth += 1,
                b')' | b']' if depth == 0 => break,
                b')' | b']' => depth -= 1,
                b',' | b'}' | b'\n' | b';' if depth == 0 => break,
                b'+' | b'-' if depth == 0 => {
                    let operand_before =
                        prev.is_ascii_alphanumeric() || matches!(prev, b')' | b']' | b'_' | b'.');
                    let exponent =
                        matches!(prev, b'e' | b'E') && i >= 2 && bytes[i - 2].is_ascii_digit();
                    if operand_before && !exponent {
                        break;
                    }
                }
                b'*' if depth == 0 => star = Some(i),
                _ => {}
            }
            if !c.is_ascii_whitespace() {
                prev = c;
            }
            i += 1;
        }
        let s = star?;
        let after = self.src[s + 1..].trim_start();
        (after.starts_with('[') || after.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_'))
            .then_some(s)
    }

    /// `s * v` with the `*` at `star`.
    pub(super) fn scaled_term(&mut self, star: usize) -> PResult<VecTerm> {
        let start = self.pos;
        let (id, stop) = parse_expr_at(&self.src[..star], start, self.arena).map_err(|e| {
            crate::model::Diagnostic::at(
                self.file,
                self.src,
                Span::new(e.offset, e.offset + e.len.max(1)),
                e.message,
            )
        })?;
        if !self.src[stop..star].trim().is_empty() {
            return self.err(
                Span::new(stop, star),
                "expected `*` between the scale and the vector (`s * [x, z]` or `s * point`)",
            );
        }
        let trimmed = self.src[start..star].trim_end().len();
        let scale = Expr {
            id,
            span: Span::new(start, start + trimmed),
        };
        self.pos = star + 1;
        let v = self.vec_term()?;
        Ok(VecTerm::Scaled(scale, Box::new(v)))
    }
}
