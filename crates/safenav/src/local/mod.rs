//! Local planning: the robot model and dynamic window (eqs 8-10), what the local planner knows
//! about obstacles, the Dynamic Window Approach (eqs 11-16, 21) and the adaptive weight strategy
//! (section 3.2, eqs 17-20).
//!
//! The seam is the small [`LocalPlanner`] trait: the fusion loop asks a local planner for one
//! velocity command per control period. [`crate::Dwa`] is the paper's planner; [`crate::Apf`], the
//! artificial potential field of the AC-APF baseline, sits behind the same trait.

use serde::{Deserialize, Serialize};

use crate::geometry::{Point2, Pose2};

pub(crate) mod adaptive;
pub(crate) mod apf;
pub(crate) mod dwa;
pub(crate) mod obstacles;
pub(crate) mod patrol;
pub(crate) mod robot;
pub(crate) mod tracked;

use dwa::{SampleEvaluation, Weights};
use obstacles::ObstacleView;
use robot::RobotState;

/// Why a local planner (or one of its parameter sets) refused its input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LocalError {
    /// A parameter is NaN, infinite, negative or zero where it must be positive, or too large.
    #[error("parameter `{name}` = {value} is invalid: {reason}")]
    InvalidParameter {
        /// The field's name, e.g. `"linear_accel_m_s2"`.
        name: &'static str,
        /// The value supplied.
        value: f64,
        /// What it must be.
        reason: &'static str,
    },
    /// A lower limit exceeds its upper limit.
    #[error("`{min_name}` = {min} exceeds `{max_name}` = {max}")]
    MinAboveMax {
        /// Name of the lower limit.
        min_name: &'static str,
        /// Value of the lower limit.
        min: f64,
        /// Name of the upper limit.
        max_name: &'static str,
        /// Value of the upper limit.
        max: f64,
    },
    /// A per-call input (state, goal, distance) is not finite or out of range.
    #[error("input `{name}` = {value} is invalid: {reason}")]
    InvalidInput {
        /// The input's name, e.g. `"state.pose.x"`.
        name: &'static str,
        /// The value supplied.
        value: f64,
        /// What it must be.
        reason: &'static str,
    },
    /// The caller's global cost function returned NaN, an infinity or a negative number.
    #[error("global cost at ({}, {}) is {value}; it must be finite and >= 0", .at.x, .at.y)]
    InvalidGlobalCost {
        /// Where it was evaluated (end of a predicted trajectory, m).
        at: Point2,
        /// What it returned.
        value: f64,
    },
    /// The sampling would produce more velocity samples than the planner accepts.
    #[error("{count} velocity samples per cycle exceed the limit of {max}")]
    TooManySamples {
        /// Samples the parameters ask for (worst case).
        count: usize,
        /// The limit ([`crate::MAX_SAMPLES`]).
        max: usize,
    },
    /// Samples times prediction steps exceed what one cycle may trace: each parameter alone is
    /// in range, but together they would take far beyond any control period.
    #[error(
        "{samples} velocity samples x {steps} prediction steps = {work} trajectory steps per cycle exceed the limit of {max} (coarsen the sampling or shorten the horizon)"
    )]
    TooMuchWork {
        /// Samples the parameters ask for (worst case).
        samples: usize,
        /// Prediction steps per sample.
        steps: usize,
        /// Their product.
        work: usize,
        /// The limit ([`crate::MAX_TRAJECTORY_STEPS`]).
        max: usize,
    },
    /// The prediction horizon needs more steps than the planner accepts.
    #[error("{steps} prediction steps exceed the limit of {max}")]
    TooManySteps {
        /// Steps the parameters ask for (`ceil(horizon / dt)`).
        steps: usize,
        /// The limit ([`crate::MAX_STEPS`]).
        max: usize,
    },
    /// The occupancy grid and the clearance map given together do not describe the same map.
    #[error(
        "grid ({grid_width} x {grid_height}, {grid_resolution_m} m) does not match the clearance \
         map ({map_width} x {map_height}, {map_resolution_m} m)"
    )]
    MapMismatch {
        /// Grid width in cells.
        grid_width: usize,
        /// Grid height in cells.
        grid_height: usize,
        /// Grid resolution (m).
        grid_resolution_m: f64,
        /// Clearance map width in cells.
        map_width: usize,
        /// Clearance map height in cells.
        map_height: usize,
        /// Clearance map resolution (m).
        map_resolution_m: f64,
    },
    /// A dynamic obstacle has a non-finite or negative field.
    #[error("dynamic obstacle #{index}: `{field}` = {value} is invalid: {reason}")]
    InvalidObstacle {
        /// Index in the slice given to the view.
        index: usize,
        /// The field, e.g. `"radius_m"`.
        field: &'static str,
        /// The value supplied.
        value: f64,
        /// What it must be.
        reason: &'static str,
    },
}

/// One local planning query: everything a local planner may use for one control period.
#[derive(Clone, Copy)]
pub struct LocalRequest<'a> {
    /// The robot's current pose and velocity.
    pub state: RobotState,
    /// The current local goal (a key turning node in the fusion), world metres.
    pub local_goal: Point2,
    /// The known obstacles: the map's clearance and the dynamic obstacles.
    pub view: ObstacleView<'a>,
    /// Evaluation weights for planners that weigh terms (the DWA's α, β, γ, η); `None` uses the
    /// planner's configured weights. Planners without weighted terms ignore it.
    pub weights: Option<Weights>,
    /// The fusion's global path term `G' = F(p)` (eq 21), smaller is better; `None` leaves the
    /// term out.
    pub global_cost: Option<&'a dyn Fn(Point2) -> f64>,
    /// The distance (m, finite, >= 0) within which the robot must be able to come to rest, or
    /// slow to the next corner speed: planners that honour it cap `|v| <= sqrt(2 v̇_b d)`.
    /// `None` disables the stop-at-goal cap.
    pub braking_room_m: Option<f64>,
    /// The caller's control period (s, finite, > 0): the command is held this long. The dynamic
    /// window (eq 10, `v ± v̇ dt`) is taken over it, so the commanded accelerations respect the
    /// limits at any control rate. The planners' `control_period_s` parameter is only the
    /// configured default a caller may pass here.
    pub dt_s: f64,
    /// The clearance margin to keep this cycle (m, finite, >= 0), for planners that keep one
    /// (the DWA with [`DwaParams::keep_margin`](crate::DwaParams::keep_margin)); `None` keeps
    /// the robot's [`RobotLimits::clearance_margin_m`](crate::RobotLimits::clearance_margin_m).
    /// The navigator passes less where its route leaves less room.
    pub clearance_margin_m: Option<f64>,
}

impl LocalRequest<'_> {
    /// Checks every per-call input, naming the first bad one: a finite state and goal, a finite
    /// braking room >= 0, a finite period > 0.
    pub fn validate(&self) -> Result<(), LocalError> {
        let s = &self.state;
        for (name, value) in [
            ("state.pose.x", s.pose.x),
            ("state.pose.y", s.pose.y),
            ("state.pose.yaw", s.pose.yaw),
            ("state.v_m_s", s.v_m_s),
            ("state.omega_rad_s", s.omega_rad_s),
            ("local_goal.x", self.local_goal.x),
            ("local_goal.y", self.local_goal.y),
        ] {
            if !value.is_finite() {
                return Err(LocalError::InvalidInput {
                    name,
                    value,
                    reason: "must be finite",
                });
            }
        }
        if let Some(g) = self.braking_room_m
            && !(g.is_finite() && g >= 0.0)
        {
            return Err(LocalError::InvalidInput {
                name: "braking_room_m",
                value: g,
                reason: "must be finite and >= 0",
            });
        }
        if let Some(m) = self.clearance_margin_m
            && !(m.is_finite() && m >= 0.0)
        {
            return Err(LocalError::InvalidInput {
                name: "clearance_margin_m",
                value: m,
                reason: "must be finite and >= 0",
            });
        }
        if !(self.dt_s.is_finite() && self.dt_s > 0.0) {
            return Err(LocalError::InvalidInput {
                name: "dt_s",
                value: self.dt_s,
                reason: "must be finite and > 0",
            });
        }
        Ok(())
    }
}

impl std::fmt::Debug for LocalRequest<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LocalRequest")
            .field("state", &self.state)
            .field("local_goal", &self.local_goal)
            .field("view", &self.view)
            .field("weights", &self.weights)
            .field("global_cost", &self.global_cost.map(|_| "<fn>"))
            .field("braking_room_m", &self.braking_room_m)
            .field("dt_s", &self.dt_s)
            .finish()
    }
}

/// How a local planner arrived at its command.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LocalOutcome {
    /// An admissible sample won (for the APF: the field's force gave the command).
    Selected,
    /// No admissible command: the fallback stops (as far as the window allows) and turns toward
    /// the goal. Also the APF's zero-force fallback (a local minimum).
    NoAdmissible,
    /// Every command meets a moving obstacle within the horizon: the best one that can still
    /// brake to rest before the contact (passive safety) was chosen, or, when none can, the one
    /// whose contact comes latest.
    Evading,
}

/// A local planner's answer: the velocity command for the next control period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalCommand {
    /// Commanded linear velocity (m/s).
    pub v_m_s: f64,
    /// Commanded angular velocity (rad/s, counter-clockwise positive).
    pub omega_rad_s: f64,
    /// How the command was found.
    pub outcome: LocalOutcome,
}

/// A local planner: one velocity command per control period. Implementations keep their own
/// buffers across calls.
pub trait LocalPlanner {
    /// A short name for reports (`"dwa"`).
    fn name(&self) -> &str;

    /// The command for the next control period (`request.dt_s` long).
    fn command(&mut self, request: &LocalRequest<'_>) -> Result<LocalCommand, LocalError>;

    /// The predicted trajectory of the last command, starting at the robot's pose (the DWA's
    /// chosen one); empty for planners that do not predict (the APF).
    fn predicted_trajectory(&self) -> &[Pose2] {
        &[]
    }

    /// Every sample the last cycle evaluated, with its scores (the DWA); empty for planners
    /// that do not sample.
    fn last_samples(&self) -> &[SampleEvaluation] {
        &[]
    }
}
