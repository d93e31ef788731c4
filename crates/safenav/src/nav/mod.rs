//! The navigator: the part of safenav a robot runs (section 4 of the paper, eq 21).
//!
//! Data flow, once per control cycle ([`Navigator::step`]):
//!
//! ```text
//! map ──► clearance (exact EDT) ──► global plan (improved A*, eqs 1-7) ──► key turning nodes
//!   ▲                                                                          │ (section 2.2)
//!   │ obstacle cells the map lacked                                            ▼
//! robot: pose, velocity, tracked moving obstacles ──► route: current local goal, corner speeds,
//!                                                     braking room
//!                                                          │
//!                 adaptive weights (eqs 17-20) ──► local planner: DWA (eqs 8-16) scoring
//!                                                  eq 21's path term G' = F(p), or APF
//!                                                          │
//!                                                          ▼
//!                                               command (v, ω) + status + step info
//! ```
//!
//! - `controller.rs`: the robot-facing seam ([`Controller`], [`Sensed`], [`ControlCommand`],
//!   [`StepInfo`], [`NavStatus`]); the simulator drives it as a robot driver would.
//! - `params.rs` / `presets.rs`: a navigator is (global planner, local planner, switches); the
//!   paper's algorithms are presets, the profile is expanded there once.
//! - `route.rs`: waypoints as local goals, corner speeds, braking room.
//! - `path_term.rs`: eq 21's `F(p) = |p - P_prev| + |p - P_next| + a S(p)`.
//! - `occupancy.rs`: what was seen free, occupied or not yet seen; unknown costed in plans.
//! - `recovery.rs`: rotate / back up / replan when no progress is made, then stuck.
//! - `inputs.rs`: every input checked finite before use.
//! - `cpu_clock.rs`: the thread's CPU clock, a cycle's compute apart from preemption.
//! - `navigator.rs`: the shell that ties them together.

pub(crate) mod controller;
pub(crate) mod cpu_clock;
pub(crate) mod error;
pub(crate) mod global_plan;
pub(crate) mod inputs;
pub(crate) mod navigator;
pub(crate) mod occupancy;
pub(crate) mod params;
pub(crate) mod path_term;
pub(crate) mod presets;
pub(crate) mod recovery;
pub(crate) mod route;

pub use controller::{BetweenCycles, ControlCommand, Controller, NavStatus, Sensed, StepInfo};
pub use error::NavError;
pub use navigator::Navigator;
pub use occupancy::UnknownSpace;
pub use params::{GlobalChoice, LocalChoice, NavigatorParams};
pub use presets::NavAlgorithm;
pub use recovery::{Recovery, RecoveryCounts, RecoveryList, RecoveryParams};
