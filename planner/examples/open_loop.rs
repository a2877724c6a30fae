//! Why a collocation gait's open-loop re-simulation deviates: replays the planned
//! `u(t)` of a stage file (a) from the start state over the whole step (single
//! shooting, what verification does), (b) from the planned state at every node over
//! one interval (what the defects claim), and (c) measures the open-loop flow's
//! amplification, the largest singular value of `∂z(T)/∂z(0)` under the planned
//! input (finite differences). If (b) is small and (a) ≈ (b) × (c), the deviation is
//! the walker's open-loop instability, not the transcription.
//!
//! `cargo run --release -p planner --features examples --example open_loop -- \
//!   models/kneed_biped.model plan-out/collocation1.json`

use model_dsl::Interpreted;
use model_dsl::runtime::Model;
use planner::collocation::dynamics::accelerations;
use planner::collocation::interp::Interpolant;
use planner::collocation::{Layout, Scheme};

fn rk4<M: Model>(m: &M, ip: &Interpolant, t0: f64, z0: &[f64], t1: f64, steps: usize) -> Vec<f64> {
    let n = m.dof();
    let f = |t: f64, z: &[f64]| -> Vec<f64> {
        let (_, u) = ip.eval(t);
        let dd = accelerations(m, &z[..n], &z[n..], &u).unwrap_or(vec![f64::NAN; n]);
        z[n..].iter().copied().chain(dd).collect()
    };
    let h = (t1 - t0) / steps as f64;
    let mut z = z0.to_vec();
    for k in 0..steps {
        let t = t0 + k as f64 * h;
        let add = |a: &[f64], b: &[f64], s: f64| -> Vec<f64> {
            a.iter().zip(b).map(|(x, y)| x + s * y).collect()
        };
        let k1 = f(t, &z);
        let k2 = f(t + h / 2.0, &add(&z, &k1, h / 2.0));
        let k3 = f(t + h / 2.0, &add(&z, &k2, h / 2.0));
        let k4 = f(t + h, &add(&z, &k3, h));
        for i in 0..z.len() {
            z[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    z
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Largest singular value of a square matrix (power iteration on AᵀA).
fn sigma_max(a: &[Vec<f64>]) -> f64 {
    let n = a.len();
    let mut v = vec![1.0; n];
    let mut s = 0.0;
    for _ in 0..500 {
        let av: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| a[i][j] * v[j]).sum())
            .collect();
        let atav: Vec<f64> = (0..n)
            .map(|j| (0..n).map(|i| a[i][j] * av[i]).sum())
            .collect();
        let norm = atav.iter().map(|x| x * x).sum::<f64>().sqrt();
        s = norm.sqrt();
        v = atav.iter().map(|x| x / norm).collect();
    }
    s
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [model, stage] = &args[..] else {
        eprintln!("usage: open_loop MODEL.model STAGE.json");
        std::process::exit(2);
    };
    let m = Interpreted::from_file(model).expect("model");
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(stage).expect("stage file")).expect("json");
    let x: Vec<f64> = serde_json::from_value(j["x"].clone()).expect("x");
    let intervals = j["intervals"].as_u64().expect("intervals") as usize;
    let layout = Layout {
        dof: m.dof(),
        inputs: m.inputs().len(),
        intervals,
        scheme: Scheme::HermiteSimpson,
        reversal: 0,
    };
    assert_eq!(layout.n_vars(), x.len(), "layout does not match x");
    let ip = Interpolant::new(&m, layout, &x).expect("interpolant");
    let period = ip.period();
    let steps = 20_000;
    let z0 = ip.eval(0.0).0;
    // (a) single shooting.
    let mut worst_a: f64 = 0.0;
    let pieces = 200;
    let mut z = z0.clone();
    for k in 0..pieces {
        let (t0, t1) = (
            period * k as f64 / pieces as f64,
            period * (k + 1) as f64 / pieces as f64,
        );
        z = rk4(&m, &ip, t0, &z, t1, steps / pieces);
        worst_a = worst_a.max(dist(&z, &ip.eval(t1).0));
    }
    // (b) one interval from each planned node.
    let mut worst_b: f64 = 0.0;
    let mut t = 0.0;
    for k in 0..intervals {
        let (_, h) = ip.interval(k);
        let za = ip.eval(t).0;
        let zb = rk4(&m, &ip, t, &za, t + h, steps / intervals);
        worst_b = worst_b.max(dist(&zb, &ip.eval(t + h).0));
        t += h;
    }
    // (c) amplification of the open-loop flow over the step.
    let eps = 1e-6;
    let n2 = z0.len();
    let base = rk4(&m, &ip, 0.0, &z0, period, steps / 4);
    let mut phi = vec![vec![0.0; n2]; n2];
    for c in 0..n2 {
        let mut zp = z0.clone();
        zp[c] += eps;
        let e = rk4(&m, &ip, 0.0, &zp, period, steps / 4);
        for r in 0..n2 {
            phi[r][c] = (e[r] - base[r]) / eps;
        }
    }
    println!(
        "T = {period:.4}, N = {intervals}\n(a) single-shooting max deviation {worst_a:.3e}\n\
         (b) per-interval max deviation   {worst_b:.3e}\n\
         (c) open-loop amplification σmax(∂z(T)/∂z(0)) = {:.3e}",
        sigma_max(&phi)
    );
}
