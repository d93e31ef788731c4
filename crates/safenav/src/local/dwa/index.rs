//! The DWA's static-obstacle index: a per-cycle column profile of the window the robot can reach,
//! answering a conservative lower bound in a few ns (`clearance(cell) - |p - centre|`, valid
//! because clearance is 1-Lipschitz) and an exact value in O(k) for the k columns within the
//! queried cap; outside that window it falls back to the exact
//! [`crate::ClearanceMap::point_clearance_m`]. The DWA asks for the exact value only where a bound
//! cannot decide, so its decisions are exact (see [`crate::Dwa`]).

use crate::geometry::{Point2, norm};
use crate::local::obstacles::{MapGeometry, ObstacleView};

/// The DWA's reusable static-obstacle index: a column profile of the cells the robot can reach
/// in one cycle. For each cell of the window it stores the top edge of the nearest blocked square
/// at or below it in its column and the bottom edge of the nearest one at or above it, so the
/// exact clearance of a point is a minimum over the columns within the queried cap, O(1) each.
#[derive(Debug, Clone, Default)]
pub(crate) struct StaticIndex {
    /// Per window cell, row-major: (top edge of the nearest blocked square at or below,
    /// bottom edge of the nearest at or above), map-relative metres; -inf / +inf for none in
    /// the map (or the window's edge when the window does not reach the map's edge).
    profile: Vec<[f64; 2]>,
    last: Vec<usize>,
}

impl StaticIndex {
    /// Reserves room for windows of up to `cells` cells (so later cycles do not allocate).
    pub(crate) fn reserve(&mut self, cells: usize, columns: usize) {
        self.profile
            .reserve(cells.saturating_sub(self.profile.len()));
        self.last.reserve(columns.saturating_sub(self.last.len()));
    }

    /// Builds the profile of the window of cells within `half_extent_m` (both axes) of
    /// `centre`, clipped to the map, and returns the query object for this cycle.
    pub(crate) fn prepare<'a>(
        &'a mut self,
        view: &ObstacleView<'a>,
        centre: Point2,
        half_extent_m: f64,
    ) -> StaticQuery<'a> {
        let g = view.geometry();
        let cx = centre.x - g.origin.x;
        let cy = centre.y - g.origin.y;
        let span = |v: f64, n: usize| (v * g.inv_r).floor().clamp(0.0, n as f64 - 1.0) as usize;
        let x0 = span(cx - half_extent_m, g.width);
        let x1 = span(cx + half_extent_m, g.width);
        let y0 = span(cy - half_extent_m, g.height);
        let y1 = span(cy + half_extent_m, g.height);
        let ww = x1 - x0 + 1;
        let wh = y1 - y0 + 1;
        self.profile.clear();
        self.profile.resize(ww * wh, [0.0, 0.0]);
        const NONE: usize = usize::MAX;
        self.last.clear();
        self.last.resize(ww, NONE);
        let below_none = if y0 == 0 {
            f64::NEG_INFINITY
        } else {
            y0 as f64 * g.r
        };
        for y in y0..=y1 {
            let row = &g.blocked[y * g.width + x0..y * g.width + x1 + 1];
            let out = &mut self.profile[(y - y0) * ww..(y - y0 + 1) * ww];
            for ((b, last), o) in row.iter().zip(self.last.iter_mut()).zip(out.iter_mut()) {
                if *b {
                    *last = y;
                }
                o[0] = if *last == NONE {
                    below_none
                } else {
                    (*last + 1) as f64 * g.r
                };
            }
        }
        self.last.fill(NONE);
        let above_none = if y1 + 1 == g.height {
            f64::INFINITY
        } else {
            (y1 + 1) as f64 * g.r
        };
        for y in (y0..=y1).rev() {
            let row = &g.blocked[y * g.width + x0..y * g.width + x1 + 1];
            let out = &mut self.profile[(y - y0) * ww..(y - y0 + 1) * ww];
            for ((b, last), o) in row.iter().zip(self.last.iter_mut()).zip(out.iter_mut()) {
                if *b {
                    *last = y;
                }
                o[1] = if *last == NONE {
                    above_none
                } else {
                    *last as f64 * g.r
                };
            }
        }
        StaticQuery {
            g,
            window_bottom_m: y0 as f64 * g.r,
            window_top_m: (y1 + 1) as f64 * g.r,
            profile: &self.profile,
            wx0: x0,
            wx1: x1,
            wy0: y0,
            wy1: y1,
            ww,
        }
    }
}

/// One cycle's static queries (see [`StaticIndex`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct StaticQuery<'a> {
    g: MapGeometry<'a>,
    window_bottom_m: f64,
    window_top_m: f64,
    profile: &'a [[f64; 2]],
    wx0: usize,
    wx1: usize,
    wy0: usize,
    wy1: usize,
    ww: usize,
}

impl StaticQuery<'_> {
    /// Conservative lower bound in O(1): `clearance(cell) - |p - centre|` (clearance is
    /// 1-Lipschitz), clamped at 0; exact 0 outside the map and inside a blocked cell.
    #[inline]
    pub(crate) fn lower_bound(&self, p: Point2) -> f64 {
        let g = &self.g;
        let (px, py) = (p.x - g.origin.x, p.y - g.origin.y);
        let Some((cx, cy)) = g.cell(px, py) else {
            return 0.0;
        };
        let at = g.values.get(cy * g.width + cx).copied().unwrap_or(0.0);
        let dx = px - ((cx as i64) as f64 + 0.5) * g.r;
        let dy = py - ((cy as i64) as f64 + 0.5) * g.r;
        f64::max(at - norm(dx, dy), 0.0)
    }

    /// `min(exact static clearance of p, cap)`.
    #[inline]
    pub(crate) fn exact(&self, p: Point2, cap: f64) -> f64 {
        let g = &self.g;
        let (px, py) = (p.x - g.origin.x, p.y - g.origin.y);
        let Some((cx, cy)) = g.cell(px, py) else {
            return 0.0;
        };
        let i = cy * g.width + cx;
        if g.blocked[i] {
            return 0.0;
        }
        let mut best = f64::min(cap, g.boundary(px, py));
        // Left edge of the cell, through i64 (a cheap conversion, unlike usize's).
        let left = (cx as i64) as f64 * g.r;
        let dx = px - (left + 0.5 * g.r);
        let dy = py - ((cy as i64) as f64 + 0.5) * g.r;
        let delta = norm(dx, dy);
        let at = g.values[i];
        if at - delta >= best {
            return best;
        }
        best = f64::min(best, at + delta);
        if cx < self.wx0 || cx > self.wx1 || cy < self.wy0 || cy > self.wy1 {
            return g.map.point_clearance_m(p).min(cap);
        }
        let row = &self.profile[(cy - self.wy0) * self.ww..(cy - self.wy0 + 1) * self.ww];
        let vertical = |x: usize| {
            let [below_top, above_bottom] = row[x - self.wx0];
            f64::max(f64::min(py - below_top, above_bottom - py), 0.0)
        };
        let v = vertical(cx);
        let mut best2 = f64::min(best * best, v * v);
        // Columns to the left, nearest first, until the horizontal gap alone exceeds the best.
        let mut x = cx;
        let mut edge = left;
        while x > 0 {
            x -= 1;
            let gx = px - edge;
            edge -= g.r;
            let gx2 = gx * gx;
            if gx2 >= best2 {
                break;
            }
            if x < self.wx0 {
                return g.map.point_clearance_m(p).min(cap);
            }
            let v = vertical(x);
            best2 = f64::min(best2, gx2 + v * v);
        }
        let mut x = cx;
        let mut edge = left + g.r;
        while x + 1 < g.width {
            x += 1;
            let gx = edge - px;
            edge += g.r;
            let gx2 = gx * gx;
            if gx2 >= best2 {
                break;
            }
            if x > self.wx1 {
                return g.map.point_clearance_m(p).min(cap);
            }
            let v = vertical(x);
            best2 = f64::min(best2, gx2 + v * v);
        }
        let best = best2.sqrt();
        // A column without a blocked square inside the window reports the window's edge as if it
        // were one (conservative); if that edge is within reach, the window was too small.
        if (self.wy0 > 0 && py - self.window_bottom_m <= best)
            || (self.wy1 + 1 < g.height && self.window_top_m - py <= best)
        {
            return g.map.point_clearance_m(p).min(cap);
        }
        best
    }

    /// `min(exact static clearance of the segment a-b, cap)`, by
    /// [`crate::ClearanceMap::segment_clearance_m`].
    pub(crate) fn segment_exact(&self, a: Point2, b: Point2, cap: f64) -> f64 {
        self.g.map.segment_clearance_m(a, b).min(cap)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clearance::ClearanceMap;
    use crate::grid::{Cell, CellState, OccupancyGrid};

    fn grid() -> OccupancyGrid {
        let mut g = OccupancyGrid::new(20, 20, 0.2, Point2::new(-1.0, 0.5)).unwrap();
        for (x, y) in [(5, 5), (6, 5), (12, 14), (12, 13), (3, 17), (18, 2)] {
            g.set(Cell::new(x, y), CellState::Occupied).unwrap();
        }
        g
    }

    #[test]
    fn index_is_exact_against_the_clearance_map() {
        let g = grid();
        let cl = ClearanceMap::new(&g);
        let view = ObstacleView::new(&g, &cl, &[]).unwrap();
        let mut index = StaticIndex::default();
        let q = index.prepare(&view, Point2::new(1.0, 2.5), 10.0);
        let mut state = 12345u64;
        let mut rnd = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % 100_000) as f64 / 100_000.0
        };
        for _ in 0..5000 {
            let p = Point2::new(-1.2 + 4.4 * rnd(), 0.3 + 4.4 * rnd());
            let exact = cl.point_clearance_m(p);
            for cap in [0.05, 0.3, 1.0, 10.0] {
                let got = q.exact(p, cap);
                assert!(
                    (got - exact.min(cap)).abs() < 1e-9,
                    "{p:?} cap {cap}: {got} vs {exact}"
                );
            }
            for lb in [view.static_clearance_lower_bound_m(p), q.lower_bound(p)] {
                assert!(lb <= exact + 1e-12 && exact - lb <= 0.2 * 2f64.sqrt() + 1e-9);
            }
            let b = Point2::new(p.x + 0.3 * (rnd() - 0.5), p.y + 0.3 * (rnd() - 0.5));
            let seg = cl.segment_clearance_m(p, b);
            for cap in [0.1, 10.0] {
                let got = view.segment_clearance_m(p, b, cap);
                assert!(
                    (got - seg.min(cap)).abs() < 1e-9,
                    "{p:?}-{b:?}: {got} vs {seg}"
                );
            }
        }
    }

    #[test]
    fn a_small_window_stays_exact_through_its_fallback() {
        let g = grid();
        let cl = ClearanceMap::new(&g);
        let view = ObstacleView::new(&g, &cl, &[]).unwrap();
        let mut index = StaticIndex::default();
        // A window far too small for the queries: the fallback keeps answers exact.
        let q = index.prepare(&view, Point2::new(0.0, 1.5), 0.1);
        for p in [
            Point2::new(0.3, 1.6),
            Point2::new(1.4, 3.0),
            Point2::new(-0.5, 3.9),
        ] {
            let exact = cl.point_clearance_m(p);
            assert!((q.exact(p, 10.0) - exact).abs() < 1e-9);
        }
    }
}
