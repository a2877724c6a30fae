//! `flatwalk derive` end to end: the binary prints the seed's equations, JSON parses, and
//! bad model files give one clear message and exit code 1, bad arguments usage and 2.

use std::process::Command;

fn flatwalk(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_flatwalk"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .unwrap()
}

fn run(args: &[&str]) -> (bool, String, String) {
    let out = flatwalk(args);
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[test]
fn text_prints_the_seed_equations() {
    let (ok, out, _) = run(&["derive", "models/biped2.model"]);
    assert!(ok);
    for line in [
        "D = [1, eps; eps, eps]",           // (4)
        "D*ddq = [sin(q1); u]",             // (4)
        "c = [-pi; 2*pi]",                  // (17)
        "R = [1, 1; 0, -1]",                // (17)
        "det(M_s) = eps - eps^2",           // (18)
        "q1 = asin(y2)",                    // (21)
        "dq1 = y3/sqrt(1 - y2^2)",          // (23)
        "h_swing = cos(q1) + cos(q1 + q2)", // (27)
    ] {
        assert!(out.contains(line), "missing `{line}` in\n{out}");
    }
}

#[test]
fn json_and_latex_formats() {
    let (ok, out, _) = run(&["derive", "models/biped2.model", "--format", "json"]);
    assert!(ok);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["model"], "biped2");
    assert_eq!(v["flat"], true);
    let (ok, embedded, _) = run(&["derive", "biped2", "--format", "json"]);
    assert!(ok);
    assert_eq!(
        embedded.replace("biped2.model", "models/biped2.model"),
        out.replace("models/models/", "models/")
    );
    let (ok, out, _) = run(&["derive", "--format=latex", "models/biped2.model"]);
    assert!(ok);
    assert!(
        out.contains(
            "\\begin{bmatrix} 1 & \\varepsilon \\\\ \\varepsilon & \\varepsilon \\end{bmatrix}"
        ),
        "{out}"
    );
}

#[test]
fn errors_are_one_message_and_the_documented_exit_code() {
    let code = |args: &[&str]| {
        let out = flatwalk(args);
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stderr).to_string(),
        )
    };
    let (c, err) = code(&["derive"]);
    assert!(c == Some(2) && err.contains("<MODEL>"), "{c:?} {err}");
    let (c, err) = code(&["derive", "models/biped2.model", "--format", "pdf"]);
    assert!(c == Some(2) && err.contains("pdf"), "{c:?} {err}");
    let (c, err) = code(&["derive", "models/nope.model"]);
    assert!(
        c == Some(1) && err.contains("models/nope.model: cannot read model file"),
        "{c:?} {err}"
    );
    // A non-flat model still derives; the flat failure is a located note.
    let (ok, out, err) = run(&["derive", "models/compass.model"]);
    assert!(ok && out.contains("outside the checked class: "), "{out}");
    assert!(!out.contains("not flat"), "{out}");
    assert!(err.starts_with("note: models/compass.model:"), "{err}");
}

#[test]
fn the_flatness_class_is_printed_for_every_model() {
    // After the report, and alone with `--flatness`.
    let (ok, out, _) = run(&["derive", "models/biped2.model"]);
    assert!(ok);
    let tail = out.split("== Flatness class (models/README.md) ==").nth(1);
    let tail = tail.unwrap_or_else(|| panic!("no flatness section in\n{out}"));
    assert!(tail.contains("flat output y1 = φ = q1 + eps*q2"), "{tail}");
    let (ok, out, _) = run(&["derive", "models/torso_counterweight.model", "--flatness"]);
    assert!(ok);
    assert!(
        out.starts_with("torso_counterweight: in the checked class"),
        "{out}"
    );
    assert!(out.contains("flat output (y1, y2) = (q1 + "), "{out}");
    assert!(
        out.contains(", q3)") && out.contains("fix (q1, q2)"),
        "{out}"
    );
    let (ok, out, _) = run(&["derive", "models/torso_offset.model", "--flatness"]);
    assert!(ok);
    assert!(
        out.contains("outside the checked class: D_11 = ") && out.contains("depends on q3"),
        "{out}"
    );
    let (ok, out, _) = run(&["derive", "models/torso_offset.model", "--format", "json"]);
    assert!(ok);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["flatness"]["in_class"], false);
    assert_eq!(v["flatness"]["reason"], "diagonal_not_constant");
}

/// Every file of `models/` is a built-in name of every command: `derive
/// NAME` works from a folder without model files, and `plan --model NAME`
/// reaches the model (a model without a contact point is refused by its
/// reason, not as a missing file).
#[test]
fn every_shipped_model_is_a_built_in_name() {
    let dir = tempfile::tempdir().unwrap();
    let models = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let mut names: Vec<String> = std::fs::read_dir(&models)
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "model").then(|| p.file_stem().unwrap().to_string_lossy().into())
        })
        .collect();
    names.sort();
    assert!(names.len() >= 13, "{names:?}");
    for name in &names {
        let o = Command::new(env!("CARGO_BIN_EXE_flatwalk"))
            .current_dir(dir.path())
            .args(["derive", name, "--flatness"])
            .output()
            .unwrap();
        let out = String::from_utf8_lossy(&o.stdout);
        assert!(
            o.status.success() && out.starts_with(&format!("{name}: ")),
            "derive {name}: {out}{}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    // `plan` on a name: a bad setting stops it before any solve, after the
    // model has been found (the error names the setting, not a file). A folder
    // of that name (a plan's output folder) does not hide the built-in model.
    for name in ["kneed_biped", "torso_counterweight", "acrobot", "compass"] {
        std::fs::create_dir(dir.path().join(name)).unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_flatwalk"))
            .current_dir(dir.path())
            .args(["plan", "--model", name, "--set", "no_such_parameter=1"])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{name}");
        assert!(!err.contains("cannot read model file"), "{name}: {err}");
        assert!(!err.contains("no such file"), "{name}: {err}");
        assert!(!err.contains("is a directory"), "{name}: {err}");
    }
    for args in [
        ["derive", "compass", "--flatness"].as_slice(),
        [
            "sweep",
            "--model",
            "compass",
            "--set",
            "no_such_parameter=1",
        ]
        .as_slice(),
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_flatwalk"))
            .current_dir(dir.path())
            .args(args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!err.contains("is a directory"), "{args:?}: {err}");
    }
}
