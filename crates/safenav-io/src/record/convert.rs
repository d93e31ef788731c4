//! safenav's types as Foxglove's well-known messages: grids, poses, lines, discs, colours.
//! Everything is in the `map` frame (the grid's world frame) except the footprint, which is
//! drawn in `base_link`. z = 0 throughout: safenav is 2-D.

use foxglove::messages::{
    Color, CubePrimitive, CylinderPrimitive, Grid, LinePrimitive, PackedElementField, Point3, Pose,
    PoseInFrame, PosesInFrame, Quaternion, SceneEntity, SpherePrimitive, Timestamp, Vector2,
    Vector3, line_primitive, packed_element_field,
};
use safenav::{Cell, CellState, ClearanceMap, ObstacleShape, OccupancyGrid, Point2, Pose2};

/// The fixed frame of every recording: the map's world frame.
pub const MAP_FRAME: &str = "map";
/// The robot's frame, moved by the `map -> base_link` transform.
pub const BASE_FRAME: &str = "base_link";

/// Occupancy values of the `/map` grid, as in ROS `nav_msgs/OccupancyGrid`: 0 free, 100
/// occupied, 255 (-1 as int8) unknown.
pub const OCCUPANCY_FREE: u8 = 0;
/// Occupied cell value.
pub const OCCUPANCY_OCCUPIED: u8 = 100;
/// Unknown cell value.
pub const OCCUPANCY_UNKNOWN: u8 = 255;

/// A Foxglove timestamp from nanoseconds since the Unix epoch.
pub fn timestamp(nanos: u64) -> Timestamp {
    let sec = u32::try_from(nanos / 1_000_000_000).unwrap_or(u32::MAX);
    Timestamp::new(sec, (nanos % 1_000_000_000) as u32)
}

/// A rotation about z by `yaw_rad`.
pub fn yaw_quaternion(yaw_rad: f64) -> Quaternion {
    let h = 0.5 * yaw_rad;
    Quaternion {
        x: 0.0,
        y: 0.0,
        z: h.sin(),
        w: h.cos(),
    }
}

/// A point on the ground plane.
pub fn point3(p: Point2) -> Point3 {
    Point3 {
        x: p.x,
        y: p.y,
        z: 0.0,
    }
}

/// A pose on the ground plane.
pub fn pose(p: Pose2) -> Pose {
    Pose {
        position: Some(Vector3 {
            x: p.x,
            y: p.y,
            z: 0.0,
        }),
        orientation: Some(yaw_quaternion(p.yaw)),
    }
}

/// A position with no rotation, lifted by `z_m` (so discs stand on the ground).
pub fn position(p: Point2, z_m: f64) -> Pose {
    Pose {
        position: Some(Vector3 {
            x: p.x,
            y: p.y,
            z: z_m,
        }),
        orientation: Some(yaw_quaternion(0.0)),
    }
}

/// An RGBA colour (components in 0..1).
pub const fn rgba(r: f64, g: f64, b: f64, a: f64) -> Color {
    Color { r, g, b, a }
}

/// A `PoseInFrame` in the map frame.
pub fn pose_in_map(nanos: u64, p: Pose2) -> PoseInFrame {
    PoseInFrame {
        timestamp: Some(timestamp(nanos)),
        frame_id: MAP_FRAME.into(),
        pose: Some(pose(p)),
    }
}

/// A `PosesInFrame` in the map frame.
pub fn poses_in_map(nanos: u64, poses: impl IntoIterator<Item = Pose2>) -> PosesInFrame {
    PosesInFrame {
        timestamp: Some(timestamp(nanos)),
        frame_id: MAP_FRAME.into(),
        poses: poses.into_iter().map(pose).collect(),
    }
}

/// Poses along a polyline, each facing the next point (the last one keeps the previous yaw).
pub fn polyline_poses(points: &[Point2]) -> Vec<Pose2> {
    let mut yaw = 0.0;
    points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            if let Some(n) = points.get(i + 1) {
                yaw = (n.y - p.y).atan2(n.x - p.x);
            }
            Pose2::new(p.x, p.y, yaw)
        })
        .collect()
}

/// The grid's placement: its origin (lower-left corner of cell (0, 0)), no rotation. Row 0 at
/// the bottom matches Foxglove's Grid (rows go +y), so no row flip is needed.
fn grid_pose(map: &OccupancyGrid) -> Pose {
    position(map.origin(), 0.0)
}

/// The map as a `foxglove.Grid` with one uint8 field `occupancy` (0 free, 100 occupied, 255
/// unknown), resolution and origin from the map.
pub fn occupancy_grid(nanos: u64, map: &OccupancyGrid) -> Grid {
    let (w, h) = (map.width(), map.height());
    let mut data = Vec::with_capacity(w * h);
    for y in 0..h {
        for x in 0..w {
            data.push(match map.state(Cell::new(x, y)) {
                Some(CellState::Free) => OCCUPANCY_FREE,
                Some(CellState::Occupied) => OCCUPANCY_OCCUPIED,
                _ => OCCUPANCY_UNKNOWN,
            });
        }
    }
    grid_message(
        nanos,
        map,
        1,
        "occupancy",
        packed_element_field::NumericType::Uint8,
        data,
    )
}

/// The exact clearance of each cell centre (m) as a `foxglove.Grid` with one float32 field
/// `clearance_m`: 0 inside obstacles, capped at `cap_m` (infinity would break colour maps).
pub fn clearance_grid(
    nanos: u64,
    map: &OccupancyGrid,
    clearance: &ClearanceMap,
    cap_m: f64,
) -> Grid {
    let (w, h) = (map.width(), map.height());
    let mut data = Vec::with_capacity(w * h * 4);
    for y in 0..h {
        for x in 0..w {
            let c = clearance.at(Cell::new(x, y));
            let c = if c.is_finite() {
                c.clamp(0.0, cap_m)
            } else {
                cap_m
            };
            data.extend_from_slice(&(c as f32).to_le_bytes());
        }
    }
    grid_message(
        nanos,
        map,
        4,
        "clearance_m",
        packed_element_field::NumericType::Float32,
        data,
    )
}

fn grid_message(
    nanos: u64,
    map: &OccupancyGrid,
    cell_stride: u32,
    field: &str,
    kind: packed_element_field::NumericType,
    data: Vec<u8>,
) -> Grid {
    let r = map.resolution_m();
    let w = u32::try_from(map.width()).unwrap_or(u32::MAX);
    Grid {
        timestamp: Some(timestamp(nanos)),
        frame_id: MAP_FRAME.into(),
        pose: Some(grid_pose(map)),
        column_count: w,
        cell_size: Some(Vector2 { x: r, y: r }),
        row_stride: w.saturating_mul(cell_stride),
        cell_stride,
        fields: vec![PackedElementField {
            name: field.into(),
            offset: 0,
            r#type: kind as i32,
        }],
        data: data.into(),
    }
}

/// A polyline (line strip) in the map frame, `thickness_m` wide.
pub fn line_strip(points: &[Point2], thickness_m: f64, color: Color) -> LinePrimitive {
    LinePrimitive {
        r#type: line_primitive::Type::LineStrip as i32,
        pose: Some(position(Point2::new(0.0, 0.0), 0.0)),
        thickness: thickness_m,
        scale_invariant: false,
        points: points.iter().copied().map(point3).collect(),
        color: Some(color),
        colors: Vec::new(),
        indices: Vec::new(),
    }
}

/// A flat disc (a short cylinder) of `radius_m` centred at `p`.
pub fn disc(p: Point2, radius_m: f64, height_m: f64, color: Color) -> CylinderPrimitive {
    CylinderPrimitive {
        pose: Some(position(p, 0.5 * height_m)),
        size: Some(Vector3 {
            x: 2.0 * radius_m,
            y: 2.0 * radius_m,
            z: height_m,
        }),
        bottom_scale: 1.0,
        top_scale: 1.0,
        color: Some(color),
    }
}

/// A box of side `side_m` centred at `p`.
pub fn square(p: Point2, side_m: f64, height_m: f64, color: Color) -> CubePrimitive {
    CubePrimitive {
        pose: Some(position(p, 0.5 * height_m)),
        size: Some(Vector3 {
            x: side_m,
            y: side_m,
            z: height_m,
        }),
        color: Some(color),
    }
}

/// A small sphere marking a point.
pub fn marker(p: Point2, diameter_m: f64, color: Color) -> SpherePrimitive {
    SpherePrimitive {
        pose: Some(position(p, 0.5 * diameter_m)),
        size: Some(Vector3 {
            x: diameter_m,
            y: diameter_m,
            z: diameter_m,
        }),
        color: Some(color),
    }
}

/// An obstacle's footprint at `p`: a disc or an axis-aligned box.
pub fn shape_at(
    entity: &mut SceneEntity,
    shape: ObstacleShape,
    p: Point2,
    height_m: f64,
    color: Color,
) {
    match shape {
        ObstacleShape::Disc { radius_m } => {
            entity.cylinders.push(disc(p, radius_m, height_m, color))
        }
        ObstacleShape::Square { half_side_m } => {
            entity
                .cubes
                .push(square(p, 2.0 * half_side_m, height_m, color));
        }
    }
}

/// An empty entity in the map frame with this id; it replaces the entity of the same id.
pub fn entity(nanos: u64, id: impl Into<String>) -> SceneEntity {
    SceneEntity {
        timestamp: Some(timestamp(nanos)),
        frame_id: MAP_FRAME.into(),
        id: id.into(),
        ..SceneEntity::default()
    }
}

/// Colour of a sampled trajectory: inadmissible ones grey-red, admissible ones from blue (worst
/// total score of the cycle) to yellow (best).
pub fn score_colour(admissible: bool, score_01: f64) -> Color {
    if !admissible {
        return rgba(0.55, 0.25, 0.25, 0.35);
    }
    let s = if score_01.is_finite() {
        score_01.clamp(0.0, 1.0)
    } else {
        0.0
    };
    rgba(0.15 + 0.85 * s, 0.25 + 0.65 * s, 0.9 - 0.8 * s, 0.6)
}
