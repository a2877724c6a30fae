//! Diagnostics: an error at a place in a model file, printed `file:line:col: message`.

use std::fmt;

/// A byte range in a model file's source.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Span {
    /// First byte.
    pub start: usize,
    /// One past the last byte (`start` for an empty span).
    pub end: usize,
}

impl Span {
    /// The span `start..end`.
    pub fn new(start: usize, end: usize) -> Self {
        Span { start, end }
    }
}

/// An error located in a model file.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub struct Diagnostic {
    /// The file name (or the name given to `from_source`).
    pub file: String,
    /// 1-based line (0 when the error has no place, e.g. an unreadable file).
    pub line: usize,
    /// 1-based column, in characters.
    pub col: usize,
    /// The byte range the error points at.
    pub span: Span,
    /// What went wrong, e.g. "expected `=`, found `:`".
    pub message: String,
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            write!(f, "{}: {}", self.file, self.message)
        } else {
            write!(
                f,
                "{}:{}:{}: {}",
                self.file, self.line, self.col, self.message
            )
        }
    }
}

impl Diagnostic {
    /// A diagnostic at `span` of `src`, with line and column computed from it.
    pub fn at(file: &str, src: &str, span: Span, message: impl Into<String>) -> Self {
        let start = span.start.min(src.len());
        let before = &src[..floor_char_boundary(src, start)];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let col = before[line_start..].chars().count() + 1;
        Diagnostic {
            file: file.to_string(),
            line,
            col,
            span,
            message: message.into(),
        }
    }

    /// A diagnostic without a place in the file.
    pub fn whole_file(file: &str, message: impl Into<String>) -> Self {
        Diagnostic {
            file: file.to_string(),
            line: 0,
            col: 0,
            span: Span::default(),
            message: message.into(),
        }
    }
}

/// The largest char boundary `<= i`.
pub(crate) fn floor_char_boundary(s: &str, mut i: usize) -> usize {
    i = i.min(s.len());
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column() {
        let src = "model x\ncoordinates q1\n  bad";
        let d = Diagnostic::at("f.model", src, Span::new(25, 28), "unexpected");
        assert_eq!(d.to_string(), "f.model:3:3: unexpected");
    }
}
