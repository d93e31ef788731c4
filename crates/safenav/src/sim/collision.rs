//! Swept collision tests of the robot disc over one integration step.
//!
//! Within a step the robot's centre moves along a straight segment (eq 8 with the heading at the
//! start of the step), so the region the disc sweeps is that segment grown by the radius:
//! - against the static world the test is exact: the segment's exact clearance in the true grid
//!   ([`ClearanceMap::segment_clearance_m`](crate::ClearanceMap::segment_clearance_m)) is compared
//!   with the radius;
//! - against a moving obstacle it is exact too: the step is split at the obstacle's bounce times,
//!   and within each piece both move linearly, so the robot's centre relative to the obstacle's
//!   centre moves along a straight segment; the exact distance from that relative segment to the
//!   obstacle's shape (placed at the origin; shapes translate, never rotate) is the minimum
//!   distance over the piece. No sub-stepping, so nothing can tunnel.
//!   (An obstacle that bounces more than [`MAX_PIECES`] times in one step is instead treated
//!   conservatively as occupying its whole segment at once.)
//!
//! Contact times are found by bisection on the prefix of the piece (the prefix's distance is
//! non-increasing in its length), to `2^-BISECTION_STEPS` of the step. Contact means distance <
//! radius: touching is not a collision.

use crate::geometry::{Point2, Rect, point_segment_distance};
use crate::grid::{Cell, OccupancyGrid};
use crate::sim::outcome::CollisionWith;
use crate::sim::world::{MovingObstacle, World};

/// Bounce pieces per obstacle per step beyond which the conservative test is used.
pub(crate) const MAX_PIECES: usize = 256;
const BISECTION_STEPS: usize = 48;

fn lerp(a: Point2, b: Point2, s: f64) -> Point2 {
    Point2::new(a.x + (b.x - a.x) * s, a.y + (b.y - a.y) * s)
}

fn sub(a: Point2, b: Point2) -> Point2 {
    Point2::new(a.x - b.x, a.y - b.y)
}

/// Smallest `s` in `[0, 1]` (to bisection precision) with `prefix_distance(s) < radius`, given
/// that `prefix_distance(1) < radius`. `prefix_distance` must be non-increasing.
fn first_contact(radius: f64, prefix_distance: impl Fn(f64) -> f64) -> f64 {
    if prefix_distance(0.0) < radius {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    for _ in 0..BISECTION_STEPS {
        let mid = 0.5 * (lo + hi);
        if prefix_distance(mid) < radius {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

/// The static part of a step: the exact clearance of the centre's segment, and the first contact
/// (fraction of the step, what was hit) if the disc overlaps the true grid.
pub(crate) struct StaticSweep {
    pub clearance_m: f64,
    pub contact: Option<(f64, CollisionWith)>,
}

pub(crate) fn static_sweep(world: &World, a: Point2, b: Point2, radius: f64) -> StaticSweep {
    let cl = world.truth_clearance();
    let clearance_m = cl.segment_clearance_m(a, b);
    if clearance_m >= radius {
        return StaticSweep {
            clearance_m,
            contact: None,
        };
    }
    let s = first_contact(radius, |s| cl.segment_clearance_m(a, lerp(a, b, s)));
    let with = nearest_static(world.truth(), a, lerp(a, b, s), radius);
    StaticSweep {
        clearance_m,
        contact: Some((s, with)),
    }
}

/// What the segment `a`-`b` is nearest to among the blocked squares within `search_m` of it and
/// the map's outside (ties: the cell first in row-major order, cells before the outside).
pub(crate) fn nearest_static(
    truth: &OccupancyGrid,
    a: Point2,
    b: Point2,
    search_m: f64,
) -> CollisionWith {
    let bounds = truth.bounds();
    let edge = |p: Point2| {
        (p.x - bounds.min.x)
            .min(bounds.max.x - p.x)
            .min(p.y - bounds.min.y)
            .min(bounds.max.y - p.y)
            .max(0.0)
    };
    // Inside the convex map the distance to the outside is concave along the segment: the
    // minimum is at an end.
    let outside_m = edge(a).min(edge(b));
    let mut best: Option<(f64, Cell)> = None;
    for_blocked_cells_near(truth, a, b, search_m, |cell, rect| {
        let d = rect.distance_to_segment(a, b);
        if best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, cell));
        }
    });
    match best {
        Some((d, cell)) if d <= outside_m => CollisionWith::Static { cell },
        _ => CollisionWith::OutsideMap,
    }
}

/// Calls `visit` for every blocked cell of `truth` whose square meets the bounding box of the
/// segment `a`-`b` grown by `margin_m`, in row-major order (and those one cell further: a square
/// exactly on the box's edge must not be lost to rounding in the cell index).
pub(crate) fn for_blocked_cells_near(
    truth: &OccupancyGrid,
    a: Point2,
    b: Point2,
    margin_m: f64,
    mut visit: impl FnMut(Cell, Rect),
) {
    let r = truth.resolution_m();
    let o = truth.origin();
    let (w, h) = (truth.width(), truth.height());
    let lo_x = ((a.x.min(b.x) - margin_m - o.x) / r).floor() - 1.0;
    let hi_x = ((a.x.max(b.x) + margin_m - o.x) / r).floor() + 1.0;
    let lo_y = ((a.y.min(b.y) - margin_m - o.y) / r).floor() - 1.0;
    let hi_y = ((a.y.max(b.y) + margin_m - o.y) / r).floor() + 1.0;
    if !(lo_x.is_finite() && hi_x.is_finite() && lo_y.is_finite() && hi_y.is_finite()) {
        return;
    }
    if hi_x < 0.0 || hi_y < 0.0 || lo_x >= w as f64 || lo_y >= h as f64 {
        return;
    }
    let clamp = |v: f64, n: usize| v.clamp(0.0, n as f64 - 1.0) as usize;
    let (x0, x1, y0, y1) = (
        clamp(lo_x, w),
        clamp(hi_x, w),
        clamp(lo_y, h),
        clamp(hi_y, h),
    );
    for y in y0..=y1 {
        for x in x0..=x1 {
            let cell = Cell::new(x, y);
            if truth.is_blocked(cell) {
                visit(cell, truth.cell_rect(cell));
            }
        }
    }
}

/// True when the centre's segment `a`-`b` passes through a blocked square or leaves the map: an
/// independent check (plain segment/square intersection on the grid) that the swept test did not
/// let the robot through a wall.
pub(crate) fn centre_crosses_wall(truth: &OccupancyGrid, a: Point2, b: Point2) -> bool {
    let bounds = truth.bounds();
    let inside = |p: Point2| {
        p.x >= bounds.min.x && p.x <= bounds.max.x && p.y >= bounds.min.y && p.y <= bounds.max.y
    };
    if !(inside(a) && inside(b)) {
        return true;
    }
    let mut hit = false;
    for_blocked_cells_near(truth, a, b, 0.0, |_, rect| {
        if !hit && rect.intersects_segment(a, b) {
            hit = true;
        }
    });
    hit
}

/// The moving part of a step over `[t0_s, t1_s]` while the robot's centre goes `a` -> `b`.
pub(crate) struct MovingSweep {
    /// Minimum over the step and over obstacles of the distance from the robot's centre to the
    /// obstacle's surface (m); `None` without obstacles.
    pub min_distance_m: Option<f64>,
    /// First contact: (fraction of the step, obstacle index).
    pub contact: Option<(f64, usize)>,
}

/// One linear piece of relative motion: fractions of the step and the relative centre (robot
/// minus obstacle) at both ends.
struct Piece {
    s0: f64,
    s1: f64,
    q0: Point2,
    q1: Point2,
}

fn pieces(
    o: &MovingObstacle,
    a: Point2,
    b: Point2,
    t0_s: f64,
    t1_s: f64,
    scratch: &mut Vec<f64>,
) -> Option<Vec<Piece>> {
    if !o.bounce_times_between(t0_s, t1_s, MAX_PIECES, scratch) {
        return None;
    }
    let span = t1_s - t0_s;
    let mut cuts = Vec::with_capacity(scratch.len() + 2);
    cuts.push((0.0, t0_s));
    for &t in scratch.iter() {
        cuts.push(((t - t0_s) / span, t));
    }
    cuts.push((1.0, t1_s));
    Some(
        cuts.windows(2)
            .map(|w| {
                let ((s0, ta), (s1, tb)) = (w[0], w[1]);
                Piece {
                    s0,
                    s1,
                    q0: sub(lerp(a, b, s0), o.position_at(ta)),
                    q1: sub(lerp(a, b, s1), o.position_at(tb)),
                }
            })
            .collect(),
    )
}

/// Distance between two closed segments.
fn segment_segment_distance(p0: Point2, p1: Point2, q0: Point2, q1: Point2) -> f64 {
    let cross =
        |o: Point2, a: Point2, b: Point2| (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    let (d1, d2) = (cross(q0, q1, p0), cross(q0, q1, p1));
    let (d3, d4) = (cross(p0, p1, q0), cross(p0, p1, q1));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return 0.0;
    }
    point_segment_distance(p0, q0, q1)
        .min(point_segment_distance(p1, q0, q1))
        .min(point_segment_distance(q0, p0, p1))
        .min(point_segment_distance(q1, p0, p1))
}

pub(crate) fn moving_sweep(
    world: &World,
    a: Point2,
    b: Point2,
    t0_s: f64,
    t1_s: f64,
    radius: f64,
) -> MovingSweep {
    let origin = Point2::new(0.0, 0.0);
    let mut min_distance_m: Option<f64> = None;
    let mut contact: Option<(f64, usize)> = None;
    let mut scratch = Vec::new();
    for (index, o) in world.moving().iter().enumerate() {
        let mut obstacle_min = f64::INFINITY;
        let mut obstacle_contact = None;
        match pieces(o, a, b, t0_s, t1_s, &mut scratch) {
            Some(ps) => {
                for p in ps {
                    let d = o.shape.distance_to_segment_m(origin, p.q0, p.q1);
                    obstacle_min = obstacle_min.min(d);
                    if d < radius && obstacle_contact.is_none() {
                        let s = first_contact(radius, |s| {
                            o.shape
                                .distance_to_segment_m(origin, p.q0, lerp(p.q0, p.q1, s))
                        });
                        obstacle_contact = Some(p.s0 + s * (p.s1 - p.s0));
                    }
                }
            }
            None => {
                // Conservative: the obstacle anywhere on its segment during the whole step.
                let d = (segment_segment_distance(a, b, o.from, o.to)
                    - o.shape.bounding_radius_m())
                .max(0.0);
                obstacle_min = d;
                if d < radius {
                    obstacle_contact = Some(0.0);
                }
            }
        }
        min_distance_m = Some(min_distance_m.map_or(obstacle_min, |m: f64| m.min(obstacle_min)));
        if let Some(s) = obstacle_contact
            && contact.is_none_or(|(cs, _)| s < cs)
        {
            contact = Some((s, index));
        }
    }
    MovingSweep {
        min_distance_m,
        contact,
    }
}

/// Distance from `p` to the nearest moving obstacle's surface at `t_s` and that obstacle's
/// index; `None` without obstacles.
pub(crate) fn nearest_moving_at(world: &World, p: Point2, t_s: f64) -> Option<(f64, usize)> {
    world
        .moving()
        .iter()
        .enumerate()
        .map(|(i, o)| (o.shape.distance_to_point_m(o.position_at(t_s), p), i))
        .fold(None, |best: Option<(f64, usize)>, (d, i)| match best {
            Some((bd, _)) if bd <= d => best,
            _ => Some((d, i)),
        })
}

/// Smallest fraction `s` in `[0, 1]` at which the point `a + s (b - a)` is within `tol_m` of
/// `goal` (checked on the computed point, so an arrival is never reported from rounding), or
/// `None`.
pub(crate) fn goal_crossing(a: Point2, b: Point2, goal: Point2, tol_m: f64) -> Option<f64> {
    let within = |s: f64| lerp(a, b, s).distance(goal) <= tol_m;
    if within(0.0) {
        return Some(0.0);
    }
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let (wx, wy) = (a.x - goal.x, a.y - goal.y);
    let qa = dx * dx + dy * dy;
    if qa == 0.0 {
        return None;
    }
    let qb = 2.0 * (wx * dx + wy * dy);
    let qc = wx * wx + wy * wy - tol_m * tol_m;
    let disc = qb * qb - 4.0 * qa * qc;
    if disc < 0.0 {
        return within(1.0).then_some(1.0);
    }
    let s = (-qb - disc.sqrt()) / (2.0 * qa);
    if !(0.0..=1.0).contains(&s) {
        return within(1.0).then_some(1.0);
    }
    // Rounding may put the root a hair outside the circle: step inwards a little.
    [s, (s + 1e-12).min(1.0), (s + 1e-9).min(1.0), 1.0]
        .into_iter()
        .find(|&s| within(s))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn goal_crossing_times() {
        let g = Point2::new(1.0, 0.0);
        let s = goal_crossing(Point2::new(0.0, 0.0), Point2::new(2.0, 0.0), g, 0.5).unwrap();
        assert!((s - 0.25).abs() < 1e-9);
        assert_eq!(
            goal_crossing(Point2::new(0.0, 1.0), Point2::new(2.0, 1.0), g, 0.5),
            None
        );
        assert_eq!(
            goal_crossing(Point2::new(0.0, 0.0), Point2::new(0.4, 0.0), g, 0.5),
            None
        );
        // Degenerate step inside the circle.
        assert_eq!(goal_crossing(g, g, g, 0.5), Some(0.0));
    }

    #[test]
    fn segment_distances() {
        let d = segment_segment_distance(
            Point2::new(0.0, 0.0),
            Point2::new(2.0, 2.0),
            Point2::new(0.0, 2.0),
            Point2::new(2.0, 0.0),
        );
        assert_eq!(d, 0.0);
        let d = segment_segment_distance(
            Point2::new(0.0, 0.0),
            Point2::new(2.0, 0.0),
            Point2::new(1.0, 1.0),
            Point2::new(1.0, 3.0),
        );
        assert!((d - 1.0).abs() < 1e-12);
    }
}
