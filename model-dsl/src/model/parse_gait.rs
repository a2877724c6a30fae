//! The statements the gait planner reads (kept apart from `parse.rs` so that grammar
//! extensions merge cleanly): `limit q5 in [-2.5, 0]`, a coordinate's box (either end
//! may be `-inf` or `inf`), and `swing_angle EXPR`, the swing leg's absolute angle.

use super::{PResult, Parser, is_ident_continue};
use crate::model::ast::*;
use crate::model::diag::Span;

impl Parser<'_> {
    /// `limit q in [lo, hi]` after the keyword (which starts at `start`).
    pub(super) fn limit_stmt(&mut self, start: usize) -> PResult<Limit> {
        let coordinate = self.ident("a coordinate name (`limit q5 in [-2.5, 0]`)")?;
        self.expect_keyword("in")?;
        self.expect('[')?;
        let lo = self.limit_end()?;
        self.expect(',')?;
        let hi = self.limit_end()?;
        self.expect(']')?;
        Ok(Limit {
            coordinate,
            lo,
            hi,
            span: Span::new(start, self.pos),
        })
    }

    /// One end of a box: `inf`, `-inf` or a constant expression.
    fn limit_end(&mut self) -> PResult<LimitEnd> {
        self.skip_blank();
        let start = self.pos;
        let rest = &self.src[start..];
        let (negative, word) = match rest.strip_prefix('-') {
            Some(r) => (true, r.trim_start_matches([' ', '\t'])),
            None => (false, rest),
        };
        if let Some(after) = word.strip_prefix("inf")
            && !after.starts_with(is_ident_continue)
        {
            let end = self.src.len() - after.len();
            self.pos = end;
            return Ok(LimitEnd::Infinite {
                negative,
                span: Span::new(start, end),
            });
        }
        Ok(LimitEnd::Value(self.expr()?))
    }

    /// `swing_angle EXPR` after the keyword `kw`.
    pub(super) fn swing_angle_stmt(&mut self, kw: &Name, m: &mut ModelFile) -> PResult<()> {
        if m.swing_angle.is_some() {
            return self.err(kw.span, "`swing_angle` may appear only once");
        }
        let value = self.expr()?;
        m.swing_angle = Some(SwingAngle {
            keyword: kw.span,
            value,
        });
        Ok(())
    }
}
