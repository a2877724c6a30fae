use super::*;
use crate::PlanConfig;
use crate::settings::SettingsError;

/// The error of config `text` (which must fail), as shown for `c.toml`.
fn err(text: &str) -> String {
    match PlanConfig::from_toml(text) {
        Ok(c) => panic!("{text:?} was accepted: {:?}", c.collocation),
        Err(e) => e.in_file("c.toml").to_string(),
    }
}

/// `text` fails naming the setting `path` (as `` `path` ``).
fn names(text: &str, path: &str) {
    let e = err(text);
    assert!(e.contains(&format!("`{path}`")), "{text:?}: {e}");
}

#[test]
fn default_is_valid_and_round_trips_as_nested_tables() {
    let s = CollocationSettings::default();
    s.validate().unwrap();
    let text = toml::to_string(&s).unwrap();
    for table in ["[guess]", "[constraints]", "[solver]", "[verify]"] {
        assert!(text.contains(table), "{table} in {text}");
    }
    assert_eq!(toml::from_str::<CollocationSettings>(&text).unwrap(), s);
    let c = PlanConfig::from_toml("[collocation]\n").unwrap();
    assert_eq!(c.collocation, s);
}

#[test]
fn nested_keys_reach_their_fields() {
    let c = PlanConfig::from_toml(
        "[collocation]\nintervals = 16\nscheme = \"trapezoid\"\n\
         [collocation.guess]\nperiod = 1.5\n\
         [collocation.constraints]\nstep_length = 0.3\nperiod_min = 0.5\nperiod_max = 3.0\n\
         [collocation.solver]\ntol = 1e-8\nmax_iter = 50\nkkt = \"dense\"\n\
         [collocation.verify]\ntol = 1e-6\nfactor = 12\nsim_tol = 1e-4\n",
    )
    .unwrap();
    let s = c.collocation;
    assert_eq!((s.intervals, s.scheme), (16, Scheme::Trapezoid));
    assert_eq!(s.guess.period, Some(1.5));
    assert_eq!(s.constraints.step_length, Some(0.3));
    assert_eq!(
        (s.constraints.period_min, s.constraints.period_max),
        (Some(0.5), Some(3.0))
    );
    assert_eq!((s.solver.tol, s.solver.max_iter), (1e-8, 50));
    assert_eq!(s.solver.kkt, LinearSolverChoice::Dense);
    assert_eq!(
        (s.verify.tol, s.verify.factor, s.verify.sim_tol),
        (1e-6, 12, 1e-4)
    );
    // Dotted keys are the same tables.
    let c = PlanConfig::from_toml("[collocation]\nsolver.max_iter = 7\n").unwrap();
    assert_eq!(c.collocation.solver.max_iter, 7);
}

#[test]
fn unknown_keys_are_errors_at_every_level() {
    for (text, key) in [
        ("[collocation]\nnonsense = 1", "nonsense"),
        ("[collocation.guess]\nt_mid = 1.0", "t_mid"),
        ("[collocation.constraints]\nspeed = 1.0", "speed"),
        ("[collocation.solver]\nmax_iters = 3", "max_iters"),
        ("[collocation.verify]\ndense_factor = 20", "dense_factor"),
        ("[collocation.mesh]\nlevels = 2", "mesh"),
    ] {
        let e = err(text);
        assert!(e.contains(key), "{text:?}: {e}");
    }
}

#[test]
fn old_flat_keys_say_where_they_moved() {
    for (old, new) in COLLOCATION_MOVED {
        let value = match old {
            "hessian" => "\"exact\"",
            "kkt" => "\"auto\"",
            "free_step" | "stance_rate" | "no_scuffing" | "swing_forward" | "print" => "true",
            "max_iter" | "dense_factor" => "20",
            _ => "1e-4",
        };
        let e = err(&format!("[collocation]\n{old} = {value}"));
        assert!(
            e.contains(&format!("`collocation.{old}` is now `{new}`")),
            "{old}: {e}"
        );
        // The caret is under the old key, on line 2.
        assert!(e.starts_with("c.toml:2:1: "), "{old}: {e}");
        // The new place exists: the value is accepted there.
        let (table, leaf) = new.rsplit_once('.').unwrap();
        let c = PlanConfig::from_toml(&format!("[{table}]\n{leaf} = {value}"));
        assert!(c.is_ok(), "{new}: {}", c.unwrap_err());
    }
}

#[test]
fn errors_name_the_dotted_path() {
    let c = "[collocation.constraints]\n";
    names("[collocation]\nintervals = 7", "collocation.intervals");
    names("[collocation]\nintervals = 402", "collocation.intervals");
    names(
        "[collocation.guess]\nperiod = nan",
        "collocation.guess.period",
    );
    // Once reported as `period_max`.
    names(
        &format!("{c}period_min = -1.0"),
        "collocation.constraints.period_min",
    );
    names(
        &format!("{c}period_min = 2.0\nperiod_max = 1.0"),
        "collocation.constraints.period_max",
    );
    names(
        &format!("{c}step_length = inf"),
        "collocation.constraints.step_length",
    );
    names(
        &format!("{c}ydd_margin = 1.0"),
        "collocation.constraints.ydd_margin",
    );
    names(
        &format!("{c}rate_max = 0.0"),
        "collocation.constraints.rate_max",
    );
    names(
        &format!("{c}input_max = -inf"),
        "collocation.constraints.input_max",
    );
    let s = "[collocation.solver]\n";
    names(&format!("{s}tol = -1.0"), "collocation.solver.tol");
    names(&format!("{s}tol = nan"), "collocation.solver.tol");
    names(
        &format!("{s}tol = 1e-3\nacceptable_tol = 1e-4"),
        "collocation.solver.acceptable_tol",
    );
    names(&format!("{s}max_iter = 0"), "collocation.solver.max_iter");
    names(
        &format!("{s}max_iter = 1000000"),
        "collocation.solver.max_iter",
    );
    for t in ["0.0", "-1.0", "nan", "inf", "1e9"] {
        names(&format!("{s}max_time = {t}"), "collocation.solver.max_time");
    }
}

#[test]
fn max_time_reaches_the_solver() {
    let mut s = CollocationSettings::default();
    assert_eq!(s.solver.max_time, crate::settings::DEFAULT_MAX_TIME);
    s.solver.max_time = 0.25;
    let o = crate::collocation::plan::options(&s, false);
    assert_eq!(o.max_wall_time, std::time::Duration::from_millis(250));
    let mut f = crate::PlanSettings::default();
    f.solver.max_time = 1.5;
    let o = crate::plan::solver_options(&f, crate::Stage::Final);
    assert_eq!(o.max_wall_time, std::time::Duration::from_millis(1500));
}

#[test]
fn verification_cannot_be_made_lax() {
    let v = "[collocation.verify]\n";
    for t in ["inf", "1e3", "1e-3", "nan", "0.0"] {
        names(&format!("{v}tol = {t}"), "collocation.verify.tol");
    }
    names(&format!("{v}sim_tol = 1.0"), "collocation.verify.sim_tol");
    names(&format!("{v}factor = 5"), "collocation.verify.factor");
    names(&format!("{v}factor = 100000"), "collocation.verify.factor");
    // The adversarial config: lax solver and verification together.
    let e = err(
        "[collocation.verify]\ntol = inf\n[collocation.solver]\ntol = 1e3\nacceptable_tol = 1e3",
    );
    assert!(
        e.contains("`collocation.solver.tol`") || e.contains("`collocation.verify.tol`"),
        "{e}"
    );
    assert_eq!(MAX_SIM_TOL, 1e-2);
}

#[test]
fn a_validate_error_shows_the_line_and_a_caret_under_the_value() {
    let text = "[collocation]\nintervals = 20\n\n[collocation.solver]\ntol = -1\n";
    let e = PlanConfig::from_toml(text).unwrap_err();
    assert!(matches!(
        e.error,
        SettingsError::Invalid {
            name: "collocation.solver.tol",
            ..
        }
    ));
    let shown = e.in_file("c.toml").to_string();
    let want = "c.toml:5:7: bad setting `collocation.solver.tol`: need 0 < tol ≤ 1e-2, got -1\n  |\n5 | tol = -1\n  |       ^^";
    assert_eq!(shown, want);
}

#[test]
fn a_type_error_shows_the_line_and_a_caret_under_the_value() {
    let text = "[collocation.solver]\nmax_iter = 10\ntol = \"x\"\n";
    let shown = err(text);
    assert!(shown.starts_with("c.toml:3:7: bad config: "), "{shown}");
    assert!(shown.contains("invalid type"), "{shown}");
    assert!(shown.ends_with("3 | tol = \"x\"\n  |       ^^^"), "{shown}");
    // A negative count.
    let shown = err("[collocation]\nintervals = -3\n");
    assert!(shown.starts_with("c.toml:2:13: "), "{shown}");
    assert!(
        shown.ends_with("2 | intervals = -3\n  |             ^^"),
        "{shown}"
    );
}
