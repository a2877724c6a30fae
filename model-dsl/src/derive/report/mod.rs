//! Everything a derivation found, as a list of named quantities, rendered as plain text,
//! LaTeX or JSON (expressions as strings in the model language's infix syntax).
//! `flatwalk derive` prints this; the snapshot tests store it.

use super::Derivation;
use crate::derive::calc::acc;
use crate::expr::Id;

/// Output format of a report.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Format {
    /// Plain text, expressions in the model language.
    #[default]
    Text,
    /// LaTeX (`align*` blocks).
    Latex,
    /// JSON: `{"model": …, "sections": [{"title", "items": [{"key", "label", "value"}]}]}`.
    Json,
}

impl std::str::FromStr for Format {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "text" => Ok(Format::Text),
            "latex" => Ok(Format::Latex),
            "json" => Ok(Format::Json),
            other => Err(format!(
                "unknown format `{other}` (expected text, latex or json)"
            )),
        }
    }
}

/// How expressions are laid out.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Layout {
    /// Named subexpressions kept: the lets the model uses and shared or long
    /// subexpressions (`w1`, `w2`, …) are defined in a `where` block under each item
    /// (text, LaTeX) or in the top-level `definitions` list (JSON).
    #[default]
    Compact,
    /// Every expression fully expanded in the parameters and coordinates (the
    /// canonical form the derivation works with).
    Expanded,
}

/// A derived quantity's value.
#[derive(Clone, Debug)]
pub enum Value {
    /// One expression.
    Expr(Id),
    /// A row-major matrix (`cols == 1`: a column vector).
    Matrix(usize, usize, Vec<Id>),
    /// A remark (e.g. why the flat check failed).
    Note(String),
}

/// One line of the report.
#[derive(Clone, Debug)]
pub struct Item {
    /// Machine key (JSON).
    pub key: String,
    /// Human label, with the seed's equation number where there is one.
    pub label: String,
    /// Left-hand side symbol, e.g. `D` (text) / `D` (LaTeX).
    pub lhs: (String, String),
    /// The value.
    pub value: Value,
}

/// A titled group of items.
#[derive(Clone, Debug)]
pub struct Section {
    /// Title.
    pub title: String,
    /// Items.
    pub items: Vec<Item>,
}

fn item(key: &str, label: &str, lhs: &str, lhs_tex: &str, value: Value) -> Item {
    Item {
        key: key.into(),
        label: label.into(),
        lhs: (lhs.into(), lhs_tex.into()),
        value,
    }
}

/// Collect the report of a derivation.
pub fn sections(d: &mut Derivation) -> Vec<Section> {
    let m = d.mechanism.clone();
    let n = m.coords.len();
    let nu = m.inputs.len();
    let a = &mut d.arena;
    let dy = d.dynamics.clone();
    // Seed (4) form: D q̈ = B u − h.
    let mut rhs = Vec::new();
    for i in 0..n {
        let mut r = a.neg(dy.bias[i]);
        for (k, inp) in m.inputs.iter().enumerate() {
            if dy.input_map[i * nu + k] != 0.0 {
                let b = a.num(dy.input_map[i * nu + k]);
                let s = a.sym(&inp.name);
                let t = a.mul(b, s);
                r = a.add(r, t);
            }
        }
        rhs.push(a.simplify(r));
    }
    let b: Vec<Id> = dy.input_map.iter().map(|&v| a.num(v)).collect();
    let ddq: Vec<Id> = m.coords.iter().map(|c| a.sym(&acc(c))).collect();
    let mut swing = vec![
        item(
            "kinetic_energy",
            "kinetic energy",
            "T",
            "T",
            Value::Expr(dy.kinetic),
        ),
        item(
            "potential_energy",
            "potential energy",
            "V",
            "V",
            Value::Expr(dy.potential),
        ),
        item(
            "mass_matrix",
            "mass matrix D(q) (seed eq 4)",
            "D",
            "D",
            Value::Matrix(n, n, dy.mass.clone()),
        ),
        item(
            "accelerations",
            "accelerations",
            "ddq",
            "\\ddot q",
            Value::Matrix(n, 1, ddq),
        ),
        item(
            "bias",
            "velocity and gravity terms h = C + G, D ddq + h = B u",
            "h",
            "h",
            Value::Matrix(n, 1, dy.bias.clone()),
        ),
        item(
            "coriolis",
            "velocity terms C(q, dq)",
            "C",
            "C",
            Value::Matrix(n, 1, dy.coriolis.clone()),
        ),
        item(
            "gravity",
            "gravity terms G(q)",
            "G",
            "G",
            Value::Matrix(n, 1, dy.gravity.clone()),
        ),
        item(
            "input_map",
            "input map B",
            "B",
            "B",
            Value::Matrix(n, nu, b),
        ),
        item(
            "rhs",
            "D ddq = B u - h (seed eq 4, right-hand side)",
            "D*ddq",
            "D\\ddot q",
            Value::Matrix(n, 1, rhs),
        ),
    ];
    if nu == 0 {
        swing.retain(|it| it.key != "input_map");
    }
    if m.dampers.iter().len() > 0 {
        swing.push(item(
            "damping",
            "viscous damping terms (included in h)",
            "h_damping",
            "h_{\\mathrm{damping}}",
            Value::Matrix(n, 1, dy.damping.clone()),
        ));
    }
    let impact = d
        .impact
        .clone()
        .map(|im| impact_items(a, &m, im))
        .unwrap_or_default();
    let c = d.contact.clone();
    let mut contact = Vec::new();
    if let (Some(foot), Some(height)) = (c.swing_foot, c.height) {
        contact.push(item(
            "swing_foot",
            "swing foot relative to the stance foot",
            "p_swing",
            "p_{\\mathrm{swing}}",
            Value::Matrix(2, 1, foot.to_vec()),
        ));
        contact.push(item(
            "swing_foot_height",
            "swing-foot height (seed eq 27)",
            "h_swing",
            "h",
            Value::Expr(height),
        ));
    }
    contact.push(item(
        "ground_reaction",
        "ground reaction on the stance foot [F_T; N] (seed eq 26)",
        "F_ground",
        "[F_T; N]",
        Value::Matrix(2, 1, c.ground_reaction.to_vec()),
    ));
    let flat = flat_items(d, &m);
    let mut secs = vec![Section {
        title: "Swing phase (Euler-Lagrange)".into(),
        items: swing,
    }];
    if !impact.is_empty() {
        secs.push(Section {
            title: "Impact (floating base, impulsive contact, relabelling)".into(),
            items: impact,
        });
    }
    secs.push(Section {
        title: "Contact".into(),
        items: contact,
    });
    if m.flat.is_some() {
        secs.push(Section {
            title: "Flat output and flat inverse".into(),
            items: flat,
        });
    }
    if !is_seed_model(&m.name) {
        for sec in &mut secs {
            for it in &mut sec.items {
                it.label = strip_seed_citations(&it.label);
            }
        }
    }
    secs
}

/// The seed report's own model (its equation numbers apply): the two-link biped.
fn is_seed_model(name: &str) -> bool {
    matches!(name, "biped2" | "biped2_dim")
}

/// `label (seed eq 17)` → `label`; `x (seed eq 18: the second matrix)` → `x`.
fn strip_seed_citations(label: &str) -> String {
    let mut out = label.to_string();
    while let Some(start) = out.find(" (seed eq") {
        let Some(len) = out[start..].find(')') else {
            break;
        };
        out.replace_range(start..start + len + 1, "");
    }
    out
}

fn impact_items(
    a: &mut crate::expr::Arena,
    m: &crate::model::Mechanism,
    im: super::ImpactMap,
) -> Vec<Item> {
    let n = m.coords.len();
    let ne = n + 2;
    // Relabelling in matrix form: q+ = R(0) + (dR/dq) q-.
    let mut offset = Vec::new();
    for &r in &im.relabel {
        let mut e = r;
        for c in &m.coords {
            let z = a.int(0);
            e = a.subst(e, c, z);
        }
        offset.push(e);
    }
    let mut impact = vec![
        item(
            "extended_mass_matrix",
            "extended mass matrix D_e(q), coordinates (q, z_x, z_z) (seed eq 7)",
            "D_e",
            "D_e",
            Value::Matrix(ne, ne, im.ext_mass.clone()),
        ),
        item(
            "contact_jacobian",
            "contact Jacobian J = d(swing foot)/dq; E = [J, I] (seed eq 10)",
            "J",
            "J",
            Value::Matrix(2, n, im.contact_jacobian.clone()),
        ),
        item(
            "pinned_mass",
            "mass matrix pinned at the landing foot M_s = T'D_e T, T = [I; -J]",
            "M_s",
            "M_s",
            Value::Matrix(n, n, im.pinned_mass.clone()),
        ),
        item(
            "pinned_rhs",
            "M_s dq+ = N dq-, N = T'D_e [I; 0]",
            "N",
            "N",
            Value::Matrix(n, n, im.pinned_rhs.clone()),
        ),
        item(
            "pinned_det",
            "det M_s",
            "det(M_s)",
            "\\det M_s",
            match im.det {
                Some(d) => Value::Expr(d),
                None => Value::Note(format!(
                    "depends on the coordinates; not expanded for {n} coordinates (its Laplace expansion grows like n!)"
                )),
            },
        ),
        item(
            "relabel",
            "coordinates after impact, relabelled (seed eq 17)",
            "q+",
            "q^+",
            Value::Matrix(n, 1, im.relabel.clone()),
        ),
        item(
            "relabel_offset",
            "q+ = c + R q- : offset c (seed eq 17)",
            "c",
            "c",
            Value::Matrix(n, 1, offset),
        ),
        item(
            "relabel_matrix",
            "q+ = c + R q- : matrix R (seed eq 17)",
            "R",
            "R",
            Value::Matrix(n, n, im.relabel_jacobian.clone()),
        ),
    ];
    match (&im.relabelled_velocity_map, &im.impulse_map, &im.trailing_map) {
        (Some(p), Some(f), Some(t)) => {
            impact.push(item("velocity_map", "dq+ = P dq-, relabelled (seed eq 18)", "P", "P", Value::Matrix(n, n, p.clone())));
            let pr: Vec<Id> = p
                .iter()
                .zip(&im.relabel_jacobian)
                .map(|(&x, &r)| {
                    let e = a.sub(x, r);
                    a.simplify(e)
                })
                .collect();
            impact.push(item("velocity_map_minus_relabel", "P - R (seed eq 18: the second matrix)", "P - R", "P - R", Value::Matrix(n, n, pr)));
            impact.push(item("impulse_map", "impulse on the landing foot [F_T; F_N] = Phi dq-", "Phi", "\\Phi", Value::Matrix(2, n, f.clone())));
            impact.push(item("trailing_foot_map", "trailing-foot velocity after impact = Psi dq-", "Psi", "\\Psi", Value::Matrix(2, n, t.clone())));
        }
        _ => impact.push(item(
            "velocity_map",
            "dq+ (seed eq 18)",
            "dq+",
            "\\dot q^+",
            Value::Note("det M_s depends on q: evaluation solves M_s dq+ = N dq- numerically, then relabels with R".into()),
        )),
    }
    impact
}

fn flat_items(d: &Derivation, m: &crate::model::Mechanism) -> Vec<Item> {
    match &d.flat {
        Ok(f) => {
            let yn = &f.names;
            let mut v = vec![
                item(
                    "flat_output",
                    "flat output (seed eq 19)",
                    &yn[0],
                    &yn[0],
                    Value::Expr(f.output),
                ),
                item(
                    "flat_derivatives",
                    "[y, y1, y2, y3] as functions of (q, dq) (seed eq 20: y2)",
                    &format!("[{}, {}, {}, {}]", yn[0], yn[1], yn[2], yn[3]),
                    "[y, \\dot y, \\ddot y, y^{(3)}]",
                    Value::Matrix(4, 1, f.derivatives.to_vec()),
                ),
            ];
            for (i, q) in m.coords.iter().enumerate() {
                v.push(item(
                    &format!("flat_{q}"),
                    &format!(
                        "{q} from the flat output (seed eq {})",
                        ["21", "22"].get(i).unwrap_or(&"-")
                    ),
                    q,
                    q,
                    Value::Expr(f.q[i]),
                ));
            }
            for (i, q) in m.coords.iter().enumerate() {
                v.push(item(
                    &format!("flat_d{q}"),
                    &format!(
                        "d{q} from the flat output (seed eq {})",
                        ["23", "24"].get(i).unwrap_or(&"-")
                    ),
                    &format!("d{q}"),
                    &format!("d{q}"),
                    Value::Expr(f.dq[i]),
                ));
            }
            for (i, q) in m.coords.iter().enumerate() {
                v.push(item(
                    &format!("flat_dd{q}"),
                    &format!("dd{q} from the flat output"),
                    &format!("dd{q}"),
                    &format!("dd{q}"),
                    Value::Expr(f.ddq[i]),
                ));
            }
            for (k, inp) in m.inputs.iter().enumerate() {
                let u = &inp.name;
                v.push(item(
                    &format!("flat_{u}"),
                    &format!("input {u} from the flat output (seed eq 25)"),
                    u,
                    u,
                    Value::Expr(f.u[k]),
                ));
            }
            v
        }
        Err(reason) => vec![item(
            "flat",
            "flatness check",
            "flat",
            "flat",
            Value::Note(if m.coords.len() == 2 {
                format!(
                    "outside the checked class: {reason} (checked class: two coordinates, one \
                     of them unactuated, with a constant unactuated row of D, its gravity term a \
                     function of one coordinate and the output proportional to that row times \
                     q; see models/README.md)"
                )
            } else {
                format!("flat inverse not built: {reason}")
            }),
        )],
    }
}

mod render;
#[cfg(test)]
pub(crate) use render::ids;
pub use render::{render, render_with};
