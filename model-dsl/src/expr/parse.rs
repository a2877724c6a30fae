//! Parser of the model language's infix expressions.
//!
//! Grammar (usual precedence, `^` right-associative, binds tighter than
//! unary minus, so `-x^2 = -(x^2)` and `2^-1` is allowed):
//! ```text
//! expr  := term (("+" | "-") term)*
//! term  := unary (("*" | "/") unary)*
//! unary := "-" unary | power
//! power := atom ("^" unary)?
//! atom  := NUMBER | IDENT | FUNC "(" expr ")" | "(" expr ")"
//! ```
//! Numbers (`2`, `0.07`, `1e-3`) are exact rationals. Functions: `sin cos
//! tan asin acos atan sqrt exp ln`; `pi` is π. Whitespace is free; a newline
//! ends the expression at parenthesis depth 0 unless an operand is still
//! expected (so a line may end with `+`). `#` and `//` start a comment to
//! the end of the line, which (at depth 0, after an operand) also ends the
//! expression.

use super::arena::Arena;
use super::node::{Func, Id, parse_decimal};

/// A syntax error at a byte span of the source.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message} (at byte {offset})")]
pub struct ParseError {
    /// Byte offset of the offending token.
    pub offset: usize,
    /// Its length in bytes (0 at end of input).
    pub len: usize,
    /// What went wrong, e.g. "expected expression, found `)`".
    pub message: String,
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(String),
    Ident(String),
    Op(u8),
    LParen,
    RParen,
    Comma,
    /// A newline or a comment at depth 0 (may end the expression).
    Break,
    /// Anything that cannot appear in an expression (`;`, `]`, `}`, `=`, …).
    Other(char),
    Eof,
}

struct Parser<'a> {
    src: &'a str,
    pos: usize,
    depth: usize,
    /// Recursion depth of `unary`, bounded by [`MAX_NESTING`].
    nest: usize,
}

/// Deepest nesting of parentheses, calls, unary signs and exponents.
pub const MAX_NESTING: usize = 200;

/// Parse a whole string as one expression.
pub fn parse_expr(src: &str, arena: &mut Arena) -> Result<Id, ParseError> {
    let (id, end) = parse_expr_at(src, 0, arena)?;
    let mut p = Parser {
        src,
        pos: end,
        depth: 0,
        nest: 0,
    };
    loop {
        let (tok, off, len) = p.peek();
        match tok {
            Tok::Eof => return Ok(id),
            Tok::Break => p.pos = off + len,
            t => {
                return Err(err(
                    off,
                    len,
                    format!(
                        "expected operator or end of input, found {}",
                        show(&t, src, off, len)
                    ),
                ));
            }
        }
    }
}

/// Parse one expression starting at byte `start` of `src`; stop (without
/// consuming) at the first token that cannot continue it: `;` `,` `]` `}`
/// an unmatched `)`, a newline or comment at depth 0, or end of input.
/// Returns the id and the byte offset just after the last consumed token.
pub fn parse_expr_at(
    src: &str,
    start: usize,
    arena: &mut Arena,
) -> Result<(Id, usize), ParseError> {
    if start > src.len() || !src.is_char_boundary(start) {
        return Err(err(
            start.min(src.len()),
            0,
            "start offset is not inside the source".into(),
        ));
    }
    let mut p = Parser {
        src,
        pos: start,
        depth: 0,
        nest: 0,
    };
    let id = p.expr(arena)?;
    Ok((id, p.pos))
}

fn err(offset: usize, len: usize, message: String) -> ParseError {
    ParseError {
        offset,
        len,
        message,
    }
}

fn show(t: &Tok, src: &str, off: usize, len: usize) -> String {
    match t {
        Tok::Eof => "end of input".into(),
        Tok::Break if src[off..].starts_with(['\n', '\r']) => "end of line".into(),
        Tok::Break => "a comment".into(),
        _ => format!("`{}`", &src[off..off + len]),
    }
}

impl Parser<'_> {
    /// Next token (offset, length) without consuming it. Skips blanks, and
    /// inside parentheses also newlines and comments.
    fn peek(&self) -> (Tok, usize, usize) {
        let b = self.src.as_bytes();
        let mut i = self.pos;
        loop {
            while i < b.len() && matches!(b[i], b' ' | b'\t') {
                i += 1;
            }
            if i >= b.len() {
                return (Tok::Eof, b.len(), 0);
            }
            let comment = b[i] == b'#' || (b[i] == b'/' && b.get(i + 1) == Some(&b'/'));
            let newline = b[i] == b'\n' || b[i] == b'\r';
            if comment || newline {
                if self.depth == 0 {
                    return (Tok::Break, i, 1);
                }
                if comment {
                    while i < b.len() && b[i] != b'\n' {
                        i += 1;
                    }
                } else {
                    i += 1;
                }
                continue;
            }
            break;
        }
        let c = b[i];
        if c.is_ascii_digit() || (c == b'.' && b.get(i + 1).is_some_and(|d| d.is_ascii_digit())) {
            let mut j = i;
            while j < b.len() && (b[j].is_ascii_digit() || b[j] == b'.') {
                j += 1;
            }
            if j < b.len() && (b[j] == b'e' || b[j] == b'E') {
                let mut k = j + 1;
                if k < b.len() && (b[k] == b'+' || b[k] == b'-') {
                    k += 1;
                }
                if k < b.len() && b[k].is_ascii_digit() {
                    while k < b.len() && b[k].is_ascii_digit() {
                        k += 1;
                    }
                    j = k;
                }
            }
            return (Tok::Num(self.src[i..j].to_string()), i, j - i);
        }
        if c.is_ascii_alphabetic() || c == b'_' {
            let mut j = i;
            while j < b.len() && (b[j].is_ascii_alphanumeric() || b[j] == b'_') {
                j += 1;
            }
            return (Tok::Ident(self.src[i..j].to_string()), i, j - i);
        }
        match c {
            b'+' | b'-' | b'*' | b'/' | b'^' => (Tok::Op(c), i, 1),
            b'(' => (Tok::LParen, i, 1),
            b')' => (Tok::RParen, i, 1),
            b',' => (Tok::Comma, i, 1),
            _ => {
                let ch = self.src[i..].chars().next().unwrap_or('?');
                (Tok::Other(ch), i, ch.len_utf8())
            }
        }
    }

    /// Peek for an operand: at depth 0, line breaks and comments are skipped (a line may
    /// end with an operator). When the next line cannot continue the expression, the
    /// error blames the operator that ends the line, not the next line.
    fn peek_operand(&mut self) -> Result<(Tok, usize, usize), ParseError> {
        let mut first_break = None;
        loop {
            let (t, off, len) = self.peek();
            if t != Tok::Break {
                if let Some(brk) = first_break {
                    self.check_continuation(brk, &t, off, len)?;
                }
                return Ok((t, off, len));
            }
            first_break.get_or_insert(off);
            let b = self.src.as_bytes();
            let mut i = off;
            if b[i] == b'\n' || b[i] == b'\r' {
                i += 1;
            } else {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            }
            self.pos = i;
        }
    }

    /// After a line break in operand position (at byte `brk`): does the next line's
    /// `t` at `off` continue the expression? It does not when it cannot start an operand
    /// (end of input, `,`, `)`, `]`, …) or when it is a name or number followed by another
    /// one, `=` or `{` (a new statement, e.g. `let b = 2`, or a body field).
    fn check_continuation(
        &self,
        brk: usize,
        t: &Tok,
        off: usize,
        len: usize,
    ) -> Result<(), ParseError> {
        let before = self.src[..brk].trim_end_matches([' ', '\t']);
        let Some(op) = before.chars().next_back().filter(|c| "+-*/^".contains(*c)) else {
            return Ok(());
        };
        let next_line = match t {
            Tok::Eof => None,
            Tok::Comma | Tok::RParen | Tok::Other(_) => Some(show(t, self.src, off, len)),
            Tok::Ident(_) | Tok::Num(_) => {
                let after = Parser {
                    src: self.src,
                    pos: off + len,
                    depth: 0,
                    nest: 0,
                };
                match after.peek() {
                    (Tok::Ident(_) | Tok::Num(_) | Tok::Other('=' | '{'), o, l) => {
                        Some(format!("`{}`", self.src[off..o + l].trim_end()))
                    }
                    _ => return Ok(()),
                }
            }
            _ => return Ok(()),
        };
        let message = match next_line {
            None => format!("expected an operand after `{op}`, found end of input"),
            Some(found) => format!(
                "expected an operand after `{op}` at the end of the line; the next line \
                 starts with {found}, which does not continue the expression"
            ),
        };
        Err(err(before.len() - op.len_utf8(), op.len_utf8(), message))
    }

    fn expr(&mut self, a: &mut Arena) -> Result<Id, ParseError> {
        let mut lhs = self.term(a)?;
        loop {
            match self.peek() {
                (Tok::Op(b'+'), off, _) => {
                    self.pos = off + 1;
                    let r = self.term(a)?;
                    lhs = a.add(lhs, r);
                }
                (Tok::Op(b'-'), off, _) => {
                    self.pos = off + 1;
                    let r = self.term(a)?;
                    lhs = a.sub(lhs, r);
                }
                _ => return Ok(lhs),
            }
        }
    }

    fn term(&mut self, a: &mut Arena) -> Result<Id, ParseError> {
        let mut lhs = self.unary(a)?;
        loop {
            match self.peek() {
                (Tok::Op(b'*'), off, _) => {
                    self.pos = off + 1;
                    let r = self.unary(a)?;
                    lhs = a.mul(lhs, r);
                }
                (Tok::Op(b'/'), off, _) => {
                    self.pos = off + 1;
                    let r = self.unary(a)?;
                    lhs = a.div(lhs, r);
                }
                _ => return Ok(lhs),
            }
        }
    }

    fn unary(&mut self, a: &mut Arena) -> Result<Id, ParseError> {
        self.nest += 1;
        if self.nest > MAX_NESTING {
            let (_, off, len) = self.peek();
            return Err(err(
                off,
                len,
                format!("expression nested more than {MAX_NESTING} levels deep"),
            ));
        }
        let r = self.unary_inner(a);
        self.nest -= 1;
        r
    }

    fn unary_inner(&mut self, a: &mut Arena) -> Result<Id, ParseError> {
        match self.peek_operand()? {
            (Tok::Op(b'-'), off, _) => {
                self.pos = off + 1;
                let x = self.unary(a)?;
                Ok(a.neg(x))
            }
            // The grammar has unary minus only; a leading `+` is more often a
            // slip (a lost operand: `a * + b`) than meant.
            (Tok::Op(b'+'), off, _) => Err(err(
                off,
                1,
                "unary `+` is not part of the grammar (only unary `-`): remove it, or \
                 check for a missing operand before it"
                    .into(),
            )),
            _ => self.power(a),
        }
    }

    fn power(&mut self, a: &mut Arena) -> Result<Id, ParseError> {
        let base = self.atom(a)?;
        if let (Tok::Op(b'^'), off, _) = self.peek() {
            self.pos = off + 1;
            let e = self.unary(a)?;
            return Ok(a.pow(base, e));
        }
        Ok(base)
    }

    fn atom(&mut self, a: &mut Arena) -> Result<Id, ParseError> {
        let (tok, off, len) = self.peek_operand()?;
        match tok {
            Tok::Num(s) => {
                let r = parse_decimal(&s)
                    .ok_or_else(|| err(off, len, format!("invalid number `{s}`")))?;
                self.pos = off + len;
                Ok(a.rat(r))
            }
            Tok::Ident(name) => {
                self.pos = off + len;
                if let (Tok::LParen, lp, _) = self.peek() {
                    let f = Func::from_name(&name).ok_or_else(|| {
                        err(off, len, format!("unknown function `{name}` (known: sin, cos, tan, asin, acos, atan, sqrt, exp, ln)"))
                    })?;
                    self.pos = lp + 1;
                    self.depth += 1;
                    let arg = self.expr(a)?;
                    let mut extra = 0;
                    let mut extra_off = 0;
                    while let (Tok::Comma, c, _) = self.peek() {
                        if extra == 0 {
                            extra_off = c;
                        }
                        self.pos = c + 1;
                        self.expr(a)?;
                        extra += 1;
                    }
                    if extra > 0 {
                        self.depth -= 1;
                        let (t, o, l) = self.peek();
                        if t != Tok::RParen {
                            // `sin(q1, cos(q1)]`: the comma belongs to an
                            // enclosing list, the `(` is the real error.
                            return Err(err(
                                lp,
                                1,
                                format!(
                                    "this `(` of `{name}(` is never closed: expected `)`, found {}",
                                    show(&t, self.src, o, l)
                                ),
                            ));
                        }
                        return Err(err(
                            extra_off,
                            1,
                            format!("`{name}` takes 1 argument, found {}", extra + 1),
                        ));
                    }
                    self.close(off)?;
                    return Ok(a.func(f, arg));
                }
                if Func::from_name(&name).is_some() {
                    let (t, o, l) = self.peek();
                    return Err(err(
                        o,
                        l,
                        format!(
                            "expected `(` after function `{name}`, found {}",
                            show(&t, self.src, o, l)
                        ),
                    ));
                }
                Ok(a.sym(&name))
            }
            Tok::LParen => {
                self.pos = off + 1;
                self.depth += 1;
                let x = self.expr(a)?;
                self.close(off)?;
                Ok(x)
            }
            t => Err(err(
                off,
                len,
                format!(
                    "expected expression, found {}",
                    show(&t, self.src, off, len)
                ),
            )),
        }
    }

    fn close(&mut self, open: usize) -> Result<(), ParseError> {
        let (t, off, len) = self.peek();
        if t == Tok::RParen {
            self.pos = off + 1;
            self.depth -= 1;
            Ok(())
        } else {
            // `open` is the `(` itself or the start of the function name before it.
            let open = open + self.src[open..].find('(').unwrap_or(0);
            let found = show(&t, self.src, off, len);
            if self.src[open..off].contains('\n') {
                // The `(` runs on into later lines: blame the bracket, name where it ended.
                let line = self.src[..off].matches('\n').count() + 1;
                let before = if t == Tok::Eof {
                    "the end of the file".to_string()
                } else {
                    format!("{found} on line {line}")
                };
                return Err(err(
                    open,
                    1,
                    format!("unclosed `(`: expected `)` before {before}"),
                ));
            }
            let line_start = self.src[..open].rfind('\n').map_or(0, |i| i + 1);
            let col = self.src[line_start..open].chars().count() + 1;
            Err(err(
                off,
                len,
                format!("expected `)` to close the `(` at column {col}, found {found}"),
            ))
        }
    }
}
