//! The report-style figures of one stage (in the manner of the seed
//! report's figs 4–15): joint angles, joint rates, flat output, heel height
//! and normal reaction, input and friction.

use planner::{PlanSettings, Sample, StageResult};
use viz::{Figure, Plot, Series};

fn series(name: &str, s: &[Sample], f: impl Fn(&Sample) -> f64) -> Series {
    Series::new(
        name,
        s.iter().map(|p| p.t).collect(),
        s.iter().map(f).collect(),
    )
}

fn pair(title: &str, a: Plot, b: Plot) -> Figure {
    Figure::new(title, vec![a, b], 2)
}

/// The report-style figures of one stage: `(stem, figure)`.
pub fn stage_figures(r: &StageResult, settings: &PlanSettings) -> Vec<(String, Figure)> {
    let k = r.stage.index();
    let s = &r.samples;
    let m = &r.verification.metrics;
    let lim = 1.0 - settings.constraints.ydd_margin;
    let t_lab = "t";
    let tm = (m.t_mid, "t_m".to_string());
    let name = |i: usize, d: &str| r.coordinates.get(i).cloned().unwrap_or_else(|| d.into());
    let (a, b) = (name(0, "q1"), name(1, "q2"));
    let u = r.inputs.first().cloned().unwrap_or_else(|| "u".into());
    vec![
        (
            format!("stage{k}_q"),
            pair(
                &format!("stage {k}: joint angles"),
                Plot::new(&a, t_lab, &a)
                    .with_series(series(&a, s, |p| p.q[0]))
                    .with_vline(tm.0, tm.1.clone()),
                Plot::new(&b, t_lab, &b)
                    .with_series(series(&b, s, |p| p.q[1]))
                    .with_vline(tm.0, tm.1.clone()),
            ),
        ),
        (
            format!("stage{k}_dq"),
            pair(
                &format!("stage {k}: joint rates"),
                Plot::new(format!("d{a}/dt"), t_lab, format!("d{a}"))
                    .with_series(series(&format!("d{a}"), s, |p| p.dq[0]))
                    .with_hline(0.0, "0"),
                Plot::new(format!("d{b}/dt and swing rate"), t_lab, "rate")
                    .with_series(series(&format!("d{b}"), s, |p| p.dq[1]))
                    .with_series(series(&format!("dphi = d{a}+d{b}"), s, Sample::swing_rate))
                    .with_hline(0.0, "0"),
            ),
        ),
        (
            format!("stage{k}_y"),
            pair(
                &format!("stage {k}: flat output"),
                Plot::new("y", t_lab, "y").with_series(series("y", s, |p| p.y[0])),
                Plot::new("d2y/dt2", t_lab, "ddy")
                    .with_series(series("ddy", s, |p| p.y[2]))
                    .with_hline(lim, format!("{lim}"))
                    .with_hline(-lim, format!("-{lim}")),
            ),
        ),
        (
            format!("stage{k}_hN"),
            pair(
                &format!("stage {k}: heel height and normal reaction"),
                Plot::new("h", t_lab, "h")
                    .with_series(series("h", s, |p| p.h))
                    .with_hline(0.0, "0")
                    .with_vline(tm.0, tm.1.clone()),
                Plot::new("N", t_lab, "N")
                    .with_series(series("N", s, |p| p.normal))
                    .with_hline(0.0, "0"),
            ),
        ),
        (
            format!("stage{k}_u"),
            pair(
                &format!("stage {k}: input and friction"),
                Plot::new(&u, t_lab, &u).with_series(series(&u, s, |p| p.u)),
                Plot::new("F_T and N", t_lab, "force")
                    .with_series(series("F_T", s, |p| p.tangential))
                    .with_series(series("N", s, |p| p.normal)),
            ),
        ),
    ]
}
