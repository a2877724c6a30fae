//! Issue 22's contract, each case as a user meets it: an output folder
//! holding a file flatwalk did not write is never replaced, stage files are
//! checked as strictly as configs, reads of FIFOs do not block, and
//! resources and errors are bounded and named.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn flatwalk() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_flatwalk"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

/// Run with a deadline: exit code and stderr, or a failure naming the hang.
fn bounded(c: &mut Command, limit: Duration) -> (Option<i32>, String) {
    let mut child = c
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            use std::io::Read;
            child
                .stderr
                .take()
                .unwrap()
                .read_to_string(&mut err)
                .unwrap();
            return (status.code(), err);
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("still running after {limit:?}: {c:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn run(c: &mut Command) -> (Option<i32>, String) {
    bounded(c, Duration::from_secs(60))
}

fn simulate_into(out: &Path) -> (Option<i32>, String) {
    run(flatwalk()
        .args(["simulate", "simplest_walker", "--steps", "1", "--out"])
        .arg(out))
}

#[test]
fn a_file_a_user_put_in_an_output_folder_is_never_deleted() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("d");
    let (c, err) = simulate_into(&out);
    assert_eq!(c, Some(0), "{err}");
    std::fs::write(out.join("notes.txt"), "data").unwrap();
    let (c, err) = simulate_into(&out);
    assert_eq!(c, Some(1), "{err}");
    assert!(err.contains("notes.txt"), "{err}");
    assert!(err.contains("did not write"), "{err}");
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "data"
    );
    // The earlier set is still whole.
    assert!(out.join("simulate.csv").is_file());
    // Without the user's file the set is replaced as before.
    std::fs::remove_file(out.join("notes.txt")).unwrap();
    let (c, err) = simulate_into(&out);
    assert_eq!(c, Some(0), "{err}");
    // No lock file or temporary is left beside it.
    let mut left: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .collect();
    left.sort();
    assert_eq!(left, ["d"]);
}

#[test]
fn a_manifest_that_does_not_list_a_file_does_not_cover_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("d");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(
        out.join("flatwalk-run.json"),
        r#"{"tool": "flatwalk", "files": ["simulate.csv"]}"#,
    )
    .unwrap();
    std::fs::write(out.join("simulate.csv"), "old").unwrap();
    std::fs::write(out.join("thesis.tex"), "mine").unwrap();
    let (c, err) = simulate_into(&out);
    assert_eq!(c, Some(1), "{err}");
    assert!(err.contains("thesis.tex"), "{err}");
    assert!(out.join("thesis.tex").is_file());
    // A manifest of another tool is not ours either.
    std::fs::remove_file(out.join("thesis.tex")).unwrap();
    std::fs::write(
        out.join("flatwalk-run.json"),
        r#"{"tool": "other", "files": ["simulate.csv"]}"#,
    )
    .unwrap();
    let (c, err) = simulate_into(&out);
    assert_eq!(c, Some(1), "{err}");
    assert!(err.contains("not a flatwalk output folder"), "{err}");
    assert_eq!(
        std::fs::read_to_string(out.join("simulate.csv")).unwrap(),
        "old"
    );
}

#[cfg(unix)]
#[test]
fn output_files_are_readable_by_others() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("d");
    let (c, err) = simulate_into(&out);
    assert_eq!(c, Some(0), "{err}");
    let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o044;
    assert_eq!(mode(&out), 0o044, "the folder");
    for e in std::fs::read_dir(&out).unwrap() {
        let p = e.unwrap().path();
        assert_eq!(mode(&p), 0o044, "{}", p.display());
    }
}

fn fixture() -> serde_json::Value {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cycles/tests/integration/fixtures/biped2_stage4.json");
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn write_stage(dir: &Path, doc: &serde_json::Value) -> PathBuf {
    let p = dir.join("stage4.json");
    std::fs::write(&p, serde_json::to_string(doc).unwrap()).unwrap();
    p
}

#[test]
fn an_edited_stage_file_meets_the_configs_caps() {
    let dir = tempfile::tempdir().unwrap();
    let mut doc = fixture();
    doc["settings"]["basis"]["fourier_terms"] = 1_000_000.into();
    let stage = write_stage(dir.path(), &doc);
    for args in [
        vec!["stability", "--controller", "open-loop"],
        vec!["stability", "--controller", "flat-tracking"],
    ] {
        let (c, err) = bounded(
            flatwalk().args(&args[..1]).arg(&stage).args(&args[1..]),
            Duration::from_secs(20),
        );
        assert_eq!(c, Some(1), "{err}");
        assert!(err.contains("basis.fourier_terms"), "{err}");
        assert!(err.contains("at most 60"), "{err}");
    }
    let (c, err) = bounded(
        flatwalk()
            .arg("simulate")
            .arg(&stage)
            .args(["--steps", "1"]),
        Duration::from_secs(20),
    );
    assert_eq!(c, Some(1), "{err}");
    assert!(err.contains("basis.fourier_terms"), "{err}");
}

#[test]
fn a_stage_files_model_parameters_meet_the_models_rules() {
    let dir = tempfile::tempdir().unwrap();
    for eps in [0.5, -0.1] {
        let mut doc = fixture();
        doc["model_parameters"]["eps"] = eps.into();
        let stage = write_stage(dir.path(), &doc);
        let (c, err) = run(flatwalk()
            .arg("stability")
            .arg(&stage)
            .args(["--controller", "open-loop"]));
        assert_eq!(c, Some(1), "eps = {eps}: {err}");
        assert!(err.contains("model_parameters"), "{err}");
        assert!(err.contains("eps"), "{err}");
        let (c, err) = run(flatwalk()
            .arg("simulate")
            .arg(&stage)
            .args(["--steps", "1"]));
        assert_eq!(c, Some(1), "eps = {eps}: {err}");
    }
    let mut doc = fixture();
    doc["model_parameters"]["epsilon"] = 0.07.into();
    let stage = write_stage(dir.path(), &doc);
    let (c, err) = run(flatwalk()
        .arg("stability")
        .arg(&stage)
        .args(["--controller", "open-loop"]));
    assert_eq!(c, Some(1), "{err}");
    assert!(err.contains("no parameter `epsilon`"), "{err}");
}

#[cfg(unix)]
#[test]
fn a_fifo_is_refused_not_waited_on() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("m.model");
    let ok = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(ok.success());
    let (c, err) = bounded(flatwalk().arg("derive").arg(&fifo), Duration::from_secs(10));
    assert_eq!(c, Some(1), "{err}");
    assert!(err.contains("not a regular file"), "{err}");
    let (c, err) = bounded(
        flatwalk().args(["plan", "--config"]).arg(&fifo),
        Duration::from_secs(10),
    );
    assert_eq!(c, Some(1), "{err}");
    assert!(err.contains("not a regular file"), "{err}");
}

#[test]
fn a_non_finite_guess_is_named_as_such() {
    let (c, err) = run(flatwalk().args([
        "limit-cycle",
        "simplest_walker",
        "--guess",
        "0.2,nan,-0.2,0.01",
    ]));
    assert_eq!(c, Some(1), "{err}");
    assert!(err.contains("must be finite"), "{err}");
    assert!(err.contains("q2"), "{err}");
}
