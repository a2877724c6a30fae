//! insta snapshots of every model in `models/`: the derived equations as text and LaTeX
//! (compact, with `where` blocks) and the generated Rust (through prettyplease). Review
//! changes with `cargo insta review`.

use model_dsl::Derivation;
use model_dsl::derive::report::{Format, render};

fn model_files() -> Vec<std::path::PathBuf> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "model"))
        .collect();
    v.sort();
    v
}

fn derive(path: &std::path::Path) -> (String, Derivation) {
    let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
    let src = std::fs::read_to_string(path).unwrap();
    let d = Derivation::from_source(&format!("models/{stem}.model"), &src).unwrap();
    (stem, d)
}

#[test]
fn derived_equations_text_and_latex() {
    let files = model_files();
    assert!(files.len() >= 2, "expected biped2 and compass at least");
    for p in files {
        let (stem, mut d) = derive(&p);
        insta::assert_snapshot!(format!("{stem}_text"), render(&mut d, Format::Text));
        insta::assert_snapshot!(format!("{stem}_latex"), render(&mut d, Format::Latex));
    }
}

#[test]
fn generated_rust() {
    for p in model_files() {
        let (stem, mut d) = derive(&p);
        let code = model_dsl::rustgen::generate(&mut d, None);
        let file: syn::File = syn::parse_str(&code).expect("generated code parses");
        insta::assert_snapshot!(format!("{stem}_rust"), prettyplease::unparse(&file));
    }
}

#[test]
fn json_expressions_parse_back_in_the_model_language() {
    for p in model_files() {
        let (_, mut d) = derive(&p);
        let json = render(&mut d, Format::Json);
        let v: serde_json::Value = serde_json::from_str(&json).expect("valid JSON");
        let mut n = 0;
        let mut arena = model_dsl::expr::Arena::new();
        let mut check = |s: &str| {
            model_dsl::expr::parse_expr(s, &mut arena)
                .unwrap_or_else(|e| panic!("`{s}` does not parse: {}", e.message));
            n += 1;
        };
        // The definitions parse, and every name an item's `where` lists is defined.
        let mut defined = std::collections::HashSet::new();
        for def in v["definitions"].as_array().unwrap() {
            check(def["value"].as_str().unwrap());
            defined.insert(def["name"].as_str().unwrap().to_string());
        }
        for sec in v["sections"].as_array().unwrap() {
            for it in sec["items"].as_array().unwrap() {
                for name in it["where"].as_array().unwrap() {
                    assert!(defined.contains(name.as_str().unwrap()), "{name} undefined");
                }
                match &it["value"] {
                    serde_json::Value::String(s) => check(s),
                    serde_json::Value::Array(rows) => {
                        for r in rows {
                            for e in r.as_array().unwrap() {
                                check(e.as_str().unwrap());
                            }
                        }
                    }
                    _ => {}
                }
            }
        }
        assert!(n > 20);
    }
}

/// The flatness class of every model, one block each (what `flatwalk derive --flatness`
/// prints): the table a reviewer reads when the check or a model changes.
#[test]
fn flatness_classes() {
    let mut table = String::new();
    for p in model_files() {
        let (stem, mut d) = derive(&p);
        table.push_str(&format!("{stem}: {}\n", d.flat_class_lines().join("\n  ")));
    }
    insta::assert_snapshot!("flatness_classes", table);
}
