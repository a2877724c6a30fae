//! The model-file parser: statements line by line, expressions by `expr::parse_expr_at`.
//!
//! The grammar is documented in `models/README.md`. Comments (`#` to the end of the
//! line) are blanked out first, so byte offsets (and so `line:col`) are unchanged.

use super::ast::*;
use super::diag::{Diagnostic, Span};
use crate::expr::{Arena, parse_expr_at};

/// Parse a model file's source. `file` is used in diagnostics only.
pub fn parse(file: &str, src: &str, arena: &mut Arena) -> Result<ModelFile, Diagnostic> {
    // A UTF-8 byte-order mark (some editors write one) is not part of the text.
    let bom = if src.starts_with('\u{feff}') {
        "\u{feff}".len()
    } else {
        0
    };
    let blanked = " ".repeat(bom) + &src[bom..];
    if let Some((at, c)) = blanked
        .char_indices()
        .find(|&(_, c)| c.is_control() && !matches!(c, '\n' | '\r' | '\t'))
    {
        let printable: String = blanked
            .chars()
            .map(|c| {
                if c.is_control() && !matches!(c, '\n' | '\r' | '\t') {
                    ' '
                } else {
                    c
                }
            })
            .collect();
        return Err(Diagnostic::at(
            file,
            &printable,
            Span::new(at, at + 1),
            format!(
                "control character U+{:04X} in the model file (a model file is plain text)",
                c as u32
            ),
        ));
    }
    let clean = blank_comments(&blanked);
    let mut p = Parser {
        file,
        src: &clean,
        pos: 0,
        arena,
    };
    p.model_file()
}

/// Replace every comment by spaces (newlines kept), keeping byte offsets.
fn blank_comments(src: &str) -> String {
    let mut out = String::with_capacity(src.len());
    let mut in_comment = false;
    for c in src.chars() {
        if c == '#' {
            in_comment = true;
        }
        if c == '\n' {
            in_comment = false;
        }
        if in_comment {
            for _ in 0..c.len_utf8() {
                out.push(' ');
            }
        } else {
            out.push(c);
        }
    }
    out
}

/// The statement keywords (a body field never has one of these names).
const STATEMENTS: &[&str] = &[
    "model",
    "coordinates",
    "param",
    "let",
    "gravity",
    "point",
    "body",
    "input",
    "spring",
    "potential",
    "damping",
    "contact",
    "relabel",
    "flat",
    "pose",
    "limit",
    "swing_angle",
];

struct Parser<'a> {
    file: &'a str,
    src: &'a str,
    pos: usize,
    arena: &'a mut Arena,
}

type PResult<T> = Result<T, Diagnostic>;

impl Parser<'_> {
    fn err<T>(&self, span: Span, message: impl Into<String>) -> PResult<T> {
        Err(Diagnostic::at(self.file, self.src, span, message))
    }

    fn peek(&self) -> Option<char> {
        self.src[self.pos..].chars().next()
    }

    /// Skip spaces and tabs (and `\r`), not newlines.
    fn skip_blank(&mut self) {
        while let Some(c) = self.peek() {
            if c == ' ' || c == '\t' || c == '\r' {
                self.pos += 1;
            } else {
                break;
            }
        }
    }

    /// Skip all whitespace including newlines and `;`.
    fn skip_lines(&mut self) {
        while let Some(c) = self.peek() {
            if c.is_whitespace() || c == ';' {
                self.pos += c.len_utf8();
            } else {
                break;
            }
        }
    }

    /// A description of what is at the cursor, for "found …".
    fn found(&self) -> String {
        match self.peek() {
            None => "end of file".into(),
            Some('\n') => "end of line".into(),
            Some(c) if is_ident_start(c) => {
                let end = self.ident_end(self.pos);
                format!("`{}`", &self.src[self.pos..end])
            }
            Some(c) => format!("`{c}`"),
        }
    }

    fn here(&self) -> Span {
        let len = self.peek().map_or(0, char::len_utf8);
        Span::new(self.pos, self.pos + len)
    }

    fn ident_end(&self, start: usize) -> usize {
        let mut end = start;
        for (i, c) in self.src[start..].char_indices() {
            if (i == 0 && is_ident_start(c)) || (i > 0 && is_ident_continue(c)) {
                end = start + i + c.len_utf8();
            } else {
                break;
            }
        }
        end
    }

    fn ident(&mut self, what: &str) -> PResult<Name> {
        self.skip_blank();
        match self.peek() {
            Some(c) if is_ident_start(c) => {
                let start = self.pos;
                let end = self.ident_end(start);
                self.pos = end;
                Ok(Name {
                    text: self.src[start..end].to_string(),
                    span: Span::new(start, end),
                })
            }
            _ => self.err(
                self.here(),
                format!("expected {what}, found {}", self.found()),
            ),
        }
    }

    fn eat(&mut self, c: char) -> bool {
        self.skip_blank();
        if self.peek() == Some(c) {
            self.pos += c.len_utf8();
            true
        } else {
            false
        }
    }

    fn expect(&mut self, c: char) -> PResult<()> {
        if self.eat(c) {
            Ok(())
        } else {
            self.err(
                self.here(),
                format!("expected `{c}`, found {}", self.found()),
            )
        }
    }

    fn expect_keyword(&mut self, kw: &str) -> PResult<()> {
        let name = self.ident(&format!("`{kw}`"))?;
        if name.text == kw {
            Ok(())
        } else {
            self.err(name.span, format!("expected `{kw}`, found `{}`", name.text))
        }
    }

    fn expr(&mut self) -> PResult<Expr> {
        self.skip_blank();
        let start = self.pos;
        if matches!(self.peek(), None | Some('\n') | Some(';') | Some(',')) {
            return self.err(
                self.here(),
                format!("expected an expression, found {}", self.found()),
            );
        }
        match parse_expr_at(self.src, start, self.arena) {
            Ok((id, end)) => {
                self.pos = end;
                let trimmed = self.src[start..end].trim_end().len();
                Ok(Expr {
                    id,
                    span: Span::new(start, start + trimmed),
                })
            }
            Err(e) => {
                let len = e.len.max(1);
                let mut message = e.message;
                if message == "expected expression, found `[`" {
                    message += ": a scalar is expected here; a vector `[x, z]` belongs in a \
                                `point`, a body's `com` or a term `s * [x, z]` of one";
                }
                self.err(Span::new(e.offset, e.offset + len), message)
            }
        }
    }

    fn vec_term(&mut self) -> PResult<VecTerm> {
        self.skip_blank();
        if let Some(star) = self.scale_star() {
            return self.scaled_term(star);
        }
        if self.eat('[') {
            let x = self.expr()?;
            if !self.eat(',') {
                return self.err(
                    self.here(),
                    format!(
                        "a point has 2 components [x, z]: expected `,`, found {}",
                        self.found()
                    ),
                );
            }
            let z = self.expr()?;
            if !self.eat(']') {
                let msg = if self.peek() == Some(',') {
                    "a point has 2 components [x, z], found a third".to_string()
                } else {
                    format!("expected `]`, found {}", self.found())
                };
                return self.err(self.here(), msg);
            }
            Ok(VecTerm::Literal(x, z))
        } else {
            match self.peek() {
                Some(c) if is_ident_start(c) => Ok(VecTerm::Point(self.ident("a point")?)),
                _ => self.err(
                    self.here(),
                    format!("expected a point name or `[x, z]`, found {}", self.found()),
                ),
            }
        }
    }

    fn vec_expr(&mut self) -> PResult<VecExpr> {
        self.skip_blank();
        let start = self.pos;
        let mut negated = self.eat('-');
        let mut terms = Vec::new();
        loop {
            terms.push((negated, self.vec_term()?));
            if self.eat('+') {
                negated = false;
            } else if self.eat('-') {
                negated = true;
            } else {
                break;
            }
        }
        self.skip_blank();
        if matches!(self.peek(), Some('*') | Some('/')) {
            return self.err(
                self.here(),
                "a vector is scaled from the left: write `s * v` (e.g. `0.5*hip`, \
                 `l*[sin(q1), cos(q1)]`); dividing a vector is `(1/s) * v`",
            );
        }
        Ok(VecExpr {
            terms,
            span: Span::new(start, self.pos),
        })
    }

    /// After a statement: only blanks until a newline, `;` or the end.
    fn end_of_statement(&mut self) -> PResult<()> {
        self.skip_blank();
        match self.peek() {
            None | Some('\n') | Some(';') => Ok(()),
            _ => self.err(
                self.here(),
                format!("expected end of line, found {}", self.found()),
            ),
        }
    }

    fn model_file(&mut self) -> PResult<ModelFile> {
        let mut m = ModelFile::default();
        loop {
            self.skip_lines();
            if self.peek().is_none() {
                break;
            }
            let kw = self.ident("a statement (`model`, `coordinates`, `param`, ...)")?;
            self.statement(&kw, &mut m)?;
            self.end_of_statement()?;
        }
        Ok(m)
    }

    fn statement(&mut self, kw: &Name, m: &mut ModelFile) -> PResult<()> {
        let once = |this: &Self, taken: bool| {
            if taken {
                this.err(kw.span, format!("`{}` may appear only once", kw.text))
            } else {
                Ok(())
            }
        };
        match kw.text.as_str() {
            "model" => {
                once(self, m.name.is_some())?;
                m.name = Some(self.ident("the model's name")?);
            }
            "coordinates" => {
                once(self, !m.coordinates.is_empty())?;
                m.coordinates.push(self.ident("a coordinate name")?);
                while self.eat(',') {
                    m.coordinates.push(self.ident("a coordinate name")?);
                }
                m.coordinates_span = Span::new(kw.span.start, self.pos);
            }
            "param" => {
                let name = self.ident("a parameter name")?;
                self.expect('=')?;
                let default = self.expr()?;
                m.params.push(Param { name, default });
            }
            "let" => {
                let name = self.ident("a name")?;
                self.expect('=')?;
                let value = self.expr()?;
                m.lets.push(Let { name, value });
            }
            "gravity" => {
                once(self, m.gravity.is_some())?;
                m.gravity = Some(self.expr()?);
                self.skip_blank();
                let start = self.pos;
                if self.peek().is_some_and(is_ident_start)
                    && &self.src[start..self.ident_end(start)] == "slope"
                {
                    self.expect_keyword("slope")?;
                    m.slope = Some(self.expr()?);
                }
            }
            "point" => {
                let name = self.ident("a point name")?;
                self.expect('=')?;
                let position = self.vec_expr()?;
                m.points.push(Point { name, position });
            }
            "body" => m.bodies.push(self.body(kw.span.start)?),
            "contact" => {
                once(self, m.contact.is_some())?;
                m.contact = Some(self.ident("a point name")?);
            }
            "relabel" => {
                once(self, m.relabel.is_some())?;
                let mut maps = Vec::new();
                loop {
                    let c = self.ident("a coordinate name")?;
                    self.expect('=')?;
                    maps.push((c, self.expr()?));
                    if !self.eat(',') {
                        break;
                    }
                }
                m.relabel = Some(Relabel {
                    maps,
                    span: Span::new(kw.span.start, self.pos),
                });
            }
            "pose" => {
                once(self, m.pose.is_some())?;
                let mut values = Vec::new();
                loop {
                    let c = self.ident("a coordinate name (`pose q1 = 0.1, q2 = pi`)")?;
                    self.expect('=')?;
                    values.push((c, self.expr()?));
                    if !self.eat(',') {
                        break;
                    }
                }
                m.pose = Some(Pose {
                    values,
                    span: Span::new(kw.span.start, self.pos),
                });
            }
            "flat" => {
                once(self, m.flat.is_some())?;
                let name = self.ident("the flat output's name")?;
                self.expect('=')?;
                let value = self.expr()?;
                let mut others = Vec::new();
                while self.eat(',') {
                    let name = self.ident("the flat output's next component")?;
                    self.expect('=')?;
                    others.push((name, self.expr()?));
                }
                m.flat = Some(Flat {
                    name,
                    value,
                    others,
                });
            }
            other => {
                if let Some(r) = self.extended_statement(kw, m) {
                    return r;
                }
                return self.err(
                    kw.span,
                    format!(
                        "unknown statement `{other}`; expected one of model, coordinates, param, \
                         let, gravity, point, body, input, spring, potential, damping, contact, relabel, flat, pose, limit, swing_angle"
                    ),
                );
            }
        }
        Ok(())
    }

    fn body(&mut self, start: usize) -> PResult<Body> {
        let name = self.ident("a body name")?;
        self.skip_blank();
        let brace = self.here();
        self.expect('{')?;
        let unclosed = |this: &Self, before: &str| {
            this.err(
                brace,
                format!(
                    "unclosed `{{` of body `{}`: expected `}}` before {before}",
                    name.text
                ),
            )
        };
        let (mut mass, mut com, mut inertia, mut angle) = (None, None, None, None);
        loop {
            self.skip_lines();
            while self.eat(',') {
                self.skip_lines();
            }
            if self.eat('}') {
                break;
            }
            if self.peek().is_none() {
                return unclosed(self, "the end of the file");
            }
            let key = self.ident("`mass`, `com`, `inertia`, `angle` or `}`")?;
            if STATEMENTS.contains(&key.text.as_str()) {
                let line = self.src[..key.span.start].matches('\n').count() + 1;
                return unclosed(
                    self,
                    &format!("the `{}` statement on line {line}", key.text),
                );
            }
            self.expect('=')?;
            let dup = |this: &Self, taken: bool| {
                if taken {
                    this.err(key.span, format!("`{}` given twice", key.text))
                } else {
                    Ok(())
                }
            };
            match key.text.as_str() {
                "mass" => {
                    dup(self, mass.is_some())?;
                    mass = Some(self.expr()?);
                }
                "com" => {
                    dup(self, com.is_some())?;
                    com = Some(self.vec_expr()?);
                }
                "inertia" => {
                    dup(self, inertia.is_some())?;
                    inertia = Some(self.expr()?);
                }
                "angle" => {
                    dup(self, angle.is_some())?;
                    angle = Some(self.expr()?);
                }
                other => {
                    return self.err(
                        key.span,
                        format!(
                            "unknown body field `{other}`; expected mass, com, inertia or angle"
                        ),
                    );
                }
            }
            self.skip_blank();
            if !matches!(self.peek(), Some(',') | Some('\n') | Some(';') | Some('}')) {
                return self.err(
                    self.here(),
                    format!("expected `,` or `}}`, found {}", self.found()),
                );
            }
        }
        let span = Span::new(start, self.pos);
        let missing = |what: &str| {
            Diagnostic::at(
                self.file,
                self.src,
                name.span,
                format!("body `{}` has no `{what}`", name.text),
            )
        };
        let mass = mass.ok_or_else(|| missing("mass"))?;
        let com = com.ok_or_else(|| missing("com"))?;
        if inertia.is_some() && angle.is_none() {
            return Err(Diagnostic::at(
                self.file,
                self.src,
                name.span,
                format!(
                    "body `{}` has `inertia` but no `angle`: the rotational energy needs the \
                     body's absolute angle (`angle = ...`, measured like the coordinates)",
                    name.text
                ),
            ));
        }
        Ok(Body {
            name,
            mass,
            com,
            inertia,
            angle,
            span,
        })
    }
}

fn is_ident_start(c: char) -> bool {
    c.is_ascii_alphabetic() || c == '_'
}

fn is_ident_continue(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

#[path = "parse_ext.rs"]
mod ext;

#[path = "parse_gait.rs"]
mod gait;

#[cfg(test)]
#[path = "parse_tests.rs"]
mod tests;
