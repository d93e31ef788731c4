//! Why a navigator could not be built, or refused one cycle's input.

use crate::geometry::Point2;
use crate::global::plan::PlanError;
use crate::local::LocalError;

/// Why a navigator could not be built, or refused one cycle's input. A robot given this error
/// must not keep driving on its last command: [`crate::Controller::control`] turns every one of
/// them into a stop.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NavError {
    /// The global planner refused the query.
    #[error("global planning: {0}")]
    Plan(#[from] PlanError),
    /// The local planner refused its parameters or input.
    #[error("local planning: {0}")]
    Local(#[from] LocalError),
    /// The global planner found no path (or ran out of budget).
    #[error("no global path from the start to the goal ({status})")]
    NoGlobalPath {
        /// How the search ended.
        status: &'static str,
    },
    /// A parameter is out of range.
    #[error("parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// A per-cycle input is NaN or infinite (or `dt_s` not positive).
    #[error("input `{name}` = {value} is invalid: {reason}")]
    InvalidInput {
        /// The input, e.g. `"state.pose.x"`, `"moving[2].velocity_m_s"`, `"dt_s"`.
        name: String,
        /// The value given.
        value: f64,
        /// What it must be.
        reason: &'static str,
    },
    /// A point (`start`, `goal`, `pose`) or cell lies outside the navigator's map.
    #[error("{what} ({}, {}) m is outside the map", .at.x, .at.y)]
    OutsideMap {
        /// Which input.
        what: &'static str,
        /// Where it is (world m).
        at: Point2,
    },
    /// The robot's centre is inside a known obstacle: its pose or the map is wrong.
    #[error("{what} ({}, {}) m is inside a known obstacle", .at.x, .at.y)]
    InsideObstacle {
        /// Which input.
        what: &'static str,
        /// Where it is (world m).
        at: Point2,
    },
}
