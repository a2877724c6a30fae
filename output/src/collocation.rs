//! One collocation stage's files, named as the flat transcription's are:
//! `stageK.csv` (the dense samples, columns named after the model's
//! coordinates and inputs, numbers as `{:.10e}`, through the csv crate),
//! `stageK.json` ([`CollocationReport`] through serde, plus `figures`, the
//! files drawn, and the caller's [`Extra`] keys: the gait record, the
//! multipliers) and the figures `stageK_{q,u,contact}`.

use crate::stage::{Extra, stage_json};
use crate::{OutputError, atomic};
use planner::collocation::report::{self, CollocationReport};
use planner::collocation::{CollocationPlan, CollocationStageResult};
use std::path::Path;

/// `collocationK.csv` as bytes.
pub fn stage_csv(
    plan: &CollocationPlan,
    r: &CollocationStageResult,
) -> Result<Vec<u8>, OutputError> {
    let enc = |e: &dyn std::fmt::Display| OutputError::Encode {
        what: "collocation CSV".into(),
        reason: e.to_string(),
    };
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(report::csv_columns(&plan.coordinates, &plan.inputs))
        .map_err(|e| enc(&e))?;
    for d in &r.dense {
        w.write_record(report::csv_row(d).iter().map(|x| format!("{x:.10e}")))
            .map_err(|e| enc(&e))?;
    }
    w.into_inner().map_err(|e| enc(&e.error().to_string()))
}

/// Write `stageK.csv`, the figures (if `with_figures`) and `stageK.json`
/// (with `extra`) of stage `r` into `dir`; returns the file names written.
pub fn write_stage(
    dir: &Path,
    plan: &CollocationPlan,
    r: &CollocationStageResult,
    extra: &Extra,
    with_figures: bool,
) -> Result<Vec<String>, OutputError> {
    let k = r.stage;
    let csv_name = format!("stage{k}.csv");
    atomic::write(&dir.join(&csv_name), &stage_csv(plan, r)?)?;
    let mut figs = Vec::new();
    if with_figures {
        for (stem, fig) in report::figures(plan, r) {
            figs.extend(atomic::write_figure(dir, &stem, &fig)?);
        }
    }
    let json_name = format!("stage{k}.json");
    let doc = stage_json(&CollocationReport::new(plan, r), &figs, extra)?;
    atomic::write(&dir.join(&json_name), doc.as_bytes())?;
    let mut files = vec![csv_name, json_name];
    files.extend(figs);
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;
    use planner::collocation::CollocationSettings;

    #[test]
    fn csv_has_the_models_names_and_one_row_per_dense_sample_and_files_are_listed() {
        let m = models::Compass::default();
        let plan = planner::collocation::plan(&m, &CollocationSettings::default()).unwrap();
        let r = &plan.stages[1];
        let text = String::from_utf8(stage_csv(&plan, r).unwrap()).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines[0],
            "t,q1,q2,dq1,dq2,ddq1,ddq2,u,contact_x,contact_z,F_T,N"
        );
        assert_eq!(lines.len(), r.dense.len() + 1);
        assert!(text.ends_with('\n') && !text.contains('\r'));
        let d = &r.dense[5];
        let want: Vec<String> = [d.t, d.q[0], d.q[1], d.dq[0], d.dq[1], d.ddq[0], d.ddq[1]]
            .into_iter()
            .chain([
                d.u[0],
                d.contact[0],
                d.contact[1],
                d.reaction[0],
                d.reaction[1],
            ])
            .map(|x| format!("{x:.10e}"))
            .collect();
        assert_eq!(lines[6], want.join(","));
        let dir = tempfile::tempdir().unwrap();
        let files = write_stage(dir.path(), &plan, r, &Extra::new(), true).unwrap();
        assert_eq!(files[..2], ["stage1.csv", "stage1.json"]);
        assert_eq!(files.len(), 2 + 6);
        for f in &files {
            assert!(dir.path().join(f).is_file(), "{f}");
        }
        let doc: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.path().join(&files[1])).unwrap())
                .unwrap();
        assert_eq!(doc["transcription"], "collocation");
        assert_eq!(doc["status"], "Solved");
        assert_eq!(doc["figures"].as_array().unwrap().len(), 6);
        assert_eq!(doc["coordinates"], serde_json::json!(["q1", "q2"]));
    }
}
