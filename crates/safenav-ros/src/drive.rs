//! The ONE file that uses safenav's navigator API: everything else in the node talks to
//! [`Drive`].
//!
//! It drives the robot-facing seam of [`safenav::Navigator`]: [`safenav::Navigator::step`] runs
//! one cycle on the robot's state, the obstacle cells newly seen and the tracked moving
//! obstacles, over the node's control period (the command is held that long: its changes respect
//! the acceleration limits over it), and returns a typed [`safenav::NavError`] or a command with
//! a [`safenav::NavStatus`]. Cells the navigator already knows cost nothing, so the node hands it
//! every newly classified static cell as is.

use safenav::{
    Cell, DwaParams, GridPlanner, GridPlannerParams, NavAlgorithm, NavError, NavStatus, Navigator,
    NavigatorParams, ObstacleShape, OccupancyGrid, Point2, Pose2, Profile, Recovery,
    RecoveryCounts, RobotLimits, RobotState, Sensed,
};

use crate::config::{NodeConfig, RobotPreset};
use crate::tracker::TrackedObstacle;

/// What the navigator is built with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveSettings {
    /// The algorithm.
    pub algorithm: NavAlgorithm,
    /// The profile.
    pub profile: Profile,
    /// Robot limits, the footprint radius among them.
    pub limits: RobotLimits,
    /// DWA parameters, the control period among them.
    pub dwa: DwaParams,
    /// Safety distance `L` (m).
    pub safety_distance_m: f64,
    /// The goal counts as reached within this distance (m).
    pub goal_tolerance_m: f64,
}

impl DriveSettings {
    /// The settings a config asks for.
    pub fn from_config(c: &NodeConfig) -> Self {
        let (mut limits, dwa) = match c.robot {
            RobotPreset::PaperRosExperiment => (
                RobotLimits::paper_ros_experiment(),
                DwaParams::paper_ros_experiment(),
            ),
            RobotPreset::PaperSimulation => (
                RobotLimits::paper_simulation(),
                DwaParams::paper_simulation(),
            ),
        };
        limits.radius_m = c.radius_m;
        let limits = limits.with_profile(c.profile);
        let mut dwa = dwa.with_profile(c.profile);
        dwa.control_period_s = c.control_period_s;
        Self {
            algorithm: c.algorithm,
            profile: c.profile,
            limits,
            dwa,
            safety_distance_m: c.safety_distance_m,
            goal_tolerance_m: c.goal_tolerance_m,
        }
    }

    fn navigator_params(&self) -> NavigatorParams {
        let mut p = NavigatorParams::preset(self.algorithm, self.profile);
        p.limits = self.limits;
        p.dwa = self.dwa;
        p.safety_distance_m = self.safety_distance_m;
        p.goal_tolerance_m = self.goal_tolerance_m;
        p
    }
}

/// Why a goal could not be driven to.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DriveError {
    /// The goal (or the robot's pose) is unusable: outside the map, inside an obstacle, NaN.
    #[error("{0}")]
    InvalidGoal(String),
    /// No path from the robot to the goal.
    #[error("{0}")]
    NoPath(String),
    /// Anything else the navigator refused (its parameters).
    #[error("{0}")]
    Navigator(String),
}

/// One cycle's result.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DriveCommand {
    /// Linear velocity (m/s).
    pub v_m_s: f64,
    /// Angular velocity (rad/s).
    pub omega_rad_s: f64,
    /// The chosen predicted trajectory (map frame).
    pub local_plan: Vec<Pose2>,
    /// The adaptive weight set in force (`heading-first`, `obstacle-first`, `fixed`).
    pub weight_mode: Option<String>,
    /// The local goal being driven to.
    pub local_goal: Option<Point2>,
    /// Global replans so far.
    pub replans: usize,
    /// A remark of the navigator (evading, no admissible command, replanned).
    pub note: Option<String>,
    /// The navigator failed this cycle (the command is then zero).
    pub error: Option<String>,
    /// The robot is within the goal tolerance (the command then brakes to rest within the
    /// limits, and is zero once at rest).
    pub arrived: bool,
    /// The navigator's status this cycle (`None` on an error).
    pub status: Option<NavStatus>,
    /// The recovery behaviour running this cycle, if any.
    pub recovery: Option<Recovery>,
    /// Recovery behaviours run so far for this goal.
    pub recoveries: RecoveryCounts,
}

/// A navigator driving to one goal on one map.
pub struct Drive {
    nav: Navigator,
    settings: DriveSettings,
    goal: Point2,
    grid_path: Vec<Point2>,
    moving: Vec<safenav::TrackedObstacle>,
}

/// True when a disc of `radius_m` at `p` overlaps no blocked cell of `map` and lies inside it.
pub fn disc_is_free(map: &OccupancyGrid, p: Point2, radius_m: f64) -> bool {
    let b = map.bounds();
    if !(p.is_finite()
        && p.x - radius_m >= b.min.x
        && p.y - radius_m >= b.min.y
        && p.x + radius_m <= b.max.x
        && p.y + radius_m <= b.max.y)
    {
        return false;
    }
    let r = map.resolution_m();
    let o = map.origin();
    let lo_x = (((p.x - radius_m - o.x) / r).floor().max(0.0)) as usize;
    let lo_y = (((p.y - radius_m - o.y) / r).floor().max(0.0)) as usize;
    let hi_x = ((((p.x + radius_m - o.x) / r).floor()) as usize).min(map.width() - 1);
    let hi_y = ((((p.y + radius_m - o.y) / r).floor()) as usize).min(map.height() - 1);
    for y in lo_y..=hi_y {
        for x in lo_x..=hi_x {
            let c = Cell::new(x, y);
            if map.is_blocked(c) && map.cell_rect(c).distance_to_point(p) < radius_m {
                return false;
            }
        }
    }
    true
}

impl Drive {
    /// Plans from `start` to `goal` on `map`.
    pub fn new(
        map: &OccupancyGrid,
        start: Pose2,
        goal: Point2,
        settings: &DriveSettings,
    ) -> Result<Self, DriveError> {
        let radius = settings.limits.radius_m;
        let b = map.bounds();
        if !goal.is_finite() || map.cell_from_world(goal).is_none() {
            return Err(DriveError::InvalidGoal(format!(
                "goal ({:.3}, {:.3}) m is outside the map [{:.2}, {:.2}] x [{:.2}, {:.2}] m",
                goal.x, goal.y, b.min.x, b.max.x, b.min.y, b.max.y
            )));
        }
        if !disc_is_free(map, goal, radius) {
            return Err(DriveError::InvalidGoal(format!(
                "goal ({:.3}, {:.3}) m is inside an obstacle (or closer than the robot radius {radius} m to one, or to unknown space)",
                goal.x, goal.y
            )));
        }
        if map.cell_from_world(start.position()).is_none() {
            return Err(DriveError::InvalidGoal(format!(
                "robot pose ({:.3}, {:.3}) m is outside the map",
                start.x, start.y
            )));
        }
        let nav =
            Navigator::new(map, start, goal, settings.navigator_params()).map_err(|e| match e {
                NavError::NoGlobalPath { .. } => DriveError::NoPath(e.to_string()),
                NavError::Plan(_)
                | NavError::OutsideMap { .. }
                | NavError::InsideObstacle { .. }
                | NavError::InvalidInput { .. } => DriveError::InvalidGoal(e.to_string()),
                other => DriveError::Navigator(other.to_string()),
            })?;
        let grid_path = grid_path(map, start.position(), goal, settings);
        Ok(Self {
            nav,
            settings: *settings,
            goal,
            grid_path,
            moving: Vec::new(),
        })
    }

    /// The goal (map frame).
    pub fn goal(&self) -> Point2 {
        self.goal
    }

    /// The local goals: the global path's key turning nodes, the start first, the goal last.
    pub fn key_nodes(&self) -> &[Point2] {
        self.nav.waypoints()
    }

    /// The global planner's grid path (cell centres) of the first plan; empty for the
    /// algorithms without a global planner.
    pub fn grid_path(&self) -> &[Point2] {
        &self.grid_path
    }

    /// The map plus every learned cell.
    pub fn known_map(&self) -> &OccupancyGrid {
        self.nav.known_map()
    }

    /// Replans so far.
    pub fn replans(&self) -> usize {
        self.nav.replans()
    }

    /// The work the last cycle left for after its command was published (a replan); what was
    /// done, or `None`.
    pub fn between_cycles(&mut self) -> Option<String> {
        self.nav.between_cycles().map(|w| w.note)
    }

    /// One control cycle at `t_s` (s, monotonic): `new_cells` are static obstacle cells first
    /// seen now (cells already known are ignored), `tracked` the moving (or not yet classified)
    /// obstacles in view.
    pub fn step(
        &mut self,
        t_s: f64,
        state: &RobotState,
        new_cells: &[Cell],
        tracked: &[TrackedObstacle],
        (clear_within_m, free_segments): (Option<f64>, &[(Point2, Point2)]),
    ) -> DriveCommand {
        self.moving.clear();
        self.moving
            .extend(tracked.iter().map(|o| safenav::TrackedObstacle {
                id: o.id,
                shape: ObstacleShape::Disc {
                    radius_m: o.radius_m,
                },
                position: o.position,
                velocity_m_s: o.velocity_m_s,
            }));
        let sensed = Sensed {
            t_s,
            new_static_cells: new_cells,
            moving: &self.moving,
            // The disc a full-turn scan saw free (its nearest return) and its beams.
            clear_within_m,
            free_segments,
        };
        // The node runs a cycle once per control period and holds the command that long.
        let dt_s = self.settings.dwa.control_period_s;
        match self.nav.step(state, &sensed, dt_s) {
            Ok(c) => {
                let arrived = c.info.status == NavStatus::Arrived;
                DriveCommand {
                    v_m_s: c.v_m_s,
                    omega_rad_s: c.omega_rad_s,
                    local_plan: c.info.predicted,
                    weight_mode: c.info.weight_mode.map(|m| m.into_owned()),
                    local_goal: c.info.local_goal,
                    replans: c.info.replans,
                    note: c.info.note,
                    error: None,
                    arrived,
                    status: Some(c.info.status),
                    recovery: c.info.recovery,
                    recoveries: self.nav.recovery_counts(),
                }
            }
            // A typed refusal (NaN, a pose off the map or in an obstacle): never drive on it.
            Err(e) => DriveCommand {
                replans: self.nav.replans(),
                recoveries: self.nav.recovery_counts(),
                error: Some(e.to_string()),
                ..DriveCommand::default()
            },
        }
    }
}

/// The grid path of the planner the navigator uses (improved A* for the fusion, traditional A*
/// for A*-DWA), for display on `/plan_grid`. The navigator keeps only the key turning nodes.
fn grid_path(map: &OccupancyGrid, start: Point2, goal: Point2, s: &DriveSettings) -> Vec<Point2> {
    let mut p = match s.algorithm {
        NavAlgorithm::Fusion => GridPlannerParams::improved(s.profile),
        NavAlgorithm::AstarDwa => GridPlannerParams::traditional(s.profile),
        _ => return Vec::new(),
    };
    p.safety_distance_m = s.safety_distance_m;
    p.robot_radius_m = s.limits.radius_m;
    let (Some(a), Some(b)) = (map.cell_from_world(start), map.cell_from_world(goal)) else {
        return Vec::new();
    };
    let Ok(mut planner) = GridPlanner::new("display", map, p) else {
        return Vec::new();
    };
    match safenav::GlobalPlanner::plan(&mut planner, a, b) {
        Ok(plan) => plan.cells.iter().map(|&c| map.world_from_cell(c)).collect(),
        Err(_) => Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::NodeConfig;
    use safenav::CellState;

    /// A 4 m x 3 m room of 0.1 m cells, walls on the border, a block in the middle.
    fn room() -> OccupancyGrid {
        let mut g = OccupancyGrid::new(40, 30, 0.1, Point2::new(0.0, 0.0)).unwrap();
        for x in 0..40 {
            for y in 0..30 {
                let border = x == 0 || y == 0 || x == 39 || y == 29;
                let block = (18..22).contains(&x) && (10..20).contains(&y);
                if border || block {
                    g.set(Cell::new(x, y), CellState::Occupied).unwrap();
                }
            }
        }
        g
    }

    fn settings() -> DriveSettings {
        DriveSettings::from_config(&NodeConfig::default())
    }

    #[test]
    fn defaults_are_the_section_5_2_robot_with_the_node_radius() {
        let s = settings();
        assert_eq!(s.limits.max_speed_m_s, 0.6);
        assert_eq!(s.limits.max_angular_speed_rad_s, 0.3);
        assert_eq!(s.limits.radius_m, 0.1);
        assert_eq!(s.dwa.control_period_s, 0.2);
        assert_eq!(s.algorithm, NavAlgorithm::Fusion);
    }

    #[test]
    fn goals_outside_or_inside_obstacles_are_refused() {
        let g = room();
        let start = Pose2::new(0.5, 1.5, 0.0);
        for goal in [Point2::new(5.0, 1.0), Point2::new(f64::NAN, 1.0)] {
            let e = Drive::new(&g, start, goal, &settings()).err().unwrap();
            assert!(
                matches!(e, DriveError::InvalidGoal(ref m) if m.contains("outside")),
                "{e}"
            );
        }
        let e = Drive::new(&g, start, Point2::new(2.0, 1.5), &settings())
            .err()
            .unwrap();
        assert!(
            matches!(e, DriveError::InvalidGoal(ref m) if m.contains("inside an obstacle")),
            "{e}"
        );
    }

    #[test]
    fn an_enclosed_goal_has_no_path() {
        let mut g = room();
        // Wall off the east third.
        for y in 0..30 {
            g.set(Cell::new(30, y), CellState::Occupied).unwrap();
        }
        let e = Drive::new(
            &g,
            Pose2::new(0.5, 1.5, 0.0),
            Point2::new(3.5, 1.5),
            &settings(),
        )
        .err()
        .unwrap();
        assert!(matches!(e, DriveError::NoPath(_)), "{e}");
    }

    #[test]
    fn the_robot_is_driven_around_the_block_to_the_goal() {
        let g = room();
        let s = settings();
        let goal = Point2::new(3.5, 1.5);
        let mut d = Drive::new(&g, Pose2::new(0.5, 1.5, 0.0), goal, &s).unwrap();
        assert!(d.key_nodes().len() >= 3, "{:?}", d.key_nodes());
        assert!(d.grid_path().len() > d.key_nodes().len());
        let mut state = RobotState::new(Pose2::new(0.5, 1.5, 0.0), 0.0, 0.0);
        let dt = s.dwa.control_period_s;
        for k in 0..400 {
            let c = d.step(k as f64 * dt, &state, &[], &[], (None, &[]));
            assert!(c.error.is_none(), "{c:?}");
            if c.arrived {
                // Braking to rest within the limits, never speeding up.
                assert!(c.v_m_s.abs() <= state.v_m_s.abs() + 1e-12, "{c:?}");
                return;
            }
            assert!(!c.local_plan.is_empty());
            state = safenav::step(&state, c.v_m_s, c.omega_rad_s, dt);
            assert!(
                disc_is_free(&g, state.pose.position(), s.limits.radius_m),
                "{state:?}"
            );
        }
        panic!("not arrived: {state:?}");
    }

    #[test]
    fn learned_cells_are_kept_once_and_a_nan_pose_stops() {
        let g = room();
        let mut d = Drive::new(
            &g,
            Pose2::new(0.5, 1.5, 0.0),
            Point2::new(3.5, 1.5),
            &settings(),
        )
        .unwrap();
        let st = RobotState::new(Pose2::new(0.5, 1.5, 0.0), 0.0, 0.0);
        d.step(
            0.0,
            &st,
            &[Cell::new(10, 5), Cell::new(10, 5), Cell::new(0, 0)],
            &[],
            (Some(1.0), &[]),
        );
        assert_eq!(
            d.known_map().count(CellState::Occupied),
            g.count(CellState::Occupied) + 1
        );
        let bad = RobotState::new(Pose2::new(f64::NAN, 1.5, 0.0), 0.0, 0.0);
        let c = d.step(0.2, &bad, &[], &[], (None, &[]));
        assert_eq!((c.v_m_s, c.omega_rad_s), (0.0, 0.0));
        assert!(
            c.error.as_deref().unwrap().contains("state.pose.x"),
            "{c:?}"
        );
    }
}
