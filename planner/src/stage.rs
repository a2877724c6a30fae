//! The stages of a plan and which of the report's constraints each imposes.

use serde::{Deserialize, Serialize};

/// One stage of the plan; each warm-starts from the one before.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    /// Stage 0: only (40) `|ÿ| ≤ 1 − δ` (ÿ is finite everywhere), objective
    /// = distance to the guess. Turns the report's NaN start real.
    Feasibility,
    /// Stage 1 (report §4.2): (34), (35), (40); objective on.
    First,
    /// Stage 2 (report §4.3): + (38) `q̇1 ≤ 0`.
    Second,
    /// Stage 3 (report §4.4): + (41) as meant: the swing leg's absolute rate
    /// `φ̇ = q̇1 + q̇2` is `≤ 0` on `[0, t_r]` and `≥ 0` on `[t_r, T]`
    /// (a single reversal at a free `t_r`).
    Third,
    /// Final: all of (34)–(41): + (36) `N ≥ 0`, (37) `h ≥ 0` (exact
    /// scuffing treatment: `q_m = (0, π)` pinned, `2 q̇1 + q̇2 ≥ margin` at
    /// `t_m`, `h ≥ 0` on the grid), (39) (`q_m1 = 0`), and impact validity
    /// (normal impulse ≥ 0, trailing foot lifts off, optional friction).
    Final,
}

impl Stage {
    /// All stages in order.
    pub const ALL: [Stage; 5] = [
        Stage::Feasibility,
        Stage::First,
        Stage::Second,
        Stage::Third,
        Stage::Final,
    ];

    /// Short label for tables and file names (`stage0` … `stage4`).
    pub fn index(self) -> usize {
        Stage::ALL.iter().position(|&s| s == self).unwrap_or(0)
    }

    /// Human-readable name.
    pub fn label(self) -> &'static str {
        match self {
            Stage::Feasibility => "0 feasibility (40)",
            Stage::First => "1 (34,35,40)",
            Stage::Second => "2 +(38)",
            Stage::Third => "3 +(41 as meant)",
            Stage::Final => "4 all (34)-(41)",
        }
    }

    /// Whether the objective (∫u² …) is on (stages ≥ 1).
    pub fn has_objective(self) -> bool {
        self != Stage::Feasibility
    }
    /// (38) `q̇1 ≤ 0`.
    pub fn forward_stance(self) -> bool {
        matches!(self, Stage::Second | Stage::Third | Stage::Final)
    }
    /// (41) as meant (single swing reversal).
    pub fn swing(self) -> bool {
        matches!(self, Stage::Third | Stage::Final)
    }
    /// (36), (37), (39) and impact validity.
    pub fn contact(self) -> bool {
        self == Stage::Final
    }
}
