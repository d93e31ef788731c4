//! # safenav
//!
//! Safe global and local path planning for mobile robots on occupancy grids: the system of
//! Zhai, Tian & Li (2023), "A Real-time Path Planning Algorithm for Mobile Robots Based on Safety
//! Distance Matrix and Adaptive Weight Adjustment Strategy", with its baselines.
//!
//! Besides the paper's improved A*, improved DWA and their fusion ([`Navigator`]), the crate
//! has the paper's baselines: traditional A* and A*-DWA (through the same types), [`Rrt`] and
//! [`AntColony`] (Table 2), the potential field [`Apf`] and AC-APF (Tables 3-4). Every
//! navigation algorithm is one [`Navigator`]: a global planner, a local planner and named
//! switches ([`NavigatorParams::preset`]); `ARCHITECTURE.md` in the repository shows the layers.
//!
//! This crate holds the algorithms only: no file I/O, no printing. Formats and pictures live in
//! `safenav-io`, the command line in `safenav-cli`.
//!
//! ## Plan on a grid
//!
//! ```
//! use safenav::prelude::*;
//!
//! // A 20 x 20 map of 0.2 m cells with a wall in the middle.
//! let mut grid = OccupancyGrid::new(20, 20, 0.2, Point2::new(0.0, 0.0)).unwrap();
//! for y in 3..17 {
//!     grid.set(Cell::new(10, y), CellState::Occupied).unwrap();
//! }
//! let mut planner =
//!     GridPlanner::new("improved-astar", &grid, GridPlannerParams::improved(Profile::Safenav))
//!         .unwrap();
//! let plan = planner.plan(Cell::new(2, 10), Cell::new(17, 10)).unwrap();
//! assert!(plan.found());
//! let metrics = PathMetrics::of_polyline(&plan.waypoints, planner.clearance());
//! assert!(metrics.dno_m >= 0.2 - 1e-9); // kept at least L away from the wall
//! ```
//!
//! ## Run the navigator one cycle
//!
//! A robot (or your own loop) calls [`Navigator::step`] each control period with its state, the
//! obstacle cells it newly saw and the moving obstacles it tracks; the answer is a velocity
//! command and a status. See [`Navigator`] for a whole control loop.
//!
//! ```
//! use safenav::prelude::*;
//!
//! let map = OccupancyGrid::new(20, 20, 0.2, Point2::new(0.0, 0.0)).unwrap();
//! let start = Pose2::new(0.5, 0.5, 0.0);
//! let mut nav = Navigator::new(&map, start, Point2::new(3.5, 3.5), NavigatorParams::default())
//!     .unwrap();
//! let state = RobotState { pose: start, v_m_s: 0.0, omega_rad_s: 0.0 };
//! let sensed = Sensed {
//!     t_s: 0.0,
//!     new_static_cells: &[],
//!     moving: &[],
//!     clear_within_m: None,
//!     free_segments: &[],
//! };
//! let command = nav.step(&state, &sensed, 0.1).unwrap();
//! assert_eq!(command.info.status, NavStatus::Driving);
//! // From rest, the first command is within one period's acceleration.
//! assert!(command.v_m_s <= nav.params().limits.linear_accel_m_s2 * 0.1 + 1e-12);
//! // NaN in, a typed error out: never a silent (0, 0).
//! let bad = RobotState { v_m_s: f64::NAN, ..state };
//! assert!(matches!(nav.step(&bad, &sensed, 0.1), Err(NavError::InvalidInput { .. })));
//! ```
//!
//! ## Simulate a scenario
//!
//! ```
//! use safenav::prelude::*;
//!
//! let map = OccupancyGrid::new(20, 20, 0.2, Point2::new(0.0, 0.0)).unwrap();
//! let (start, goal) = (Pose2::new(0.5, 0.5, 0.0), Point2::new(3.5, 3.5));
//! let mut params = NavigatorParams::preset(NavAlgorithm::Fusion, Profile::Safenav);
//! params.limits.radius_m = 0.05;
//! let mut nav = Navigator::new(&map, start, goal, params).unwrap();
//! let world = World::new(map.clone(), vec![]).unwrap();
//! let config = SimConfig { robot_radius_m: 0.05, ..SimConfig::default() };
//! let result = simulate(&world, &map, start, goal, &config, &mut nav).unwrap();
//! assert!(matches!(result.outcome, SimOutcome::Reached { .. }));
//! ```

#![deny(missing_docs)]

mod clearance;
mod geometry;
mod global;
mod grid;
mod local;
mod metrics;
pub mod nav;
mod profile;
mod rng;
mod shape;
mod sim;
pub mod testing;

/// The README's Rust snippets, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;

pub use clearance::ClearanceMap;
pub use geometry::{Point2, Pose2, Rect, point_segment_distance, wrap_angle};
pub use global::aco::{AntColony, AntColonyParams};
pub use global::astar::{Heuristic, SearchBudget, SearchStatus, SearchWorkspace};
pub use global::grid_planner::{
    GridPlanner, GridPlannerParams, MAX_ENTRY_COST_CELLS, MAX_WEIGHT_A, QueryBuffers,
    ResolvedSafety,
};
pub use global::jps::JumpPointSearch;
pub use global::line_of_sight::{line_of_sight, supercover};
pub use global::plan::{GlobalPlanner, Plan, PlanError};
pub use global::rrt::{Rrt, RrtParams};
pub use global::safety::{
    SafetyCheck, SafetyCost, SafetyMatrixParams, derived_weight_a, derived_window_d,
};
pub use global::turning::{KeyNodeRule, key_turning_nodes, remove_collinear};
pub use grid::{Cell, CellRect, CellState, GridError, MAX_GRID_CELLS, OccupancyGrid};
pub use local::adaptive::{AdaptiveDecision, AdaptiveWeights, WeightMode};
pub use local::apf::{APF_MIN_DISTANCE_M, Apf, ApfForces, ApfParams};
pub use local::dwa::{
    Admissibility, Dwa, DwaCycle, DwaParams, HeadingPoint, MAX_SAMPLES, MAX_STEPS,
    MAX_TRAJECTORY_STEPS, ObstacleTerm, SampleEvaluation, SampleScores, Sampling, ScoreTerms,
    Weights,
};
pub use local::obstacles::{DynamicObstacle, ObstacleView};
pub use local::patrol::PatrolTracker;
pub use local::robot::{RobotLimits, RobotState, VelocityWindow, step};
pub use local::tracked::TrackedObstacle;
pub use local::{LocalCommand, LocalError, LocalOutcome, LocalPlanner, LocalRequest};
pub use metrics::{PathMetrics, path_length_m, turns};
pub use nav::{
    BetweenCycles, ControlCommand, Controller, GlobalChoice, LocalChoice, NavAlgorithm, NavError,
    NavStatus, Navigator, NavigatorParams, Recovery, RecoveryCounts, RecoveryList, RecoveryParams,
    Sensed, StepInfo, UnknownSpace,
};
pub use profile::Profile;
pub use shape::ObstacleShape;
pub use sim::{
    CLUTTER_ROBOT_ACCEL_M_S2, CLUTTER_ROBOT_MAX_OMEGA_DEG_S, CLUTTER_ROBOT_MAX_SPEED_M_S,
    CLUTTER_ROBOT_OMEGA_ACCEL_DEG_S2, CLUTTER_ROBOT_RADIUS_M, clutter_robot_limits,
};
pub use sim::{
    ClutterField, ClutterParams, CollisionWith, ComputeStats, ControlNote, MAX_CLUTTER_SIDE_CELLS,
    MAX_SIM_STEPS, MovingObstacle, PredictedTrajectory, RandomObstacleParams, SimConfig, SimError,
    SimOutcome, SimResult, TraceRow, World, clutter_field, random_moving_obstacles, simulate,
    with_unmapped_obstacles,
};
pub use sim::{CollisionKind, CollisionReport, MOVING_INTO_THRESHOLD_M_S};

/// The types most programs need: `use safenav::prelude::*;`.
pub mod prelude {
    pub use crate::{
        Cell, CellState, ClearanceMap, ControlCommand, Controller, GlobalPlanner, GridPlanner,
        GridPlannerParams, MovingObstacle, NavAlgorithm, NavError, NavStatus, Navigator,
        NavigatorParams, ObstacleShape, OccupancyGrid, PathMetrics, Plan, Point2, Pose2, Profile,
        RobotLimits, RobotState, Sensed, SimConfig, SimOutcome, TrackedObstacle, World, simulate,
    };
}
