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
    let csv = std::fs::read_to_string(out.join("stage1.csv")).unwrap();
    assert!(
        csv.starts_with("t,q1,q2,dq1,dq2,ddq1,ddq2,u,"),
        "{}",
        &csv[..80]
    );
    // The collocation gait is animated with the model's stick figure, and the
    // run's manifest lists the animation.
    assert!(stdout.contains("animation: "), "{stdout}");
    let gif = std::fs::read(out.join("walk.gif")).unwrap();
    assert_eq!(&gif[..6], b"GIF89a");
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("flatwalk-run.json")).unwrap())
            .unwrap();
    let files = manifest["files"].as_array().unwrap();
    assert!(files.iter().any(|f| f == "walk.gif"), "{manifest}");
}

/// plan → stability (open loop, joint tracking) → simulate on a model that is
/// not flat, through the gait file alone; a changed model file, a flat
/// controller on a collocation gait and a schema-1 collocation file are one
/// clear error each.
#[test]
fn a_collocation_gait_goes_through_stability_and_simulate() {
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("walker.model");
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models/compass.model"),
    )
    .unwrap();
    std::fs::write(&model, &text).unwrap();
    let out = dir.path().join("out");
    let (m, o) = (model.to_str().unwrap(), out.to_str().unwrap());
    let (code, stdout, stderr) = flatwalk(&["plan", "--model", m, "--out", o]);
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    // The plan prints both controllers' multipliers of the verified stages.
    assert!(stdout.contains("stage c1: open loop"), "{stdout}");
    assert!(stdout.contains("joint tracking"), "{stdout}");
    let gait = out.join("stage1.json");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&gait).unwrap()).unwrap();
    assert_eq!(doc["schema"], 2);
    assert_eq!(doc["gait"]["trajectory"]["kind"], "collocation");
    assert_eq!(doc["gait"]["model"]["source"]["path"], m);
    assert_eq!(doc["gait"]["verified"], true);
    assert!(
        doc["floquet_open_loop"].is_array(),
        "{}",
        doc["floquet_note"]
    );
    let g = gait.to_str().unwrap();
    let radius = |controller: &str| -> f64 {
        let (code, stdout, stderr) = flatwalk(&[
            "stability",
            g,
            "--controller",
            controller,
            "--format",
            "json",
        ]);
        assert_eq!(code, 0, "{controller}: {stdout}\n{stderr}");
        assert!(stderr.contains("collocation; verified"), "{stderr}");
        let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
        assert_eq!(v["status"], "converged", "{v}");
        v["spectral_radius"].as_f64().unwrap()
    };
    // The same open-loop radius as the plan wrote.
    let ol = doc["floquet_open_loop"][0].clone();
    let want = ol["re"].as_f64().unwrap().hypot(ol["im"].as_f64().unwrap());
    assert!((radius("open-loop") - want).abs() < 1e-6 * want);
    assert!(radius("joint-tracking").is_finite());
    let (code, stdout, stderr) = flatwalk(&["simulate", g, "--steps", "2"]);
    assert!(code == 0 || code == 3, "{stdout}\n{stderr}");
    assert!(stdout.contains("controller OpenLoop"), "{stdout}");
    let (code, _, e) = flatwalk(&["stability", g, "--controller", "flat-tracking"]);
    assert_eq!(code, 1);
    assert!(e.contains("joint-tracking"), "{e}");
    // A schema-1 collocation file (no `gait`): named as such.
    let old = dir.path().join("old.json");
    std::fs::write(&old, r#"{"transcription": "collocation", "stage": 1}"#).unwrap();
    let (code, _, e) = flatwalk(&[
        "stability",
        old.to_str().unwrap(),
        "--controller",
        "open-loop",
    ]);
    assert_eq!(code, 1);
    assert!(
        e.contains("no `gait` object") && e.contains("schema 1"),
        "{e}"
    );
    // The model file changed since: refused, naming it.
    std::fs::write(&model, format!("{text}\n# edited\n")).unwrap();
    let (code, _, e) = flatwalk(&["stability", g, "--controller", "open-loop"]);
    assert_eq!(code, 1);
    assert!(e.contains("changed since this gait was planned"), "{e}");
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

/// The five-link `kneed_biped` through every command, end to end (issue 19): `plan` from
/// defaults ends verified, `stability` finds the virtual-constraint cycle stable, `simulate`
/// walks three steps under it, and a 3-point `sweep` verifies every point. About 2.5 min
/// of plans: outside the default suite, run by `.ci/run` (`cargo test --release --test
/// integration -- --ignored five_link`).
#[test]
#[ignore = "whole five-link plans (≈ 2.5 min): cargo test --release --test integration -- --ignored five_link"]
fn the_five_link_walker_goes_through_plan_stability_simulate_and_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("plan");
    let (code, stdout, stderr) = flatwalk(&[
        "plan",
        "--model",
        "kneed_biped",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    assert!(
        stdout.contains("c1 all rows") && stdout.contains("feasible (verified)"),
        "{stdout}"
    );
    let stage = out.join("stage1.json");
    let stage = stage.to_str().unwrap();
    let (code, stdout, stderr) = flatwalk(&[
        "stability",
        stage,
        "--controller",
        "virtual-constraints",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let rho = v["spectral_radius"].as_f64().unwrap();
    assert!(rho < 1.0, "virtual constraints: {rho}");
    let sim = dir.path().join("sim");
    let (code, stdout, stderr) = flatwalk(&[
        "simulate",
        stage,
        "--steps",
        "3",
        "--controller",
        "virtual-constraints",
        "--out",
        sim.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    let steps: Vec<&str> = stdout
        .lines()
        .filter(|l| l.trim_start().starts_with(['0', '1', '2']))
        .collect();
    assert_eq!(steps.len(), 3, "{stdout}");
    let sw = dir.path().join("sweep");
    let (code, stdout, stderr) = flatwalk(&[
        "sweep",
        "--model",
        "kneed_biped",
        "--vary",
        "mt=19:21:3",
        "--jobs",
        "2",
        "--out",
        sw.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    let csv = std::fs::read_to_string(sw.join("sweep.csv")).unwrap();
    let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = head.iter().position(|h| *h == "verified").unwrap();
    let verified: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(col).unwrap())
        .collect();
    assert_eq!(verified, ["true", "true", "true"], "{csv}");
}

/// Issue 21: the three-coordinate flat design (a torso on counterweighted legs)
/// plans verified by the flat transcription of its vector output, and flat
/// tracking of every component stabilises it.
#[test]
fn the_three_coordinate_flat_design_plans_by_its_flat_output_and_flat_tracking_stabilises_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    let (code, stdout, stderr) = flatwalk(&["plan", "--model", "torso_counterweight", "--out", o]);
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    assert!(
        stdout.contains("transcription: flat, vector output"),
        "{stdout}"
    );
    let row = stdout
        .lines()
        .find(|l| l.starts_with("f1 all rows (flat output)"))
        .unwrap_or_else(|| panic!("{stdout}"));
    assert!(
        row.contains("Solved") && row.contains("feasible (verified)"),
        "{row}"
    );
    // The plan's stability line names flat tracking, inside the unit circle.
    let line = stdout
        .lines()
        .find(|l| l.contains("stage 1: open loop"))
        .unwrap_or_else(|| panic!("{stdout}"));
    let mu: f64 = line
        .split("flat tracking ")
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("{line}"));
    assert!(mu < 1.0, "{line}");
    let gait = out.join("stage1.json");
    let g = gait.to_str().unwrap();
    let (code, stdout, stderr) = flatwalk(&["stability", g, "--controller", "flat-tracking"]);
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    assert!(stdout.contains("stable"), "{stdout}");
    // A push of 10 % of each rate returns to within 1e-3 of the orbit's post-impact
    // state in at most 10 steps, under the default gains.
    let csv = std::fs::read_to_string(out.join("stage1.csv")).unwrap();
    let start: Vec<f64> = csv.lines().nth(1).unwrap().split(',').collect::<Vec<_>>()[1..7]
        .iter()
        .map(|v| v.parse().unwrap())
        .collect();
    for k in 0..3 {
        let push = format!("dq{}={}", k + 1, 0.1 * start[3 + k].abs());
        let sim = dir.path().join(format!("sim{k}"));
        let (code, stdout, stderr) = flatwalk(&[
            "simulate",
            g,
            "--controller",
            "flat-tracking",
            "--steps",
            "10",
            "--perturb",
            &push,
            "--out",
            sim.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{push}: {stdout}\n{stderr}");
        let json = std::fs::read_to_string(sim.join("simulate.json")).unwrap();
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        let steps = v["steps"].as_array().unwrap();
        assert_eq!(steps.len(), 10, "{push}: {stdout}");
        let last: Vec<f64> = steps[9]["post_impact"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let dist = last
            .iter()
            .zip(&start)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            dist < 1e-3,
            "{push}: {dist:e} from the orbit after 10 steps\n{stdout}"
        );
    }
}
