//! Size of the derived output for every model in `models/`: characters of the whole text
//! report fully expanded and compact (named subexpressions in `where` blocks), of the
//! largest item in each layout (compact: the item with its `where` block), of the flat
//! input `u` (the first input) in each layout, and the number of distinct operations
//! after common-subexpression elimination (what the generated code evaluates).
//!
//! `cargo bench -p model-dsl --bench output_size`

use model_dsl::Derivation;
use model_dsl::derive::report::{Format, Layout, Value, render_with, sections};

/// Items of a text report: `(key-ish header line, text including its where block)`.
fn items(report: &str) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    for line in report.lines() {
        if let Some(label) = line.strip_prefix("# ") {
            out.push((label.to_string(), String::new()));
        } else if line.starts_with("==") || line.is_empty() {
            continue;
        } else if let Some(last) = out.last_mut() {
            last.1.push_str(line);
            last.1.push('\n');
        }
    }
    out
}

fn largest(report: &str) -> (String, usize) {
    items(report)
        .into_iter()
        .map(|(l, t)| (l, t.len()))
        .max_by_key(|x| x.1)
        .unwrap_or_default()
}

fn flat_u(report: &str) -> Option<usize> {
    items(report)
        .into_iter()
        .find(|(l, _)| l.starts_with("input ") && l.contains("from the flat output"))
        .map(|(_, t)| t.len())
}

fn main() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "model"))
        .collect();
    files.sort();
    println!(
        "{:<22} {:>9} {:>9} {:>30} {:>8} {:>30} {:>8} {:>8} {:>8} {:>8}",
        "model",
        "expanded",
        "compact",
        "largest item (expanded)",
        "chars",
        "largest item (compact)",
        "chars",
        "u exp.",
        "u comp.",
        "CSE ops"
    );
    for p in files {
        let t0 = std::time::Instant::now();
        let mut d = Derivation::from_file(&p).unwrap();
        let expanded = render_with(&mut d, Format::Text, Layout::Expanded);
        let compact = render_with(&mut d, Format::Text, Layout::Compact);
        let (le, ne) = largest(&expanded);
        let (lc, nc) = largest(&compact);
        let short = |s: String| s.chars().take(30).collect::<String>();
        let u = |r: &str| flat_u(r).map_or("-".to_string(), |n| n.to_string());
        let mut roots = Vec::new();
        for sec in sections(&mut d) {
            for it in sec.items {
                match it.value {
                    Value::Expr(e) => roots.push(e),
                    Value::Matrix(_, _, v) => roots.extend(v),
                    Value::Note(_) => {}
                }
            }
        }
        let ops = model_dsl::expr::Tape::new(&d.arena, &roots).len();
        println!(
            "{:<22} {:>9} {:>9} {:>30} {:>8} {:>30} {:>8} {:>8} {:>8} {:>8}   ({:.2} s)",
            p.file_stem().unwrap().to_string_lossy(),
            expanded.len(),
            compact.len(),
            short(le),
            ne,
            short(lc),
            nc,
            u(&expanded),
            u(&compact),
            ops,
            t0.elapsed().as_secs_f64()
        );
    }
}
