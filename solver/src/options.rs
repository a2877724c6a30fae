//! Typed solver settings.

use std::time::Duration;

/// How the barrier parameter `mu` is driven to zero.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(rename_all = "snake_case", deny_unknown_fields)
)]
pub enum MuStrategy {
    /// Fiacco–McCormick: keep `mu` until the barrier problem is solved to
    /// `kappa_eps * mu`, then `mu <- max(tol/10, min(kappa_mu mu, mu^theta_mu))`.
    Monotone,
    /// Choose `mu` every iteration from the average complementarity (LOQO's
    /// centrality rule), falling back to monotone mode when the KKT error stops
    /// decreasing (as IPOPT's globalisation does).
    Adaptive,
}

/// How the inertia correction's `δw` enters the KKT matrix.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(rename_all = "snake_case", deny_unknown_fields)
)]
pub enum Regularization {
    /// `W + Σ + δw I` (IPOPT's rule).
    Identity,
    /// `W + Σ + δw diag(ω)`, `ω_j` the magnitude of the `j`-th diagonal entry
    /// of the (condensed) primal block `W + Σ + Jᵀ D⁻¹ J`, floored at `1e-8`
    /// of the largest: the correction of the Jacobi-scaled matrix, so that a
    /// variable whose curvature is many orders below another's is not
    /// swamped by a `δw` sized for the other. Measured (docs/flat-plan-iterations.md):
    /// reaches hs016's optimum, but more iterations on the collocation gaits
    /// and no fewer on the flat plan, so not the default.
    Scaled,
}

/// Which Hessian of the Lagrangian the KKT system uses.
///
/// With the `serde` feature: `"exact"`, `"lbfgs"` ([`HessianApprox::LBFGS`])
/// or `{ limited_memory = { memory = N } }` (also spelled `lbfgs = …`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HessianApprox {
    /// `Nlp::eval_hess_lag` (exact from num-dual with [`crate::AutoDiff`]).
    Exact,
    /// Limited-memory BFGS of the Lagrangian with `memory` pairs
    /// (`eval_hess_lag` is never called).
    LimitedMemory {
        /// Number of stored `(s, y)` pairs.
        memory: usize,
    },
}

impl HessianApprox {
    /// L-BFGS with 20 pairs (what `"lbfgs"` means in a serde config).
    pub const LBFGS: Self = Self::LimitedMemory { memory: 20 };
}

/// `HessianApprox` as a name (`"exact"`, `"lbfgs"`) or a table with the memory.
#[cfg(feature = "serde")]
mod hessian_serde {
    use super::HessianApprox;
    use serde::de::{self, MapAccess, Visitor};
    use serde::ser::SerializeStructVariant;
    use std::fmt;

    const VARIANTS: &[&str] = &["exact", "lbfgs", "limited_memory"];

    impl serde::Serialize for HessianApprox {
        fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            match *self {
                Self::Exact => s.serialize_unit_variant("HessianApprox", 0, "exact"),
                h if h == Self::LBFGS => s.serialize_unit_variant("HessianApprox", 1, "lbfgs"),
                Self::LimitedMemory { memory } => {
                    let mut v =
                        s.serialize_struct_variant("HessianApprox", 1, "limited_memory", 1)?;
                    v.serialize_field("memory", &memory)?;
                    v.end()
                }
            }
        }
    }

    #[derive(serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Memory {
        memory: usize,
    }

    struct HessianVisitor;

    impl<'de> Visitor<'de> for HessianVisitor {
        type Value = HessianApprox;

        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            f.write_str("\"exact\", \"lbfgs\" or { limited_memory = { memory = N } }")
        }

        fn visit_str<E: de::Error>(self, v: &str) -> Result<HessianApprox, E> {
            match v {
                "exact" => Ok(HessianApprox::Exact),
                "lbfgs" => Ok(HessianApprox::LBFGS),
                _ => Err(E::unknown_variant(v, VARIANTS)),
            }
        }

        fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<HessianApprox, A::Error> {
            let Some(key) = map.next_key::<String>()? else {
                return Err(de::Error::invalid_length(0, &self));
            };
            let h = match key.as_str() {
                "limited_memory" | "lbfgs" => HessianApprox::LimitedMemory {
                    memory: map.next_value::<Memory>()?.memory,
                },
                k => return Err(de::Error::unknown_variant(k, VARIANTS)),
            };
            if map.next_key::<de::IgnoredAny>()?.is_some() {
                return Err(de::Error::invalid_length(2, &self));
            }
            Ok(h)
        }
    }

    impl<'de> serde::Deserialize<'de> for HessianApprox {
        fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            d.deserialize_any(HessianVisitor)
        }
    }
}

/// Which linear-algebra back-end factorises the KKT system.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(rename_all = "snake_case", deny_unknown_fields)
)]
pub enum LinearSolverChoice {
    /// Sparse from 100 variables on when at most 5% of the augmented KKT
    /// matrix's lower triangle is structurally nonzero; dense otherwise.
    #[default]
    Auto,
    /// Condensed dense Bunch–Kaufman LBLᵀ (nalgebra): best for few variables,
    /// even with thousands of inequality rows.
    Dense,
    /// Augmented sparse Bunch–Kaufman LBLᵀ (faer, AMD ordering, symbolic
    /// analysis once per solve): for many variables with sparse derivatives.
    Sparse,
}

/// Solver settings; defaults follow IPOPT's.
///
/// With the `serde` feature: field names as written here, missing fields
/// take their defaults, unknown fields are errors, `max_wall_time` is in
/// seconds, enums are snake_case (`hessian = { limited_memory = { memory = 6 } }`
/// or `"exact"`).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct Options {
    /// Scaled KKT error tolerance for `Solved`.
    pub tol: f64,
    /// Absolute tolerance on the (unscaled) constraint violation.
    pub constr_viol_tol: f64,
    /// Absolute tolerance on the (unscaled) dual infeasibility.
    pub dual_inf_tol: f64,
    /// Absolute tolerance on the (unscaled) complementarity.
    pub compl_inf_tol: f64,
    /// KKT error tolerance for `SolvedToAcceptableLevel`.
    pub acceptable_tol: f64,
    /// Consecutive acceptable iterations needed to stop there.
    pub acceptable_iter: usize,
    /// Iteration limit (restoration iterations included).
    pub max_iter: usize,
    /// Wall-clock limit.
    #[cfg_attr(feature = "serde", serde(with = "seconds"))]
    pub max_wall_time: Duration,
    /// Barrier update rule.
    pub mu_strategy: MuStrategy,
    /// Initial barrier parameter.
    pub mu_init: f64,
    /// Exact Hessian or L-BFGS.
    pub hessian: HessianApprox,
    /// Dense or sparse KKT factorisation.
    pub linear_solver: LinearSolverChoice,
    /// How the inertia correction's `δw` is applied.
    pub regularization: Regularization,
    /// Relative relaxation of all inequality bounds (IPOPT's `bound_relax_factor`).
    pub bound_relax_factor: f64,
    /// Gradient-based scaling: rows/objective with larger gradients are scaled
    /// down to this infinity norm at the start point (`0` disables scaling).
    pub scaling_max_gradient: f64,
    /// Push of the start point into the interior (absolute, `kappa_1`).
    pub bound_push: f64,
    /// Push of the start point into the interior (relative to the bound gap, `kappa_2`).
    pub bound_frac: f64,
    /// Push used for a warm start (usually much smaller than `bound_push`).
    pub warm_start_bound_push: f64,
    /// `max |x|` above which the iterates are declared diverging.
    pub diverging_iterates_tol: f64,
    /// Record the per-iteration log in [`crate::Solution::log`].
    pub log: bool,
    /// Print the log IPOPT-style on stdout while solving.
    pub print: bool,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            tol: 1e-8,
            constr_viol_tol: 1e-4,
            dual_inf_tol: 1.0,
            compl_inf_tol: 1e-4,
            acceptable_tol: 1e-6,
            acceptable_iter: 15,
            max_iter: 3000,
            max_wall_time: Duration::from_secs(1_000_000),
            mu_strategy: MuStrategy::Monotone,
            mu_init: 0.1,
            hessian: HessianApprox::Exact,
            linear_solver: LinearSolverChoice::Auto,
            regularization: Regularization::Identity,
            bound_relax_factor: 1e-8,
            scaling_max_gradient: 100.0,
            bound_push: 1e-2,
            bound_frac: 1e-2,
            warm_start_bound_push: 1e-9,
            diverging_iterates_tol: 1e20,
            log: true,
            print: false,
        }
    }
}

/// `Duration` as (fractional) seconds.
#[cfg(feature = "serde")]
mod seconds {
    use std::time::Duration;

    pub(super) fn serialize<S: serde::Serializer>(d: &Duration, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_f64(d.as_secs_f64())
    }

    pub(super) fn deserialize<'de, D: serde::Deserializer<'de>>(
        d: D,
    ) -> Result<Duration, D::Error> {
        let v: f64 = serde::Deserialize::deserialize(d)?;
        Duration::try_from_secs_f64(v).map_err(|_| {
            serde::de::Error::custom(format!(
                "max_wall_time must be finite seconds >= 0, got {v}"
            ))
        })
    }
}

/// An invalid setting.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("invalid option `{field}`: {reason}")]
pub struct OptionsError {
    /// Name of the offending field.
    pub field: &'static str,
    /// What is wrong with it.
    pub reason: String,
}

impl Options {
    /// Check every field; the solver calls this first.
    pub fn validate(&self) -> Result<(), OptionsError> {
        let pos = |field: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(OptionsError {
                    field,
                    reason: format!("must be finite and > 0, got {v}"),
                })
            }
        };
        pos("tol", self.tol)?;
        pos("constr_viol_tol", self.constr_viol_tol)?;
        pos("dual_inf_tol", self.dual_inf_tol)?;
        pos("compl_inf_tol", self.compl_inf_tol)?;
        pos("acceptable_tol", self.acceptable_tol)?;
        pos("mu_init", self.mu_init)?;
        pos("bound_push", self.bound_push)?;
        pos("warm_start_bound_push", self.warm_start_bound_push)?;
        pos("diverging_iterates_tol", self.diverging_iterates_tol)?;
        if !(self.bound_frac > 0.0 && self.bound_frac <= 0.5) {
            return Err(OptionsError {
                field: "bound_frac",
                reason: format!("must be in (0, 0.5], got {}", self.bound_frac),
            });
        }
        for (field, v) in [
            ("bound_relax_factor", self.bound_relax_factor),
            ("scaling_max_gradient", self.scaling_max_gradient),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(OptionsError {
                    field,
                    reason: format!("must be finite and >= 0, got {v}"),
                });
            }
        }
        if self.max_iter == 0 {
            return Err(OptionsError {
                field: "max_iter",
                reason: "must be >= 1".into(),
            });
        }
        // Both are finite and positive here.
        if self.acceptable_tol < self.tol {
            return Err(OptionsError {
                field: "acceptable_tol",
                reason: format!("must be >= tol ({}), got {}", self.tol, self.acceptable_tol),
            });
        }
        if let HessianApprox::LimitedMemory { memory: 0 } = self.hessian {
            return Err(OptionsError {
                field: "hessian",
                reason: "L-BFGS memory must be >= 1".into(),
            });
        }
        Ok(())
    }
}

#[cfg(all(test, feature = "serde"))]
mod serde_tests {
    use super::HessianApprox;

    #[test]
    fn hessian_is_a_name_or_a_table_with_the_memory() {
        let h = |s: &str| serde_json::from_str::<HessianApprox>(s);
        assert_eq!(h(r#""exact""#).unwrap(), HessianApprox::Exact);
        assert_eq!(h(r#""lbfgs""#).unwrap(), HessianApprox::LBFGS);
        assert_eq!(
            h(r#"{"lbfgs": {"memory": 3}}"#).unwrap(),
            HessianApprox::LimitedMemory { memory: 3 }
        );
        assert_eq!(
            h(r#"{"limited_memory": {"memory": 6}}"#).unwrap(),
            HessianApprox::LimitedMemory { memory: 6 }
        );
        let e = h(r#""bfgs""#).unwrap_err().to_string();
        assert!(e.contains("bfgs") && e.contains("lbfgs"), "{e}");
        assert!(h(r#"{"lbfgs": {"memory": 3, "pairs": 1}}"#).is_err());
        assert!(h(r#"{"lbfgs": {"memory": 3}, "exact": {}}"#).is_err());
        assert!(h("{}").is_err());
        for x in [
            HessianApprox::Exact,
            HessianApprox::LBFGS,
            HessianApprox::LimitedMemory { memory: 6 },
        ] {
            let text = serde_json::to_string(&x).unwrap();
            assert_eq!(h(&text).unwrap(), x, "{text}");
        }
        assert_eq!(
            serde_json::to_string(&HessianApprox::LBFGS).unwrap(),
            r#""lbfgs""#
        );
    }
}
