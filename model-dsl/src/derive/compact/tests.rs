//! The compact form against the expanded one: for every model in `models/`, every report
//! item printed with its `where` block is parsed back and evaluated definition by
//! definition (each may use only the ones before it) at random points, and must equal
//! the expanded expression there.

use super::Compact;
use crate::derive::Derivation;
use crate::derive::report::{Value, sections};
use crate::expr::{Arena, Id, parse_expr};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::collections::HashMap;

fn models() -> Vec<(String, String)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "model"))
        .map(|p| {
            let src = std::fs::read_to_string(&p).unwrap();
            (p.file_name().unwrap().to_string_lossy().into_owned(), src)
        })
        .collect();
    v.sort();
    v
}

/// One printed item: its expressions and the definitions of its `where` block, as text.
struct Printed {
    key: String,
    roots: Vec<Id>,
    exprs: Vec<String>,
    defs: Vec<(String, String)>,
}

fn printed(d: &mut Derivation) -> Vec<Printed> {
    let secs = sections(d);
    let items: Vec<Vec<Id>> = secs
        .iter()
        .flat_map(|s| &s.items)
        .map(crate::derive::report::ids)
        .collect();
    let m = d.mechanism.clone();
    let c = Compact::new(&mut d.arena, &m, &items);
    let mut out = Vec::new();
    for (i, it) in secs.iter().flat_map(|s| &s.items).enumerate() {
        let roots: Vec<Id> = match &it.value {
            Value::Expr(e) => vec![*e],
            Value::Matrix(_, _, v) => v.clone(),
            Value::Note(_) => continue,
        };
        let trees: Vec<Id> = c.item(i).to_vec();
        let defs = c
            .uses(&d.arena, &trees)
            .into_iter()
            .map(|i| (c.defs[i].name.clone(), d.text(c.defs[i].value)))
            .collect();
        out.push(Printed {
            key: it.key.clone(),
            roots,
            exprs: trees.iter().map(|&t| d.text(t)).collect(),
            defs,
        });
    }
    out
}

/// Evaluate `expr` after the definitions, in order, each seeing only `env` and the
/// definitions before it.
fn eval_where(
    defs: &[(String, String)],
    expr: &str,
    env: &HashMap<String, f64>,
) -> Result<f64, String> {
    let mut a = Arena::new();
    let mut vals = env.clone();
    let eval = |a: &mut Arena, src: &str, vals: &HashMap<String, f64>| {
        let e = parse_expr(src, a).map_err(|e| format!("`{src}`: {}", e.message))?;
        a.eval::<f64>(e, &|s| vals.get(s).copied())
            .map_err(|e| format!("`{src}`: {e:?}"))
    };
    for (name, value) in defs {
        let v = eval(&mut a, value, &vals)?;
        vals.insert(name.clone(), v);
    }
    eval(&mut a, expr, &vals)
}

fn env(d: &Derivation, x: &[f64]) -> HashMap<String, f64> {
    let m = &d.mechanism;
    let mut env: HashMap<String, f64> = m.params.iter().cloned().collect();
    env.insert("pi".into(), std::f64::consts::PI);
    let mut k = 0;
    let mut next = || {
        k += 1;
        x[k % x.len()]
    };
    for q in &m.coords {
        env.insert(q.clone(), next());
        env.insert(format!("d{q}"), next());
        env.insert(format!("dd{q}"), next());
    }
    if let Ok(f) = &d.flat {
        for n in &f.names {
            env.insert(n.clone(), 0.3 * next());
        }
    }
    for i in &m.inputs {
        env.insert(i.name.clone(), next());
    }
    env
}

fn check_model(file: &str, src: &str, cases: u32) {
    let mut d = Derivation::from_source(file, src).unwrap();
    let items = printed(&mut d);
    let mut runner = TestRunner::new_with_rng(
        Config {
            cases,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]),
    );
    let compared = std::cell::Cell::new(0usize);
    runner
        .run(&proptest::collection::vec(-1.0f64..1.0, 17), |x| {
            let env = env(&d, &x);
            for it in &items {
                for (r, s) in it.roots.iter().zip(&it.exprs) {
                    let want = d.arena.eval::<f64>(*r, &|n| env.get(n).copied());
                    let Ok(want) = want else { continue };
                    if !want.is_finite() {
                        continue;
                    }
                    let got = eval_where(&it.defs, s, &env)
                        .map_err(|e| TestCaseError::fail(format!("{file} {}: {e}", it.key)))?;
                    prop_assert!(
                        (got - want).abs() <= 1e-8 * (1.0 + want.abs()),
                        "{file} {}: where-form {got} vs expanded {want}\n{s}\nwhere {:?}",
                        it.key,
                        it.defs
                    );
                    compared.set(compared.get() + 1);
                }
            }
            Ok(())
        })
        .unwrap();
    assert!(
        compared.get() > 10 * cases as usize,
        "{file}: only {} comparisons",
        compared.get()
    );
}

#[test]
fn where_forms_evaluate_like_the_expanded_forms() {
    for (file, src) in models() {
        check_model(&file, &src, 24);
    }
}

#[test]
fn a_where_block_missing_or_reordering_a_definition_fails_the_check() {
    let (file, src) = models()
        .into_iter()
        .find(|m| m.0 == "counterweight_biped.model")
        .unwrap();
    let mut d = Derivation::from_source(&file, &src).unwrap();
    let items = printed(&mut d);
    let x: Vec<f64> = (0..17).map(|i| 0.1 + 0.05 * i as f64).collect();
    let env = env(&d, &x);
    let mut dropped = 0;
    let mut reordered = 0;
    for it in &items {
        let s = &it.exprs[0];
        if it.defs.is_empty() {
            continue;
        }
        let good = eval_where(&it.defs, s, &env);
        if good.is_err() {
            continue;
        }
        for k in 0..it.defs.len() {
            let mut defs = it.defs.clone();
            defs.remove(k);
            // every definition of a where block is needed
            let bad = eval_where(&defs, s, &env);
            let needed_by_root = s.contains(&it.defs[k].0) || bad.is_err();
            if needed_by_root {
                assert!(
                    bad.is_err() || it.exprs.len() > 1,
                    "{}: dropping {} went unnoticed",
                    it.key,
                    it.defs[k].0
                );
                dropped += 1;
            }
            if k + 1 < it.defs.len() && it.defs[k + 1].1.contains(&it.defs[k].0) {
                let mut defs = it.defs.clone();
                defs.swap(k, k + 1);
                assert!(
                    eval_where(&defs, s, &env).is_err(),
                    "{}: swapping went unnoticed",
                    it.key
                );
                reordered += 1;
            }
        }
    }
    assert!(
        dropped > 5 && reordered > 0,
        "dropped {dropped}, reordered {reordered}"
    );
}

#[test]
fn the_counterweighted_bipeds_u_is_short() {
    let (file, src) = models()
        .into_iter()
        .find(|m| m.0 == "counterweight_biped.model")
        .unwrap();
    let mut d = Derivation::from_source(&file, &src).unwrap();
    let items = printed(&mut d);
    let u = items.iter().find(|i| i.key == "flat_u").unwrap();
    let len = u.exprs[0].len()
        + u.defs
            .iter()
            .map(|(n, v)| n.len() + v.len() + 3)
            .sum::<usize>();
    assert!(len < 600, "u = {}\nwhere {:?}", u.exprs[0], u.defs);
}
