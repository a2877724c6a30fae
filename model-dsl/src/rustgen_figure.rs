//! The generated `figure_layout` and `figure_nodes` methods: the stick figure of
//! `derive::figure`, its layout as a literal and its nodes from one CSE'd block.

use super::block;
use crate::derive::Derivation;
use std::fmt::Write;

/// Write the stick-figure methods of the `Model` impl.
pub(super) fn figure_fns(w: &mut String, d: &Derivation) {
    let f = &d.figure;
    let l = &f.layout;
    let rt = "::model_dsl::runtime";
    let strs = |v: &[String]| {
        v.iter()
            .map(|x| format!("{x:?}.to_string()"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let opt = |o: &Option<String>| match o {
        Some(s) => format!("Some({s:?}.to_string())"),
        None => "None".to_string(),
    };
    let segments: Vec<String> = l
        .segments
        .iter()
        .map(|s| {
            format!(
                "{rt}::FigureSegment {{ from: {}, to: {}, body: {} }}",
                s.from,
                s.to,
                opt(&s.body)
            )
        })
        .collect();
    let masses: Vec<String> = l
        .masses
        .iter()
        .map(|(b, i)| format!("({b:?}.to_string(), {i})"))
        .collect();
    let contact = match l.contact {
        Some(i) => format!("Some({i})"),
        None => "None".to_string(),
    };
    let _ = writeln!(
        w,
        "fn figure_layout(&self) -> {rt}::FigureLayout {{ {rt}::FigureLayout {{ nodes: vec![{}], points: {}, segments: vec![{}], masses: vec![{}], contact: {contact} }} }}",
        strs(&l.nodes),
        l.points,
        segments.join(", "),
        masses.join(", ")
    );
    let n = d.mechanism.coords.len();
    let roots: Vec<crate::expr::Id> = f.nodes.iter().flatten().copied().collect();
    let body = if roots.is_empty() {
        "Ok(vec![[0.0, 0.0]])".to_string()
    } else {
        let pts: Vec<String> = (0..f.nodes.len())
            .map(|k| format!("[v[{}], v[{}]]", 2 * k, 2 * k + 1))
            .collect();
        format!(
            "type D = f64; let v: [D; {}] = {}; Ok(vec![[0.0, 0.0], {}])",
            roots.len(),
            block(d, &roots),
            pts.join(", ")
        )
    };
    let _ = writeln!(
        w,
        "fn figure_nodes(&self, q: &[f64]) -> Result<Vec<[f64; 2]>, ModelError> {{ ::model_dsl::numeric::check_len(\"q\", q, {n})?; {body} }}"
    );
}
