//! Random moving obstacles that cross the global path, as the paper's "randomly added" dynamic
//! obstacles (section 5.1, the red cell-sized squares of Fig. 10).
//!
//! The paper gives no placement rule; ours makes every obstacle matter: each one moves back and
//! forth across the global path. For obstacle `i`:
//! 1. a point at a uniform arc length along the path, at least `end_margin_m` from both ends
//!    (so the robot neither starts nor ends inside one);
//! 2. a direction perpendicular to the path there, turned by a uniform angle of at most
//!    `max_angle_from_perpendicular_rad`;
//! 3. a segment of uniform length in `segment_length_cells` (times the resolution) along that
//!    direction, centred on the path point;
//! 4. the placement is kept only if the region the shape sweeps along the whole segment stays
//!    strictly off every blocked cell of the grid and inside the map, and at least
//!    `min_distance_to_ends_m` from the path's first and last points; otherwise 1-3 are drawn
//!    again, up to `max_attempts` times;
//! 5. a uniform speed in `speed_range_m_s` and a uniform phase in `[0, 2 L)`.
//!
//! Deterministic and portable: obstacle `i` draws from its own `Xoshiro256PlusPlus` stream,
//! seeded from `(seed, i)` through SplitMix64, and uniform numbers are built from the raw 64-bit
//! outputs (53-bit mantissas), not from a distribution whose algorithm could change. So the
//! first `n` obstacles do not depend on how many are asked for.

use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use crate::geometry::{Point2, Rect};
use crate::grid::OccupancyGrid;
use crate::rng::{stream_seed, unit_f64};
use crate::shape::ObstacleShape;
use crate::sim::collision::for_blocked_cells_near;
use crate::sim::error::{SimError, invalid};
use crate::sim::world::MovingObstacle;

/// Parameters of [`random_moving_obstacles`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RandomObstacleParams {
    /// Speed range `(min, max)` (m/s), finite, `0 <= min <= max`. Default (0.1, 0.3).
    pub speed_range_m_s: (f64, f64),
    /// Segment length range `(min, max)` in cells, finite, `0 < min <= max`. Default (3, 6).
    pub segment_length_cells: (f64, f64),
    /// Arc length kept free of crossing points at each end of the path (m), finite, >= 0.
    /// Default 1.0.
    pub end_margin_m: f64,
    /// Largest deviation of the motion from the path's normal (rad), in `[0, π/2]`. Default 20°.
    pub max_angle_from_perpendicular_rad: f64,
    /// The obstacles' shape; `None` (the default): a square of one cell (half side
    /// `resolution_m / 2`).
    pub shape: Option<ObstacleShape>,
    /// Smallest distance from an obstacle's sweep to the path's first and last points (m),
    /// finite, >= 0. Default 0.3.
    pub min_distance_to_ends_m: f64,
    /// Placement attempts per obstacle before giving up, >= 1. Default 200.
    pub max_attempts: usize,
}

impl Default for RandomObstacleParams {
    fn default() -> Self {
        Self {
            speed_range_m_s: (0.1, 0.3),
            segment_length_cells: (3.0, 6.0),
            end_margin_m: 1.0,
            max_angle_from_perpendicular_rad: 20f64.to_radians(),
            shape: None,
            min_distance_to_ends_m: 0.3,
            max_attempts: 200,
        }
    }
}

impl RandomObstacleParams {
    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), SimError> {
        let (lo, hi) = self.speed_range_m_s;
        if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && lo <= hi) {
            return Err(invalid(
                "speed_range_m_s",
                format!("must be finite with 0 <= min <= max, got ({lo}, {hi})"),
            ));
        }
        let (lo, hi) = self.segment_length_cells;
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo <= hi) {
            return Err(invalid(
                "segment_length_cells",
                format!("must be finite with 0 < min <= max, got ({lo}, {hi})"),
            ));
        }
        crate::sim::error::non_negative("end_margin_m", self.end_margin_m)?;
        let a = self.max_angle_from_perpendicular_rad;
        if !(a.is_finite() && (0.0..=std::f64::consts::FRAC_PI_2).contains(&a)) {
            return Err(invalid(
                "max_angle_from_perpendicular_rad",
                format!("must be in [0, π/2], got {a}"),
            ));
        }
        if let Some(shape) = &self.shape {
            shape
                .check()
                .map_err(|(_, reason)| invalid("shape", reason))?;
        }
        crate::sim::error::non_negative("min_distance_to_ends_m", self.min_distance_to_ends_m)?;
        if self.max_attempts == 0 {
            return Err(invalid("max_attempts", "must be at least 1"));
        }
        Ok(())
    }
}

/// `n` moving obstacles that each move back and forth across `global_path` (world m, e.g. the
/// key turning nodes), in the free space of `grid`; see the module documentation for the rule.
/// Deterministic from `seed`.
///
/// Errors: invalid `params`; a `global_path` with fewer than two points or a non-finite one
/// ([`SimError::InvalidParameter`] `global_path`); a path no longer than twice `end_margin_m`
/// ([`SimError::PathTooShort`]); an obstacle that found no free placement
/// ([`SimError::CannotPlaceObstacle`]).
///
/// Cost: O(n · attempts · cells near a segment).
pub fn random_moving_obstacles(
    n: usize,
    seed: u64,
    grid: &OccupancyGrid,
    global_path: &[Point2],
    params: &RandomObstacleParams,
) -> Result<Vec<MovingObstacle>, SimError> {
    params.validate()?;
    if global_path.len() < 2 {
        return Err(invalid(
            "global_path",
            format!("needs at least 2 points, got {}", global_path.len()),
        ));
    }
    if let Some(p) = global_path.iter().find(|p| !p.is_finite()) {
        return Err(invalid(
            "global_path",
            format!("has a non-finite point {p:?}"),
        ));
    }
    let mut cumulative = Vec::with_capacity(global_path.len());
    let mut total = 0.0;
    cumulative.push(0.0);
    for w in global_path.windows(2) {
        total += w[0].distance(w[1]);
        cumulative.push(total);
    }
    let margin = params.end_margin_m;
    if !total.is_finite() || total <= 2.0 * margin {
        return Err(SimError::PathTooShort {
            length_m: total,
            margin_m: margin,
        });
    }
    let shape = params
        .shape
        .unwrap_or_else(|| ObstacleShape::cell_square(grid.resolution_m()));
    let (Some(&first), Some(&last)) = (global_path.first(), global_path.last()) else {
        return Err(invalid("global_path", "is empty"));
    };

    let mut out = Vec::with_capacity(n);
    for index in 0..n {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(stream_seed(seed, index as u64));
        let mut placed = None;
        for _ in 0..params.max_attempts {
            let s = uniform(&mut rng, margin, total - margin);
            let Some((p, tangent)) = point_at(global_path, &cumulative, s) else {
                continue;
            };
            let alpha = uniform(
                &mut rng,
                -params.max_angle_from_perpendicular_rad,
                params.max_angle_from_perpendicular_rad,
            );
            let normal = Point2::new(-tangent.y, tangent.x);
            let (c, sn) = (alpha.cos(), alpha.sin());
            let dir = Point2::new(normal.x * c - normal.y * sn, normal.x * sn + normal.y * c);
            let (lo, hi) = params.segment_length_cells;
            let len = uniform(&mut rng, lo, hi) * grid.resolution_m();
            let from = Point2::new(p.x - 0.5 * len * dir.x, p.y - 0.5 * len * dir.y);
            let to = Point2::new(p.x + 0.5 * len * dir.x, p.y + 0.5 * len * dir.y);
            if !sweep_is_free(grid, &shape, from, to) {
                continue;
            }
            let near_end = [first, last].into_iter().any(|e| {
                let pt = Rect { min: e, max: e };
                shape.swept_distance_to_rect_m(from, to, &pt) < params.min_distance_to_ends_m
            });
            if near_end {
                continue;
            }
            let (vlo, vhi) = params.speed_range_m_s;
            let speed_m_s = uniform(&mut rng, vlo, vhi);
            let phase_m = uniform(&mut rng, 0.0, 2.0 * len);
            placed = Some(MovingObstacle {
                shape,
                from,
                to,
                speed_m_s,
                phase_m,
            });
            break;
        }
        match placed {
            Some(o) => out.push(o),
            None => {
                return Err(SimError::CannotPlaceObstacle {
                    index,
                    attempts: params.max_attempts,
                });
            }
        }
    }
    Ok(out)
}

/// True when `shape` swept along `from`-`to` stays strictly inside the map and strictly off every
/// blocked (occupied or unknown) cell of `grid`: the exact test used by
/// [`random_moving_obstacles`], public so callers can check their own obstacles.
pub fn sweep_is_free(
    grid: &OccupancyGrid,
    shape: &ObstacleShape,
    from: Point2,
    to: Point2,
) -> bool {
    if !(from.is_finite() && to.is_finite()) {
        return false;
    }
    // The map is convex: the sweep is inside when the shape is inside at both ends.
    let ext = match *shape {
        ObstacleShape::Square { half_side_m } => half_side_m,
        ObstacleShape::Disc { radius_m } => radius_m,
    };
    let b = grid.bounds();
    let inside = |p: Point2| {
        p.x - ext > b.min.x && p.x + ext < b.max.x && p.y - ext > b.min.y && p.y + ext < b.max.y
    };
    if !(inside(from) && inside(to)) {
        return false;
    }
    let mut free = true;
    for_blocked_cells_near(grid, from, to, ext, |_, rect| {
        if free && shape.swept_distance_to_rect_m(from, to, &rect) <= 0.0 {
            free = false;
        }
    });
    free
}

/// The point at arc length `s` and the unit tangent of its segment.
fn point_at(path: &[Point2], cumulative: &[f64], s: f64) -> Option<(Point2, Point2)> {
    for (i, w) in path.windows(2).enumerate() {
        let (c0, c1) = (*cumulative.get(i)?, *cumulative.get(i + 1)?);
        let len = c1 - c0;
        if len <= 0.0 || s > c1 {
            continue;
        }
        let f = ((s - c0) / len).clamp(0.0, 1.0);
        let p = Point2::new(
            w[0].x + f * (w[1].x - w[0].x),
            w[0].y + f * (w[1].y - w[0].y),
        );
        let t = Point2::new((w[1].x - w[0].x) / len, (w[1].y - w[0].y) / len);
        return Some((p, t));
    }
    None
}

/// Uniform in `[lo, hi)` (exactly `lo` when they are equal) from one raw 64-bit output.
fn uniform(rng: &mut Xoshiro256PlusPlus, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * unit_f64(rng)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_at_arc_length() {
        let path = [
            Point2::new(0.0, 0.0),
            Point2::new(2.0, 0.0),
            Point2::new(2.0, 0.0),
            Point2::new(2.0, 3.0),
        ];
        let cum = [0.0, 2.0, 2.0, 5.0];
        let (p, t) = point_at(&path, &cum, 1.0).unwrap();
        assert_eq!((p, t), (Point2::new(1.0, 0.0), Point2::new(1.0, 0.0)));
        let (p, t) = point_at(&path, &cum, 3.5).unwrap();
        assert_eq!((p, t), (Point2::new(2.0, 1.5), Point2::new(0.0, 1.0)));
    }
}
