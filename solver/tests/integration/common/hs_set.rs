//! The whole Hock–Schittkowski set, for the benchmark (`benches/hs.rs`) and
//! the trace example (`examples/hs_trace.rs`), which both include this file
//! with `#[path]`: every family file's `all()` in one list.

#[allow(dead_code)]
#[path = "../hs_bounds.rs"]
mod hs_bounds;
#[allow(dead_code)]
#[path = "../hs_equality.rs"]
mod hs_equality;
#[allow(dead_code)]
#[path = "../hs_hard.rs"]
mod hs_hard;
#[allow(dead_code)]
#[path = "../hs_inequality.rs"]
mod hs_inequality;
#[allow(dead_code)]
#[path = "../hs_more_a.rs"]
mod hs_more_a;
#[allow(dead_code)]
#[path = "../hs_more_b.rs"]
mod hs_more_b;
#[allow(dead_code)]
#[path = "../hs_more_c.rs"]
mod hs_more_c;

/// A problem with its name and its literature optimum.
pub type Entry = (&'static str, Box<dyn solver::Nlp>, f64);

/// Literature optima where the tests assert another minimiser (the one
/// reached from the standard start): hs002 (x* = (1.2244, 1.5)), hs016
/// (x* = (0.5, 0.25)), hs020 (x* = (0.5, √3/2)).
const LITERATURE: [(&str, f64); 3] = [
    ("hs002", 0.0504261879),
    ("hs016", 0.25),
    ("hs020", 38.198729811),
];

/// Every problem of the set, sorted by name, with the literature optimal
/// value (not the other local minimiser some tests hold a problem to).
pub fn all() -> Vec<Entry> {
    let mut all = hs_bounds::all();
    all.extend(hs_equality::all());
    all.extend(hs_inequality::all());
    all.extend(hs_hard::all());
    all.extend(hs_more_a::all());
    all.extend(hs_more_b::all());
    all.extend(hs_more_c::all());
    all.sort_by(|a, b| a.0.cmp(b.0));
    for (name, _, f_star) in all.iter_mut() {
        if let Some(&(_, lit)) = LITERATURE.iter().find(|(n, _)| n == name) {
            *f_star = lit;
        }
    }
    all
}
