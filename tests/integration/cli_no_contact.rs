//! A model without `contact` (models/acrobot.model) derives, but the commands that need
//! impacts refuse it with a clear error instead of simulating a "walker" that cannot land.

use std::process::Command;

fn flatwalk(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_flatwalk"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

#[test]
fn acrobot_derives_but_does_not_walk() {
    let d = flatwalk(&["derive", "models/acrobot.model"]);
    assert!(d.status.success());
    let text = String::from_utf8_lossy(&d.stdout);
    assert!(text.contains("h_damping"), "{text}");
    assert!(!text.contains("Impact"), "{text}");
    assert!(!String::from_utf8_lossy(&d.stderr).contains("not flat"));
    for cmd in ["limit-cycle", "simulate"] {
        let o = flatwalk(&[cmd, "models/acrobot.model"]);
        assert!(!o.status.success(), "{cmd}");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(
            e.contains("model `acrobot` has no `contact`")
                && e.contains("needs a model that walks"),
            "{cmd}: {e}"
        );
    }
}
