//! Planar geometry in the world frame (metres, radians, REP-103: x forward, y left, yaw CCW).

use serde::{Deserialize, Serialize};

/// A point in the plane, in metres.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Point2 {
    /// x coordinate (m).
    pub x: f64,
    /// y coordinate (m).
    pub y: f64,
}

impl Point2 {
    /// A point from its coordinates in metres.
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }

    /// Euclidean distance to `other` (m).
    pub fn distance(self, other: Point2) -> f64 {
        (self.x - other.x).hypot(self.y - other.y)
    }

    /// True when both coordinates are finite.
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}

/// A pose: position (m) and heading `yaw` (rad, counter-clockwise from +x).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose2 {
    /// x coordinate (m).
    pub x: f64,
    /// y coordinate (m).
    pub y: f64,
    /// Heading (rad), counter-clockwise from +x.
    pub yaw: f64,
}

impl Pose2 {
    /// A pose from position (m) and heading (rad).
    pub const fn new(x: f64, y: f64, yaw: f64) -> Self {
        Self { x, y, yaw }
    }

    /// The position part of the pose.
    pub fn position(self) -> Point2 {
        Point2::new(self.x, self.y)
    }
}

/// Wraps an angle to `(-π, π]`.
pub fn wrap_angle(angle_rad: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let mut a = angle_rad.rem_euclid(TAU);
    if a > PI {
        a -= TAU;
    }
    a
}

/// Distance from point `p` to the closed segment `a`-`b` (m).
pub fn point_segment_distance(p: Point2, a: Point2, b: Point2) -> f64 {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let len2 = dx * dx + dy * dy;
    if len2 == 0.0 {
        return p.distance(a);
    }
    let t = (((p.x - a.x) * dx + (p.y - a.y) * dy) / len2).clamp(0.0, 1.0);
    p.distance(Point2::new(a.x + t * dx, a.y + t * dy))
}

/// `sqrt(x² + y²)` without `hypot`'s overflow care (slow in libm; the planners' values are
/// small): the local planner's hot path.
#[inline]
pub(crate) fn norm(x: f64, y: f64) -> f64 {
    (x * x + y * y).sqrt()
}

/// `min` without NaN handling: one instruction, where `f64::min` adds a NaN test to a latency
/// chain of the hot path, which never sees NaN (inputs are validated). The same value as
/// `f64::min` for numbers (up to the sign of a zero result).
#[inline(always)]
pub(crate) fn fmin(a: f64, b: f64) -> f64 {
    if a < b { a } else { b }
}

/// `max` without NaN handling (see [`fmin`]).
#[inline(always)]
pub(crate) fn fmax(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}

/// An axis-aligned closed rectangle `[min.x, max.x] x [min.y, max.y]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Lower-left corner.
    pub min: Point2,
    /// Upper-right corner.
    pub max: Point2,
}

impl Rect {
    /// Distance from `p` to the rectangle (0 inside or on its boundary).
    pub fn distance_to_point(&self, p: Point2) -> f64 {
        let dx = (self.min.x - p.x).max(0.0).max(p.x - self.max.x);
        let dy = (self.min.y - p.y).max(0.0).max(p.y - self.max.y);
        dx.hypot(dy)
    }

    /// True when the closed segment `a`-`b` meets the closed rectangle.
    pub fn intersects_segment(&self, a: Point2, b: Point2) -> bool {
        // Liang-Barsky clipping of the parameter interval [0, 1].
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let mut t0 = 0.0_f64;
        let mut t1 = 1.0_f64;
        for (p, q) in [
            (-dx, a.x - self.min.x),
            (dx, self.max.x - a.x),
            (-dy, a.y - self.min.y),
            (dy, self.max.y - a.y),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return false;
                }
            } else {
                let t = q / p;
                if p < 0.0 {
                    t0 = t0.max(t);
                } else {
                    t1 = t1.min(t);
                }
                if t0 > t1 {
                    return false;
                }
            }
        }
        true
    }

    /// Distance between the closed segment `a`-`b` and the rectangle (0 when they meet).
    pub fn distance_to_segment(&self, a: Point2, b: Point2) -> f64 {
        if self.intersects_segment(a, b) {
            return 0.0;
        }
        // Disjoint convex sets: the minimum is attained between a segment endpoint and the
        // rectangle, or between a rectangle corner and the segment.
        let corners = [
            self.min,
            Point2::new(self.max.x, self.min.y),
            self.max,
            Point2::new(self.min.x, self.max.y),
        ];
        let mut best = self.distance_to_point(a).min(self.distance_to_point(b));
        for c in corners {
            best = best.min(point_segment_distance(c, a, b));
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_angle_stays_in_range() {
        use std::f64::consts::PI;
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(0.5) - 0.5).abs() < 1e-12);
        assert!((wrap_angle(-0.5 - 2.0 * PI) + 0.5).abs() < 1e-12);
    }

    #[test]
    fn segment_to_rect_distance() {
        let r = Rect {
            min: Point2::new(0.0, 0.0),
            max: Point2::new(1.0, 1.0),
        };
        // Parallel segment above the square.
        let d = r.distance_to_segment(Point2::new(-1.0, 2.0), Point2::new(2.0, 2.0));
        assert!((d - 1.0).abs() < 1e-12);
        // Crossing segment.
        assert_eq!(
            r.distance_to_segment(Point2::new(-1.0, 0.5), Point2::new(2.0, 0.5)),
            0.0
        );
        // Diagonal segment passing the corner (1,1) at distance sqrt(2)/2.
        let d = r.distance_to_segment(Point2::new(2.0, 1.0), Point2::new(1.0, 2.0));
        assert!((d - 2f64.sqrt() / 2.0).abs() < 1e-12);
        // Degenerate segment.
        let d = r.distance_to_segment(Point2::new(3.0, 0.5), Point2::new(3.0, 0.5));
        assert!((d - 2.0).abs() < 1e-12);
    }
}
