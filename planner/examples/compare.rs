//! Flat vs collocation on biped2, the same gait (issue 7 evidence):
//! `cargo run --release -p planner --features examples --example compare -- [STAGE] [N...]`.
//! Plans the flat transcription's stages up to STAGE (default 4, the final
//! one), carries its gait onto collocation grids of N intervals (the flat
//! samples at the collocation points), solves the collocation NLP from
//! there with the matching rows, and prints both objectives and their
//! relative difference for each N. From stage 3 on, collocation carries
//! the swing reversal ((41) as meant, `swing_reversal`) started at the
//! flat gait's `t_r`; `REVERSAL=0` leaves it out.

use model_dsl::runtime::Model;
use planner::collocation::{
    self, CollocationConstraints, CollocationSettings, CollocationSolver, layout::PERIOD,
    layout::T_MID, layout::T_REV,
};
use planner::{PlanSettings, Stage};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let upto: usize = args.first().and_then(|a| a.parse().ok()).unwrap_or(4);
    let grids: Vec<usize> = args.iter().skip(1).filter_map(|a| a.parse().ok()).collect();
    let grids = if grids.is_empty() {
        vec![10, 20, 40]
    } else {
        grids
    };
    let model = models::Biped2::default();
    let fs = PlanSettings::default();
    let t0 = std::time::Instant::now();
    let res = planner::plan(&model, &fs, &Stage::ALL[..=upto]).expect("flat plan");
    let r = res.last().expect("a stage");
    println!(
        "flat stage {}: {:?}, verified {}, objective {:.6e} ({:.2}s)",
        r.stage.index(),
        r.status,
        r.verification.passed,
        r.objective,
        t0.elapsed().as_secs_f64()
    );
    let period = r.verification.metrics.period;
    let t_mid = r.verification.metrics.t_mid;
    let t_rev = r.verification.metrics.t_reversal;
    let reversal = upto >= 3 && !std::env::var("REVERSAL").is_ok_and(|v| v == "0");
    let sample = |t: f64| {
        let s = &r.samples;
        let i = s.partition_point(|p| p.t < t).clamp(1, s.len() - 1);
        let (a, b) = (&s[i - 1], &s[i]);
        let w = if b.t > a.t {
            (t - a.t) / (b.t - a.t)
        } else {
            0.0
        };
        let lerp = |x: f64, y: f64| x + w * (y - x);
        [
            lerp(a.q[0], b.q[0]),
            lerp(a.q[1], b.q[1]),
            lerp(a.dq[0], b.dq[0]),
            lerp(a.dq[1], b.dq[1]),
            lerp(a.u, b.u),
        ]
    };
    let d = CollocationSettings::default();
    let cs = CollocationSettings {
        constraints: CollocationConstraints {
            step_length: Some(r.verification.metrics.step_length),
            period_min: Some(fs.constraints.period_min),
            period_max: Some(fs.constraints.period_max),
            stance_rate: fs.constraints.q1_minus_fixed.is_some() && upto >= 2,
            ydd_margin: Some(fs.constraints.ydd_margin),
            no_scuffing: upto >= 4,
            swing_reversal: reversal,
            ..d.constraints
        },
        solver: CollocationSolver {
            kkt: if std::env::var("KKT").is_ok_and(|v| v == "dense") {
                solver::LinearSolverChoice::Dense
            } else {
                solver::LinearSolverChoice::Auto
            },
            ..d.solver
        },
        ..d
    };
    println!(
        "{:>4} {:>14} {:>14} {:>10} {:>6} {:>8} {:>9}",
        "N", "collocation", "flat", "rel diff", "iter", "time[s]", "verified"
    );
    for &n in &grids {
        let s = CollocationSettings {
            intervals: n,
            ..cs.clone()
        };
        let l = collocation::plan::layout(&model, &s);
        let mut x = vec![0.0; l.n_vars()];
        x[PERIOD] = period;
        x[T_MID] = t_mid;
        if l.reversal > 0 {
            x[T_REV] = t_rev;
        }
        let (_, _, tr) = l.times(&x);
        for p in 0..l.points() {
            let v = sample(l.time(p, period, t_mid, tr));
            let w = l.point(p);
            x[w..w + 5].copy_from_slice(&v);
        }
        {
            use solver::Nlp;
            let sr = collocation::plan::resolve(&model, &s);
            let bounds = collocation::plan::var_bounds(
                &l,
                &sr,
                (fs.constraints.period_min, fs.constraints.period_max),
            );
            let nlp = collocation::CollocationNlp::new(&model, &sr, l, 1, x.clone(), bounds);
            let mut g = vec![0.0; nlp.n_cons()];
            nlp.eval_g(&x, &mut g).expect("g");
            let (lo, hi) = nlp.con_bounds();
            let mut worst = std::collections::BTreeMap::new();
            for (i, info) in nlp.rows().iter().enumerate() {
                let v = (lo[i] - g[i]).max(g[i] - hi[i]);
                let e = worst
                    .entry(nlp.table()[info.spec].name)
                    .or_insert(f64::NEG_INFINITY);
                *e = f64::max(*e, v);
            }
            println!(
                "  flat gait on the N = {n} grid: objective {:.6e}, worst violation per row {worst:?}",
                nlp.eval_f(&x).unwrap()
            );
        }
        let t = std::time::Instant::now();
        let plan = collocation::plan_from(
            &model,
            &s,
            x,
            (fs.constraints.period_min, fs.constraints.period_max),
        )
        .expect("collocation");
        // Stage c0 has the rows of flat stages 1-3 (no contact rows); c1 all.
        let c = if upto >= 4 {
            plan.stages.last()
        } else {
            plan.stages.first()
        }
        .expect("stage");
        let rel = (c.objective - r.objective) / r.objective;
        println!(
            "{n:>4} {:>14.6e} {:>14.6e} {:>+10.3e} {:>6} {:>8.2} {:>9}",
            c.objective,
            r.objective,
            rel,
            plan.stages.iter().map(|s| s.iterations).sum::<usize>(),
            t.elapsed().as_secs_f64(),
            c.verification.passed
        );
        for f in &c.verification.failures {
            println!("       {f}");
        }
    }
    let _ = model.name();
}
