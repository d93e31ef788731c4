//! What the local planner knows about obstacles: the map's static squares (through its
//! [`ClearanceMap`]) and dynamic obstacles (axis-aligned squares like the paper's red cells, or
//! discs) with a constant velocity.
//!
//! "Clearance" is always the Euclidean distance from a point to the nearest point of the nearest
//! known obstacle surface (0 inside one); the outside of the map is an obstacle.
//!
//! Two query paths:
//! - [`ObstacleView`]'s public methods are exact and allocation-free, for occasional use
//!   (adaptive weights, tests, callers).
//! - The DWA's hot path (its per-cycle index, `local/dwa/index.rs`) answers a conservative lower bound in a
//!   few ns (`clearance(cell) - |p - centre|`, valid because clearance is 1-Lipschitz) and an exact
//!   value in O(k) for the k columns within the queried cap, from a per-cycle column profile of
//!   the window the robot can reach (outside that window it falls back to the exact
//!   [`ClearanceMap::point_clearance_m`]). The DWA asks for the exact value only where a bound
//!   cannot decide, so its decisions are exact (see [`crate::Dwa`]).

use serde::{Deserialize, Serialize};

use crate::clearance::ClearanceMap;
use crate::geometry::Point2;
use crate::grid::OccupancyGrid;
use crate::local::LocalError;
use crate::shape::ObstacleShape;

/// An obstacle the map does not show, moving at a constant velocity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DynamicObstacle {
    /// Its shape, centred on `position`.
    pub shape: ObstacleShape,
    /// Centre now (t = 0), world metres.
    pub position: Point2,
    /// Velocity (m/s, world frame); zero for an unmapped static obstacle.
    pub velocity_m_s: Point2,
    /// Prediction time (s, finite, >= 0) from which the obstacle exists; 0 for one that is
    /// there now. A predicted future of an obstacle (where it will be after it turns back,
    /// [`crate::PatrolTracker`]) appears only from the turn on.
    #[serde(default)]
    pub appears_at_s: f64,
    /// Prediction time (s, > `appears_at_s`, `+inf` for never) from which the obstacle no longer
    /// exists: a patrolling obstacle predicted to turn back is replaced at its turn by its
    /// mirror image ([`crate::PatrolTracker`]), so it does not go on through the end of its
    /// sweep in the prediction.
    #[serde(default = "never")]
    pub vanishes_at_s: f64,
    /// A possibility, not a prediction: an obstacle whose end of sweep ahead was never seen may
    /// turn back at any moment, so by time `t` it may be anywhere on `position ± velocity t`
    /// (its reversed image is added as hypothetical). Planners only make sure the robot could
    /// still brake to rest before any of those places (the DWA's passive safety); it does not
    /// make trajectories inadmissible or count in clearances.
    #[serde(default)]
    pub hypothetical: bool,
}

fn never() -> f64 {
    f64::INFINITY
}

impl DynamicObstacle {
    /// An obstacle that is there now.
    pub fn new(shape: ObstacleShape, position: Point2, velocity_m_s: Point2) -> Self {
        Self {
            shape,
            position,
            velocity_m_s,
            appears_at_s: 0.0,
            vanishes_at_s: f64::INFINITY,
            hypothetical: false,
        }
    }

    /// True when it exists at prediction time `t_s`.
    #[inline]
    pub fn exists_at(&self, t_s: f64) -> bool {
        t_s >= self.appears_at_s && t_s < self.vanishes_at_s
    }

    /// True when it exists at some time of `[t0_s, t1_s]`.
    #[inline]
    pub fn exists_during(&self, t0_s: f64, t1_s: f64) -> bool {
        t1_s >= self.appears_at_s && t0_s < self.vanishes_at_s
    }

    /// Centre at time `t_s` (s from now) under constant velocity: `position + velocity * t`.
    pub fn position_at(&self, t_s: f64) -> Point2 {
        Point2::new(
            self.position.x + self.velocity_m_s.x * t_s,
            self.position.y + self.velocity_m_s.y * t_s,
        )
    }

    /// Distance (m) from `p` to the obstacle's surface at time `t_s` (0 inside; infinite
    /// before it appears).
    pub fn distance_to_point(&self, p: Point2, t_s: f64) -> f64 {
        if !self.exists_at(t_s) {
            return f64::INFINITY;
        }
        let c = self.position_at(t_s);
        self.shape
            .centred_distance_to_point_m(Point2::new(p.x - c.x, p.y - c.y))
    }

    /// Smallest distance (m) between a point moving linearly from `a` (at `t0_s`) to `b` (at
    /// `t1_s`) and the obstacle moving over the same interval: exact, since the relative motion
    /// is a segment in the obstacle's frame (infinite when it has not appeared by `t1_s`; the
    /// whole interval counts when it appears within it).
    pub fn distance_to_moving_point(&self, a: Point2, t0_s: f64, b: Point2, t1_s: f64) -> f64 {
        if !self.exists_during(t0_s, t1_s) {
            return f64::INFINITY;
        }
        let c0 = self.position_at(t0_s);
        let c1 = self.position_at(t1_s);
        self.shape.centred_distance_to_segment_m(
            Point2::new(a.x - c0.x, a.y - c0.y),
            Point2::new(b.x - c1.x, b.y - c1.y),
        )
    }

    /// `p - position_at(t_s)`: `p` in the obstacle's frame.
    #[inline]
    pub(crate) fn relative(&self, p: Point2, t_s: f64) -> Point2 {
        let c = self.position_at(t_s);
        Point2::new(p.x - c.x, p.y - c.y)
    }

    fn check(&self, index: usize) -> Result<(), LocalError> {
        let bad = |field: &'static str, value: f64, reason: &'static str| {
            Err(LocalError::InvalidObstacle {
                index,
                field,
                value,
                reason,
            })
        };
        for (field, value) in [
            ("position.x", self.position.x),
            ("position.y", self.position.y),
            ("velocity_m_s.x", self.velocity_m_s.x),
            ("velocity_m_s.y", self.velocity_m_s.y),
        ] {
            if !value.is_finite() {
                return bad(field, value, "must be finite");
            }
        }
        if !(self.appears_at_s.is_finite() && self.appears_at_s >= 0.0) {
            return bad("appears_at_s", self.appears_at_s, "must be finite and >= 0");
        }
        if self.vanishes_at_s.is_nan() || self.vanishes_at_s < self.appears_at_s {
            return bad(
                "vanishes_at_s",
                self.vanishes_at_s,
                "must be >= appears_at_s (+inf for never)",
            );
        }
        let (field, size) = match self.shape {
            ObstacleShape::Square { half_side_m } => ("half_side_m", half_side_m),
            ObstacleShape::Disc { radius_m } => ("radius_m", radius_m),
        };
        if !(size.is_finite() && size >= 0.0) {
            return bad(field, size, "must be finite and >= 0");
        }
        Ok(())
    }
}

/// What the local planner knows: the map's static obstacles (its clearance map and the map's
/// origin) and the dynamic obstacles. Cheap to build (it borrows), validated once.
///
/// "Clearance" is the Euclidean distance from a point to the nearest point of the nearest known
/// obstacle surface (0 inside one): occupied or unknown squares and the map's outside (static),
/// and the dynamic shapes, exactly.
///
/// Accuracy. The public queries here are exact (static ones through [`ClearanceMap`]), except
/// [`ObstacleView::static_clearance_lower_bound_m`], a conservative bound in O(1). The DWA's hot
/// path uses its own per-cycle index of the reachable window: an O(1) lower bound
/// `clearance(cell) - |p - centre|` (clearance is 1-Lipschitz), traced along each trajectory, and an
/// exact value (a column profile: O(columns within the cap)) wherever a bound cannot decide;
/// so its admissibility decisions and its obstacle term are exact, never optimistic.
///
/// The map origin is needed to place cells in the world and [`ClearanceMap`] does not expose
/// it, so a view is built from the grid ([`ObstacleView::new`]) or given the origin
/// ([`ObstacleView::with_origin`]).
#[derive(Debug, Clone, Copy)]
pub struct ObstacleView<'a> {
    clearance: &'a ClearanceMap,
    origin: Point2,
    dynamic: &'a [DynamicObstacle],
}

impl<'a> ObstacleView<'a> {
    /// A view of `clearance` (computed from `grid`) and `dynamic`. Fails when the two maps do
    /// not have the same size and resolution, or a dynamic obstacle has a NaN, infinite or
    /// negative field.
    pub fn new(
        grid: &OccupancyGrid,
        clearance: &'a ClearanceMap,
        dynamic: &'a [DynamicObstacle],
    ) -> Result<Self, LocalError> {
        if grid.width() != clearance.width()
            || grid.height() != clearance.height()
            || grid.resolution_m() != clearance.resolution_m()
        {
            return Err(LocalError::MapMismatch {
                grid_width: grid.width(),
                grid_height: grid.height(),
                grid_resolution_m: grid.resolution_m(),
                map_width: clearance.width(),
                map_height: clearance.height(),
                map_resolution_m: clearance.resolution_m(),
            });
        }
        Self::with_origin(clearance, grid.origin(), dynamic)
    }

    /// A view of `clearance`, whose lower-left corner is at `map_origin` (world m), and
    /// `dynamic`.
    pub fn with_origin(
        clearance: &'a ClearanceMap,
        map_origin: Point2,
        dynamic: &'a [DynamicObstacle],
    ) -> Result<Self, LocalError> {
        for (name, value) in [
            ("map_origin.x", map_origin.x),
            ("map_origin.y", map_origin.y),
        ] {
            if !value.is_finite() {
                return Err(LocalError::InvalidInput {
                    name,
                    value,
                    reason: "must be finite",
                });
            }
        }
        for (i, o) in dynamic.iter().enumerate() {
            o.check(i)?;
        }
        Ok(Self {
            clearance,
            origin: map_origin,
            dynamic,
        })
    }

    /// The static map's clearance.
    pub fn clearance_map(&self) -> &'a ClearanceMap {
        self.clearance
    }

    /// World position of the map's lower-left corner (m).
    pub fn map_origin(&self) -> Point2 {
        self.origin
    }

    /// The dynamic obstacles.
    pub fn dynamic(&self) -> &'a [DynamicObstacle] {
        self.dynamic
    }

    pub(crate) fn geometry(&self) -> MapGeometry<'a> {
        MapGeometry::new(self.clearance, self.origin)
    }

    /// Exact distance (m) from `p` to the nearest static obstacle (occupied or unknown square,
    /// or the map's outside); 0 inside one or for a non-finite `p`.
    pub fn static_clearance_m(&self, p: Point2) -> f64 {
        self.clearance.point_clearance_m(p)
    }

    /// A lower bound on [`Self::static_clearance_m`] in O(1): `clearance(cell) - |p - centre|`,
    /// clamped at 0 (exact 0 inside a blocked cell or outside the map). It is below the exact
    /// value by at most `2 |p - centre| <= √2 · resolution`.
    pub fn static_clearance_lower_bound_m(&self, p: Point2) -> f64 {
        self.geometry().lower_bound(p)
    }

    /// Distance (m) from `p` to the nearest dynamic obstacle's surface, each moved to
    /// `position + velocity * t_s` (`t_s = 0`: where they are now); infinite without dynamic
    /// obstacles, 0 for a non-finite `p` or `t_s`.
    pub fn dynamic_clearance_m(&self, p: Point2, t_s: f64) -> f64 {
        if !(p.is_finite() && t_s.is_finite()) {
            return 0.0;
        }
        self.dynamic
            .iter()
            .filter(|o| !o.hypothetical)
            .map(|o| o.distance_to_point(p, t_s))
            .fold(f64::INFINITY, f64::min)
    }

    /// Exact clearance (m) of `p`: the smaller of [`Self::static_clearance_m`] and
    /// [`Self::dynamic_clearance_m`] at time `t_s`.
    pub fn clearance_m(&self, p: Point2, t_s: f64) -> f64 {
        self.static_clearance_m(p)
            .min(self.dynamic_clearance_m(p, t_s))
    }

    /// Exact distance (m) from the closed segment `a`-`b` to the nearest known obstacle (static
    /// squares, the map's outside, dynamic obstacles where they are now), capped at `cap_m`:
    /// the result is `min(exact, cap_m)`, the static part by
    /// [`ClearanceMap::segment_clearance_m`]. Allocation-free; the cost grows with the
    /// segment's length and its clearance. 0 for non-finite input.
    pub fn segment_clearance_m(&self, a: Point2, b: Point2, cap_m: f64) -> f64 {
        if !(a.is_finite() && b.is_finite()) || cap_m.is_nan() {
            return 0.0;
        }
        let dynamic = self
            .dynamic
            .iter()
            .map(|o| o.distance_to_moving_point(a, 0.0, b, 0.0))
            .fold(f64::INFINITY, f64::min);
        self.clearance
            .segment_clearance_within_m(a, b, cap_m)
            .min(dynamic)
    }
}

/// Borrowed geometry of a clearance map: exact and bounding queries without a window.
#[derive(Debug, Clone, Copy)]
pub(crate) struct MapGeometry<'a> {
    pub(crate) map: &'a ClearanceMap,
    pub(crate) values: &'a [f64],
    pub(crate) blocked: &'a [bool],
    pub(crate) origin: Point2,
    pub(crate) r: f64,
    pub(crate) inv_r: f64,
    pub(crate) width: usize,
    pub(crate) height: usize,
    pub(crate) width_m: f64,
    pub(crate) height_m: f64,
    pub(crate) width_f: f64,
    pub(crate) height_f: f64,
}

impl<'a> MapGeometry<'a> {
    pub(crate) fn new(map: &'a ClearanceMap, origin: Point2) -> Self {
        let r = map.resolution_m();
        Self {
            map,
            values: map.values_m(),
            blocked: map.blocked(),
            origin,
            r,
            inv_r: 1.0 / r,
            width: map.width(),
            height: map.height(),
            width_m: map.width() as f64 * r,
            height_m: map.height() as f64 * r,
            width_f: map.width() as f64,
            height_f: map.height() as f64,
        }
    }

    /// Cell of the map-relative point `(px, py)`, or `None` outside (or NaN).
    #[inline]
    pub(crate) fn cell(&self, px: f64, py: f64) -> Option<(usize, usize)> {
        // Truncation is floor here (both non-negative); the first test also rejects NaN.
        if !(px >= 0.0 && py >= 0.0) {
            return None;
        }
        let fx = px * self.inv_r;
        let fy = py * self.inv_r;
        if fx < self.width_f && fy < self.height_f {
            // Through i64: a signed conversion is one instruction, an unsigned one is not.
            Some((fx as i64 as usize, fy as i64 as usize))
        } else {
            None
        }
    }

    /// Distance from the map-relative point to the map's outside (0 outside).
    #[inline]
    pub(crate) fn boundary(&self, px: f64, py: f64) -> f64 {
        f64::max(
            f64::min(
                f64::min(px, self.width_m - px),
                f64::min(py, self.height_m - py),
            ),
            0.0,
        )
    }

    /// Conservative lower bound of the static clearance (see
    /// [`ObstacleView::static_clearance_lower_bound_m`]).
    #[inline]
    pub(crate) fn lower_bound(&self, p: Point2) -> f64 {
        // The bound is >= 0, so it always "reaches" 0: the same value.
        self.lower_bound_reaching(p, 0.0)
    }

    /// [`Self::lower_bound`] where it may reach `floor` (m); elsewhere 0, without the square
    /// root: the DWA's static trace reads the bound only where it certifies a step, and the
    /// root sat on that loop's critical path.
    ///
    /// 0 is returned only where the bound is at least 1 nm short of `floor` (`r = at - floor +
    /// 1e-9 <= 0`, or `r² < |p - centre|²`), far beyond the rounding of either computation, so
    /// every test `bound >= x` with `x >= floor` decides as it would on the bound itself.
    #[inline]
    pub(crate) fn lower_bound_reaching(&self, p: Point2, floor: f64) -> f64 {
        let (px, py) = (p.x - self.origin.x, p.y - self.origin.y);
        let Some((cx, cy)) = self.cell(px, py) else {
            return 0.0;
        };
        let at = self
            .values
            .get(cy * self.width + cx)
            .copied()
            .unwrap_or(0.0);
        let r = at - floor + 1e-9;
        // Through i64: one conversion instruction, and the same value (indices are below 2^53).
        let dx = px - ((cx as i64) as f64 + 0.5) * self.r;
        let dy = py - ((cy as i64) as f64 + 0.5) * self.r;
        let d2 = dx * dx + dy * dy;
        if r.is_nan() || r <= 0.0 || r * r < d2 {
            return 0.0;
        }
        (at - d2.sqrt()).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Cell, CellState};

    fn grid() -> OccupancyGrid {
        let mut g = OccupancyGrid::new(20, 20, 0.2, Point2::new(-1.0, 0.5)).unwrap();
        for (x, y) in [(5, 5), (6, 5), (12, 14), (12, 13), (3, 17), (18, 2)] {
            g.set(Cell::new(x, y), CellState::Occupied).unwrap();
        }
        g
    }

    #[test]
    fn dynamic_shapes_are_exact() {
        let sq = DynamicObstacle {
            shape: ObstacleShape::Square { half_side_m: 0.1 },
            position: Point2::new(1.0, 1.0),
            velocity_m_s: Point2::new(1.0, 0.0),
            appears_at_s: 0.0,
            vanishes_at_s: f64::INFINITY,
            hypothetical: false,
        };
        assert!((sq.distance_to_point(Point2::new(1.5, 1.0), 0.0) - 0.4).abs() < 1e-12);
        assert!((sq.distance_to_point(Point2::new(1.5, 1.0), 0.3) - 0.1).abs() < 1e-12);
        assert_eq!(sq.distance_to_point(Point2::new(1.5, 1.0), 0.5), 0.0);
        let corner = sq.distance_to_point(Point2::new(1.4, 1.4), 0.0);
        assert!((corner - 0.3 * 2f64.sqrt()).abs() < 1e-12);
        let disc = DynamicObstacle {
            shape: ObstacleShape::Disc { radius_m: 0.2 },
            position: Point2::new(0.0, 0.0),
            velocity_m_s: Point2::new(0.0, 1.0),
            appears_at_s: 0.0,
            vanishes_at_s: f64::INFINITY,
            hypothetical: false,
        };
        // The robot moves from (1, 0) to (1, 2) over [0, 2] s while the disc moves up with it:
        // their relative position stays (1, 0).
        let d =
            disc.distance_to_moving_point(Point2::new(1.0, 0.0), 0.0, Point2::new(1.0, 2.0), 2.0);
        assert!((d - 0.8).abs() < 1e-12);
        // Head-on: relative segment passes through the disc.
        let d =
            disc.distance_to_moving_point(Point2::new(0.0, 2.0), 0.0, Point2::new(0.0, 0.0), 1.0);
        assert_eq!(d, 0.0);
    }

    #[test]
    fn view_rejects_bad_input() {
        let g = grid();
        let cl = ClearanceMap::new(&g);
        let other = OccupancyGrid::new(10, 20, 0.2, Point2::default()).unwrap();
        assert!(matches!(
            ObstacleView::new(&other, &cl, &[]),
            Err(LocalError::MapMismatch { .. })
        ));
        let bad = [DynamicObstacle {
            shape: ObstacleShape::Disc { radius_m: -1.0 },
            position: Point2::default(),
            velocity_m_s: Point2::default(),
            appears_at_s: 0.0,
            vanishes_at_s: f64::INFINITY,
            hypothetical: false,
        }];
        assert!(matches!(
            ObstacleView::new(&g, &cl, &bad),
            Err(LocalError::InvalidObstacle {
                index: 0,
                field: "radius_m",
                ..
            })
        ));
        let view = ObstacleView::new(&g, &cl, &[]).unwrap();
        assert_eq!(view.clearance_m(Point2::new(f64::NAN, 1.0), 0.0), 0.0);
        assert_eq!(view.clearance_m(Point2::new(-5.0, 1.0), 0.0), 0.0);
    }
}
