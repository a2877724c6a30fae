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

fn config(dir: &Path, text: &str) -> PathBuf {
    let p = dir.join("c.toml");
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn errors_name_the_file_the_key_and_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p");
    // A model that cannot walk says so (not a step-length setting).
    let (c, err) = run(flatwalk()
        .args(["plan", "--model", "models/acrobot.model", "--out"])
        .arg(&out));
    assert_eq!(c, Some(1), "{err}");
    assert!(
        err.contains("no contact point") && err.contains("cannot walk"),
        "{err}"
    );
    // A parameter the file's checks allow but that makes D singular names itself.
    let cfg = config(dir.path(), "[model]\neps = 0\n");
    let (c, err) = run(flatwalk()
        .args(["plan", "--config"])
        .arg(&cfg)
        .arg("--out")
        .arg(&out));
    assert_eq!(c, Some(1), "{err}");
    assert!(err.contains("eps = 0"), "{err}");
    assert!(
        err.contains("singular mass matrix") && err.contains("q2"),
        "{err}"
    );
    // Cross-key checks blame the key the file set, at its line and column.
    let cfg = config(dir.path(), "[constraints]\nperiod_min = 1e308\n");
    let (c, err) = run(flatwalk()
        .args(["plan", "--config"])
        .arg(&cfg)
        .arg("--out")
        .arg(&out));
    assert_eq!(c, Some(1), "{err}");
    assert!(
        err.contains("c.toml:2:14: bad setting `constraints.period_min`"),
        "{err}"
    );
    // An absurd friction coefficient is refused at validation, in both tables.
    for (text, key, col) in [
        (
            "[constraints]\nfriction = 1e308\n",
            "constraints.friction",
            12,
        ),
        (
            "[collocation.constraints]\nfriction = 1e308\n",
            "collocation.constraints.friction",
            12,
        ),
    ] {
        let cfg = config(dir.path(), text);
        let (c, err) = run(flatwalk()
            .args(["plan", "--config"])
            .arg(&cfg)
            .arg("--out")
            .arg(&out));
        assert_eq!(c, Some(1), "{err}");
        assert!(
            err.contains(&format!("c.toml:2:{col}: bad setting `{key}`")),
            "{err}"
        );
    }
    assert!(!out.exists());
    // An --out below a file names the file.
    let (c, err) = run(flatwalk().args(["plan", "--out", "/dev/full/x"]));
    assert_eq!(c, Some(1), "{err}");
    assert!(err.contains("/dev/full is not a folder"), "{err}");
    // Each option's error names that option only.
    let (c, err) = run(flatwalk().args(["limit-cycle", "simplest_walker", "--dt", "5"]));
    assert_eq!(c, Some(1), "{err}");
    assert!(err.contains("--dt 5") && !err.contains("--tol"), "{err}");
}

#[cfg(unix)]
#[test]
fn help_that_cannot_be_written_is_an_error() {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let o = flatwalk().arg("--help").stdout(full).output().unwrap();
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let o = flatwalk().arg("--help").output().unwrap();
    assert_eq!(o.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&o.stdout).contains("Exit codes"));
}

#[test]
fn sweep_merge_errors_name_the_folder_given() {
    let dir = tempfile::tempdir().unwrap();
    let not_a_sweep = dir.path().join("s1");
    std::fs::create_dir(&not_a_sweep).unwrap();
    let (c, err) = run(flatwalk()
        .args(["sweep", "merge"])
        .arg(&not_a_sweep)
        .arg("--out")
        .arg(dir.path().join("bad")));
    assert_eq!(c, Some(1), "{err}");
    assert!(!err.contains(".tmp-"), "{err}");
    assert!(!dir.path().join("bad").exists());
}

#[test]
fn too_many_jobs_are_clamped_with_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let (c, err) = bounded(
        flatwalk()
            .args([
                "sweep",
                "--vary",
                "eps=0.06:0.07:2",
                "--jobs",
                "100000",
                "--no-retry",
            ])
            .args(["--set", "max_iter=12", "--set", "polish_iter=0"])
            .args(["--set", "grid=16", "--set", "verify.factor=10", "--out"])
            .arg(dir.path().join("s")),
        Duration::from_secs(60),
    );
    assert!(matches!(c, Some(0) | Some(3)), "{err}");
    assert!(err.contains("warning: --jobs 100000"), "{err}");
}

#[test]
fn the_fall_message_shows_the_signed_angle_and_its_size() {
    let e = cycles::hybrid::HybridError::Fell {
        t: 0.5,
        angle: -1.572,
    };
    let m = e.to_string();
    assert!(
        m.contains("q1 = -1.572") && m.contains("|q1| = 1.572"),
        "{m}"
    );
}

#[test]
fn a_sweep_into_a_folder_of_a_users_files_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("sweep.csv"), "my own table").unwrap();
    let (c, err) = run(flatwalk()
        .args([
            "sweep",
            "--vary",
            "eps=0.06:0.07:2",
            "--set",
            "max_iter=12",
            "--out",
        ])
        .arg(&out));
    assert_eq!(c, Some(1), "{err}");
    assert!(
        err.contains("is not a sweep folder") && err.contains("sweep.csv"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("sweep.csv")).unwrap(),
        "my own table"
    );
}

/// Unmounts on drop (also when an assertion fails).
struct Mounted(PathBuf);

impl Drop for Mounted {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

#[cfg(target_os = "linux")]
#[test]
fn a_mount_point_is_refused_before_the_work() {
    let dir = tempfile::tempdir().unwrap();
    let m = dir.path().join("m");
    std::fs::create_dir(&m).unwrap();
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "flatwalk-test"])
        .arg(&m)
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !mounted {
        // Needs the right to mount (root, as on the project's machines and CI).
        eprintln!("a_mount_point_is_refused_before_the_work: cannot mount here; not checked");
        return;
    }
    let _guard = Mounted(m.clone());
    let (c, err) = simulate_into(&m);
    assert_eq!(c, Some(1), "{err}");
    assert!(err.contains("is a mount point"), "{err}");
    // Nothing left beside it: no temporary set, no lock.
    let left: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .collect();
    assert_eq!(left, ["m"]);
}
