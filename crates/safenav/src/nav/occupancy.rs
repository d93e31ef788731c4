//! What the robot has seen of its map (a costmap's obstacle layer with clearing, Nav2's
//! `track_unknown_space`): every cell is unknown, seen free or seen occupied. The global planner
//! plans through unknown cells as free but costed ([`UnknownSpace::cost_cells`]), so that, of
//! two routes of similar length, it takes the one through space the sensor has cleared; the
//! local planner (DWA) is not affected, it drives on what is known occupied.
//!
//! Unknown at the start: the map's own [`CellState::Unknown`] cells (a ROS map's -1), and with
//! [`UnknownSpace::blank_map`] also its free cells (a robot that starts with no map). Cleared:
//! the cells the sensor saw free ([`crate::Sensed::clear_within_m`]). Occupied: the map's
//! occupied cells and every cell reported in [`crate::Sensed::new_static_cells`].

use serde::{Deserialize, Serialize};

use crate::geometry::Point2;
use crate::global::grid_planner::MAX_ENTRY_COST_CELLS;
use crate::global::line_of_sight::supercover;
use crate::grid::{Cell, CellState, OccupancyGrid};
use crate::nav::error::NavError;

/// How a navigator treats space it has not seen.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct UnknownSpace {
    /// Extra cost of entering an unknown cell, in cells of path length, on top of the step
    /// cost (1 straight, sqrt 2 diagonal) and the safety term. safenav: 0.5 (an unknown cell
    /// costs as much as 1.5 seen ones: a detour of up to half the unknown stretch through
    /// cleared space wins). In `[0, 1000]`.
    pub cost_cells: f64,
    /// The map's free cells are unknown too: the map is a blank canvas the robot has seen none
    /// of (it starts without a map; the simulator's no-prior-map runs). Default false: only the
    /// map's unknown cells are.
    #[serde(default)]
    pub blank_map: bool,
}

impl Default for UnknownSpace {
    fn default() -> Self {
        Self {
            cost_cells: 0.5,
            blank_map: false,
        }
    }
}

impl UnknownSpace {
    /// Checks the cost; the error names `unknown_space.cost_cells`.
    pub fn validate(&self) -> Result<(), NavError> {
        if !(self.cost_cells.is_finite() && (0.0..=MAX_ENTRY_COST_CELLS).contains(&self.cost_cells))
        {
            return Err(NavError::InvalidParameter {
                name: "unknown_space.cost_cells",
                reason: format!(
                    "must be finite and in [0, {MAX_ENTRY_COST_CELLS}], got {}",
                    self.cost_cells
                ),
            });
        }
        Ok(())
    }
}

/// One cell as the robot has seen it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub(crate) enum Seen {
    Unknown,
    Free,
    Occupied,
}

/// The seen state of every cell of a navigator's map.
#[derive(Debug, Clone)]
pub(crate) struct OccupancyLayer {
    width: usize,
    height: usize,
    resolution_m: f64,
    origin: Point2,
    seen: Vec<Seen>,
    unknown: usize,
}

impl OccupancyLayer {
    /// The layer of `map` as handed to the navigator (before its unknown cells are resolved to
    /// free for planning).
    pub(crate) fn new(map: &OccupancyGrid, space: &UnknownSpace) -> Self {
        let seen: Vec<Seen> = map
            .cells()
            .iter()
            .map(|s| match s {
                CellState::Occupied => Seen::Occupied,
                CellState::Unknown => Seen::Unknown,
                CellState::Free if space.blank_map => Seen::Unknown,
                CellState::Free => Seen::Free,
            })
            .collect();
        let unknown = seen.iter().filter(|&&s| s == Seen::Unknown).count();
        Self {
            width: map.width(),
            height: map.height(),
            resolution_m: map.resolution_m(),
            origin: map.origin(),
            seen,
            unknown,
        }
    }

    /// Whether `cell` (on the map) has never been seen.
    pub(crate) fn is_unknown(&self, cell: Cell) -> bool {
        cell.x < self.width
            && cell.y < self.height
            && self.seen[cell.y * self.width + cell.x] == Seen::Unknown
    }

    /// How many cells are still unknown.
    pub(crate) fn unknown_cells(&self) -> usize {
        self.unknown
    }

    /// Marks `cells` seen occupied (cells off the map are ignored).
    pub(crate) fn mark_occupied(&mut self, cells: &[Cell]) {
        for &c in cells {
            if c.x < self.width && c.y < self.height {
                let s = &mut self.seen[c.y * self.width + c.x];
                if *s == Seen::Unknown {
                    self.unknown -= 1;
                }
                *s = Seen::Occupied;
            }
        }
    }

    /// Marks seen free every unknown cell whose centre lies within `range_m` of `centre` (the
    /// sensor saw that disc whole; obstacles in it were reported as occupied cells before this
    /// call). Cost: the cells of the disc's bounding box. A non-finite or negative range clears
    /// nothing; an infinite one clears the whole map.
    pub(crate) fn clear_disc(&mut self, centre: Point2, range_m: f64) {
        if self.unknown == 0 || !centre.is_finite() || range_m.is_nan() || range_m < 0.0 {
            return;
        }
        let h = self.resolution_m;
        let (cx, cy) = (
            (centre.x - self.origin.x) / h,
            (centre.y - self.origin.y) / h,
        );
        // Bounds in cells (the disc's box, clamped to the map): float, then clamped, so an
        // infinite range is the whole map.
        let r = range_m / h;
        let lo = |c: f64| (c - r - 0.5).floor().max(0.0);
        let hi = |c: f64, n: usize| (c + r + 0.5).ceil().min(n as f64 - 1.0);
        let (x0, x1) = (lo(cx), hi(cx, self.width));
        let (y0, y1) = (lo(cy), hi(cy, self.height));
        if x1 < x0 || y1 < y0 {
            return;
        }
        let r2 = r * r;
        for y in y0 as usize..=y1 as usize {
            let dy = y as f64 + 0.5 - cy;
            let row = &mut self.seen[y * self.width..(y + 1) * self.width];
            for (x, cell) in row
                .iter_mut()
                .enumerate()
                .take(x1 as usize + 1)
                .skip(x0 as usize)
            {
                let dx = x as f64 + 0.5 - cx;
                if *cell == Seen::Unknown && dx * dx + dy * dy <= r2 {
                    *cell = Seen::Free;
                    self.unknown -= 1;
                }
            }
        }
    }
}

impl OccupancyLayer {
    /// Marks seen free every unknown cell the segment from `a` to `b` passes (the part inside
    /// the map; a segment with a non-finite end clears nothing). Cost: the cells passed.
    pub(crate) fn clear_segment(&mut self, a: Point2, b: Point2) {
        if self.unknown == 0 || !(a.is_finite() && b.is_finite()) {
            return;
        }
        let h = self.resolution_m;
        // In cell units, then clipped to [0, w) x [0, h) (Liang-Barsky).
        let (ax, ay) = ((a.x - self.origin.x) / h, (a.y - self.origin.y) / h);
        let (dx, dy) = ((b.x - a.x) / h, (b.y - a.y) / h);
        let (w, ht) = (self.width as f64, self.height as f64);
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        for (p, q) in [
            (-dx, ax),
            (dx, w - 1e-9 - ax),
            (-dy, ay),
            (dy, ht - 1e-9 - ay),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
            }
        }
        if t0 > t1 {
            return;
        }
        let cell = |t: f64| {
            Cell::new(
                ((ax + t * dx).floor().max(0.0) as usize).min(self.width - 1),
                ((ay + t * dy).floor().max(0.0) as usize).min(self.height - 1),
            )
        };
        let (width, seen, unknown) = (self.width, &mut self.seen, &mut self.unknown);
        supercover(cell(t0), cell(t1), |x, y| {
            let s = &mut seen[y as usize * width + x as usize];
            if *s == Seen::Unknown {
                *s = Seen::Free;
                *unknown -= 1;
            }
            true
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map() -> OccupancyGrid {
        let mut g = OccupancyGrid::new(10, 6, 0.5, Point2::new(-1.0, 2.0)).unwrap();
        g.set(Cell::new(3, 3), CellState::Occupied).unwrap();
        g.set(Cell::new(8, 1), CellState::Unknown).unwrap();
        g
    }

    #[test]
    fn the_map_says_what_is_unknown_and_a_blank_map_is_all_unknown_but_its_obstacles() {
        let g = map();
        let known = OccupancyLayer::new(&g, &UnknownSpace::default());
        assert_eq!(known.unknown_cells(), 1);
        assert!(known.is_unknown(Cell::new(8, 1)));
        assert!(!known.is_unknown(Cell::new(0, 0)));
        let blank = OccupancyLayer::new(
            &g,
            &UnknownSpace {
                blank_map: true,
                ..UnknownSpace::default()
            },
        );
        assert_eq!(blank.unknown_cells(), 59);
        assert!(!blank.is_unknown(Cell::new(3, 3)));
        assert!(!blank.is_unknown(Cell::new(10, 0)), "off the map");
    }

    #[test]
    fn clearing_takes_exactly_the_cells_whose_centres_are_within_range() {
        let g = map();
        let space = UnknownSpace {
            blank_map: true,
            ..UnknownSpace::default()
        };
        let mut layer = OccupancyLayer::new(&g, &space);
        let centre = Point2::new(0.6, 3.3);
        layer.mark_occupied(&[Cell::new(4, 2)]);
        layer.clear_disc(centre, 1.1);
        let mut unknown = 0;
        for y in 0..6 {
            for x in 0..10 {
                let c = Cell::new(x, y);
                let d = g.world_from_cell(c).distance(centre);
                let expect_unknown =
                    g.state(c) != Some(CellState::Occupied) && c != Cell::new(4, 2) && d > 1.1;
                assert_eq!(layer.is_unknown(c), expect_unknown, "{c} at {d}");
                unknown += usize::from(expect_unknown);
            }
        }
        assert_eq!(layer.unknown_cells(), unknown);
        // Nothing for a bad centre or range; everything for an infinite range.
        let before = layer.unknown_cells();
        layer.clear_disc(Point2::new(f64::NAN, 0.0), 5.0);
        layer.clear_disc(centre, f64::NAN);
        layer.clear_disc(centre, -1.0);
        assert_eq!(layer.unknown_cells(), before);
        layer.clear_disc(Point2::new(100.0, 100.0), 1.0);
        assert_eq!(layer.unknown_cells(), before, "a disc off the map");
        layer.clear_disc(centre, f64::INFINITY);
        assert_eq!(layer.unknown_cells(), 0);
    }

    #[test]
    fn a_segment_clears_the_cells_it_passes_inside_the_map() {
        let g = OccupancyGrid::new(10, 6, 0.5, Point2::new(-1.0, 2.0)).unwrap();
        let space = UnknownSpace {
            blank_map: true,
            ..UnknownSpace::default()
        };
        let mut layer = OccupancyLayer::new(&g, &space);
        // Along row 1 (y in [2.5, 3.0)), from x = -0.9 to 1.1: cells 0..=4.
        layer.clear_segment(Point2::new(-0.9, 2.75), Point2::new(1.1, 2.75));
        for x in 0..10 {
            assert_eq!(layer.is_unknown(Cell::new(x, 1)), x > 4, "cell {x}");
        }
        assert_eq!(layer.unknown_cells(), 60 - 5);
        // Clipped: a segment from far outside crosses the top row only inside the map.
        layer.clear_segment(Point2::new(-50.0, 4.75), Point2::new(50.0, 4.75));
        assert!((0..10).all(|x| !layer.is_unknown(Cell::new(x, 5))));
        assert_eq!(layer.unknown_cells(), 60 - 15);
        // Wholly outside, or not finite: nothing.
        layer.clear_segment(Point2::new(-50.0, 0.0), Point2::new(50.0, 0.0));
        layer.clear_segment(Point2::new(f64::NAN, 3.0), Point2::new(1.0, 3.0));
        assert_eq!(layer.unknown_cells(), 60 - 15);
    }

    #[test]
    fn a_bad_cost_is_refused_by_name() {
        for bad in [f64::NAN, -1.0, f64::INFINITY, 1e6] {
            let e = UnknownSpace {
                cost_cells: bad,
                blank_map: false,
            }
            .validate()
            .unwrap_err();
            assert!(e.to_string().contains("unknown_space.cost_cells"), "{e}");
        }
    }
}
