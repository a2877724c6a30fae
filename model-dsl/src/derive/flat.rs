//! The flatness check and the flat inverse (seed eqs (19)–(25)), for the Sangwan–Agrawal
//! class of two-coordinate models with one unactuated coordinate `k` (the class checked,
//! exactly; `models/README.md` states it for users):
//!
//! 1. row `k` of `D` is constant, so `D_k·q̈ = −h_k`;
//! 2. `h_k` has no velocity terms and depends on one coordinate `q_j` through an invertible
//!    function (`solve_for`);
//! 3. the declared output is proportional to `D_k·q` (plus a constant): `y = c D_k·q + y₀`.
//!
//! Then `ÿ = −c h_k(q_j)` gives `q_j(ÿ)`, `y` gives the other coordinate, time derivatives
//! along `(y, ẏ, ÿ, y⁽³⁾, y⁽⁴⁾)` give `q̇, q̈`, and the actuated rows give `u`.

use super::calc::{acc, coord_deps, dt, dt_flat, flat_names, vel};
use super::euler_lagrange::Dynamics;
use crate::expr::{Arena, Id};
use crate::model::Mechanism;
use std::collections::HashMap;

/// The flat output and the flat inverse, symbolically.
#[derive(Clone, Debug)]
pub struct FlatMap {
    /// Names `y, y1, y2, y3, y4`.
    pub names: [String; 5],
    /// The output `y(q)`.
    pub output: Id,
    /// `[y, ẏ, ÿ, y⁽³⁾]` in terms of `(q, q̇)`, using the dynamics.
    pub derivatives: [Id; 4],
    /// `q` in terms of the flat output's derivatives.
    pub q: Vec<Id>,
    /// `q̇`.
    pub dq: Vec<Id>,
    /// `q̈`.
    pub ddq: Vec<Id>,
    /// Inputs `u`.
    pub u: Vec<Id>,
}

fn show(arena: &Arena, e: Id) -> String {
    arena.display(e, Default::default()).to_string()
}

/// A hint when `e` is symbolically not constant in `q` but numerically looks it (at the
/// default parameters): then the simplifier, not the model, is the problem.
fn numeric_hint(arena: &mut Arena, m: &Mechanism, e: Id) -> &'static str {
    let n = m.coords.len();
    let grads: Vec<Id> = m.coords.iter().map(|q| arena.diff(e, q)).collect();
    for k in 0..4 {
        let q: Vec<f64> = (0..n)
            .map(|i| 0.29 + 0.77 * k as f64 - 0.51 * i as f64)
            .collect();
        let dq: Vec<f64> = (0..n)
            .map(|i| -0.4 + 0.3 * k as f64 + 0.2 * i as f64)
            .collect();
        let env = super::env_f64(m, &q, &dq, &[]);
        for &g in &grads {
            match arena.eval::<f64>(g, &env) {
                Ok(v) if v.abs() < 1e-12 => {}
                _ => return "",
            }
        }
    }
    " (numerically it looks constant: the simplifier could not prove it)"
}

/// Check flatness of the declared output and derive the flat inverse; the error names the
/// failing condition.
pub fn flat(arena: &mut Arena, m: &Mechanism, dynamics: &Dynamics) -> Result<FlatMap, String> {
    let (yname, y, _) = m
        .flat
        .clone()
        .ok_or("no flat output declared (`flat y = ...`)")?;
    let n = m.coords.len();
    let nu = m.inputs.len();
    let unact: Vec<usize> = (0..n)
        .filter(|&i| m.inputs.iter().all(|inp| inp.column[i] == 0.0))
        .collect();
    // Each input must act alone on some coordinate's row (then u is read off that row).
    let mut rows = Vec::with_capacity(nu);
    for (k, inp) in m.inputs.iter().enumerate() {
        let row = (0..n).find(|&i| {
            inp.column[i] != 0.0
                && m.inputs
                    .iter()
                    .enumerate()
                    .all(|(l, o)| l == k || o.column[i] == 0.0)
        });
        match row {
            Some(i) => rows.push((i, inp.column[i])),
            None => {
                return Err(format!(
                    "the flatness check needs each input to act alone on one coordinate; `{}` \
                     acts on {} together with other inputs (choose coordinates in which the \
                     motor drives one of them, e.g. a relative angle)",
                    inp.name, inp.acts_on
                ));
            }
        }
    }
    if unact.len() != 1 {
        return Err(format!(
            "the flatness check needs exactly one unactuated coordinate, found {}",
            unact.len()
        ));
    }
    if n != 2 {
        return Err(format!(
            "this section's flat inverse is derived for models with two coordinates and one \
             input; this one has {n} coordinates and {nu} inputs, so its flat output has {nu} \
             components: the flatness class (printed by `flatwalk derive`) checks them and \
             gives the inverse in closed form where it can; at run time it is computed by \
             Newton"
        ));
    }
    let k = unact[0];
    let qk = &m.coords[k];
    // 1. Constant unactuated row of D.
    for j in 0..n {
        let d = dynamics.mass[k * n + j];
        let deps = coord_deps(arena, d, &m.coords);
        if !deps.is_empty() {
            let hint = numeric_hint(arena, m, d);
            return Err(format!(
                "the unactuated row of the mass matrix is not constant: D[{k}][{j}] = {} depends on {}{hint}",
                show(arena, d),
                deps.join(", ")
            ));
        }
    }
    // 2. No velocity terms in h_k.
    let hk = dynamics.bias[k];
    for q in &m.coords {
        if arena.depends_on(hk, &vel(q)) {
            return Err(format!(
                "h[{k}] = {} depends on the velocity {}",
                show(arena, hk),
                vel(q)
            ));
        }
    }
    // 3. Output proportional to D_k·q.
    let dkk = dynamics.mass[k * n + k];
    let dyk = arena.diff(y, qk);
    for (j, q) in m.coords.iter().enumerate() {
        let dyj = arena.diff(y, q);
        if !coord_deps(arena, dyj, &m.coords).is_empty() {
            return Err(format!(
                "the output {yname} = {} is not linear in the coordinates",
                show(arena, y)
            ));
        }
        let lhs = arena.mul(dyj, dkk);
        let rhs = arena.mul(dynamics.mass[k * n + j], dyk);
        let diff = arena.sub(lhs, rhs);
        let diff = arena.simplify(diff);
        if !arena.is_zero(diff) || arena.is_zero(dyk) {
            let mut dq = arena.int(0);
            for (i, qi) in m.coords.iter().enumerate() {
                let s = arena.sym(qi);
                let t = arena.mul(dynamics.mass[k * n + i], s);
                dq = arena.add(dq, t);
            }
            let dq = arena.simplify(dq);
            return Err(format!(
                "the output {yname} = {} is not proportional to the unactuated row of D: D[{k}]·q = {}",
                show(arena, y),
                show(arena, dq)
            ));
        }
    }
    // ÿ = c D_k·q̈ = −c h_k, c = (∂y/∂q_k)/D_kk.
    let c = arena.div(dyk, dkk);
    let nh = arena.neg(hk);
    let ydd = arena.mul(c, nh);
    let ydd = arena.simplify(ydd);
    let deps = coord_deps(arena, ydd, &m.coords);
    if deps.len() != 1 {
        return Err(format!(
            "the unactuated gravity term h[{k}] = {} must depend on exactly one coordinate, it depends on {}",
            show(arena, hk),
            if deps.is_empty() {
                "none".to_string()
            } else {
                deps.join(" and ")
            }
        ));
    }
    let j = m.coords.iter().position(|q| *q == deps[0]).unwrap_or(0);
    let o = 1 - j;
    let names = flat_names(&yname);
    let ydd_sym = arena.sym(&names[2]);
    let qj = arena.solve_for(ydd, &m.coords[j], ydd_sym).ok_or_else(|| {
        format!(
            "cannot invert {} = {} for {}",
            names[2],
            show(arena, ydd),
            m.coords[j]
        )
    })?;
    let qj = arena.simplify(qj);
    let y_sym = arena.sym(&names[0]);
    let y_with_qj = arena.subst(y, &m.coords[j], qj);
    let qo = arena
        .solve_for(y_with_qj, &m.coords[o], y_sym)
        .ok_or_else(|| {
            format!(
                "the output {yname} = {} does not determine {}",
                show(arena, y),
                m.coords[o]
            )
        })?;
    let qo = arena.simplify(qo);
    let mut q = vec![qj; 2];
    q[j] = qj;
    q[o] = qo;
    let dq: Vec<Id> = q.iter().map(|&e| dt_flat(arena, e, &names)).collect();
    let ddq: Vec<Id> = dq.iter().map(|&e| dt_flat(arena, e, &names)).collect();
    let mut map = HashMap::new();
    for i in 0..n {
        map.insert(m.coords[i].clone(), q[i]);
        map.insert(vel(&m.coords[i]), dq[i]);
        map.insert(acc(&m.coords[i]), ddq[i]);
    }
    let mut u = Vec::new();
    for &(idx, b) in &rows {
        let mut row = dynamics.bias[idx];
        for i in 0..n {
            let a = arena.sym(&acc(&m.coords[i]));
            let t = arena.mul(dynamics.mass[idx * n + i], a);
            row = arena.add(row, t);
        }
        if b != 1.0 {
            let bi = arena.num(b);
            row = arena.div(row, bi);
        }
        let s = arena.subst_map(row, &map);
        u.push(arena.simplify(s));
    }
    let yd = dt(arena, y, &m.coords);
    let y3 = dt(arena, ydd, &m.coords);
    Ok(FlatMap {
        names,
        output: y,
        derivatives: [y, yd, ydd, y3],
        q,
        dq,
        ddq,
        u,
    })
}
