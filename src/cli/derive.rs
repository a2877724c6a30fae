//! `flatwalk derive MODEL [--format text|latex|json] [--flatness]`: print every derived
//! quantity of a model file, then its flatness class (`--flatness`: the class only).
//! JSON gives each expression as a string in the model language's infix syntax
//! (parseable by `model_dsl::expr::parse_expr`) and the class under `flatness`.

use super::{CliError, Outcome};
use crate::out;
use model_dsl::Derivation;
use model_dsl::derive::report::{Format, render};
use std::path::PathBuf;

/// Output format of `derive`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FormatArg {
    /// Plain text, expressions in the model language.
    Text,
    /// LaTeX (`align*` blocks).
    Latex,
    /// JSON (expressions as strings in the model language).
    Json,
}

impl From<FormatArg> for Format {
    fn from(f: FormatArg) -> Self {
        match f {
            FormatArg::Text => Format::Text,
            FormatArg::Latex => Format::Latex,
            FormatArg::Json => Format::Json,
        }
    }
}

/// Arguments of `flatwalk derive`.
#[derive(Debug, clap::Args)]
pub struct DeriveArgs {
    /// A `.model` file, or the name of a shipped model (`biped2`, `kneed_biped`, … every file of `models/`).
    pub model: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value_t = FormatArg::Text)]
    pub format: FormatArg,
    /// Print only the flatness class (the flat output found, or why the model is outside
    /// the checked class; see `models/README.md`, "Flatness class").
    #[arg(long)]
    pub flatness: bool,
    /// Override a free parameter's value (repeatable), as `plan --set` does.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
}

/// `src` with the value of each `param NAME = …` line replaced by `--set NAME=VALUE`.
pub fn apply_sets(src: &str, sets: &[(String, f64)]) -> Result<String, CliError> {
    let mut lines: Vec<String> = src.lines().map(String::from).collect();
    for (name, value) in sets {
        let hit = lines.iter_mut().find(|l| {
            let mut w = l.split_whitespace();
            w.next() == Some("param")
                && w.next().map(|n| n.trim_end_matches('=')) == Some(name.as_str())
        });
        match hit {
            Some(l) => {
                let comment = l.find('#').map(|i| l[i..].to_string()).unwrap_or_default();
                *l = format!("param {name} = {value:?} {comment}");
            }
            None => {
                let known: Vec<&str> = src
                    .lines()
                    .filter_map(|l| {
                        let mut w = l.split_whitespace();
                        (w.next() == Some("param")).then(|| w.next()).flatten()
                    })
                    .collect();
                return Err(CliError::Failed(format!(
                    "--set {name}: the model has no free parameter `{name}` (free parameters: {})",
                    known.join(", ")
                )));
            }
        }
    }
    Ok(lines.join("\n") + "\n")
}

/// Run the subcommand.
pub fn run(args: &DeriveArgs) -> Result<Outcome, CliError> {
    let path = &args.model;
    // A bare name of a shipped model (`biped2`, `kneed_biped`) works from anywhere.
    let embedded = path
        .to_str()
        .and_then(|n| Some((n, super::walker::shipped_source(n)?)));
    let sets = super::plan::parse_sets(&args.set)?;
    let mut d = match embedded {
        Some((name, src)) if super::walker::means_builtin(path) => {
            Derivation::from_source(&format!("{name}.model"), &apply_sets(src, &sets)?)
        }
        _ if sets.is_empty() => Derivation::from_file(path),
        _ => {
            let src = model_dsl::derive::read_model_file(path)
                .map_err(|e| CliError::Failed(format!("{}: {e}", path.display())))?;
            Derivation::from_source(&path.display().to_string(), &apply_sets(&src, &sets)?)
        }
    }
    .map_err(|e| CliError::Failed(e.to_string()))?;
    let class = d.flat_class_lines();
    if args.flatness {
        out!("{}: {}\n", d.mechanism.name, class.join("\n  "));
        return Ok(Outcome::Done);
    }
    let report = render(&mut d, args.format.into());
    match args.format {
        // The JSON report carries the class itself (key `flatness`).
        FormatArg::Json => out!("{report}"),
        FormatArg::Text => out!(
            "{report}\n== Flatness class (models/README.md) ==\n{}\n",
            class.join("\n")
        ),
        FormatArg::Latex => out!(
            "{report}\n% Flatness class (models/README.md):\n{}\n",
            class
                .iter()
                .map(|l| format!("% {l}"))
                .collect::<Vec<_>>()
                .join("\n")
        ),
    }
    if let Some(e) = d.flat_error() {
        super::term::note(&format!("note: {e}"));
    }
    Ok(Outcome::Done)
}
