//! Shared by `simulate`, `limit-cycle` and `stability`: which model (a compiled
//! one by name, any `.model` file through the interpreter, or a planner stage's
//! biped2), `NAME=VALUE` arguments, and states by coordinate name.

use super::CliError;
use super::params::Source;
use cycles::PlannedGait;
use model_dsl::runtime::Model;
use std::path::Path;

/// A loaded model: the compiled ones by name, any file interpreted.
pub enum Loaded {
    /// `biped2`.
    Biped2(models::Biped2),
    /// `biped2_dim`.
    Biped2Dim(models::Biped2Dim),
    /// `compass`.
    Compass(models::Compass),
    /// `simplest_walker`.
    SimplestWalker(models::SimplestWalker),
    /// `compass_slope`.
    CompassSlope(models::CompassSlope),
    /// A `.model` file.
    File(Box<model_dsl::Interpreted>),
}

/// Run `$body` with `$m` bound to the concrete model.
#[macro_export]
macro_rules! with_model {
    ($l:expr, $m:ident => $body:expr) => {
        match $l {
            $crate::cli::walker::Loaded::Biped2($m) => $body,
            $crate::cli::walker::Loaded::Biped2Dim($m) => $body,
            $crate::cli::walker::Loaded::Compass($m) => $body,
            $crate::cli::walker::Loaded::SimplestWalker($m) => $body,
            $crate::cli::walker::Loaded::CompassSlope($m) => $body,
            $crate::cli::walker::Loaded::File($m) => {
                let $m = &mut **$m;
                $body
            }
        }
    };
}

/// Every model file shipped in `models/`, by name, as compiled into this
/// binary: a command given one of these names (and no file of that name)
/// needs no file on disk.
pub const SHIPPED: [(&str, &str); 13] = [
    ("biped2", model_dsl::BIPED2_SOURCE),
    ("biped2_dim", include_str!("../../models/biped2_dim.model")),
    ("compass", model_dsl::COMPASS_SOURCE),
    (
        "simplest_walker",
        include_str!("../../models/simplest_walker.model"),
    ),
    (
        "compass_slope",
        include_str!("../../models/compass_slope.model"),
    ),
    (
        "torso_biped",
        include_str!("../../models/torso_biped.model"),
    ),
    (
        "kneed_biped",
        include_str!("../../models/kneed_biped.model"),
    ),
    ("acrobot", include_str!("../../models/acrobot.model")),
    (
        "counterweight_biped",
        include_str!("../../models/counterweight_biped.model"),
    ),
    (
        "spring_compass",
        include_str!("../../models/spring_compass.model"),
    ),
    ("hipmass", include_str!("../../models/hipmass.model")),
    (
        "torso_counterweight",
        include_str!("../../models/torso_counterweight.model"),
    ),
    (
        "torso_offset",
        include_str!("../../models/torso_offset.model"),
    ),
];

/// The names `load` knows without a file (every shipped model).
pub const EMBEDDED: &str = "biped2, biped2_dim, compass, simplest_walker, compass_slope, \
    torso_biped, kneed_biped, acrobot, counterweight_biped, spring_compass, hipmass, \
    torso_counterweight, torso_offset";

/// The text of the shipped model `name` ([`SHIPPED`]).
pub fn shipped_source(name: &str) -> Option<&'static str> {
    SHIPPED.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// Whether `arg` is one of the built-in names ([`EMBEDDED`]).
pub fn is_builtin(arg: &Path) -> bool {
    arg.to_str().and_then(shipped_source).is_some()
}

/// Whether `arg` means the built-in model of that name: it is one, and no
/// file of that name is there to take instead. A folder of that name (a
/// plan's `--out compass`, say) does not hide the built-in model.
pub fn means_builtin(arg: &Path) -> bool {
    !arg.is_file() && is_builtin(arg)
}

/// The model of a built-in name: compiled (`biped2`, `biped2_dim`,
/// `compass`, `simplest_walker`, `compass_slope`: the ones the commands are
/// instantiated for), else its embedded source through the interpreter
/// (the same equations: `tests/integration/model_invariants.rs` compares
/// the two to 1e-12).
pub fn builtin(name: &str) -> Option<Loaded> {
    match name {
        "biped2" => Some(Loaded::Biped2(Default::default())),
        "biped2_dim" => Some(Loaded::Biped2Dim(Default::default())),
        "compass" => Some(Loaded::Compass(Default::default())),
        "simplest_walker" => Some(Loaded::SimplestWalker(Default::default())),
        "compass_slope" => Some(Loaded::CompassSlope(Default::default())),
        _ => {
            let text = shipped_source(name)?;
            let m = model_dsl::Interpreted::from_source(&format!("{name}.model"), text).ok()?;
            Some(Loaded::File(Box::new(m)))
        }
    }
}

/// How a loaded model is evaluated (for the command's first line).
pub fn kind(loaded: &Loaded) -> &'static str {
    match loaded {
        Loaded::File(_) => "interpreted",
        _ => "compiled",
    }
}

/// Where a gait's model comes from: a built-in name (no file of that name)
/// or a file.
pub fn model_source(arg: &Path) -> planner::ModelSource {
    if means_builtin(arg) {
        planner::ModelSource::Builtin {
            name: arg.display().to_string(),
        }
    } else {
        planner::ModelSource::File {
            path: arg.display().to_string(),
        }
    }
}

/// A compiled model by name, else a `.model` file (interpreted).
pub fn load(arg: &Path) -> Result<Loaded, CliError> {
    let by_name = if means_builtin(arg) {
        arg.to_str().and_then(builtin)
    } else {
        None
    };
    match by_name {
        Some(Loaded::File(m)) if !m.has_contact() => {
            let e = model_dsl::runtime::ModelError::NoContact {
                model: m.name().to_string(),
            };
            Err(CliError::Failed(format!("{}: {e}", arg.display())))
        }
        Some(m) => Ok(m),
        None => {
            if !arg.exists() {
                return Err(CliError::Failed(format!(
                    "{}: no such file (and not one of the built-in models {EMBEDDED})",
                    arg.display()
                )));
            }
            let m = model_dsl::Interpreted::from_file(arg)
                .map_err(|e| CliError::Failed(e.to_string()))?;
            // A model without `contact` has no impacts: nothing here can walk it.
            if !m.has_contact() {
                let e = model_dsl::runtime::ModelError::NoContact {
                    model: m.name().to_string(),
                };
                return Err(CliError::Failed(format!("{}: {e}", arg.display())));
            }
            Ok(Loaded::File(Box::new(m)))
        }
    }
}

/// The source of a loaded model (to check `--set` values by its own rules).
pub fn source(arg: &Path, loaded: &Loaded) -> Result<Source, CliError> {
    let name = match loaded {
        Loaded::File(_) if !means_builtin(arg) => return Source::file(arg),
        Loaded::File(_) => {
            return Source::embedded(&arg.display().to_string())
                .ok_or_else(|| CliError::Failed(format!("no source for `{}`", arg.display())));
        }
        Loaded::Biped2(_) => "biped2",
        Loaded::Biped2Dim(_) => "biped2_dim",
        Loaded::Compass(_) => "compass",
        Loaded::SimplestWalker(_) => "simplest_walker",
        Loaded::CompassSlope(_) => "compass_slope",
    };
    Source::embedded(name)
        .ok_or_else(|| CliError::Failed(format!("no source for the built-in model `{name}`")))
}

/// Whether the argument names a planner stage result (`*.json`).
pub fn is_stage(arg: &Path) -> bool {
    arg.extension().is_some_and(|e| e == "json")
}

/// Read a planner stage result and the biped2 it was planned on. The file is
/// checked as strictly as the config and `--set` that would have made it:
/// its `settings` by [`planner::PlanSettings::validate`] (in
/// [`PlannedGait::from_json`]: the same caps; a `fourier_terms` of a million
/// is refused, not run) and its
/// `model_parameters` by the model's own rules ([`Source::check`]: masses
/// and inertias ≥ 0, a regular impact …).
pub fn load_stage(path: &Path) -> Result<(PlannedGait, models::Biped2), CliError> {
    let at = |e: &dyn std::fmt::Display| CliError::Failed(format!("{}: {e}", path.display()));
    let text = super::input::read_text(path, "stage result", super::input::MAX_STAGE_BYTES)?;
    let gait = PlannedGait::from_json(&text).map_err(|e| at(&e))?;
    // Model parameters are written beside the settings (`model_parameters`).
    let mut m = models::Biped2::default();
    let doc: serde_json::Value = serde_json::from_str(&text).map_err(|e| at(&e))?;
    let mut params = Vec::new();
    if let Some(p) = doc.get("model_parameters") {
        let p = p
            .as_object()
            .ok_or_else(|| at(&"`model_parameters` is not an object"))?;
        for (k, v) in p {
            let v = v
                .as_f64()
                .filter(|v| v.is_finite())
                .ok_or_else(|| at(&format!("model_parameters.{k} is not a finite number")))?;
            params.push((k.clone(), v));
        }
    }
    let defaults = m.parameters();
    for (k, _) in &params {
        if !defaults.iter().any(|(d, _)| d == k) {
            let known: Vec<&str> = defaults.iter().map(|(d, _)| d.as_str()).collect();
            return Err(at(&format!(
                "model_parameters.{k}: biped2 has no parameter `{k}` (parameters: {})",
                known.join(", ")
            )));
        }
    }
    let changed = super::params::changed(&params, &defaults);
    Source::embedded("biped2")
        .ok_or_else(|| at(&"no source for biped2"))?
        .check(&changed)
        .map_err(|e| at(&format!("stage file `model_parameters`: {e}")))?;
    for (k, v) in &params {
        m.set_parameter(k, *v).map_err(|e| at(&e))?;
    }
    model_dsl::derive::regular::check_model(&m)
        .map_err(|e| at(&format!("stage file `model_parameters`: {e}")))?;
    Ok((gait, m))
}

/// Split `NAME=VALUE`.
pub fn name_value(s: &str) -> Result<(String, f64), String> {
    let (n, v) = s
        .split_once('=')
        .ok_or_else(|| format!("`{s}`: expected NAME=VALUE"))?;
    let v: f64 = v
        .trim()
        .parse()
        .map_err(|_| format!("`{s}`: `{}` is not a number", v.trim()))?;
    if !v.is_finite() {
        return Err(format!("`{s}`: the value must be finite"));
    }
    Ok((n.trim().to_string(), v))
}

/// Apply `--set NAME=VALUE` arguments.
pub fn set_parameters<M: Model>(m: &mut M, sets: &[(String, f64)]) -> Result<(), CliError> {
    for (n, v) in sets {
        m.set_parameter(n, *v).map_err(|e| {
            let known: Vec<String> = m.parameters().into_iter().map(|p| p.0).collect();
            CliError::Failed(format!(
                "--set {n}={v}: {e} (parameters: {})",
                known.join(", ")
            ))
        })?;
    }
    Ok(())
}

/// State names `q…, dq…` of a model.
pub fn state_names<M: Model>(m: &M) -> Vec<String> {
    let c = m.coordinates();
    c.iter()
        .cloned()
        .chain(c.iter().map(|q| format!("d{q}")))
        .collect()
}

/// A state from `NAME=VALUE,…` (every state component) or `v1,v2,…` (in state order).
pub fn parse_state<M: Model>(m: &M, what: &str, s: &str) -> Result<Vec<f64>, CliError> {
    let names = state_names(m);
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let bad = |msg: String| CliError::Failed(format!("{what} `{s}`: {msg}"));
    if parts.iter().all(|p| p.contains('=')) {
        let mut x = vec![f64::NAN; names.len()];
        for p in parts {
            let (n, v) = name_value(p).map_err(bad)?;
            let i = names
                .iter()
                .position(|k| *k == n)
                .ok_or_else(|| bad(format!("unknown state `{n}` (state: {})", names.join(", "))))?;
            x[i] = v;
        }
        if let Some(i) = x.iter().position(|v| v.is_nan()) {
            return Err(bad(format!(
                "`{}` missing (state: {})",
                names[i],
                names.join(", ")
            )));
        }
        Ok(x)
    } else {
        let x = parts
            .iter()
            .enumerate()
            .map(|(i, p)| match p.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                Ok(_) => Err(bad(format!(
                    "value {} (`{p}`, for {}) must be finite",
                    i + 1,
                    names.get(i).map_or("no state", String::as_str)
                ))),
                Err(_) => Err(bad(format!(
                    "value {} `{p}` is not a number (give numbers or NAME=VALUE pairs)",
                    i + 1
                ))),
            })
            .collect::<Result<Vec<f64>, CliError>>()?;
        if x.len() != names.len() {
            return Err(bad(format!(
                "{} values for the {} states {}",
                x.len(),
                names.len(),
                names.join(", ")
            )));
        }
        Ok(x)
    }
}

/// The default guess: near Garcia et al.'s simplest-walker gait at γ = 0.009,
/// legs symmetric about the ground normal (`q2 = π − 2 q1`).
pub fn default_guess(n: usize) -> Vec<f64> {
    let q1: f64 = 0.2;
    let mut x = vec![0.0; 2 * n];
    x[0] = q1;
    if n > 1 {
        x[1] = std::f64::consts::PI - 2.0 * q1;
        x[n] = -0.2;
        x[n + 1] = 0.2 * (1.0 - (2.0 * q1).cos());
    }
    x
}
