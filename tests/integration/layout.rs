//! Every crate's integration tests are modules of one binary
//! (`tests/integration/main.rs`): a file in that folder that `main.rs` does
//! not name would never be compiled, so its tests would silently not run.

use std::path::Path;

#[test]
fn every_test_file_is_a_module_of_its_binary() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut checked = 0;
    for krate in [".", "solver", "planner", "cycles", "models", "viz"] {
        let dir = root.join(krate).join("tests/integration");
        let main = std::fs::read_to_string(dir.join("main.rs")).unwrap();
        for e in std::fs::read_dir(&dir).unwrap() {
            let name = e.unwrap().file_name().into_string().unwrap();
            let Some(stem) = name.strip_suffix(".rs") else {
                continue;
            };
            if stem == "main" {
                continue;
            }
            assert!(
                main.lines().any(|l| l.trim() == format!("mod {stem};")),
                "{}/{name} is not named in its main.rs (`mod {stem};`)",
                dir.display()
            );
            checked += 1;
        }
    }
    assert!(checked >= 30, "only {checked} test files found");
}
