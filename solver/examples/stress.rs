//! The planner-shaped stress problem at full size (40 variables, 2000
//! inequalities, NaN beyond `p >= 1.5`): `cargo run --release -p solver --features tools --example stress`.

#[allow(dead_code)]
#[path = "../tests/integration/common/semi_infinite.rs"]
mod semi_infinite;

use solver::{AutoDiff, HessianApprox, MuStrategy, Options, solve};

fn main() {
    let nlp = AutoDiff::new(semi_infinite::SemiInfinite::new(40, 1000));
    for (name, opt) in [
        (
            "exact",
            Options {
                print: std::env::args().any(|a| a == "-v"),
                ..Options::default()
            },
        ),
        (
            "exact+adaptive",
            Options {
                mu_strategy: MuStrategy::Adaptive,
                print: std::env::args().any(|a| a == "-v"),
                ..Options::default()
            },
        ),
        (
            "l-bfgs",
            Options {
                hessian: HessianApprox::LimitedMemory { memory: 10 },
                ..Options::default()
            },
        ),
    ] {
        let s = solve(&nlp, &opt, None);
        let st = &s.stats;
        println!(
            "{name}: {:?} f = {:.10} iter {} (resto {}) total {:?} eval {:?} linalg {:?} hess evals {}",
            s.status,
            s.objective,
            st.iterations,
            st.restoration_iterations,
            st.total_time,
            st.eval_time,
            st.linalg_time,
            st.n_eval_hess
        );
    }
}
