//! # safenav
//!
//! Safe global and local path planning for mobile robots on occupancy grids: the system of
//! Zhai, Tian & Li (2023), "A Real-time Path Planning Algorithm for Mobile Robots Based on Safety
//! Distance Matrix and Adaptive Weight Adjustment Strategy", with its baselines.
//!
//! Besides the paper's improved A*, improved DWA and their fusion ([`Navigator`]), the crate
//! has the paper's baselines: traditional A* and A*-DWA (through the same types), [`Rrt`] and
//! [`AntColony`] (Table 2), the potential field [`Apf`] and AC-APF ([`AcApfNavigator`],
//! Tables 3-4).
//!
//! This crate holds the algorithms only: no file I/O, no printing. Formats and pictures live in
//! `safenav-io`, the command line in `safenav-cli`.
//!
//! ```
//! use safenav::{Cell, CellState, GlobalPlanner, GridPlanner, GridPlannerParams, OccupancyGrid,
//!     PathMetrics, Point2, Profile};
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
#![deny(missing_docs)]

mod ac_apf;
mod clearance;
mod fusion;
mod geometry;
mod global;
mod grid;
mod local;
mod metrics;
mod profile;
mod rng;
mod shape;
mod sim;

pub use ac_apf::{AcApfNavigator, AcApfParams};
pub use clearance::ClearanceMap;
pub use fusion::{NavAlgorithm, NavError, Navigator, NavigatorParams};
pub use geometry::{Point2, Pose2, Rect, point_segment_distance, wrap_angle};
pub use global::aco::{AntColony, AntColonyParams};
pub use global::astar::{Heuristic, SearchBudget, SearchStatus, SearchWorkspace};
pub use global::grid_planner::{GridPlanner, GridPlannerParams, MAX_WEIGHT_A, ResolvedSafety};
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
    Admissibility, Dwa, DwaDecision, DwaOutcome, DwaParams, MAX_SAMPLES, MAX_STEPS,
    MAX_TRAJECTORY_STEPS, ObstacleTerm, SampleEvaluation, SampleScores, Sampling, ScoreTerms,
    Weights, normalise_method_i, normalise_method_ii,
};
pub use local::obstacles::{DynamicObstacle, ObstacleView};
pub use local::patrol::PatrolTracker;
pub use local::robot::{RobotLimits, RobotState, VelocityWindow, step};
pub use local::{LocalCommand, LocalError, LocalPlanner, LocalRequest};
pub use metrics::{PathMetrics, path_length_m, turns};
pub use profile::Profile;
pub use shape::ObstacleShape;
pub use sim::{
    CollisionWith, ComputeStats, ControlCommand, ControlNote, Controller, MAX_NOTES, MAX_SIM_STEPS,
    MAX_VIOLATIONS, MapLayout, MovingObstacle, PredictedTrajectory, RandomObstacleParams,
    RandomScenario, RandomScenarioParams, Sensed, SensedObstacle, Sensor, SimConfig, SimError,
    SimOutcome, SimResult, StepInfo, TraceRow, World, audit_result, random_moving_obstacles,
    random_scenario, run_seed, simulate, sweep_is_free, with_unmapped_obstacles,
};
