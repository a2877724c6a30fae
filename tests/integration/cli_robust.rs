//! The CLI under hostile conditions: arguments that are not UTF-8, a full or
//! closed stdout, huge or endless "model files", and output folders that are
//! not ours or are being written by another run. Each must end in a clear
//! message and a documented exit code (never 101, a panic), before any plan
//! is computed.

use std::process::{Command, Stdio};

fn flatwalk() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_flatwalk"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

fn outcome(c: &mut Command) -> (Option<i32>, String) {
    let out = c.output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).to_string(),
    )
}

#[test]
fn version_and_help() {
    let out = flatwalk().arg("--version").output().unwrap();
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("flatwalk "));
    for cmd in ["derive", "plan"] {
        let out = flatwalk().args([cmd, "--help"]).output().unwrap();
        assert!(out.status.success(), "{cmd} --help");
        assert!(String::from_utf8_lossy(&out.stdout).contains("Usage: flatwalk"));
    }
}

#[cfg(unix)]
#[test]
fn non_utf8_arguments_are_errors_not_panics() {
    use std::ffi::OsStr;
    use std::os::unix::ffi::OsStrExt;
    let bad = OsStr::from_bytes(b"\xff.model");
    let (c, err) = outcome(flatwalk().arg("derive").arg(bad));
    assert_eq!(c, Some(1), "{err}");
    assert!(err.contains("cannot read model file"), "{err}");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join(OsStr::from_bytes(b"\xff"));
    let (c, err) = outcome(flatwalk().args(["plan", "--out"]).arg(&out));
    assert_eq!(c, Some(1), "{err}");
    assert!(err.contains("--out") && err.contains("UTF-8"), "{err}");
}

#[cfg(target_os = "linux")]
#[test]
fn full_stdout_is_exit_1_with_a_message() {
    let full = std::fs::File::options()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let (c, err) = outcome(flatwalk().args(["derive", "biped2"]).stdout(full));
    assert_eq!(c, Some(1), "{err}");
    assert!(err.contains("writing to stdout"), "{err}");
}

#[test]
fn closed_stdout_is_a_clean_exit() {
    // A report larger than a pipe's buffer (≈ 196 KB against 64 KB), so that
    // the write fails even if another test's forked child briefly holds the
    // read end before its exec closes it.
    let mut child = flatwalk()
        .args(["derive", "models/counterweight_biped.model"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader goes away before anything is read
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("stdout was closed early"), "{err}");
}

#[cfg(unix)]
#[test]
fn endless_or_huge_model_files_are_refused() {
    let (c, err) = outcome(flatwalk().args(["derive", "/dev/zero"]));
    assert_eq!(c, Some(1), "{err}");
    assert!(err.contains("not a regular file"), "{err}");
    // A regular file past the cap.
    let dir = tempfile::tempdir().unwrap();
    let big = dir.path().join("big.model");
    std::fs::write(&big, vec![b'#'; 300 * 1024]).unwrap();
    let (c, err) = outcome(flatwalk().arg("derive").arg(&big));
    assert_eq!(c, Some(1), "{err}");
    assert!(err.contains("larger than"), "{err}");
    let (c, err) = outcome(flatwalk().args(["derive", "/"]));
    assert_eq!(c, Some(1), "{err}");
    assert!(err.contains("directory"), "{err}");
}

#[test]
fn an_output_folder_that_is_not_ours_is_never_replaced() {
    let dir = tempfile::tempdir().unwrap();
    let mine = dir.path().join("thesis");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("chapter1.tex"), "precious").unwrap();
    let (c, err) = outcome(flatwalk().args(["plan", "--out"]).arg(&mine));
    assert_eq!(c, Some(1), "{err}");
    assert!(err.contains("refusing to replace"), "{err}");
    assert_eq!(
        std::fs::read_to_string(mine.join("chapter1.tex")).unwrap(),
        "precious"
    );
    let file = dir.path().join("a-file");
    std::fs::write(&file, "x").unwrap();
    let (c, err) = outcome(flatwalk().args(["plan", "--out"]).arg(&file));
    assert_eq!(c, Some(1), "{err}");
    assert!(err.contains("not a folder"), "{err}");
    let (c, err) = outcome(flatwalk().args(["plan", "--out", "."]));
    assert_eq!(c, Some(1), "{err}");
}

#[test]
fn a_second_run_into_the_same_folder_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let lock = std::fs::File::create(dir.path().join(".plan.lock")).unwrap();
    lock.try_lock().unwrap(); // as a running `flatwalk plan --out DIR/plan` holds it
    let (c, err) = outcome(
        flatwalk()
            .args(["plan", "--out"])
            .arg(dir.path().join("plan")),
    );
    assert_eq!(c, Some(1), "{err}");
    assert!(err.contains("another flatwalk run"), "{err}");
    assert!(!dir.path().join("plan").exists());
}

#[test]
fn a_bad_config_fails_before_touching_the_output() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("bad.toml");
    std::fs::write(&cfg, "[stages]\ngrid = \"many\"\n").unwrap();
    let out = dir.path().join("plan");
    let (c, err) = outcome(
        flatwalk()
            .args(["plan", "--config"])
            .arg(&cfg)
            .arg("--out")
            .arg(&out),
    );
    assert_eq!(c, Some(1), "{err}");
    assert!(err.contains("bad.toml") && err.contains("grid"), "{err}");
    assert!(!out.exists());
}

#[test]
fn parameters_set_at_run_time_meet_the_models_own_checks() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("plan");
    // eps = 0.6 makes biped2's leg mass 1/2 - eps negative; 0.5 makes g infinite.
    for (eps, says) in [("eps=0.6", "must be ≥ 0"), ("eps=0.5", "finite number")] {
        let (c, err) = outcome(flatwalk().args(["plan", "--set", eps, "--out"]).arg(&out));
        assert_eq!(c, Some(1), "{err}");
        assert!(err.contains(says) && err.contains("biped2.model:"), "{err}");
        assert!(!out.exists());
    }
}

#[cfg(target_os = "linux")]
#[test]
fn an_unwritable_out_is_found_before_planning() {
    // Root may write anywhere chmod allows; /proc refuses new folders to all.
    for out in ["/proc/flatwalk-test/plan", "/proc/flatwalk-test"] {
        let o = flatwalk().args(["plan", "--out", out]).output().unwrap();
        let (stdout, err) = (
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr),
        );
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(err.contains(&format!("--out {out}")), "{err}");
        // No stage was solved.
        assert!(
            !stdout.contains("stage ") && !err.contains("done:"),
            "{stdout}{err}"
        );
    }
}

#[test]
fn a_killed_runs_temporary_folders_are_removed_by_the_next_run() {
    let dir = tempfile::tempdir().unwrap();
    // As a run killed while writing leaves them (a full-size file inside).
    for leftover in [".plan.tmp-Ab12Cd", ".plan.old-4242"] {
        let p = dir.path().join(leftover);
        std::fs::create_dir(&p).unwrap();
        std::fs::write(p.join("stage0.csv"), vec![b'0'; 1 << 16]).unwrap();
    }
    // Another folder's temporaries are not ours to remove.
    std::fs::create_dir(dir.path().join(".other.tmp-Xy")).unwrap();
    // A run that fails once its output is staged (a period bound the
    // compass cannot meet) still cleans up: its own and the old temporaries.
    let cfg = dir.path().join("c.toml");
    std::fs::write(&cfg, "[collocation.constraints]\nperiod_min = 100.0\n").unwrap();
    let (c, err) = outcome(
        flatwalk()
            .args(["plan", "--model", "models/compass.model", "--config"])
            .arg(&cfg)
            .arg("--out")
            .arg(dir.path().join("plan")),
    );
    assert_eq!(c, Some(1), "{err}");
    let mut left: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .collect();
    left.sort();
    // The lock file goes with the run (it stayed after every run before).
    assert_eq!(left, [".other.tmp-Xy", "c.toml"], "{err}");
}
