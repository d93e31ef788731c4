//! The shape of a moving obstacle: an axis-aligned square (the paper's red cell-sized squares,
//! Fig. 10) or a disc, with exact distances to points, segments and grid squares.
//!
//! Every query has one home here, in two frames. The placed queries (`*_m(position, ..)`,
//! public) are the simulator's ground truth, through [`Rect`] and `hypot`. The centred queries
//! (`centred_*`, crate-private) take points already relative to the shape's centre and avoid
//! `hypot` (slow in libm): they are the local planner's hot path, which traces thousands of
//! trajectory steps per cycle. Both are exact; they agree to rounding, not bit for bit, so each
//! caller keeps the frame whose results it has always had.

use serde::{Deserialize, Serialize};

use crate::geometry::{Point2, Rect, fmax, fmin, norm, point_segment_distance};

/// The footprint of a moving obstacle, centred on its position. Squares stay axis-aligned
/// (obstacles translate, never rotate). Every distance below is the exact Euclidean distance
/// between closed sets (0 when they meet).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObstacleShape {
    /// An axis-aligned closed square of side `2 half_side_m`.
    Square {
        /// Half the side (m), finite and > 0. One grid cell: `resolution_m / 2`.
        half_side_m: f64,
    },
    /// A closed disc.
    Disc {
        /// Radius (m), finite and > 0.
        radius_m: f64,
    },
}

impl ObstacleShape {
    /// A square the size of one grid cell of side `resolution_m` (half side `resolution_m / 2`).
    pub fn cell_square(resolution_m: f64) -> Self {
        ObstacleShape::Square {
            half_side_m: 0.5 * resolution_m,
        }
    }

    /// Radius of the smallest disc around the centre that contains the shape (m).
    pub fn bounding_radius_m(&self) -> f64 {
        match *self {
            ObstacleShape::Square { half_side_m } => half_side_m * std::f64::consts::SQRT_2,
            ObstacleShape::Disc { radius_m } => radius_m,
        }
    }

    /// The square placed at `position`, or `None` for a disc.
    pub fn square_at(&self, position: Point2) -> Option<Rect> {
        match *self {
            ObstacleShape::Square { half_side_m: h } => Some(Rect {
                min: Point2::new(position.x - h, position.y - h),
                max: Point2::new(position.x + h, position.y + h),
            }),
            ObstacleShape::Disc { .. } => None,
        }
    }

    /// Exact distance (m) from point `p` to the shape placed at `position`.
    pub fn distance_to_point_m(&self, position: Point2, p: Point2) -> f64 {
        match *self {
            ObstacleShape::Square { half_side_m: h } => square(position, h).distance_to_point(p),
            ObstacleShape::Disc { radius_m } => (position.distance(p) - radius_m).max(0.0),
        }
    }

    /// Exact distance (m) from the closed segment `a`-`b` to the shape placed at `position`.
    pub fn distance_to_segment_m(&self, position: Point2, a: Point2, b: Point2) -> f64 {
        match *self {
            ObstacleShape::Square { half_side_m: h } => {
                square(position, h).distance_to_segment(a, b)
            }
            ObstacleShape::Disc { radius_m } => {
                (point_segment_distance(position, a, b) - radius_m).max(0.0)
            }
        }
    }

    /// Exact distance (m) between the region the shape sweeps while its centre moves along the
    /// segment `from`-`to` and the closed rectangle `rect` (e.g. an occupied grid square).
    ///
    /// For a square this is the distance from the centre's segment to `rect` grown by the half
    /// side (the Minkowski sum of two axis-aligned squares is an axis-aligned rectangle); for a
    /// disc, the segment's distance to `rect` minus the radius.
    pub fn swept_distance_to_rect_m(&self, from: Point2, to: Point2, rect: &Rect) -> f64 {
        match *self {
            ObstacleShape::Square { half_side_m: h } => {
                let grown = Rect {
                    min: Point2::new(rect.min.x - h, rect.min.y - h),
                    max: Point2::new(rect.max.x + h, rect.max.y + h),
                };
                grown.distance_to_segment(from, to)
            }
            ObstacleShape::Disc { radius_m } => {
                (rect.distance_to_segment(from, to) - radius_m).max(0.0)
            }
        }
    }

    /// Distance (m) from the shape centred at the origin to the point `p` (0 inside).
    #[inline]
    pub(crate) fn centred_distance_to_point_m(self, p: Point2) -> f64 {
        match self {
            ObstacleShape::Square { half_side_m: h } => {
                let dx = (p.x.abs() - h).max(0.0);
                let dy = (p.y.abs() - h).max(0.0);
                norm(dx, dy)
            }
            ObstacleShape::Disc { radius_m } => (norm(p.x, p.y) - radius_m).max(0.0),
        }
    }

    /// Distance (m) from the shape centred at the origin to the closed segment `a`-`b`.
    #[inline]
    pub(crate) fn centred_distance_to_segment_m(self, a: Point2, b: Point2) -> f64 {
        match self {
            ObstacleShape::Square { half_side_m: h } => square_segment_distance(h, a, b),
            ObstacleShape::Disc { radius_m } => (origin_segment_distance(a, b) - radius_m).max(0.0),
        }
    }

    /// True when the closed segment `a`-`b` comes closer than `threshold_m` to the shape centred
    /// at the origin (exact; a bounding-box gap test answers far segments first).
    #[inline(always)]
    pub(crate) fn centred_segment_within(self, a: Point2, b: Point2, threshold_m: f64) -> bool {
        let h = match self {
            ObstacleShape::Square { half_side_m } => half_side_m,
            ObstacleShape::Disc { radius_m } => radius_m,
        };
        // The segment's box versus the shape's box [-h, h]²: its gap bounds the distance below.
        // (`fmin` / `fmax`: inputs are validated, and `f64::min`'s NaN test cost the DWA's
        // moving-obstacle traces 2% of a benchmark cycle.)
        let gx = fmax(fmax(fmin(a.x, b.x) - h, -h - fmax(a.x, b.x)), 0.0);
        let gy = fmax(fmax(fmin(a.y, b.y) - h, -h - fmax(a.y, b.y)), 0.0);
        if gx * gx + gy * gy >= threshold_m * threshold_m {
            return false;
        }
        self.centred_segment_within_near(a, b, threshold_m)
    }

    /// [`Self::centred_segment_within`] past its box test: out of line, so that the box test,
    /// which answers most of a trace's steps, is inlined at the call without the spills of a
    /// call around it.
    #[inline(never)]
    fn centred_segment_within_near(self, a: Point2, b: Point2, threshold_m: f64) -> bool {
        if let ObstacleShape::Square { half_side_m: h } = self {
            // The square lies between its inscribed disc (radius h) and its circumscribed one
            // (h √2): the segment's distance d from the centre decides the test when
            // `d >= h √2 + threshold` (clear) or `d < h + threshold` (within), without the
            // eight-part exact distance (four corners, two ends and the crossing). d² needs
            // one division and no root; the slack is far above the rounding of either
            // computation (about 1e-16 of the coordinates), so where these decide, the exact
            // test decides the same.
            let slack =
                1e-9 + 1e-12 * (a.x.abs() + a.y.abs() + b.x.abs() + b.y.abs() + h + threshold_m);
            // An end within the threshold: the exact distance is the least of parts that
            // include each end's distance to the square, `norm` of the same two terms whose
            // squares are summed here (or 0 when they meet), so a sum below
            // `(threshold - slack)²` makes it say "within" too (the slack is far above the
            // rounding of the root and of the square). A trace's first contact mostly ends
            // inside the threshold, where its crossing of a corner's region left the disc
            // tests below undecided and the exact distance was taken (145 of 188 a cycle in
            // `samples_20x20 safenav approach`, with 4 exact tests that cleared).
            let end2 = |p: Point2| {
                let dx = fmax(p.x.abs() - h, 0.0);
                let dy = fmax(p.y.abs() - h, 0.0);
                dx * dx + dy * dy
            };
            let near = threshold_m - slack;
            if threshold_m > slack && (end2(b) < near * near || end2(a) < near * near) {
                return true;
            }
            let d2 = origin_segment_distance_squared(a, b);
            let outer = h * std::f64::consts::SQRT_2 + threshold_m + slack;
            if d2 >= outer * outer {
                return false;
            }
            let inner = h + threshold_m - slack;
            if threshold_m > slack && d2 < inner * inner {
                return true;
            }
        }
        self.centred_distance_to_segment_m(a, b) < threshold_m
    }

    /// Checks the size: `(field, reason)` when it is not finite and > 0.
    pub(crate) fn check(&self) -> Result<(), (&'static str, String)> {
        let (field, v) = match *self {
            ObstacleShape::Square { half_side_m } => ("shape.half_side_m", half_side_m),
            ObstacleShape::Disc { radius_m } => ("shape.radius_m", radius_m),
        };
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err((field, format!("must be a finite number > 0, got {v}")))
        }
    }
}

/// The point of the closed segment `a`-`b` nearest the origin.
#[inline]
fn origin_segment_nearest(a: Point2, b: Point2) -> (f64, f64) {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (-(a.x * dx + a.y * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a.x + t * dx, a.y + t * dy)
}

/// Distance from the origin to the closed segment `a`-`b`.
#[inline]
fn origin_segment_distance(a: Point2, b: Point2) -> f64 {
    let (x, y) = origin_segment_nearest(a, b);
    norm(x, y)
}

/// Squared distance from the origin to the closed segment `a`-`b`.
#[inline]
fn origin_segment_distance_squared(a: Point2, b: Point2) -> f64 {
    let (x, y) = origin_segment_nearest(a, b);
    x * x + y * y
}

/// Distance from the square `[-h, h]²` to the closed segment `a`-`b` (0 when they meet).
fn square_segment_distance(h: f64, a: Point2, b: Point2) -> f64 {
    let sq = Rect {
        min: Point2::new(-h, -h),
        max: Point2::new(h, h),
    };
    if sq.intersects_segment(a, b) {
        return 0.0;
    }
    // Disjoint convex sets: the minimum is between an endpoint and the square or between a
    // corner and the segment.
    let point = |p: Point2| norm(fmax(p.x.abs() - h, 0.0), fmax(p.y.abs() - h, 0.0));
    let mut best = fmin(point(a), point(b));
    for (cx, cy) in [(-h, -h), (h, -h), (h, h), (-h, h)] {
        let d = origin_segment_distance(
            Point2::new(a.x - cx, a.y - cy),
            Point2::new(b.x - cx, b.y - cy),
        );
        best = fmin(best, d);
    }
    best
}

fn square(c: Point2, h: f64) -> Rect {
    Rect {
        min: Point2::new(c.x - h, c.y - h),
        max: Point2::new(c.x + h, c.y + h),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_and_disc_distances() {
        let sq = ObstacleShape::Square { half_side_m: 0.5 };
        let c = Point2::new(1.0, 1.0);
        assert!((sq.distance_to_point_m(c, Point2::new(3.0, 1.0)) - 1.5).abs() < 1e-12);
        // Diagonal: corner (1.5, 1.5) to (2.5, 2.5).
        let d = sq.distance_to_point_m(c, Point2::new(2.5, 2.5));
        assert!((d - 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(sq.distance_to_point_m(c, Point2::new(1.2, 0.7)), 0.0);
        // A segment passing above the square at y = 2.
        let d = sq.distance_to_segment_m(c, Point2::new(-5.0, 2.0), Point2::new(5.0, 2.0));
        assert!((d - 0.5).abs() < 1e-12);

        let disc = ObstacleShape::Disc { radius_m: 0.5 };
        assert!((disc.distance_to_point_m(c, Point2::new(3.0, 1.0)) - 1.5).abs() < 1e-12);
        let d = disc.distance_to_point_m(c, Point2::new(2.0, 2.0));
        assert!((d - (2f64.sqrt() - 0.5)).abs() < 1e-12);
        let d = disc.distance_to_segment_m(c, Point2::new(-5.0, 2.0), Point2::new(5.0, 2.0));
        assert!((d - 0.5).abs() < 1e-12);
        assert_eq!(disc.distance_to_point_m(c, c), 0.0);
    }

    #[test]
    fn centred_queries_agree_with_placed_ones() {
        let c = Point2::new(1.3, -0.4);
        let rel = |p: Point2| Point2::new(p.x - c.x, p.y - c.y);
        for shape in [
            ObstacleShape::Square { half_side_m: 0.3 },
            ObstacleShape::Disc { radius_m: 0.25 },
        ] {
            for (a, b) in [
                (Point2::new(-2.0, 0.5), Point2::new(3.0, 0.6)),
                (Point2::new(1.2, -0.3), Point2::new(1.4, -0.5)),
                (Point2::new(2.0, 2.0), Point2::new(2.0, 2.0)),
                (Point2::new(0.0, -3.0), Point2::new(0.5, -1.0)),
            ] {
                let placed = shape.distance_to_segment_m(c, a, b);
                let centred = shape.centred_distance_to_segment_m(rel(a), rel(b));
                assert!((placed - centred).abs() < 1e-12, "{shape:?} {a:?}-{b:?}");
                let p = shape.distance_to_point_m(c, a);
                assert!((p - shape.centred_distance_to_point_m(rel(a))).abs() < 1e-12);
                for thr in [0.01, 0.5, 2.0] {
                    let within = shape.centred_segment_within(rel(a), rel(b), thr);
                    assert_eq!(within, centred < thr, "{shape:?} {a:?}-{b:?} {thr}");
                }
            }
        }
    }

    #[test]
    fn segment_within_agrees_with_the_exact_distance_near_the_corners() {
        // Short segments (trace steps) ending all around a square's threshold zone, the
        // corners' rounded parts included: every shortcut must answer as the exact distance.
        let sq = ObstacleShape::Square { half_side_m: 0.1 };
        let thr = 0.25;
        let mut disagree = 0;
        for i in 0..=120 {
            for j in 0..=120 {
                let b = Point2::new(-0.6 + 0.01 * i as f64, -0.6 + 0.01 * j as f64);
                for (dx, dy) in [(0.03, 0.0), (0.0, -0.03), (-0.021, 0.021), (0.3, 0.1)] {
                    let a = Point2::new(b.x - dx, b.y - dy);
                    for (p, q) in [(a, b), (b, a)] {
                        let exact = sq.centred_distance_to_segment_m(p, q) < thr;
                        disagree += usize::from(sq.centred_segment_within(p, q, thr) != exact);
                    }
                }
            }
        }
        assert_eq!(disagree, 0);
    }

    #[test]
    fn swept_distance_to_rect() {
        let cell = Rect {
            min: Point2::new(2.0, 0.0),
            max: Point2::new(3.0, 1.0),
        };
        let sq = ObstacleShape::Square { half_side_m: 0.25 };
        // Sweep along y = 2 from x = 0 to x = 5: 1 m above the cell, minus 0.25.
        let d = sq.swept_distance_to_rect_m(Point2::new(0.0, 2.0), Point2::new(5.0, 2.0), &cell);
        assert!((d - 0.75).abs() < 1e-12);
        // Sweep that stops short of the cell on its left: centre ends at x = 1.5.
        let d = sq.swept_distance_to_rect_m(Point2::new(0.0, 0.5), Point2::new(1.5, 0.5), &cell);
        assert!((d - 0.25).abs() < 1e-12);
        let disc = ObstacleShape::Disc { radius_m: 0.25 };
        let d = disc.swept_distance_to_rect_m(Point2::new(0.0, 2.0), Point2::new(5.0, 2.0), &cell);
        assert!((d - 0.75).abs() < 1e-12);
        // Diagonal approach to the corner (2, 1): a square gets closer than a disc.
        let (a, b) = (Point2::new(0.0, 3.0), Point2::new(1.0, 2.0));
        let ds = sq.swept_distance_to_rect_m(a, b, &cell);
        let dd = disc.swept_distance_to_rect_m(a, b, &cell);
        assert!((ds - (0.75f64.hypot(0.75))).abs() < 1e-12, "{ds}");
        assert!((dd - (2f64.sqrt() - 0.25)).abs() < 1e-12, "{dd}");
    }

    #[test]
    fn rejects_bad_sizes() {
        assert!(ObstacleShape::Square { half_side_m: 0.0 }.check().is_err());
        assert!(ObstacleShape::Disc { radius_m: f64::NAN }.check().is_err());
        assert_eq!(
            ObstacleShape::Disc { radius_m: -1.0 }
                .check()
                .unwrap_err()
                .0,
            "shape.radius_m"
        );
        assert!(ObstacleShape::cell_square(0.2).check().is_ok());
    }
}
