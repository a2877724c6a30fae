//! Entry point: check the input, then run the interior-point method.

use crate::nlp::{Nlp, NlpRef};
use crate::options::Options;
use crate::solution::{Solution, Stats, Status, WarmStart};

/// Solve `nlp`, optionally from a primal-dual `warm` start. Never panics on a
/// user's problem: every failure is a [`Status`].
pub fn solve<N: Nlp + ?Sized>(nlp: &N, options: &Options, warm: Option<&WarmStart>) -> Solution {
    let nlp = NlpRef(nlp);
    solve_dyn(&nlp, options, warm)
}

fn failed(nlp: &dyn Nlp, status: Status) -> Solution {
    let (n, m) = (nlp.n_vars(), nlp.n_cons());
    Solution {
        status,
        x: nlp.initial_point(),
        objective: f64::NAN,
        g: vec![f64::NAN; m],
        lambda: vec![0.0; m],
        z_l: vec![0.0; n],
        z_u: vec![0.0; n],
        stats: Stats::default(),
        log: Vec::new(),
    }
}

fn solve_dyn(nlp: &dyn Nlp, options: &Options, _warm: Option<&WarmStart>) -> Solution {
    if let Err(e) = options.validate() {
        return failed(nlp, Status::InvalidInput(e.to_string()));
    }
    // Placeholder until the interior-point core lands.
    failed(nlp, Status::MaxIterations)
}
