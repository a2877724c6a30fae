//! Axis ranges with "nice" (1-2-5) tick steps, and tick label formatting.

/// Ticks of one axis: the range `[lo, hi]`, the step and the tick values inside the range.
#[derive(Debug, Clone, PartialEq)]
pub struct Ticks {
    /// Lower end of the axis.
    pub lo: f64,
    /// Upper end of the axis.
    pub hi: f64,
    /// Distance between ticks: 1, 2 or 5 times a power of ten.
    pub step: f64,
    /// Tick positions: the multiples of `step` in `[lo, hi]` (at least two).
    pub values: Vec<f64>,
}

/// The 1-2-5 step (1, 2 or 5 times a power of ten) nearest to `span / target` in ratio.
pub fn nice_step(span: f64, target: usize) -> f64 {
    let raw = span.abs() / target.max(1) as f64;
    if !raw.is_finite() || raw <= 0.0 {
        return 1.0;
    }
    let mag = 10f64.powf(raw.log10().floor());
    let dist = |m: f64| (m * mag / raw).ln().abs();
    let m = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .min_by(|a, b| dist(*a).total_cmp(&dist(*b)))
        .unwrap_or(1.0);
    m * mag
}

/// The next smaller 1-2-5 step.
fn smaller_step(step: f64) -> f64 {
    let mag = 10f64.powf((step.log10() + 1e-9).floor());
    let m = (step / mag).round();
    if m >= 5.0 {
        2.0 * mag
    } else if m >= 2.0 {
        mag
    } else {
        0.5 * mag
    }
}

/// Ticks for the axis range `[lo, hi]` with about `target` intervals. The range is kept
/// (an empty or degenerate one is widened around its value; non-finite input gives
/// `[0, 1]`); the ticks are the multiples of a 1-2-5 step inside it, at least two.
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> Ticks {
    let (mut lo, mut hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    if !lo.is_finite() || !hi.is_finite() {
        (lo, hi) = (0.0, 1.0);
    }
    if hi - lo <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
        let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        (lo, hi) = (lo - d, hi + d);
    }
    let mut step = nice_step(hi - lo, target);
    loop {
        let k0 = (lo / step - 1e-6).ceil();
        let k1 = (hi / step + 1e-6).floor();
        if (k1 - k0).is_nan() || k1 - k0 > 1000.0 {
            // Only for absurd spans (overflowing or sub-normal): just the end points.
            return Ticks {
                lo,
                hi,
                step: hi - lo,
                values: vec![lo, hi],
            };
        }
        if k1 > k0 {
            let values = (0..=(k1 - k0) as i64)
                .map(|i| snap((k0 + i as f64) * step, step))
                .collect();
            return Ticks {
                lo,
                hi,
                step,
                values,
            };
        }
        step = smaller_step(step);
    }
}

/// Cleans rounding noise: values within a tiny fraction of the step from zero become 0.
fn snap(v: f64, step: f64) -> f64 {
    if v.abs() < 1e-9 * step { 0.0 } else { v }
}

/// Formats tick value `v` on an axis with the given step and largest |tick|. Plain decimals
/// with as many places as the step needs (`-0.35`, `12`), or `me<exp>` (`1e-3`, `2.5e5`)
/// when the magnitudes are very small or very large.
pub fn format_tick(v: f64, step: f64, max_abs: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v.abs() < 1e-9 * step.abs() {
        return "0".to_string();
    }
    let decimals = |s: f64| (-(s.log10() + 1e-9).floor()).max(0.0) as usize;
    if !(1e-2..1e5).contains(&max_abs) {
        let e = max_abs.log10().floor() as i32;
        let scale = 10f64.powi(e);
        let m = format!("{:.*}", decimals(step / scale), v / scale);
        format!("{m}e{e}")
    } else {
        format!("{:.*}", decimals(step), v)
    }
}

/// Labels for all ticks of `t`.
pub fn tick_labels(t: &Ticks) -> Vec<String> {
    let max_abs = t.values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    t.values
        .iter()
        .map(|&v| format_tick(v, t.step, max_abs))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_one_two_five() {
        assert_eq!(nice_step(10.0, 5), 2.0);
        assert_eq!(nice_step(1.0, 5), 0.2);
        assert_eq!(nice_step(0.7, 5), 0.1);
        assert_eq!(nice_step(0.8, 5), 0.2);
        assert_eq!(nice_step(3.0, 5), 0.5);
        assert_eq!(nice_step(4.0, 5), 1.0);
        assert_eq!(nice_step(0.024, 5), 0.005);
        assert!((nice_step(2.5e-3, 5) - 5e-4).abs() < 1e-15);
        assert_eq!(nice_step(70.0, 5), 10.0);
        assert_eq!(nice_step(80.0, 5), 20.0);
    }

    #[test]
    fn ticks_cover_the_data_and_are_multiples_of_the_step() {
        for &(lo, hi) in &[(-0.37, 0.41), (0.0, 0.7), (1.2e-4, 9.7e-4), (-300.0, 12.0)] {
            let t = nice_ticks(lo, hi, 5);
            assert_eq!((t.lo, t.hi), (lo, hi));
            assert!(t.values.len() >= 3 && t.values.len() <= 12, "{t:?}");
            let tol = 1e-6 * t.step;
            assert!(
                t.values.iter().all(|&v| v >= lo - tol && v <= hi + tol),
                "{t:?}"
            );
            // No multiple of the step inside the range is missing.
            assert!(
                t.values[0] - t.step < lo - tol && t.values[t.values.len() - 1] + t.step > hi + tol
            );
            for w in t.values.windows(2) {
                assert!((w[1] - w[0] - t.step).abs() < 1e-9 * t.step);
            }
            for v in &t.values {
                let k = v / t.step;
                assert!((k - k.round()).abs() < 1e-6);
            }
        }
    }

    #[test]
    fn degenerate_and_bad_ranges() {
        let t = nice_ticks(2.0, 2.0, 5);
        assert!(t.lo < 2.0 && t.hi > 2.0);
        let t = nice_ticks(0.0, 0.0, 5);
        assert!(t.lo <= -1.0 && t.hi >= 1.0);
        let t = nice_ticks(f64::NAN, 1.0, 5);
        assert_eq!((t.lo, t.hi), (0.0, 1.0));
        for (lo, hi) in [(-1e308, 1e308), (1e-320, 3e-320), (5e15, 5e15 + 1.0)] {
            let t = nice_ticks(lo, hi, 5);
            assert!(t.values.len() >= 2 && t.values.len() <= 1001, "{lo} {hi}");
        }
        let t = nice_ticks(3.0, -1.0, 4);
        assert_eq!((t.lo, t.hi), (-1.0, 3.0));
        // A narrow range between two coarse ticks still gets two ticks.
        let t = nice_ticks(0.91, 1.09, 2);
        assert!(t.values.len() >= 2, "{t:?}");
        assert!(
            (smaller_step(0.5) - 0.2).abs() < 1e-12 && (smaller_step(2e-3) - 1e-3).abs() < 1e-15
        );
    }

    #[test]
    fn labels() {
        let t = nice_ticks(-0.37, 0.41, 8);
        let l = tick_labels(&t);
        assert!(
            l.contains(&"0".to_string()) && l.contains(&"-0.3".to_string()),
            "{l:?}"
        );
        assert_eq!(format_tick(-0.35, 0.05, 0.4), "-0.35");
        assert_eq!(format_tick(12.0, 2.0, 20.0), "12");
        assert_eq!(format_tick(1e-3, 1e-3, 3e-3), "1e-3");
        assert_eq!(format_tick(2.5e-4, 5e-5, 5e-4), "2.5e-4");
        assert_eq!(format_tick(3e5, 1e5, 5e5), "3e5");
        assert_eq!(format_tick(1e-12, 0.1, 1.0), "0");
    }
}
