//! The ROS message types, generated at compile time from the vendored definitions in `msgs/`
//! (BSD-3-Clause, see `msgs/LICENSE`), so building never needs ROS installed.
#![allow(missing_docs, clippy::all)]

roslibrust::generate_ros_types!("crates/safenav-ros/msgs");
