//! A problem set checked as a whole: the transcription of every problem
//! against its published optimum, and how many problems the solver brings to
//! the literature value with each KKT back-end.

use solver::{LinearSolverChoice, Nlp, Options, Solution, solve};

/// One problem with its published optimum `f_star` at `x_star`.
pub struct Entry {
    /// `hsNNN`.
    pub name: &'static str,
    /// The problem (exact num-dual derivatives).
    pub nlp: Box<dyn Nlp>,
    /// Literature optimal value.
    pub f_star: f64,
    /// Literature optimal point.
    pub x_star: Vec<f64>,
    /// `f(x_star)` as published, when it differs from `f_star` (hs112: the
    /// 1981 point, f = -47.707579, later improved to -47.76109).
    pub f_at_x_star: f64,
}

/// `|f - f*| <= 1e-6 max(1, |f*|)`: 1e-6 relative, or 1e-6 absolute near 0.
pub fn reaches(f: f64, f_star: f64) -> bool {
    (f - f_star).abs() <= 1e-6 * f_star.abs().max(1.0)
}

/// [`reaches`], or lower than the published value by at most 1e-4
/// relative (a feasible point that is better than the literature's:
/// hs059's published x* lies 8.4e-4 inside its active constraint
/// x1 x2 >= 700, and the solver, on the constraint, finds f 1.2e-6 relative
/// below the published f*). Further below is not a reach: hs013's
/// 1e-8-infeasible point 5e-3 below f* (see `hs_more_c.rs`).
pub fn at_least_as_good(f: f64, f_star: f64) -> bool {
    let scale = f_star.abs().max(1.0);
    f - f_star <= 1e-6 * scale && f_star - f <= 1e-4 * scale
}

/// Evaluate every problem at its published `x*`: `f(x*) = f*` (1e-6
/// relative), `x*` inside the bounds and every constraint satisfied to 1e-6
/// of the row's size (`max(1, |bound|, Σ_j |∂g_i/∂x_j x_j|)`, so that the
/// 8–12 printed digits of `x*` are not held to more than they carry). An
/// independent check of the typed formulas: a wrong coefficient moves `f(x*)`
/// or makes `x*` infeasible. Returns the failures, one line each.
pub fn transcription_failures(set: &[Entry]) -> Vec<String> {
    let mut bad = Vec::new();
    for e in set {
        let p = e.nlp.as_ref();
        let (n, m) = (p.n_vars(), p.n_cons());
        if e.x_star.len() != n {
            bad.push(format!(
                "{}: x* has {} entries, n = {n}",
                e.name,
                e.x_star.len()
            ));
            continue;
        }
        let x = &e.x_star;
        match p.eval_f(x) {
            Ok(f) if reaches(f, e.f_at_x_star) => {}
            Ok(f) => bad.push(format!(
                "{}: f(x*) = {f:.12e}, published {:.12e}",
                e.name, e.f_at_x_star
            )),
            Err(err) => bad.push(format!("{}: f(x*) fails: {err}", e.name)),
        }
        let (xl, xu) = p.var_bounds();
        for j in 0..n {
            let tl = 1e-6 * xl[j].abs().max(1.0);
            let tu = 1e-6 * xu[j].abs().max(1.0);
            if x[j] < xl[j] - tl || x[j] > xu[j] + tu {
                bad.push(format!(
                    "{}: x*[{j}] = {} outside [{}, {}]",
                    e.name, x[j], xl[j], xu[j]
                ));
            }
        }
        let mut g = vec![0.0; m];
        if let Err(err) = p.eval_g(x, &mut g) {
            bad.push(format!("{}: g(x*) fails: {err}", e.name));
            continue;
        }
        let structure = p.jacobian_structure();
        let mut jac = vec![0.0; structure.len()];
        let mut size = vec![0.0f64; m];
        if p.eval_jac_g(x, &mut jac).is_ok() {
            for (&(i, j), v) in structure.iter().zip(&jac) {
                size[i] += (v * x[j]).abs();
            }
        }
        let (gl, gu) = p.con_bounds();
        for i in 0..m {
            let mut s = size[i].max(1.0);
            for b in [gl[i], gu[i]] {
                if b.is_finite() {
                    s = s.max(b.abs());
                }
            }
            if g[i] < gl[i] - 1e-6 * s || g[i] > gu[i] + 1e-6 * s {
                bad.push(format!(
                    "{}: g[{i}](x*) = {:.10e} violates [{}, {}] (scale {s:.1e})",
                    e.name, g[i], gl[i], gu[i]
                ));
            }
        }
    }
    bad
}

/// Outcome of one solve of one problem.
pub struct Outcome {
    /// Problem name.
    pub name: &'static str,
    /// The dense back-end's solution.
    pub dense: Solution,
    /// The sparse back-end's solution.
    pub sparse: Solution,
    /// Literature optimum.
    pub f_star: f64,
}

impl Outcome {
    /// Whether `sol` ended with a success status at the literature optimum.
    pub fn ok(&self, sol: &Solution) -> bool {
        sol.status.is_success() && at_least_as_good(sol.objective, self.f_star)
    }
}

/// Solve every problem from its standard start with both KKT back-ends
/// (default options otherwise).
pub fn solve_all(set: &[Entry]) -> Vec<Outcome> {
    let opt = |c| Options {
        linear_solver: c,
        log: false,
        ..Options::default()
    };
    let (dense, sparse) = (
        opt(LinearSolverChoice::Dense),
        opt(LinearSolverChoice::Sparse),
    );
    set.iter()
        .map(|e| Outcome {
            name: e.name,
            dense: solve(e.nlp.as_ref(), &dense, None),
            sparse: solve(e.nlp.as_ref(), &sparse, None),
            f_star: e.f_star,
        })
        .collect()
}

/// Assert that at least `expected` problems reach the literature optimum (or
/// better, [`at_least_as_good`]) with a success status with each back-end
/// (the count may only grow), printing every miss and every result below f*.
pub fn assert_reached(set: &[Entry], expected: usize) {
    let out = solve_all(set);
    let (mut nd, mut ns) = (0, 0);
    for o in &out {
        let (d, s) = (o.ok(&o.dense), o.ok(&o.sparse));
        nd += d as usize;
        ns += s as usize;
        if d && !reaches(o.dense.objective, o.f_star) {
            eprintln!(
                "{}: f = {:.10e} below f* = {:.10e}",
                o.name, o.dense.objective, o.f_star
            );
        }
        if !d || !s {
            eprintln!(
                "{}: dense {:?} f = {:.10e} ({} it), sparse {:?} f = {:.10e} ({} it), f* = {:.10e}",
                o.name,
                o.dense.status,
                o.dense.objective,
                o.dense.stats.iterations,
                o.sparse.status,
                o.sparse.objective,
                o.sparse.stats.iterations,
                o.f_star
            );
        }
    }
    eprintln!(
        "{nd}/{} dense, {ns}/{} sparse at the literature optimum",
        out.len(),
        out.len()
    );
    assert!(
        nd >= expected && ns >= expected,
        "dense {nd}, sparse {ns} of {} reach f*; expected at least {expected}",
        out.len()
    );
}

/// One set of problems with published `x*`: `all()` (the benchmark's
/// `(name, problem, f*)` triples) and `entries()`.
macro_rules! hs_set {
    ($($t:ident: $p:expr => $f:expr, [$($xs:expr),* $(,)?] $(at $fx:expr)?;)*) => {
        /// Every problem of this file with its published optimum and point.
        pub fn entries() -> Vec<common::set::Entry> {
            vec![$(common::set::Entry {
                name: stringify!($t),
                nlp: Box::new(solver::AutoDiff::new($p)),
                f_star: $f,
                x_star: vec![$($xs as f64),*],
                f_at_x_star: [$f $(, $fx)?][[$f $(, $fx)?].len() - 1],
            },)*]
        }
        /// Every problem of this file: `(name, problem, optimum)`.
        #[allow(dead_code)]
        pub fn all() -> Vec<(&'static str, Box<dyn solver::Nlp>, f64)> {
            entries().into_iter().map(|e| (e.name, e.nlp, e.f_star)).collect()
        }
    };
}
