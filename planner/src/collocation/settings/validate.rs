//! [`CollocationSettings::validate`]: every value checked (numbers finite,
//! ranges, ceilings on the tolerances), each error naming its field by the
//! full dotted path (`collocation.solver.tol`).

use super::CollocationSettings;
use crate::settings::validate::{Num, need, time_limit};
use crate::settings::{MAX_ITER_LIMIT, MAX_SOLVER_TOL, MAX_VERIFY_TOL, SettingsError};

/// Loosest re-simulation tolerance accepted (`collocation.verify.sim_tol`):
/// state deviation, impact-time error and periodicity error, in the
/// model's units; "verified" must not depend on a lax check.
pub const MAX_SIM_TOL: f64 = 1e-2;

/// Largest collocation grid (intervals).
const MAX_INTERVALS: usize = 400;

/// `Err` naming `name` unless `v` is a finite number `> 0`.
fn positive(v: f64, name: &'static str) -> Result<(), SettingsError> {
    need(v > 0.0 && v.is_finite(), name, || {
        format!("must be finite and > 0, got {}", Num(v))
    })
}

impl CollocationSettings {
    /// The period bounds `(tmin, tmax)` once the defaults from the model's
    /// time scale are filled in: an error naming the bound that was set
    /// unless `tmin ≤ tmax` (a set `period_min` above the default `4 τ`,
    /// or a set `period_max` below the default `0.2 τ`).
    pub fn check_period_bounds(&self, tmin: f64, tmax: f64) -> Result<(), SettingsError> {
        let c = &self.constraints;
        let name = match (c.period_min, c.period_max) {
            (Some(_), None) => "collocation.constraints.period_min",
            _ => "collocation.constraints.period_max",
        };
        need(tmin <= tmax, name, || {
            format!(
                "need period_min ≤ period_max, got {} and {} (an unset bound comes from the \
                 model's time scale τ: period_min = 0.2 τ, period_max = 4 τ)",
                Num(tmin),
                Num(tmax)
            )
        })
    }

    /// Check every value; the first problem found is returned.
    pub fn validate(&self) -> Result<(), SettingsError> {
        let n = self.intervals;
        need(
            (4..=MAX_INTERVALS).contains(&n) && n.is_multiple_of(2),
            "collocation.intervals",
            || format!("must be even, 4 ≤ N ≤ {MAX_INTERVALS}, got {n}"),
        )?;
        need(
            self.input_rate >= 0.0 && self.input_rate.is_finite(),
            "collocation.input_rate",
            || format!("must be finite and ≥ 0, got {}", Num(self.input_rate)),
        )?;
        need(
            self.max_intervals <= MAX_INTERVALS,
            "collocation.max_intervals",
            || {
                format!(
                    "must be ≤ {MAX_INTERVALS} (the largest grid), got {}",
                    self.max_intervals
                )
            },
        )?;
        if let Some(t) = self.guess.period {
            positive(t, "collocation.guess.period")?;
        }
        self.validate_constraints()?;
        self.validate_solver()?;
        self.validate_verify()
    }

    fn validate_constraints(&self) -> Result<(), SettingsError> {
        let c = &self.constraints;
        if let Some(l) = c.step_length {
            positive(l, "collocation.constraints.step_length")?;
        }
        positive(c.min_step, "collocation.constraints.min_step")?;
        if let Some(t) = c.period_min {
            positive(t, "collocation.constraints.period_min")?;
        }
        if let Some(t) = c.period_max {
            positive(t, "collocation.constraints.period_max")?;
        }
        if let (Some(a), Some(b)) = (c.period_min, c.period_max) {
            need(a <= b, "collocation.constraints.period_max", || {
                format!(
                    "need period_min ≤ period_max, got {} and {}",
                    Num(a),
                    Num(b)
                )
            })?;
        }
        if let Some(mu) = c.friction {
            positive(mu, "collocation.constraints.friction")?;
            crate::settings::validate::friction_cap(mu, "collocation.constraints.friction")?;
        }
        if let Some(m) = c.ydd_margin {
            need(
                m > 0.0 && m < 1.0,
                "collocation.constraints.ydd_margin",
                || format!("must lie in (0, 1), got {}", Num(m)),
            )?;
        }
        let p = c.pass_margin;
        need(
            p >= 0.0 && p.is_finite(),
            "collocation.constraints.pass_margin",
            || format!("must be finite and ≥ 0, got {}", Num(p)),
        )?;
        positive(c.rate_max, "collocation.constraints.rate_max")?;
        if let Some(u) = c.input_max {
            positive(u, "collocation.constraints.input_max")?;
        }
        Ok(())
    }

    fn validate_solver(&self) -> Result<(), SettingsError> {
        let s = &self.solver;
        need(
            s.tol > 0.0 && s.tol <= MAX_SOLVER_TOL,
            "collocation.solver.tol",
            || format!("need 0 < tol ≤ {MAX_SOLVER_TOL:e}, got {}", Num(s.tol)),
        )?;
        need(
            s.acceptable_tol >= s.tol && s.acceptable_tol <= MAX_SOLVER_TOL,
            "collocation.solver.acceptable_tol",
            || {
                format!(
                    "need tol ≤ acceptable_tol ≤ {MAX_SOLVER_TOL:e}, got {} (tol {})",
                    Num(s.acceptable_tol),
                    Num(s.tol)
                )
            },
        )?;
        need(
            (1..=MAX_ITER_LIMIT).contains(&s.max_iter),
            "collocation.solver.max_iter",
            || format!("need 1 ≤ max_iter ≤ {MAX_ITER_LIMIT}, got {}", s.max_iter),
        )?;
        time_limit(s.max_time, "collocation.solver.max_time")
    }

    fn validate_verify(&self) -> Result<(), SettingsError> {
        let v = &self.verify;
        need(
            v.tol > 0.0 && v.tol <= MAX_VERIFY_TOL,
            "collocation.verify.tol",
            || {
                format!(
                    "need 0 < tol ≤ {MAX_VERIFY_TOL:e}, got {} (a looser check could call an \
                     infeasible gait verified)",
                    Num(v.tol)
                )
            },
        )?;
        need(
            (10..=100).contains(&v.factor),
            "collocation.verify.factor",
            || {
                format!(
                    "need 10 ≤ factor ≤ 100 (≥ 10: the verification grid; ≤ 100: memory), got {}",
                    v.factor
                )
            },
        )?;
        need(
            v.sim_tol > 0.0 && v.sim_tol <= MAX_SIM_TOL,
            "collocation.verify.sim_tol",
            || format!("need 0 < sim_tol ≤ {MAX_SIM_TOL:e}, got {}", Num(v.sim_tol)),
        )
    }
}
