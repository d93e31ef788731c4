//! The robot-facing seam: what a robot (or the simulator) hands the navigator each control
//! cycle, and what it gets back. Nothing here knows about the simulator: `sim/` drives a
//! [`Controller`] exactly as a robot driver would.

use std::borrow::Cow;
use std::time::Duration;

use serde::{Deserialize, Serialize};

use crate::geometry::{Point2, Pose2};
use crate::grid::Cell;
use crate::local::dwa::Weights;
use crate::local::robot::RobotState;
use crate::local::tracked::TrackedObstacle;
use crate::nav::recovery::Recovery;

/// What the robot senses, handed to the controller once per control cycle.
#[derive(Debug, Clone, Copy)]
pub struct Sensed<'a> {
    /// Time of these readings (s, any monotonic clock; the simulator's time in simulation).
    /// Used for the navigator's progress bookkeeping (when to replan), never for kinematics:
    /// the period the command is held for is the `dt_s` argument of [`Controller::control`].
    pub t_s: f64,
    /// Static cells seen occupied that the navigator's map did not show, since the previous call.
    /// Duplicates and cells already known occupied are allowed (they cost nothing).
    pub new_static_cells: &'a [Cell],
    /// Every tracked moving obstacle within sensor range now.
    pub moving: &'a [TrackedObstacle],
    /// The sensor saw every cell whose centre is within this distance (m) of the robot's centre
    /// this cycle: those not in `new_static_cells` (nor known occupied) are free. It clears
    /// unknown space ([`crate::UnknownSpace`]); `None`: no free-space information (nothing is
    /// cleared; a laser driver reporting rays would pass the range all its rays reached).
    pub clear_within_m: Option<f64>,
    /// Segments (world metres) the sensor saw free this cycle, e.g. a laser's beams up to a cell
    /// short of their returns: the cells they pass are cleared ([`crate::UnknownSpace`]).
    /// Empty: none.
    pub free_segments: &'a [(Point2, Point2)],
}

/// How the navigator stands after a cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NavStatus {
    /// Following the plan: the local planner chose an admissible command.
    Driving,
    /// Within the goal tolerance: the command is a stop.
    Arrived,
    /// The global path was blocked by obstacles the map did not show and was replanned this
    /// cycle from the robot's position.
    Replanned,
    /// The path is blocked and replanning found no way (the robot keeps trying its old path
    /// and says so every cycle it retries).
    Blocked,
    /// No admissible command: the local planner's fallback (stop, turn toward the local goal).
    NoAdmissibleCommand,
    /// Every command meets a moving obstacle: the one whose contact comes latest.
    Evading,
    /// No progress was made: a recovery behaviour is running ([`StepInfo::recovery`] says which).
    Recovering,
    /// No progress, and every recovery behaviour was tried: the navigator gave up on this goal
    /// and commands a stop (until a new goal or map).
    Stuck,
    /// The navigator refused this cycle's input ([`crate::nav::NavError`]) and commands a stop;
    /// only reported through [`Controller::control`], whose note says why.
    Stopped,
}

impl NavStatus {
    /// The kebab-case name used in traces and status topics.
    pub fn name(self) -> &'static str {
        match self {
            NavStatus::Driving => "driving",
            NavStatus::Arrived => "arrived",
            NavStatus::Replanned => "replanned",
            NavStatus::Blocked => "blocked",
            NavStatus::NoAdmissibleCommand => "no-admissible-command",
            NavStatus::Evading => "evading",
            NavStatus::Recovering => "recovering",
            NavStatus::Stuck => "stuck",
            NavStatus::Stopped => "stopped",
        }
    }
}

/// What a controller reports along with its command, for traces, recordings and status topics.
/// Nothing in it influences the simulation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StepInfo {
    /// How the navigator stands.
    pub status: NavStatus,
    /// Index of the local goal the navigator is heading for (into its waypoints).
    pub local_goal_index: Option<usize>,
    /// The local goal itself (world m).
    pub local_goal: Option<Point2>,
    /// Which weight set is in force (`heading-first`, `obstacle-first`, `fixed`, `apf`); `Cow`
    /// so a static label costs no allocation.
    pub weight_mode: Option<Cow<'static, str>>,
    /// The local planner's weights α β γ η this cycle (after the adaptive strategy), for planners
    /// that weigh terms.
    pub weights: Option<Weights>,
    /// The adaptive strategy's conditions 1-3 (eqs 17-20) this cycle, when it is in force.
    pub adaptive_conditions: Option<[bool; 3]>,
    /// Global replans so far.
    pub replans: usize,
    /// Wall-clock time the controller spent computing this command.
    pub compute_time: Duration,
    /// CPU time the calling thread spent computing this command: `compute_time` less the time
    /// the thread was preempted; `None` where the platform has no per-thread CPU clock (or a
    /// controller does not measure it).
    #[serde(default)]
    pub compute_cpu_time: Option<Duration>,
    /// The chosen predicted trajectory (world poses), may be empty.
    pub predicted: Vec<Pose2>,
    /// A remark for the log ("replanned (4 waypoints)").
    pub note: Option<String>,
    /// The recovery behaviour in force this cycle (a replan is in force for the cycle it runs).
    #[serde(default)]
    pub recovery: Option<Recovery>,
}

impl Default for StepInfo {
    fn default() -> Self {
        Self {
            status: NavStatus::Driving,
            local_goal_index: None,
            local_goal: None,
            weight_mode: None,
            weights: None,
            adaptive_conditions: None,
            replans: 0,
            compute_time: Duration::ZERO,
            compute_cpu_time: None,
            predicted: Vec::new(),
            note: None,
            recovery: None,
        }
    }
}

/// A controller's answer for one control cycle.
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

/// Work a controller did after its cycle's command was sent and before the next cycle (a
/// replan the cycle asked for): outside the cycle's latency, inside its period.
#[derive(Debug, Clone, PartialEq)]
pub struct BetweenCycles {
    /// What was done ("replanned (12 waypoints)", "replanning failed: ...").
    pub note: String,
    /// Wall-clock time of the work.
    pub compute_time: Duration,
    /// Thread CPU time of the work (`None` where the platform has no per-thread CPU clock).
    pub compute_cpu_time: Option<Duration>,
}

/// Anything that turns what a robot senses into a velocity command, once per control cycle:
/// the [`crate::Navigator`], or a test's own controller.
pub trait Controller {
    /// The command to hold for the next `dt_s` seconds (the caller's control period): its
    /// changes of v and ω from `state`'s respect the robot's acceleration limits over `dt_s`.
    /// Never fails: a controller that cannot compute a command returns a stop and says why in
    /// its [`StepInfo`].
    fn control(&mut self, state: &RobotState, sensed: &Sensed<'_>, dt_s: f64) -> ControlCommand;

    /// Whether the controller detects being stuck itself: it tries its recovery behaviours and
    /// reports [`NavStatus::Stuck`] when none is left. The simulator then keeps its own
    /// no-motion rule only as a safety net, three times as long (a stuck outcome from the net is
    /// an audit violation: the controller should have given up first). Default: false.
    fn gives_up_when_stuck(&self) -> bool {
        false
    }

    /// Runs the work the last cycle left for after its command was sent; the host calls it
    /// once the command is on its way (the simulator after each cycle, the ROS node after
    /// publishing `/cmd_vel`). `None` when there was nothing to do. Default: nothing.
    fn between_cycles(&mut self) -> Option<BetweenCycles> {
        None
    }
}

impl<C: Controller + ?Sized> Controller for &mut C {
    fn control(&mut self, state: &RobotState, sensed: &Sensed<'_>, dt_s: f64) -> ControlCommand {
        (**self).control(state, sensed, dt_s)
    }
    fn gives_up_when_stuck(&self) -> bool {
        (**self).gives_up_when_stuck()
    }
    fn between_cycles(&mut self) -> Option<BetweenCycles> {
        (**self).between_cycles()
    }
}

impl<C: Controller + ?Sized> Controller for Box<C> {
    fn control(&mut self, state: &RobotState, sensed: &Sensed<'_>, dt_s: f64) -> ControlCommand {
        (**self).control(state, sensed, dt_s)
    }
    fn gives_up_when_stuck(&self) -> bool {
        (**self).gives_up_when_stuck()
    }
    fn between_cycles(&mut self) -> Option<BetweenCycles> {
        (**self).between_cycles()
    }
}
