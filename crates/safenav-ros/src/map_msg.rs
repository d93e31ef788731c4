//! `nav_msgs/OccupancyGrid` -> [`safenav::OccupancyGrid`], with map_server's thresholds.
//!
//! A message's `data` is row-major from cell (0, 0) at `info.origin`, row 0 at the bottom: the
//! same layout as safenav's grid, so no flip. Values: `-1` unknown, `0..=100` occupancy
//! probability in percent. map_server's trinary maps hold only -1, 0 and 100; other sources
//! (gmapping, cartographer, `scale` mode) give graded values, classified like map_server
//! classifies pixels: occupied above `occupied_thresh`, free below `free_thresh`, unknown between.

use safenav::{CellState, OccupancyGrid, Point2};

use crate::error::{InputError, finite};
use crate::geometry::Quat;
use crate::msgs::nav_msgs;

/// Tolerance below which the map's yaw counts as zero (rad): safenav grids are axis-aligned.
const MAP_YAW_EPS_RAD: f64 = 1e-6;

/// The occupancy thresholds (probability, 0..=1), map_server's names and defaults.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct MapThresholds {
    /// Above this, occupied. Default 0.65.
    pub occupied_thresh: f64,
    /// Below this, free. Default 0.196.
    pub free_thresh: f64,
}

impl Default for MapThresholds {
    fn default() -> Self {
        Self {
            occupied_thresh: 0.65,
            free_thresh: 0.196,
        }
    }
}

impl MapThresholds {
    /// The state of a cell of value `value` (already checked to be in -1..=100).
    pub fn classify(&self, value: i8) -> CellState {
        if value < 0 {
            return CellState::Unknown;
        }
        let p = f64::from(value) / 100.0;
        if p > self.occupied_thresh {
            CellState::Occupied
        } else if p < self.free_thresh {
            CellState::Free
        } else {
            CellState::Unknown
        }
    }
}

/// The grid of `msg`, or why it cannot be used (size mismatch, NaN or rotated origin, bad
/// resolution, values outside -1..=100).
pub fn grid_from_msg(
    msg: &nav_msgs::OccupancyGrid,
    thresholds: &MapThresholds,
) -> Result<OccupancyGrid, InputError> {
    let info = &msg.info;
    let (w, h) = (info.width, info.height);
    let expected = u64::from(w) * u64::from(h);
    if msg.data.len() as u64 != expected {
        return Err(InputError::MapSize {
            width: w,
            height: h,
            expected,
            actual: msg.data.len(),
        });
    }
    // The message carries an f32: take the decimal it was written as (0.05, not
    // 0.0500000007), so cell borders fall where the map's author put them.
    let resolution_m = finite(
        "map",
        "info.resolution",
        info.resolution
            .to_string()
            .parse::<f64>()
            .unwrap_or(f64::NAN),
    )?;
    if resolution_m <= 0.0 {
        return Err(InputError::Field {
            topic: "map",
            field: "info.resolution",
            reason: format!("must be > 0, got {resolution_m}"),
        });
    }
    let o = &info.origin;
    let x = finite("map", "info.origin.position.x", o.position.x)?;
    let y = finite("map", "info.origin.position.y", o.position.y)?;
    let yaw = Quat {
        x: o.orientation.x,
        y: o.orientation.y,
        z: o.orientation.z,
        w: o.orientation.w,
    }
    .yaw_rad("map")?;
    if yaw.abs() > MAP_YAW_EPS_RAD {
        return Err(InputError::Field {
            topic: "map",
            field: "info.origin.orientation",
            reason: format!(
                "a rotated map (yaw {yaw} rad) is not supported: grids are axis-aligned"
            ),
        });
    }
    let mut cells = Vec::with_capacity(msg.data.len());
    for (index, &value) in msg.data.iter().enumerate() {
        if !(-1..=100).contains(&value) {
            return Err(InputError::MapValue { index, value });
        }
        cells.push(thresholds.classify(value));
    }
    Ok(OccupancyGrid::from_cells(
        w as usize,
        h as usize,
        resolution_m,
        Point2::new(x, y),
        cells,
    )?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::msgs::geometry_msgs;

    fn msg(width: u32, height: u32, data: Vec<i8>) -> nav_msgs::OccupancyGrid {
        let mut m = nav_msgs::OccupancyGrid::default();
        m.info.width = width;
        m.info.height = height;
        m.info.resolution = 0.05;
        m.info.origin = geometry_msgs::Pose {
            position: geometry_msgs::Point {
                x: -1.0,
                y: 2.0,
                z: 0.0,
            },
            orientation: geometry_msgs::Quaternion {
                x: 0.0,
                y: 0.0,
                z: 0.0,
                w: 1.0,
            },
        };
        m.data = data;
        m
    }

    #[test]
    fn values_follow_map_server_thresholds_and_layout() {
        // Row 0 (bottom): -1, 0, 100; row 1: 19, 20, 66.
        let g = grid_from_msg(
            &msg(3, 2, vec![-1, 0, 100, 19, 20, 66]),
            &MapThresholds::default(),
        )
        .unwrap();
        use safenav::Cell;
        let s = |x, y| g.state(Cell::new(x, y)).unwrap();
        assert_eq!(s(0, 0), CellState::Unknown);
        assert_eq!(s(1, 0), CellState::Free);
        assert_eq!(s(2, 0), CellState::Occupied);
        assert_eq!(s(0, 1), CellState::Free);
        assert_eq!(s(1, 1), CellState::Unknown);
        assert_eq!(s(2, 1), CellState::Occupied);
        assert!((g.origin().x + 1.0).abs() < 1e-12 && (g.origin().y - 2.0).abs() < 1e-12);
        assert_eq!(g.resolution_m(), 0.05);
    }

    #[test]
    fn data_length_mismatch_is_refused_with_both_numbers() {
        let e = grid_from_msg(&msg(3, 2, vec![0; 5]), &MapThresholds::default()).unwrap_err();
        assert_eq!(
            e,
            InputError::MapSize {
                width: 3,
                height: 2,
                expected: 6,
                actual: 5
            }
        );
        assert!(e.to_string().contains("5 cells"));
    }

    #[test]
    fn nan_origin_zero_resolution_rotation_and_bad_values_are_refused() {
        let t = MapThresholds::default();
        let mut m = msg(2, 2, vec![0; 4]);
        m.info.origin.position.x = f64::NAN;
        assert!(
            grid_from_msg(&m, &t)
                .unwrap_err()
                .to_string()
                .contains("origin.position.x")
        );
        let mut m = msg(2, 2, vec![0; 4]);
        m.info.resolution = f32::NAN;
        assert!(
            grid_from_msg(&m, &t)
                .unwrap_err()
                .to_string()
                .contains("info.resolution")
        );
        let mut m = msg(2, 2, vec![0; 4]);
        m.info.resolution = 0.0;
        assert!(
            grid_from_msg(&m, &t)
                .unwrap_err()
                .to_string()
                .contains("> 0")
        );
        let mut m = msg(2, 2, vec![0; 4]);
        m.info.origin.orientation.z = 0.5f64.sin();
        m.info.origin.orientation.w = 0.5f64.cos();
        assert!(
            grid_from_msg(&m, &t)
                .unwrap_err()
                .to_string()
                .contains("rotated")
        );
        let e = grid_from_msg(&msg(2, 2, vec![0, 0, 101, 0]), &t).unwrap_err();
        assert_eq!(
            e,
            InputError::MapValue {
                index: 2,
                value: 101
            }
        );
        let e = grid_from_msg(&msg(0, 0, vec![]), &t).unwrap_err();
        assert!(matches!(e, InputError::Grid(_)), "{e:?}");
    }
}
