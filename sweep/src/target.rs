//! What a NAME refers to — a model parameter, a plan setting, or both — and
//! how a value is set, generically: [`PlanSettings`] goes to a `toml::Value`,
//! the leaf is set by dotted path or by a unique leaf name, and the table
//! comes back through serde (so a nested or renamed setting needs no code
//! here, and an unknown or ill-typed one is the planner's own error).

use crate::error::SweepError;
use model_dsl::runtime::Model;
use planner::PlanSettings;
use serde::{Deserialize, Serialize};
use toml::Value;

/// Where a NAME goes.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Target {
    /// The name as given.
    pub name: String,
    /// It is a parameter of the model.
    pub model: bool,
    /// Its dotted path in the plan settings, if it is one.
    pub setting: Option<String>,
}

fn table(settings: &PlanSettings) -> Value {
    Value::try_from(settings).unwrap_or_else(|_| Value::Table(Default::default()))
}

/// Dotted paths of every leaf (non-table value) of `v`.
fn leaves(v: &Value, prefix: &str, out: &mut Vec<String>) {
    if let Value::Table(t) = v {
        for (k, x) in t {
            let p = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            if x.is_table() {
                leaves(x, &p, out);
            } else {
                out.push(p);
            }
        }
    }
}

/// The leaf at `path`, if present.
fn get<'a>(v: &'a Value, path: &str) -> Option<&'a Value> {
    path.split('.').try_fold(v, |v, k| v.get(k))
}

/// `v` with the leaf at `path` set (tables created as needed).
fn put(v: &mut Value, path: &str, x: Value) -> Result<(), String> {
    let mut cur = v;
    let keys: Vec<&str> = path.split('.').collect();
    for (i, k) in keys.iter().enumerate() {
        let Value::Table(t) = cur else {
            return Err(format!("`{}` is not a table", keys[..i].join(".")));
        };
        if i + 1 == keys.len() {
            t.insert((*k).to_string(), x);
            return Ok(());
        }
        cur = t
            .entry((*k).to_string())
            .or_insert_with(|| Value::Table(Default::default()));
    }
    Ok(())
}

/// `settings` with the leaf at `path` set to `x`, through serde (the
/// planner's own messages for a wrong type; settings are not validated here).
fn with_leaf(settings: &PlanSettings, path: &str, x: Value) -> Result<PlanSettings, String> {
    let mut v = table(settings);
    put(&mut v, path, x)?;
    v.try_into::<PlanSettings>()
        .map_err(|e| e.to_string().trim().to_string())
}

/// `name` matches every one of the dotted `paths`.
fn ambiguous(name: &str, paths: &[impl std::fmt::Display]) -> SweepError {
    SweepError::Ambiguous {
        name: name.to_string(),
        paths: paths
            .iter()
            .map(|p| format!("`{p}`"))
            .collect::<Vec<_>>()
            .join(" and "),
    }
}

/// The dotted path of plan setting `name` (a path, or a unique leaf name),
/// `Ok(None)` if it is none; an error if a leaf name is ambiguous.
pub fn setting_path(settings: &PlanSettings, name: &str) -> Result<Option<String>, SweepError> {
    let v = table(settings);
    let mut all = Vec::new();
    leaves(&v, "", &mut all);
    if name.contains('.') {
        if all.iter().any(|p| p == name) {
            return Ok(Some(name.to_string()));
        }
    } else {
        let hits: Vec<&String> = all
            .iter()
            .filter(|p| p.rsplit('.').next() == Some(name))
            .collect();
        match hits.len() {
            1 => return Ok(Some(hits[0].clone())),
            0 => {}
            _ => return Err(ambiguous(name, &hits)),
        }
    }
    // Not in the serialised table: an optional setting that is unset
    // (`None` is left out) is still a field; serde tells, for the path as
    // given or (a bare leaf name) under each table.
    let is_field = |path: &str| match with_leaf(settings, path, Value::Float(0.0)) {
        Ok(_) => true,
        Err(e) => !(e.contains("unknown field") || e.contains("not a table")),
    };
    let candidates: Vec<String> = if name.contains('.') {
        vec![name.to_string()]
    } else {
        v.as_table()
            .into_iter()
            .flatten()
            .filter(|(_, x)| x.is_table())
            .map(|(k, _)| format!("{k}.{name}"))
            .collect()
    };
    let hits: Vec<String> = candidates.into_iter().filter(|p| is_field(p)).collect();
    match hits.len() {
        0 => Ok(None),
        1 => Ok(hits.into_iter().next()),
        _ => Err(ambiguous(name, &hits)),
    }
}

/// Leaf names of the plan settings, comma-separated (for messages).
pub fn setting_names(settings: &PlanSettings) -> String {
    let mut all = Vec::new();
    leaves(&table(settings), "", &mut all);
    all.join(", ")
}

impl Target {
    /// Resolve `name` against `model` and `settings`.
    pub fn resolve<M: Model>(
        name: &str,
        model: &M,
        settings: &PlanSettings,
    ) -> Result<Self, SweepError> {
        let params = model.parameters();
        let is_model = params.iter().any(|(p, _)| p == name);
        let setting = setting_path(settings, name)?;
        if !is_model && setting.is_none() {
            if let Some((_, path)) = planner::settings::MOVED
                .iter()
                .find(|(old, _)| *old == name)
            {
                return Err(SweepError::Moved {
                    name: name.to_string(),
                    path,
                });
            }
            return Err(SweepError::UnknownName {
                name: name.to_string(),
                model: model.name().to_string(),
                parameters: params
                    .iter()
                    .map(|(p, _)| p.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
                settings: setting_names(settings),
            });
        }
        Ok(Self {
            name: name.to_string(),
            model: is_model,
            setting,
        })
    }

    /// The current value of this name (the model's value first), if numeric.
    pub fn current<M: Model>(&self, model: &M, settings: &PlanSettings) -> Option<f64> {
        if self.model {
            return model
                .parameters()
                .into_iter()
                .find(|(p, _)| *p == self.name)
                .map(|(_, v)| v);
        }
        let v = table(settings);
        match get(&v, self.setting.as_deref()?)? {
            Value::Float(x) => Some(*x),
            Value::Integer(i) => Some(*i as f64),
            _ => None,
        }
    }

    /// Set this name to the number `value` in `model` and/or `settings`.
    pub fn apply<M: Model>(
        &self,
        value: f64,
        model: &mut M,
        settings: &mut PlanSettings,
    ) -> Result<(), String> {
        if self.model {
            model
                .set_parameter(&self.name, value)
                .map_err(|e| e.to_string())?;
        }
        if let Some(path) = &self.setting {
            let is_int = matches!(get(&table(settings), path), Some(Value::Integer(_)));
            let x = if is_int {
                if value.fract() != 0.0 || value.abs() > 9.0e15 {
                    return Err(format!(
                        "`{path}` takes whole numbers, got {value} (choose START, STOP and COUNT so every value is whole)"
                    ));
                }
                Value::Integer(value as i64)
            } else {
                Value::Float(value)
            };
            *settings = with_leaf(settings, path, x)?;
        }
        Ok(())
    }

    /// Set this name from text (`--set NAME=VALUE`): a number, `true` /
    /// `false`, or a word (an enum choice such as `bspline`).
    pub fn apply_text<M: Model>(
        &self,
        text: &str,
        model: &mut M,
        settings: &mut PlanSettings,
    ) -> Result<(), String> {
        let t = text.trim();
        if let Ok(x) = t.parse::<f64>() {
            return self.apply(x, model, settings);
        }
        if self.model {
            return Err(format!("model parameter `{}` takes a number", self.name));
        }
        let Some(path) = &self.setting else {
            return Err(format!("`{}` is not a setting", self.name));
        };
        let x = match t {
            "true" => Value::Boolean(true),
            "false" => Value::Boolean(false),
            _ => Value::String(t.to_string()),
        };
        *settings = with_leaf(settings, path, x)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leaf_names_paths_and_optional_fields_resolve() {
        let s = PlanSettings::default();
        assert_eq!(
            setting_path(&s, "period_max").unwrap().as_deref(),
            Some("constraints.period_max")
        );
        assert_eq!(
            setting_path(&s, "t_mid").unwrap().as_deref(),
            Some("guess.t_mid")
        );
        assert_eq!(
            setting_path(&s, "guess.period").unwrap().as_deref(),
            Some("guess.period")
        );
        // `friction` is `None` by default, so absent from the table.
        assert_eq!(
            setting_path(&s, "friction").unwrap().as_deref(),
            Some("constraints.friction")
        );
        assert_eq!(
            setting_path(&s, "constraints.speed").unwrap().as_deref(),
            Some("constraints.speed")
        );
        // A leaf name in two tables.
        let e = setting_path(&s, "tol").unwrap_err().to_string();
        assert!(e.contains("`solver.tol` and `verify.tol`"), "{e}");
        assert_eq!(
            setting_path(&s, "verify.tol").unwrap().as_deref(),
            Some("verify.tol")
        );
        assert_eq!(setting_path(&s, "no_such_thing").unwrap(), None);
        assert_eq!(setting_path(&s, "guess.no_such").unwrap(), None);
    }

    #[test]
    fn values_are_set_through_serde() {
        let mut s = PlanSettings::default();
        let mut m = models::Biped2::default();
        let t = Target::resolve("guess.period", &m, &s).unwrap();
        t.apply(2.5, &mut m, &mut s).unwrap();
        assert_eq!(s.guess.period, 2.5);
        let t = Target::resolve("friction", &m, &s).unwrap();
        t.apply(0.8, &mut m, &mut s).unwrap();
        assert_eq!(s.constraints.friction, Some(0.8));
        let t = Target::resolve("grid", &m, &s).unwrap();
        t.apply(44.0, &mut m, &mut s).unwrap();
        assert_eq!(s.stages.grid, 44);
        let e = t.apply(44.5, &mut m, &mut s).unwrap_err();
        assert!(e.contains("whole numbers"), "{e}");
        let t = Target::resolve("basis.kind", &m, &s).unwrap();
        t.apply_text("bspline", &mut m, &mut s).unwrap();
        assert_eq!(s.basis.kind, planner::BasisKind::Bspline);
        let t = Target::resolve("hessian", &m, &s).unwrap();
        t.apply_text("exact", &mut m, &mut s).unwrap();
        assert_eq!(s.solver.hessian, solver::HessianApprox::Exact);
        let e = t.apply_text("cubic", &mut m, &mut s).unwrap_err();
        assert!(e.contains("cubic"), "{e}");
    }

    #[test]
    fn eps_is_a_model_parameter_and_unknown_names_say_what_exists() {
        let s = PlanSettings::default();
        let mut m = models::Biped2::default();
        let t = Target::resolve("eps", &m, &s).unwrap();
        // eps is a model parameter only (no longer a plan setting).
        assert!(t.model && t.setting.is_none());
        let mut s2 = s.clone();
        t.apply(0.1, &mut m, &mut s2).unwrap();
        assert_eq!(m.parameters(), vec![("eps".to_string(), 0.1)]);
        assert_eq!(t.current(&m, &s2), Some(0.1));
        let e = Target::resolve("epsilon", &m, &s).unwrap_err().to_string();
        assert!(
            e.contains("unknown NAME `epsilon`") && e.contains("eps"),
            "{e}"
        );
        assert!(e.contains("q1_minus_fixed"), "{e}");
        // A name of the old flat layout says where it went.
        let e = Target::resolve("verify_factor", &m, &s)
            .unwrap_err()
            .to_string();
        assert!(e.contains("`verify_factor` is now `verify.factor`"), "{e}");
    }
}
