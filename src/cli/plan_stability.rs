//! The stability lines of `flatwalk plan` (issue 10): for every verified stage, the
//! Floquet multipliers of its gait open loop (planned `u(t)`) and under flat tracking
//! (default gains, poles at −4), printed as a table and written as `stability.json`
//! (computed by [`cycles::planned`]).

use cycles::{PlannedGait, StageStability, Summary};
use model_dsl::runtime::Model;
use planner::{PlanSettings, StageResult};

/// Multipliers of every verified stage.
pub fn stabilities<M: Model>(
    m: &M,
    results: &[StageResult],
    settings: &PlanSettings,
) -> Result<Vec<StageStability>, String> {
    results
        .iter()
        .filter(|r| r.verification.passed)
        .map(|r| {
            let g = PlannedGait {
                stage: r.stage.index(),
                settings: settings.clone(),
                x: r.x.clone(),
            };
            StageStability::of(m, &g).map_err(|e| e.to_string())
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
        "stability (largest |Floquet multiplier|; flat tracking: poles at -4, `flatwalk stability`):\n",
    );
    for r in rows {
        t.push_str(&format!(
            "  stage {}: open loop {}, flat tracking {}\n",
            r.stage,
            radius(&r.open_loop),
            radius(&r.flat_tracking)
        ));
    }
    t
}
