//! The derivations (a plain library, no macros): Euler–Lagrange dynamics, the impact map,
//! contact quantities and the flat inverse, all as expressions in one [`Arena`].
//!
//! ```
//! let d = model_dsl::derive::Derivation::from_source("biped2", model_dsl::BIPED2_SOURCE).unwrap();
//! assert_eq!(d.text(d.dynamics.mass[1]), "eps");
//! ```

pub mod calc;
pub mod compact;
pub mod contact;
pub mod euler_lagrange;
#[cfg(test)]
mod feature_tests;
pub mod figure;
#[cfg(test)]
mod figure_tests;
pub mod flat;
pub mod flat_class;
#[cfg(test)]
mod flat_class_tests;
pub mod impact;
mod impact_checks;
pub mod regular;
pub mod report;
#[cfg(test)]
mod slope_tests;

pub use contact::Contact;
pub use euler_lagrange::Dynamics;
pub use flat::FlatMap;
pub use flat_class::{FlatClass, Reason};
pub use impact::ImpactMap;

use crate::expr::{Arena, Id, PrintMode, PrintOptions};
use crate::model::{Diagnostic, Mechanism, load};

/// Everything derived from one model file.
#[derive(Clone, Debug)]
pub struct Derivation {
    /// The arena holding every expression below.
    pub arena: Arena,
    /// The validated model.
    pub mechanism: Mechanism,
    /// Swing-phase dynamics.
    pub dynamics: Dynamics,
    /// Impact map (`None`: the model declares no `contact`, so it has no impacts).
    pub impact: Option<ImpactMap>,
    /// Contact quantities.
    pub contact: Contact,
    /// The flat inverse, or why the declared output is not flat.
    pub flat: Result<FlatMap, String>,
    /// The stick figure.
    pub figure: figure::FigureMap,
}

impl Derivation {
    /// Parse, validate and derive a model from its source; `file` names it in diagnostics.
    pub fn from_source(file: &str, src: &str) -> Result<Self, Diagnostic> {
        let mut arena = Arena::new();
        let mechanism = load(file, src, &mut arena)?;
        let dynamics = euler_lagrange::euler_lagrange(&mut arena, &mechanism)?;
        let impact = match mechanism.contact {
            Some(_) => Some(impact::impact(&mut arena, &mechanism, &dynamics.mass)?),
            None => None,
        };
        let contact = contact::contact(&mut arena, &mechanism);
        let flat = flat::flat(&mut arena, &mechanism, &dynamics);
        let figure = figure::figure(&mut arena, &mechanism);
        Ok(Derivation {
            figure,
            arena,
            mechanism,
            dynamics,
            impact,
            contact,
            flat,
        })
    }

    /// Read a model file and derive it.
    pub fn from_file(path: impl AsRef<std::path::Path>) -> Result<Self, Diagnostic> {
        let path = path.as_ref();
        let name = path.display().to_string();
        let src = read_model_file(path).map_err(|e| Diagnostic::whole_file(&name, e))?;
        Self::from_source(&name, &src)
    }

    /// `e` in the model language's infix syntax.
    pub fn text(&self, e: Id) -> String {
        self.arena.display(e, PrintOptions::default()).to_string()
    }

    /// `e` in LaTeX.
    pub fn latex(&self, e: Id) -> String {
        let mut o = PrintOptions::mode(PrintMode::Latex);
        o.coordinates = self.mechanism.coords.clone();
        if let Ok(f) = &self.flat {
            o.derivative_bases = vec![f.names[0].clone()];
        }
        self.arena.display(e, o).to_string()
    }

    /// The model's flatness class for any number of coordinates (`models/README.md`,
    /// "Flatness class"): the flat output found, or the condition that puts the model
    /// outside the checked class. Computed on demand (the n = 2 flat inverse in
    /// [`Derivation::flat`] does not need it).
    pub fn flat_class(&mut self) -> FlatClass {
        flat_class::classify(&mut self.arena, &self.mechanism, &self.dynamics)
    }

    /// [`Derivation::flat_class`] in words, one statement a line.
    pub fn flat_class_lines(&mut self) -> Vec<String> {
        let c = self.flat_class();
        c.lines(&self.arena, &self.mechanism)
    }

    /// The diagnostic for a failed flatness check, pointing at the `flat` statement.
    pub fn flat_error(&self) -> Option<Diagnostic> {
        // `flat` is optional: a model that declares none has nothing to report.
        self.mechanism.flat.as_ref()?;
        let reason = self.flat.as_ref().err()?;
        let span = self
            .mechanism
            .flat
            .as_ref()
            .map(|f| f.2)
            .unwrap_or_default();
        // With more coordinates the closed form does not apply; the flatness class decides,
        // and its lines give the declaration's verdict.
        if self.mechanism.coords.len() != 2 {
            return None;
        }
        Some(self.mechanism.diag(
            span,
            format!("the declared output is outside the checked class: {reason}"),
        ))
    }
}

/// A symbol environment in any scalar `D`: parameter defaults, `pi`, and the
/// coordinates `q` (a dual `q` carries derivatives along it).
pub fn env_q<'a, D: crate::runtime::Scalar>(
    m: &'a Mechanism,
    q: &'a [D],
) -> impl Fn(&str) -> Option<D> + 'a {
    move |s: &str| {
        if s == crate::model::PI_NAME {
            return Some(D::from(std::f64::consts::PI));
        }
        if let Some((_, v)) = m.params.iter().find(|(n, _)| n == s) {
            return Some(D::from(*v));
        }
        m.coords.iter().position(|c| c == s).map(|i| q[i])
    }
}

/// A symbol environment over `f64`: parameter defaults, `pi`, and the given `q`, `q̇`, `q̈`.
pub fn env_f64<'a>(
    m: &'a Mechanism,
    q: &'a [f64],
    dq: &'a [f64],
    ddq: &'a [f64],
) -> impl Fn(&str) -> Option<f64> + 'a {
    move |s: &str| {
        if s == crate::model::PI_NAME {
            return Some(std::f64::consts::PI);
        }
        if let Some((_, v)) = m.params.iter().find(|(n, _)| n == s) {
            return Some(*v);
        }
        for (i, c) in m.coords.iter().enumerate() {
            if s == c {
                return q.get(i).copied();
            }
            if s.strip_prefix('d') == Some(c.as_str()) {
                return dq.get(i).copied();
            }
            if s.strip_prefix("dd") == Some(c.as_str()) {
                return ddq.get(i).copied();
            }
        }
        None
    }
}

/// Largest model file read (bytes). Real models are a few KiB; the cap keeps
/// `/dev/zero` or a mistyped path to a huge file from exhausting memory.
pub const MAX_MODEL_FILE_BYTES: u64 = 256 * 1024;

/// Why [`read_capped`] could not read a file (each caller words it).
#[derive(Debug)]
pub enum ReadFailure {
    /// Opening, inspecting or reading it failed.
    Io(std::io::Error),
    /// It is a directory.
    Folder,
    /// It is neither a regular file nor a directory (a FIFO, a device, a
    /// socket): refused before it is opened, since opening a FIFO blocks
    /// until a writer comes and a device can be endless.
    NotRegular,
    /// It has more bytes than the limit.
    TooLarge,
    /// It is not UTF-8; the first invalid byte is at `offset`.
    NotUtf8 {
        /// Byte offset of the first invalid byte.
        offset: usize,
    },
}

/// The text of `path`: a regular UTF-8 file of at most `limit` bytes (no
/// more than `limit + 1` bytes are read, so `/dev/zero` ends at once).
pub fn read_capped(path: &std::path::Path, limit: u64) -> Result<String, ReadFailure> {
    use std::io::Read;
    // `metadata` follows symlinks and does not open: a FIFO is refused here,
    // not waited on.
    let kind = std::fs::metadata(path)
        .map_err(ReadFailure::Io)?
        .file_type();
    if kind.is_dir() {
        return Err(ReadFailure::Folder);
    }
    if !kind.is_file() {
        return Err(ReadFailure::NotRegular);
    }
    let file = std::fs::File::open(path).map_err(ReadFailure::Io)?;
    if !file.metadata().map_err(ReadFailure::Io)?.is_file() {
        // Replaced between the two looks.
        return Err(ReadFailure::NotRegular);
    }
    let mut bytes = Vec::new();
    file.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(ReadFailure::Io)?;
    if bytes.len() as u64 > limit {
        return Err(ReadFailure::TooLarge);
    }
    String::from_utf8(bytes).map_err(|e| ReadFailure::NotUtf8 {
        offset: e.utf8_error().valid_up_to(),
    })
}

/// Read a model file: a regular UTF-8 file of at most [`MAX_MODEL_FILE_BYTES`].
pub fn read_model_file(path: &std::path::Path) -> Result<String, String> {
    read_capped(path, MAX_MODEL_FILE_BYTES).map_err(|f| match f {
        ReadFailure::Io(e) => format!("cannot read model file: {e}"),
        ReadFailure::Folder => "cannot read model file: it is a directory".into(),
        ReadFailure::NotRegular => {
            "cannot read model file: not a regular file (a FIFO, device or socket)".into()
        }
        ReadFailure::TooLarge => format!(
            "model file is larger than {} KiB (the limit for a model file; real models are a few KiB)",
            MAX_MODEL_FILE_BYTES / 1024
        ),
        ReadFailure::NotUtf8 { offset } => {
            format!("model file is not UTF-8 (invalid byte at offset {offset})")
        }
    })
}

/// The `k`-th of a fixed set of scattered configurations used by numerical
/// checks of the derivation (regular mass matrix, constant `det M_s`).
pub(crate) fn probe_configuration(n: usize, k: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 0.37 + 0.61 * (k as f64) - 0.83 * (i as f64))
        .collect()
}

/// A square matrix of expressions evaluated at configuration `q` (no
/// velocities), or `None` if some entry cannot be evaluated.
pub(crate) fn eval_matrix(
    arena: &Arena,
    m: &Mechanism,
    entries: &[Id],
    q: &[f64],
) -> Option<Vec<f64>> {
    let env = env_f64(m, q, &[], &[]);
    entries
        .iter()
        .map(|&e| arena.eval::<f64>(e, &env).ok())
        .collect()
}
