//! [`PlanSettings::validate`]: every value checked, each error naming its
//! field by the full dotted path (`solver.tol`).

use super::{PlanSettings, SettingsError};
use solver::HessianApprox;
use std::f64::consts::PI;

/// Fewest B-spline segments `m`: with `0.15 ≤ s_m ≤ 0.85`, `0.15 m ≥ 2`.
/// (Fewer leave the four `s_m` conditions only three free coefficients
/// when `s_m` lies within two segments of an end, where the end conditions
/// fix four: no spline then meets the node data.)
pub const MIN_SPLINE_SEGMENTS: usize = 14;

/// Loosest verification tolerance accepted: "verified" must never depend on
/// a user making the checks lax (absolute, in the constraints' units).
pub const MAX_VERIFY_TOL: f64 = 1e-4;
/// Loosest solver tolerance accepted (`solver.tol`, `solver.acceptable_tol`).
pub const MAX_SOLVER_TOL: f64 = 1e-2;
/// Largest optimiser grid (intervals); a plan's cost grows with it.
pub const MAX_GRID: usize = 400;
/// Largest per-stage iteration limit.
pub const MAX_ITER_LIMIT: usize = 20_000;
/// Default wall-clock limit of one solve (`solver.max_time`, seconds): the
/// default plans take well under a second a stage, so this only bounds a
/// run that went wrong (a huge `max_iter`, a stiff model).
pub const DEFAULT_MAX_TIME: f64 = 300.0;
/// Largest `solver.max_time` accepted (seconds; one day).
pub const MAX_TIME_LIMIT: f64 = 86_400.0;

/// `Err` naming `name` unless `0 < t ≤ MAX_TIME_LIMIT` (so finite).
pub(crate) fn time_limit(t: f64, name: &'static str) -> Result<(), SettingsError> {
    need(t > 0.0 && t <= MAX_TIME_LIMIT, name, || {
        format!(
            "need 0 < max_time ≤ {MAX_TIME_LIMIT} (seconds, finite), got {}",
            Num(t)
        )
    })
}
/// Largest friction coefficient accepted: the row is `|F_T| ≤ μ N`, and a
/// μ this large is no constraint (rubber on concrete is about 1) while its
/// products overflow (`1e308 · N` is not finite).
pub const MAX_FRICTION: f64 = 100.0;

/// `Err` naming `name` unless `μ ≤ MAX_FRICTION`.
pub(crate) fn friction_cap(mu: f64, name: &'static str) -> Result<(), SettingsError> {
    need(mu <= MAX_FRICTION, name, || {
        format!(
            "need friction ≤ {MAX_FRICTION} (a coefficient; leave it unset for no friction \
             row), got {}",
            Num(mu)
        )
    })
}
/// Most relaxed solves before a stage (`stages.swing_homotopy`,
/// `stages.contact_homotopy`): each is a whole solve, so the count bounds
/// the run's cost with `solver.max_time`.
pub const MAX_HOMOTOPY: usize = 50;
/// Largest L-BFGS memory (pairs); each pair costs two vectors per iteration.
const MAX_LBFGS_MEMORY: usize = 200;

/// A number as a message shows it: plain, or with an exponent when it is
/// very small or large (`1e-300`, not 300 zeros).
pub struct Num(pub f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        if v.is_finite() && v != 0.0 && !(1e-4..1e15).contains(&v.abs()) {
            write!(f, "{v:e}")
        } else {
            write!(f, "{v}")
        }
    }
}

fn invalid(name: &'static str, reason: impl Into<String>) -> SettingsError {
    SettingsError::Invalid {
        name,
        reason: reason.into(),
    }
}

/// `Err` naming `name` unless `ok`.
pub(crate) fn need(
    ok: bool,
    name: &'static str,
    reason: impl FnOnce() -> String,
) -> Result<(), SettingsError> {
    if ok {
        Ok(())
    } else {
        Err(invalid(name, reason()))
    }
}

/// `Err` blaming the second of `names` (or the first, if only it is set in
/// the config: [`super::source::locate`]) unless `ok`.
pub(crate) fn need_pair(
    ok: bool,
    names: [&'static str; 2],
    reason: impl FnOnce() -> String,
) -> Result<(), SettingsError> {
    if ok {
        Ok(())
    } else {
        Err(SettingsError::Conflict(Box::new(super::Conflict {
            name: names[1],
            other: names[0],
            reason: reason(),
        })))
    }
}

impl PlanSettings {
    /// Every floating-point setting must be a finite number.
    fn check_finite(&self) -> Result<(), SettingsError> {
        let (g, c) = (&self.guess, &self.constraints);
        let mut named: Vec<(&'static str, f64)> = vec![
            ("guess.period", g.period),
            ("guess.t_mid", g.t_mid),
            ("constraints.period_min", c.period_min),
            ("constraints.period_max", c.period_max),
            ("constraints.q1_minus_min", c.q1_minus_min),
            ("constraints.q1_minus_max", c.q1_minus_max),
            ("constraints.ydd_margin", c.ydd_margin),
            ("constraints.q1_mid_max", c.q1_mid_max),
            ("constraints.pass_margin", c.pass_margin),
            ("constraints.coefficient_max", c.coefficient_max),
            ("constraints.rate_max", c.rate_max),
            ("stages.objective_scale", self.stages.objective_scale),
            ("solver.max_time", self.solver.max_time),
            ("solver.tol", self.solver.tol),
            ("solver.acceptable_tol", self.solver.acceptable_tol),
            ("verify.tol", self.verify.tol),
        ];
        named.extend(c.q1_minus_fixed.map(|v| ("constraints.q1_minus_fixed", v)));
        named.extend(c.speed.map(|v| ("constraints.speed", v)));
        named.extend(c.ydd_max.map(|v| ("constraints.ydd_max", v)));
        named.extend(c.time_scale.map(|v| ("constraints.time_scale", v)));
        named.extend(self.stages.energy_unit.map(|v| ("stages.energy_unit", v)));
        named.extend(c.friction.map(|v| ("constraints.friction", v)));
        const Q_MINUS: [&str; 4] = [
            "guess.q_minus[0]",
            "guess.q_minus[1]",
            "guess.q_minus[2]",
            "guess.q_minus[3]",
        ];
        const Q_MID: [&str; 4] = [
            "guess.q_mid[0]",
            "guess.q_mid[1]",
            "guess.q_mid[2]",
            "guess.q_mid[3]",
        ];
        named.extend(Q_MINUS.iter().zip(g.q_minus).map(|(n, v)| (*n, v)));
        named.extend(Q_MID.iter().zip(g.q_mid).map(|(n, v)| (*n, v)));
        match named.into_iter().find(|(_, v)| !v.is_finite()) {
            Some((name, v)) => Err(invalid(
                name,
                format!("must be a finite number, got {}", Num(v)),
            )),
            None => Ok(()),
        }
    }

    /// Check every value (all numbers finite first); the first problem found is returned.
    pub fn validate(&self) -> Result<(), SettingsError> {
        self.check_finite()?;
        self.validate_basis()?;
        self.validate_guess_and_constraints()?;
        self.validate_stages()?;
        self.validate_solver()?;
        self.validate_verify()
    }

    fn validate_basis(&self) -> Result<(), SettingsError> {
        let b = &self.basis;
        need(b.fourier_terms <= 60, "basis.fourier_terms", || {
            format!("at most 60, got {}", b.fourier_terms)
        })?;
        need(
            (MIN_SPLINE_SEGMENTS..=200).contains(&b.spline_segments),
            "basis.spline_segments",
            || {
                format!(
                    "need {MIN_SPLINE_SEGMENTS} ≤ spline_segments ≤ 200, got {} (the four \
                     conditions at s_m need two whole segments to either end for every \
                     t_m/T in [0.15, 0.85])",
                    b.spline_segments
                )
            },
        )
    }

    // Every number is finite here (`check_finite`), so plain comparisons suffice.
    fn validate_guess_and_constraints(&self) -> Result<(), SettingsError> {
        let (g, c) = (&self.guess, &self.constraints);
        need(c.period_min > 0.0, "constraints.period_min", || {
            format!("must be > 0, got {}", Num(c.period_min))
        })?;
        need_pair(
            c.period_max >= c.period_min,
            ["constraints.period_min", "constraints.period_max"],
            || {
                format!(
                    "need period_min ≤ period_max, got {} and {}",
                    Num(c.period_min),
                    Num(c.period_max)
                )
            },
        )?;
        need(
            g.period >= c.period_min && g.period <= c.period_max,
            "guess.period",
            || {
                format!(
                    "need constraints.period_min ≤ T ≤ constraints.period_max ({} … {}), got {}",
                    Num(c.period_min),
                    Num(c.period_max),
                    Num(g.period)
                )
            },
        )?;
        need(g.t_mid > 0.0 && g.t_mid < g.period, "guess.t_mid", || {
            format!(
                "need 0 < t_mid < period ({}), got {}",
                Num(g.period),
                Num(g.t_mid)
            )
        })?;
        need(
            c.q1_minus_min >= -PI / 2.0,
            "constraints.q1_minus_min",
            || format!("need -π/2 ≤ q1_minus_min, got {}", Num(c.q1_minus_min)),
        )?;
        need(
            c.q1_minus_max <= PI / 2.0,
            "constraints.q1_minus_max",
            || format!("need q1_minus_max ≤ π/2, got {}", Num(c.q1_minus_max)),
        )?;
        need_pair(
            c.q1_minus_max > c.q1_minus_min,
            ["constraints.q1_minus_min", "constraints.q1_minus_max"],
            || {
                format!(
                    "need q1_minus_min < q1_minus_max, got {} and {}",
                    Num(c.q1_minus_min),
                    Num(c.q1_minus_max)
                )
            },
        )?;
        if let Some(q) = c.q1_minus_fixed {
            need(
                q >= c.q1_minus_min && q <= c.q1_minus_max && q != 0.0,
                "constraints.q1_minus_fixed",
                || {
                    format!(
                        "{} is outside [q1_minus_min, q1_minus_max] or zero (no step)",
                        Num(q)
                    )
                },
            )?;
        }
        if let Some(v) = c.speed {
            need(v > 0.0, "constraints.speed", || {
                format!("must be > 0, got {}", Num(v))
            })?;
        }
        need(
            c.ydd_margin > 0.0 && c.ydd_margin < 1.0,
            "constraints.ydd_margin",
            || format!("must lie in (0, 1), got {}", Num(c.ydd_margin)),
        )?;
        need(c.q1_mid_max > 0.0, "constraints.q1_mid_max", || {
            format!("must be > 0, got {}", Num(c.q1_mid_max))
        })?;
        if let Some(mu) = c.friction {
            need(mu > 0.0, "constraints.friction", || {
                format!("must be > 0, got {}", Num(mu))
            })?;
            friction_cap(mu, "constraints.friction")?;
        }
        need(c.pass_margin >= 0.0, "constraints.pass_margin", || {
            format!("must be ≥ 0, got {}", Num(c.pass_margin))
        })?;
        need(
            c.coefficient_max > 0.0,
            "constraints.coefficient_max",
            || format!("must be > 0, got {}", Num(c.coefficient_max)),
        )?;
        for (name, v) in [
            ("constraints.ydd_max", c.ydd_max),
            ("constraints.time_scale", c.time_scale),
            ("stages.energy_unit", self.stages.energy_unit),
        ] {
            if let Some(v) = v {
                need(v > 0.0, name, || format!("must be > 0, got {}", Num(v)))?;
            }
        }
        need(c.rate_max > 0.0, "constraints.rate_max", || {
            format!("must be > 0, got {}", Num(c.rate_max))
        })
    }

    fn validate_stages(&self) -> Result<(), SettingsError> {
        let s = &self.stages;
        need(
            s.grid >= 8 && s.grid.is_multiple_of(2) && s.grid <= MAX_GRID,
            "stages.grid",
            || {
                format!(
                    "must be even, 8 ≤ grid ≤ {MAX_GRID} (cost grows with the grid), got {}",
                    s.grid
                )
            },
        )?;
        need(s.max_grid <= MAX_GRID, "stages.max_grid", || {
            format!(
                "must be ≤ {MAX_GRID} (the largest grid), got {}",
                s.max_grid
            )
        })?;
        for (name, n) in [
            ("stages.swing_homotopy", s.swing_homotopy),
            ("stages.contact_homotopy", s.contact_homotopy),
        ] {
            need(n <= MAX_HOMOTOPY, name, || {
                format!("at most {MAX_HOMOTOPY} relaxed solves (each a whole solve), got {n}")
            })?;
        }
        need(s.objective_scale > 0.0, "stages.objective_scale", || {
            format!("must be > 0, got {}", Num(s.objective_scale))
        })
    }

    fn validate_solver(&self) -> Result<(), SettingsError> {
        let s = &self.solver;
        if let HessianApprox::LimitedMemory { memory } = s.hessian {
            need(
                (1..=MAX_LBFGS_MEMORY).contains(&memory),
                "solver.hessian",
                || format!("need 1 ≤ L-BFGS memory ≤ {MAX_LBFGS_MEMORY}, got {memory}"),
            )?;
        }
        need(
            (1..=MAX_ITER_LIMIT).contains(&s.max_iter),
            "solver.max_iter",
            || format!("need 1 ≤ max_iter ≤ {MAX_ITER_LIMIT}, got {}", s.max_iter),
        )?;
        time_limit(s.max_time, "solver.max_time")?;
        need(
            s.polish_iter <= MAX_ITER_LIMIT,
            "solver.polish_iter",
            || format!("need polish_iter ≤ {MAX_ITER_LIMIT}, got {}", s.polish_iter),
        )?;
        need(s.tol > 0.0 && s.tol <= MAX_SOLVER_TOL, "solver.tol", || {
            format!("need 0 < tol ≤ {MAX_SOLVER_TOL:e}, got {}", Num(s.tol))
        })?;
        need(
            s.acceptable_tol >= s.tol && s.acceptable_tol <= MAX_SOLVER_TOL,
            "solver.acceptable_tol",
            || {
                format!(
                    "need tol ≤ acceptable_tol ≤ {MAX_SOLVER_TOL:e}, got {} (tol {})",
                    Num(s.acceptable_tol),
                    Num(s.tol)
                )
            },
        )
    }

    fn validate_verify(&self) -> Result<(), SettingsError> {
        let v = &self.verify;
        need(v.tol > 0.0 && v.tol <= MAX_VERIFY_TOL, "verify.tol", || {
            format!(
                "need 0 < tol ≤ {MAX_VERIFY_TOL:e}, got {} (a looser check could call an \
                     infeasible gait verified)",
                Num(v.tol)
            )
        })?;
        need((10..=100).contains(&v.factor), "verify.factor", || {
            format!(
                "need 10 ≤ factor ≤ 100 (≥ 10: the verification grid; ≤ 100: memory), got {}",
                v.factor
            )
        })
    }
}
