//! The stage tables `flatwalk plan` prints (flat and collocation), through
//! one printer: a column is a header, a width and a number format.

use planner::StageResult;
use planner::collocation::CollocationPlan;

/// How a column's cells are written.
#[derive(Clone, Copy, Debug)]
enum Fmt {
    /// Text, left-aligned.
    Left,
    /// Text or a whole number, right-aligned.
    Right,
    /// Fixed point with this many decimals, right-aligned.
    Fixed(usize),
    /// Scientific with this many decimals, right-aligned.
    Exp(usize),
}

/// One cell of a row.
enum Cell {
    Text(String),
    Num(f64),
}

/// One column: header, width, format.
type Column = (&'static str, usize, Fmt);

fn cell(c: &Cell, width: usize, fmt: Fmt) -> String {
    match (c, fmt) {
        (Cell::Text(t), Fmt::Left) => format!("{t:<width$}"),
        (Cell::Text(t), _) => format!("{t:>width$}"),
        (Cell::Num(x), Fmt::Fixed(p)) => format!("{x:>width$.p$}"),
        (Cell::Num(x), Fmt::Exp(p)) => format!("{x:>width$.p$e}"),
        (Cell::Num(x), Fmt::Left) => format!("{x:<width$}"),
        (Cell::Num(x), Fmt::Right) => format!("{x:>width$}"),
    }
}

/// The table: one header line, one line per row; each line is the columns
/// separated by a space, then two spaces and the row's verdict.
fn render(columns: &[Column], rows: &[(Vec<Cell>, String)]) -> String {
    let line = |cells: Vec<String>, last: &str| format!("{}  {last}\n", cells.join(" "));
    let mut t = line(
        columns
            .iter()
            .map(|&(h, w, f)| cell(&Cell::Text(h.into()), w, f))
            .collect(),
        "verification",
    );
    for (cells, verdict) in rows {
        t.push_str(&line(
            cells
                .iter()
                .zip(columns)
                .map(|(c, &(_, w, f))| cell(c, w, f))
                .collect(),
            verdict,
        ));
    }
    t
}

/// Solve time per solver iteration in milliseconds (NaN when there were none).
fn ms_per_iteration(t: std::time::Duration, iterations: usize) -> f64 {
    if iterations == 0 {
        f64::NAN
    } else {
        1e3 * t.as_secs_f64() / iterations as f64
    }
}

/// What a stage's verification says, in one phrase.
fn verdict(feasible: bool, passed: bool, failures: &[String]) -> String {
    if feasible {
        "feasible (verified)".into()
    } else if passed {
        "verified, not converged".into()
    } else {
        format!("FAILED: {}", failures.first().cloned().unwrap_or_default())
    }
}

/// The flat transcription's stage table.
pub fn table(results: &[StageResult]) -> String {
    const COLUMNS: [Column; 12] = [
        ("stage", 18, Fmt::Left),
        ("status", 24, Fmt::Left),
        ("iter", 5, Fmt::Right),
        ("time[s]", 8, Fmt::Fixed(3)),
        ("ms/it", 6, Fmt::Fixed(2)),
        ("objective", 11, Fmt::Exp(5)),
        ("T", 6, Fmt::Fixed(3)),
        ("L", 6, Fmt::Fixed(3)),
        ("min h", 10, Fmt::Exp(2)),
        ("min N", 8, Fmt::Fixed(3)),
        ("max dq1", 10, Fmt::Exp(2)),
        ("min dphi", 10, Fmt::Exp(2)),
    ];
    let rows: Vec<(Vec<Cell>, String)> = results
        .iter()
        .map(|r| {
            let m = &r.verification.metrics;
            (
                vec![
                    Cell::Text(r.stage.label().into()),
                    Cell::Text(format!("{:?}", r.status)),
                    Cell::Text(r.iterations.to_string()),
                    Cell::Num(r.solve_time.as_secs_f64()),
                    Cell::Num(ms_per_iteration(r.solve_time, r.iterations)),
                    Cell::Num(r.objective),
                    Cell::Num(m.period),
                    Cell::Num(m.step_length),
                    Cell::Num(m.min_h),
                    Cell::Num(m.min_normal),
                    Cell::Num(m.max_dq1),
                    Cell::Num(m.min_swing_rate),
                ],
                verdict(
                    r.feasible(),
                    r.verification.passed,
                    &r.verification.failures,
                ),
            )
        })
        .collect();
    render(&COLUMNS, &rows)
}

/// The collocation transcription's stage table: `re-sim` and `periodic`
/// are the verified re-simulation (every interval from its planned start;
/// the last one through the impact map), `open loop` the whole step
/// replayed from the start state under the planned inputs (a measure of
/// its open-loop instability, not a check).
pub fn collocation_table(plan: &CollocationPlan) -> String {
    const COLUMNS: [Column; 12] = [
        ("stage", 24, Fmt::Left),
        ("status", 24, Fmt::Left),
        ("N", 4, Fmt::Right),
        ("iter", 5, Fmt::Right),
        ("time[s]", 8, Fmt::Fixed(3)),
        ("ms/it", 6, Fmt::Fixed(2)),
        ("objective", 12, Fmt::Exp(5)),
        ("T", 7, Fmt::Fixed(4)),
        ("L", 7, Fmt::Fixed(4)),
        ("re-sim", 9, Fmt::Exp(2)),
        ("periodic", 9, Fmt::Exp(2)),
        ("open loop", 10, Fmt::Exp(2)),
    ];
    let rows: Vec<(Vec<Cell>, String)> = plan
        .stages
        .iter()
        .map(|r| {
            let v = &r.verification;
            (
                vec![
                    Cell::Text(r.name.to_string()),
                    Cell::Text(format!("{:?}", r.status)),
                    Cell::Text(r.layout.intervals.to_string()),
                    Cell::Text(r.iterations.to_string()),
                    Cell::Num(r.solve_time.as_secs_f64()),
                    Cell::Num(ms_per_iteration(r.solve_time, r.iterations)),
                    Cell::Num(r.objective),
                    Cell::Num(v.metrics.period),
                    Cell::Num(v.metrics.step_length),
                    Cell::Num(v.shooting.max_deviation),
                    Cell::Num(v.shooting.periodicity_error),
                    Cell::Num(v.sim.max_deviation),
                ],
                verdict(r.feasible(), v.passed, &v.failures),
            )
        })
        .collect();
    render(&COLUMNS, &rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_are_padded_by_their_format_and_the_verdict_ends_the_line() {
        const COLUMNS: [Column; 4] = [
            ("stage", 6, Fmt::Left),
            ("iter", 5, Fmt::Right),
            ("T", 7, Fmt::Fixed(3)),
            ("obj", 10, Fmt::Exp(2)),
        ];
        let rows = vec![(
            vec![
                Cell::Text("c0".into()),
                Cell::Text("12".into()),
                Cell::Num(2.99961),
                Cell::Num(-1.5e-4),
            ],
            "feasible (verified)".to_string(),
        )];
        let t = render(&COLUMNS, &rows);
        let want = format!(
            "{:<6} {:>5} {:>7} {:>10}  verification\n{:<6} {:>5} {:>7.3} {:>10.2e}  feasible (verified)\n",
            "stage", "iter", "T", "obj", "c0", "12", 2.99961, -1.5e-4
        );
        assert_eq!(t, want);
        assert_eq!(
            t.lines().nth(1),
            Some("c0        12   3.000   -1.50e-4  feasible (verified)")
        );
    }

    #[test]
    fn the_verdict_names_the_first_failure() {
        assert_eq!(verdict(true, true, &[]), "feasible (verified)");
        assert_eq!(verdict(false, true, &[]), "verified, not converged");
        let f = ["(36) min N < 0".to_string(), "second".to_string()];
        assert_eq!(verdict(false, false, &f), "FAILED: (36) min N < 0");
        assert_eq!(verdict(false, false, &[]), "FAILED: ");
    }
}
