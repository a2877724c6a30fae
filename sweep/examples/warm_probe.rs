//! How the sweep's warm starts fare along one chain:
//! `cargo run --release -p sweep --features examples --example warm_probe -- NAME EPS V0 V1 …`,
//! NAME `eps` or `q1` (`q1_minus_fixed`). Plans point V0 cold (model
//! ε = EPS unless NAME is `eps`), then each next value from the seed the
//! previous point hands on, exactly as a sweep chain does
//! ([`sweep::run_point`]: the final stage warm, the staged plan cold if that
//! does not verify), and prints how each point was kept.

use model_dsl::runtime::Model;
use planner::PlanSettings;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let nums: Vec<f64> = args.iter().skip(1).filter_map(|a| a.parse().ok()).collect();
    let (Some(name), [eps, values @ ..]) = (args.first(), nums.as_slice()) else {
        eprintln!("usage: warm_probe eps|q1 EPS V0 V1 ...");
        std::process::exit(2);
    };
    let mut model = models::Biped2::default();
    model.set_parameter("eps", *eps).expect("eps in (0, 0.5)");
    let mut settings = PlanSettings::default();
    settings.solver.max_iter = 250;
    let mut seed = None;
    for (k, &v) in values.iter().enumerate() {
        if name == "q1" {
            settings.constraints.q1_minus_fixed = Some(v);
        } else {
            model.set_parameter("eps", v).expect("eps in (0, 0.5)");
        }
        let r = sweep::run_point(&model, &settings, seed.as_ref()).expect("plan");
        let last = r.last().expect("a stage");
        println!(
            "{name} = {v:<8} {:<16} {:>5} it  {:<24} verified {:<5}  objective {:.4e}",
            r.start.as_str(),
            r.iterations,
            format!("{:?}", last.status),
            last.verification.passed,
            last.objective
        );
        seed = r.seed_out(k, seed.as_ref());
    }
}
