//! What a global planner returns, and why it can refuse a query.

use std::time::Duration;

use serde::{Deserialize, Serialize};

use crate::geometry::Point2;
use crate::global::astar::SearchStatus;
use crate::grid::Cell;

/// The result of one global planning query. "No path" is an outcome here, not an error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// How the search ended.
    pub status: SearchStatus,
    /// The grid path from start to goal, consecutive cells adjacent (empty unless found, and for
    /// planners that do not work on cells).
    pub cells: Vec<Cell>,
    /// The path the robot is told to follow, world metres: key turning nodes for improved A*,
    /// every cell centre for traditional A* (empty unless found).
    pub waypoints: Vec<Point2>,
    /// The waypoints as cells, where the planner works on cells.
    pub waypoint_cells: Vec<Cell>,
    /// Search cost at the goal in cells (length plus any accumulated safety penalties).
    pub cost: f64,
    /// Nodes expanded (popped and closed).
    pub expansions: usize,
    /// Wall-clock time of the search.
    pub search_time: Duration,
    /// Wall-clock time of the post-processing (key turning node extraction).
    pub simplify_time: Duration,
}

impl Plan {
    /// A not-found plan with empty vectors: the buffer to hand to
    /// [`GridPlanner::plan_into`](crate::GridPlanner::plan_into).
    pub fn empty() -> Self {
        Self {
            status: SearchStatus::NoPath,
            cells: Vec::new(),
            waypoints: Vec::new(),
            waypoint_cells: Vec::new(),
            cost: f64::INFINITY,
            expansions: 0,
            search_time: Duration::ZERO,
            simplify_time: Duration::ZERO,
        }
    }

    /// True when a path was found.
    pub fn found(&self) -> bool {
        self.status == SearchStatus::Found
    }

    /// The paper's "search time": search plus post-processing, in milliseconds.
    pub fn planning_time_ms(&self) -> f64 {
        (self.search_time + self.simplify_time).as_secs_f64() * 1e3
    }
}

/// Why a query or a planner's parameters were refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The start cell is outside the map.
    #[error("start cell {cell} is outside the {width} x {height} map")]
    StartOutside {
        /// The start.
        cell: Cell,
        /// Map width (cells).
        width: usize,
        /// Map height (cells).
        height: usize,
    },
    /// The goal cell is outside the map.
    #[error("goal cell {cell} is outside the {width} x {height} map")]
    GoalOutside {
        /// The goal.
        cell: Cell,
        /// Map width (cells).
        width: usize,
        /// Map height (cells).
        height: usize,
    },
    /// The start cell is occupied or unknown.
    #[error("start cell {cell} is occupied or unknown")]
    StartBlocked {
        /// The start.
        cell: Cell,
    },
    /// The goal cell is occupied or unknown.
    #[error("goal cell {cell} is occupied or unknown")]
    GoalBlocked {
        /// The goal.
        cell: Cell,
    },
    /// The robot disc at the start would overlap an obstacle.
    #[error(
        "start cell {cell} is in collision: clearance {clearance_m:.3} m < robot radius {robot_radius_m:.3} m"
    )]
    StartInCollision {
        /// The start.
        cell: Cell,
        /// Its clearance (m).
        clearance_m: f64,
        /// The robot radius (m).
        robot_radius_m: f64,
    },
    /// The robot disc at the goal would overlap an obstacle.
    #[error(
        "goal cell {cell} is in collision: clearance {clearance_m:.3} m < robot radius {robot_radius_m:.3} m"
    )]
    GoalInCollision {
        /// The goal.
        cell: Cell,
        /// Its clearance (m).
        clearance_m: f64,
        /// The robot radius (m).
        robot_radius_m: f64,
    },
    /// A parameter is out of range.
    #[error("parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// What is wrong with it.
        reason: String,
    },
}

/// A global planner: a path from a start cell to a goal cell on the map it was built for.
pub trait GlobalPlanner {
    /// A short name for reports (`astar`, `improved-astar`, ...).
    fn name(&self) -> &str;

    /// Plans from `start` to `goal`.
    fn plan(&mut self, start: Cell, goal: Cell) -> Result<Plan, PlanError>;
}
