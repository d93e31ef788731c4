//! safenav as a ROS 1 node.
//!
//! The node subscribes `/map`, `/odom`, `/scan`, `/move_base_simple/goal` and `/tf`, and
//! publishes `/cmd_vel`, `/plan` (key turning nodes), `/plan_grid` (the A* grid path),
//! `/local_plan` (the chosen predicted trajectory) and `/safenav/status` (one `key=value` line).
//! Everything but [`node`] is ROS-independent logic, unit-tested without a roscore:
//! message conversions ([`map_msg`], [`odom_msg`], [`scan`], [`tf`], [`out_msg`]), the scan
//! tracker ([`tracker`]), the state machine ([`state`]), the handlers ([`core`]), timing and
//! config. [`drive`] is the only file that uses safenav's navigator API.

pub mod config;
pub mod core;
pub mod drive;
pub mod error;
pub mod geometry;
pub mod map_msg;
pub mod msgs;
pub mod node;
pub mod odom_msg;
pub mod out_msg;
pub mod scan;
pub mod state;
pub mod tf;
pub mod timing;
pub mod tracker;
