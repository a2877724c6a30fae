//! One stage's files: `stageK.csv` (the dense samples, one row each, the
//! columns of [`planner::Sample::COLUMNS`], numbers as `{:.10e}`),
//! `stageK.json` ([`StageReport`] with `figures`, the files drawn, and the
//! caller's [`Extra`] keys) and, if asked, the report-style figures.

use crate::{OutputError, atomic, figures};
use planner::report::StageReport;
use planner::{PlanSettings, Sample, StageResult};
use std::path::Path;

/// Keys a caller adds to `stageK.json` (e.g. the Floquet multipliers of a
/// verified stage, computed by `cycles`); the report's own keys win.
pub type Extra = serde_json::Map<String, serde_json::Value>;

/// `stageK.csv` as bytes.
pub fn stage_csv(
    samples: &[Sample],
    coordinates: &[String],
    inputs: &[String],
) -> Result<Vec<u8>, OutputError> {
    let enc = |e: &dyn std::fmt::Display| OutputError::Encode {
        what: "stage CSV".into(),
        reason: e.to_string(),
    };
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(Sample::columns(coordinates, inputs))
        .map_err(|e| enc(&e))?;
    for s in samples {
        w.write_record(s.values().iter().map(|x| format!("{x:.10e}")))
            .map_err(|e| enc(&e))?;
    }
    w.into_inner().map_err(|e| enc(&e.error().to_string()))
}

/// `stageK.json` as text: the report, the figure files, the extra keys
/// (objects' keys sorted, pretty-printed).
pub fn stage_json(
    report: &impl serde::Serialize,
    figures: &[String],
    extra: &Extra,
) -> Result<String, OutputError> {
    let enc = |e: serde_json::Error| OutputError::Encode {
        what: "stage JSON".into(),
        reason: e.to_string(),
    };
    let mut doc = serde_json::to_value(report).map_err(enc)?;
    if let Some(map) = doc.as_object_mut() {
        map.insert(
            "figures".into(),
            serde_json::to_value(figures).map_err(enc)?,
        );
        for (key, v) in extra {
            map.entry(key.clone()).or_insert_with(|| v.clone());
        }
    }
    serde_json::to_string_pretty(&doc).map_err(enc)
}

/// Write `stageK.csv`, `stageK.json` and (if `with_figures`) the figures of
/// one stage into `dir`; returns the file names written. `parameters` are
/// the model's (name, value) pairs (`model_parameters`); `extra` is added
/// to `stageK.json`.
pub fn write_stage(
    dir: &Path,
    r: &StageResult,
    settings: &PlanSettings,
    parameters: &[(String, f64)],
    extra: &Extra,
    with_figures: bool,
) -> Result<Vec<String>, OutputError> {
    let k = r.stage.index();
    let csv_name = format!("stage{k}.csv");
    atomic::write(
        &dir.join(&csv_name),
        &stage_csv(&r.samples, &r.coordinates, &r.inputs)?,
    )?;
    let mut figs = Vec::new();
    if with_figures {
        for (stem, fig) in figures::stage_figures(r, settings) {
            figs.extend(atomic::write_figure(dir, &stem, &fig)?);
        }
    }
    let report = StageReport::new(r, settings, parameters);
    let json_name = format!("stage{k}.json");
    atomic::write(
        &dir.join(&json_name),
        stage_json(&report, &figs, extra)?.as_bytes(),
    )?;
    let mut files = vec![csv_name, json_name];
    files.extend(figs);
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64) -> Sample {
        Sample {
            t,
            y: [0.1, -0.2, 3e-5, 4e7, -5.0],
            q: [0.3, 2.9],
            dq: [-0.1, 0.02],
            ddq: [1.5, -2.5],
            u: 0.0125,
            h: -1e-12,
            foot_x: 0.2,
            normal: 0.98,
            tangential: -0.04,
            swing: [0.3 + 2.9 - std::f64::consts::PI, -0.1 + 0.02],
        }
    }

    #[test]
    fn csv_is_the_header_and_one_line_of_ten_digit_exponents_per_sample() {
        let s = [sample(0.0), sample(1.25)];
        let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let other = stage_csv(&s, &names(&["th", "ph"]), &names(&["tau"])).unwrap();
        assert!(
            String::from_utf8(other)
                .unwrap()
                .starts_with("t,th,ph,dth,dph,ddth,ddph,tau,y,"),
            "columns are not named after the model"
        );
        let text = String::from_utf8(stage_csv(&s, &names(&["q1", "q2"]), &names(&["u"])).unwrap())
            .unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines[0],
            "t,q1,q2,dq1,dq2,ddq1,ddq2,u,y,dy,ddy,d3y,d4y,h,foot_x,N,F_T,phi,dphi"
        );
        assert_eq!(lines.len(), 3);
        assert!(text.ends_with('\n') && !text.contains('\r'));
        // Written out by hand: t, q, dq, ddq, u, y⁽⁰…⁴⁾, h, foot_x, N, F_T, φ, φ̇.
        let phi = 0.3 + 2.9 - std::f64::consts::PI;
        let want = [
            1.25, 0.3, 2.9, -0.1, 0.02, 1.5, -2.5, 0.0125, 0.1, -0.2, 3e-5, 4e7, -5.0, -1e-12, 0.2,
            0.98, -0.04, phi, -0.08,
        ];
        let fields: Vec<&str> = lines[2].split(',').collect();
        assert_eq!(fields.len(), 19);
        for (f, w) in fields.iter().zip(want) {
            assert_eq!(*f, format!("{w:.10e}"));
        }
        assert_eq!(fields[0], "1.2500000000e0");
    }

    #[test]
    fn json_sorts_keys_lists_figures_and_keeps_its_own_keys_over_extra() {
        let report = serde_json::json!({"stage": 4, "csv": "stage4.csv", "b": {"z": 1, "a": 2}});
        let mut extra = Extra::new();
        extra.insert(
            "floquet_open_loop".into(),
            serde_json::json!([{"re": -4.0, "im": 0.0}]),
        );
        extra.insert("stage".into(), serde_json::json!(99));
        let text = stage_json(&report, &["stage4_q.svg".into()], &extra).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["stage"], 4);
        assert_eq!(v["figures"][0], "stage4_q.svg");
        assert_eq!(v["floquet_open_loop"][0]["re"], -4.0);
        let keys: Vec<&str> = [
            "\"b\"",
            "\"csv\"",
            "\"figures\"",
            "\"floquet_open_loop\"",
            "\"stage\"",
        ]
        .into_iter()
        .collect();
        let pos: Vec<usize> = keys.iter().map(|k| text.find(k).unwrap()).collect();
        assert!(pos.windows(2).all(|w| w[0] < w[1]), "{text}");
        assert!(
            text.find("\"a\"").unwrap() < text.find("\"z\"").unwrap(),
            "{text}"
        );
    }
}
