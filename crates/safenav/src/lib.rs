//! # safenav
//!
//! Safe global and local path planning for mobile robots on occupancy grids: the system of
//! Zhai, Tian & Li (2023), "A Real-time Path Planning Algorithm for Mobile Robots Based on Safety
//! Distance Matrix and Adaptive Weight Adjustment Strategy", with its baselines.
//!
//! This crate holds the algorithms only: no file I/O, no printing. Formats and pictures live in
//! `safenav-io`, the command line in `safenav-cli`.
#![deny(missing_docs)]

mod clearance;
mod geometry;
mod grid;

pub use clearance::ClearanceMap;
pub use geometry::{Point2, Pose2, Rect, point_segment_distance, wrap_angle};
pub use grid::{Cell, CellState, GridError, MAX_GRID_CELLS, OccupancyGrid};
