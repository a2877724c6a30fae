//! Timing of the symbolic engine (run with `--release`):
//! `cargo run --release -p model-dsl --example expr_bench`.
//!
//! Measures simplification + differentiation of the biped's Lagrangian, and
//! evaluation of a Tape (the interpreter's inner loop) in `f64` and `Dual64`.

use model_dsl::expr::{Arena, Id, Tape, parse_expr};
use num_dual::Dual64;
use std::hint::black_box;
use std::time::Instant;

fn main() {
    // Symbolic: Euler–Lagrange of biped2 (mass matrix, bias) from scratch.
    let reps = 20;
    let t0 = Instant::now();
    let mut roots: Vec<Id> = Vec::new();
    let mut arena = Arena::new();
    for _ in 0..reps {
        let mut a = Arena::new();
        let t = parse_expr(
            "(1/2)*2*(1/2 - eps)*((cos(q1)*dq1)^2 + (-sin(q1)*dq1)^2) + (1/2)*eps*dq1^2 + (1/2)*eps*(dq1 + dq2)^2",
            &mut a,
        )
        .unwrap();
        let v = parse_expr("2*(1/2 - eps)/(1 - 2*eps)*cos(q1)", &mut a).unwrap();
        let mut out = Vec::new();
        for x in ["dq1", "dq2"] {
            let tx = a.diff(t, x);
            for y in ["dq1", "dq2"] {
                out.push(a.diff(tx, y));
            }
        }
        for q in ["q1", "q2"] {
            out.push(a.diff(v, q));
        }
        // the flat inverse's u, the largest expression of the seed
        let u = parse_expr(
            "y2 - (1 - eps)/sqrt(1 - y2^2)*(y4 + y2*y3^2/(1 - y2^2)) + sin(q1 + q2)*cos(q1)",
            &mut a,
        )
        .unwrap();
        let du = a.diff(u, "y2");
        out.push(du);
        roots = out;
        arena = a;
    }
    let sym = t0.elapsed().as_secs_f64() / reps as f64;
    println!(
        "symbolic: Euler-Lagrange of biped2 + d/dy2 of u: {:.2} ms per run",
        sym * 1e3
    );

    let tape = Tape::with_inputs(
        &arena,
        &roots,
        &["q1", "q2", "dq1", "dq2", "eps", "y2", "y3", "y4"],
    )
    .unwrap();
    println!("tape: {} roots, {} slots", roots.len(), tape.len());
    let n = 2_000_000;
    let x = [0.1, 2.9, -0.3, 0.2, 0.07, 0.3, 0.1, 0.02];
    let mut slots = Vec::new();
    let mut out = Vec::new();
    let t1 = Instant::now();
    let mut acc = 0.0;
    for i in 0..n {
        let mut xi = x;
        xi[0] += (i % 7) as f64 * 1e-3;
        tape.eval_into(black_box(&xi), &mut slots, &mut out)
            .unwrap();
        acc += out[0] + out[6];
    }
    let f = t1.elapsed().as_secs_f64() / n as f64;
    println!(
        "tape eval f64: {:.1} ns per call ({:.2} ns per slot), checksum {acc:.3}",
        f * 1e9,
        f * 1e9 / tape.len() as f64
    );

    let xd: Vec<Dual64> = x
        .iter()
        .enumerate()
        .map(|(i, &v)| Dual64::new(v, if i == 0 { 1.0 } else { 0.0 }))
        .collect();
    let mut slots_d = Vec::new();
    let mut out_d = Vec::new();
    let m = 1_000_000;
    let t2 = Instant::now();
    let mut accd = 0.0;
    for _ in 0..m {
        tape.eval_into(black_box(&xd), &mut slots_d, &mut out_d)
            .unwrap();
        accd += out_d[4].eps;
    }
    let d = t2.elapsed().as_secs_f64() / m as f64;
    println!(
        "tape eval Dual64: {:.1} ns per call, checksum {accd:.3}",
        d * 1e9
    );
}
