//! `flatwalk limit-cycle`, `stability` and `simulate` (issue 10): the JSON keys,
//! the exit codes, and clear errors for bad input.

use std::process::Command;

fn flatwalk() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_flatwalk"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

const STAGE: &str = "cycles/tests/integration/fixtures/biped2_stage4.json";

fn json(args: &[&str]) -> (Option<i32>, serde_json::Value) {
    let out = flatwalk().args(args).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    (
        out.status.code(),
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}")),
    )
}

fn error(args: &[&str]) -> (Option<i32>, String) {
    let out = flatwalk().args(args).output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).to_string(),
    )
}

#[test]
fn limit_cycle_json_has_the_issue_keys() {
    let (code, v) = json(&[
        "limit-cycle",
        "models/simplest_walker.model",
        "--set",
        "gamma=0.009",
        "--format",
        "json",
    ]);
    assert_eq!(code, Some(0));
    for k in [
        "fixed_point",
        "period",
        "step_length",
        "multipliers",
        "stable",
        "residual",
    ] {
        assert!(v.get(k).is_some(), "missing {k}: {v}");
    }
    assert!((v["fixed_point"]["q1"].as_f64().unwrap() - 0.20031).abs() < 1e-5);
    assert_eq!(v["multipliers"].as_array().unwrap().len(), 3);
    assert_eq!(v["stable"], true);
}

#[test]
fn limit_cycle_without_a_cycle_exits_3() {
    let (code, v) = json(&[
        "limit-cycle",
        "simplest_walker",
        "--set",
        "gamma=0",
        "--format",
        "json",
    ]);
    assert_eq!(code, Some(3));
    assert_eq!(v["status"], "not-converged");
    assert_eq!(v["stable"], false);
    assert!(v["multipliers"].as_array().unwrap().is_empty());
}

#[test]
fn stability_of_the_planned_gait() {
    let (code, v) = json(&[
        "stability",
        STAGE,
        "--controller",
        "open-loop",
        "--format",
        "json",
    ]);
    assert_eq!(code, Some(0));
    assert!(
        (v["multipliers"][0][0].as_f64().unwrap() + 4.02).abs() < 0.01,
        "{v}"
    );
    assert_eq!(v["stable"], false);
    let (code, v) = json(&[
        "stability",
        STAGE,
        "--controller",
        "flat-tracking",
        "--format",
        "json",
    ]);
    assert_eq!(code, Some(0));
    assert_eq!(v["stable"], true, "{v}");
}

#[test]
fn bad_input_is_a_clear_error() {
    let cases: [(&[&str], &str); 10] = [
        // `--set` values are checked by the model's own rules, as `plan` does.
        (
            &["limit-cycle", "simplest_walker", "--set", "m=-1"],
            "with m = -1: simplest_walker.model:",
        ),
        (
            &[
                "limit-cycle",
                "models/simplest_walker.model",
                "--set",
                "m=-1",
            ],
            "must be ≥ 0",
        ),
        (
            &["simulate", "biped2", "--steps", "2", "--set", "eps=0.5"],
            "with eps = 0.5: biped2.model:13:9: `g` = inf",
        ),
        (
            &["limit-cycle", "simplest_walker", "--set", "beta=1"],
            "no free parameter `beta`",
        ),
        (
            &["limit-cycle", "simplest_walker", "--guess", "0.2,1"],
            "2 values for the 4 states",
        ),
        (
            &[
                "limit-cycle",
                "simplest_walker",
                "--guess",
                "q1=0.2,q2=3,dq1=-0.2,dx=0",
            ],
            "unknown state `dx`",
        ),
        (&["limit-cycle", "no_such.model"], "no such file"),
        (
            &["stability", "missing.json", "--controller", "open-loop"],
            "missing.json: cannot read stage result",
        ),
        (
            &[
                "simulate",
                "simplest_walker",
                "--controller",
                "flat-tracking",
            ],
            "give a STAGE.json",
        ),
        (
            &["limit-cycle", "simplest_walker", "--dt", "1e-9"],
            "must be in [1e-4, 0.1]",
        ),
    ];
    for (args, msg) in cases {
        let (code, err) = error(args);
        assert_eq!(code, Some(1), "{args:?}: {err}");
        assert!(err.contains(msg), "{args:?}: {err}");
    }
    let (code, err) = error(&["stability", "Cargo.toml.json", "--controller", "sideways"]);
    assert_eq!(code, Some(2), "{err}");
}

#[test]
fn simulate_writes_its_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sim");
    let o = flatwalk()
        .args([
            "simulate",
            STAGE,
            "--steps",
            "3",
            "--controller",
            "flat-tracking",
            "--perturb",
            "dq1=0.005",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    for f in [
        "simulate.csv",
        "simulate.json",
        "phase.svg",
        "phase.png",
        "walk.gif",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("simulate.json")).unwrap()).unwrap();
    let change: Vec<f64> = v["step_change"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(change.len(), 3);
    assert!(change[2] < change[1] && change[1] < change[0], "{change:?}");
}
