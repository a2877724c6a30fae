//! One-line tests of the simplification rules and the required biped cases.

use crate::expr::{Arena, parse_expr};

/// `simplify(src)` printed.
fn s(src: &str) -> String {
    let mut a = Arena::new();
    let e = parse_expr(src, &mut a).unwrap();
    let c = a.simplify(e);
    a.to_text(c)
}

#[test]
fn fold_numbers() {
    assert_eq!(s("2*3 + 1/2 - 0.5"), "6")
}
#[test]
fn x_minus_x() {
    assert_eq!(s("x - x"), "0")
}
#[test]
fn x_times_x() {
    assert_eq!(s("x*x"), "x^2")
}
#[test]
fn biped_mass() {
    assert_eq!(s("2*(1/2 - eps) + 2*eps"), "1")
}
#[test]
fn biped_gravity_factor() {
    assert_eq!(s("2*(1/2 - eps)*(1/(1 - 2*eps))"), "1")
}
#[test]
fn pythagoras() {
    assert_eq!(s("sin(q1)^2*dq1^2 + cos(q1)^2*dq1^2"), "dq1^2")
}
#[test]
fn reading_order() {
    assert_eq!(s("-cos(q1) + 1"), "1 - cos(q1)")
}
#[test]
fn fold_exact() {
    assert_eq!(s("sin(0) + cos(0) + sqrt(9/4) + ln(1)"), "5/2")
}
#[test]
fn fold_exact_pi() {
    assert_eq!(s("asin(1)"), "pi/2")
}
#[test]
fn tan_def() {
    assert_eq!(s("tan(x)*cos(x)"), "sin(x)")
}
#[test]
fn trig_pi_shift() {
    assert_eq!(s("sin(x + pi) + cos(x - pi/2)"), "0")
}
#[test]
fn trig_pi_value() {
    assert_eq!(s("cos(pi) + sin(pi/2)"), "0")
}
#[test]
fn odd_even() {
    assert_eq!(s("sin(-x) + cos(-x) + sin(x)"), "cos(x)")
}
#[test]
fn odd_even_diff() {
    assert_eq!(s("sin(q1 - q2) + sin(q2 - q1)"), "0")
}
#[test]
fn acos_neg() {
    assert_eq!(s("acos(-x) + acos(x)"), "pi")
}
#[test]
fn trig_of_inverse() {
    assert_eq!(s("sin(asin(y)) + cos(asin(y))^2"), "1 + y - y^2")
}
#[test]
fn sin_atan() {
    assert_eq!(s("sin(atan(y))*sqrt(1 + y^2)"), "y")
}
#[test]
fn exp_ln() {
    assert_eq!(s("ln(exp(x)) + exp(ln(y))"), "x + y")
}
#[test]
fn sqrt_power() {
    assert_eq!(s("sqrt(1 - x^2)^3"), "sqrt(1 - x^2) - x^2*sqrt(1 - x^2)")
}
#[test]
fn sqrt_power_neg() {
    assert_eq!(s("x*sqrt(1 - x^2)^(-2)"), "x/(1 - x^2)")
}
#[test]
fn power_power() {
    assert_eq!(s("(x^(1/3))^3"), "x")
}
#[test]
fn half_power_is_sqrt() {
    assert_eq!(s("x^(1/2)"), "sqrt(x)")
}
#[test]
fn cancel_factor() {
    assert_eq!(s("(x^2 - y^2)/(x - y)"), "x + y")
}
#[test]
fn laurent() {
    assert_eq!(s("(y - asin(ydd))/eps"), "y/eps - asin(ydd)/eps")
}
#[test]
fn common_denominator() {
    assert_eq!(s("1/(1 - eps) - eps/(1 - eps)"), "1")
}
#[test]
fn nested_fraction() {
    assert_eq!(s("1/(1/(1 - 2*eps))"), "1 - 2*eps")
}

#[test]
fn angle_sum() {
    assert_eq!(s("sin(q1)*sin(q1 + q2) + cos(q1)*cos(q1 + q2)"), "cos(q2)")
}
#[test]
fn angle_sum_sin() {
    assert_eq!(
        s("2*eps*(sin(a)*cos(b) - cos(a)*sin(b))"),
        "2*eps*sin(a - b)"
    )
}
#[test]
fn angle_sum_keeps_derivative_shape() {
    assert_eq!(s("-sin(q1)*cos(q2) - cos(q1)*sin(q2)"), "-sin(q1 + q2)")
}

#[test]
fn idempotent_and_hash_consed() {
    let mut a = Arena::new();
    let e = parse_expr("(a + b)^2/(1 - eps) - sin(q)^3", &mut a).unwrap();
    let c = a.simplify(e);
    let cc = a.simplify(c);
    assert_eq!(c, cc);
    let t = a.to_text(c);
    let back = parse_expr(&t, &mut a).unwrap();
    assert_eq!(a.simplify(back), c, "{t}");
}

#[test]
fn every_rule_is_named_and_tested() {
    let names: Vec<&str> = super::rules::FUNC_RULES.iter().map(|r| r.name).collect();
    let src = include_str!("tests.rs");
    for n in names
        .iter()
        .chain(super::rules::POWER_RULES.iter().map(|r| &r.name))
    {
        assert!(
            src.contains(&format!("fn {}()", n.replace('-', "_"))),
            "rule {n} has no test"
        );
    }
}

#[test]
fn division_by_zero_is_nan() {
    assert_eq!(s("x/(x - x) + 1"), "(0/0)");
    assert_eq!(s("0*(1/0)"), "(0/0)");
    assert_eq!(s("sin(0^(-1))"), "(0/0)");
}

#[test]
fn powers_of_factors_stay_factored() {
    assert_eq!(s("x/(2 + t^2)^2"), "x/(2 + t^2)^2");
    assert_eq!(s("1/((1 - eps)*(1 - eps))"), "1/(1 - eps)^2");
}

#[test]
fn pythagoras_negative_powers() {
    assert_eq!(s("1/sin(x)^2"), "1/(1 - cos(x)^2)");
    assert_eq!(s("(a + sin(x)^2*b)/sin(x)^2 - a/sin(x)^2"), "b");
}

#[test]
fn sqrt_absorb() {
    assert_eq!(s("x/sqrt(x) - sqrt(x)"), "0");
    assert_eq!(s("(1 - y^2)/sqrt(1 - y^2)"), "sqrt(1 - y^2)");
    assert_eq!(s("(a + sqrt(x)^2*b)/sqrt(x) - a/sqrt(x)"), "b*sqrt(x)");
    assert_eq!(s("y3/sqrt(1 - y2^2)"), "y3/sqrt(1 - y2^2)");
}

#[test]
fn pi_reads_last() {
    assert_eq!(s("q1 + q2 - pi"), "q1 + q2 - pi");
    assert_eq!(s("2*pi - q2"), "2*pi - q2");
}
