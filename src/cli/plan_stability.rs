//! The stability lines of `flatwalk plan` (issue 10): for every verified stage, the
//! Floquet multipliers of its gait open loop (planned `u(t)`) and under flat tracking
//! (default gains, poles at −12/T), printed as a table and written as `stability.json`
//! (computed by [`cycles::planned`]).

use cycles::{StageStability, Summary};
use model_dsl::runtime::Model;
use planner::{PlanSettings, StageResult};

/// Multipliers of every verified stage.
pub fn stabilities<M: Model + Sync>(
    m: &M,
    results: &[StageResult],
    settings: &PlanSettings,
) -> Result<Vec<StageStability>, String> {
    use rayon::prelude::*;
    results
        .par_iter()
        .filter(|r| r.verification.passed)
        .map(|r| {
            let data = planner::TrajectoryData::Flat {
                settings: Box::new(settings.clone()),
                x: r.x.clone(),
            };
            StageStability::of(m, r.stage.index(), &data).map_err(|e| e.to_string())
        })
        .collect()
}

/// Multipliers of every verified collocation stage (open loop and joint
/// tracking): converged or at its limit, as for the flat transcription.
pub fn collocation<M: Model + Sync>(
    m: &M,
    results: &[planner::collocation::CollocationStageResult],
) -> Result<Vec<StageStability>, String> {
    use rayon::prelude::*;
    results
        .par_iter()
        .filter(|r| r.verification.passed)
        .map(|r| {
            let data = planner::TrajectoryData::Collocation {
                scheme: r.layout.scheme,
                intervals: r.layout.intervals,
                reversal: r.layout.reversal,
                x: r.x.clone(),
            };
            StageStability::of(m, r.stage, &data).map_err(|e| e.to_string())
        })
        .collect()
}

/// The `floquet_*` keys of stage `k`'s `stageK.json` (none unless it verified).
pub fn stage_fields(rows: &[StageStability], k: usize) -> output::Extra {
    rows.iter()
        .find(|s| s.stage == k)
        .and_then(|s| serde_json::to_value(cycles::StageFloquet::of(s)).ok())
        .and_then(|v| v.as_object().cloned())
        .unwrap_or_default()
}

fn radius(s: &Summary) -> String {
    if s.status == cycles::Status::Converged {
        format!(
            "{:.4} ({})",
            s.spectral_radius,
            if s.stable { "stable" } else { "unstable" }
        )
    } else {
        format!("no cycle ({:?}, residual {:.1e})", s.status, s.residual)
    }
}

/// The printed table.
pub fn table(rows: &[StageStability]) -> String {
    let mut t = String::from(
        "stability (largest |Floquet multiplier|; flat tracking: poles at -12/T; joint tracking: poles at -8/T; virtual constraints: poles at -40/T; `flatwalk stability`):\n",
    );
    for r in rows {
        let flat = r
            .flat_tracking
            .as_ref()
            .map(|f| format!(", flat tracking {}", radius(f)))
            .unwrap_or_default();
        let vc = match (&r.virtual_constraints, r.delta_zero_sq) {
            (Some(v), Some(d)) => format!(", virtual constraints {} (δ_zero² = {d:.4})", radius(v)),
            (Some(v), None) => format!(", virtual constraints {}", radius(v)),
            (None, _) => ", virtual constraints: none (phase q1 not monotone)".into(),
        };
        t.push_str(&format!(
            "  stage {}{}: open loop {}{flat}, joint tracking {}{vc}\n",
            if r.flat_tracking.is_some() { "" } else { "c" },
            r.stage,
            radius(&r.open_loop),
            radius(&r.joint_tracking)
        ));
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use cycles::PlannedGait;

    #[test]
    fn a_verified_stage_gets_its_multipliers_and_the_others_nothing() {
        let gait = PlannedGait::from_json(include_str!(
            "../../cycles/tests/integration/fixtures/biped2_stage4.json"
        ))
        .unwrap();
        let mut m = models::Biped2::default();
        m.set_parameter("eps", 0.07).unwrap();
        let rows = [StageStability::of(&m, gait.stage, &gait.data()).unwrap()];
        let f = stage_fields(&rows, 4);
        let ol = f["floquet_open_loop"].as_array().unwrap();
        assert_eq!(ol.len(), 3);
        assert_eq!(
            ol[0]["re"].as_f64().unwrap().abs(),
            rows[0].open_loop.spectral_radius
        );
        assert_eq!(f["floquet_tracking"].as_array().unwrap().len(), 3);
        assert!(!f.contains_key("floquet_note"));
        // Stage 2 did not verify (it is not among the rows): no keys at all.
        assert!(stage_fields(&rows, 2).is_empty());
        let t = table(&rows);
        assert!(t.contains("flat tracking: poles at -12/T"), "{t}");
        assert!(
            t.contains("stage 4: open loop 4.0171 (unstable), flat tracking 0.1259 (stable)"),
            "{t}"
        );
    }
}
