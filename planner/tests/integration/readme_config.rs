//! The planner README's example config lists every setting with its
//! default: it parses, equals `PlanConfig::default()`, and names every
//! leaf the settings serialise to (so a new setting must be documented).

use planner::PlanConfig;

/// The first ```toml block after `## Settings` in the README.
fn example() -> &'static str {
    let readme = include_str!("../../README.md");
    let section = &readme[readme.find("## Settings").expect("a Settings section")..];
    let start = section.find("```toml\n").expect("a toml block") + "```toml\n".len();
    let len = section[start..].find("```").expect("closed block");
    &section[start..start + len]
}

/// Dotted paths of the leaves of `v`.
fn leaves(v: &toml::Value, prefix: &str, out: &mut Vec<String>) {
    if let toml::Value::Table(t) = v {
        for (k, x) in t {
            let p = format!("{prefix}{k}");
            if x.is_table() {
                leaves(x, &format!("{p}."), out);
            } else {
                out.push(p);
            }
        }
    }
}

#[test]
fn the_readme_example_is_the_default_config() {
    let c = PlanConfig::from_toml(example()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(c, PlanConfig::default());
}

#[test]
fn the_readme_example_names_every_setting() {
    let text = example();
    // Commented-out optional keys count as named.
    let uncommented: String = text
        .lines()
        .map(|l| l.trim_start_matches("# "))
        .collect::<Vec<_>>()
        .join("\n");
    let doc: toml::Table = toml::from_str(&uncommented).unwrap_or_else(|e| panic!("{e}"));
    let mut documented = Vec::new();
    leaves(&toml::Value::Table(doc), "", &mut documented);
    let c = PlanConfig::default();
    let mut all = Vec::new();
    leaves(&toml::Value::try_from(&c.flat).unwrap(), "", &mut all);
    let colloc = toml::Value::try_from(&c.collocation).unwrap();
    leaves(&colloc, "collocation.", &mut all);
    for leaf in all {
        assert!(
            documented.contains(&leaf),
            "`{leaf}` is not in the README example"
        );
    }
}
