//! `flatwalk derive MODEL [--format text|latex|json]` (issue 2): print every derived
//! quantity of a model file. JSON gives each expression as a string in the model
//! language's infix syntax (parseable by `model_dsl::expr::parse_expr`).

use model_dsl::Derivation;
use model_dsl::derive::report::{Format, render};

const USAGE: &str = "usage: flatwalk derive MODEL [--format text|latex|json]   (MODEL: a .model file, or biped2 / compass)";

/// Run the subcommand.
pub fn run(args: &[String]) -> Result<(), String> {
    let mut model: Option<&str> = None;
    let mut format = Format::Text;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--format" => {
                let f = it
                    .next()
                    .ok_or_else(|| format!("`--format` needs a value\n{USAGE}"))?;
                format = f.parse()?;
            }
            s if s.starts_with("--format=") => format = s["--format=".len()..].parse()?,
            "-h" | "--help" => {
                println!("{USAGE}");
                return Ok(());
            }
            s if s.starts_with('-') => return Err(format!("unknown option `{s}`\n{USAGE}")),
            s => {
                if model.replace(s).is_some() {
                    return Err(format!("more than one model given\n{USAGE}"));
                }
            }
        }
    }
    let path = model.ok_or_else(|| format!("missing MODEL\n{USAGE}"))?;
    // A bare name of an embedded model (`biped2`, `compass`) works from anywhere.
    let embedded = match path {
        "biped2" => Some(model_dsl::BIPED2_SOURCE),
        "compass" => Some(model_dsl::COMPASS_SOURCE),
        _ => None,
    };
    let mut d = match embedded {
        Some(src) if !std::path::Path::new(path).exists() => {
            Derivation::from_source(&format!("{path}.model"), src)
        }
        _ => Derivation::from_file(path),
    }
    .map_err(|e| e.to_string())?;
    print!("{}", render(&mut d, format));
    if let Some(e) = d.flat_error() {
        eprintln!("note: {e}");
    }
    Ok(())
}
