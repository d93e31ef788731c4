//! The robot's sensor: a disc of radius `sensor_range_m` centred on the robot.
//!
//! What the robot knows at time t is the planner's map plus every cell that is blocked in the
//! true grid but free in the map and has come within range at some step so far (once seen,
//! remembered), plus a snapshot of the moving obstacles within range now.
//!
//! Readings (documented simplifications):
//! - "Within range": the nearest point of the cell's square (or of the obstacle's shape) is at
//!   most `sensor_range_m` from the robot's centre. No occlusion: the sensor sees through walls.
//! - Only obstacles are learned: a cell the map shows blocked but the truth has free stays
//!   blocked in the robot's knowledge (conservative). Unknown truth cells are learned as occupied.
//! - Moving obstacles are reported with their exact current position and velocity (a perfect
//!   tracker); they are never written into the known grid.

use crate::geometry::Point2;
use crate::grid::{Cell, CellState, OccupancyGrid};
use crate::local::tracked::TrackedObstacle;
use crate::sim::error::{SimError, invalid};
use crate::sim::world::World;

/// The sensor and the robot's accumulated knowledge of the static world.
#[derive(Debug, Clone)]
pub struct Sensor {
    range_m: f64,
    truth: OccupancyGrid,
    known: OccupancyGrid,
    /// Row-major: blocked in the truth, free in the map, not yet seen.
    unseen: Vec<bool>,
    unseen_count: usize,
    seen_cells: Vec<Cell>,
}

impl Sensor {
    /// A sensor of range `sensor_range_m` (m; finite and >= 0, or `+inf` to see everything)
    /// for a robot given `map`, in a world whose true grid is `truth`. The two grids must have
    /// the same size, resolution and origin ([`SimError::MapMismatch`] names what differs).
    pub fn new(
        map: &OccupancyGrid,
        truth: &OccupancyGrid,
        sensor_range_m: f64,
    ) -> Result<Self, SimError> {
        if sensor_range_m.is_nan() || sensor_range_m < 0.0 {
            return Err(invalid(
                "sensor_range_m",
                format!("must be >= 0 (or +inf), got {sensor_range_m}"),
            ));
        }
        check_same_frame(map, truth)?;
        let unseen: Vec<bool> = map
            .cells()
            .iter()
            .zip(truth.cells())
            .map(|(&m, &t)| m == CellState::Free && t != CellState::Free)
            .collect();
        let unseen_count = unseen.iter().filter(|&&u| u).count();
        Ok(Self {
            range_m: sensor_range_m,
            truth: truth.clone(),
            known: map.clone(),
            unseen,
            unseen_count,
            seen_cells: Vec::new(),
        })
    }

    /// The sensor range (m).
    pub fn range_m(&self) -> f64 {
        self.range_m
    }

    /// The robot's knowledge of the static world: the map plus every unmapped cell seen so far,
    /// marked occupied.
    pub fn known_map(&self) -> &OccupancyGrid {
        &self.known
    }

    /// Every unmapped cell seen so far, in the order seen.
    pub fn seen_cells(&self) -> &[Cell] {
        &self.seen_cells
    }

    /// Unmapped cells not yet seen.
    pub fn unseen_count(&self) -> usize {
        self.unseen_count
    }

    /// Senses the static world from `robot` (world m): marks every unmapped cell within range as
    /// known and appends it to `newly_seen` (each cell is reported once, ever; row-major order
    /// within one call). Returns how many were new. O(cells in the range's bounding box), and
    /// nothing once every unmapped cell has been seen.
    pub fn sense_static(&mut self, robot: Point2, newly_seen: &mut Vec<Cell>) -> usize {
        if self.unseen_count == 0 || !robot.is_finite() {
            return 0;
        }
        let r = self.truth.resolution_m();
        let o = self.truth.origin();
        let (w, h) = (self.truth.width(), self.truth.height());
        let col = |x: f64| ((x - o.x) / r).floor();
        let row = |y: f64| ((y - o.y) / r).floor();
        let clamp = |v: f64, n: usize| v.clamp(0.0, n as f64 - 1.0) as usize;
        // One cell of slack: a square exactly at the range must not be lost to rounding.
        let (x0, x1) = (
            col(robot.x - self.range_m) - 1.0,
            col(robot.x + self.range_m) + 1.0,
        );
        let (y0, y1) = (
            row(robot.y - self.range_m) - 1.0,
            row(robot.y + self.range_m) + 1.0,
        );
        if x1 < 0.0 || y1 < 0.0 || x0 >= w as f64 || y0 >= h as f64 {
            return 0;
        }
        let (x0, x1, y0, y1) = (clamp(x0, w), clamp(x1, w), clamp(y0, h), clamp(y1, h));
        let mut found = 0;
        for y in y0..=y1 {
            for x in x0..=x1 {
                let i = y * w + x;
                if !self.unseen.get(i).copied().unwrap_or(false) {
                    continue;
                }
                let cell = Cell::new(x, y);
                if self.truth.cell_rect(cell).distance_to_point(robot) <= self.range_m {
                    self.unseen[i] = false;
                    self.unseen_count -= 1;
                    // In bounds by construction.
                    let _ = self.known.set(cell, CellState::Occupied);
                    self.seen_cells.push(cell);
                    newly_seen.push(cell);
                    found += 1;
                }
            }
        }
        found
    }

    /// Snapshots of the moving obstacles of `world` whose shape comes within range of `robot`
    /// at time `t_s`, in index order: a perfect tracker, whose track id is the obstacle's index
    /// in [`World::moving`] and whose velocity is the exact current one (right after a bounce
    /// when sensed at the bounce instant).
    pub fn sense_moving(&self, world: &World, robot: Point2, t_s: f64) -> Vec<TrackedObstacle> {
        world
            .moving()
            .iter()
            .enumerate()
            .filter_map(|(index, o)| {
                let position = o.position_at(t_s);
                (o.shape.distance_to_point_m(position, robot) <= self.range_m).then(|| {
                    TrackedObstacle {
                        id: index,
                        shape: o.shape,
                        position,
                        velocity_m_s: o.velocity_at(t_s),
                    }
                })
            })
            .collect()
    }
}

/// Checks that two grids describe the same cells.
pub(crate) fn check_same_frame(map: &OccupancyGrid, truth: &OccupancyGrid) -> Result<(), SimError> {
    let pairs = [
        ("width", map.width() as f64, truth.width() as f64),
        ("height", map.height() as f64, truth.height() as f64),
        ("resolution_m", map.resolution_m(), truth.resolution_m()),
        ("origin.x", map.origin().x, truth.origin().x),
        ("origin.y", map.origin().y, truth.origin().y),
    ];
    for (field, m, t) in pairs {
        if m != t {
            return Err(SimError::MapMismatch {
                field,
                map: m,
                truth: t,
            });
        }
    }
    Ok(())
}
