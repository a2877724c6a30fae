//! Hock–Schittkowski problem 71 (IPOPT's tutorial problem), solved with exact
//! num-dual derivatives; prints the iteration log and the solution.
//!
//! `cargo run --release -p solver --example hs071`

use num_dual::DualNum;
use solver::{AutoDiff, EvalError, IterLog, Options, Problem, solve};

struct Hs071;

impl Problem for Hs071 {
    fn n_vars(&self) -> usize {
        4
    }
    fn n_cons(&self) -> usize {
        2
    }
    fn var_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![1.0; 4], vec![5.0; 4])
    }
    fn con_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![25.0, 40.0], vec![f64::INFINITY, 40.0])
    }
    fn initial_point(&self) -> Vec<f64> {
        vec![1.0, 5.0, 5.0, 1.0]
    }
    fn objective<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D]) -> Result<D, EvalError> {
        Ok(x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2])
    }
    fn constraints<D: DualNum<Primitive = f64> + Copy>(
        &self,
        x: &[D],
        g: &mut [D],
    ) -> Result<(), EvalError> {
        g[0] = x[0] * x[1] * x[2] * x[3];
        g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
        Ok(())
    }
}

fn main() {
    let nlp = AutoDiff::new(Hs071);
    let sol = solve(&nlp, &Options::default(), None);
    println!("{}", IterLog::HEADER);
    for line in &sol.log {
        println!("{line}");
    }
    println!();
    println!("status      : {:?}", sol.status);
    println!("objective   : {:.10}", sol.objective);
    println!("x           : {:?}", sol.x);
    println!("g           : {:?}", sol.g);
    println!("lambda      : {:?}", sol.lambda);
    println!("z_l         : {:?}", sol.z_l);
    println!("z_u         : {:?}", sol.z_u);
    let s = &sol.stats;
    println!(
        "iterations  : {} ({} in restoration), f evals {}, g evals {}, factorisations {}",
        s.iterations, s.restoration_iterations, s.n_eval_f, s.n_eval_g, s.n_factorizations
    );
    println!(
        "time        : total {:?}, evaluation {:?}, linear algebra {:?}",
        s.total_time, s.eval_time, s.linalg_time
    );
}
