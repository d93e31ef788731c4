//! Simulation: the true world (grid + moving obstacles), the robot's sensor, the simulation
//! loop with swept collision checks, outcomes and recorded results, and random moving obstacles
//! placed across the global path. The loop drives a [`crate::Controller`] exactly as a robot
//! driver would.

pub(crate) mod audit;
pub(crate) mod clutter;
pub(crate) mod clutter_robot;
pub(crate) mod collision;
pub(crate) mod config;
pub(crate) mod contact;
pub(crate) mod error;
pub(crate) mod outcome;
pub(crate) mod random_obstacles;
pub(crate) mod result;
pub(crate) mod run;
pub(crate) mod scenario_gen;
pub(crate) mod sensing;
pub(crate) mod world;

pub use audit::{audit_result, audit_stuck};
pub use clutter::{ClutterField, ClutterParams, MAX_CLUTTER_SIDE_CELLS, clutter_field};
pub use clutter_robot::{
    CLUTTER_ROBOT_ACCEL_M_S2, CLUTTER_ROBOT_MAX_OMEGA_DEG_S, CLUTTER_ROBOT_MAX_SPEED_M_S,
    CLUTTER_ROBOT_OMEGA_ACCEL_DEG_S2, CLUTTER_ROBOT_RADIUS_M, clutter_robot_limits,
};
pub use config::{MAX_SIM_STEPS, SimConfig};
pub use contact::{CollisionKind, CollisionReport, MOVING_INTO_THRESHOLD_M_S};
pub use error::SimError;
pub use outcome::{CollisionWith, SimOutcome};
pub use random_obstacles::{RandomObstacleParams, random_moving_obstacles, sweep_is_free};
pub use result::{
    ComputeStats, ControlNote, MAX_NOTES, MAX_VIOLATIONS, PredictedTrajectory, SimResult, TraceRow,
};
pub use run::simulate;
pub use scenario_gen::{MapLayout, RandomScenario, RandomScenarioParams, random_scenario};
pub use sensing::Sensor;
pub use world::{MovingObstacle, World, with_unmapped_obstacles};
