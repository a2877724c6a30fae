//! The stick figure, derived from how the points and bodies are declared.
//!
//! * Every `point` is joined to the point its expression is built on: the one term
//!   that is a point, added and unscaled (`point hip = knee + lf*[…]` is joined to
//!   `knee`); a point written without one (`[sin(q1), cos(q1)]`, `ls*[…]`) is joined
//!   to the stance foot (the base point, node 0).
//! * A `body` whose `com` *is* a point (`com = hip`, `com = origin`) adds a mass dot
//!   there and nothing else.
//! * A point mass (a body without `inertia`) elsewhere adds a mass dot at its centre
//!   of mass, joined to the point its `com` is built on unless the centre of mass
//!   already lies on a drawn segment (the compass gait's leg masses sit on the legs).
//! * A rigid body (one with `inertia`) is drawn from the point its `com` is built on
//!   (the base `B`), through its centre of mass `C`, to its far end:
//!   1. a declared point built on the same base that lies on the ray from `B` through
//!      `C`, at or beyond `C` (the first such point in the file): the body is that
//!      point's link (`body stance_thigh { com = knee + (lf/2)*[…] }` is the link
//!      `knee`–`hip`; `com = 0.5*knee` is the link from the stance foot to `knee`);
//!   2. otherwise, if the offset `C − B` names no other point, the end of a uniform
//!      rod, `B + 2 (C − B)` (a torso `com = hip + (lt/2)*[…]` ends at
//!      `hip + lt*[…]`): a new node `BODY.end`, or the node it coincides with;
//!   3. otherwise the far end cannot be determined: the segment `B`–`C` and a mass
//!      dot at `C`.
//!
//! "Lies on", "coincides" and "beyond" are decided numerically, at the scattered
//! configurations of the derivation's other checks, with the parameters at their
//! defaults and at a perturbed set (so that a coincidence of the defaults, such as
//! the compass gait's `a = b`, is not taken for an identity); every configuration
//! where the positions are finite must agree.

use super::probe_configuration;
use crate::expr::{Arena, Id};
use crate::model::{Mechanism, PI_NAME};
use crate::runtime::{FigureLayout, FigureSegment};

/// The stick figure, symbolically.
#[derive(Clone, Debug)]
pub struct FigureMap {
    /// Positions `[x, z]` of the layout's nodes after node 0 (the stance foot), in
    /// order: `nodes[i]` is node `i + 1`.
    pub nodes: Vec<[Id; 2]>,
    /// The structure.
    pub layout: FigureLayout,
}

/// Relative tolerance of the numerical comparisons.
const TOL: f64 = 1e-9;

/// One configuration and the parameter values to evaluate at.
type Probe = (Vec<f64>, Vec<(String, f64)>);

/// The configurations and parameter sets the geometric facts are checked at.
struct Probes {
    /// `(q, parameter values)`.
    sets: Vec<Probe>,
}

impl Probes {
    fn new(m: &Mechanism) -> Self {
        let n = m.coords.len();
        let perturbed: Vec<(String, f64)> = m
            .params
            .iter()
            .enumerate()
            .map(|(i, (k, v))| (k.clone(), v * (1.0 + 0.137 * (i as f64 + 1.0))))
            .collect();
        let mut sets = Vec::new();
        for params in [m.params.clone(), perturbed] {
            for k in 0..4 {
                sets.push((probe_configuration(n, k), params.clone()));
            }
        }
        Probes { sets }
    }

    /// `p` at every probe (`None` where it is not finite).
    fn eval(&self, arena: &Arena, m: &Mechanism, p: Option<[Id; 2]>) -> Vec<Option<[f64; 2]>> {
        self.sets
            .iter()
            .map(|(q, params)| {
                let Some(p) = p else {
                    return Some([0.0, 0.0]);
                };
                let env = |s: &str| -> Option<f64> {
                    if s == PI_NAME {
                        return Some(std::f64::consts::PI);
                    }
                    if let Some((_, v)) = params.iter().find(|(k, _)| k == s) {
                        return Some(*v);
                    }
                    m.coords.iter().position(|c| c == s).map(|i| q[i])
                };
                let x = arena.eval::<f64>(p[0], &env).ok()?;
                let z = arena.eval::<f64>(p[1], &env).ok()?;
                (x.is_finite() && z.is_finite()).then_some([x, z])
            })
            .collect()
    }
}

/// Whether `test` holds at every probe where all of `vals` are finite, and at one
/// probe at least.
fn holds(vals: &[&[Option<[f64; 2]>]], test: impl Fn(&[[f64; 2]]) -> bool) -> bool {
    let mut any = false;
    for k in 0..vals.first().map_or(0, |v| v.len()) {
        let at: Option<Vec<[f64; 2]>> = vals.iter().map(|v| v[k]).collect();
        if let Some(at) = at {
            if !test(&at) {
                return false;
            }
            any = true;
        }
    }
    any
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}
fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}
fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}
fn norm(a: [f64; 2]) -> f64 {
    a[0].hypot(a[1])
}

/// `p` and `q` are the same point.
fn same(p: [f64; 2], q: [f64; 2]) -> bool {
    norm(sub(p, q)) <= TOL * (1.0 + norm(p) + norm(q))
}

/// `c` lies on the segment `a`–`b`.
fn on_segment(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> bool {
    let (u, v) = (sub(b, a), sub(c, a));
    let scale = norm(u) * norm(v);
    cross(u, v).abs() <= TOL * scale.max(1e-300)
        && dot(u, v) >= -TOL * scale
        && dot(u, v) <= dot(u, u) * (1.0 + TOL) + TOL
}

/// `p` lies on the ray from `b` through `c`, at or beyond `c` (and `c ≠ b`).
fn beyond(b: [f64; 2], c: [f64; 2], p: [f64; 2]) -> bool {
    let (u, v) = (sub(c, b), sub(p, b));
    let scale = norm(u) * norm(v);
    norm(u) > TOL * (1.0 + norm(b))
        && cross(u, v).abs() <= TOL * scale
        && dot(u, v) >= dot(u, u) * (1.0 - TOL)
}

/// Add a node; its index.
fn add_node(
    names: &mut Vec<String>,
    nodes: &mut Vec<[Id; 2]>,
    vals: &mut Vec<Vec<Option<[f64; 2]>>>,
    name: String,
    p: [Id; 2],
    v: Vec<Option<[f64; 2]>>,
) -> usize {
    names.push(name);
    nodes.push(p);
    vals.push(v);
    nodes.len()
}

/// Derive the stick figure of `m` (see the module documentation for the rules).
pub fn figure(arena: &mut Arena, m: &Mechanism) -> FigureMap {
    let probes = Probes::new(m);
    let mut names = vec!["origin".to_string()];
    let mut nodes: Vec<[Id; 2]> = Vec::new();
    // Values of every node at the probes (node 0 included).
    let mut vals = vec![probes.eval(arena, m, None)];
    let mut segments = Vec::new();
    let mut masses = Vec::new();
    let node_of = |base: Option<usize>| base.map_or(0, |j| j + 1);
    for (i, (name, pos)) in m.points.iter().enumerate() {
        names.push(name.clone());
        nodes.push(*pos);
        vals.push(probes.eval(arena, m, Some(*pos)));
        let base = m.figure.points.get(i).and_then(|s| s.base);
        segments.push(FigureSegment {
            from: node_of(base),
            to: i + 1,
            body: None,
        });
    }
    let points = m.points.len();
    for (b, (shape, rigid)) in m.bodies.iter().zip(&m.figure.bodies) {
        let base = node_of(shape.base);
        if shape.is_point {
            masses.push((b.name.clone(), base));
            continue;
        }
        let com = probes.eval(arena, m, Some(b.com));
        if !rigid {
            let covered = segments.iter().any(|s: &FigureSegment| {
                holds(&[&vals[s.from], &vals[s.to], &com], |v| {
                    on_segment(v[0], v[1], v[2])
                })
            });
            let c = add_node(
                &mut names,
                &mut nodes,
                &mut vals,
                format!("{}.com", b.name),
                b.com,
                com,
            );
            if !covered {
                segments.push(FigureSegment {
                    from: base,
                    to: c,
                    body: Some(b.name.clone()),
                });
            }
            masses.push((b.name.clone(), c));
            continue;
        }
        // 1. A declared point built on the same base, on the ray through the com.
        let along = (0..points).find(|&j| {
            node_of(m.figure.points[j].base) == base
                && j + 1 != base
                && holds(&[&vals[base], &com, &vals[j + 1]], |v| {
                    beyond(v[0], v[1], v[2])
                })
        });
        if let Some(j) = along {
            if let Some(s) = segments
                .iter_mut()
                .find(|s| s.to == j + 1 && s.from == base)
                && s.body.is_none()
            {
                s.body = Some(b.name.clone());
            }
            continue;
        }
        if shape.offset_uses_points {
            // 3. No far end: base to com, and a dot.
            let c = add_node(
                &mut names,
                &mut nodes,
                &mut vals,
                format!("{}.com", b.name),
                b.com,
                com,
            );
            segments.push(FigureSegment {
                from: base,
                to: c,
                body: Some(b.name.clone()),
            });
            masses.push((b.name.clone(), c));
            continue;
        }
        // 2. The end of a uniform rod, B + 2 (C − B) = 2 C − B.
        let base_pos = if base == 0 {
            [arena.int(0), arena.int(0)]
        } else {
            nodes[base - 1]
        };
        let end: [Id; 2] = std::array::from_fn(|k| {
            let two = arena.int(2);
            let twice = arena.mul(two, b.com[k]);
            let e = arena.sub(twice, base_pos[k]);
            arena.simplify(e)
        });
        let end_vals = probes.eval(arena, m, Some(end));
        let existing = (0..vals.len())
            .find(|&j| j != base && holds(&[&vals[j], &end_vals], |v| same(v[0], v[1])));
        let to = match existing {
            Some(j) => j,
            None => add_node(
                &mut names,
                &mut nodes,
                &mut vals,
                format!("{}.end", b.name),
                end,
                end_vals,
            ),
        };
        match segments
            .iter_mut()
            .find(|s| (s.from, s.to) == (base, to) || (s.from, s.to) == (to, base))
        {
            Some(s) => {
                if s.body.is_none() {
                    s.body = Some(b.name.clone());
                }
            }
            None => segments.push(FigureSegment {
                from: base,
                to,
                body: Some(b.name.clone()),
            }),
        }
    }
    let contact = m
        .contact
        .as_ref()
        .and_then(|(c, _)| m.points.iter().position(|(p, _)| p == c))
        .map(|j| j + 1);
    FigureMap {
        nodes,
        layout: FigureLayout {
            nodes: names,
            points,
            segments,
            masses,
            contact,
        },
    }
}
