//! `flatwalk plan --model …` end to end (issue 7): the compass gait by
//! collocation ends verified with CSV columns named after the model; the
//! flat transcription asked of it, an unknown `--set` and `eps` in a config
//! are one clear error each.

use std::process::Command;

fn flatwalk(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_flatwalk"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("runs");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn compass_by_collocation_ends_verified() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let (code, stdout, stderr) = flatwalk(&[
        "plan",
        "--model",
        "models/compass.model",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    assert!(
        stdout.contains("transcription: collocation (not flat"),
        "{stdout}"
    );
    assert!(stdout.contains("feasible (verified)"), "{stdout}");
    let csv = std::fs::read_to_string(out.join("collocation1.csv")).unwrap();
    assert!(
        csv.starts_with("t,q1,q2,dq1,dq2,ddq1,ddq2,u,"),
        "{}",
        &csv[..80]
    );
}

#[test]
fn unplannable_requests_are_one_clear_error() {
    let (code, _, e) = flatwalk(&[
        "plan",
        "--model",
        "models/compass.model",
        "--transcription",
        "flat",
        "--out",
        "/nonexistent/never-written",
    ]);
    assert_eq!(code, 1);
    assert!(
        e.contains("compass") && e.contains("--transcription collocation"),
        "{e}"
    );
    let (code, _, e) = flatwalk(&["plan", "--set", "mh=1", "--out", "/nonexistent/x"]);
    assert_eq!(code, 1);
    assert!(e.contains("biped2") && e.contains("`mh`"), "{e}");
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("eps.toml");
    std::fs::write(&cfg, "eps = 0.1\n").unwrap();
    let (code, _, e) = flatwalk(&[
        "plan",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        "/nonexistent/x",
    ]);
    assert_eq!(code, 1);
    assert!(e.contains("--set eps="), "{e}");
    let (code, _, e) = flatwalk(&["derive", "biped2", "--set", "foo=1"]);
    assert_eq!(code, 1);
    assert!(e.contains("`foo`") && e.contains("eps"), "{e}");
}
