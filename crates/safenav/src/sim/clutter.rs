//! Cluttered fields from a seed: small square blocks scattered over a fine grid, a start on the
//! left side and a goal on the right, with narrow gaps that the robot's disc can just pass, and a
//! guarantee that the disc can travel from start to goal. They measure driving with no prior
//! map (every block unmapped, sensed as the robot goes) against driving with the map given.
//! No I/O.
//!
//! Deterministic and portable: every draw comes from `Xoshiro256PlusPlus` streams derived from
//! the seed (one stream per attempt), so a field depends on (seed, parameters) only.
//!
//! **Passability, exactly.** A field is accepted only when a 4-connected chain of cells joins
//! the start cell to the goal cell whose centres all have exact clearance (to the nearest block
//! square or the field's edge) of at least `c = sqrt((r + s)^2 + (h / 2)^2)`, with `r` the robot
//! radius, `s` the safety and `h` the cell side. Why that `c`: the disc centre drives the
//! straight segment from one centre `a` to its neighbour `b` (`|a - b| = h`). For any obstacle
//! point `p`, `|a + t (b - a) - p|^2 = (1 - t) |a - p|^2 + t |b - p|^2 - t (1 - t) h^2 >= c^2 -
//! h^2 / 4` for t in [0, 1], so the whole segment keeps `r + s` from every obstacle. With the
//! defaults (r 0.2 m, s 0.01 m, h 0.15 m) `c` = 0.223 m: a straight gap of three free cells
//! (0.45 m, centre clearance 0.225 m) passes, two cells (0.30 m) do not, so the 0.4 m disc
//! meets gaps it can just pass.

use std::collections::VecDeque;

use rand::RngExt as _;
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;

use crate::clearance::ClearanceMap;
use crate::geometry::{Point2, Pose2, Rect};
use crate::grid::{Cell, CellState, OccupancyGrid};
use crate::rng::stream_seed;
use crate::sim::error::SimError;

/// Largest field side in cells: bounds the memory and time of one field.
pub const MAX_CLUTTER_SIDE_CELLS: usize = 4096;

/// Parameters of [`clutter_field`]. Every field is validated; an error names it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ClutterParams {
    /// Field width (m), along x, start side to goal side; finite, > 0. Default 12.
    pub width_m: f64,
    /// Field height (m), along y; finite, > 0. Default 8.
    pub height_m: f64,
    /// Cell side (m), finite, > 0. The field has `round(width_m / resolution_m)` x
    /// `round(height_m / resolution_m)` cells, at most 4096 a side. Default 0.15.
    pub resolution_m: f64,
    /// Block side range in cells `(min, max)`, inclusive, each side drawn independently,
    /// `1 <= min <= max <= 64`. Default (1, 3): blocks of 0.15-0.45 m.
    pub block_cells: (usize, usize),
    /// Fraction of the field's cells that are occupied, in `[0, 0.5]`. Default 0.12: dense
    /// enough that the disc meets many gaps it can just pass (about 7 % of the fields drawn
    /// at 0.12 are closed for it and redrawn; 40 % at 0.15, none at 0.10).
    pub density: f64,
    /// Depth (m) of the start zone (from the left edge) and of the goal zone (from the right
    /// edge), finite, `>= endpoint_clear_m`, at most half the width. The start's and the goal's
    /// centres lie inside their zone. Default 1.2.
    pub zone_depth_m: f64,
    /// No block comes nearer than this (m) to the start's or the goal's centre, and both
    /// centres are at least this far from the field's edge; finite, at least `robot_radius_m +
    /// safety_m + resolution_m`. Default 0.5.
    pub endpoint_clear_m: f64,
    /// The robot's disc radius (m), finite, > 0. Default 0.2.
    pub robot_radius_m: f64,
    /// Extra gap (m) that the passability check keeps beyond the radius, finite, >= 0.
    /// Default 0.01.
    pub safety_m: f64,
    /// Fields drawn before giving up with an error, 1..=10000. Default 200.
    pub max_attempts: usize,
}

impl Default for ClutterParams {
    fn default() -> Self {
        Self {
            width_m: 12.0,
            height_m: 8.0,
            resolution_m: 0.15,
            block_cells: (1, 3),
            density: 0.12,
            zone_depth_m: 1.2,
            endpoint_clear_m: 0.5,
            robot_radius_m: 0.2,
            safety_m: 0.01,
            max_attempts: 200,
        }
    }
}

fn bad(name: &'static str, reason: String) -> SimError {
    SimError::InvalidParameter { name, reason }
}

impl ClutterParams {
    /// Field size in cells (after validation).
    fn size_cells(&self) -> (usize, usize) {
        (
            (self.width_m / self.resolution_m).round() as usize,
            (self.height_m / self.resolution_m).round() as usize,
        )
    }

    /// The clearance every cell centre of the passability chain must have (m): see the module
    /// docs.
    pub fn corridor_clearance_m(&self) -> f64 {
        (self.robot_radius_m + self.safety_m).hypot(0.5 * self.resolution_m)
    }

    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), SimError> {
        let finite_pos = |name, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(bad(name, format!("must be a finite number > 0, got {v}")))
            }
        };
        finite_pos("width_m", self.width_m)?;
        finite_pos("height_m", self.height_m)?;
        finite_pos("resolution_m", self.resolution_m)?;
        finite_pos("robot_radius_m", self.robot_radius_m)?;
        for (name, v) in [
            ("width_m", self.width_m / self.resolution_m),
            ("height_m", self.height_m / self.resolution_m),
        ] {
            if !(v.round() >= 4.0 && v.round() <= MAX_CLUTTER_SIDE_CELLS as f64) {
                return Err(bad(
                    name,
                    format!(
                        "gives {v:.1} cells of {} m, needs 4..={MAX_CLUTTER_SIDE_CELLS}",
                        self.resolution_m
                    ),
                ));
            }
        }
        let (lo, hi) = self.block_cells;
        if !(1 <= lo && lo <= hi && hi <= 64) {
            return Err(bad(
                "block_cells",
                format!("needs 1 <= min <= max <= 64, got ({lo}, {hi})"),
            ));
        }
        if !(self.density.is_finite() && (0.0..=0.5).contains(&self.density)) {
            return Err(bad(
                "density",
                format!("must be in [0, 0.5], got {}", self.density),
            ));
        }
        if !(self.safety_m.is_finite() && self.safety_m >= 0.0) {
            return Err(bad(
                "safety_m",
                format!("must be a finite number >= 0, got {}", self.safety_m),
            ));
        }
        let min_clear = self.robot_radius_m + self.safety_m + self.resolution_m;
        if !(self.endpoint_clear_m.is_finite() && self.endpoint_clear_m >= min_clear) {
            return Err(bad(
                "endpoint_clear_m",
                format!(
                    "must be a finite number >= robot_radius_m + safety_m + resolution_m = {min_clear} m, got {}",
                    self.endpoint_clear_m
                ),
            ));
        }
        if 2.0 * self.endpoint_clear_m > self.height_m {
            return Err(bad(
                "endpoint_clear_m",
                format!(
                    "{} m leaves no room across a field {} m high",
                    self.endpoint_clear_m, self.height_m
                ),
            ));
        }
        if !(self.zone_depth_m.is_finite()
            && self.zone_depth_m >= self.endpoint_clear_m
            && 2.0 * self.zone_depth_m <= self.width_m)
        {
            return Err(bad(
                "zone_depth_m",
                format!(
                    "must be in [endpoint_clear_m = {}, width_m / 2 = {}] m, got {}",
                    self.endpoint_clear_m,
                    0.5 * self.width_m,
                    self.zone_depth_m
                ),
            ));
        }
        if !(1..=10_000).contains(&self.max_attempts) {
            return Err(bad(
                "max_attempts",
                format!("must be in 1..=10000, got {}", self.max_attempts),
            ));
        }
        Ok(())
    }
}

/// A generated cluttered field.
#[derive(Debug, Clone, PartialEq)]
pub struct ClutterField {
    /// The seed it was generated from.
    pub seed: u64,
    /// The field with its blocks: the true world (and the map, when the map is given).
    pub grid: OccupancyGrid,
    /// Every occupied cell, row-major (row 0 at the bottom): the unmapped obstacles when the
    /// navigator gets no prior map.
    pub obstacle_cells: Vec<Cell>,
    /// Start pose: the start cell's centre, facing the goal.
    pub start: Pose2,
    /// The start's cell.
    pub start_cell: Cell,
    /// The goal (the centre of its cell).
    pub goal: Point2,
    /// The goal's cell.
    pub goal_cell: Cell,
    /// Occupied cells / all cells.
    pub density: f64,
    /// Fields drawn and rejected as impassable before this one (0 = the first was accepted).
    pub rejected_fields: usize,
    /// The clearance the passability chain kept (m), [`ClutterParams::corridor_clearance_m`].
    pub corridor_clearance_m: f64,
}

impl ClutterField {
    /// An all-free grid of the field's size: the map of a robot with no prior map.
    pub fn empty_map(&self) -> OccupancyGrid {
        let mut g = self.grid.clone();
        for &c in &self.obstacle_cells {
            // In bounds by construction: the cells came from this grid.
            let _ = g.set(c, CellState::Free);
        }
        g
    }
}

/// A cluttered field from `seed`: see the module docs. Errors on invalid `params`
/// ([`SimError::InvalidParameter`] naming the field), and when `max_attempts` drawn fields were
/// all impassable for the disc (`name` = `density`: ask for less clutter). O(max_attempts x
/// cells).
pub fn clutter_field(seed: u64, params: &ClutterParams) -> Result<ClutterField, SimError> {
    params.validate()?;
    let (w, h) = params.size_cells();
    let threshold = params.corridor_clearance_m();
    for attempt in 0..params.max_attempts {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(stream_seed(seed, attempt as u64));
        let grid = OccupancyGrid::new(w, h, params.resolution_m, Point2::default())
            .map_err(|e| bad("resolution_m", e.to_string()))?;
        let start_cell = endpoint_cell(&grid, params, false, &mut rng);
        let goal_cell = endpoint_cell(&grid, params, true, &mut rng);
        let Some(grid) = scatter_blocks(grid, params, &[start_cell, goal_cell], &mut rng) else {
            continue;
        };
        let clearance = ClearanceMap::new(&grid);
        if !disc_chain_exists(&grid, &clearance, start_cell, goal_cell, threshold) {
            continue;
        }
        let obstacle_cells: Vec<Cell> = (0..grid.len())
            .map(|i| grid.cell_at(i))
            .filter(|&c| grid.is_blocked(c))
            .collect();
        let (ps, pg) = (
            grid.world_from_cell(start_cell),
            grid.world_from_cell(goal_cell),
        );
        let yaw = (pg.y - ps.y).atan2(pg.x - ps.x);
        return Ok(ClutterField {
            seed,
            density: obstacle_cells.len() as f64 / grid.len() as f64,
            obstacle_cells,
            start: Pose2::new(ps.x, ps.y, yaw),
            start_cell,
            goal: pg,
            goal_cell,
            rejected_fields: attempt,
            corridor_clearance_m: threshold,
            grid,
        });
    }
    Err(bad(
        "density",
        format!(
            "no passable field for a {} m disc in {} attempts at density {}: lower it",
            params.robot_radius_m, params.max_attempts, params.density
        ),
    ))
}

/// A cell whose centre lies in the start zone (left) or the goal zone (right), at least
/// `endpoint_clear_m` from every edge.
fn endpoint_cell(
    grid: &OccupancyGrid,
    p: &ClutterParams,
    goal_side: bool,
    rng: &mut Xoshiro256PlusPlus,
) -> Cell {
    let r = p.resolution_m;
    // Cell index ranges whose centres ((i + 0.5) r) lie in [lo_m, hi_m].
    let range = |lo_m: f64, hi_m: f64, n: usize| {
        let lo = ((lo_m / r - 0.5).ceil().max(0.0) as usize).min(n - 1);
        let hi = ((hi_m / r - 0.5).floor().max(0.0) as usize).clamp(lo, n - 1);
        (lo, hi)
    };
    let (w, h) = (grid.width(), grid.height());
    let (x_lo, x_hi) = range(p.endpoint_clear_m, p.zone_depth_m, w);
    let (y_lo, y_hi) = range(p.endpoint_clear_m, grid.height_m() - p.endpoint_clear_m, h);
    let x = rng.random_range(x_lo..=x_hi);
    let y = rng.random_range(y_lo..=y_hi);
    Cell::new(if goal_side { w - 1 - x } else { x }, y)
}

/// Scatters blocks until `density` of the cells are occupied, never within `endpoint_clear_m`
/// of an endpoint's centre. `None` when the draws run out first (the free area left is too
/// small for the density).
fn scatter_blocks(
    mut grid: OccupancyGrid,
    p: &ClutterParams,
    endpoints: &[Cell],
    rng: &mut Xoshiro256PlusPlus,
) -> Option<OccupancyGrid> {
    let (w, h) = (grid.width(), grid.height());
    let target = (p.density * grid.len() as f64).round() as usize;
    let centres: Vec<Point2> = endpoints.iter().map(|&c| grid.world_from_cell(c)).collect();
    let (lo, hi) = p.block_cells;
    let mut occupied = 0usize;
    // Bounded: filling a fraction d of the cells with uniform draws takes about -ln(1 - d)
    // draws per cell (0.7 at the largest density, 0.5), plus the few that fall near an
    // endpoint; 8 draws per cell only runs out when the endpoint discs leave too little room.
    for _ in 0..8 * grid.len() {
        if occupied >= target {
            return Some(grid);
        }
        let bw = rng.random_range(lo..=hi).min(w);
        let bh = rng.random_range(lo..=hi).min(h);
        let x0 = rng.random_range(0..=w - bw);
        let y0 = rng.random_range(0..=h - bh);
        let block = Rect {
            min: grid.cell_rect(Cell::new(x0, y0)).min,
            max: grid.cell_rect(Cell::new(x0 + bw - 1, y0 + bh - 1)).max,
        };
        if centres
            .iter()
            .any(|&c| block.distance_to_point(c) < p.endpoint_clear_m)
        {
            continue;
        }
        for y in y0..y0 + bh {
            for x in x0..x0 + bw {
                let cell = Cell::new(x, y);
                if !grid.is_blocked(cell) {
                    // In bounds: x < x0 + bw <= w, y < y0 + bh <= h.
                    let _ = grid.set(cell, CellState::Occupied);
                    occupied += 1;
                }
            }
        }
    }
    (occupied >= target).then_some(grid)
}

/// Exact clearance of a cell centre: to the nearest blocked square and to the field's edge.
fn centre_clearance_m(grid: &OccupancyGrid, clearance: &ClearanceMap, c: Cell) -> f64 {
    let r = grid.resolution_m();
    let edge = ((c.x.min(grid.width() - 1 - c.x)) as f64 + 0.5)
        .min((c.y.min(grid.height() - 1 - c.y)) as f64 + 0.5)
        * r;
    clearance.at(c).min(edge)
}

/// Breadth-first search over 4-connected cells whose centre clearance is at least
/// `threshold_m`: whether `goal` is reachable from `start`. O(cells).
fn disc_chain_exists(
    grid: &OccupancyGrid,
    clearance: &ClearanceMap,
    start: Cell,
    goal: Cell,
    threshold_m: f64,
) -> bool {
    let ok = |c: Cell| !grid.is_blocked(c) && centre_clearance_m(grid, clearance, c) >= threshold_m;
    if !(ok(start) && ok(goal)) {
        return false;
    }
    let (w, h) = (grid.width(), grid.height());
    let mut seen = vec![false; grid.len()];
    let mut queue = VecDeque::from([start]);
    seen[grid.index(start)] = true;
    while let Some(c) = queue.pop_front() {
        if c == goal {
            return true;
        }
        let (x, y) = (c.x, c.y);
        let neighbours = [
            (x > 0).then(|| Cell::new(x - 1, y)),
            (x + 1 < w).then(|| Cell::new(x + 1, y)),
            (y > 0).then(|| Cell::new(x, y - 1)),
            (y + 1 < h).then(|| Cell::new(x, y + 1)),
        ];
        for n in neighbours.into_iter().flatten() {
            let i = grid.index(n);
            if !seen[i] && ok(n) {
                seen[i] = true;
                queue.push_back(n);
            }
        }
    }
    false
}

#[cfg(test)]
mod tests;
