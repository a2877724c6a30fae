//! Rust source for a derived model: a module with a struct implementing
//! [`Model`](crate::runtime::Model), every method generic over `D: Scalar`, bodies taken
//! from CSE'd [`Tape`]s (one `let` per shared node). The `codegen` proc-macro parses this
//! text into tokens; tests pretty-print it for snapshots.

use crate::derive::Derivation;
use crate::derive::calc::{acc, vel};
use crate::derive::flat_class::FlatOutput;
use crate::expr::{Id, Tape};
use std::fmt::Write;

/// `biped2` → `Biped2`, `compass_gait` → `CompassGait`.
pub fn struct_name(model: &str) -> String {
    let mut s = String::new();
    for part in model.split('_').filter(|p| !p.is_empty()) {
        let mut cs = part.chars();
        if let Some(c) = cs.next() {
            s.extend(c.to_uppercase());
            s.extend(cs);
        }
    }
    if s.is_empty() {
        s.push_str("Unnamed");
    } else if s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, 'M');
    }
    // Names the generated module imports.
    if [
        "FlatPoint",
        "Impact",
        "Model",
        "ModelError",
        "Scalar",
        "DualNum",
        "Default",
        "Self",
    ]
    .contains(&s.as_str())
    {
        s.push_str("Model");
    }
    s
}

/// The Rust expression for tape input `name`.
fn input_expr(d: &Derivation, name: &str) -> String {
    let m = &d.mechanism;
    if let Some(i) = m.coords.iter().position(|c| c == name) {
        return format!("q[{i}]");
    }
    if let Some(i) = m.coords.iter().position(|c| vel(c) == name) {
        return format!("dq[{i}]");
    }
    if let Some(i) = m.coords.iter().position(|c| acc(c) == name) {
        return format!("ddq[{i}]");
    }
    if m.params.iter().any(|(p, _)| p == name) {
        return format!("D::from(self.{})", field(name));
    }
    if let Some(i) = d
        .flat
        .as_ref()
        .ok()
        .and_then(|f| f.names.iter().position(|n| n == name))
    {
        return format!("y[{i}]");
    }
    format!("compile_error!(\"unbound symbol `{name}`\")")
}

/// Field name for a parameter (raw identifier if it is a keyword).
fn field(p: &str) -> String {
    const KW: &[&str] = &[
        "as", "break", "const", "continue", "crate", "else", "enum", "extern", "false", "fn",
        "for", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref",
        "return", "static", "struct", "super", "trait", "true", "type", "unsafe", "use", "where",
        "while", "async", "await", "dyn", "gen", "abstract", "become", "box", "do", "final",
        "macro", "override", "priv", "typeof", "unsized", "virtual", "yield", "try",
    ];
    if p == "self" || p == "Self" {
        format!("{p}_")
    } else if KW.contains(&p) {
        format!("r#{p}")
    } else {
        p.to_string()
    }
}

/// A block evaluating `roots` to `[D; roots.len()]`.
fn block(d: &Derivation, roots: &[Id]) -> String {
    let tape = Tape::new(&d.arena, roots);
    let body = tape.to_rust(&|_, name| input_expr(d, name));
    format!("{{\n{body}}}")
}

/// Rust source of the module for a derivation. `source_path` (absolute) is embedded with
/// `include_bytes!` so that cargo rebuilds when the model file changes.
///
/// The steps, in output order: the module header and parameter struct
/// (`struct_items`), the `Model` impl's identity methods (`identity_fns`), the joint
/// limits and swing angle (`gait_fns`), the stick figure (`figure_fns`), the swing dynamics (`dynamics_fns`), the
/// contact quantities (`contact_fns`), the impact map (`impact_fn`), the flat output
/// and inverse (`flat_fns`), the flatness class's two functions (`flat_class_fns`) and
/// the closing lines. `d` is mutable because the flatness check builds its expressions
/// in the arena.
pub fn generate(d: &mut Derivation, source_path: Option<&str>) -> String {
    let class = d.flat_class();
    let d = &*d;
    let m = &d.mechanism;
    let sname = struct_name(&m.name);
    let mut s = String::new();
    let w = &mut s;
    struct_items(w, d, &sname, source_path);
    let _ = writeln!(w, "impl Model for {sname} {{");
    identity_fns(w, d);
    gait_fns(w, d);
    figure_fns(w, d);
    dynamics_fns(w, d);
    contact_fns(w, d);
    impact_fn(w, d);
    flat_fns(w, d);
    flat_class_fns(w, d, class.output());
    let _ = writeln!(w, "}}");
    let _ = writeln!(w, "}}");
    let _ = writeln!(w, "pub use {}::{sname};", module_name(&m.name));
    s
}

/// `assert!` that slice `what` has `n` values.
fn len_check(what: &str, n: usize) -> String {
    format!(
        "assert!({what}.len() == {n}, \"{what}: expected {n} values, got {{}}\", {what}.len());"
    )
}

/// The module's opening lines, imports, the parameter struct and its `Default`.
fn struct_items(w: &mut String, d: &Derivation, sname: &str, source_path: Option<&str>) {
    let m = &d.mechanism;
    let _ = writeln!(
        w,
        "/// The `{}` model, derived and compiled from its model file by `codegen::model!`.",
        m.name
    );
    let _ = writeln!(
        w,
        "#[allow(clippy::all, unused_variables, unused_parens, non_snake_case)]"
    );
    let _ = writeln!(w, "pub mod {} {{", module_name(&m.name));
    let _ = writeln!(w, "use ::model_dsl::num_dual::DualNum;");
    let _ = writeln!(
        w,
        "use ::model_dsl::runtime::{{FlatPoint, Impact, Model, ModelError, Scalar}};"
    );
    if let Some(p) = source_path {
        let _ = writeln!(w, "const _: &[u8] = include_bytes!({p:?});");
    }
    let _ = writeln!(
        w,
        "/// The `{}` model; fields are its free parameters.",
        m.name
    );
    let _ = writeln!(
        w,
        "#[derive(Clone, Debug, PartialEq)]\npub struct {sname} {{"
    );
    for (p, _) in &m.params {
        let _ = writeln!(w, "/// Parameter `{p}`.\npub {}: f64,", field(p));
    }
    let _ = writeln!(w, "}}");
    let _ = writeln!(
        w,
        "impl Default for {sname} {{ fn default() -> Self {{ {sname} {{"
    );
    for (p, v) in &m.params {
        let _ = writeln!(w, "{}: {},", field(p), rust_f64(*v));
    }
    let _ = writeln!(w, "}} }} }}");
}

/// `name`, `coordinates`, `inputs`, `parameters`, `set_parameter`, `dof`.
fn identity_fns(w: &mut String, d: &Derivation) {
    let m = &d.mechanism;
    let strs = |v: Vec<String>| {
        v.iter()
            .map(|x| format!("{x:?}.to_string()"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(w, "fn name(&self) -> &str {{ {:?} }}", m.name);
    let _ = writeln!(
        w,
        "fn coordinates(&self) -> Vec<String> {{ vec![{}] }}",
        strs(m.coords.clone())
    );
    let _ = writeln!(
        w,
        "fn inputs(&self) -> Vec<String> {{ vec![{}] }}",
        strs(m.inputs.iter().map(|i| i.name.clone()).collect())
    );
    let params: Vec<String> = m
        .params
        .iter()
        .map(|(p, _)| format!("({p:?}.to_string(), self.{})", field(p)))
        .collect();
    let _ = writeln!(
        w,
        "fn parameters(&self) -> Vec<(String, f64)> {{ vec![{}] }}",
        params.join(", ")
    );
    let _ = writeln!(
        w,
        "fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), ModelError> {{ match name {{"
    );
    for (p, _) in &m.params {
        let _ = writeln!(w, "{p:?} => {{ self.{} = value; Ok(()) }}", field(p));
    }
    let _ = writeln!(
        w,
        "_ => Err(ModelError::UnknownParameter {{ model: {:?}.to_string(), name: name.to_string() }}) }} }}",
        m.name
    );
    let _ = writeln!(w, "fn dof(&self) -> usize {{ {} }}", m.coords.len());
    // Only a model with a `pose` overrides the default (`None`).
    if let Some((ids, _)) = &m.pose {
        let _ = writeln!(
            w,
            "fn nominal_pose(&self) -> Option<Vec<f64>> {{ type D = f64; let v: [D; {}] = {}; Some(v.to_vec()) }}",
            ids.len(),
            block(d, ids)
        );
    }
}

/// `mass_matrix`, `bias`, `input_map`, `kinetic_energy`, `potential_energy`.
fn dynamics_fns(w: &mut String, d: &Derivation) {
    let n = d.mechanism.coords.len();
    let chk = |what: &str| len_check(what, n);
    let dy = &d.dynamics;
    let _ = writeln!(
        w,
        "fn mass_matrix<D: Scalar>(&self, q: &[D]) -> Vec<D> {{ {} let v: [D; {}] = {}; v.to_vec() }}",
        chk("q"),
        n * n,
        block(d, &dy.mass)
    );
    let _ = writeln!(
        w,
        "fn bias<D: Scalar>(&self, q: &[D], dq: &[D]) -> Vec<D> {{ {} {} let v: [D; {n}] = {}; v.to_vec() }}",
        chk("q"),
        chk("dq"),
        block(d, &dy.bias)
    );
    let bs: Vec<String> = dy.input_map.iter().map(|v| rust_f64(*v)).collect();
    let _ = writeln!(
        w,
        "fn input_map(&self) -> Vec<f64> {{ vec![{}] }}",
        bs.join(", ")
    );
    let _ = writeln!(
        w,
        "fn kinetic_energy<D: Scalar>(&self, q: &[D], dq: &[D]) -> D {{ {} {} let v: [D; 1] = {}; v[0] }}",
        chk("q"),
        chk("dq"),
        block(d, &[dy.kinetic])
    );
    let _ = writeln!(
        w,
        "fn potential_energy<D: Scalar>(&self, q: &[D]) -> D {{ {} let v: [D; 1] = {}; v[0] }}",
        chk("q"),
        block(d, &[dy.potential])
    );
}

/// `swing_foot` (NaN without a contact) and `ground_reaction`.
fn contact_fns(w: &mut String, d: &Derivation) {
    let n = d.mechanism.coords.len();
    let chk = |what: &str| len_check(what, n);
    let foot = match &d.contact.swing_foot {
        Some(f) => block(d, f),
        None => "[D::from(f64::NAN); 2]".to_string(),
    };
    let _ = writeln!(
        w,
        "fn swing_foot<D: Scalar>(&self, q: &[D]) -> [D; 2] {{ {} {foot} }}",
        chk("q"),
    );
    let _ = writeln!(
        w,
        "fn ground_reaction<D: Scalar>(&self, q: &[D], dq: &[D], ddq: &[D]) -> [D; 2] {{ {} {} {} {} }}",
        chk("q"),
        chk("dq"),
        chk("ddq"),
        block(d, &d.contact.ground_reaction)
    );
}

/// `is_flat`, `flat_output`, `flat_derivatives`, `flat_inverse` (errors naming the
/// failed condition when the model is not flat).
fn flat_fns(w: &mut String, d: &Derivation) {
    let m = &d.mechanism;
    let n = m.coords.len();
    match &d.flat {
        Ok(f) => {
            let mut inv = f.q.clone();
            inv.extend(&f.dq);
            inv.extend(&f.ddq);
            inv.extend(&f.u);
            let _ = writeln!(w, "fn is_flat(&self) -> bool {{ true }}");
            let _ = writeln!(
                w,
                "fn flat_output<D: Scalar>(&self, q: &[D]) -> Result<D, ModelError> {{ ::model_dsl::numeric::check_len(\"q\", q, {n})?; let v: [D; 1] = {}; Ok(v[0]) }}",
                block(d, &[f.output])
            );
            let _ = writeln!(
                w,
                "fn flat_derivatives<D: Scalar>(&self, q: &[D], dq: &[D]) -> Result<[D; 4], ModelError> {{ ::model_dsl::numeric::check_len(\"q\", q, {n})?; ::model_dsl::numeric::check_len(\"dq\", dq, {n})?; Ok({}) }}",
                block(d, &f.derivatives)
            );
            let _ = writeln!(
                w,
                "fn flat_inverse<D: Scalar>(&self, y: &[D; 5]) -> Result<FlatPoint<D>, ModelError> {{ let v: [D; {}] = {}; \
                 Ok(FlatPoint {{ q: v[..{n}].to_vec(), dq: v[{n}..{}].to_vec(), ddq: v[{}..{}].to_vec(), u: v[{}..].to_vec() }}) }}",
                inv.len(),
                block(d, &inv),
                2 * n,
                2 * n,
                3 * n,
                3 * n
            );
        }
        Err(reason) => {
            let err = format!(
                "Err(ModelError::NotFlat {{ model: {:?}.to_string(), reason: {:?}.to_string() }})",
                m.name, reason
            );
            let _ = writeln!(w, "fn is_flat(&self) -> bool {{ false }}");
            let _ = writeln!(
                w,
                "fn flat_output<D: Scalar>(&self, q: &[D]) -> Result<D, ModelError> {{ {err} }}"
            );
            let _ = writeln!(
                w,
                "fn flat_derivatives<D: Scalar>(&self, q: &[D], dq: &[D]) -> Result<[D; 4], ModelError> {{ {err} }}"
            );
            let _ = writeln!(
                w,
                "fn flat_inverse<D: Scalar>(&self, y: &[D; 5]) -> Result<FlatPoint<D>, ModelError> {{ {err} }}"
            );
        }
    }
}

/// `flat_class` and `flat_class_values` (`[φ(q), ÿ1(q)]`) of a model in the checked
/// flatness class, as the interpreter builds them; nothing (the trait's defaults) outside.
fn flat_class_fns(w: &mut String, d: &Derivation, f: Option<&FlatOutput>) {
    let Some(f) = f else { return };
    let n = d.mechanism.coords.len();
    let others: Vec<String> = f.others.iter().map(|k| k.to_string()).collect();
    let _ = writeln!(
        w,
        "fn flat_class(&self) -> Option<::model_dsl::runtime::FlatClassOutput> {{ \
         Some(::model_dsl::runtime::FlatClassOutput {{ unactuated: {}, pair: {}, others: vec![{}] }}) }}",
        f.unactuated,
        f.pair,
        others.join(", ")
    );
    let _ = writeln!(
        w,
        "fn flat_class_values<D: Scalar>(&self, q: &[D]) -> Result<[D; 2], ModelError> {{ \
         ::model_dsl::numeric::check_len(\"q\", q, {n})?; let v: [D; 2] = {}; Ok(v) }}",
        block(d, &[f.phi, f.ydd])
    );
}

/// Module name for a model: its name, lowercased.
pub fn module_name(model: &str) -> String {
    field(&model.to_lowercase())
}

/// Stubs for a model that failed to derive: the struct and a `Model` impl whose methods
/// panic, so the user sees the one `compile_error!` and no cascade. `model` is the
/// intended model name (e.g. the file stem).
pub fn stubs(model: &str) -> String {
    let sname = struct_name(model);
    let mname = module_name(model);
    let u = "unreachable!(\"the model file failed to compile\")";
    format!(
        "#[allow(unused_variables)] pub mod {mname} {{ use ::model_dsl::runtime::{{FlatPoint, Impact, Model, ModelError, Scalar}};
         /// Stub (the model file has errors).
         #[derive(Clone, Debug, Default, PartialEq)] pub struct {sname};
         impl Model for {sname} {{
         fn name(&self) -> &str {{ {u} }}
         fn coordinates(&self) -> Vec<String> {{ {u} }}
         fn inputs(&self) -> Vec<String> {{ {u} }}
         fn parameters(&self) -> Vec<(String, f64)> {{ {u} }}
         fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), ModelError> {{ {u} }}
         fn mass_matrix<D: Scalar>(&self, q: &[D]) -> Vec<D> {{ {u} }}
         fn bias<D: Scalar>(&self, q: &[D], dq: &[D]) -> Vec<D> {{ {u} }}
         fn input_map(&self) -> Vec<f64> {{ {u} }}
         fn kinetic_energy<D: Scalar>(&self, q: &[D], dq: &[D]) -> D {{ {u} }}
         fn potential_energy<D: Scalar>(&self, q: &[D]) -> D {{ {u} }}
         fn swing_foot<D: Scalar>(&self, q: &[D]) -> [D; 2] {{ {u} }}
         fn ground_reaction<D: Scalar>(&self, q: &[D], dq: &[D], ddq: &[D]) -> [D; 2] {{ {u} }}
         fn impact<D: Scalar>(&self, q: &[D], dq: &[D]) -> Result<Impact<D>, ModelError> {{ {u} }}
         fn is_flat(&self) -> bool {{ {u} }}
         fn flat_output<D: Scalar>(&self, q: &[D]) -> Result<D, ModelError> {{ {u} }}
         fn flat_derivatives<D: Scalar>(&self, q: &[D], dq: &[D]) -> Result<[D; 4], ModelError> {{ {u} }}
         fn flat_inverse<D: Scalar>(&self, y: &[D; 5]) -> Result<FlatPoint<D>, ModelError> {{ {u} }}
         }} }} pub use {mname}::{sname};"
    )
}

/// A Rust `f64` literal that round-trips.
fn rust_f64(c: f64) -> String {
    if c.is_nan() {
        "f64::NAN".into()
    } else if c.is_infinite() {
        if c > 0.0 {
            "f64::INFINITY".into()
        } else {
            "f64::NEG_INFINITY".into()
        }
    } else {
        let s = format!("{c:?}");
        if s.contains('.') || s.contains('e') {
            s
        } else {
            format!("{s}.0")
        }
    }
}

#[path = "rustgen_impact.rs"]
mod impact;
use impact::impact_fn;

#[path = "rustgen_figure.rs"]
mod figure;
use figure::figure_fns;

#[path = "rustgen_gait.rs"]
mod gait;
use gait::gait_fns;

#[cfg(test)]
mod tests {
    use super::struct_name;

    #[test]
    fn struct_names() {
        assert_eq!(struct_name("biped2"), "Biped2");
        assert_eq!(struct_name("compass_gait"), "CompassGait");
        assert_eq!(struct_name("model"), "ModelModel");
        assert_eq!(struct_name("_"), "Unnamed");
        assert_eq!(struct_name("2link"), "M2link");
    }
}
