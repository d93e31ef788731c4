//! The DWA's static-obstacle index: a per-cycle column profile of the window the robot can reach,
//! answering a conservative lower bound in a few ns (`clearance(cell) - |p - centre|`, valid
//! because clearance is 1-Lipschitz) and an exact value in O(k) for the k columns within the
//! queried cap; outside that window it falls back to the exact
//! [`crate::ClearanceMap::point_clearance_m`]. The DWA asks for the exact value only where a bound
//! cannot decide, so its decisions are exact (see [`crate::Dwa`]).

use crate::geometry::{Point2, Rect, norm};
use crate::local::dwa::{fmax, fmin};
use crate::local::obstacles::{MapGeometry, ObstacleView};

mod chord;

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
    /// Per window column, the edge of the nearest blocked square so far (m; scratch).
    last: Vec<f64>,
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
        // Each column's edge so far, in metres (the window's or map's edge before any blocked
        // cell): a select per cell, where a sentinel index and a branch on the cell mispredicted
        // on scattered obstacles (2-3% of a benchmark cycle).
        let below_none = if y0 == 0 {
            f64::NEG_INFINITY
        } else {
            y0 as f64 * g.r
        };
        self.last.clear();
        self.last.resize(ww, below_none);
        for y in y0..=y1 {
            let row = &g.blocked[y * g.width + x0..y * g.width + x1 + 1];
            let out = &mut self.profile[(y - y0) * ww..(y - y0 + 1) * ww];
            let top = (y + 1) as f64 * g.r;
            for ((b, last), o) in row.iter().zip(self.last.iter_mut()).zip(out.iter_mut()) {
                *last = if *b { top } else { *last };
                o[0] = *last;
            }
        }
        let above_none = if y1 + 1 == g.height {
            f64::INFINITY
        } else {
            (y1 + 1) as f64 * g.r
        };
        self.last.fill(above_none);
        for y in (y0..=y1).rev() {
            let row = &g.blocked[y * g.width + x0..y * g.width + x1 + 1];
            let out = &mut self.profile[(y - y0) * ww..(y - y0 + 1) * ww];
            let bottom = y as f64 * g.r;
            for ((b, last), o) in row.iter().zip(self.last.iter_mut()).zip(out.iter_mut()) {
                *last = if *b { bottom } else { *last };
                o[1] = *last;
            }
        }
        StaticQuery {
            g,
            // Infinite where the window reaches the map's edge: no test needed there.
            window_bottom_m: if y0 == 0 {
                f64::NEG_INFINITY
            } else {
                y0 as f64 * g.r
            },
            window_top_m: if y1 + 1 == g.height {
                f64::INFINITY
            } else {
                (y1 + 1) as f64 * g.r
            },
            profile: &self.profile,
            wx0: x0,
            wy0: y0,
            ww,
            wh,
            more_left: x0 > 0,
            more_right: x1 + 1 < g.width,
        }
    }
}

/// One cycle's static queries (see [`StaticIndex`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct StaticQuery<'a> {
    g: MapGeometry<'a>,
    /// The window's bottom and top edges (m, map-relative), -inf / +inf where it reaches the
    /// map's edge.
    window_bottom_m: f64,
    window_top_m: f64,
    profile: &'a [[f64; 2]],
    /// The window's first column and row, and its size in cells.
    wx0: usize,
    wy0: usize,
    ww: usize,
    wh: usize,
    /// The map has columns left of the window, right of it.
    more_left: bool,
    more_right: bool,
}

impl StaticQuery<'_> {
    /// The map's cell side (m).
    #[inline]
    pub(crate) fn resolution_m(&self) -> f64 {
        self.g.r
    }

    /// The conservative O(1) bound `clearance(cell) - |p - centre|` (clearance is 1-Lipschitz,
    /// clamped at 0; exact 0 outside the map and inside a blocked cell) where it may reach
    /// `floor` (m), else 0 ([`MapGeometry::lower_bound_reaching`]).
    #[inline]
    pub(crate) fn lower_bound_reaching(&self, p: Point2, floor: f64) -> f64 {
        self.g.lower_bound_reaching(p, floor)
    }

    /// [`Self::lower_bound_reaching`] out of line: for a loop that rarely asks for it, whose
    /// every call would otherwise load and keep the map's geometry.
    #[inline(never)]
    pub(crate) fn lower_bound_reaching_cold(&self, p: Point2, floor: f64) -> f64 {
        self.g.lower_bound_reaching(p, floor)
    }

    /// `min(exact static clearance of p, cap)`.
    #[inline]
    pub(crate) fn exact(&self, p: Point2, cap: f64) -> f64 {
        let g = &self.g;
        let (px, py) = (p.x - g.origin.x, p.y - g.origin.y);
        let Some((cx, cy)) = g.cell(px, py) else {
            return 0.0;
        };
        // A blocked cell's clearance is 0 and a free cell's at least half a cell
        // (`ClearanceMap::values_m`): the value alone says blocked, without the mask's load.
        let Some(&at) = g.values.get(cy * g.width + cx) else {
            return 0.0;
        };
        if at.is_nan() || at <= 0.0 {
            return 0.0;
        }
        // The map's edge (`MapGeometry::boundary` without its NaN care: `p` is in the map).
        let edge_m = fmax(
            fmin(fmin(px, g.width_m - px), fmin(py, g.height_m - py)),
            0.0,
        );
        let mut best = fmin(cap, edge_m);
        // Left edge of the cell, through i64 (a cheap conversion, unlike usize's).
        let left = (cx as i64) as f64 * g.r;
        let dx = px - (left + 0.5 * g.r);
        let dy = py - ((cy as i64) as f64 + 0.5) * g.r;
        // `at - |dx, dy| >= best` decided on squares: its square root was on the critical path
        // of every query (a fifth of this function's time in clutter), and the test rarely
        // passes where the DWA asks (near obstacles). (The two forms can round apart only where
        // the clearance is within rounding of `best`; the digest of `dwa_loop` is unchanged.)
        let delta2 = dx * dx + dy * dy;
        let room = at - best;
        if room >= 0.0 && room * room >= delta2 {
            return best;
        }
        // Then an upper bound of the clearance to end the column scans early: not `at + |d|`
        // but `at + (|d|² + r²/4) / r`, at least that by the means' inequality (above it by
        // `(|d| - r/2)² / r`, at most `r/4`), and a relative hair more, so that it is above the
        // clearance and a column always gives the value (the same one, to the rounding of where
        // the two forms met; the digest is unchanged). The root of `|d|` was on the critical
        // path of every query that scans: 2-4% of a benchmark cycle's time, for 0.2-0.5% more
        // instructions (the columns the looser bound lets in).
        best = fmin(best, (at + delta2 * g.inv_r + 0.25 * g.r) * (1.0 + 1e-12));
        let fallback = || g.map.point_clearance_m(p).min(cap);
        // Window-relative column and row: a cell left of or below the window wraps around to
        // an index past its size, so one comparison per axis tests both sides.
        let (ic, ir) = (cx.wrapping_sub(self.wx0), cy.wrapping_sub(self.wy0));
        if ic >= self.ww || ir >= self.wh {
            return fallback();
        }
        let Some(row) = self.profile.get(ir * self.ww..(ir + 1) * self.ww) else {
            return fallback();
        };
        let vertical = |&[below_top, above_bottom]: &[f64; 2]| {
            fmax(fmin(py - below_top, above_bottom - py), 0.0)
        };
        let (lefts, rest) = row.split_at(ic);
        let Some((own, rights)) = rest.split_first() else {
            return fallback();
        };
        let v = vertical(own);
        let mut best2 = fmin(best * best, v * v);
        // Columns to the left, nearest first, until the horizontal gap alone exceeds the best
        // (the window's columns as a slice: no index or window test per column).
        let mut edge = left;
        let mut open = true;
        for column in lefts.iter().rev() {
            let gx = px - edge;
            edge -= g.r;
            let gx2 = gx * gx;
            if gx2 >= best2 {
                open = false;
                break;
            }
            let v = vertical(column);
            best2 = fmin(best2, gx2 + v * v);
        }
        // Past the window's last column, a column of the map the scan would still reach: the
        // window was too small.
        if open && self.more_left {
            let gx = px - edge;
            if gx * gx < best2 {
                return fallback();
            }
        }
        let mut edge = left + g.r;
        let mut open = true;
        for column in rights {
            let gx = edge - px;
            edge += g.r;
            let gx2 = gx * gx;
            if gx2 >= best2 {
                open = false;
                break;
            }
            let v = vertical(column);
            best2 = fmin(best2, gx2 + v * v);
        }
        if open && self.more_right {
            let gx = edge - px;
            if gx * gx < best2 {
                return fallback();
            }
        }
        let best = best2.sqrt();
        // A column without a blocked square inside the window reports the window's edge as if it
        // were one (conservative); if that edge is within reach, the window was too small (the
        // edges are infinite where the window reaches the map's edge).
        if py - self.window_bottom_m <= best || self.window_top_m - py <= best {
            return fallback();
        }
        best
    }

    /// `min(exact static clearance of the segment a-b, cap)` for a caller that compares it with
    /// `cap`: exactly `cap` where [`capped_segment`] gives `cap`, and below `cap` exactly where
    /// it does (there the value is the clearance, to rounding). A step of a trace (shorter
    /// than a cell) is answered from the column profile ([`segment_from_profile`]), the rest by
    /// [`capped_segment`].
    pub(crate) fn segment_exact(&self, a: Point2, b: Point2, cap: f64) -> f64 {
        segment_from_profile(self, a, b, cap).unwrap_or_else(|| capped_segment(&self.g, a, b, cap))
    }
}

/// The DWA's own exact segment query, kept beside [`crate::ClearanceMap::segment_clearance_m`]
/// rather than calling it: it works in map-relative coordinates (the ClearanceMap query, in
/// world coordinates, differs in the last bits, up to 3e-15 m, on maps whose origin is not 0),
/// stops its search at `cap` (the contact threshold) and avoids libm's `hypot` (its distances
/// are [`norm`]s, within an ulp or two of `hypot`'s: `hypot` was 3-6% of a clutter cycle);
/// calling the ClearanceMap query instead cost about 10% more instructions per cycle
/// (callgrind, the `samples_20x20` benchmark scene).
///
/// `min(exact static clearance of the segment a-b, cap)`, allocation-free: the segment is cut
/// into pieces no longer than a cell; a piece is searched (blocked squares in its box grown by
/// the current best) only when its Lipschitz lower bound can beat the best so far.
fn capped_segment(g: &MapGeometry<'_>, a: Point2, b: Point2, cap: f64) -> f64 {
    let (ax, ay) = (a.x - g.origin.x, a.y - g.origin.y);
    let (bx, by) = (b.x - g.origin.x, b.y - g.origin.y);
    if !(ax.is_finite() && ay.is_finite() && bx.is_finite() && by.is_finite()) {
        return 0.0;
    }
    // The map rectangle is convex: the distance to its outside is concave along the segment.
    let mut best = fmin(fmin(cap, g.boundary(ax, ay)), g.boundary(bx, by));
    if best.is_nan() || best <= 0.0 {
        return 0.0;
    }
    let len = norm(bx - ax, by - ay);
    let pieces = ((len * g.inv_r).ceil()).clamp(1.0, 1e9) as usize;
    let at = |t: f64| (ax + (bx - ax) * t, ay + (by - ay) * t);
    let piece = |i: usize| {
        let (x0, y0) = at(i as f64 / pieces as f64);
        let (x1, y1) = at((i + 1) as f64 / pieces as f64);
        let (mx, my) = at((i as f64 + 0.5) / pieces as f64);
        (Point2::new(x0, y0), Point2::new(x1, y1), g.cell(mx, my))
    };
    // Upper bounds first (cheap), so the searches below start with a small radius.
    for i in 0..pieces {
        let (p0, p1, cell) = piece(i);
        let Some((x, y)) = cell else {
            return 0.0;
        };
        let c = centre(g, x, y);
        let v = g.values[y * g.width + x];
        best = fmin(best, v + point_segment_norm(c, p0, p1));
    }
    for i in 0..pieces {
        let (p0, p1, cell) = piece(i);
        let Some((x, y)) = cell else {
            return 0.0;
        };
        let c = centre(g, x, y);
        let v = g.values[y * g.width + x];
        if v - fmax(norm(c.x - p0.x, c.y - p0.y), norm(c.x - p1.x, c.y - p1.y)) >= best {
            continue;
        }
        best = min_over_box(g, p0, p1, best);
        if best <= 0.0 {
            return 0.0;
        }
    }
    best
}

/// [`StaticQuery::segment_exact`] from the column profile, for a segment no longer than a cell
/// whose search stays inside the window: `None` where it cannot answer.
///
/// Per column, only two blocked squares can be the nearest to a segment spanning at most two
/// rows `y0 <= y1 <= y0 + 1`: the nearest at or below `y0` and the nearest at or above `y1`
/// (the profile's two edges); a square further down (up) the same column spans the same `x`
/// and is further from every point of the segment. So the clearance `D` is the least of the
/// map edge's distance at the ends (the outside is convex) and these squares' distances, over
/// the columns within reach: a few [`square_segment_distance`]s instead of a box of cells
/// (~850 instructions a call, `samples_20x20 safenav cruise`).
///
/// Its value differs from [`capped_segment`]'s by rounding (squares taken from the profile's
/// edges, the segment's rows rounded), far below `slack`; so the answer is given only away
/// from the cap: at `D >= cap + slack` [`capped_segment`] returns `cap` (each of its terms is
/// the distance to something at least `D` away, to rounding), and at `D < cap - slack` a value
/// below `cap` (the nearest square is within its Lipschitz tests' and its grown box's reach,
/// so it computes that square's distance, to rounding `D`); in between (or for a NaN) it is
/// left to [`capped_segment`].
fn segment_from_profile(q: &StaticQuery<'_>, a: Point2, b: Point2, cap: f64) -> Option<f64> {
    let g = &q.g;
    let p0 = Point2::new(a.x - g.origin.x, a.y - g.origin.y);
    let p1 = Point2::new(b.x - g.origin.x, b.y - g.origin.y);
    // 1 nm and 1e-12 of the coordinates: far above the rounding of either computation (about
    // 1e-16 of them). NaN fails every test below.
    let slack = 1e-9 + 1e-12 * (p0.x.abs() + p0.y.abs() + p1.x.abs() + p1.y.abs() + cap.abs());
    let lo = Point2::new(fmin(p0.x, p1.x), fmin(p0.y, p1.y));
    let hi = Point2::new(fmax(p0.x, p1.x), fmax(p0.y, p1.y));
    if !(cap > slack && hi.x - lo.x <= g.r && hi.y - lo.y <= g.r) {
        return None;
    }
    let edge = fmin(g.boundary(p0.x, p0.y), g.boundary(p1.x, p1.y));
    // (Not NaN: the coordinates passed the test above.)
    if edge <= 0.0 {
        return None; // an end outside the map (or on its edge)
    }
    let mut best = edge;
    let mut reach = fmin(edge, cap + slack);
    let span = q.profile_span(lo, hi, reach)?;
    let mut left = span.left_m;
    for (&[below_top, _], &[_, above_bottom]) in span.low.iter().zip(span.high) {
        let right = left + g.r;
        let gx = fmax(fmax(left - hi.x, lo.x - right), 0.0);
        // The two candidates' boxes, by their vertical extents (an infinite edge: none).
        for (bottom, top) in [
            (below_top - g.r, below_top),
            (above_bottom, above_bottom + g.r),
        ] {
            let gy = fmax(fmax(bottom - hi.y, lo.y - top), 0.0);
            if gx * gx + gy * gy < reach * reach {
                let sq = Rect {
                    min: Point2::new(left, bottom),
                    max: Point2::new(right, top),
                };
                best = fmin(best, square_segment_distance(&sq, p0, p1));
                reach = fmin(reach, best);
            }
        }
        left = right;
    }
    if best >= cap + slack {
        Some(cap)
    } else if best < cap - slack {
        Some(best)
    } else {
        None
    }
}

impl StaticQuery<'_> {
    /// The column profile around the map-relative box `[lo, hi]` of a segment no longer than a
    /// cell along each axis (so spanning at most two rows), out to `reach` (m): the columns
    /// within reach of the box (clipped to the map: its outside is the callers' edge term), each
    /// naming the nearest blocked square at or below the box's lower row and the nearest at or
    /// above its upper row. Every blocked square of those columns in the box's rows is one of
    /// them, and no other square of a column is nearer than they are. `None` where the box is
    /// larger, leaves the window, or the window's edge is within reach (a column without a
    /// square inside the window names that edge as one). `lo` must be inside the map.
    #[inline(always)] // on both callers' hot paths (outlined, it cost the clutter scene 1%)
    fn profile_span(&self, lo: Point2, hi: Point2, reach: f64) -> Option<ProfileSpan<'_>> {
        let g = &self.g;
        if !(hi.x - lo.x <= g.r && hi.y - lo.y <= g.r) {
            return None;
        }
        // The box's rows (inside the map: truncation is floor), and the columns within reach.
        let (y0, y1) = (
            (lo.y * g.inv_r) as i64 as usize,
            (hi.y * g.inv_r) as i64 as usize,
        );
        let column = |x: f64| {
            let c = x * g.inv_r;
            if c < 0.0 {
                0
            } else {
                (c as i64 as usize).min(g.width - 1)
            }
        };
        let (x0, x1) = (column(lo.x - reach), column(hi.x + reach));
        // Window-relative through wrapping, as in `StaticQuery::exact`: below or left of the
        // window wraps past its size.
        let (wy0, wy1) = (y0.wrapping_sub(self.wy0), y1.wrapping_sub(self.wy0));
        let (wx0, wx1) = (x0.wrapping_sub(self.wx0), x1.wrapping_sub(self.wx0));
        if y1 > y0 + 1 || wy0 >= self.wh || wy1 >= self.wh || wx0 >= self.ww || wx1 >= self.ww {
            return None;
        }
        // (The window's edges are infinite where it reaches the map's.)
        if lo.y - self.window_bottom_m <= reach || self.window_top_m - hi.y <= reach {
            return None;
        }
        let row = |r: usize| {
            let start = r * self.ww + wx0;
            self.profile.get(start..start + (wx1 - wx0 + 1))
        };
        Some(ProfileSpan {
            left_m: x0 as f64 * g.r,
            low: row(wy0)?,
            high: row(wy1)?,
        })
    }
}

/// The columns of the profile around a segment's box ([`StaticQuery::profile_span`]): per
/// column, the nearest blocked square at or below the box's lower row is `low[i][0]` (its top
/// edge) and the nearest at or above its upper row is `high[i][1]` (its bottom edge), infinite
/// for none; the first column's left edge is `left_m`.
struct ProfileSpan<'a> {
    left_m: f64,
    low: &'a [[f64; 2]],
    high: &'a [[f64; 2]],
}

/// Centre of cell `(x, y)`, map-relative.
#[inline]
fn centre(g: &MapGeometry<'_>, x: usize, y: usize) -> Point2 {
    Point2::new((x as f64 + 0.5) * g.r, (y as f64 + 0.5) * g.r)
}

/// `min(best, distance from the map-relative segment p0-p1 to every blocked square in its
/// bounding box grown by best)`.
fn min_over_box(g: &MapGeometry<'_>, p0: Point2, p1: Point2, mut best: f64) -> f64 {
    let lo = Point2::new(fmin(p0.x, p1.x), fmin(p0.y, p1.y));
    let hi = Point2::new(fmax(p0.x, p1.x), fmax(p0.y, p1.y));
    let clampi = |v: f64, n: usize| (v * g.inv_r).floor().clamp(0.0, n as f64 - 1.0) as usize;
    let x0 = clampi(lo.x - best, g.width);
    let x1 = clampi(hi.x + best, g.width);
    let y0 = clampi(lo.y - best, g.height);
    let y1 = clampi(hi.y + best, g.height);
    for y in y0..=y1 {
        let row = &g.blocked[y * g.width..(y + 1) * g.width];
        let sy0 = y as f64 * g.r;
        // Vertical gap between this row and the segment's box: skip rows already too far.
        let gy = fmax(fmax(sy0 - hi.y, lo.y - (sy0 + g.r)), 0.0);
        if gy >= best {
            continue;
        }
        for (x, _) in row
            .iter()
            .enumerate()
            .take(x1 + 1)
            .skip(x0)
            .filter(|(_, b)| **b)
        {
            let sx0 = x as f64 * g.r;
            let gx = fmax(fmax(sx0 - hi.x, lo.x - (sx0 + g.r)), 0.0);
            if gx * gx + gy * gy >= best * best {
                continue;
            }
            let sq = Rect {
                min: Point2::new(sx0, sy0),
                max: Point2::new(sx0 + g.r, sy0 + g.r),
            };
            best = fmin(best, square_segment_distance(&sq, p0, p1));
        }
    }
    best
}

/// [`crate::point_segment_distance`] with [`norm`] for `hypot`.
#[inline]
fn point_segment_norm(p: Point2, a: Point2, b: Point2) -> f64 {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let len2 = dx * dx + dy * dy;
    if len2 == 0.0 {
        return norm(p.x - a.x, p.y - a.y);
    }
    let t = (((p.x - a.x) * dx + (p.y - a.y) * dy) / len2).clamp(0.0, 1.0);
    norm(p.x - (a.x + t * dx), p.y - (a.y + t * dy))
}

/// [`Rect::distance_to_segment`] with [`norm`] for `hypot`: 0 when they meet, else the least
/// of the ends' distances to the square and the corners' distances to the segment (disjoint
/// convex sets).
pub(crate) fn square_segment_distance(sq: &Rect, a: Point2, b: Point2) -> f64 {
    if sq.intersects_segment(a, b) {
        return 0.0;
    }
    let to_square = |p: Point2| {
        let dx = fmax(fmax(sq.min.x - p.x, 0.0), p.x - sq.max.x);
        let dy = fmax(fmax(sq.min.y - p.y, 0.0), p.y - sq.max.y);
        norm(dx, dy)
    };
    let mut best = fmin(to_square(a), to_square(b));
    for c in [
        sq.min,
        Point2::new(sq.max.x, sq.min.y),
        sq.max,
        Point2::new(sq.min.x, sq.max.y),
    ] {
        best = fmin(best, point_segment_norm(c, a, b));
    }
    best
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
            let lb = view.static_clearance_lower_bound_m(p);
            assert!(lb <= exact + 1e-12 && exact - lb <= 0.2 * 2f64.sqrt() + 1e-9);
            // The bound is the cell's clearance less the distance to its centre.
            if let Some(c) = g.cell_from_world(p) {
                let at = cl.values_m()[c.y * g.width() + c.x];
                let want = (at - p.distance(g.world_from_cell(c))).max(0.0);
                assert!((lb - want).abs() < 1e-12, "{p:?}: {lb} vs {want}");
            }
            // The root-free variant: the bound itself wherever it comes within 1 nm of the
            // floor, and 0 (below the floor) only where the bound is short of it.
            for floor in [0.0, lb - 1e-9, lb - 2e-9, lb, lb + 5e-10, lb + 1e-3, 0.3] {
                let got = q.lower_bound_reaching(p, floor);
                if lb >= floor - 1e-9 {
                    assert_eq!(got.to_bits(), lb.to_bits(), "{p:?} floor {floor}");
                } else {
                    assert!(
                        got == lb || (got == 0.0 && lb < floor),
                        "{p:?} floor {floor}"
                    );
                }
            }
            let b = Point2::new(p.x + 0.3 * (rnd() - 0.5), p.y + 0.3 * (rnd() - 0.5));
            let seg = cl.segment_clearance_m(p, b);
            for cap in [0.1, 10.0] {
                let got = view.segment_clearance_m(p, b, cap);
                assert!(
                    (got - seg.min(cap)).abs() < 1e-9,
                    "{p:?}-{b:?}: {got} vs {seg}"
                );
                // The DWA's own segment query (norms for `hypot`) agrees to rounding.
                let own = q.segment_exact(p, b, cap);
                assert!(
                    (own - seg.min(cap)).abs() < 1e-12,
                    "{p:?}-{b:?} cap {cap}: {own} vs {seg}"
                );
            }
        }
    }

    #[test]
    fn the_profile_answers_a_step_as_the_box_search_does() {
        let g = grid();
        let cl = ClearanceMap::new(&g);
        let view = ObstacleView::new(&g, &cl, &[]).unwrap();
        let mut index = StaticIndex::default();
        let mut state = 777u64;
        let mut rnd = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % 1_000_000) as f64 / 1_000_000.0
        };
        // A window over the whole map, and one too small for most queries (the fallback).
        for half in [10.0, 0.5] {
            let q = index.prepare(&view, Point2::new(1.0, 2.5), half);
            for _ in 0..4000 {
                let a = Point2::new(-1.1 + 4.2 * rnd(), 0.4 + 4.2 * rnd());
                // Steps up to a little over a cell.
                let b = Point2::new(a.x + 0.3 * (rnd() - 0.5), a.y + 0.3 * (rnd() - 0.5));
                let d = capped_segment(&q.g, a, b, f64::INFINITY);
                // Caps at, around and far from the clearance, where the answer turns.
                for cap in [
                    d,
                    d + 1e-12,
                    d - 1e-12,
                    d + 1e-8,
                    d - 1e-8,
                    d + 0.01,
                    d - 0.01,
                    0.3,
                ] {
                    if cap <= 0.0 {
                        continue;
                    }
                    let want = capped_segment(&q.g, a, b, cap);
                    let got = q.segment_exact(a, b, cap);
                    assert_eq!(
                        got < cap,
                        want < cap,
                        "{a:?}-{b:?} cap {cap}: {got} vs {want}"
                    );
                    if want >= cap {
                        assert_eq!(got.to_bits(), cap.to_bits());
                    } else {
                        assert!((got - want).abs() < 1e-12, "{a:?}-{b:?}: {got} vs {want}");
                    }
                }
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
