//! Jump point search (Harabor & Grastien 2011), block-based (2014): exact shortest paths on the
//! uniform-cost 8-connected grid without corner cutting, the same problem as traditional A*
//! (costs 1 and sqrt 2, a diagonal move needs both orthogonal neighbours free), expanding only
//! the jump points instead of every cell.
//!
//! Straight jumps scan 64 cells per step over rows of bits ([`BitRows`], one copy row-major and
//! one transposed for the columns); a diagonal jump steps one cell at a time and runs both
//! straight scans from each cell. Without corner cutting a diagonal arrival has no forced
//! neighbours; a straight arrival at `n` along `(dx, 0)` forces `(0, s)` and `(dx, s)` when the
//! cell `(x, y + s)` is free and `(x - dx, y + s)` is blocked (columns alike).
//!
//! The search is A* over the jump points with the octile heuristic (consistent), octile edge
//! costs and ties toward larger g: the cost is optimal, like traditional A*'s; the path may be a
//! different one of the optimal paths. The returned cells are the full grid path (consecutive
//! cells adjacent), so it is a drop-in replacement for traditional A* where any optimal path
//! does. Set-up O(cells / 64) words; memory 16 bytes per cell for the search state, allocated
//! zeroed (the OS hands it out lazily) and reused across queries.

use std::time::{Duration, Instant};

use crate::global::astar::{SearchBudget, SearchStatus};
use crate::global::bit_rows::{BitRows, Stop};
use crate::global::bucket_queue::BucketQueue;
use crate::global::endpoint::check_cell;
use crate::global::jps_masks::{DIAGONALS, JumpMasks};
use crate::global::open_list::OpenEntry;
use crate::global::plan::{GlobalPlanner, Plan, PlanError};
use crate::grid::{Cell, OccupancyGrid};

const SQRT_2: f64 = std::f64::consts::SQRT_2;

/// Octile distance between two cells (cells of cost).
#[inline]
fn octile(ax: usize, ay: usize, bx: usize, by: usize) -> f64 {
    let (dx, dy) = (ax.abs_diff(bx) as f64, ay.abs_diff(by) as f64);
    dx.max(dy) + (SQRT_2 - 1.0) * dx.min(dy)
}

/// Expansions between two reads of the clock (as in A*).
const DEADLINE_POLL_EXPANSIONS: usize = 64;

/// Jump point search on one map: traditional A*'s optimal cost, far fewer expansions on open
/// maps. Traversable cells are the grid's free cells (no robot-radius limit).
///
/// ```
/// use safenav::{Cell, GlobalPlanner, JumpPointSearch, OccupancyGrid, Point2};
/// let grid = OccupancyGrid::new(50, 30, 0.1, Point2::default()).unwrap();
/// let mut jps = JumpPointSearch::new("jps", &grid);
/// let plan = jps.plan(Cell::new(0, 0), Cell::new(49, 10)).unwrap();
/// assert!(plan.found());
/// assert!((plan.cost - (39.0 + 10.0 * 2f64.sqrt())).abs() < 1e-9);
/// ```
#[derive(Debug, Clone)]
pub struct JumpPointSearch {
    name: String,
    grid: OccupancyGrid,
    budget: SearchBudget,
    /// Free cells row by row (line = y, bit = x), and column by column (line = x, bit = y).
    rows: BitRows,
    cols: BitRows,
    /// The goal-independent jump answers of `rows`.
    masks: JumpMasks,
    /// Per cell: `generation` when opened in the current query, `generation + 1` when closed
    /// (a byte apart from the node values, so the test that rejects most jump points reads a
    /// dense array: a quarter of a megabyte for a 512 x 512 map, which stays in cache).
    stamps: Vec<u8>,
    /// Per cell, valid when stamped: the path cost, and the parent (`u32::MAX` at the start).
    g: Vec<f64>,
    parent: Vec<u32>,
    /// Per cell, valid when stamped: the `DIRS` index of the jump that reached it ([`START`]).
    arrival: Vec<u8>,
    /// Even, from 2.
    generation: u8,
    open: BucketQueue,
    jump_points: Vec<Cell>,
}

impl JumpPointSearch {
    /// A planner for `grid` (unknown cells blocked); `name` is how reports refer to it.
    pub fn new(name: impl Into<String>, grid: &OccupancyGrid) -> Self {
        let (w, h) = (grid.width(), grid.height());
        let cells = grid.cells();
        let (rows, cols) =
            BitRows::rows_and_columns(w, h, cells, |&c| c == crate::grid::CellState::Free);
        let masks = JumpMasks::new(rows.bits(), rows.words(), cols.bits(), cols.words());
        Self {
            name: name.into(),
            grid: grid.clone(),
            budget: SearchBudget::default(),
            masks,
            rows,
            cols,
            stamps: vec![0; w * h],
            g: vec![0.0; w * h],
            parent: vec![0; w * h],
            arrival: vec![0; w * h],
            generation: 0,
            open: BucketQueue::default(),
            jump_points: Vec::new(),
        }
    }

    /// The same planner with a search budget (expansions count jump points).
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for `max_expansions = 0`.
    pub fn with_budget(mut self, budget: SearchBudget) -> Result<Self, PlanError> {
        if budget.max_expansions == Some(0) {
            return Err(PlanError::InvalidParameter {
                name: "max_expansions",
                reason: "must be at least 1".into(),
            });
        }
        self.budget = budget;
        Ok(self)
    }

    /// The map.
    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    #[inline]
    fn free(&self, x: isize, y: isize) -> bool {
        // Padded coordinates: -1 and width/height are the blocked border.
        self.rows.free((y + 1) as usize, (x + 1) as usize)
    }

    /// Straight jump from `(x, y)` along `DIRS[d]` (d < 4): the jump point or the goal it
    /// reaches, if any. Off the goal's line the precomputed masks say whether there is a jump
    /// point at all, so the word scan only runs to locate one that exists.
    #[inline(always)]
    fn jump_straight(&self, x: usize, y: usize, d: usize, goal: Cell) -> Option<Cell> {
        let (dx, dy) = DIRS[d];
        let on_goal_line = if dy == 0 { goal.y == y } else { goal.x == x };
        if !on_goal_line {
            if !self.masks.jump_ahead(d, x + 1, y + 1) {
                return None;
            }
            // Known to end at a jump point: no wall to look for, only the jump point.
            return Some(if dy == 0 {
                let b = self
                    .masks
                    .locate_horizontal(d, (x + 1).wrapping_add_signed(dx), y + 1);
                Cell::new(b - 1, y)
            } else {
                let r = self
                    .masks
                    .locate_vertical(d, x + 1, (y + 1).wrapping_add_signed(dy));
                Cell::new(x, r - 1)
            });
        }
        self.scan_straight(x, y, dx, dy, goal)
    }

    /// The word scan of a straight jump from `(x, y)` along `(dx, dy)` (one of them 0): the
    /// jump point or the goal it reaches, if any. Out of line: it only runs on the goal's row
    /// or column.
    #[inline(never)]
    fn scan_straight(&self, x: usize, y: usize, dx: isize, dy: isize, goal: Cell) -> Option<Cell> {
        // In padded bit coordinates the first scanned cell is the neighbour, `b = (x + 1) + dx`.
        let (lines, line, b, dir, goal_line, goal_b) = if dy == 0 {
            (
                &self.rows,
                y + 1,
                (x + 1).wrapping_add_signed(dx),
                dx,
                goal.y + 1,
                goal.x + 1,
            )
        } else {
            (
                &self.cols,
                x + 1,
                (y + 1).wrapping_add_signed(dy),
                dy,
                goal.x + 1,
                goal.y + 1,
            )
        };
        let stop = if dir > 0 {
            lines.scan_forward(line, b)
        } else {
            lines.scan_backward(line, b)
        };
        let (q, jump) = match stop {
            Stop::Jump(q) => (q, true),
            Stop::Wall(q) => (q, false),
        };
        // The goal counts as a jump point if the scan passes it first.
        if goal_line == line {
            let reached = if dir > 0 {
                goal_b >= b && (goal_b < q || (jump && goal_b == q))
            } else {
                goal_b <= b && (goal_b > q || (jump && goal_b == q))
            };
            if reached {
                return Some(goal);
            }
        }
        if !jump {
            return None;
        }
        Some(if dy == 0 {
            Cell::new(q - 1, y)
        } else {
            Cell::new(x, q - 1)
        })
    }

    /// Diagonal jump from `(x, y)` along `DIAGONALS[i]`: the first cell on the diagonal that is
    /// the goal or from which a straight jump finds something.
    ///
    /// One precomputed bit per step says "blocked, or the next cell stops the jump"; only the
    /// (at most two) cells on the goal's row or column need the straight scans, because only
    /// there can the goal make a straight jump succeed where the masks say it fails.
    #[inline]
    fn jump_diagonal(&self, x: usize, y: usize, i: usize, goal: Cell) -> Option<Cell> {
        let (dx, dy) = DIAGONALS[i];
        let (h, v) = (if dx > 0 { 0 } else { 1 }, if dy > 0 { 2 } else { 3 });
        // The step count at which the diagonal meets the goal's row / column (MAX: never).
        let meets = |from: usize, to: usize, d: isize| {
            let s = (to as isize - from as isize) * d;
            if s > 0 { s as usize } else { usize::MAX }
        };
        let (at_row, at_col) = (meets(y, goal.y, dy), meets(x, goal.x, dx));
        let second = at_row.max(at_col);
        let mut limit = at_row.min(at_col);
        let (mut b, mut r, mut s) = (x + 1, y + 1, 0usize);
        loop {
            while s + 1 < limit && !self.masks.stop_or_blocked(i, b, r) {
                b = b.wrapping_add_signed(dx);
                r = r.wrapping_add_signed(dy);
                s += 1;
            }
            if !self.masks.can_step(i, b, r) {
                return None;
            }
            b = b.wrapping_add_signed(dx);
            r = r.wrapping_add_signed(dy);
            s += 1;
            let c = Cell::new(b - 1, r - 1);
            if s != limit {
                return Some(c); // the mask's stop
            }
            if c == goal
                || self.jump_straight(c.x, c.y, h, goal).is_some()
                || self.jump_straight(c.x, c.y, v, goal).is_some()
            {
                return Some(c);
            }
            limit = if s < second { second } else { usize::MAX };
        }
    }

    /// The directions to search from `(x, y)` reached along `DIRS[dir]` (`dir` = [`START`] at
    /// the start), as a bit mask over `DIRS`: the natural successors, plus the forced ones of a
    /// straight arrival (a free side cell whose predecessor along the arrival is blocked).
    #[inline]
    fn successors(&self, x: usize, y: usize, dir: u8) -> u8 {
        let d = dir as usize;
        if d >= 4 {
            return if d == START as usize {
                0xFF
            } else {
                NATURAL[d]
            };
        }
        let (dx, dy) = DIRS[d];
        let (x, y) = (x as isize, y as isize);
        let mut m = 1u8 << d;
        for s in [-1isize, 1] {
            let forced = if dy == 0 {
                self.free(x, y + s) && !self.free(x - dx, y + s)
            } else {
                self.free(x + s, y) && !self.free(x + s, y - dy)
            };
            if forced {
                let (side, diag) = if dy == 0 {
                    ((0, s), (dx, s))
                } else {
                    ((s, 0), (s, dy))
                };
                m |= (1 << dir_index(side)) | (1 << dir_index(diag));
            }
        }
        m
    }

    /// Queues jump point `c`, reached from the expanded node `i` (cell `n`, cost `g`) by a
    /// jump ending along `DIRS[arrival]`, unless it is closed or already queued at a cost no
    /// higher.
    #[allow(clippy::too_many_arguments)] // the search loop's state, passed to be inlined
    #[inline]
    fn relax(
        &mut self,
        i: usize,
        n: Cell,
        g: f64,
        c: Cell,
        arrival: usize,
        goal: Cell,
        (open_stamp, closed_stamp): (u8, u8),
    ) {
        let j = c.y * self.grid.width() + c.x;
        let stamp = self.stamps[j];
        if stamp == closed_stamp {
            return;
        }
        let ng = g + octile(n.x, n.y, c.x, c.y);
        if stamp != open_stamp || ng < self.g[j] {
            self.stamps[j] = open_stamp;
            self.g[j] = ng;
            self.parent[j] = i as u32;
            self.arrival[j] = arrival as u8;
            let f = ng + octile(c.x, c.y, goal.x, goal.y);
            self.open.push(OpenEntry::new(f, ng, j as u32));
        }
    }

    fn search(&mut self, start: Cell, goal: Cell, started: Instant) -> (SearchStatus, usize) {
        let w = self.grid.width();
        // Two stamps per query (open, closed); on wrap-around (every 127 queries), clear once.
        self.generation = self.generation.wrapping_add(2);
        if self.generation < 2 {
            self.stamps.fill(0);
            self.generation = 2;
        }
        let (open_stamp, closed_stamp) = (self.generation, self.generation + 1);
        let idx = |c: Cell| c.y * w + c.x;
        let rows = RowDivisor::new(w);
        self.open.clear();
        let s = idx(start);
        self.stamps[s] = open_stamp;
        self.g[s] = 0.0;
        self.parent[s] = u32::MAX;
        self.arrival[s] = START;
        self.open.push(OpenEntry::new(
            octile(start.x, start.y, goal.x, goal.y),
            0.0,
            s as u32,
        ));
        let t = idx(goal);
        let max_expansions = self.budget.max_expansions.unwrap_or(usize::MAX);
        let mut expansions = 0usize;
        loop {
            let stamps = &self.stamps;
            let Some(entry) = self.open.pop_live(|j| stamps[j as usize] == closed_stamp) else {
                break;
            };
            let i = entry.index() as usize;
            if self.stamps[i] == closed_stamp {
                continue; // a stale duplicate
            }
            if i == t {
                return (SearchStatus::Found, expansions);
            }
            if expansions >= max_expansions {
                return (SearchStatus::BudgetExhausted, expansions);
            }
            if expansions.is_multiple_of(DEADLINE_POLL_EXPANSIONS)
                && let Some(d) = self.budget.deadline
                && started.elapsed() >= d
            {
                return (SearchStatus::BudgetExhausted, expansions);
            }
            self.stamps[i] = closed_stamp;
            expansions += 1;
            let g = self.g[i];
            let y = rows.row(i);
            let n = Cell::new(i - y * w, y);
            let mut m = self.successors(n.x, n.y, self.arrival[i]);
            let stamps = (open_stamp, closed_stamp);
            while m != 0 {
                let k = m.trailing_zeros() as usize;
                m &= m - 1;
                if k < 4 {
                    if let Some(c) = self.jump_straight(n.x, n.y, k, goal) {
                        self.relax(i, n, g, c, k, goal, stamps);
                    }
                    continue;
                }
                // A diagonal: each cell where it stops is not queued itself (Harabor & Grastien
                // 2014's pruning of intermediate jump points). Queued and expanded, it would
                // only add the jump points its straight jumps find, at the same cost, and carry
                // on diagonally; so they are added here, with this node as parent (the path
                // turns at the stop, recovered from the two end points), and the diagonal
                // carries on. Diagonal arrivals have no forced neighbours without corner
                // cutting, so nothing else is lost.
                let (h, v) = STRAIGHT_OF[k];
                let mut at = n;
                while let Some(c) = self.jump_diagonal(at.x, at.y, k - 4, goal) {
                    if c == goal {
                        self.relax(i, n, g, c, k, goal, stamps);
                        break;
                    }
                    for d in [h, v] {
                        if let Some(z) = self.jump_straight(c.x, c.y, d, goal) {
                            self.relax(i, n, g, z, d, goal, stamps);
                        }
                    }
                    at = c;
                }
            }
        }
        (SearchStatus::NoPath, expansions)
    }
}

/// The 8 directions, straight first (bit k of a successor mask = `DIRS[k]`).
const DIRS: [(isize, isize); 8] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (-1, 1),
    (1, -1),
    (-1, -1),
];

/// The two straight components of each diagonal of `DIRS` (entries 0-3 unused).
const STRAIGHT_OF: [(usize, usize); 8] = {
    let mut t = [(0, 0); 8];
    let mut k = 4;
    while k < 8 {
        let (dx, dy) = DIRS[k];
        t[k] = (dir_index((dx, 0)), dir_index((0, dy)));
        k += 1;
    }
    t
};

/// The arrival "direction" of the start: every direction is searched.
const START: u8 = 8;

/// The index of `d` in `DIRS`.
const fn dir_index(d: (isize, isize)) -> usize {
    let mut k = 0;
    while k < 8 {
        if DIRS[k].0 == d.0 && DIRS[k].1 == d.1 {
            return k;
        }
        k += 1;
    }
    panic!("not a direction")
}

/// The natural successors of a diagonal arrival (no forced ones without corner cutting): both
/// components and the diagonal itself; entries 0-3 unused.
const NATURAL: [u8; 8] = {
    let mut t = [0u8; 8];
    let mut k = 4;
    while k < 8 {
        let (dx, dy) = DIRS[k];
        t[k] = (1 << dir_index((dx, 0))) | (1 << dir_index((0, dy))) | (1 << k);
        k += 1;
    }
    t
};

/// Exact `floor(i / w)` by a multiply-high, as in A*'s kernel: with `m = floor(2^64 / w) + 1`,
/// `i * m / 2^64 = i / w + i e / 2^64` (0 < e <= 1), and for `i < 2^32` the excess stays
/// below `1 / w`, so it never reaches the next integer.
#[derive(Clone, Copy)]
struct RowDivisor {
    magic: u64,
}

impl RowDivisor {
    fn new(w: usize) -> Self {
        Self {
            magic: (u64::MAX / w.max(1) as u64).wrapping_add(1),
        }
    }

    #[inline]
    fn row(self, i: usize) -> usize {
        if self.magic == 0 {
            return i; // w = 1: 2^64 wrapped to 0
        }
        ((i as u128 * self.magic as u128) >> 64) as usize
    }
}

impl GlobalPlanner for JumpPointSearch {
    fn name(&self) -> &str {
        &self.name
    }

    fn plan(&mut self, start: Cell, goal: Cell) -> Result<Plan, PlanError> {
        let t0 = Instant::now();
        check_cell(&self.grid, start, true)?;
        check_cell(&self.grid, goal, false)?;
        let (status, expansions) = self.search(start, goal, t0);
        let mut plan = Plan::empty();
        plan.status = status;
        plan.expansions = expansions;
        if status == SearchStatus::Found {
            let w = self.grid.width();
            self.jump_points.clear();
            let mut i = goal.y * w + goal.x;
            loop {
                self.jump_points.push(Cell::new(i % w, i / w));
                let p = self.parent[i];
                if p == u32::MAX {
                    break;
                }
                i = p as usize;
            }
            self.jump_points.reverse();
            // Consecutive jump points lie on one straight or diagonal line, or on a diagonal
            // then a straight line (a pruned intermediate jump point between them, where the
            // longer coordinate difference continues straight): fill in the cells, and sum the
            // step costs in path order, as A* accumulates them.
            let mut cost = 0.0;
            plan.cells.push(start);
            for pair in self.jump_points.windows(2) {
                let (a, b) = (pair[0], pair[1]);
                let (ddx, ddy) = (b.x as isize - a.x as isize, b.y as isize - a.y as isize);
                let diagonal_steps = ddx.abs().min(ddy.abs());
                let corner = Cell::new(
                    a.x.wrapping_add_signed(diagonal_steps * ddx.signum()),
                    a.y.wrapping_add_signed(diagonal_steps * ddy.signum()),
                );
                for (from, to) in [(a, corner), (corner, b)] {
                    let dx = (to.x as isize - from.x as isize).signum();
                    let dy = (to.y as isize - from.y as isize).signum();
                    let step = if dx != 0 && dy != 0 { SQRT_2 } else { 1.0 };
                    let mut c = from;
                    while c != to {
                        c = Cell::new(c.x.wrapping_add_signed(dx), c.y.wrapping_add_signed(dy));
                        plan.cells.push(c);
                        cost += step;
                    }
                }
            }
            plan.cost = cost;
            plan.waypoint_cells.clone_from(&plan.cells);
            plan.waypoints = plan
                .cells
                .iter()
                .map(|&c| self.grid.world_from_cell(c))
                .collect();
        }
        plan.search_time = t0.elapsed();
        plan.simplify_time = Duration::ZERO;
        Ok(plan)
    }
}

#[cfg(test)]
#[path = "jps_tests.rs"]
mod tests;
