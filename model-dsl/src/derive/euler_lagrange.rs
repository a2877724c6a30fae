//! Euler–Lagrange equations of the pinned (stance-foot) model:
//! `D(q) q̈ + h(q, q̇) = B u`, with `h = C(q, q̇) + G(q)`.

use super::calc::{dt, vel};
use crate::expr::{Arena, Id};
use crate::model::{Diagnostic, Mechanism};

/// The swing-phase dynamics, symbolically.
#[derive(Clone, Debug)]
pub struct Dynamics {
    /// Kinetic energy `T(q, q̇)`.
    pub kinetic: Id,
    /// Potential energy `V(q)`.
    pub potential: Id,
    /// Mass matrix `D(q)`, row-major `n×n`, `Dᵢⱼ = ∂²T/∂q̇ᵢ∂q̇ⱼ`.
    pub mass: Vec<Id>,
    /// Velocity terms `C(q, q̇)` (Coriolis and centrifugal).
    pub coriolis: Vec<Id>,
    /// Gravity terms `G(q) = ∂V/∂q`.
    pub gravity: Vec<Id>,
    /// Viscous damping terms `Σ c (∂s/∂q) ṡ` (zero without `damping`).
    pub damping: Vec<Id>,
    /// `h = C + G + damping`.
    pub bias: Vec<Id>,
    /// Input map `B`, row-major `n × n_u`.
    pub input_map: Vec<f64>,
}

/// Kinetic and potential energy of the bodies, with the base point fixed. The potential
/// is `Σ m g (e_up · p_com)` with `e_up = (sin γ, cos γ)` on a slope (see [`super::calc::up`]).
pub fn energies(arena: &mut Arena, m: &Mechanism) -> (Id, Id) {
    let mut t = arena.int(0);
    let mut v = arena.int(0);
    let half = arena.rational(1, 2);
    let up = super::calc::up(arena, m);
    for b in &m.bodies {
        let vx = dt(arena, b.com[0], &m.coords);
        let vz = dt(arena, b.com[1], &m.coords);
        let w = dt(arena, b.angle, &m.coords);
        let vx2 = arena.powi(vx, 2);
        let vz2 = arena.powi(vz, 2);
        let w2 = arena.powi(w, 2);
        let lin = arena.add(vx2, vz2);
        let lin = arena.mul(b.mass, lin);
        let rot = arena.mul(b.inertia, w2);
        let both = arena.add(lin, rot);
        let tb = arena.mul(half, both);
        t = arena.add(t, tb);
        let mg = arena.mul(b.mass, m.gravity);
        let hx = arena.mul(up[0], b.com[0]);
        let hz = arena.mul(up[1], b.com[1]);
        let height = arena.add(hx, hz);
        let vb = arena.mul(mg, height);
        v = arena.add(v, vb);
    }
    let v = arena.add(v, m.extra_potential);
    (arena.simplify(t), arena.simplify(v))
}

/// Damping forces `Σ_d c_d (∂s_d/∂q) ṡ_d`, `ṡ = (∂s/∂q)·q̇` (Rayleigh `R = Σ c ṡ²/2`).
fn damping_terms(arena: &mut Arena, m: &Mechanism) -> Vec<Id> {
    let n = m.coords.len();
    let mut out = vec![arena.int(0); n];
    for d in &m.dampers {
        let sdot = dt(arena, d.quantity, &m.coords);
        let csdot = arena.mul(d.coefficient, sdot);
        for (i, o) in out.iter_mut().enumerate() {
            let g = arena.diff(d.quantity, &m.coords[i]);
            let t = arena.mul(g, csdot);
            *o = arena.add(*o, t);
        }
    }
    out.into_iter().map(|e| arena.simplify(e)).collect()
}

/// Derive the swing-phase dynamics. Fails (at the `coordinates` statement) when the mass
/// matrix is singular at the default parameters.
pub fn euler_lagrange(arena: &mut Arena, m: &Mechanism) -> Result<Dynamics, Diagnostic> {
    let n = m.coords.len();
    let (kinetic, potential) = energies(arena, m);
    let mut mass = Vec::with_capacity(n * n);
    let mut momenta = Vec::with_capacity(n);
    for i in 0..n {
        let p = arena.diff(kinetic, &vel(&m.coords[i]));
        momenta.push(p);
        for j in 0..n {
            let dij = arena.diff(p, &vel(&m.coords[j]));
            mass.push(arena.simplify(dij));
        }
    }
    let mut coriolis = Vec::with_capacity(n);
    let mut gravity = Vec::with_capacity(n);
    let mut bias = Vec::with_capacity(n);
    let damping = damping_terms(arena, m);
    for (i, &p) in momenta.iter().enumerate() {
        // d/dt ∂T/∂q̇ᵢ without the q̈ terms, minus ∂T/∂qᵢ.
        let mut c = arena.int(0);
        for j in 0..n {
            let dp = arena.diff(p, &m.coords[j]);
            let dq = arena.sym(&vel(&m.coords[j]));
            let t = arena.mul(dp, dq);
            c = arena.add(c, t);
        }
        let dtq = arena.diff(kinetic, &m.coords[i]);
        let c = arena.sub(c, dtq);
        let c = arena.simplify(c);
        let g = arena.diff(potential, &m.coords[i]);
        let g = arena.simplify(g);
        let h = arena.add(c, g);
        let h = arena.add(h, damping[i]);
        coriolis.push(c);
        gravity.push(g);
        bias.push(arena.simplify(h));
    }
    let nu = m.inputs.len();
    let mut input_map = vec![0.0; n * nu];
    for (k, inp) in m.inputs.iter().enumerate() {
        for i in 0..n {
            input_map[i * nu + k] = inp.column[i];
        }
    }
    check_regular(arena, m, &mass)?;
    Ok(Dynamics {
        kinetic,
        potential,
        mass,
        coriolis,
        gravity,
        damping,
        bias,
        input_map,
    })
}

/// The mass matrix must be invertible: a scaled pivoted Cholesky
/// ([`super::regular::check_spd`]) at a few coordinate values; regular if it
/// is positive definite at one of them.
fn check_regular(arena: &mut Arena, m: &Mechanism, mass: &[Id]) -> Result<(), Diagnostic> {
    use super::regular::{Regularity, check_spd};
    let n = m.coords.len();
    let mut dependent: Option<(Vec<usize>, f64)> = None;
    for k in 0..5 {
        let q = super::probe_configuration(n, k);
        let Some(a) = super::eval_matrix(arena, m, mass, &q) else {
            return Ok(());
        };
        match check_spd(&a, n) {
            Regularity::Regular { .. } | Regularity::NotFinite => return Ok(()),
            Regularity::Singular { coords, pivot } => dependent = Some((coords, pivot)),
        }
    }
    let (coords, pivot) = dependent.unwrap_or_default();
    let which = super::regular::dependent(&m.coords, &coords);
    let det = if n <= super::impact::MAX_SYMBOLIC_DET {
        let det = super::calc::det(arena, mass, n);
        format!("; det D = {}", arena.display(det, Default::default()))
    } else {
        String::new()
    };
    Err(m.diag(
        m.coords_span,
        format!(
            "singular mass matrix: {which} (D is not positive definite at any of 5 \
             configurations tried: scaled pivot {pivot:.1e}){det}"
        ),
    ))
}
