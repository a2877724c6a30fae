use super::*;

/// The error of `text` (which must fail), as text.
fn err(text: &str) -> String {
    match PlanSettings::from_toml(text) {
        Ok(s) => panic!("{text:?} was accepted: {s:?}"),
        Err(e) => e.to_string(),
    }
}

/// `text` fails naming the setting `path` (as `` `path` ``).
fn names(text: &str, path: &str) {
    let e = err(text);
    assert!(e.contains(&format!("`{path}`")), "{text:?}: {e}");
}

#[test]
fn default_is_valid_and_round_trips() {
    let s = PlanSettings::default();
    s.validate().unwrap();
    let text = toml::to_string(&s).unwrap();
    assert_eq!(PlanSettings::from_toml(&text).unwrap(), s);
    assert_eq!(PlanSettings::from_toml("").unwrap(), s);
    // A non-default L-BFGS memory round-trips as a table.
    let mut s = PlanSettings::default();
    s.solver.hessian = HessianApprox::LimitedMemory { memory: 6 };
    let text = toml::to_string(&s).unwrap();
    assert_eq!(PlanSettings::from_toml(&text).unwrap(), s);
}

#[test]
fn the_solver_enums_keep_their_config_spellings() {
    let s = PlanSettings::from_toml(
        "[solver]\nhessian = \"exact\"\nbarrier = \"monotone\"\nbarrier_final = \"adaptive\"",
    )
    .unwrap();
    assert_eq!(s.solver.hessian, HessianApprox::Exact);
    assert_eq!(s.solver.barrier, MuStrategy::Monotone);
    assert_eq!(s.solver.barrier_final, MuStrategy::Adaptive);
    let s = PlanSettings::from_toml("[solver]\nhessian = \"lbfgs\"").unwrap();
    assert_eq!(
        s.solver.hessian,
        HessianApprox::LimitedMemory { memory: 20 }
    );
    let s = PlanSettings::from_toml("[solver.hessian.lbfgs]\nmemory = 7").unwrap();
    assert_eq!(s.solver.hessian, HessianApprox::LimitedMemory { memory: 7 });
    let e = err("[solver]\nbarrier = \"fast\"");
    assert!(e.contains("fast"), "{e}");
    let e = err("[solver]\nhessian = \"bfgs\"");
    assert!(e.contains("bfgs") && e.contains("lbfgs"), "{e}");
    names("[solver.hessian.lbfgs]\nmemory = 0", "solver.hessian");
}

#[test]
fn unknown_keys_are_errors_at_every_level() {
    for (text, key) in [
        ("nonsense_key = 3", "nonsense_key"),
        ("[basis]\nterms = 3", "terms"),
        ("[guess]\nperiods = 2.0", "periods"),
        ("[constraints]\nperiod = 2.0", "period"),
        ("[stages]\ngrids = 40", "grids"),
        ("[solver]\nmax_iters = 4", "max_iters"),
        ("[verify]\nverify_tol = 1e-6", "verify_tol"),
        ("[solver.hessian.lbfgs]\nmemory = 7\npairs = 3", "pairs"),
    ] {
        let e = err(text);
        assert!(e.contains(key), "{text:?}: {e}");
    }
}

#[test]
fn old_flat_keys_say_where_they_moved() {
    for (old, new) in MOVED {
        let value = match old {
            "basis" => "\"bspline\"",
            _ => "1",
        };
        let e = err(&format!("{old} = {value}"));
        assert!(e.contains(&format!("`{old}` is now `{new}`")), "{old}: {e}");
        // The new place exists: the leaf is accepted there (or fails on its value only).
        let (table, leaf) = new.split_once('.').unwrap();
        if let Err(e) = PlanSettings::from_toml(&format!("[{table}]\n{leaf} = {value}")) {
            assert!(
                !matches!(e.error, SettingsError::Moved { .. }),
                "{new}: {e}"
            );
            assert!(!e.to_string().contains("unknown field"), "{new}: {e}");
        }
    }
    let e = err("max_iter = 100");
    assert!(e.contains("`max_iter` is now `solver.max_iter`"), "{e}");
    // eps keeps its own (model-parameter) error.
    let e = err("eps = 0.1");
    assert!(e.contains("--set eps="), "{e}");
}

#[test]
fn basis_errors_name_the_field() {
    names("[basis]\nfourier_terms = 61", "basis.fourier_terms");
    names("[basis]\nkind = \"chebyshev\"", "basis.kind");
    for m in [0, 2, MIN_SPLINE_SEGMENTS - 1] {
        let text = format!("[basis]\nkind = \"bspline\"\nspline_segments = {m}");
        let e = PlanSettings::from_toml(&text).unwrap_err().error;
        assert!(
            matches!(
                e,
                SettingsError::Invalid {
                    name: "basis.spline_segments",
                    ..
                }
            ),
            "{e}"
        );
    }
    let s = PlanSettings::from_toml("[basis]\nkind = \"bspline\"\nspline_segments = 14").unwrap();
    assert_eq!(
        (s.basis.kind, s.basis.spline_segments),
        (BasisKind::Bspline, 14)
    );
}

#[test]
fn guess_errors_name_the_field() {
    names("[guess]\nperiod = -1.0", "guess.period");
    names("[guess]\nt_mid = 2.5", "guess.t_mid");
    names("[guess]\nperiod = nan", "guess.period");
    names(
        "[guess]\nq_minus = [0.1, inf, 3.0, 0.0]",
        "guess.q_minus[1]",
    );
    names("[guess]\nq_mid = [0.1, 0.0, nan, 0.0]", "guess.q_mid[2]");
    // 1e-300 is below period_min.
    names("[guess]\nperiod = 1e-300\nt_mid = 1e-301", "guess.period");
}

#[test]
fn constraint_errors_name_the_field() {
    let c = "[constraints]\n";
    // Once reported as `period_max`.
    names(&format!("{c}period_min = -1.0"), "constraints.period_min");
    names(
        &format!("{c}period_min = 2.0\nperiod_max = 1.0"),
        "constraints.period_max",
    );
    names(
        &format!("{c}q1_minus_min = -2.0"),
        "constraints.q1_minus_min",
    );
    names(
        &format!("{c}q1_minus_min = -0.3\nq1_minus_max = -0.4"),
        "constraints.q1_minus_max",
    );
    // A cross-key check blames the key the file set, at its line and column.
    let e = err(&format!("{c}period_min = 1e308"));
    assert!(
        e.starts_with("config:2:14: bad setting `constraints.period_min`"),
        "{e}"
    );
    let e = err(&format!("{c}q1_minus_min = 0.0"));
    assert!(
        e.starts_with("config:2:16: bad setting `constraints.q1_minus_min`"),
        "{e}"
    );
    let e = err(&format!("{c}q1_minus_max = -2.0"));
    assert!(
        e.starts_with("config:2:16: bad setting `constraints.q1_minus_max`"),
        "{e}"
    );
    names(
        &format!("{c}q1_minus_fixed = 0.0"),
        "constraints.q1_minus_fixed",
    );
    names(&format!("{c}speed = inf"), "constraints.speed");
    names(&format!("{c}speed = -1.0"), "constraints.speed");
    names(&format!("{c}ydd_margin = 1.0"), "constraints.ydd_margin");
    names(&format!("{c}q1_mid_max = 0.0"), "constraints.q1_mid_max");
    names(&format!("{c}friction = 0.0"), "constraints.friction");
    names(&format!("{c}pass_margin = -0.1"), "constraints.pass_margin");
    names(
        &format!("{c}coefficient_max = 0.0"),
        "constraints.coefficient_max",
    );
    // Once reported as `coefficient_max`.
    names(&format!("{c}rate_max = -1.0"), "constraints.rate_max");
}

#[test]
fn stage_errors_name_the_field() {
    names("[stages]\ngrid = 2000", "stages.grid");
    names("[stages]\ngrid = 41", "stages.grid");
    names("[stages]\nobjective_scale = 0.0", "stages.objective_scale");
    // Each relaxed solve is a whole solve: the count is bounded.
    names(
        "[stages]\nswing_homotopy = 1000000",
        "stages.swing_homotopy",
    );
    names("[stages]\ncontact_homotopy = 51", "stages.contact_homotopy");
    PlanSettings::from_toml("[stages]\nswing_homotopy = 50").unwrap();
    names("[stages]\nobjective = \"speed\"", "stages.objective");
}

#[test]
fn solver_errors_name_the_field() {
    let s = "[solver]\n";
    // Once reported as `max_iter`.
    names(&format!("{s}tol = 0.0"), "solver.tol");
    names(&format!("{s}tol = nan"), "solver.tol");
    names(&format!("{s}max_iter = 0"), "solver.max_iter");
    names(&format!("{s}polish_iter = 100000"), "solver.polish_iter");
    names(
        &format!("{s}tol = 1e-3\nacceptable_tol = 1e-4"),
        "solver.acceptable_tol",
    );
    // Out of range for usize: serde's error, naming the key.
    let e = err(&format!("{s}max_iter = 18446744073709551615"));
    assert!(e.contains("max_iter"), "{e}");
    names(&format!("{s}max_iter = 1000000"), "solver.max_iter");
    for t in ["0.0", "-1.0", "nan", "inf", "1e9"] {
        names(&format!("{s}max_time = {t}"), "solver.max_time");
    }
    let ok = PlanSettings::from_toml(&format!("{s}max_time = 0.5")).unwrap();
    assert_eq!(ok.solver.max_time, 0.5);
    assert_eq!(PlanSettings::default().solver.max_time, DEFAULT_MAX_TIME);
    assert_eq!(wall_time(2.5), std::time::Duration::from_millis(2500));
    assert_eq!(
        wall_time(f64::NAN),
        std::time::Duration::from_secs(DEFAULT_MAX_TIME as u64)
    );
}

#[test]
fn verify_checks_cannot_be_made_lax() {
    // The adversarial config that once printed "feasible (verified)" on
    // a stage violating its own rows.
    let e = err("[verify]\ntol = inf\n[solver]\ntol = 1e3\nacceptable_tol = 1e3");
    assert!(
        e.contains("`verify.tol`") || e.contains("`solver.tol`"),
        "{e}"
    );
    names("[verify]\ntol = 1e-2", "verify.tol");
    names("[verify]\ntol = nan", "verify.tol");
    names("[verify]\nfactor = 100000", "verify.factor");
    names("[verify]\nfactor = 5", "verify.factor");
}

#[test]
fn non_finite_numbers_are_named_as_such() {
    for (text, name) in [
        ("[guess]\nperiod = nan", "guess.period"),
        ("[solver]\ntol = nan", "solver.tol"),
        ("[constraints]\nspeed = inf", "constraints.speed"),
        ("[verify]\ntol = nan", "verify.tol"),
        ("[stages]\nobjective_scale = inf", "stages.objective_scale"),
    ] {
        let e = err(text);
        assert!(e.contains(&format!("`{name}`")), "{text}: {e}");
        assert!(e.contains("finite"), "{text}: {e}");
    }
}

#[test]
fn numbers_in_messages_stay_short() {
    use validate::Num;
    assert_eq!(Num(1e-300).to_string(), "1e-300");
    assert_eq!(Num(-1.0).to_string(), "-1");
    assert_eq!(Num(0.25).to_string(), "0.25");
    assert_eq!(Num(0.0).to_string(), "0");
    assert_eq!(Num(1e20).to_string(), "1e20");
    assert_eq!(Num(f64::NAN).to_string(), "NaN");
    let e = err("[guess]\nperiod = 1e-300\nt_mid = 1e-301");
    assert!(e.contains("got 1e-300\n"), "{e}");
}

#[test]
fn flat_settings_resolve_to_the_models_units() {
    // biped2 is nondimensional: τ = ÿ_max = energy unit = 1, nothing moves.
    let d = PlanSettings::default();
    let r = d.for_model(&models::Biped2::default()).unwrap();
    let c = &r.constraints;
    assert!((c.ydd_max.unwrap() - 1.0).abs() < 1e-12, "{c:?}");
    assert!((c.period_max - 3.0).abs() < 1e-9 && (r.guess.period - 2.0).abs() < 1e-9);
    assert!(
        (r.stages.energy_unit.unwrap() - 1.0).abs() < 1e-9,
        "{:?}",
        r.stages
    );
    // biped2_dim in SI: D₁₁ = 2 (I + m l²), ∂V/∂q₁ = −2 m g l sin q₁, so
    // ÿ_max = m g l / (I + m l²) and τ = sqrt((I + m l²) / (m g l)).
    let (m, l, i, g): (f64, f64, f64, f64) = (5.0, 1.0, 0.5, 9.81);
    let ydd = m * g * l / (i + m * l * l);
    let tau = 1.0 / ydd.sqrt();
    let r = d.for_model(&models::Biped2Dim::default()).unwrap();
    let c = &r.constraints;
    assert!((c.ydd_max.unwrap() - ydd).abs() < 1e-9 * ydd, "{c:?}");
    assert!((c.period_max - 3.0 * tau).abs() < 1e-9, "{c:?}");
    assert!((c.period_min - 0.5 * tau).abs() < 1e-9, "{c:?}");
    assert!((c.rate_max - 10.0 / tau).abs() < 1e-9, "{c:?}");
    assert!(
        (r.guess.q_minus[1] + 0.4 / tau).abs() < 1e-9,
        "{:?}",
        r.guess
    );
    assert!((r.guess.q_minus[2] - d.guess.q_minus[2]).abs() == 0.0);
    let torque = 2.0 * m * g * l;
    let unit = r.stages.energy_unit.unwrap();
    assert!((unit - torque * torque * tau).abs() < 1e-9 * unit, "{unit}");
    assert!((r.ydd_limit(1.0) - 0.98 * ydd).abs() < 1e-9);
    // Resolving again changes nothing; a given time scale is used once.
    assert_eq!(r.for_model(&models::Biped2Dim::default()).unwrap(), r);
    let mut abs = d.clone();
    abs.constraints.time_scale = Some(1.0);
    let a = abs.for_model(&models::Biped2Dim::default()).unwrap();
    assert_eq!(a.constraints.period_max, 3.0);
    assert_eq!(a.constraints.time_scale, Some(1.0));
}

#[test]
fn a_zero_or_negative_unit_is_an_error() {
    for (text, name) in [
        ("[constraints]\ntime_scale = 0", "constraints.time_scale"),
        ("[constraints]\nydd_max = -1", "constraints.ydd_max"),
        ("[stages]\nenergy_unit = 0", "stages.energy_unit"),
    ] {
        let e = err(text);
        assert!(e.contains(&format!("`{name}`")), "{text}: {e}");
    }
}
