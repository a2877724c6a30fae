//! The stage table `flatwalk plan` prints.

use planner::StageResult;

/// The summary table the CLI prints.
pub fn table(results: &[StageResult]) -> String {
    let mut t = format!(
        "{:<18} {:<24} {:>5} {:>8} {:>11} {:>6} {:>6} {:>10} {:>8} {:>10} {:>10}  {}\n",
        "stage",
        "status",
        "iter",
        "time[s]",
        "objective",
        "T",
        "L",
        "min h",
        "min N",
        "max dq1",
        "min dphi",
        "verification"
    );
    for r in results {
        let m = &r.verification.metrics;
        let ver = if r.feasible() {
            "feasible (verified)".to_string()
        } else if r.verification.passed {
            "verified, not converged".to_string()
        } else {
            format!(
                "FAILED: {}",
                r.verification.failures.first().cloned().unwrap_or_default()
            )
        };
        t.push_str(&format!(
            "{:<18} {:<24} {:>5} {:>8.3} {:>11.5e} {:>6.3} {:>6.3} {:>10.2e} {:>8.3} {:>10.2e} {:>10.2e}  {}\n",
            r.stage.label(),
            format!("{:?}", r.status),
            r.iterations,
            r.solve_time.as_secs_f64(),
            r.objective,
            m.period,
            m.step_length,
            m.min_h,
            m.min_normal,
            m.max_dq1,
            m.min_swing_rate,
            ver
        ));
    }
    t
}
