//! Config errors that point into the TOML text: the file, line and column,
//! the line itself and a caret under the value (or key) at fault.
//!
//! A config is parsed once into toml's spanned document ([`DeTable`]) and
//! every table is deserialized from it, so a type error (`tol = "x"`)
//! keeps the span of its value; a [`SettingsError::Invalid`] from
//! `validate()` names a dotted path (`collocation.solver.tol`,
//! `guess.q_minus[1]`) whose span is looked up in the same document.
//!
//! ```
//! let e = planner::PlanSettings::from_toml("[solver]\nmax_iter = 0\n").unwrap_err();
//! let text = e.in_file("plan.toml").to_string();
//! assert!(text.starts_with("plan.toml:2:12: bad setting `solver.max_iter`"), "{text}");
//! assert!(text.contains("2 | max_iter = 0\n  |            ^"), "{text}");
//! ```

use super::SettingsError;
use std::fmt;
use std::ops::Range;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// Where in the config text an error is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    /// Line, from 1.
    pub line: usize,
    /// Column (in characters), from 1.
    pub column: usize,
    /// The whole line.
    pub text: String,
    /// Characters to underline (at least 1).
    pub width: usize,
}

impl Location {
    /// The location of byte range `span` in `text` (`None` if it lies outside).
    pub fn of(text: &str, span: Range<usize>) -> Option<Self> {
        let start = span.start.min(text.len());
        if !text.is_char_boundary(start) {
            return None;
        }
        let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
        let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
        let line = text[..line_start].matches('\n').count() + 1;
        let column = text[line_start..start].chars().count() + 1;
        let end = span.end.clamp(start, line_end);
        let width = text.get(start..end).map_or(1, |s| s.chars().count()).max(1);
        let shown = text[line_start..line_end].trim_end_matches('\r');
        // Control characters (a NUL, a tab) would shift the caret or garble the terminal.
        let shown: String = shown
            .chars()
            .map(|c| if c.is_control() { ' ' } else { c })
            .collect();
        Some(Self {
            line,
            column,
            text: shown,
            width,
        })
    }
}

/// A config that cannot be used: the [`SettingsError`], where it is in the
/// text (when known) and, once the caller names it, the file.
#[derive(Clone, Debug, PartialEq)]
pub struct ConfigError {
    /// What is wrong.
    pub error: SettingsError,
    /// Where (`None`: not in the text, e.g. a default that conflicts with a set value).
    pub at: Option<Location>,
    /// The file's name as shown (`None`: shown as `config`).
    pub file: Option<String>,
}

impl ConfigError {
    /// `error` at byte range `span` of `text`.
    pub fn at(error: SettingsError, text: &str, span: Option<Range<usize>>) -> Self {
        Self {
            error,
            at: span.and_then(|s| Location::of(text, s)),
            file: None,
        }
    }

    /// A TOML syntax or type error (its own span) as a config error; a
    /// type error names its key's dotted path, after `prefix` (`collocation.`).
    pub fn toml(e: &toml::de::Error, text: &str, prefix: &str) -> Self {
        let message = e.message().trim_end();
        // Without the input toml shows the keys as a last line "in `a.b`".
        let shown = e.to_string();
        let path = shown
            .trim_end()
            .rsplit_once('\n')
            .and_then(|(_, last)| last.strip_prefix("in `")?.strip_suffix('`'));
        let message = match path {
            Some(p) => format!("`{prefix}{p}`: {message}"),
            None if !prefix.is_empty() => {
                format!("in `{}`: {message}", prefix.trim_end_matches('.'))
            }
            None => message.to_string(),
        };
        Self::at(SettingsError::Parse(message), text, e.span())
    }

    /// The same error, shown as being in `file`.
    pub fn in_file(mut self, file: impl fmt::Display) -> Self {
        self.file = Some(file.to_string());
        self
    }
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let file = self.file.as_deref().unwrap_or("config");
        match &self.at {
            None => write!(f, "{file}: {}", self.error),
            Some(at) => {
                let gutter = " ".repeat(at.line.to_string().len());
                writeln!(f, "{file}:{}:{}: {}", at.line, at.column, self.error)?;
                writeln!(f, "{gutter} |")?;
                writeln!(f, "{} | {}", at.line, at.text)?;
                write!(
                    f,
                    "{gutter} | {}{}",
                    " ".repeat(at.column - 1),
                    "^".repeat(at.width)
                )
            }
        }
    }
}

impl std::error::Error for ConfigError {}

/// One segment of a dotted path: a key and the array indices after it
/// (`q_minus[1]` → `("q_minus", [1])`).
fn segment(s: &str) -> (&str, Vec<usize>) {
    let (key, rest) = s.split_once('[').map_or((s, ""), |(k, r)| (k, r));
    let idx = rest
        .split('[')
        .filter_map(|i| i.trim_end_matches(']').parse().ok())
        .collect();
    (key, idx)
}

/// The span of the value at the dotted `path` in `root` (`None` if the
/// file does not set it).
pub fn span_of(root: &DeTable<'_>, path: &str) -> Option<Range<usize>> {
    let mut table = root;
    let mut parts = path.split('.').peekable();
    while let Some(part) = parts.next() {
        let (key, idx) = segment(part);
        let mut v: &Spanned<DeValue<'_>> = table.get(key)?;
        for i in idx {
            v = match v.get_ref() {
                DeValue::Array(a) => a.get(i)?,
                _ => return None,
            };
        }
        if parts.peek().is_none() {
            return Some(v.span());
        }
        table = match v.get_ref() {
            DeValue::Table(t) => t,
            _ => return None,
        };
    }
    None
}

/// The span of the key `key` of `table`.
pub fn key_span(table: &DeTable<'_>, key: &str) -> Option<Range<usize>> {
    table.get_key_value(key).map(|(k, _)| k.span())
}

/// `error` located in `text`: an [`SettingsError::Invalid`] at its path's
/// value in `root`, a [`SettingsError::Conflict`] at the value of the key of
/// its pair that the file sets.
pub fn locate(error: SettingsError, text: &str, root: &DeTable<'_>) -> ConfigError {
    let (error, span) = match error {
        SettingsError::Invalid { name, .. } => {
            let span = span_of(root, name);
            (error, span)
        }
        // Blame the key of the pair that the file sets (the second when both).
        SettingsError::Conflict(mut c) => {
            let span = match (span_of(root, c.name), span_of(root, c.other)) {
                (None, Some(span)) => {
                    std::mem::swap(&mut c.name, &mut c.other);
                    Some(span)
                }
                (span, _) => span,
            };
            (SettingsError::Conflict(c), span)
        }
        e => (e, None),
    };
    ConfigError::at(error, text, span)
}

/// Parse `text` as a spanned TOML document.
pub fn parse(text: &str) -> Result<Spanned<DeTable<'_>>, ConfigError> {
    DeTable::parse(text).map_err(|e| ConfigError::toml(&e, text, ""))
}

/// Deserialize `T` from a spanned value of the document `text`, found at
/// the dotted path `prefix` (`collocation.`; `""` for the root).
pub fn deserialize<'i, T: serde::Deserialize<'i>>(
    value: Spanned<DeValue<'i>>,
    text: &str,
    prefix: &str,
) -> Result<T, ConfigError> {
    T::deserialize(toml::de::ValueDeserializer::from(value))
        .map_err(|e| ConfigError::toml(&e, text, prefix))
}
