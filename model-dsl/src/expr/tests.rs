//! Unit tests of parsing, printing and the biped cases the derivations need.

use super::{Arena, Id, PrintMode, PrintOptions, Tape, parse_expr, parse_expr_at};

fn simp(a: &mut Arena, s: &str) -> Id {
    let e = parse_expr(s, a).unwrap();
    a.simplify(e)
}

#[test]
fn parse_errors_name_what_was_expected() {
    let mut a = Arena::new();
    let e = parse_expr("2*(x + ", &mut a).unwrap_err();
    assert_eq!(
        (e.offset, e.message.as_str()),
        (7, "expected expression, found end of input")
    );
    let e = parse_expr("foo(x)", &mut a).unwrap_err();
    assert!(
        e.message.starts_with("unknown function `foo`"),
        "{}",
        e.message
    );
    assert_eq!((e.offset, e.len), (0, 3));
    // Only unary minus is in the grammar; exponents keep their sign.
    let e = parse_expr("2 * +x", &mut a).unwrap_err();
    assert_eq!(e.offset, 4);
    assert!(
        e.message
            .starts_with("unary `+` is not part of the grammar"),
        "{}",
        e.message
    );
    assert!(parse_expr("+1", &mut a).is_err());
    assert!(parse_expr("1e+3 - -x", &mut a).is_ok());
    let e = parse_expr("sin(x, y)", &mut a).unwrap_err();
    assert_eq!(e.message, "`sin` takes 1 argument, found 2");
    let e = parse_expr("(x + 1", &mut a).unwrap_err();
    assert!(e.message.starts_with("expected `)`"), "{}", e.message);
    let e = parse_expr("x y", &mut a).unwrap_err();
    assert_eq!(
        (e.offset, e.message.as_str()),
        (2, "expected operator or end of input, found `y`")
    );
    let e = parse_expr("sin + 1", &mut a).unwrap_err();
    assert!(
        e.message.starts_with("expected `(` after function `sin`"),
        "{}",
        e.message
    );
}

#[test]
fn parse_expr_at_stops_before_terminators() {
    let mut a = Arena::new();
    let src = "D = [1 + eps, eps; eps, (eps\n + 0)] # c";
    let (e, end) = parse_expr_at(src, 5, &mut a).unwrap();
    assert_eq!(
        (&src[5..end], a.to_text(e).as_str()),
        ("1 + eps", "1 + eps")
    );
    let at = src.find("(eps").unwrap();
    let (_, end) = parse_expr_at(src, at, &mut a).unwrap();
    assert_eq!(&src[at..end], "(eps\n + 0)");
    let (_, end) = parse_expr_at("x + 1 # note\ny", 0, &mut a).unwrap();
    assert_eq!(end, 5);
    let (_, end) = parse_expr_at("x +\n  1\nz", 0, &mut a).unwrap();
    assert_eq!(end, 7, "a line ending in an operator continues");
    let (_, end) = parse_expr_at("f(x) = sin(q1))", 7, &mut a).unwrap();
    assert_eq!(end, 14, "stops at an unmatched `)`");
}

#[test]
fn precedence_and_associativity() {
    let mut a = Arena::new();
    let p = |a: &mut Arena, s: &str| {
        let e = parse_expr(s, a).unwrap();
        a.eval(e, &|_| Some(2.0)).unwrap()
    };
    assert_eq!(p(&mut a, "2^3^2"), 512.0);
    assert_eq!(p(&mut a, "-x^2"), -4.0);
    assert_eq!(p(&mut a, "x^-1"), 0.5);
    assert_eq!(p(&mut a, "1 - 2 - 3"), -4.0);
    assert_eq!(p(&mut a, "8/2/2"), 2.0);
    assert_eq!(p(&mut a, "2*x^2/4 + 1e-3"), 2.001);
}

#[test]
fn text_printing_is_readable() {
    let mut a = Arena::new();
    let cases = [
        ("1/2 - eps", "1/2 - eps"),
        ("-x/(2*eps)", "-x/(2*eps)"),
        ("(a + b)/(1 - 2*eps)", "(a + b)/(1 - 2*eps)"),
        ("1 + cos(q2)", "1 + cos(q2)"),
        ("x^(1/3)", "x^(1/3)"),
        ("2^x", "2^x"),
        ("x^(-y)", "x^(-y)"),
        ("(-2)^x", "(-2)^x"),
        ("q2 + q10 + q1", "q1 + q2 + q10"),
    ];
    for (src, want) in cases {
        let e = simp(&mut a, src);
        assert_eq!(a.to_text(e), want, "{src}");
    }
}

#[test]
fn latex_printing() {
    let mut a = Arena::new();
    let cases = [
        ("sin(q1)", "\\sin q_1"),
        ("cos(q1 + q2)", "\\cos\\left(q_1 + q_2\\right)"),
        ("eps*dq1^2", "\\dot q_1^{2} \\varepsilon"),
        ("ddq1 + y3 + y2", "\\ddot q_1 + \\ddot y + y^{(3)}"),
        (
            "(1 - 2*eps)/(1 - eps)",
            "\\frac{1 - 2 \\varepsilon}{1 - \\varepsilon}",
        ),
        ("cos(q1)^3", "\\cos^{3} q_1"),
        (
            "y2/sqrt(1 - y2^2)",
            "\\frac{\\ddot y}{\\sqrt{1 - \\ddot y^{2}}}",
        ),
        ("asin(y2)", "\\arcsin \\ddot y"),
        ("y3^2", "{y^{(3)}}^{2}"),
    ];
    for (src, want) in cases {
        let e = simp(&mut a, src);
        assert_eq!(
            a.display(e, PrintOptions::mode(PrintMode::Latex))
                .to_string(),
            want,
            "{src}"
        );
    }
}

#[test]
fn rust_printing_and_tape_code() {
    let mut a = Arena::new();
    let e = simp(&mut a, "sin(q1)^3/2 + 0.5*cos(q1)");
    assert_eq!(
        a.to_rust_expr(e),
        "D::from(0.5) * q1.sin() + D::from(0.5) * q1.cos() - D::from(0.5) * q1.sin() * q1.cos().powi(2)"
    );
    let f = simp(&mut a, "cos(q1)^2");
    let tape = Tape::with_inputs(&a, &[e, f], &["q1"]).unwrap();
    let code = tape.to_rust(&|i, _| format!("q[{i}]"));
    assert!(code.contains("let t1: D = q[0];\n"), "{code}");
    assert_eq!(code.matches("q[0]").count(), 1, "inputs shared: {code}");
    assert_eq!(
        code.matches(".cos()").count(),
        1,
        "cos(q1) computed once: {code}"
    );
    assert!(code.trim_end().ends_with(']'), "{code}");
}

/// The seed's biped in nondimensional form, derived with the engine's
/// calculus: `I = eps`, `m = 1/2 - eps`, `g = 1/(1 - 2 eps)`, unit legs,
/// both leg centres of mass at the hip.
#[test]
fn biped2_euler_lagrange_has_the_seeds_shape() {
    let mut a = Arena::new();
    let t = simp(
        &mut a,
        "(1/2)*2*(1/2 - eps)*((cos(q1)*dq1)^2 + (-sin(q1)*dq1)^2) + (1/2)*eps*dq1^2 + (1/2)*eps*(dq1 + dq2)^2",
    );
    let v = simp(&mut a, "2*(1/2 - eps)*(1/(1 - 2*eps))*cos(q1)");
    let (q, dq) = (["q1", "q2"], ["dq1", "dq2"]);
    let mut d = Vec::new();
    for x in dq {
        let ti = a.diff(t, x);
        for y in dq {
            let dij = a.diff(ti, y);
            d.push(a.to_text(dij));
        }
    }
    assert_eq!(d, ["1", "eps", "eps", "eps"]);
    let g: Vec<Id> = q.iter().map(|x| a.diff(v, x)).collect();
    let g: Vec<String> = g.into_iter().map(|e| a.to_text(e)).collect();
    assert_eq!(g, ["-sin(q1)", "0"]);
    let det = simp(&mut a, "1*eps - eps*eps");
    assert_eq!(a.to_text(det), "eps - eps^2");
    let c = simp(&mut a, "(eps - eps^2)/(eps*(1 - eps))");
    assert_eq!(a.to_text(c), "1");
}

#[test]
fn biped2_impact_system_determinant_is_constant() {
    // Extended mass matrix De (q1, q2, z1, z2) for unit legs, CoMs at the hip
    // plus the contact Jacobian E of the swing foot; the Schur complement
    // E De^-1 E^T (2×2) must have a state-free determinant times cos terms
    // that cancel by Pythagoras. Checked here on its 2×2 block form.
    let mut a = Arena::new();
    let m11 = simp(&mut a, "1 - 2*eps*cos(q2)^2 - 2*eps*sin(q2)^2 + 2*eps");
    assert_eq!(a.to_text(m11), "1");
    let det = simp(
        &mut a,
        "(eps*cos(q1)^2 + eps*sin(q1)^2)*(1 - eps) - (eps*sin(q1)*cos(q1) - eps*cos(q1)*sin(q1))^2",
    );
    assert_eq!(a.to_text(det), "eps - eps^2");
    let inv = simp(
        &mut a,
        "(1 - 2*eps)*cos(q2)/(eps - eps^2) * eps/(1 - 2*eps)",
    );
    assert_eq!(a.to_text(inv), "cos(q2)/(1 - eps)");
}

#[test]
fn hostile_inputs_give_errors_not_crashes() {
    let mut a = Arena::new();
    let deep = format!("{}x{}", "(".repeat(100_000), ")".repeat(100_000));
    let e = parse_expr(&deep, &mut a).unwrap_err();
    assert!(e.message.contains("nested more than"), "{}", e.message);
    let signs = format!("{}x", "-".repeat(100_000));
    assert!(parse_expr(&signs, &mut a).is_err());
    // huge powers stay symbolic instead of exhausting memory or overflowing
    let big = simp(
        &mut a,
        "2^(10^9) + x^2147483647*x^2147483647 + (1 + x)^1000",
    );
    assert!(
        a.to_text(big).contains("2^1000000000"),
        "{}",
        a.to_text(big)
    );
    let t = std::time::Instant::now();
    let e = simp(
        &mut a,
        "sin(x)^1000000 + 1/(1 + x)^1000000 + 1 + sqrt(1 + x)^100000 + (x^(1/3))^999999",
    );
    assert!(a.free_symbols(e).contains("x"));
    let e = simp(
        &mut a,
        "(a+b+c+d+e+f+g+h)^16 + (a+b+c+d+e+f+g+h+i+j)^5*(k+l+m+n+o+p)^5",
    );
    assert!(a.free_symbols(e).contains("h"));
    assert!(
        t.elapsed().as_secs_f64() < 5.0,
        "huge powers took {:?}",
        t.elapsed()
    );
}

#[test]
fn print_options_validate() {
    assert!(PrintOptions::default().validate().is_ok());
    let bad = PrintOptions {
        derivative_bases: vec!["y2".into()],
        ..PrintOptions::default()
    };
    assert!(bad.validate().is_err());
}

#[test]
fn latex_velocities_of_any_coordinate_name() {
    let mut o = PrintOptions::mode(crate::expr::PrintMode::Latex);
    o.coordinates = vec!["th_s".into(), "th1".into(), "q1".into()];
    let mut a = Arena::new();
    let mut sym = |n: &str| {
        let e = a.sym(n);
        a.display(e, o.clone()).to_string()
    };
    assert_eq!(sym("dth_s"), "\\dot \\theta_{s}");
    assert_eq!(sym("ddth1"), "\\ddot \\theta_1");
    assert_eq!(sym("dq1"), "\\dot q_1");
    // Without the coordinate list a `d` prefix is just part of the name.
    o.coordinates.clear();
    let mut a = Arena::new();
    let e = a.sym("dth_s");
    assert_eq!(a.display(e, o).to_string(), "\\mathrm{dth}_{s}");
}
