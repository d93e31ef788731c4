//! The simulated world: the true grid (which may hold static obstacles the planner's map lacks)
//! and obstacles moving back and forth along segments.

use serde::{Deserialize, Serialize};

use crate::clearance::ClearanceMap;
use crate::geometry::Point2;
use crate::grid::{Cell, CellState, OccupancyGrid};
use crate::shape::ObstacleShape;
use crate::sim::error::{SimError, invalid};

/// An obstacle moving at constant speed along the segment `from`-`to`, bouncing at its ends
/// (ping-pong), as the paper's red squares (section 5.1, Fig. 10).
///
/// Its motion is a closed-form function of time: the distance travelled along the back-and-forth
/// path is `s(t) = phase_m + speed_m_s * t`, folded into `[0, 2 L)` with `L = |to - from|`; the
/// first half of the fold goes from `from` to `to`, the second half comes back. No state is
/// integrated, so there is no drift however long the run. A zero-length segment or a zero speed
/// gives an obstacle that stands still.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MovingObstacle {
    /// Footprint, centred on the obstacle's position.
    pub shape: ObstacleShape,
    /// One end of the segment (world m).
    pub from: Point2,
    /// The other end (world m).
    pub to: Point2,
    /// Speed along the segment (m/s), finite and >= 0.
    pub speed_m_s: f64,
    /// Distance already travelled along the back-and-forth path at t = 0 (m), finite; any value
    /// is folded modulo `2 L` (so `L` starts at `to` heading back, and negative values count
    /// backwards).
    pub phase_m: f64,
}

impl MovingObstacle {
    /// A validated obstacle; the error names the field (`shape.half_side_m`, `from`, `to`,
    /// `speed_m_s`, `phase_m`).
    pub fn new(
        shape: ObstacleShape,
        from: Point2,
        to: Point2,
        speed_m_s: f64,
        phase_m: f64,
    ) -> Result<Self, SimError> {
        let o = Self {
            shape,
            from,
            to,
            speed_m_s,
            phase_m,
        };
        o.check().map_err(|(name, reason)| invalid(name, reason))?;
        Ok(o)
    }

    /// Checks every field: `(field, reason)` for the first bad one.
    pub(crate) fn check(&self) -> Result<(), (&'static str, String)> {
        self.shape.check()?;
        if !self.from.is_finite() {
            return Err(("from", format!("must be finite, got {:?}", self.from)));
        }
        if !self.to.is_finite() {
            return Err(("to", format!("must be finite, got {:?}", self.to)));
        }
        if !(self.speed_m_s.is_finite() && self.speed_m_s >= 0.0) {
            return Err((
                "speed_m_s",
                format!("must be a finite number >= 0, got {}", self.speed_m_s),
            ));
        }
        if !self.phase_m.is_finite() {
            return Err(("phase_m", format!("must be finite, got {}", self.phase_m)));
        }
        let len = self.segment_length_m();
        if !len.is_finite() {
            return Err(("to", "segment length overflows".to_string()));
        }
        Ok(())
    }

    /// Length `L` of the segment (m).
    pub fn segment_length_m(&self) -> f64 {
        self.from.distance(self.to)
    }

    /// Period of one back-and-forth cycle (s): `2 L / speed`; infinite for an obstacle that
    /// stands still.
    pub fn period_s(&self) -> f64 {
        let len = self.segment_length_m();
        if len > 0.0 && self.speed_m_s > 0.0 {
            2.0 * len / self.speed_m_s
        } else {
            f64::INFINITY
        }
    }

    /// Folded travel `u` in `[0, 2 L]` at `t_s` (non-finite `t_s` counts as 0).
    fn folded_m(&self, t_s: f64, len: f64) -> f64 {
        let t = if t_s.is_finite() { t_s } else { 0.0 };
        (self.phase_m + self.speed_m_s * t).rem_euclid(2.0 * len)
    }

    /// Position of the centre at time `t_s` (s; world m). Exact and continuous in `t_s`; always
    /// on the segment. A non-finite `t_s` is taken as 0.
    pub fn position_at(&self, t_s: f64) -> Point2 {
        let len = self.segment_length_m();
        if len <= 0.0 {
            return self.from;
        }
        let u = self.folded_m(t_s, len);
        let f = if u <= len {
            u / len
        } else {
            (2.0 * len - u) / len
        }
        .clamp(0.0, 1.0);
        Point2::new(
            self.from.x + f * (self.to.x - self.from.x),
            self.from.y + f * (self.to.y - self.from.y),
        )
    }

    /// Velocity at time `t_s` as a vector `(vx, vy)` in m/s. At the instant of a bounce it is
    /// the velocity just after it (right-continuous). Zero for an obstacle that stands still.
    pub fn velocity_at(&self, t_s: f64) -> Point2 {
        let len = self.segment_length_m();
        if len <= 0.0 || self.speed_m_s == 0.0 {
            return Point2::new(0.0, 0.0);
        }
        let u = self.folded_m(t_s, len);
        let sign = if u < len { 1.0 } else { -1.0 };
        let k = sign * self.speed_m_s / len;
        Point2::new(k * (self.to.x - self.from.x), k * (self.to.y - self.from.y))
    }

    /// Writes into `out` the bounce times strictly inside `(t0_s, t1_s)`, in increasing order.
    /// Returns false (with `out` cleared) when there are more than `max` of them.
    pub(crate) fn bounce_times_between(
        &self,
        t0_s: f64,
        t1_s: f64,
        max: usize,
        out: &mut Vec<f64>,
    ) -> bool {
        out.clear();
        let len = self.segment_length_m();
        if len <= 0.0 || self.speed_m_s == 0.0 || t1_s <= t0_s {
            return true;
        }
        let u0 = (self.phase_m + self.speed_m_s * t0_s) / len;
        let u1 = (self.phase_m + self.speed_m_s * t1_s) / len;
        let first = u0.floor() + 1.0;
        let last = u1.ceil() - 1.0;
        if last < first {
            return true;
        }
        if last - first + 1.0 > max as f64 {
            return false;
        }
        let mut k = first;
        while k <= last {
            let t = (k * len - self.phase_m) / self.speed_m_s;
            if t > t0_s && t < t1_s {
                out.push(t);
            }
            k += 1.0;
        }
        true
    }
}

/// The true world of a simulation: the true grid and the moving obstacles.
///
/// The true grid may contain static obstacles that the planner's map lacks (see
/// [`with_unmapped_obstacles`]); the robot learns them only by sensing. Collisions are judged
/// against the true grid (occupied and unknown cells, and the map's outside) and the moving
/// obstacles. Moving obstacles are not checked against the grid here (they may pass through
/// walls or leave the map); [`random_moving_obstacles`](crate::random_moving_obstacles) keeps
/// its obstacles in free space, and [`sweep_is_free`](crate::testing::sweep_is_free) checks any other.
#[derive(Debug, Clone)]
pub struct World {
    truth: OccupancyGrid,
    truth_clearance: ClearanceMap,
    moving: Vec<MovingObstacle>,
}

impl World {
    /// A world from its true grid and moving obstacles; every obstacle is validated
    /// ([`SimError::InvalidObstacle`] names its index and field). Builds the exact clearance
    /// of the true grid once, O(cells).
    pub fn new(truth: OccupancyGrid, moving: Vec<MovingObstacle>) -> Result<Self, SimError> {
        for (index, o) in moving.iter().enumerate() {
            o.check()
                .map_err(|(field, reason)| SimError::InvalidObstacle {
                    index,
                    field,
                    reason,
                })?;
        }
        let truth_clearance = ClearanceMap::new(&truth);
        Ok(Self {
            truth,
            truth_clearance,
            moving,
        })
    }

    /// The true grid.
    pub fn truth(&self) -> &OccupancyGrid {
        &self.truth
    }

    /// Exact clearance of the true grid (occupied and unknown cells and the outside count).
    pub fn truth_clearance(&self) -> &ClearanceMap {
        &self.truth_clearance
    }

    /// The moving obstacles, in the order given.
    pub fn moving(&self) -> &[MovingObstacle] {
        &self.moving
    }

    /// Every moving obstacle's centre at `t_s` (world m), in order.
    pub fn obstacle_positions_at(&self, t_s: f64) -> Vec<Point2> {
        self.moving.iter().map(|o| o.position_at(t_s)).collect()
    }
}

/// A copy of `map` with every cell of `cells` made occupied: a true grid with static obstacles
/// that the planner's map does not show. Errors with [`SimError::CellOutOfBounds`] for a cell
/// outside the grid.
pub fn with_unmapped_obstacles(
    map: &OccupancyGrid,
    cells: &[Cell],
) -> Result<OccupancyGrid, SimError> {
    let mut truth = map.clone();
    for &cell in cells {
        truth
            .set(cell, CellState::Occupied)
            .map_err(|_| SimError::CellOutOfBounds {
                cell,
                width: map.width(),
                height: map.height(),
            })?;
    }
    Ok(truth)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn obstacle(phase_m: f64) -> MovingObstacle {
        MovingObstacle::new(
            ObstacleShape::cell_square(0.2),
            Point2::new(0.0, 0.0),
            Point2::new(2.0, 0.0),
            0.5,
            phase_m,
        )
        .unwrap()
    }

    #[test]
    fn bounce_times_are_where_the_fold_turns() {
        let o = obstacle(0.0);
        // L = 2 m at 0.5 m/s: at the far end at t = 4 s, back at the start at t = 8 s.
        let mut out = Vec::new();
        assert!(o.bounce_times_between(0.0, 9.0, 10, &mut out));
        assert_eq!(out, vec![4.0, 8.0]);
        assert!(o.bounce_times_between(4.0, 8.0, 10, &mut out));
        assert!(out.is_empty());
        assert!(!o.bounce_times_between(0.0, 100.0, 3, &mut out));
    }

    #[test]
    fn standing_still() {
        let o = MovingObstacle::new(
            ObstacleShape::Disc { radius_m: 0.1 },
            Point2::new(1.0, 1.0),
            Point2::new(1.0, 1.0),
            0.3,
            0.7,
        )
        .unwrap();
        assert_eq!(o.position_at(12.3), Point2::new(1.0, 1.0));
        assert_eq!(o.velocity_at(12.3), Point2::new(0.0, 0.0));
        assert_eq!(o.period_s(), f64::INFINITY);
    }

    #[test]
    fn unmapped_cells_out_of_bounds() {
        let g = OccupancyGrid::new(3, 3, 1.0, Point2::default()).unwrap();
        let t = with_unmapped_obstacles(&g, &[Cell::new(1, 2)]).unwrap();
        assert!(t.is_blocked(Cell::new(1, 2)));
        assert!(!g.is_blocked(Cell::new(1, 2)));
        assert!(matches!(
            with_unmapped_obstacles(&g, &[Cell::new(3, 0)]),
            Err(SimError::CellOutOfBounds { .. })
        ));
    }
}
