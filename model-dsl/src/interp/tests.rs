//! The lowered programs against the tapes they come from, on every model file
//! in `models/`, in each scalar the planner uses.

use super::{Compiled, Interpreted};
use crate::runtime::{Model, Scalar};
use num_dual::{Dual, Dual64, HyperDual64};

fn model_files() -> Vec<std::path::PathBuf> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "model"))
        .collect();
    v.sort();
    assert!(v.len() >= 10, "model files: {v:?}");
    v
}

/// Relative agreement to 1e-12 (NaN agrees with NaN).
fn close(a: f64, b: f64) -> bool {
    (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-300)
}

/// The parts of a scalar, real part first.
trait Parts: Scalar {
    fn parts(&self) -> Vec<f64>;
    fn seed(v: f64, k: usize) -> Self;
}
impl Parts for f64 {
    fn parts(&self) -> Vec<f64> {
        vec![*self]
    }
    fn seed(v: f64, _: usize) -> Self {
        v
    }
}
impl Parts for Dual64 {
    fn parts(&self) -> Vec<f64> {
        vec![self.re, self.eps]
    }
    fn seed(v: f64, k: usize) -> Self {
        Dual64::new(v, 0.3 + 0.1 * k as f64)
    }
}
impl Parts for HyperDual64 {
    fn parts(&self) -> Vec<f64> {
        vec![self.re, self.eps1, self.eps2, self.eps1eps2]
    }
    fn seed(v: f64, k: usize) -> Self {
        HyperDual64::new(v, 0.3 + 0.1 * k as f64, (k % 3) as f64, 0.2)
    }
}
impl Parts for Dual<HyperDual64> {
    fn parts(&self) -> Vec<f64> {
        let mut p = self.re.parts();
        p.extend(self.eps.parts());
        p
    }
    fn seed(v: f64, k: usize) -> Self {
        Dual::new(
            HyperDual64::seed(v, k),
            HyperDual64::seed(0.5 - 0.1 * k as f64, k + 1),
        )
    }
}

fn agree<D: Parts>(what: &str, c: &Compiled, params: &[(String, f64)], at: [&[D]; 4]) {
    let fast = c.eval(at[0], at[1], at[2], at[3]);
    let slow = c.eval_tape(params, at[0], at[1], at[2], at[3]);
    assert_eq!(fast.len(), slow.len(), "{what}");
    for (k, (a, b)) in fast.iter().zip(&slow).enumerate() {
        let (pa, pb) = (a.parts(), b.parts());
        for (x, y) in pa.iter().zip(&pb) {
            assert!(close(*x, *y), "{what}[{k}]: program {pa:?}, tape {pb:?}");
        }
    }
}

fn check<D: Parts>(name: &str, m: &mut Interpreted, point: usize) {
    let n = m.dof();
    let v = |k: usize, off: f64| 0.3 - 0.2 * k as f64 + 3.0 * (k % 2) as f64 + off;
    let p = point as f64 * 0.37;
    let q: Vec<D> = (0..n).map(|k| D::seed(v(k, p), k)).collect();
    let dq: Vec<D> = (0..n)
        .map(|k| D::seed(0.5 - 0.35 * k as f64 + p, k + 2))
        .collect();
    let ddq: Vec<D> = (0..n)
        .map(|k| D::seed(-0.4 + 0.3 * k as f64, k + 5))
        .collect();
    let y: Vec<D> = (0..5)
        .map(|k| D::seed(0.2 - 0.15 * k as f64 * (1.0 + p), k))
        .collect();
    let params = m.params.clone();
    let mut k = 0;
    m.each_compiled(&mut |c| {
        agree(&format!("{name} tape {k}"), c, &params, [&q, &dq, &ddq, &y]);
        k += 1;
    });
}

#[test]
fn programs_agree_with_their_tapes_on_every_model() {
    for path in model_files() {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let mut m = Interpreted::from_file(&path).unwrap();
        for point in 0..2 {
            check::<f64>(&name, &mut m, point);
            check::<Dual64>(&name, &mut m, point);
            check::<HyperDual64>(&name, &mut m, point);
            check::<Dual<HyperDual64>>(&name, &mut m, point);
        }
        // New parameter values are folded into new programs.
        let params = m.parameters();
        for (p, v) in &params {
            m.set_parameter(p, v * 1.1 + 0.05).unwrap();
        }
        check::<f64>(&name, &mut m, 0);
        check::<HyperDual64>(&name, &mut m, 1);
    }
}

#[test]
fn a_changed_parameter_changes_the_results() {
    let mut m = Interpreted::from_source("compass.model", crate::COMPASS_SOURCE).unwrap();
    let q = [0.1, 3.0];
    let before = m.mass_matrix(&q);
    m.set_parameter("mh", 20.0).unwrap();
    let after = m.mass_matrix(&q);
    assert!(
        (after[0] - before[0] - 10.0f64).abs() < 1e-12,
        "{before:?} {after:?}"
    );
}

#[test]
fn parameters_fold_into_few_instructions() {
    // Compass's mass matrix: every coefficient is a parameter product, so only
    // the cosine of q2 and the terms in it remain.
    let m = Interpreted::from_source("compass.model", crate::COMPASS_SOURCE).unwrap();
    assert!(
        m.mass.program.len() * 2 <= m.mass.tape.len(),
        "{} instructions for {} tape ops",
        m.mass.program.len(),
        m.mass.tape.len()
    );
}

#[test]
fn registers_are_reused_once_their_values_are_dead() {
    // The five-link walker's programs: a register per instruction was the
    // old file; with registers reused after a value's last read, each needs
    // at most two thirds of that (measured: bias 73 for 126, mass matrix 20
    // for 53, ground reaction 87 for 155), and the results are unchanged
    // (`programs_agree_with_their_tapes_on_every_model`).
    let m = Interpreted::from_file(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/kneed_biped.model"),
    )
    .unwrap();
    for (what, c) in [
        ("bias", &m.bias),
        ("mass", &m.mass),
        ("ground_reaction", &m.ground_reaction),
    ] {
        let (n, regs) = (c.program.len(), c.program.registers());
        assert!(n > 40, "{what}: {n} instructions");
        assert!(
            regs * 3 <= n * 2,
            "{what}: {regs} registers for {n} instructions"
        );
    }
}

#[test]
fn the_merged_dynamics_program_gives_the_mass_matrix_and_bias() {
    // One program for D and h (what collocation's accelerations call) against
    // the two programs, on every model file, before and after a parameter change.
    for path in model_files() {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let mut m = Interpreted::from_file(&path).unwrap();
        let n = m.dof();
        for round in 0..2 {
            let q: Vec<HyperDual64> = (0..n)
                .map(|k| HyperDual64::new(0.3 - 0.2 * k as f64, 0.1 * k as f64, 0.7, 0.0))
                .collect();
            let dq: Vec<HyperDual64> = (0..n)
                .map(|k| HyperDual64::new(0.5 - 0.35 * k as f64, 0.2, 0.1 * k as f64, 0.0))
                .collect();
            let (d, h) = m.mass_matrix_and_bias(&q, &dq);
            let (d0, h0) = (m.mass_matrix(&q), m.bias(&q, &dq));
            assert_eq!((d.len(), h.len()), (n * n, n), "{name}");
            for (a, b) in d.iter().chain(&h).zip(d0.iter().chain(&h0)) {
                for (x, y) in [
                    (a.re, b.re),
                    (a.eps1, b.eps1),
                    (a.eps2, b.eps2),
                    (a.eps1eps2, b.eps1eps2),
                ] {
                    assert!(
                        (x - y).abs() <= 1e-13 * (1.0 + y.abs()),
                        "{name} round {round}: {x} vs {y}"
                    );
                }
            }
            for (p, v) in m.parameters() {
                m.set_parameter(&p, v * 1.1 + 0.05).unwrap();
            }
        }
    }
}
