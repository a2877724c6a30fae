//! `flatwalk sweep` end to end on tiny sweeps (a few solver iterations per
//! stage, so each point takes well under a second of CPU): outputs, resume,
//! shards run as separate processes and merged, and one clear error per bad
//! input.

use std::path::Path;
use std::process::{Command, Output};

/// Settings that make a point cheap: the results are not verified gaits,
/// but they are deterministic, which is what these tests check (and no
/// collocation retry of the unverified points).
const FAST: [&str; 9] = [
    "--no-retry",
    "--set",
    "max_iter=12",
    "--set",
    "polish_iter=0",
    "--set",
    "grid=16",
    "--set",
    "verify.factor=10",
];

fn flatwalk(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_flatwalk"));
    c.args(args);
    c
}

fn sweep(out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["sweep", "--vary", "eps=0.06:0.08:3", "--jobs", "2"];
    args.extend(FAST);
    args.extend(extra);
    args.extend(["--out", out.to_str().unwrap()]);
    flatwalk(&args).output().unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// `sweep.csv` rows without the `time_s` column (the one field that differs between runs).
fn rows(dir: &Path) -> Vec<String> {
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let t = head.iter().position(|h| *h == "time_s").unwrap();
    lines
        .map(|l| {
            l.split(',')
                .enumerate()
                .filter(|(i, _)| *i != t)
                .map(|(_, f)| f)
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect()
}

/// The sweep ran to its end: exit 0 (every point verified or locally
/// infeasible) or 3 (a point ended otherwise; the tiny sweeps here stop
/// their points at a few iterations on purpose).
fn ran(status: &std::process::ExitStatus) -> bool {
    matches!(status.code(), Some(0) | Some(3))
}

#[test]
fn tiny_sweep_writes_rows_points_and_maps_and_resumes() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("s");
    let o = sweep(&out, &[]);
    // Every point stops at the tiny iteration limit: neither verified nor
    // locally infeasible, so the sweep exits 3 (as `plan` does), naming one.
    assert_eq!(o.status.code(), Some(3), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("ended neither verified nor locally infeasible"),
        "{}",
        text(&o.stderr)
    );
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let head = csv.lines().next().unwrap();
    assert!(head.starts_with("eps,status,verified,converged,objective,T,step_length,min_h,back_swing,required_friction,"), "{head}");
    assert!(
        head.ends_with("iterations,time_s,open_loop_rho,tracking_rho,stability_note,start,seed_from,dir,failure,transcription"),
        "{head}"
    );
    let first = rows(&out);
    assert_eq!(first.len(), 3);
    for (k, (r, eps)) in first.iter().zip(["0.06", "0.07", "0.08"]).enumerate() {
        assert!(r.starts_with(&format!("{eps},")), "{r}");
        // Not verified (a few iterations): no stability figures, and why.
        assert!(r.contains(",false,"), "{r}");
        assert!(r.contains(",,,not verified,"), "{r}");
        let dir = out.join(format!("points/{k:04}"));
        assert!(r.contains(&format!("points/{k:04}")), "{r}");
        // The plan's own files, as `flatwalk plan` writes them.
        for f in ["point.json", "stage4.csv", "stage4.json"] {
            assert!(dir.join(f).is_file(), "{}", dir.join(f).display());
        }
        let stage: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("stage4.json")).unwrap())
                .unwrap();
        // eps is a model parameter, not a plan setting.
        assert!(stage["settings"].get("eps").is_none());
        assert_eq!(stage["settings"]["solver"]["max_iter"].as_u64(), Some(12));
    }
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sweep.json")).unwrap()).unwrap();
    assert_eq!(m["complete"], true);
    assert_eq!(m["points_total"], 3);
    assert_eq!(m["spec"]["grid"]["axes"][0]["name"], "eps");
    assert!(out.join("map_lines.svg").is_file() && out.join("map_lines.png").is_file());

    // Rerun: everything is complete, nothing is planned.
    let o = sweep(&out, &[]);
    assert!(ran(&o.status), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains("(0 planned now, 3 complete before)"),
        "{}",
        text(&o.stdout)
    );
    assert_eq!(rows(&out), first);
    // A lost point is planned again, and only it; the result is the same.
    std::fs::remove_dir_all(out.join("points/0002")).unwrap();
    let o = sweep(&out, &[]);
    assert!(
        text(&o.stdout).contains("(1 planned now, 2 complete before)"),
        "{}",
        text(&o.stdout)
    );
    assert_eq!(rows(&out), first);
    // The same folder with other settings is refused.
    let o = sweep(&out, &["--set", "period_max=2.5"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        text(&o.stderr).contains("holds another sweep"),
        "{}",
        text(&o.stderr)
    );
}

#[test]
fn two_shards_as_processes_merge_to_the_unsharded_sweep() {
    let tmp = tempfile::tempdir().unwrap();
    let (all, a, b, merged) = (
        tmp.path().join("all"),
        tmp.path().join("a"),
        tmp.path().join("b"),
        tmp.path().join("merged"),
    );
    let o = sweep(&all, &[]);
    assert!(ran(&o.status), "{}", text(&o.stderr));
    // The two shards run at the same time, as two jobs of an array would.
    let spawn = |dir: &Path, k: &str| {
        let mut args = vec!["sweep", "--vary", "eps=0.06:0.08:3", "--jobs", "1"];
        args.extend(FAST);
        args.extend(["--shard", k, "--out", dir.to_str().unwrap()]);
        flatwalk(&args)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap()
    };
    let (mut pa, mut pb) = (spawn(&a, "1/2"), spawn(&b, "2/2"));
    assert!(ran(&pa.wait().unwrap()) && ran(&pb.wait().unwrap()));
    let (ra, rb) = (rows(&a), rows(&b));
    assert!(
        !ra.is_empty() && !rb.is_empty() && ra.len() + rb.len() == 3,
        "{ra:?} {rb:?}"
    );
    let o = flatwalk(&[
        "sweep",
        "merge",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ])
    .output()
    .unwrap();
    assert!(ran(&o.status), "{}", text(&o.stderr));
    assert_eq!(rows(&merged), rows(&all));
    for k in 0..3 {
        let p = format!("points/{k:04}/stage4.csv");
        assert_eq!(
            std::fs::read(merged.join(&p)).unwrap(),
            std::fs::read(all.join(&p)).unwrap(),
            "{p}"
        );
    }
    // One shard alone is not the whole sweep.
    let o = flatwalk(&[
        "sweep",
        "merge",
        a.to_str().unwrap(),
        "--out",
        tmp.path().join("half").to_str().unwrap(),
    ])
    .output()
    .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(
        text(&o.stderr).contains("merge incomplete"),
        "{}",
        text(&o.stderr)
    );
    // A failed merge leaves nothing behind.
    assert!(!tmp.path().join("half").exists());
    let leftovers: Vec<_> = std::fs::read_dir(tmp.path())
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.contains(".tmp-"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn merge_and_sweep_take_the_output_folders_lock() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, merged) = (tmp.path().join("a"), tmp.path().join("merged"));
    let mut args = vec!["sweep", "--vary", "eps=0.07:0.07:1"];
    args.extend(FAST);
    args.extend(["--set", "max_iter=1", "--out", a.to_str().unwrap()]);
    let o = flatwalk(&args).output().unwrap();
    assert!(ran(&o.status), "{}", text(&o.stderr));
    let merge = || {
        flatwalk(&[
            "sweep",
            "merge",
            a.to_str().unwrap(),
            "--out",
            merged.to_str().unwrap(),
        ])
        .output()
        .unwrap()
    };
    // As a running `plan --out …/merged` (or another merge) holds it.
    let lock = std::fs::File::create(tmp.path().join(".merged.lock")).unwrap();
    lock.try_lock().unwrap();
    one_error(&merge(), "another flatwalk run is writing this folder");
    assert!(!merged.exists());
    // A sweep into a locked folder is refused the same way, before any point.
    let lock_a = std::fs::File::create(tmp.path().join(".a.lock")).unwrap();
    lock_a.try_lock().unwrap();
    one_error(
        &flatwalk(&args).output().unwrap(),
        "another flatwalk run is writing this folder",
    );
    drop(lock_a);
    drop(lock);
    // Unlocked: the merge is written as one set (with the run manifest).
    let o = merge();
    assert!(ran(&o.status), "{}", text(&o.stderr));
    assert_eq!(rows(&merged), rows(&a));
    assert!(merged.join("flatwalk-run.json").is_file());
    // Merging again replaces it; merging into one of its inputs is refused.
    assert!(merge().status.success());
    assert_eq!(rows(&merged), rows(&a));
    let o = flatwalk(&[
        "sweep",
        "merge",
        a.to_str().unwrap(),
        "--out",
        a.to_str().unwrap(),
    ])
    .output()
    .unwrap();
    one_error(&o, "is one of the folders being merged");
}

/// Exit code 1 and one line naming the problem.
fn one_error(o: &Output, needle: &str) {
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains(needle), "expected `{needle}` in: {err}");
}

#[test]
fn bad_inputs_are_one_clear_error_each() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    let o = out.to_str().unwrap();
    for (args, needle) in [
        (
            vec!["--vary", "epsilon=0.05:0.1:2"],
            "unknown NAME `epsilon`",
        ),
        (vec!["--vary", "eps=0.07:0.07:3"], "empty range"),
        (vec!["--vary", "eps=0.05:0.1:0"], "COUNT is 0"),
        (vec!["--vary", "eps=0.05:0.1"], "START:STOP:COUNT"),
        (
            vec!["--vary", "eps=0.05:0.1:2", "--shard", "3/2"],
            "shard out of range",
        ),
        (
            vec!["--vary", "eps=0.05:0.1:2", "--set", "nope=1"],
            "unknown NAME `nope`",
        ),
        // Model parameters are checked by the model's own rules, as `plan`
        // checks them: a fixed one (leg mass 1/2 − eps < 0) …
        (
            vec!["--vary", "q1_minus_fixed=-0.2:-0.1:2", "--set", "eps=0.6"],
            "--set: with eps = 0.6: biped2.model:21:26: mass = ",
        ),
        // … and a varied one, naming the first bad point (g = 1/(1 − 2 eps)).
        (
            vec!["--vary", "eps=0.3:0.6:4"],
            "point 2 (eps = 0.5): with eps = 0.5: biped2.model:13:9: `g` = inf",
        ),
        (
            vec!["--vary", "eps=0.05:0.1:2", "--chain", "q1_minus_fixed"],
            "--chain `q1_minus_fixed`: not a varied name; the axes are `eps`",
        ),
        (vec![], "nothing to sweep"),
        // A leaf name in two tables, and a key of the old flat layout.
        (
            vec!["--vary", "tol=1e-6:1e-5:2"],
            "ambiguous NAME `tol`: it is `solver.tol` and `verify.tol`",
        ),
        (
            vec!["--vary", "eps=0.05:0.1:2", "--set", "verify_tol=1e-6"],
            "`verify_tol` is now `verify.tol`",
        ),
    ] {
        let mut a = vec!["sweep"];
        a.extend(args);
        a.extend(["--out", o]);
        one_error(&flatwalk(&a).output().unwrap(), needle);
        assert!(!out.exists(), "{needle}: nothing may be written");
    }
    // Merging sweeps of different grids.
    let (x, y) = (tmp.path().join("x"), tmp.path().join("y"));
    for (dir, vary) in [(&x, "eps=0.07:0.07:1"), (&y, "eps=0.06:0.06:1")] {
        let mut a = vec!["sweep", "--vary", vary];
        a.extend(FAST);
        a.extend(["--set", "max_iter=1", "--out", dir.to_str().unwrap()]);
        assert!(ran(&flatwalk(&a).output().unwrap().status));
    }
    let m = flatwalk(&[
        "sweep",
        "merge",
        x.to_str().unwrap(),
        y.to_str().unwrap(),
        "--out",
        o,
    ])
    .output()
    .unwrap();
    one_error(&m, "different grids");
}

#[cfg(unix)]
#[test]
fn ctrl_c_stops_cleanly_and_a_rerun_resumes() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("s");
    let run = || {
        let mut args = vec!["sweep", "--vary", "eps=0.04:0.1:7", "--jobs", "1"];
        args.extend(FAST);
        args.extend(["--out", out.to_str().unwrap()]);
        flatwalk(&args)
    };
    let child = run()
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Interrupt once the first point is in place.
    let t0 = std::time::Instant::now();
    while !out.join("points/0001/point.json").exists()
        && !out.join("points/0002/point.json").exists()
    {
        assert!(t0.elapsed().as_secs() < 60, "no point finished");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let pid = child.id().to_string();
    assert!(
        Command::new("kill")
            .args(["-INT", &pid])
            .status()
            .unwrap()
            .success()
    );
    let o = child.wait_with_output().unwrap();
    let err = text(&o.stderr);
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sweep.json")).unwrap()).unwrap();
    let done = rows(&out).len();
    // Stopped early (the other points take far longer than the signal):
    // a clear message, exit 1, what was done is kept and listed.
    assert_eq!(m["complete"], false, "{err}");
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("rerun the same command to resume"), "{err}");
    assert!((1..7).contains(&done), "{done}: {err}");
    // No temporary folders are left, every point folder is complete.
    for e in std::fs::read_dir(out.join("points")).unwrap() {
        let p = e.unwrap().path();
        assert!(p.join("point.json").is_file(), "{}", p.display());
    }
    let o = run().output().unwrap();
    assert!(ran(&o.status), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains(&format!(
            "({} planned now, {done} complete before)",
            7 - done
        )),
        "{}",
        text(&o.stdout)
    );
    assert_eq!(rows(&out).len(), 7);
}

#[test]
fn a_model_file_works_like_the_embedded_model() {
    let tmp = tempfile::tempdir().unwrap();
    let model = concat!(env!("CARGO_MANIFEST_DIR"), "/models/biped2.model");
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    for (dir, extra) in [(&a, vec!["--model", model]), (&b, vec![])] {
        let mut args = vec!["sweep", "--vary", "eps=0.07:0.08:2"];
        args.extend(FAST);
        args.extend(["--set", "max_iter=2"]);
        args.extend(extra);
        args.extend(["--out", dir.to_str().unwrap()]);
        let o = flatwalk(&args).output().unwrap();
        assert!(ran(&o.status), "{}", text(&o.stderr));
    }
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("sweep.json")).unwrap()).unwrap();
    assert_eq!(m["spec"]["model"], "biped2");
    // Same grid and statuses; the numbers agree to rounding (interpreted
    // and compiled evaluation differ in operation order).
    let (ra, rb) = (rows(&a), rows(&b));
    assert_eq!(ra.len(), 2);
    for (x, y) in ra.iter().zip(&rb) {
        let (x, y): (Vec<&str>, Vec<&str>) = (x.split(',').collect(), y.split(',').collect());
        assert_eq!(x[..3], y[..3]);
    }
}

/// A column of `sweep.csv` by name (the csv crate's quoting honoured).
fn column(dir: &Path, name: &str) -> Vec<String> {
    let mut r = csv::Reader::from_path(dir.join("sweep.csv")).unwrap();
    let i = r.headers().unwrap().iter().position(|h| h == name).unwrap();
    r.records().map(|rec| rec.unwrap()[i].to_string()).collect()
}

/// The one whole plan of these tests (≈ 5 s): a verified point has its
/// Floquet figures in its row and its `stage4.json`, equal to what
/// `flatwalk stability` finds for the same gait.
#[test]
fn a_verified_point_has_the_stability_of_flatwalk_stability() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("v");
    let o = flatwalk(&[
        "sweep",
        "--vary",
        "eps=0.07:0.07:1",
        "--set",
        "grid=40",
        "--set",
        "verify.factor=10",
        "--out",
        out.to_str().unwrap(),
    ])
    .output()
    .unwrap();
    assert!(ran(&o.status), "{}", text(&o.stderr));
    assert_eq!(column(&out, "verified"), ["true"]);
    assert_eq!(column(&out, "stability_note"), [""]);
    let stage = out.join("points/0000/stage4.json");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&stage).unwrap()).unwrap();
    assert_eq!(doc["model_parameters"]["eps"], 0.07);
    // Only the point's gait (the final stage) is searched for a cycle; the
    // intermediate stages are continuation steps.
    let s3: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("points/0000/stage3.json")).unwrap(),
    )
    .unwrap();
    assert!(s3.get("floquet_open_loop").is_none(), "{s3}");
    for (col, controller, key) in [
        ("open_loop_rho", "open-loop", "floquet_open_loop"),
        ("tracking_rho", "flat-tracking", "floquet_tracking"),
    ] {
        let rho: f64 = column(&out, col)[0].parse().unwrap();
        let o = flatwalk(&[
            "stability",
            stage.to_str().unwrap(),
            "--controller",
            controller,
            "--format",
            "json",
        ])
        .output()
        .unwrap();
        assert!(ran(&o.status), "{}", text(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let expected = v["spectral_radius"].as_f64().unwrap();
        assert!((rho - expected).abs() < 1e-8, "{col}: {rho} vs {expected}");
        // The stage file's multipliers ({re, im}, largest first) are the command's.
        let mu = doc[key].as_array().unwrap();
        assert_eq!(mu.len(), v["multipliers"].as_array().unwrap().len());
        for (z, w) in mu.iter().zip(v["multipliers"].as_array().unwrap()) {
            assert!((z["re"].as_f64().unwrap() - w[0].as_f64().unwrap()).abs() < 1e-8);
            assert!((z["im"].as_f64().unwrap() - w[1].as_f64().unwrap()).abs() < 1e-8);
        }
    }
    // The default gait: unstable open loop, stable under flat tracking.
    let (ol, tr): (f64, f64) = (
        column(&out, "open_loop_rho")[0].parse().unwrap(),
        column(&out, "tracking_rho")[0].parse().unwrap(),
    );
    assert!(ol > 1.0 && tr < 1.0, "{ol} {tr}");
}

/// A model that is not flat is swept by collocation: three points of the
/// compass gait over the hip mass, each verified (the second and third warm
/// from a neighbour), each point's `stage1.json` a gait file that
/// `flatwalk stability` reads to the row's figure; a flat plan setting as
/// an axis is refused.
#[test]
fn a_model_that_is_not_flat_is_swept_by_collocation() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("c");
    let model = concat!(env!("CARGO_MANIFEST_DIR"), "/models/compass.model");
    let o = flatwalk(&[
        "sweep",
        "--model",
        model,
        "--vary",
        "mh=8:12:3",
        "--out",
        out.to_str().unwrap(),
    ])
    .output()
    .unwrap();
    assert!(
        o.status.success(),
        "{}\n{}",
        text(&o.stdout),
        text(&o.stderr)
    );
    assert!(text(&o.stdout).contains("model compass (collocation)"));
    assert_eq!(column(&out, "verified"), ["true", "true", "true"]);
    assert!(
        column(&out, "start").iter().any(|s| s == "warm"),
        "{:?}",
        column(&out, "start")
    );
    let rho: f64 = column(&out, "open_loop_rho")[1].parse().unwrap();
    let stage = out.join("points/0001/stage1.json");
    let o = flatwalk(&[
        "stability",
        stage.to_str().unwrap(),
        "--controller",
        "open-loop",
        "--format",
        "json",
    ])
    .output()
    .unwrap();
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["parameters"]["mh"], 10.0);
    assert!((v["spectral_radius"].as_f64().unwrap() - rho).abs() < 1e-8);
    let o = flatwalk(&[
        "sweep",
        "--model",
        model,
        "--vary",
        "grid=10:20:2",
        "--out",
        tmp.path().join("x").to_str().unwrap(),
    ])
    .output()
    .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(
        text(&o.stderr).contains("a collocation sweep varies model parameters"),
        "{}",
        text(&o.stderr)
    );
}

/// The three-coordinate flat design is swept as `plan` plans it: collocation, then
/// the flat stage from that gait. mt = 11 is a point where the first spline basis
/// diverges from its verified seed and the next one verifies.
#[test]
fn a_vector_flat_model_is_swept_by_its_flat_output() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("v");
    let o = flatwalk(&[
        "sweep",
        "--model",
        "torso_counterweight",
        "--vary",
        "mt=11:11:1",
        "--out",
        out.to_str().unwrap(),
    ])
    .output()
    .unwrap();
    let (stdout, stderr) = (text(&o.stdout), text(&o.stderr));
    assert!(o.status.success(), "{stdout}\n{stderr}");
    assert!(
        stdout.contains("model torso_counterweight (flat, vector output, seeded by collocation)"),
        "{stdout}"
    );
    assert_eq!(column(&out, "verified"), ["true"]);
    assert_eq!(column(&out, "transcription"), ["flat (vector output)"]);
    let rho: f64 = column(&out, "tracking_rho")[0].parse().unwrap();
    assert!(rho < 1.0, "{rho}");
    // The point's final gait file is the flat stage, and it loads as any gait.
    let stage = out.join("points/0000/stage1.json");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&stage).unwrap()).unwrap();
    assert_eq!(v["transcription"], "flat (vector output)");
    assert_eq!(v["gait"]["stage"], "f1");
    let o = flatwalk(&[
        "stability",
        stage.to_str().unwrap(),
        "--controller",
        "flat-tracking",
    ])
    .output()
    .unwrap();
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("stable"), "{}", text(&o.stdout));
}
