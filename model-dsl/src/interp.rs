//! The interpreter: a derived model evaluated from CSE'd tapes of its expressions,
//! implementing [`Model`] exactly like the code the `codegen` proc-macro emits.
//!
//! Each tape is lowered once into a [`Program`] (parameters folded in as
//! constants, see [`program`]); [`Model::set_parameter`] lowers them again.

use crate::derive::Derivation;
use crate::derive::calc::{acc, vel};
use crate::expr::{Id, Tape};
use crate::model::Diagnostic;
use crate::numeric::{check_len, impact_from_parts};
use crate::runtime::{FlatClassOutput, FlatPoint, Impact, Model, ModelError, Scalar};
use program::{Input, Program};

pub mod program;
#[cfg(test)]
mod tests;

/// Where a tape input's value comes from.
#[derive(Clone, Copy, Debug)]
enum Slot {
    Q(usize),
    Dq(usize),
    Ddq(usize),
    Param(usize),
    Flat(usize),
}

/// A tape, the source of each of its inputs, and the program lowered from
/// both at the current parameter values.
#[derive(Clone, Debug)]
struct Compiled {
    tape: Tape,
    slots: Vec<Slot>,
    program: Program,
}

impl Compiled {
    fn new(d: &Derivation, roots: &[Id]) -> Compiled {
        let tape = Tape::new(&d.arena, roots);
        let m = &d.mechanism;
        let flat_names = d.flat.as_ref().map(|f| f.names.clone()).ok();
        let slots = tape
            .inputs()
            .iter()
            .map(|s| {
                if let Some(i) = m.coords.iter().position(|c| c == s) {
                    Slot::Q(i)
                } else if let Some(i) = m.coords.iter().position(|c| vel(c) == *s) {
                    Slot::Dq(i)
                } else if let Some(i) = m.coords.iter().position(|c| acc(c) == *s) {
                    Slot::Ddq(i)
                } else if let Some(i) = m.params.iter().position(|(p, _)| p == s) {
                    Slot::Param(i)
                } else if let Some(i) = flat_names
                    .as_ref()
                    .and_then(|f| f.iter().position(|n| n == s))
                {
                    Slot::Flat(i)
                } else {
                    // Validation admits no other symbol; `pi` is a tape constant.
                    unreachable!("unbound symbol `{s}` in a validated model")
                }
            })
            .collect();
        let mut c = Compiled {
            tape,
            slots,
            program: Program::default(),
        };
        c.lower(&m.params);
        c
    }

    /// (Re)build the program at these parameter values.
    fn lower(&mut self, params: &[(String, f64)]) {
        let slots = &self.slots;
        self.program = Program::new(&self.tape, &|k| {
            let run = |src, idx: usize| Input::Run {
                src,
                idx: idx as u32,
            };
            match slots[k] {
                Slot::Q(i) => run(0, i),
                Slot::Dq(i) => run(1, i),
                Slot::Ddq(i) => run(2, i),
                Slot::Flat(i) => run(3, i),
                Slot::Param(i) => Input::Value(params[i].1),
            }
        });
    }

    /// The outputs at `(q, q̇, q̈, y)` (the slices a tape does not read may be empty).
    fn eval<D: Scalar>(&self, q: &[D], dq: &[D], ddq: &[D], flat: &[D]) -> Vec<D> {
        self.program.eval(&[q, dq, ddq, flat])
    }

    /// The first `N` outputs (no allocation for a small program).
    fn eval_n<D: Scalar, const N: usize>(
        &self,
        q: &[D],
        dq: &[D],
        ddq: &[D],
        flat: &[D],
    ) -> [D; N] {
        self.program.eval_array(&[q, dq, ddq, flat])
    }

    /// The same by the tape itself, with the parameters as inputs (the
    /// reference the programs are tested against).
    #[cfg(test)]
    fn eval_tape<D: Scalar>(
        &self,
        params: &[(String, f64)],
        q: &[D],
        dq: &[D],
        ddq: &[D],
        flat: &[D],
    ) -> Vec<D> {
        let inputs: Vec<D> = self
            .slots
            .iter()
            .map(|s| match *s {
                Slot::Q(i) => q[i],
                Slot::Dq(i) => dq[i],
                Slot::Ddq(i) => ddq[i],
                Slot::Param(i) => D::from(params[i].1),
                Slot::Flat(i) => flat[i],
            })
            .collect();
        self.tape.eval(&inputs).unwrap_or_default()
    }
}

/// Flat-inverse tapes, when the model is flat.
#[derive(Clone, Debug)]
struct FlatTapes {
    output: Compiled,
    derivatives: Compiled,
    inverse: Compiled,
}

/// A model derived at run time from a model file and evaluated by interpretation.
///
/// The methods without a `Result` panic when given slices of the wrong length (a
/// programming error); the others return [`ModelError::Arity`].
#[derive(Clone, Debug)]
pub struct Interpreted {
    derivation: Derivation,
    params: Vec<(String, f64)>,
    mass: Compiled,
    bias: Compiled,
    /// `D` then `h` in one program ([`Model::mass_matrix_and_bias`]).
    dynamics: Compiled,
    kinetic: Compiled,
    potential: Compiled,
    swing_foot: Option<Compiled>,
    ground_reaction: Compiled,
    impact: Option<Compiled>,
    flat: Result<FlatTapes, String>,
    /// The class's output for any number of coordinates: which coordinates, and
    /// the tape of `[φ(q), ÿ1(q)]`.
    flat_class: Option<(FlatClassOutput, Compiled)>,
    pose: Option<Compiled>,
    gait: gait::GaitTapes,
    figure: Option<Compiled>,
}

impl Interpreted {
    /// Derive a model from source text; `name` is the file name used in errors
    /// (`name:line:col: message`).
    pub fn from_source(name: &str, src: &str) -> Result<Self, Diagnostic> {
        Ok(Self::from_derivation(Derivation::from_source(name, src)?))
    }

    /// Read and derive a model file.
    pub fn from_file(path: impl AsRef<std::path::Path>) -> Result<Self, Diagnostic> {
        Ok(Self::from_derivation(Derivation::from_file(path)?))
    }

    /// Build the tapes of a derivation.
    pub fn from_derivation(mut d: Derivation) -> Self {
        let class = d.flat_class();
        let flat_class = class.output().map(|f| {
            let output = FlatClassOutput {
                unactuated: f.unactuated,
                pair: f.pair,
                others: f.others.clone(),
            };
            (output, Compiled::new(&d, &[f.phi, f.ydd]))
        });
        let dy = &d.dynamics;
        let impact = d.impact.as_ref().map(|im| {
            let mut roots = im.ext_mass.clone();
            roots.extend(&im.contact_jacobian);
            roots.extend(&im.relabel);
            roots.extend(&im.relabel_jacobian);
            Compiled::new(&d, &roots)
        });
        let flat = d.flat.as_ref().map_err(Clone::clone).map(|f| {
            let mut inv = f.q.clone();
            inv.extend(&f.dq);
            inv.extend(&f.ddq);
            inv.extend(&f.u);
            FlatTapes {
                output: Compiled::new(&d, &[f.output]),
                derivatives: Compiled::new(&d, &f.derivatives),
                inverse: Compiled::new(&d, &inv),
            }
        });
        let pose = d
            .mechanism
            .pose
            .as_ref()
            .map(|(ids, _)| Compiled::new(&d, ids));
        let figure_roots: Vec<Id> = d.figure.nodes.iter().flatten().copied().collect();
        let figure = (!figure_roots.is_empty()).then(|| Compiled::new(&d, &figure_roots));
        Interpreted {
            pose,
            figure,
            gait: gait::GaitTapes::new(&d),
            params: d.mechanism.params.clone(),
            mass: Compiled::new(&d, &dy.mass),
            bias: Compiled::new(&d, &dy.bias),
            dynamics: Compiled::new(&d, &[dy.mass.clone(), dy.bias.clone()].concat()),
            kinetic: Compiled::new(&d, &[dy.kinetic]),
            potential: Compiled::new(&d, &[dy.potential]),
            swing_foot: d.contact.swing_foot.map(|f| Compiled::new(&d, &f)),
            ground_reaction: Compiled::new(&d, &d.contact.ground_reaction),
            impact,
            flat,
            flat_class,
            derivation: d,
        }
    }

    /// Every compiled tape, in a fixed order.
    fn each_compiled(&mut self, f: &mut dyn FnMut(&mut Compiled)) {
        let mut all: Vec<&mut Compiled> = vec![
            &mut self.mass,
            &mut self.bias,
            &mut self.dynamics,
            &mut self.kinetic,
            &mut self.potential,
            &mut self.ground_reaction,
        ];
        all.extend(self.swing_foot.as_mut());
        all.extend(self.impact.as_mut());
        all.extend(self.pose.as_mut());
        all.extend(self.figure.as_mut());
        all.extend(self.gait.compiled_mut());
        all.extend(self.flat_class.as_mut().map(|(_, c)| c));
        if let Ok(t) = &mut self.flat {
            all.extend([&mut t.output, &mut t.derivatives, &mut t.inverse]);
        }
        for c in all {
            f(c);
        }
    }

    /// The symbolic derivation behind this model.
    pub fn derivation(&self) -> &Derivation {
        &self.derivation
    }

    fn n(&self) -> usize {
        self.derivation.mechanism.coords.len()
    }

    fn not_flat(&self, reason: &str) -> ModelError {
        ModelError::NotFlat {
            model: self.name().to_string(),
            reason: reason.to_string(),
        }
    }
}

fn assert_len<T>(what: &str, v: &[T], n: usize) {
    assert!(v.len() == n, "{what}: expected {n} values, got {}", v.len());
}

impl Model for Interpreted {
    fn name(&self) -> &str {
        &self.derivation.mechanism.name
    }
    fn coordinates(&self) -> Vec<String> {
        self.derivation.mechanism.coords.clone()
    }
    fn inputs(&self) -> Vec<String> {
        self.derivation
            .mechanism
            .inputs
            .iter()
            .map(|i| i.name.clone())
            .collect()
    }
    fn parameters(&self) -> Vec<(String, f64)> {
        self.params.clone()
    }
    fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), ModelError> {
        match self.params.iter_mut().find(|(n, _)| n == name) {
            Some(p) => {
                p.1 = value;
                let params = self.params.clone();
                self.each_compiled(&mut |c| c.lower(&params));
                Ok(())
            }
            None => Err(ModelError::UnknownParameter {
                model: self.name().to_string(),
                name: name.to_string(),
            }),
        }
    }
    fn nominal_pose(&self) -> Option<Vec<f64>> {
        let p = self.pose.as_ref()?;
        Some(p.eval::<f64>(&[], &[], &[], &[]))
    }
    fn joint_limits(&self) -> Vec<(usize, f64, f64)> {
        self.gait.joint_limits()
    }
    fn has_swing_angle(&self) -> bool {
        self.gait.has_swing_angle()
    }
    fn swing_angle<D: Scalar>(&self, q: &[D], dq: &[D]) -> Option<[D; 2]> {
        assert_len("q", q, self.n());
        assert_len("dq", dq, self.n());
        self.gait.swing_angle(q, dq)
    }
    fn figure_layout(&self) -> crate::runtime::FigureLayout {
        self.derivation.figure.layout.clone()
    }
    fn figure_nodes(&self, q: &[f64]) -> Result<Vec<[f64; 2]>, ModelError> {
        check_len("q", q, self.n())?;
        let v = match &self.figure {
            Some(c) => c.eval::<f64>(q, &[], &[], &[]),
            None => Vec::new(),
        };
        let mut out = vec![[0.0, 0.0]];
        out.extend(v.chunks_exact(2).map(|p| [p[0], p[1]]));
        Ok(out)
    }
    fn mass_matrix<D: Scalar>(&self, q: &[D]) -> Vec<D> {
        assert_len("q", q, self.n());
        self.mass.eval(q, &[], &[], &[])
    }
    fn bias<D: Scalar>(&self, q: &[D], dq: &[D]) -> Vec<D> {
        assert_len("q", q, self.n());
        assert_len("dq", dq, self.n());
        self.bias.eval(q, dq, &[], &[])
    }
    fn mass_matrix_and_bias<D: Scalar>(&self, q: &[D], dq: &[D]) -> (Vec<D>, Vec<D>) {
        let n = self.n();
        assert_len("q", q, n);
        assert_len("dq", dq, n);
        let mut d = self.dynamics.eval(q, dq, &[], &[]);
        let h = d.split_off(n * n);
        (d, h)
    }
    fn input_map(&self) -> Vec<f64> {
        self.derivation.dynamics.input_map.clone()
    }
    fn kinetic_energy<D: Scalar>(&self, q: &[D], dq: &[D]) -> D {
        assert_len("q", q, self.n());
        assert_len("dq", dq, self.n());
        self.kinetic.eval_n::<D, 1>(q, dq, &[], &[])[0]
    }
    fn potential_energy<D: Scalar>(&self, q: &[D]) -> D {
        assert_len("q", q, self.n());
        self.potential.eval_n::<D, 1>(q, &[], &[], &[])[0]
    }
    fn swing_foot<D: Scalar>(&self, q: &[D]) -> [D; 2] {
        assert_len("q", q, self.n());
        match &self.swing_foot {
            Some(f) => f.eval_n(q, &[], &[], &[]),
            None => [D::from(f64::NAN); 2],
        }
    }
    fn ground_reaction<D: Scalar>(&self, q: &[D], dq: &[D], ddq: &[D]) -> [D; 2] {
        assert_len("q", q, self.n());
        assert_len("dq", dq, self.n());
        assert_len("ddq", ddq, self.n());
        self.ground_reaction.eval_n(q, dq, ddq, &[])
    }
    fn impact<D: Scalar>(&self, q: &[D], dq: &[D]) -> Result<Impact<D>, ModelError> {
        let n = self.n();
        check_len("q", q, n)?;
        check_len("dq", dq, n)?;
        let Some(impact) = &self.impact else {
            return Err(ModelError::NoContact {
                model: self.name().to_string(),
            });
        };
        let v = impact.eval(q, &[], &[], &[]);
        let ne = n + 2;
        let (de, rest) = v.split_at(ne * ne);
        let (jac, rest) = rest.split_at(2 * n);
        let (qp, rj) = rest.split_at(n);
        impact_from_parts(n, de, jac, qp.to_vec(), rj, dq)
    }
    fn has_contact(&self) -> bool {
        self.impact.is_some()
    }
    fn is_flat(&self) -> bool {
        self.flat.is_ok()
    }
    fn flat_output<D: Scalar>(&self, q: &[D]) -> Result<D, ModelError> {
        let f = self.flat.as_ref().map_err(|r| self.not_flat(r))?;
        check_len("q", q, self.n())?;
        Ok(f.output.eval_n::<D, 1>(q, &[], &[], &[])[0])
    }
    fn flat_derivatives<D: Scalar>(&self, q: &[D], dq: &[D]) -> Result<[D; 4], ModelError> {
        let f = self.flat.as_ref().map_err(|r| self.not_flat(r))?;
        check_len("q", q, self.n())?;
        check_len("dq", dq, self.n())?;
        Ok(f.derivatives.eval_n(q, dq, &[], &[]))
    }
    fn flat_class(&self) -> Option<FlatClassOutput> {
        self.flat_class.as_ref().map(|(o, _)| o.clone())
    }
    fn flat_class_values<D: Scalar>(&self, q: &[D]) -> Result<[D; 2], ModelError> {
        let (_, c) = self
            .flat_class
            .as_ref()
            .ok_or_else(|| self.not_flat("outside the checked flatness class"))?;
        check_len("q", q, self.n())?;
        Ok(c.eval_n::<D, 2>(q, &[], &[], &[]))
    }
    fn flat_inverse<D: Scalar>(&self, y: &[D; 5]) -> Result<FlatPoint<D>, ModelError> {
        let f = self.flat.as_ref().map_err(|r| self.not_flat(r))?;
        let n = self.n();
        let v = f.inverse.eval(&[], &[], &[], y);
        Ok(FlatPoint {
            q: v[..n].to_vec(),
            dq: v[n..2 * n].to_vec(),
            ddq: v[2 * n..3 * n].to_vec(),
            u: v[3 * n..].to_vec(),
        })
    }
}

#[path = "interp_gait.rs"]
mod gait;
