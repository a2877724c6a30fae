//! Renderers of a report: plain text, LaTeX, JSON; compact (named subexpressions in
//! `where` blocks) or fully expanded.

use super::{Format, Item, Layout, Section, Value, sections};
use crate::derive::Derivation;
use crate::derive::compact::{Compact, DefKind};
use crate::expr::Id;
use std::fmt::Write;

/// Render the report of a derivation in the compact layout (lets and shared
/// subexpressions named, defined in a `where` block under each item).
pub fn render(d: &mut Derivation, format: Format) -> String {
    render_with(d, format, Layout::Compact)
}

/// Render the report of a derivation in the given layout.
pub fn render_with(d: &mut Derivation, format: Format, layout: Layout) -> String {
    let mut secs = sections(d);
    let compact = match layout {
        Layout::Compact => {
            let items: Vec<Vec<Id>> = secs.iter().flat_map(|s| &s.items).map(ids).collect();
            let m = d.mechanism.clone();
            let c = Compact::new(&mut d.arena, &m, &items);
            for (i, it) in secs.iter_mut().flat_map(|s| s.items.iter_mut()).enumerate() {
                match &mut it.value {
                    Value::Expr(e) => *e = c.item(i)[0],
                    Value::Matrix(_, _, v) => v.copy_from_slice(c.item(i)),
                    Value::Note(_) => {}
                }
            }
            c
        }
        Layout::Expanded => Compact::default(),
    };
    match format {
        Format::Text => text(d, &secs, &compact),
        Format::Latex => latex(d, &secs, &compact),
        Format::Json => {
            let class = d.flat_class();
            let reason = class.reason().map(|r| r.key());
            let lines = class.lines(&d.arena, &d.mechanism);
            json(d, &secs, &compact, (reason, &lines))
        }
    }
}

/// The expressions of an item.
pub(crate) fn ids(it: &Item) -> Vec<Id> {
    match &it.value {
        Value::Expr(e) => vec![*e],
        Value::Matrix(_, _, v) => v.clone(),
        Value::Note(_) => vec![],
    }
}

fn header(d: &Derivation) -> (String, String, String) {
    let m = &d.mechanism;
    let inputs: Vec<String> = m
        .inputs
        .iter()
        .map(|i| format!("{} {}", i.name, i.acts_on))
        .collect();
    let params: Vec<String> = m.params.iter().map(|(p, v)| format!("{p} = {v}")).collect();
    (m.coords.join(", "), inputs.join(", "), params.join(", "))
}

fn text(d: &Derivation, secs: &[Section], cmp: &Compact) -> String {
    let m = &d.mechanism;
    let (c, i, p) = header(d);
    let mut s = format!(
        "model {} ({})\ncoordinates: {c}\ninputs: {i}\nparameters: {p}\n",
        m.name, m.file
    );
    for sec in secs {
        let _ = writeln!(s, "\n== {} ==", sec.title);
        for it in &sec.items {
            let _ = writeln!(s, "# {}", it.label);
            match &it.value {
                Value::Expr(e) => {
                    let _ = writeln!(s, "{} = {}", it.lhs.0, d.text(*e));
                }
                Value::Matrix(r, c, v) => {
                    let rows: Vec<String> = (0..*r)
                        .map(|i| {
                            (0..*c)
                                .map(|j| d.text(v[i * c + j]))
                                .collect::<Vec<_>>()
                                .join(", ")
                        })
                        .collect();
                    let _ = writeln!(s, "{} = [{}]", it.lhs.0, rows.join("; "));
                }
                Value::Note(t) => {
                    let _ = writeln!(s, "{t}");
                }
            }
            for (k, i) in cmp.uses(&d.arena, &ids(it)).into_iter().enumerate() {
                let def = &cmp.defs[i];
                let head = if k == 0 { "  where " } else { "        " };
                let _ = writeln!(s, "{head}{} = {}", def.name, d.text(def.value));
            }
        }
    }
    s
}

fn latex(d: &Derivation, secs: &[Section], cmp: &Compact) -> String {
    let m = &d.mechanism;
    let (c, i, p) = header(d);
    let mut s = format!(
        "% model {} ({})\n% coordinates: {c}; inputs: {i}; parameters: {p}\n",
        m.name, m.file
    );
    for sec in secs {
        let _ = writeln!(s, "\n\\paragraph{{{}}}", sec.title);
        let _ = writeln!(s, "\\begin{{align*}}");
        for it in &sec.items {
            let body = match &it.value {
                Value::Expr(e) => d.latex(*e),
                Value::Matrix(r, c, v) => {
                    let rows: Vec<String> = (0..*r)
                        .map(|i| {
                            (0..*c)
                                .map(|j| d.latex(v[i * c + j]))
                                .collect::<Vec<_>>()
                                .join(" & ")
                        })
                        .collect();
                    format!(
                        "\\begin{{bmatrix}} {} \\end{{bmatrix}}",
                        rows.join(" \\\\ ")
                    )
                }
                Value::Note(t) => format!("\\text{{{}}}", t.replace('_', "\\_")),
            };
            let lhs = latex_lhs(&it.lhs.1, d);
            let _ = writeln!(
                s,
                "  {lhs} &= {body} && \\text{{{}}} \\\\",
                it.label.replace('_', "\\_")
            );
            for (k, i) in cmp.uses(&d.arena, &ids(it)).into_iter().enumerate() {
                let def = &cmp.defs[i];
                let head = if k == 0 { "\\text{where } " } else { "" };
                let name = latex_name(&def.name, d);
                let _ = writeln!(s, "  {head}{name} &= {} \\\\", d.latex(def.value));
            }
        }
        let _ = writeln!(s, "\\end{{align*}}");
    }
    s
}

/// LaTeX for a left-hand side: coordinate-like names through the expression printer.
fn latex_lhs(lhs: &str, d: &Derivation) -> String {
    let plain = lhs.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if plain && lhs.len() <= 6 && !lhs.contains('_') {
        let mut a = d.arena.clone();
        let e = a.sym(lhs);
        let mut o = crate::expr::PrintOptions::mode(crate::expr::PrintMode::Latex);
        if let Ok(f) = &d.flat {
            o.derivative_bases = vec![f.names[0].clone()];
        }
        a.display(e, o).to_string()
    } else {
        lhs.to_string()
    }
}

/// LaTeX of a defined name (a let or a temporary such as `w3` → `w_{3}`).
fn latex_name(name: &str, d: &Derivation) -> String {
    let mut o = crate::expr::PrintOptions::mode(crate::expr::PrintMode::Latex);
    o.coordinates = d.mechanism.coords.clone();
    if let Ok(f) = &d.flat {
        o.derivative_bases = vec![f.names[0].clone()];
    }
    crate::expr::latex_symbol(name, &o)
}

fn json_str(s: &str) -> String {
    let mut o = String::with_capacity(s.len() + 2);
    o.push('"');
    for c in s.chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            '\n' => o.push_str("\\n"),
            c if (c as u32) < 0x20 => {
                let _ = write!(o, "\\u{:04x}", c as u32);
            }
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

/// The flatness class for JSON: the reason's key (`None`: in the class) and the lines.
type ClassJson<'a> = (Option<&'static str>, &'a [String]);

fn json(d: &Derivation, secs: &[Section], c: &Compact, class: ClassJson) -> String {
    let m = &d.mechanism;
    let strs = |v: &[String]| v.iter().map(|x| json_str(x)).collect::<Vec<_>>().join(", ");
    let mut s = String::from("{\n");
    let _ = writeln!(s, "  \"model\": {},", json_str(&m.name));
    let _ = writeln!(s, "  \"coordinates\": [{}],", strs(&m.coords));
    let inputs: Vec<String> = m.inputs.iter().map(|i| i.name.clone()).collect();
    let _ = writeln!(s, "  \"inputs\": [{}],", strs(&inputs));
    let params: Vec<String> = m
        .params
        .iter()
        .map(|(p, v)| format!("{}: {v:?}", json_str(p)))
        .collect();
    let _ = writeln!(s, "  \"parameters\": {{{}}},", params.join(", "));
    let _ = writeln!(s, "  \"flat\": {},", d.flat.is_ok());
    let lines: Vec<String> = class.1.iter().map(|l| json_str(l)).collect();
    let _ = writeln!(
        s,
        "  \"flatness\": {{\"in_class\": {}, \"reason\": {}, \"text\": [{}]}},",
        class.0.is_none(),
        class.0.map_or("null".into(), json_str),
        lines.join(", ")
    );
    let defs: Vec<String> = c
        .defs
        .iter()
        .map(|def| {
            let kind = match def.kind {
                DefKind::Let => "let",
                DefKind::Temporary => "temporary",
            };
            format!(
                "    {{\"name\": {}, \"kind\": \"{kind}\", \"value\": {}}}",
                json_str(&def.name),
                json_str(&d.text(def.value))
            )
        })
        .collect();
    if defs.is_empty() {
        let _ = writeln!(s, "  \"definitions\": [],");
    } else {
        let _ = writeln!(s, "  \"definitions\": [\n{}\n  ],", defs.join(",\n"));
    }
    let _ = writeln!(s, "  \"sections\": [");
    for (si, sec) in secs.iter().enumerate() {
        let _ = writeln!(s, "    {{\"title\": {}, \"items\": [", json_str(&sec.title));
        for (ii, it) in sec.items.iter().enumerate() {
            let value = match &it.value {
                Value::Expr(e) => json_str(&d.text(*e)),
                Value::Matrix(r, c, v) => {
                    let rows: Vec<String> = (0..*r)
                        .map(|i| {
                            format!(
                                "[{}]",
                                (0..*c)
                                    .map(|j| json_str(&d.text(v[i * c + j])))
                                    .collect::<Vec<_>>()
                                    .join(", ")
                            )
                        })
                        .collect();
                    format!("[{}]", rows.join(", "))
                }
                Value::Note(t) => format!("{{\"note\": {}}}", json_str(t)),
            };
            let comma = if ii + 1 < sec.items.len() { "," } else { "" };
            let uses: Vec<String> = c
                .uses(&d.arena, &ids(it))
                .into_iter()
                .map(|i| json_str(&c.defs[i].name))
                .collect();
            let _ = writeln!(
                s,
                "      {{\"key\": {}, \"label\": {}, \"value\": {value}, \"where\": [{}]}}{comma}",
                json_str(&it.key),
                json_str(&it.label),
                uses.join(", ")
            );
        }
        let comma = if si + 1 < secs.len() { "," } else { "" };
        let _ = writeln!(s, "    ]}}{comma}");
    }
    s.push_str("  ]\n}\n");
    s
}
