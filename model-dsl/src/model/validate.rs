//! Validation: resolve names, check arities and kinds, substitute `let`s, and produce a
//! [`Mechanism`] — the typed model the derivations work on.

use super::ast::*;
use super::diag::{Diagnostic, Span};
use crate::expr::{Arena, Id};
use std::collections::HashMap;

/// The built-in constant π, written `pi` in model files.
pub const PI_NAME: &str = "pi";

/// A body with every expression resolved (relative to the base point, `let`s substituted).
#[derive(Clone, Debug)]
pub struct ResolvedBody {
    /// Body name.
    pub name: String,
    /// Mass (parameters only).
    pub mass: Id,
    /// Centre of mass `[x, z]` relative to the base point.
    pub com: [Id; 2],
    /// Moment of inertia about the centre of mass (parameters only).
    pub inertia: Id,
    /// Absolute orientation angle.
    pub angle: Id,
}

/// A validated model: names resolved, `let`s substituted, ready for the derivations.
#[derive(Clone, Debug)]
pub struct Mechanism {
    /// File name (for diagnostics).
    pub file: String,
    /// Source text (for diagnostics).
    pub src: String,
    /// Model name.
    pub name: String,
    /// Generalised coordinates, in order.
    pub coords: Vec<String>,
    /// Where the coordinates were declared.
    pub coords_span: Span,
    /// Free parameters with their default values.
    pub params: Vec<(String, f64)>,
    /// Gravity along −z (parameters only; 0 if not declared).
    pub gravity: Id,
    /// Ground slope `γ` (parameters only; `None` if not declared): the frame is the
    /// ground's (x along it, z normal), the ground descends towards −x and gravity
    /// points along `−(sin γ, cos γ)`.
    pub slope: Option<Id>,
    /// Named points, relative to the base point.
    pub points: Vec<(String, [Id; 2])>,
    /// Bodies.
    pub bodies: Vec<ResolvedBody>,
    /// Inputs: name, column of the input map `B`, what each acts on.
    pub inputs: Vec<ResolvedInput>,
    /// Potential energy besides gravity: `potential` statements and springs.
    pub extra_potential: Id,
    /// Viscous dampers.
    pub dampers: Vec<ResolvedDamper>,
    /// The contact point (swing foot): its name and position; `None` for a model
    /// without impacts (no `contact`/`relabel`).
    pub contact: Option<(String, [Id; 2])>,
    /// Where `contact` was declared.
    pub contact_span: Span,
    /// Coordinates after impact (relabelled), one per coordinate, in terms of those
    /// before (empty without `contact`).
    pub relabel: Vec<Id>,
    /// Where `relabel` was declared.
    pub relabel_span: Span,
    /// Declared flat output: name, definition, where (its first component).
    pub flat: Option<(String, Id, Span)>,
    /// The declared flat output's other components (`flat y1 = …, y2 = …`), in order.
    pub flat_others: Vec<(String, Id, Span)>,
    /// The `let`s, in declaration order (the compact report prints them as written).
    pub lets: Vec<LetDef>,
    /// Declared nominal pose, one value per coordinate (0 where not named;
    /// parameters only), and where; `None` if the file has no `pose`.
    pub pose: Option<(Vec<Id>, Span)>,
    /// Declared joint limits, in the order written.
    pub limits: Vec<ResolvedLimit>,
    /// Declared swing angle and its rate; `None` if the file has none.
    pub swing_angle: Option<ResolvedSwing>,
    /// How the points and centres of mass are written (for the stick figure).
    pub figure: FigureDecl,
}

/// A `let` as declared: what the user wrote and what it stands for.
#[derive(Clone, Debug)]
pub struct LetDef {
    /// The name.
    pub name: String,
    /// The expression as written (it may use parameters, coordinates and earlier lets).
    pub written: Id,
    /// The value with every earlier let substituted, simplified (parameters and
    /// coordinates only).
    pub value: Id,
    /// Whether the value is constant (no coordinates): a derived parameter, not a
    /// named subexpression of the coordinates.
    pub constant: bool,
}

impl Mechanism {
    /// A diagnostic at `span` of this model's source.
    pub fn diag(&self, span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic::at(&self.file, &self.src, span, message)
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Coordinate,
    Param,
    Let,
    /// A `let` over coordinates (a named subexpression such as an absolute angle).
    Shorthand,
    Point,
    Body,
    Input,
    Flat,
    Reserved,
}

/// Validate a parsed model file. `src` must be the source it was parsed from.
pub fn validate(
    file: &str,
    src: &str,
    m: &ModelFile,
    arena: &mut Arena,
) -> Result<Mechanism, Diagnostic> {
    let mut declared = HashMap::new();
    let names = m
        .params
        .iter()
        .map(|p| &p.name)
        .chain(m.lets.iter().map(|l| &l.name))
        .chain(m.points.iter().map(|p| &p.name));
    for n in names {
        declared.entry(n.text.clone()).or_insert(n.span);
    }
    let v = Validator {
        file,
        src,
        declared,
    };
    v.run(m, arena)
}

/// Checks and expands one expression: `(arena, expr, allowed kinds, context, names)`.
type Expand<'e> = dyn FnMut(&mut Arena, &Expr, &[Kind], &str, &HashMap<String, Kind>) -> Result<Id, Diagnostic>
    + 'e;

struct Validator<'a> {
    file: &'a str,
    src: &'a str,
    /// Every parameter, `let` and point of the file, declared or not yet,
    /// so that a use before the declaration gets its own message.
    declared: HashMap<String, Span>,
}

impl Validator<'_> {
    fn err(&self, span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic::at(self.file, self.src, span, message)
    }

    /// Check that `e` uses only names of the allowed kinds.
    fn check_names(
        &self,
        arena: &Arena,
        e: &Expr,
        names: &HashMap<String, Kind>,
        allowed: &[Kind],
        context: &str,
    ) -> Result<(), Diagnostic> {
        for s in arena.free_symbols(e.id) {
            match names.get(&s) {
                Some(Kind::Reserved) if s == PI_NAME => {}
                Some(k) if allowed.contains(k) => {}
                Some(k) => {
                    let what = match k {
                        Kind::Coordinate => "a coordinate",
                        Kind::Param => "a parameter",
                        Kind::Let => "a derived parameter",
                        Kind::Shorthand => {
                            "a `let` over coordinates (allowed in geometry: points, angles, \
                             inputs, springs, relabel, flat; not in constants)"
                        }
                        Kind::Point => "a point (points go in `com = ...`, not in expressions)",
                        Kind::Body => "a body",
                        Kind::Input => "an input",
                        Kind::Flat => "the flat output",
                        Kind::Reserved => {
                            "a reserved name (velocities and accelerations are derived)"
                        }
                    };
                    return Err(self.err(
                        self.locate(e.span, &s),
                        format!("`{s}` is {what}, not allowed in {context}"),
                    ));
                }
                None => {
                    let at = self.locate(e.span, &s);
                    let message = match self.declared.get(&s) {
                        Some(decl) if self.line_of(decl.start) == self.line_of(at.start) => {
                            format!(
                                "`{s}` is used in its own definition ({context}); a definition cannot refer to itself"
                            )
                        }
                        Some(decl) => format!(
                            "`{s}` is used before it is declared (line {}); declare it above its first use (definitions cannot refer to later or to each other)",
                            self.line_of(decl.start)
                        ),
                        None => format!("unknown name `{s}` in {context}"),
                    };
                    return Err(self.err(at, message));
                }
            }
        }
        Ok(())
    }

    /// A division by a literal zero (or a non-finite literal) is an error at
    /// its line, not a NaN the simplifier could later multiply away.
    fn check_finite_literal(&self, arena: &Arena, e: &Expr, ctx: &str) -> Result<(), Diagnostic> {
        if has_non_finite(arena, e.id) {
            return Err(self.err(
                e.span,
                format!("{ctx} divides by zero (or contains a number that is not finite)"),
            ));
        }
        Ok(())
    }

    /// A constant expression must be a finite number at the parameters'
    /// defaults (`sqrt(-1)`, `ln(0)`, `asin(2)`, `exp(1000)` are not).
    fn check_at_defaults(
        &self,
        arena: &Arena,
        e: Id,
        params: &[(String, f64)],
        span: Span,
        what: impl Fn(f64) -> String,
    ) -> Result<f64, Diagnostic> {
        let v = eval_at(arena, e, params);
        if v.is_finite() {
            return Ok(v);
        }
        Err(self.err(
            span,
            format!(
                "{} at the parameters' defaults ({}): must be a finite number",
                what(v),
                defaults_list(params)
            ),
        ))
    }

    fn check_nonnegative(
        &self,
        arena: &Arena,
        e: Id,
        params: &[(String, f64)],
        span: Span,
        what: &str,
    ) -> Result<(), Diagnostic> {
        let v = self.check_at_defaults(arena, e, params, span, |x| format!("{what} = {x}"))?;
        if v < 0.0 {
            return Err(self.err(
                span,
                format!(
                    "{what} = {v} at the parameters' defaults ({}): must be ≥ 0",
                    defaults_list(params)
                ),
            ));
        }
        Ok(())
    }

    /// 1-based line of a byte offset.
    fn line_of(&self, offset: usize) -> usize {
        self.src[..offset.min(self.src.len())].matches('\n').count() + 1
    }

    /// The span of identifier `name` inside `span` (or `span` itself).
    fn locate(&self, span: Span, name: &str) -> Span {
        let text = &self.src[span.start.min(self.src.len())..span.end.min(self.src.len())];
        let bytes = text.as_bytes();
        let is_id = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
        let mut i = 0;
        while let Some(off) = text[i..].find(name) {
            let s = i + off;
            let e = s + name.len();
            let before_ok = s == 0 || !is_id(bytes[s - 1]);
            let after_ok = e >= bytes.len() || !is_id(bytes[e]);
            if before_ok && after_ok {
                return Span::new(span.start + s, span.start + e);
            }
            i = s + 1;
        }
        span
    }

    fn declare(
        &self,
        names: &mut HashMap<String, Kind>,
        n: &Name,
        k: Kind,
    ) -> Result<(), Diagnostic> {
        if let Some(old) = names.get(&n.text) {
            let msg = if *old == Kind::Reserved {
                format!("`{}` is a reserved name", n.text)
            } else {
                format!("`{}` is declared twice", n.text)
            };
            return Err(self.err(n.span, msg));
        }
        names.insert(n.text.clone(), k);
        Ok(())
    }

    fn run(&self, m: &ModelFile, arena: &mut Arena) -> Result<Mechanism, Diagnostic> {
        use Kind::*;
        let name = m
            .name
            .as_ref()
            .ok_or_else(|| self.err(Span::new(0, 0), "missing `model NAME` statement"))?;
        if m.coordinates.is_empty() {
            return Err(self.err(
                name.span,
                format!(
                    "missing `coordinates` statement: model `{}` needs its generalised \
                     coordinates, e.g. `coordinates q1, q2`",
                    name.text
                ),
            ));
        }
        let mut names: HashMap<String, Kind> = HashMap::new();
        names.insert(PI_NAME.into(), Reserved);
        names.insert("origin".into(), Reserved);
        for c in &m.coordinates {
            self.declare(&mut names, c, Coordinate)?;
        }
        for c in &m.coordinates {
            for r in [format!("d{}", c.text), format!("dd{}", c.text)] {
                if names.contains_key(&r) {
                    return Err(self.err(
                        c.span,
                        format!("`{r}` (a derivative of `{}`) is already declared", c.text),
                    ));
                }
                names.insert(r, Reserved);
            }
        }
        let consts = [Param, Let];
        let lets_allowed = [Param, Let, Shorthand, Coordinate];
        let mut params = Vec::new();
        for p in &m.params {
            self.check_names(
                arena,
                &p.default,
                &names,
                &[],
                "a parameter's default value (numbers only)",
            )?;
            self.declare(&mut names, &p.name, Param)?;
            let v = eval_const(arena, p.default.id).ok_or_else(|| {
                self.err(
                    p.default.span,
                    "a parameter's default must be a finite number",
                )
            })?;
            params.push((p.name.text.clone(), v));
        }
        // `let`s: substitute earlier ones so each value is in parameters only.
        let mut lets: Vec<(String, Id)> = Vec::new();
        let mut let_defs = Vec::new();
        for l in &m.lets {
            self.check_names(
                arena,
                &l.value,
                &names,
                &lets_allowed,
                "a derived parameter",
            )?;
            self.check_finite_literal(arena, &l.value, "a derived parameter")?;
            let v = subst_all(arena, l.value.id, &lets);
            let coords: Vec<String> = m.coordinates.iter().map(|c| c.text.clone()).collect();
            let constant = crate::derive::calc::coord_deps(arena, v, &coords).is_empty();
            let_defs.push(LetDef {
                name: l.name.text.clone(),
                written: l.value.id,
                value: arena.simplify(v),
                constant,
            });
            if constant {
                self.declare(&mut names, &l.name, Let)?;
                self.check_at_defaults(arena, v, &params, l.value.span, |x| {
                    format!("`{}` = {x}", l.name.text)
                })?;
            } else {
                self.declare(&mut names, &l.name, Shorthand)?;
            }
            lets.push((l.name.text.clone(), v));
        }
        let mut expand = |arena: &mut Arena,
                          e: &Expr,
                          allowed: &[Kind],
                          ctx: &str,
                          names: &HashMap<String, Kind>|
         -> Result<Id, Diagnostic> {
            self.check_names(arena, e, names, allowed, ctx)?;
            self.check_finite_literal(arena, e, ctx)?;
            let id = subst_all(arena, e.id, &lets);
            let id = arena.simplify(id);
            if has_non_finite(arena, id) {
                return Err(self.err(
                    e.span,
                    format!("{ctx} divides by zero (or is not finite) once derived parameters are substituted"),
                ));
            }
            Ok(id)
        };
        let gravity = match &m.gravity {
            Some(g) => {
                let id = expand(arena, g, &consts, "gravity", &names)?;
                self.check_at_defaults(arena, id, &params, g.span, |x| format!("gravity = {x}"))?;
                id
            }
            None => arena.int(0),
        };
        let slope = match &m.slope {
            Some(s) => Some(expand(arena, s, &consts, "slope", &names)?),
            None => None,
        };
        let geo = [Coordinate, Param, Let, Shorthand];
        let mut points: Vec<(String, [Id; 2])> = Vec::new();
        let mut figure = FigureDecl::default();
        let point_names: Vec<String> = m.points.iter().map(|p| p.name.text.clone()).collect();
        for p in &m.points {
            let pos = self.vec(arena, &p.position, &points, &names, &mut expand)?;
            figure
                .points
                .push(figure::vec_shape(&p.position, &point_names[..points.len()]));
            self.declare(&mut names, &p.name, Point)?;
            points.push((p.name.text.clone(), pos));
        }
        let mut bodies = Vec::new();
        for b in &m.bodies {
            self.declare(&mut names, &b.name, Body)?;
            let mass = expand(arena, &b.mass, &consts, "a mass", &names)?;
            self.check_nonnegative(arena, mass, &params, b.mass.span, "mass")?;
            let com = self.vec(arena, &b.com, &points, &names, &mut expand)?;
            let inertia = match &b.inertia {
                Some(i) => {
                    let id = expand(arena, i, &consts, "an inertia", &names)?;
                    self.check_nonnegative(arena, id, &params, i.span, "inertia")?;
                    id
                }
                None => arena.int(0),
            };
            let angle = match &b.angle {
                Some(a) => expand(arena, a, &geo, "an angle", &names)?,
                None => arena.int(0),
            };
            figure
                .bodies
                .push((figure::vec_shape(&b.com, &point_names), b.inertia.is_some()));
            bodies.push(ResolvedBody {
                name: b.name.text.clone(),
                mass,
                com,
                inertia,
                angle,
            });
        }
        if bodies.is_empty() {
            return Err(self.err(m.coordinates_span, "the model has no `body`"));
        }
        let inputs = self.inputs(arena, m, &bodies, &mut names, &mut expand)?;
        let extra_potential = self.potential(arena, m, &bodies, &params, &names, &mut expand)?;
        let dampers = self.dampers(arena, m, &bodies, &params, &names, &mut expand)?;
        let (contact, contact_span, relabel, relabel_span) =
            self.contact_and_relabel(arena, m, &points, &names, &mut expand)?;
        let mut flat_others = Vec::new();
        let flat = match &m.flat {
            Some(f) => {
                self.declare(&mut names, &f.name, Flat)?;
                let id = expand(arena, &f.value, &geo, "the flat output", &names)?;
                let n_inputs = inputs.len();
                if !f.others.is_empty() && 1 + f.others.len() != n_inputs {
                    return Err(self.err(
                        f.others[0].0.span,
                        format!(
                            "the flat output has {} components but the model has {n_inputs} input{}: declare one component per input, or the first alone",
                            1 + f.others.len(),
                            if n_inputs == 1 { "" } else { "s" }
                        ),
                    ));
                }
                for (name, value) in &f.others {
                    self.declare(&mut names, name, Flat)?;
                    let e = expand(arena, value, &geo, "the flat output", &names)?;
                    flat_others.push((name.text.clone(), e, value.span));
                }
                Some((f.name.text.clone(), id, f.value.span))
            }
            None => None,
        };
        let pose = match &m.pose {
            Some(p) => {
                let mut vals: Vec<Option<Id>> = vec![None; m.coordinates.len()];
                for (q, e) in &p.values {
                    let idx = m
                        .coordinates
                        .iter()
                        .position(|k| k.text == q.text)
                        .ok_or_else(|| {
                            self.err(
                                q.span,
                                format!(
                                    "unknown coordinate `{}` in `pose` (the coordinates are {})",
                                    q.text,
                                    m.coordinates
                                        .iter()
                                        .map(|c| c.text.as_str())
                                        .collect::<Vec<_>>()
                                        .join(", ")
                                ),
                            )
                        })?;
                    if vals[idx].is_some() {
                        return Err(self.err(q.span, format!("`{}` given twice in `pose`", q.text)));
                    }
                    let id = expand(
                        arena,
                        e,
                        &consts,
                        "a pose value (numbers, `pi`, parameters)",
                        &names,
                    )?;
                    self.check_at_defaults(arena, id, &params, e.span, |x| {
                        format!("`pose {}` = {x}", q.text)
                    })?;
                    vals[idx] = Some(id);
                }
                let vals = vals
                    .into_iter()
                    .map(|v| v.unwrap_or_else(|| arena.int(0)))
                    .collect();
                Some((vals, p.span))
            }
            None => None,
        };
        let limits = self.limits(arena, m, &params, &names, &mut expand)?;
        let swing_angle = self.swing_angle(arena, m, &names, &mut expand)?;
        Ok(Mechanism {
            file: self.file.to_string(),
            src: self.src.to_string(),
            name: name.text.clone(),
            coords: m.coordinates.iter().map(|c| c.text.clone()).collect(),
            coords_span: m.coordinates_span,
            params,
            gravity,
            slope,
            points,
            bodies,
            inputs,
            extra_potential,
            dampers,
            contact,
            contact_span,
            relabel,
            relabel_span,
            flat,
            flat_others,
            lets: let_defs,
            pose,
            limits,
            swing_angle,
            figure,
        })
    }

    fn vec(
        &self,
        arena: &mut Arena,
        v: &VecExpr,
        points: &[(String, [Id; 2])],
        names: &HashMap<String, Kind>,
        expand: &mut Expand<'_>,
    ) -> Result<[Id; 2], Diagnostic> {
        let mut acc = [arena.int(0), arena.int(0)];
        for (neg, t) in &v.terms {
            let p = self.vec_term(arena, t, points, names, expand)?;
            for k in 0..2 {
                acc[k] = if *neg {
                    arena.sub(acc[k], p[k])
                } else {
                    arena.add(acc[k], p[k])
                };
            }
        }
        Ok([arena.simplify(acc[0]), arena.simplify(acc[1])])
    }

    fn vec_term(
        &self,
        arena: &mut Arena,
        t: &VecTerm,
        points: &[(String, [Id; 2])],
        names: &HashMap<String, Kind>,
        expand: &mut Expand<'_>,
    ) -> Result<[Id; 2], Diagnostic> {
        let geo = [Kind::Coordinate, Kind::Param, Kind::Let, Kind::Shorthand];
        Ok({
            match t {
                VecTerm::Scaled(s, v) => {
                    let s = expand(arena, s, &geo, "a vector's scale", names)?;
                    let v = self.vec_term(arena, v, points, names, expand)?;
                    let (x, z) = (arena.mul(s, v[0]), arena.mul(s, v[1]));
                    [x, z]
                }
                VecTerm::Literal(x, z) => [
                    expand(arena, x, &geo, "a point's x", names)?,
                    expand(arena, z, &geo, "a point's z", names)?,
                ],
                VecTerm::Point(n) if n.text == "origin" => [arena.int(0), arena.int(0)],
                VecTerm::Point(n) => match points.iter().find(|(k, _)| *k == n.text) {
                    Some((_, p)) => *p,
                    None => {
                        let msg = match (names.get(&n.text), self.declared.get(&n.text)) {
                            (Some(_), _) => format!(
                                "`{}` is not a point (a vector term is `[x, z]`, a point, or a \
                                 scalar times one, `s * [x, z]`)",
                                n.text
                            ),
                            (None, Some(decl)) => format!(
                                "point `{}` is used before it is declared (line {}); declare \
                                 points above their first use",
                                n.text,
                                self.line_of(decl.start)
                            ),
                            (None, None) => format!("unknown point `{}`", n.text),
                        };
                        return Err(self.err(n.span, msg));
                    }
                },
            }
        })
    }
}

/// Substitute `(name, value)` pairs into `e`.
fn subst_all(arena: &mut Arena, mut e: Id, lets: &[(String, Id)]) -> Id {
    for (n, v) in lets.iter().rev() {
        e = arena.subst(e, n, *v);
    }
    e
}

/// Whether `e` contains a non-finite constant (a division by zero builds NaN).
fn has_non_finite(arena: &Arena, e: Id) -> bool {
    let mut stack = vec![e];
    let mut seen = std::collections::HashSet::new();
    while let Some(id) = stack.pop() {
        if !seen.insert(id) {
            continue;
        }
        if matches!(arena.node(id), crate::expr::Node::Float(_)) {
            return true;
        }
        stack.extend(arena.children(id));
    }
    false
}

/// Value of a parameter-only expression at the parameters' defaults (NaN if
/// it cannot be evaluated).
fn eval_at(arena: &Arena, e: Id, params: &[(String, f64)]) -> f64 {
    arena
        .eval(e, &|s: &str| {
            if s == PI_NAME {
                return Some(std::f64::consts::PI);
            }
            params.iter().find(|(n, _)| n == s).map(|(_, v)| *v)
        })
        .unwrap_or(f64::NAN)
}

fn defaults_list(params: &[(String, f64)]) -> String {
    if params.is_empty() {
        return "no parameters".into();
    }
    params
        .iter()
        .map(|(n, v)| format!("{n} = {v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Evaluate a constant expression (π allowed).
pub fn eval_const(arena: &Arena, e: Id) -> Option<f64> {
    let v: f64 = arena
        .eval(e, &|s: &str| {
            if s == PI_NAME {
                Some(std::f64::consts::PI)
            } else {
                None
            }
        })
        .ok()?;
    v.is_finite().then_some(v)
}

#[path = "validate_ext.rs"]
mod ext;
pub use ext::{ResolvedDamper, ResolvedInput};

#[path = "validate_figure.rs"]
mod figure;
pub use figure::{FigureDecl, VecShape};

#[path = "validate_gait.rs"]
mod gait;
pub use gait::{ResolvedLimit, ResolvedSwing};

#[cfg(test)]
#[path = "validate_tests.rs"]
mod tests;
