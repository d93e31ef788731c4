//! Whether a short segment keeps a clearance, answered from the column profile: the chord test
//! of the DWA's static trace (`evaluate/chord.rs`), which clears several steps of a path at once
//! where it runs just clear of its threshold. A child of [`super`] for the profile's fields.

use super::StaticQuery;
use crate::geometry::{Point2, Rect};
use crate::local::dwa::{fmax, fmin};

impl StaticQuery<'_> {
    /// Whether every blocked square and the map's outside are at least `need` (m) from the
    /// segment `a`-`b`, which may span at most a cell along each axis; `false` wherever that is
    /// not shown (a longer segment, one reaching past the profile's window, NaN).
    ///
    /// Only the squares a column's profile names can be nearest in that column (the nearest
    /// blocked square at or below the segment's lower row and at or above its upper row; the
    /// segment spans at most two rows, so every blocked square of the column in its rows is one
    /// of them), and only columns within `need` of the segment can be within `need`. The test
    /// compares squared distances, to rounding (about 1e-16 of the coordinates): the caller's
    /// `need` carries the slack that makes "at least `need`" hold for the exact distance too.
    pub(crate) fn chord_clear(&self, a: Point2, b: Point2, need: f64) -> bool {
        let g = &self.g;
        let p0 = Point2::new(a.x - g.origin.x, a.y - g.origin.y);
        let p1 = Point2::new(b.x - g.origin.x, b.y - g.origin.y);
        let lo = Point2::new(fmin(p0.x, p1.x), fmin(p0.y, p1.y));
        let hi = Point2::new(fmax(p0.x, p1.x), fmax(p0.y, p1.y));
        // (NaN fails each of these.)
        if !(need > 0.0 && hi.x - lo.x <= g.r && hi.y - lo.y <= g.r) {
            return false;
        }
        // The distance to the map's outside is concave along the segment: its ends decide.
        // Both then lie inside the map, so truncation below is floor.
        let edge = fmin(g.boundary(p0.x, p0.y), g.boundary(p1.x, p1.y));
        if edge.is_nan() || edge < need {
            return false;
        }
        let Some(span) = self.profile_span(lo, hi, need) else {
            return false;
        };
        let need2 = need * need;
        let mut left = span.left_m;
        for (&[below_top, _], &[_, above_bottom]) in span.low.iter().zip(span.high) {
            let right = left + g.r;
            let gx = fmax(fmax(left - hi.x, lo.x - right), 0.0);
            // The two candidates, by their vertical extents (an infinite edge: none, whose gap
            // is infinite).
            for (bottom, top) in [
                (below_top - g.r, below_top),
                (above_bottom, above_bottom + g.r),
            ] {
                let gy = fmax(fmax(bottom - hi.y, lo.y - top), 0.0);
                if gx * gx + gy * gy >= need2 {
                    continue; // its box is far enough: so is the square
                }
                let square = Rect {
                    min: Point2::new(left, bottom),
                    max: Point2::new(right, top),
                };
                let d2 = square_segment_distance2(&square, p0, p1);
                if d2.is_nan() || d2 < need2 {
                    return false;
                }
            }
            left = right;
        }
        true
    }
}

/// Squared distance from the rectangle to the segment `a`-`b` (0 when they meet): disjoint
/// convex sets are nearest between an end and the rectangle or a corner and the segment. Out of
/// line: inlined, the compiler computed it for every candidate before the box test that
/// spares nearly all of them (four times the chord test's instructions).
#[inline(never)]
fn square_segment_distance2(sq: &Rect, a: Point2, b: Point2) -> f64 {
    if sq.intersects_segment(a, b) {
        return 0.0;
    }
    let to_square = |p: Point2| {
        let dx = fmax(fmax(sq.min.x - p.x, p.x - sq.max.x), 0.0);
        let dy = fmax(fmax(sq.min.y - p.y, p.y - sq.max.y), 0.0);
        dx * dx + dy * dy
    };
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let len2 = dx * dx + dy * dy;
    let to_segment = |c: Point2| {
        let (px, py) = (c.x - a.x, c.y - a.y);
        let t = if len2 > 0.0 {
            ((px * dx + py * dy) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (ex, ey) = (px - t * dx, py - t * dy);
        ex * ex + ey * ey
    };
    let mut best = fmin(to_square(a), to_square(b));
    for c in [
        sq.min,
        Point2::new(sq.max.x, sq.min.y),
        sq.max,
        Point2::new(sq.min.x, sq.max.y),
    ] {
        best = fmin(best, to_segment(c));
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clearance::ClearanceMap;
    use crate::grid::{Cell, CellState, OccupancyGrid};
    use crate::local::dwa::index::StaticIndex;
    use crate::local::obstacles::ObstacleView;

    /// On random cluttered grids, `chord_clear` says "clear" only where the exact segment
    /// clearance (the clearance map's) is at least `need`, and says it for most chords that are
    /// clear by a margin (it would fail if it looked at too few squares, or at none).
    #[test]
    fn chord_test_agrees_with_the_exact_segment_clearance() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut rnd = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % 1_000_000) as f64 / 1_000_000.0
        };
        let (mut cleared, mut clear_by_margin) = (0, 0);
        for map in 0..20 {
            let r = [0.05, 0.15, 0.2][map % 3];
            let mut g = OccupancyGrid::new(40, 30, r, Point2::new(-0.7, 1.3)).unwrap();
            for _ in 0..120 {
                let c = Cell::new(
                    ((rnd() * 40.0) as usize).min(39),
                    ((rnd() * 30.0) as usize).min(29),
                );
                g.set(c, CellState::Occupied).unwrap();
            }
            let cl = ClearanceMap::new(&g);
            let view = ObstacleView::new(&g, &cl, &[]).unwrap();
            let mut index = StaticIndex::default();
            let centre = Point2::new(-0.7 + 20.0 * r, 1.3 + 15.0 * r);
            let q = index.prepare(&view, centre, 12.0 * r);
            for _ in 0..400 {
                let a = Point2::new(
                    centre.x + (rnd() - 0.5) * 16.0 * r,
                    centre.y + (rnd() - 0.5) * 16.0 * r,
                );
                let b = Point2::new(a.x + (rnd() - 0.5) * 2.0 * r, a.y + (rnd() - 0.5) * 2.0 * r);
                let need = rnd() * 4.0 * r;
                let exact = cl.segment_clearance_m(a, b);
                let said = q.chord_clear(a, b, need);
                let within_cell = (a.x - b.x).abs() <= r && (a.y - b.y).abs() <= r;
                if said {
                    cleared += 1;
                    assert!(within_cell, "{a:?}-{b:?}: longer than a cell yet cleared");
                    assert!(
                        exact >= need - 1e-12,
                        "{a:?}-{b:?} need {need}: exact {exact}"
                    );
                }
                // Clear by a margin, inside the window and a cell long: it must be seen.
                let inside = |p: Point2| (p.x - centre.x).abs().max((p.y - centre.y).abs());
                if within_cell && exact >= need + 1e-6 && inside(a).max(inside(b)) + need < 10.0 * r
                {
                    clear_by_margin += 1;
                    assert!(said, "{a:?}-{b:?} need {need}: exact {exact} not cleared");
                }
            }
        }
        assert!(
            cleared > 500 && clear_by_margin > 500,
            "{cleared} / {clear_by_margin}"
        );
    }
}
