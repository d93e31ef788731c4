//! Global planning on the occupancy grid.

pub(crate) mod aco;
pub(crate) mod astar;
pub(crate) mod bit_rows;
pub(crate) mod bucket_queue;
pub(crate) mod endpoint;
pub(crate) mod exact_endpoints;
pub(crate) mod grid_planner;
pub(crate) mod jps;
pub(crate) mod jps_masks;
pub(crate) mod line_of_sight;
pub(crate) mod open_list;
pub(crate) mod plan;
pub(crate) mod rrt;
pub(crate) mod safety;
pub(crate) mod turning;
