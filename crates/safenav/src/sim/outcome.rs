//! How a simulated run ended.

use serde::{Deserialize, Serialize};

use crate::grid::Cell;

/// What the robot hit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CollisionWith {
    /// An occupied (or unknown) cell of the true grid.
    Static {
        /// The cell nearest to the robot at contact.
        cell: Cell,
    },
    /// A moving obstacle.
    Moving {
        /// Its index in [`World::moving`](crate::World::moving).
        index: usize,
    },
    /// The outside of the map (which counts as occupied).
    OutsideMap,
}

/// How a run ended. Times are simulated seconds from the start; contact and arrival times are
/// resolved inside the step in which they happen (not rounded to the step's end).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum SimOutcome {
    /// The robot's centre came within `goal_tolerance_m` of the goal, with no collision before.
    Reached {
        /// Arrival time (s).
        t_s: f64,
    },
    /// The robot's disc overlapped an obstacle.
    Collision {
        /// Time of first contact (s).
        t_s: f64,
        /// What it hit.
        with: CollisionWith,
    },
    /// The robot stayed within `stuck_progress_m` of the point where it last made progress for
    /// `stuck_after_s`.
    Stuck {
        /// When the run was declared stuck (s).
        t_s: f64,
    },
    /// `max_time_s` elapsed.
    Timeout {
        /// The time limit as reached by the steps (s).
        t_s: f64,
    },
    /// The simulated state became invalid (a non-finite pose); see
    /// [`SimResult::invariant_violations`](crate::SimResult::invariant_violations). Cannot happen
    /// unless the simulator has a bug: commands are sanitised before integration.
    Aborted {
        /// When (s).
        t_s: f64,
    },
}

impl SimOutcome {
    /// The time at which the run ended (s).
    pub fn t_s(&self) -> f64 {
        match *self {
            SimOutcome::Reached { t_s }
            | SimOutcome::Collision { t_s, .. }
            | SimOutcome::Stuck { t_s }
            | SimOutcome::Timeout { t_s }
            | SimOutcome::Aborted { t_s } => t_s,
        }
    }

    /// True for [`SimOutcome::Reached`].
    pub fn is_reached(&self) -> bool {
        matches!(self, SimOutcome::Reached { .. })
    }

    /// A short lowercase name for reports: `reached`, `collision`, `stuck`, `timeout`, `aborted`.
    pub fn name(&self) -> &'static str {
        match self {
            SimOutcome::Reached { .. } => "reached",
            SimOutcome::Collision { .. } => "collision",
            SimOutcome::Stuck { .. } => "stuck",
            SimOutcome::Timeout { .. } => "timeout",
            SimOutcome::Aborted { .. } => "aborted",
        }
    }
}
