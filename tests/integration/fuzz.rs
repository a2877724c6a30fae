//! The fuzz harness that stays in the suite (issue 22): mutated config text
//! and mutated stage JSON, read in process as the CLI reads them, must end in
//! a value or an error that names where — never a panic, never a hang (each
//! case is timed). Model text has its own harness (`bad_input.rs`,
//! `parser_fuzz_finds_no_panic`). Longer runs: the `cargo fuzz` targets in
//! `fuzz/` (see its README).

use crate::common;
use proptest::prelude::*;
use proptest::sample::Index;
use std::cell::Cell;
use std::time::{Duration, Instant};

/// The full example config of `planner/README.md` (every key).
fn readme_config() -> String {
    let readme = include_str!("../../planner/README.md");
    let start = readme.find("```toml\n").expect("a toml block") + "```toml\n".len();
    let len = readme[start..].find("```").expect("closed");
    readme[start..start + len].to_string()
}

/// One edit of a text: replace, remove or insert a character, or cut a run.
fn edit(alphabet: Vec<char>) -> impl Strategy<Value = (u8, Index, char, usize)> {
    (
        0..4u8,
        any::<Index>(),
        prop::sample::select(alphabet),
        0..40usize,
    )
}

fn apply(base: &str, edits: &[(u8, Index, char, usize)]) -> String {
    let mut s: Vec<char> = base.chars().collect();
    for (op, at, c, cut) in edits {
        if s.is_empty() {
            s.push(*c);
            continue;
        }
        let i = at.index(s.len());
        match op {
            0 => s[i] = *c,
            1 => {
                s.remove(i);
            }
            2 => s.insert(i, *c),
            _ => {
                s.drain(i..(i + cut).min(s.len()));
            }
        }
    }
    s.into_iter().collect()
}

/// Per case: well under a second; a slow case is a finding.
const CASE_LIMIT: Duration = Duration::from_secs(2);

#[test]
fn mutated_configs_end_in_a_value_or_a_located_error() {
    let base = readme_config();
    let alphabet: Vec<char> = "[]=.\"#\n 0123456789e-+_abcdeflnrstu,{}".chars().collect();
    let cases = (prop::collection::vec(edit(alphabet), 1..6),);
    let (errors, located) = (Cell::new(0), Cell::new(0));
    common::check(600, 2201, cases, |(edits,)| {
        let text = apply(&base, &edits);
        let t0 = Instant::now();
        let r = planner::PlanConfig::from_toml(&text);
        prop_assert!(t0.elapsed() < CASE_LIMIT, "slow: {:?}", t0.elapsed());
        if let Err(e) = r {
            errors.set(errors.get() + 1);
            let at = e.at.clone();
            let shown = e.in_file("fuzz.toml").to_string();
            prop_assert!(shown.starts_with("fuzz.toml"), "{}", shown);
            if let Some(at) = at {
                located.set(located.get() + 1);
                let lines = text.lines().count().max(1);
                prop_assert!(at.line >= 1 && at.line <= lines, "{}", shown);
                let prefix = format!("fuzz.toml:{}:{}:", at.line, at.column);
                prop_assert!(shown.starts_with(&prefix), "{}", shown);
            }
        }
        Ok(())
    });
    // The mutations break most configs, and most errors have a line:col.
    assert!(errors.get() > 150, "errors: {}", errors.get());
    assert!(
        located.get() * 10 > errors.get() * 8,
        "located {} of {}",
        located.get(),
        errors.get()
    );
}

/// The JSON pointer of every number of `v`, in document order.
fn numbers(v: &serde_json::Value, at: String, out: &mut Vec<String>) {
    match v {
        serde_json::Value::Number(_) => out.push(at),
        serde_json::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                numbers(x, format!("{at}/{i}"), out);
            }
        }
        serde_json::Value::Object(o) => {
            for (k, x) in o {
                let k = k.replace('~', "~0").replace('/', "~1");
                numbers(x, format!("{at}/{k}"), out);
            }
        }
        _ => {}
    }
}

#[test]
fn mutated_stage_files_end_in_a_gait_or_an_error() {
    let base: serde_json::Value = serde_json::from_str(include_str!(
        "../../cycles/tests/integration/fixtures/biped2_stage4.json"
    ))
    .unwrap();
    let values = prop::sample::select(vec![
        0.0, -1.0, 1e308, -1e308, 1e-300, 0.5, 3.0, 61.0, 1e6, 2.0e9,
    ]);
    // Replace up to 4 numbers of the file; or cut its text.
    let cases = (
        prop::collection::vec((any::<Index>(), values), 0..5),
        prop::option::of((any::<Index>(), 1..200usize)),
    );
    let (gaits, errors) = (Cell::new(0), Cell::new(0));
    let model = models::Biped2::default();
    let mut slots = Vec::new();
    numbers(&base, String::new(), &mut slots);
    common::check(300, 2202, cases, |(changes, cut)| {
        let mut doc = base.clone();
        for (at, v) in &changes {
            let path = &slots[at.index(slots.len())];
            *doc.pointer_mut(path).expect("a number's pointer") = serde_json::json!(v);
        }
        let mut text = serde_json::to_string(&doc).unwrap();
        if let Some((at, len)) = cut {
            let i = at.index(text.len());
            let end = (i + len).min(text.len());
            if text.is_char_boundary(i) && text.is_char_boundary(end) {
                text.replace_range(i..end, "");
            }
        }
        let t0 = Instant::now();
        match cycles::PlannedGait::from_json(&text) {
            Ok(g) => {
                gaits.set(gaits.get() + 1);
                // Decoding the accepted gait ends too (a value or an error).
                let _ = g.post_impact(&model);
            }
            Err(e) => {
                errors.set(errors.get() + 1);
                prop_assert!(!e.to_string().is_empty());
            }
        }
        prop_assert!(t0.elapsed() < CASE_LIMIT, "slow: {:?}", t0.elapsed());
        Ok(())
    });
    assert!(
        gaits.get() > 20 && errors.get() > 50,
        "{} gaits, {} errors",
        gaits.get(),
        errors.get()
    );
}
