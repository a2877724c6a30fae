//! Config files through the CLI: both kinds of error (a value of the wrong
//! type, a value `validate()` refuses) print `FILE:line:col`, the line and a
//! caret under the value, exit 1 and leave no output; `max_time` ends a
//! stage with the time-limit status, a message naming the key, and exit 3.

use std::path::Path;
use std::process::Command;

/// Run `flatwalk ARGS` in the workspace: (exit code, stdout, stderr).
fn run(args: &[&str], cfg: &Path, out: &Path) -> (Option<i32>, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_flatwalk"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .arg("--config")
        .arg(cfg)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// `text` as `DIR/bad.toml` fails `plan` with exit 1 and no output folder;
/// its stderr.
fn refused(text: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("bad.toml");
    std::fs::write(&cfg, text).unwrap();
    let out = dir.path().join("plan");
    let (c, _, err) = run(&["plan"], &cfg, &out);
    assert_eq!(c, Some(1), "{err}");
    assert!(!out.exists(), "{err}");
    err.replace(&format!("{}", cfg.display()), "bad.toml")
}

#[test]
fn a_type_error_shows_file_line_column_and_a_caret() {
    let err = refused("[collocation]\nintervals = 20\n[collocation.solver]\ntol = \"x\"\n");
    assert!(
        err.contains("bad.toml:4:7: bad config: `collocation.solver.tol`: invalid type"),
        "{err}"
    );
    assert!(err.contains("4 | tol = \"x\"\n  |       ^^^\n"), "{err}");
    let err = refused("[stages]\ngrid = -3\n");
    assert!(err.contains("bad.toml:2:8: "), "{err}");
    assert!(err.contains("2 | grid = -3\n  |        ^^\n"), "{err}");
}

#[test]
fn a_validate_error_shows_file_line_column_and_a_caret() {
    let err = refused("# plan settings\n[solver]\nmax_iter = 100\ntol = -1\n");
    assert!(
        err.contains("bad.toml:4:7: bad setting `solver.tol`: need 0 < tol ≤ 1e-2, got -1"),
        "{err}"
    );
    assert!(err.contains("4 | tol = -1\n  |       ^^\n"), "{err}");
    let err = refused("[collocation.verify]\ntol = inf\n");
    assert!(
        err.contains("bad.toml:2:7: bad setting `collocation.verify.tol`"),
        "{err}"
    );
    // A value in an array: the caret is under the element.
    let err = refused("[guess]\nq_minus = [0.1, nan, 3.0, 0.0]\n");
    assert!(
        err.contains("bad.toml:2:17: bad setting `guess.q_minus[1]`"),
        "{err}"
    );
    assert!(err.contains("  |                 ^^^\n"), "{err}");
}

#[test]
fn an_old_collocation_key_says_where_it_moved() {
    let err = refused("[collocation]\nmax_iter = 50\n");
    assert!(
        err.contains(
            "bad.toml:2:1: bad config: `collocation.max_iter` is now `collocation.solver.max_iter`"
        ),
        "{err}"
    );
}

#[test]
fn a_tiny_max_time_ends_each_stage_at_the_time_limit() {
    let dir = tempfile::tempdir().unwrap();
    for (args, text, key) in [
        (
            &["plan", "--model", "models/compass.model"][..],
            "[collocation.solver]\nmax_time = 1e-6\n",
            "collocation.solver.max_time",
        ),
        (
            &["plan"][..],
            "[solver]\nmax_time = 1e-6\npolish_iter = 0\n",
            "solver.max_time",
        ),
    ] {
        let cfg = dir.path().join("fast.toml");
        std::fs::write(&cfg, text).unwrap();
        let out = dir.path().join(key);
        let (c, stdout, err) = run(args, &cfg, &out);
        // Ran to the end, final stage not verified.
        assert_eq!(c, Some(3), "{stdout}\n{err}");
        assert!(stdout.contains("MaxTime"), "{stdout}");
        assert!(
            stdout.contains(&format!("stopped at its time limit ({key} = 1e-6 s)")),
            "{stdout}"
        );
        assert!(out.join("flatwalk-run.json").exists());
    }
}

#[test]
fn period_bounds_against_the_models_time_scale_are_errors_not_panics() {
    // compass: τ-based defaults 0.2 τ ≈ 0.058 … 4 τ ≈ 1.17.
    for (text, key) in [
        (
            "[collocation.constraints]\nperiod_min = 100.0\n",
            "`collocation.constraints.period_min`",
        ),
        (
            "[collocation.constraints]\nperiod_max = 0.001\n",
            "`collocation.constraints.period_max`",
        ),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let cfg = dir.path().join("c.toml");
        std::fs::write(&cfg, text).unwrap();
        let out = dir.path().join("plan");
        let (c, _, err) = run(&["plan", "--model", "models/compass.model"], &cfg, &out);
        assert_eq!(c, Some(1), "{err}");
        assert!(err.contains(key) && err.contains("time scale τ"), "{err}");
        assert!(!out.exists(), "{err}");
    }
}

#[cfg(unix)]
#[test]
fn endless_configs_and_stage_files_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (c, _, err) = run(&["plan"], Path::new("/dev/zero"), &dir.path().join("p"));
    assert_eq!(c, Some(1), "{err}");
    assert!(
        err.contains("/dev/zero: cannot read config file: not a regular file"),
        "{err}"
    );
    let (c, _, err) = run(&["plan"], dir.path(), &dir.path().join("p"));
    assert_eq!(c, Some(1), "{err}");
    assert!(err.contains("it is a folder"), "{err}");
    let stage = dir.path().join("zero.json");
    std::os::unix::fs::symlink("/dev/zero", &stage).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_flatwalk"))
        .arg("stability")
        .arg(&stage)
        .args(["--controller", "open-loop"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("cannot read stage result: not a regular file"),
        "{err}"
    );
}
