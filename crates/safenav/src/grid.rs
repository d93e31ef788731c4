//! The occupancy grid: cells, states, and the world <-> cell transforms.
//!
//! Row-major storage with row 0 at the BOTTOM (y up), like ROS `nav_msgs/OccupancyGrid`. The centre
//! of cell `(x, y)` is `origin + ((x + 0.5) r, (y + 0.5) r)`. An occupied cell is the closed square
//! of side `r` around that centre; the outside of the map counts as occupied.

use serde::{Deserialize, Serialize};

use crate::geometry::{Point2, Rect};

/// The largest grid accepted, in cells. Refusing larger sizes up front keeps a hostile header
/// ("10^9 cells") from allocating gigabytes.
pub const MAX_GRID_CELLS: usize = 1 << 28;

/// A grid cell: `x` is the column (grows right), `y` the row (grows up, row 0 at the bottom).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Cell {
    /// Column index.
    pub x: usize,
    /// Row index, 0 at the bottom.
    pub y: usize,
}

impl Cell {
    /// A cell from its column and row.
    pub const fn new(x: usize, y: usize) -> Self {
        Self { x, y }
    }
}

impl std::fmt::Display for Cell {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "({}, {})", self.x, self.y)
    }
}

/// An axis-aligned box of cells, both corners inclusive: the region an incremental update
/// touched (e.g. [`crate::ClearanceMap::add_obstacle_cells`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct CellRect {
    /// Lower-left cell (smallest column and row).
    pub min: Cell,
    /// Upper-right cell (largest column and row), inclusive.
    pub max: Cell,
}

impl CellRect {
    /// The box holding one cell.
    pub const fn of_cell(cell: Cell) -> Self {
        Self {
            min: cell,
            max: cell,
        }
    }

    /// The smallest box holding both.
    pub fn union(self, other: Self) -> Self {
        Self {
            min: Cell::new(self.min.x.min(other.min.x), self.min.y.min(other.min.y)),
            max: Cell::new(self.max.x.max(other.max.x), self.max.y.max(other.max.y)),
        }
    }

    /// The smallest box holding `self` and `cell`.
    pub fn including(self, cell: Cell) -> Self {
        self.union(Self::of_cell(cell))
    }

    /// Grown by `cells` on every side, clipped to a `width` x `height` grid.
    pub fn expanded(self, cells: usize, width: usize, height: usize) -> Self {
        Self {
            min: Cell::new(
                self.min.x.saturating_sub(cells),
                self.min.y.saturating_sub(cells),
            ),
            max: Cell::new(
                self.max
                    .x
                    .saturating_add(cells)
                    .min(width.saturating_sub(1)),
                self.max
                    .y
                    .saturating_add(cells)
                    .min(height.saturating_sub(1)),
            ),
        }
    }

    /// Whether `cell` lies in the box.
    pub fn contains(&self, cell: Cell) -> bool {
        (self.min.x..=self.max.x).contains(&cell.x) && (self.min.y..=self.max.y).contains(&cell.y)
    }

    /// Number of cells in the box.
    pub fn area(&self) -> usize {
        (self.max.x - self.min.x + 1) * (self.max.y - self.min.y + 1)
    }
}

/// What is known about one cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[repr(u8)]
pub enum CellState {
    /// Known to be free.
    #[default]
    Free = 0,
    /// Known to be occupied.
    Occupied = 1,
    /// Not known; treated as occupied by every planner unless the grid is resolved otherwise.
    Unknown = 2,
}

/// Why a grid could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GridError {
    /// Width or height is zero.
    #[error("grid has zero size ({width} x {height} cells)")]
    ZeroSize {
        /// Width in cells.
        width: usize,
        /// Height in cells.
        height: usize,
    },
    /// More cells than [`MAX_GRID_CELLS`].
    #[error("grid of {width} x {height} cells exceeds the limit of {max} cells", max = MAX_GRID_CELLS)]
    TooLarge {
        /// Width in cells.
        width: usize,
        /// Height in cells.
        height: usize,
    },
    /// The resolution is not a finite positive number.
    #[error("resolution must be a finite number > 0 m, got {0}")]
    BadResolution(f64),
    /// The origin has a non-finite coordinate.
    #[error("origin must be finite, got ({}, {})", .0.x, .0.y)]
    BadOrigin(Point2),
    /// The cell vector length does not match width x height.
    #[error("expected {expected} cells ({width} x {height}), got {actual}")]
    CellCountMismatch {
        /// Width in cells.
        width: usize,
        /// Height in cells.
        height: usize,
        /// width x height.
        expected: usize,
        /// Length supplied.
        actual: usize,
    },
    /// A cell outside the grid was addressed.
    #[error("cell {cell} is outside the {width} x {height} grid")]
    OutOfBounds {
        /// The offending cell.
        cell: Cell,
        /// Width in cells.
        width: usize,
        /// Height in cells.
        height: usize,
    },
}

/// A 2-D occupancy grid with a metric frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OccupancyGrid {
    width: usize,
    height: usize,
    resolution_m: f64,
    origin: Point2,
    cells: Vec<CellState>,
}

impl OccupancyGrid {
    /// An all-free grid of `width` x `height` cells of side `resolution_m`, whose lower-left
    /// corner is at `origin` (world metres).
    pub fn new(
        width: usize,
        height: usize,
        resolution_m: f64,
        origin: Point2,
    ) -> Result<Self, GridError> {
        Self::check_shape(width, height, resolution_m, origin)?;
        Ok(Self {
            width,
            height,
            resolution_m,
            origin,
            cells: vec![CellState::Free; width * height],
        })
    }

    /// A grid from row-major cells, row 0 at the bottom.
    pub fn from_cells(
        width: usize,
        height: usize,
        resolution_m: f64,
        origin: Point2,
        cells: Vec<CellState>,
    ) -> Result<Self, GridError> {
        Self::check_shape(width, height, resolution_m, origin)?;
        if cells.len() != width * height {
            return Err(GridError::CellCountMismatch {
                width,
                height,
                expected: width * height,
                actual: cells.len(),
            });
        }
        Ok(Self {
            width,
            height,
            resolution_m,
            origin,
            cells,
        })
    }

    /// Checks a prospective shape without allocating (loaders call this before reading pixels).
    pub fn check_shape(
        width: usize,
        height: usize,
        resolution_m: f64,
        origin: Point2,
    ) -> Result<(), GridError> {
        if width == 0 || height == 0 {
            return Err(GridError::ZeroSize { width, height });
        }
        match width.checked_mul(height) {
            Some(n) if n <= MAX_GRID_CELLS => {}
            _ => return Err(GridError::TooLarge { width, height }),
        }
        if !(resolution_m.is_finite() && resolution_m > 0.0) {
            return Err(GridError::BadResolution(resolution_m));
        }
        if !origin.is_finite() {
            return Err(GridError::BadOrigin(origin));
        }
        Ok(())
    }

    /// Width in cells.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in cells.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Always false: a grid has at least one cell.
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// Side of one cell (m).
    pub fn resolution_m(&self) -> f64 {
        self.resolution_m
    }

    /// World position of the grid's lower-left corner (m).
    pub fn origin(&self) -> Point2 {
        self.origin
    }

    /// Width of the map (m).
    pub fn width_m(&self) -> f64 {
        self.width as f64 * self.resolution_m
    }

    /// Height of the map (m).
    pub fn height_m(&self) -> f64 {
        self.height as f64 * self.resolution_m
    }

    /// The map's extent in the world frame.
    pub fn bounds(&self) -> Rect {
        Rect {
            min: self.origin,
            max: Point2::new(
                self.origin.x + self.width_m(),
                self.origin.y + self.height_m(),
            ),
        }
    }

    /// Row-major cells, row 0 at the bottom.
    pub fn cells(&self) -> &[CellState] {
        &self.cells
    }

    /// True when `cell` lies inside the grid.
    pub fn contains(&self, cell: Cell) -> bool {
        cell.x < self.width && cell.y < self.height
    }

    /// Flat index of `cell` (caller guarantees `contains(cell)`).
    #[inline]
    pub fn index(&self, cell: Cell) -> usize {
        cell.y * self.width + cell.x
    }

    /// The cell at flat index `index`.
    #[inline]
    pub fn cell_at(&self, index: usize) -> Cell {
        Cell::new(index % self.width, index / self.width)
    }

    /// State of `cell`, or `None` outside the grid.
    pub fn state(&self, cell: Cell) -> Option<CellState> {
        if self.contains(cell) {
            self.cells.get(self.index(cell)).copied()
        } else {
            None
        }
    }

    /// True unless `cell` is inside the grid and known free.
    pub fn is_blocked(&self, cell: Cell) -> bool {
        self.state(cell) != Some(CellState::Free)
    }

    /// True when the signed cell `(x, y)` is inside the grid and known free.
    #[inline]
    pub fn is_free_signed(&self, x: i64, y: i64) -> bool {
        if x < 0 || y < 0 || x as usize >= self.width || y as usize >= self.height {
            return false;
        }
        self.cells[y as usize * self.width + x as usize] == CellState::Free
    }

    /// Sets the state of `cell`.
    pub fn set(&mut self, cell: Cell, state: CellState) -> Result<(), GridError> {
        if !self.contains(cell) {
            return Err(GridError::OutOfBounds {
                cell,
                width: self.width,
                height: self.height,
            });
        }
        let i = self.index(cell);
        self.cells[i] = state;
        Ok(())
    }

    /// A copy in which every unknown cell becomes `state` (e.g. free for optimistic planning).
    pub fn with_unknown_as(&self, state: CellState) -> Self {
        let mut g = self.clone();
        for c in &mut g.cells {
            if *c == CellState::Unknown {
                *c = state;
            }
        }
        g
    }

    /// Row-major mask, true where a planner may not go (occupied or unknown).
    pub fn blocked_mask(&self) -> Vec<bool> {
        self.cells.iter().map(|&c| c != CellState::Free).collect()
    }

    /// Number of cells in `state`.
    pub fn count(&self, state: CellState) -> usize {
        self.cells.iter().filter(|&&c| c == state).count()
    }

    /// World position of the centre of `cell` (m).
    pub fn world_from_cell(&self, cell: Cell) -> Point2 {
        Point2::new(
            self.origin.x + (cell.x as f64 + 0.5) * self.resolution_m,
            self.origin.y + (cell.y as f64 + 0.5) * self.resolution_m,
        )
    }

    /// The cell containing `point_in_world`, or `None` outside the grid (or for non-finite input).
    pub fn cell_from_world(&self, point_in_world: Point2) -> Option<Cell> {
        let fx = (point_in_world.x - self.origin.x) / self.resolution_m;
        let fy = (point_in_world.y - self.origin.y) / self.resolution_m;
        if !(fx.is_finite() && fy.is_finite()) || fx < 0.0 || fy < 0.0 {
            return None;
        }
        // Both are >= 0, so truncation is `floor` (without its libm call on CPUs without
        // SSE4.1: every admissible DWA sample asks), and `fx < width` iff `floor(fx) < width`.
        if fx >= self.width as f64 || fy >= self.height as f64 {
            return None;
        }
        Some(Cell::new(fx as usize, fy as usize))
    }

    /// The closed square covered by `cell` in the world frame.
    pub fn cell_rect(&self, cell: Cell) -> Rect {
        let r = self.resolution_m;
        let min = Point2::new(
            self.origin.x + cell.x as f64 * r,
            self.origin.y + cell.y as f64 * r,
        );
        Rect {
            min,
            max: Point2::new(min.x + r, min.y + r),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn world_cell_round_trip() {
        let g = OccupancyGrid::new(4, 3, 0.5, Point2::new(-1.0, 2.0)).unwrap();
        let c = Cell::new(3, 1);
        let p = g.world_from_cell(c);
        assert_eq!(p, Point2::new(0.75, 2.75));
        assert_eq!(g.cell_from_world(p), Some(c));
        assert_eq!(g.cell_from_world(Point2::new(1.01, 2.0)), None);
        assert_eq!(g.cell_from_world(Point2::new(f64::NAN, 2.0)), None);
    }

    #[test]
    fn rejects_bad_shapes() {
        let o = Point2::default();
        assert!(matches!(
            OccupancyGrid::new(0, 3, 1.0, o),
            Err(GridError::ZeroSize { .. })
        ));
        assert!(matches!(
            OccupancyGrid::new(1 << 20, 1 << 20, 1.0, o),
            Err(GridError::TooLarge { .. })
        ));
        assert!(matches!(
            OccupancyGrid::new(2, 2, f64::NAN, o),
            Err(GridError::BadResolution(_))
        ));
        assert!(matches!(
            OccupancyGrid::from_cells(2, 2, 1.0, o, vec![CellState::Free; 3]),
            Err(GridError::CellCountMismatch { .. })
        ));
    }

    #[test]
    fn outside_is_blocked() {
        let mut g = OccupancyGrid::new(2, 2, 1.0, Point2::default()).unwrap();
        g.set(Cell::new(1, 1), CellState::Unknown).unwrap();
        assert!(!g.is_blocked(Cell::new(0, 0)));
        assert!(g.is_blocked(Cell::new(1, 1)));
        assert!(g.is_blocked(Cell::new(2, 0)));
        assert!(
            !g.with_unknown_as(CellState::Free)
                .is_blocked(Cell::new(1, 1))
        );
    }
}
