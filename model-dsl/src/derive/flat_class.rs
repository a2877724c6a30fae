//! The flatness class of a model with any number of coordinates: a sufficient condition
//! (`models/README.md`, "Flatness class", states it with its derivation).
//!
//! A planar walker with coordinates `q`, one unactuated coordinate `q_u` (row `u` of `B`
//! zero, the other rows of full rank `n − 1`), kinetic energy independent of `q_u`, and no
//! damping on row `u`. Then `p_u = Σ_j D_uj q̇_j` obeys `ṗ_u = −∂V/∂q_u`. When the one-form
//! `Σ_j D_uj dq_j` is exact (`∂D_uj/∂q_k = ∂D_uk/∂q_j`; with `T` independent of `q_u` this
//! forces `D_uu` constant) and its coefficients are constant, it is `D_uu dφ` with
//! `φ = Σ_j D_uj q_j / D_uu`, and `y1 = φ(q)` has `ÿ1 = −(∂V/∂q_u)/D_uu`. With the other
//! outputs `y_k = q_k` for every actuated coordinate but one, `q_j`, the pair `(y1, ÿ1)`
//! fixes `(q_u, q_j)` where the Jacobian of `(φ, ∂V/∂q_u)` in `(q_u, q_j)` is regular; the
//! check pairs the first `q_j` (in coordinate order) whose Jacobian determinant is not
//! identically zero.
//!
//! A model outside the class is reported with the first condition that fails, never as
//! "not flat": the class is sufficient, not necessary. The check does not change
//! coordinates (absolute angles are not turned into relative ones).

use super::euler_lagrange::Dynamics;
use crate::expr::{Arena, Id};
use crate::model::Mechanism;

/// The condition that put a model outside the checked class.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reason {
    /// The model has no input.
    NoInput,
    /// The model has no `contact`: it is not a walker.
    NoContact,
    /// No row of `B` is zero: every coordinate is actuated (e.g. absolute angles).
    NoUnactuated,
    /// More than one row of `B` is zero, or the actuated rows do not have full rank.
    InputForm,
    /// Viscous damping acts on the unactuated coordinate's row.
    Damping,
    /// The kinetic energy depends on the unactuated coordinate.
    KineticDependsOnUnactuated,
    /// `D_uu` is not constant, so the one-form is not exact.
    DiagonalNotConstant,
    /// `∂D_uj/∂q_k ≠ ∂D_uk/∂q_j` for some `j, k`.
    NotExact,
    /// The form is exact but its coefficients are not constant (φ is not integrated).
    RowNotConstant,
    /// The Jacobian of `(φ, ∂V/∂q_u)` in `(q_u, q_j)` is identically singular for every `j`.
    Singular,
}

impl Reason {
    /// A stable machine key (JSON): `no_input`, `not_exact`, ….
    pub fn key(self) -> &'static str {
        match self {
            Reason::NoInput => "no_input",
            Reason::NoContact => "no_contact",
            Reason::NoUnactuated => "no_unactuated",
            Reason::InputForm => "input_form",
            Reason::Damping => "damping",
            Reason::KineticDependsOnUnactuated => "kinetic_depends_on_unactuated",
            Reason::DiagonalNotConstant => "diagonal_not_constant",
            Reason::NotExact => "not_exact",
            Reason::RowNotConstant => "row_not_constant",
            Reason::Singular => "singular",
        }
    }
}

/// How a declared `flat y = …` compares with the output the check found.
#[derive(Clone, Debug)]
pub struct Declared {
    /// The declared name (`y`).
    pub name: String,
    /// The declared expression.
    pub value: Id,
    /// The declared other components (`flat y1 = …, y2 = q3`): name and expression.
    pub others: Vec<(String, Id)>,
    /// `Ok(c)`: `dy = c dφ` with the constant `c ≠ 0` (and the other components are the
    /// class's, with a regular Jacobian); `Err`: the condition that fails.
    pub verdict: Result<Id, String>,
}

impl Declared {
    /// The declaration as written: `y = …` or `y1 = …, y2 = …`.
    fn text(&self, arena: &Arena) -> String {
        let show = |e: Id| arena.display(e, Default::default()).to_string();
        let mut v = vec![format!("{} = {}", self.name, show(self.value))];
        v.extend(
            self.others
                .iter()
                .map(|(n, e)| format!("{n} = {}", show(*e))),
        );
        v.join(", ")
    }
}

/// The flat output found by the check.
#[derive(Clone, Debug)]
pub struct FlatOutput {
    /// Index of the unactuated coordinate (`q1` in the models shipped).
    pub unactuated: usize,
    /// `D_uu` (constant).
    pub d_uu: Id,
    /// `y1 = φ(q) = Σ_j D_uj q_j / D_uu`.
    pub phi: Id,
    /// `∂V/∂q_u`.
    pub grad_v: Id,
    /// `ÿ1 = −(∂V/∂q_u)/D_uu`.
    pub ydd: Id,
    /// Index of the actuated coordinate `q_j` that `(y1, ÿ1)` fixes together with `q_u`.
    pub pair: usize,
    /// Determinant of the Jacobian of `(φ, ∂V/∂q_u)` in `(q_u, q_j)`; regular where nonzero.
    pub det: Id,
    /// The other components of the flat output: `y_k = q_k` for these indices.
    pub others: Vec<usize>,
    /// The declared output's verification (`None`: the model declares no `flat`).
    pub declared: Option<Declared>,
    /// The inverse in closed form, where the derivation isolates the pair, as two steps:
    /// the first of `(q_u, q_j)` that `ÿ1` depends on, in the symbols `ddy1` and the other
    /// coordinates, then the second from `φ = y1` in `y1`, the other coordinates and the
    /// first (`None`: computed by Newton at run time only). Found when `ÿ1` depends on one
    /// of the pair alone and `solve_for` inverts it (`asin` for a pendulum-like `ÿ1`).
    /// Indices in the order solved: `closed_order`.
    pub closed: Option<[Id; 2]>,
    /// The coordinates `closed` solves for, in its order.
    pub closed_order: [usize; 2],
}

/// The result of the check.
#[derive(Clone, Debug)]
pub enum FlatClass {
    /// In the checked class, with the flat output found.
    Flat(Box<FlatOutput>),
    /// Outside the checked class.
    Outside {
        /// The failing condition.
        reason: Reason,
        /// The condition in words, naming the entries involved.
        why: String,
    },
}

impl FlatClass {
    /// The flat output, if the model is in the class.
    pub fn output(&self) -> Option<&FlatOutput> {
        match self {
            FlatClass::Flat(f) => Some(f),
            FlatClass::Outside { .. } => None,
        }
    }

    /// The failing condition, if the model is outside the class.
    pub fn reason(&self) -> Option<Reason> {
        match self {
            FlatClass::Flat(_) => None,
            FlatClass::Outside { reason, .. } => Some(*reason),
        }
    }

    /// The classification in words, one statement a line (what `flatwalk derive` prints).
    pub fn lines(&self, arena: &Arena, m: &Mechanism) -> Vec<String> {
        let show = |e: Id| arena.display(e, Default::default()).to_string();
        let f = match self {
            FlatClass::Outside { why, .. } => {
                let mut v = vec![format!("outside the checked class: {why}")];
                if let Some((y, _, _)) = &m.flat {
                    v.push(format!(
                        "the declared output `{y}` is not verified (the class is a sufficient \
                         condition, not a necessary one)"
                    ));
                }
                return v;
            }
            FlatClass::Flat(f) => f,
        };
        let c = &m.coords;
        let (qu, qj) = (&c[f.unactuated], &c[f.pair]);
        let names: Vec<String> = (1..=1 + f.others.len()).map(|i| format!("y{i}")).collect();
        let mut values = vec![show(f.phi)];
        values.extend(f.others.iter().map(|&k| c[k].clone()));
        let mut v = vec![
            format!(
                "in the checked class: {qu} unactuated, T independent of {qu}, \
                 Σ_j D_{u}j dq_j = D_{u}{u} dφ with D_{u}{u} = {} constant",
                show(f.d_uu),
                u = f.unactuated + 1
            ),
            if names.len() == 1 {
                format!("flat output y1 = φ = {}", values[0])
            } else {
                format!(
                    "flat output ({}) = ({})",
                    names.join(", "),
                    values.join(", ")
                )
            },
            format!(
                "ÿ1 = −(∂V/∂{qu})/D_{u}{u} = {}",
                show(f.ydd),
                u = f.unactuated + 1
            ),
            format!(
                "(y1, ÿ1) fix ({qu}, {qj}) where det ∂(φ, ∂V/∂{qu})/∂({qu}, {qj}) = {} ≠ 0",
                show(f.det)
            ),
        ];
        if let Some([a, b]) = f.closed {
            let [i, j] = f.closed_order;
            v.push(format!(
                "closed form: {} = {}, then {} = {} (principal branches; elsewhere Newton from \
                 a nearby start)",
                c[i],
                show(a),
                c[j],
                show(b)
            ));
        }
        if let Some(d) = &f.declared {
            let text = d.text(arena);
            let rest: String = d
                .others
                .iter()
                .map(|(n, e)| format!(", {n} = {}", show(*e)))
                .collect();
            v.push(match &d.verdict {
                Ok(k) if arena.is_one(*k) => {
                    format!("declared `flat {text}` verified: d{} = dφ{rest}", d.name)
                }
                Ok(k) => format!(
                    "declared `flat {text}` verified: d{} = ({}) dφ{rest}",
                    d.name,
                    show(*k)
                ),
                Err(e) => format!("declared `flat {text}` does not match: {e}"),
            });
        }
        v
    }
}

/// Whether `e` vanishes: symbolically (simplified, or after trigonometric expansion), or,
/// failing that, `Some(hint)` when it is numerically zero at the probe configurations.
fn vanishes(arena: &mut Arena, m: &Mechanism, e: Id) -> Result<(), &'static str> {
    let s = arena.simplify(e);
    if arena.is_zero(s) || arena.is_identically_zero(s) {
        return Ok(());
    }
    let n = m.coords.len();
    for k in 0..4 {
        let q = super::probe_configuration(n, k);
        let env = super::env_f64(m, &q, &[], &[]);
        match arena.eval::<f64>(s, &env) {
            Ok(v) if v.abs() < 1e-12 => {}
            _ => return Err(""),
        }
    }
    Err(" (numerically it vanishes: the simplifier could not prove it)")
}

fn show(arena: &Arena, e: Id) -> String {
    arena.display(e, Default::default()).to_string()
}

/// Row-major `n × nu` matrix: a basis of `{w : wᵀ B = 0}` (Gauss–Jordan on `Bᵀ`).
pub(crate) fn left_null(b: &[f64], n: usize, nu: usize) -> Vec<Vec<f64>> {
    // a = Bᵀ, nu × n.
    let mut a: Vec<Vec<f64>> = (0..nu)
        .map(|k| (0..n).map(|i| b[i * nu + k]).collect())
        .collect();
    let mut pivots = Vec::new();
    let mut r = 0;
    for col in 0..n {
        let Some(p) = (r..nu).max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs())) else {
            break;
        };
        if a[p][col].abs() < 1e-12 {
            continue;
        }
        a.swap(r, p);
        let piv = a[r][col];
        a[r].iter_mut().for_each(|x| *x /= piv);
        for i in 0..nu {
            if i != r {
                let f = a[i][col];
                let row = a[r].clone();
                a[i].iter_mut().zip(&row).for_each(|(x, y)| *x -= f * y);
            }
        }
        pivots.push(col);
        r += 1;
    }
    (0..n)
        .filter(|c| !pivots.contains(c))
        .map(|free| {
            let mut w = vec![0.0; n];
            w[free] = 1.0;
            for (i, &pc) in pivots.iter().enumerate() {
                w[pc] = -a[i][free];
            }
            w
        })
        .collect()
}

/// `w · q` in words: `th1 + th2 + th3`, `q1 - 2*q3`.
fn combination(w: &[f64], coords: &[String]) -> String {
    let mut s = String::new();
    for (c, q) in w.iter().zip(coords) {
        if c.abs() < 1e-12 {
            continue;
        }
        let sign = if *c < 0.0 { "-" } else { "+" };
        if s.is_empty() {
            if *c < 0.0 {
                s.push('-');
            }
        } else {
            s.push_str(&format!(" {sign} "));
        }
        if (c.abs() - 1.0).abs() > 1e-12 {
            s.push_str(&format!("{}*", c.abs()));
        }
        s.push_str(q);
    }
    s
}

fn outside(reason: Reason, why: String) -> FlatClass {
    FlatClass::Outside { reason, why }
}

/// Exactness of `Σ_j row[j] dq_j` with `row[u]` the diagonal entry, `T` already known
/// independent of `q_u`: the first failing condition. `D_uu` must be constant
/// (`∂D_uu/∂q_k = ∂D_uk/∂q_u = 0`), then `∂D_uj/∂q_k = ∂D_uk/∂q_j` for `j < k`.
pub fn exactness(
    arena: &mut Arena,
    m: &Mechanism,
    u: usize,
    row: &[Id],
) -> Result<(), (Reason, String)> {
    let c = &m.coords;
    let n = c.len();
    let e = |i: usize| format!("D_{}{}", u + 1, i + 1);
    for k in (0..n).filter(|&k| k != u) {
        let d = arena.diff(row[u], &c[k]);
        if let Err(hint) = vanishes(arena, m, d) {
            return Err((
                Reason::DiagonalNotConstant,
                format!(
                    "{} = {} is not constant: it depends on {}{hint}, so Σ_j D_{}j dq_j is not \
                     exact (∂{}/∂{} ≠ ∂{}/∂{} = 0)",
                    e(u),
                    show(arena, row[u]),
                    c[k],
                    u + 1,
                    e(u),
                    c[k],
                    e(k),
                    c[u]
                ),
            ));
        }
    }
    for j in (0..n).filter(|&j| j != u) {
        for k in (j + 1..n).filter(|&k| k != u) {
            let a = arena.diff(row[j], &c[k]);
            let b = arena.diff(row[k], &c[j]);
            let d = arena.sub(a, b);
            if let Err(hint) = vanishes(arena, m, d) {
                return Err((
                    Reason::NotExact,
                    format!(
                        "Σ_j D_{}j dq_j is not exact: ∂{}/∂{} ≠ ∂{}/∂{} ({} against {}){hint}",
                        u + 1,
                        e(j),
                        c[k],
                        e(k),
                        c[j],
                        show(arena, a),
                        show(arena, b)
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Classify a derived model (see the module documentation for the class).
pub fn classify(arena: &mut Arena, m: &Mechanism, dy: &Dynamics) -> FlatClass {
    let c = &m.coords;
    let n = c.len();
    let nu = m.inputs.len();
    if nu == 0 {
        return outside(Reason::NoInput, "the model has no input".into());
    }
    if m.contact.is_none() {
        return outside(
            Reason::NoContact,
            "the model has no `contact`: it is not a walker (the class is of walkers)".into(),
        );
    }
    let b = &dy.input_map;
    let zero: Vec<usize> = (0..n)
        .filter(|&i| (0..nu).all(|k| b[i * nu + k] == 0.0))
        .collect();
    let null = left_null(b, n, nu);
    match zero.as_slice() {
        [] => {
            let dirs: Vec<String> = null.iter().map(|w| combination(w, c)).collect();
            let dirs = if dirs.is_empty() {
                "none: B has full rank".to_string()
            } else {
                dirs.join(", ")
            };
            return outside(
                Reason::NoUnactuated,
                format!(
                    "no coordinate is unactuated: no row of B is zero (the unactuated \
                     combination is {dirs}); the check does not change coordinates, so \
                     absolute angles are not made relative"
                ),
            );
        }
        [_] if null.len() == 1 => {}
        [_] => {
            return outside(
                Reason::InputForm,
                format!(
                    "B's rows for the actuated coordinates have rank {} < n − 1 = {}",
                    n - null.len(),
                    n - 1
                ),
            );
        }
        more => {
            let names: Vec<&str> = more.iter().map(|&i| c[i].as_str()).collect();
            return outside(
                Reason::InputForm,
                format!(
                    "{} coordinates are unactuated ({}): the class has exactly one, with B's \
                     other rows of full rank",
                    more.len(),
                    names.join(", ")
                ),
            );
        }
    }
    let u = zero[0];
    let qu = &c[u];
    if let Err(hint) = vanishes(arena, m, dy.damping[u]) {
        return outside(
            Reason::Damping,
            format!(
                "viscous damping acts on {qu}'s row ({}){hint}: the momentum conjugate to {qu} \
                 is not driven by gravity alone",
                show(arena, dy.damping[u])
            ),
        );
    }
    for i in 0..n {
        for j in i..n {
            let e = dy.mass[i * n + j];
            let d = arena.diff(e, qu);
            if let Err(hint) = vanishes(arena, m, d) {
                return outside(
                    Reason::KineticDependsOnUnactuated,
                    format!(
                        "T depends on {qu}: D_{}{} = {} depends on {qu}{hint}; the check does \
                         not change coordinates",
                        i + 1,
                        j + 1,
                        show(arena, e)
                    ),
                );
            }
        }
    }
    let row: Vec<Id> = (0..n).map(|j| dy.mass[u * n + j]).collect();
    if let Err((reason, why)) = exactness(arena, m, u, &row) {
        return outside(reason, why);
    }
    for (j, &e) in row.iter().enumerate() {
        for q in c {
            let d = arena.diff(e, q);
            if vanishes(arena, m, d).is_err() {
                return outside(
                    Reason::RowNotConstant,
                    format!(
                        "Σ_j D_{}j dq_j is exact but D_{}{} = {} is not constant (it depends on \
                         {q}); the check builds φ for a constant row only",
                        u + 1,
                        u + 1,
                        j + 1,
                        show(arena, e)
                    ),
                );
            }
        }
    }
    let d_uu = row[u];
    // φ = q_u + Σ_{j≠u} (D_uj/D_uu) q_j, each coefficient simplified on its own.
    let mut phi = arena.sym(qu);
    for (j, &e) in row.iter().enumerate().filter(|&(j, _)| j != u) {
        let k = arena.div(e, d_uu);
        let k = arena.simplify(k);
        let s = arena.sym(&c[j]);
        let t = arena.mul(k, s);
        phi = arena.add(phi, t);
    }
    let grad_v = arena.diff(dy.potential, qu);
    let grad_v = arena.simplify(grad_v);
    let ydd = arena.div(grad_v, d_uu);
    let ydd = arena.neg(ydd);
    let ydd = arena.simplify(ydd);
    let phi_u = arena.diff(phi, qu);
    let gv_u = arena.diff(grad_v, qu);
    let det_for = |arena: &mut Arena, j: usize| {
        let phi_j = arena.diff(phi, &c[j]);
        let gv_j = arena.diff(grad_v, &c[j]);
        let a = arena.mul(phi_u, gv_j);
        let b = arena.mul(phi_j, gv_u);
        let det = arena.sub(a, b);
        let det = arena.simplify(det);
        vanishes(arena, m, det).is_err().then_some(det)
    };
    // A declared vector output names the other components, and so the pair; it is used
    // if its components are the class's and its Jacobian is regular.
    let declared_pair = (!m.flat_others.is_empty()).then(|| {
        declared_others(arena, m, u).and_then(|(pair, _)| {
            det_for(arena, pair).map(|det| (pair, det)).ok_or_else(|| {
                format!(
                    "with those components, (y1, ÿ1) must fix ({qu}, {}), but det ∂(φ, \
                     ∂V/∂{qu})/∂({qu}, {}) vanishes identically",
                    c[pair], c[pair]
                )
            })
        })
    });
    let found = declared_pair.clone().and_then(Result::ok).or_else(|| {
        (0..n)
            .filter(|&j| j != u)
            .find_map(|j| det_for(arena, j).map(|det| (j, det)))
    });
    let Some((pair, det)) = found else {
        let tried: Vec<&str> = (0..n).filter(|&j| j != u).map(|j| c[j].as_str()).collect();
        return outside(
            Reason::Singular,
            format!(
                "the Jacobian of (φ, ∂V/∂{qu}) in ({qu}, q_j) is singular identically for every \
                 q_j in {{{}}}: φ = {}, ∂V/∂{qu} = {}",
                tried.join(", "),
                show(arena, phi),
                show(arena, grad_v)
            ),
        );
    };
    let others: Vec<usize> = (0..n).filter(|&k| k != u && k != pair).collect();
    let (closed, closed_order) = match closed_form(arena, m, phi, ydd, [u, pair]) {
        Some((v, order)) => (Some(v), order),
        None => (None, [u, pair]),
    };
    let declared = m.flat.clone().map(|(name, value, _)| Declared {
        verdict: verify_declared(arena, m, u, phi, value).and_then(|k| match &declared_pair {
            Some(Err(e)) => Err(e.clone()),
            _ => Ok(k),
        }),
        others: m
            .flat_others
            .iter()
            .map(|(n, e, _)| (n.clone(), *e))
            .collect(),
        name,
        value,
    });
    FlatClass::Flat(Box::new(FlatOutput {
        unactuated: u,
        d_uu,
        phi,
        grad_v,
        ydd,
        pair,
        det,
        others,
        declared,
        closed,
        closed_order,
    }))
}

/// `(q_u, q_j)` from `φ(q) = y1`, `ÿ1(q) = ddy1` in closed form, if `ÿ1` depends on one of
/// the pair and not on the other, and both equations invert through
/// [`Arena::solve_for`]'s principal branches: the two solutions and the coordinates they
/// are for, in the order they are evaluated.
fn closed_form(
    arena: &mut Arena,
    m: &Mechanism,
    phi: Id,
    ydd: Id,
    pair: [usize; 2],
) -> Option<([Id; 2], [usize; 2])> {
    let c = &m.coords;
    let deps: Vec<usize> = pair
        .into_iter()
        .filter(|&k| arena.depends_on(ydd, &c[k]))
        .collect();
    let [first] = deps[..] else { return None };
    let second = if first == pair[0] { pair[1] } else { pair[0] };
    let (y1, ydd1) = (arena.sym("y1"), arena.sym("ddy1"));
    let a = arena.solve_for(ydd, &c[first], ydd1)?;
    let b = arena.solve_for(phi, &c[second], y1)?;
    Some(([a, b], [first, second]))
}

/// The declared other components as coordinates: `(pair, others)`, where `pair` is the one
/// actuated coordinate they leave to `(y1, ÿ1)`; or why they are not the class's.
fn declared_others(
    arena: &mut Arena,
    m: &Mechanism,
    u: usize,
) -> Result<(usize, Vec<usize>), String> {
    let c = &m.coords;
    let mut others = Vec::new();
    for (name, e, _) in &m.flat_others {
        let k = (0..c.len()).find(|&k| {
            let q = arena.sym(&c[k]);
            let d = arena.sub(*e, q);
            vanishes(arena, m, d).is_ok()
        });
        match k {
            None => {
                return Err(format!(
                    "`{name} = {}` is not a coordinate: the class's components after the first are coordinates",
                    show(arena, *e)
                ));
            }
            Some(k) if k == u => {
                return Err(format!(
                    "`{name}` is {}, the unactuated coordinate, which y1 and ÿ1 fix",
                    c[k]
                ));
            }
            Some(k) if others.contains(&k) => {
                return Err(format!("`{name}` repeats {}", c[k]));
            }
            Some(k) => others.push(k),
        }
    }
    let pair = (0..c.len())
        .find(|k| *k != u && !others.contains(k))
        .ok_or_else(|| "the components leave no coordinate to pair with y1".to_string())?;
    Ok((pair, others))
}

/// `dy = k dφ` with a constant `k ≠ 0` (returned), or the condition that fails.
fn verify_declared(
    arena: &mut Arena,
    m: &Mechanism,
    u: usize,
    phi: Id,
    y: Id,
) -> Result<Id, String> {
    let c = &m.coords;
    let k = arena.diff(y, &c[u]);
    let k = arena.simplify(k);
    let phi_u = arena.diff(phi, &c[u]);
    let k = arena.div(k, phi_u);
    let k = arena.simplify(k);
    if vanishes(arena, m, k).is_ok() {
        return Err(format!("∂y/∂{} = 0", c[u]));
    }
    for q in c {
        let y_q = arena.diff(y, q);
        let phi_q = arena.diff(phi, q);
        let kp = arena.mul(k, phi_q);
        let d = arena.sub(y_q, kp);
        if let Err(hint) = vanishes(arena, m, d) {
            return Err(format!(
                "∂y/∂{q} = {} is not ({}) ∂φ/∂{q} = {}{hint}",
                show(arena, y_q),
                show(arena, k),
                show(arena, kp)
            ));
        }
    }
    Ok(k)
}
