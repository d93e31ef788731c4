//! The seam between the simulator and the navigation algorithms.

use std::borrow::Cow;
use std::time::Duration;

use serde::{Deserialize, Serialize};

use crate::geometry::Pose2;
use crate::grid::{Cell, OccupancyGrid};
use crate::sim::sensing::SensedObstacle;

pub use crate::local::robot::RobotState;

/// What the robot senses, handed to the controller at each control period.
#[derive(Debug, Clone, Copy)]
pub struct Sensed<'a> {
    /// Unmapped static cells seen since the previous control call (at the first call: those
    /// seen at t = 0). Each cell is reported exactly once per run, so a controller can update
    /// its own map and clearance incrementally.
    pub new_static_cells: &'a [Cell],
    /// Every moving obstacle within range now.
    pub moving: &'a [SensedObstacle],
    /// The sensor range (m).
    pub sensor_range_m: f64,
    /// The map plus every unmapped cell seen so far (occupied): the same knowledge as the
    /// accumulated `new_static_cells`, for controllers that prefer a whole grid.
    pub known_map: &'a OccupancyGrid,
}

/// What a controller reports along with its command, for the trace and animations. Nothing in
/// it influences the simulation.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct StepInfo {
    /// Index of the local goal the controller is heading for (e.g. into the key turning nodes).
    pub local_goal_index: Option<usize>,
    /// An opaque label of the controller's mode (e.g. which adaptive weight set is in force);
    /// `Cow` so a static label costs no allocation.
    pub weight_mode: Option<Cow<'static, str>>,
    /// Wall-clock time the controller spent computing this command (recorded, never used by
    /// the simulation).
    pub compute_time: Duration,
    /// The chosen predicted trajectory (world poses), may be empty.
    pub predicted: Vec<Pose2>,
    /// A free-form remark ("no admissible command: rotating in place").
    pub note: Option<String>,
}

/// A controller's answer for one control period.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ControlCommand {
    /// Commanded linear velocity (m/s).
    pub v_m_s: f64,
    /// Commanded angular velocity (rad/s), counter-clockwise positive.
    pub omega_rad_s: f64,
    /// What to record.
    pub info: StepInfo,
}

impl ControlCommand {
    /// A command with no extra information.
    pub fn new(v_m_s: f64, omega_rad_s: f64) -> Self {
        Self {
            v_m_s,
            omega_rad_s,
            info: StepInfo::default(),
        }
    }
}

/// A navigation algorithm driven by the simulator.
pub trait Controller {
    /// Called once per control period; returns the commanded (v, ω) and what to record.
    ///
    /// `t_s` is the simulated time (s). The command is held until the next call. The simulator
    /// clamps it to its limits (recording a violation when they are exceeded) and replaces a
    /// non-finite component by 0 (also recorded).
    fn control(&mut self, t_s: f64, state: &RobotState, sensed: &Sensed<'_>) -> ControlCommand;
}

impl<C: Controller + ?Sized> Controller for &mut C {
    fn control(&mut self, t_s: f64, state: &RobotState, sensed: &Sensed<'_>) -> ControlCommand {
        (**self).control(t_s, state, sensed)
    }
}

impl<C: Controller + ?Sized> Controller for Box<C> {
    fn control(&mut self, t_s: f64, state: &RobotState, sensed: &Sensed<'_>) -> ControlCommand {
        (**self).control(t_s, state, sensed)
    }
}
