//! The shape of a moving obstacle: an axis-aligned square (the paper's red cell-sized squares,
//! Fig. 10) or a disc, with exact distances to points, segments and grid squares.

use serde::{Deserialize, Serialize};

use crate::geometry::{Point2, Rect, point_segment_distance};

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
