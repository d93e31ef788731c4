//! Exact clearance: the Euclidean distance from every cell centre to the nearest occupied square.
//!
//! An occupied (or unknown) cell is the closed square of side `r`; the outside of the map is
//! occupied too. The transform is exact, not the usual centre-to-centre approximation: a free cell
//! beside a wall has clearance `r / 2`.
//!
//! Method: a separable, linear-time transform (Felzenszwalb & Huttenlocher's lower envelope of
//! parabolas) on a lattice of half-cell steps. From a cell centre, the nearest point of an
//! occupied square has both coordinates on that lattice (each axis clamps an odd half-cell
//! coordinate into an interval with even ends), so minimising over lattice points that belong to
//! occupied squares is exact. Pass 1 finds, per column, the vertical distance to the nearest
//! occupied square; pass 2 takes, per row, the lower envelope over the square edges (even lattice
//! points) and the cell's own column. O(width x height) time, O(width + height) scratch.

use crate::geometry::{Point2, Rect, point_segment_distance};
use crate::grid::{Cell, CellState, OccupancyGrid};

mod incremental;
mod transform;

pub(crate) use transform::distance_transform;

/// Clearance in metres for every cell, plus the blocked mask it was computed from, so that exact
/// distances from arbitrary points and segments can be answered too.
#[derive(Debug, Clone, PartialEq)]
pub struct ClearanceMap {
    width: usize,
    height: usize,
    resolution_m: f64,
    origin: Point2,
    blocked: Vec<bool>,
    clearance_m: Vec<f64>,
}

impl ClearanceMap {
    /// The clearance of `grid`, with unknown cells counted as occupied.
    pub fn new(grid: &OccupancyGrid) -> Self {
        let blocked: Vec<bool> = grid.cells().iter().map(|&c| c != CellState::Free).collect();
        let mut clearance_m = vec![0.0; blocked.len()];
        distance_transform(
            grid.width(),
            grid.height(),
            &blocked,
            0.5 * grid.resolution_m(),
            &mut clearance_m,
        );
        Self {
            width: grid.width(),
            height: grid.height(),
            resolution_m: grid.resolution_m(),
            origin: grid.origin(),
            blocked,
            clearance_m,
        }
    }

    /// Width in cells.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in cells.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Side of one cell (m).
    pub fn resolution_m(&self) -> f64 {
        self.resolution_m
    }

    /// Row-major clearances (m), row 0 at the bottom; 0 for blocked cells, at least half a cell
    /// for free ones (the DWA's exact query reads "blocked" from the value).
    pub fn values_m(&self) -> &[f64] {
        &self.clearance_m
    }

    /// Row-major blocked mask (occupied or unknown) the clearance was computed from.
    pub fn blocked(&self) -> &[bool] {
        &self.blocked
    }

    /// Clearance of the centre of `cell` (m); 0 outside the map.
    pub fn at(&self, cell: Cell) -> f64 {
        if cell.x < self.width && cell.y < self.height {
            self.clearance_m[cell.y * self.width + cell.x]
        } else {
            0.0
        }
    }

    fn cell_of(&self, p: Point2) -> Option<(usize, usize)> {
        let fx = ((p.x - self.origin.x) / self.resolution_m).floor();
        let fy = ((p.y - self.origin.y) / self.resolution_m).floor();
        if fx >= 0.0 && fy >= 0.0 && fx < self.width as f64 && fy < self.height as f64 {
            Some((fx as usize, fy as usize))
        } else {
            None
        }
    }

    fn centre(&self, x: usize, y: usize) -> Point2 {
        Point2::new(
            self.origin.x + (x as f64 + 0.5) * self.resolution_m,
            self.origin.y + (y as f64 + 0.5) * self.resolution_m,
        )
    }

    fn map_rect(&self) -> Rect {
        Rect {
            min: self.origin,
            max: Point2::new(
                self.origin.x + self.width as f64 * self.resolution_m,
                self.origin.y + self.height as f64 * self.resolution_m,
            ),
        }
    }

    /// Distance from `p` to the outside of the map (0 outside).
    fn boundary_distance(&self, p: Point2) -> f64 {
        let b = self.map_rect();
        let d = (p.x - b.min.x)
            .min(b.max.x - p.x)
            .min(p.y - b.min.y)
            .min(b.max.y - p.y);
        d.max(0.0)
    }

    /// Minimum over blocked squares in the cell box around `[lo, hi]` (world) of `dist(square)`.
    fn min_over_blocked_in_box(
        &self,
        lo: Point2,
        hi: Point2,
        mut best: f64,
        dist: impl Fn(&Rect) -> f64,
    ) -> f64 {
        let r = self.resolution_m;
        let to_col = |v: f64| ((v - self.origin.x) / r).floor();
        let to_row = |v: f64| ((v - self.origin.y) / r).floor();
        let x0 = to_col(lo.x).max(0.0) as usize;
        let y0 = to_row(lo.y).max(0.0) as usize;
        let x1 = (to_col(hi.x).min(self.width as f64 - 1.0)).max(0.0) as usize;
        let y1 = (to_row(hi.y).min(self.height as f64 - 1.0)).max(0.0) as usize;
        for y in y0..=y1 {
            let row = &self.blocked[y * self.width..(y + 1) * self.width];
            for (x, _) in row
                .iter()
                .enumerate()
                .take(x1 + 1)
                .skip(x0)
                .filter(|(_, b)| **b)
            {
                let min = Point2::new(self.origin.x + x as f64 * r, self.origin.y + y as f64 * r);
                let sq = Rect {
                    min,
                    max: Point2::new(min.x + r, min.y + r),
                };
                best = best.min(dist(&sq));
            }
        }
        best
    }

    /// Exact distance (m) from a point to the nearest occupied square or the map's outside.
    /// 0 when `p` is inside an occupied square, outside the map, or not finite.
    pub fn point_clearance_m(&self, p: Point2) -> f64 {
        let Some((x, y)) = self.cell_of(p) else {
            return 0.0;
        };
        if self.blocked[y * self.width + x] {
            return 0.0;
        }
        // Clearance is 1-Lipschitz: the centre's value bounds the point's from above.
        let upper = self.clearance_m[y * self.width + x] + p.distance(self.centre(x, y));
        let best = upper.min(self.boundary_distance(p));
        let lo = Point2::new(p.x - best, p.y - best);
        let hi = Point2::new(p.x + best, p.y + best);
        self.min_over_blocked_in_box(lo, hi, best, |sq| sq.distance_to_point(p))
    }

    /// Exact distance (m) from the closed segment `a`-`b` to the nearest occupied square or the
    /// map's outside: the minimum over the whole continuous segment, not only its ends.
    pub fn segment_clearance_m(&self, a: Point2, b: Point2) -> f64 {
        self.segment_clearance_within_m(a, b, f64::INFINITY)
    }

    /// `min(segment_clearance_m(a, b), cap_m)`, the same bits, searching only the squares
    /// within `cap_m` of the segment: for a caller that compares the clearance with a
    /// threshold (a radius, a safety distance) the search of a leg through open space shrinks
    /// from its whole clearance to the threshold. (Every square nearer than the cap is still
    /// searched, with the same arithmetic, so below the cap the value is the exact one; at or
    /// above it, nothing nearer is found and the cap is returned.) `cap_m <= 0` gives `cap_m`;
    /// 0 for non-finite ends.
    pub fn segment_clearance_within_m(&self, a: Point2, b: Point2, cap_m: f64) -> f64 {
        if !(a.is_finite() && b.is_finite()) {
            return 0.0;
        }
        if cap_m <= 0.0 {
            return cap_m; // the clearance is >= 0
        }
        // Inside the convex map rectangle the distance to the outside is concave along the
        // segment, so its minimum is at an end.
        let mut best = self.boundary_distance(a).min(self.boundary_distance(b));
        if best <= 0.0 {
            return 0.0;
        }
        // (`min` keeps `best` for a NaN cap: no cap.)
        best = best.min(cap_m);
        let len = a.distance(b);
        let pieces = ((len / self.resolution_m).ceil() as usize).max(1);
        let at = |t: f64| Point2::new(a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t);
        // Upper bound from every piece's midpoint cell, then exact search only where a piece's
        // lower bound (Lipschitz) can still beat it. Two passes; the first keeps the first
        // `KEPT` pieces on the stack for the second, which recomputes only the rest: the query
        // allocates nothing (planners call it on their hot path), and a leg of up to `KEPT`
        // cells computes each piece once.
        const KEPT: usize = 64;
        let mut kept = [(Point2::default(), Point2::default(), 0.0f64); KEPT];
        let piece = |i: usize| {
            let (p0, p1) = (
                at(i as f64 / pieces as f64),
                at((i + 1) as f64 / pieces as f64),
            );
            let mid = at((i as f64 + 0.5) / pieces as f64);
            let (x, y) = self.cell_of(mid)?;
            let c = self.centre(x, y);
            let centre_clear = self.clearance_m[y * self.width + x];
            let upper = centre_clear + point_segment_distance(c, p0, p1);
            let far = c.distance(p0).max(c.distance(p1));
            Some((p0, p1, centre_clear - far, upper))
        };
        for i in 0..pieces {
            let Some((p0, p1, lb, upper)) = piece(i) else {
                return 0.0;
            };
            if let Some(k) = kept.get_mut(i) {
                *k = (p0, p1, lb);
            }
            best = best.min(upper);
        }
        for i in 0..pieces {
            let (p0, p1, lb) = match kept.get(i) {
                Some(&k) => k,
                None => match piece(i) {
                    Some((p0, p1, lb, _)) => (p0, p1, lb),
                    None => return 0.0,
                },
            };
            if lb >= best {
                continue;
            }
            let lo = Point2::new(p0.x.min(p1.x) - best, p0.y.min(p1.y) - best);
            let hi = Point2::new(p0.x.max(p1.x) + best, p0.y.max(p1.y) + best);
            best = self.min_over_blocked_in_box(lo, hi, best, |sq| sq.distance_to_segment(p0, p1));
            if best <= 0.0 {
                return 0.0;
            }
        }
        best
    }

    /// Exact minimum clearance (m) over a polyline; the point clearance for a single point, and
    /// 0 for an empty polyline.
    pub fn polyline_clearance_m(&self, points: &[Point2]) -> f64 {
        match points {
            [] => 0.0,
            [p] => self.point_clearance_m(*p),
            _ => points
                .windows(2)
                .map(|w| self.segment_clearance_m(w[0], w[1]))
                .fold(f64::INFINITY, f64::min),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Point2;

    fn grid(rows: &[&str]) -> OccupancyGrid {
        let h = rows.len();
        let w = rows[0].len();
        let mut g = OccupancyGrid::new(w, h, 1.0, Point2::default()).unwrap();
        for (i, row) in rows.iter().enumerate() {
            for (x, ch) in row.chars().enumerate() {
                if ch == '#' {
                    g.set(Cell::new(x, h - 1 - i), CellState::Occupied).unwrap();
                }
            }
        }
        g
    }

    #[test]
    fn free_cell_beside_wall_has_half_cell_clearance() {
        let g = grid(&["....", "....", "#...", "...."]);
        let c = ClearanceMap::new(&g);
        // (1, 1) is right of the occupied cell (0, 1).
        assert!((c.at(Cell::new(1, 1)) - 0.5).abs() < 1e-12);
        assert_eq!(c.at(Cell::new(0, 1)), 0.0);
        // Border cells: half a cell to the outside.
        assert!((c.at(Cell::new(3, 3)) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn diagonal_distance_is_to_the_corner() {
        let g = grid(&[
            ".......", ".......", ".......", "...#...", ".......", ".......", ".......",
        ]);
        let c = ClearanceMap::new(&g);
        // (5, 5) centre (5.5, 5.5); square (3, 3) spans [3, 4]^2: corner (4, 4) at 1.5 * sqrt 2,
        // but the map border is only 1.5 away.
        assert!((c.at(Cell::new(5, 5)) - 1.5).abs() < 1e-12);
        // (4, 4): corner at distance sqrt(0.5).
        assert!((c.at(Cell::new(4, 4)) - 0.5f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn point_and_segment_clearance() {
        let g = grid(&["........", "........", "...##...", "........", "........"]);
        let c = ClearanceMap::new(&g);
        // Block spans x [3, 5], y [2, 3].
        let p = Point2::new(4.0, 4.0);
        assert!((c.point_clearance_m(p) - 1.0).abs() < 1e-12);
        // Horizontal segment at y = 1.5 passing under the block: 0.5 from it, 1.5 from the border.
        let d = c.segment_clearance_m(Point2::new(1.5, 1.5), Point2::new(6.5, 1.5));
        assert!((d - 0.5).abs() < 1e-12, "{d}");
        // A segment through the block has zero clearance.
        assert_eq!(
            c.segment_clearance_m(Point2::new(1.5, 2.5), Point2::new(6.5, 2.5)),
            0.0
        );
        // Outside the map.
        assert_eq!(c.point_clearance_m(Point2::new(-1.0, 1.0)), 0.0);
    }

    proptest::proptest! {
        /// The capped segment clearance is the uncapped one capped, bit for bit, on random
        /// maps, segments and caps (below, at and above the clearance).
        #[test]
        fn capped_segment_clearance_is_the_capped_value(
            cells in proptest::collection::vec(proptest::bool::weighted(0.15), 30 * 20),
            ends in proptest::collection::vec((0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0), 12),
            caps in proptest::collection::vec(0.0f64..2.0, 4),
        ) {
            let mut g = OccupancyGrid::new(30, 20, 0.15, Point2::new(-1.0, 2.0)).unwrap();
            for (i, &b) in cells.iter().enumerate() {
                if b {
                    g.set(Cell::new(i % 30, i / 30), CellState::Occupied).unwrap();
                }
            }
            let c = ClearanceMap::new(&g);
            let at = |fx: f64, fy: f64| Point2::new(-1.2 + 4.9 * fx, 1.8 + 3.4 * fy);
            for &(ax, ay, bx, by) in &ends {
                let (a, b) = (at(ax, ay), at(bx, by));
                let full = c.segment_clearance_m(a, b);
                let mut tried = caps.clone();
                tried.extend([full, full * 0.5, full + 1e-9, f64::INFINITY, -0.5]);
                for cap in tried {
                    let got = c.segment_clearance_within_m(a, b, cap);
                    proptest::prop_assert_eq!(got.to_bits(), full.min(cap).to_bits(),
                        "{:?} {:?} cap {}: {} vs {}", a, b, cap, got, full);
                }
            }
        }
    }
}
