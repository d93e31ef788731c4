//! The grid A* kernel (eqs 1-2): 8-connected, flat arrays, a reused generation-stamped workspace.
//!
//! `G(n)` is the accumulated path cost from the start in cells (1 straight, sqrt 2 diagonal; eq 2's
//! literal "Euclidean distance from the start" would not be A*), `H(n)` the Euclidean (paper) or
//! octile distance to the goal. Ties on `f` break toward larger `g`. A diagonal move needs both
//! orthogonally adjacent cells free unless corner cutting is allowed. Closed nodes are never
//! reopened: with a consistent heuristic and non-negative costs that is exact; with the paper's
//! priority-only safety term it is the paper's procedure.
//!
//! Time O(E log E) with E the number of pushes (at most 8 per expansion); memory O(cells), reused
//! across queries without clearing.

use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::global::bucket_queue::BucketQueue;
use crate::global::open_list::OpenEntry;
use crate::grid::{Cell, CellRect};

/// The heuristic `H(n)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Heuristic {
    /// Straight-line distance to the goal (the paper's eq 2).
    #[default]
    Euclidean,
    /// The octile distance: exact on an obstacle-free 8-connected grid, tighter than Euclidean.
    Octile,
}

/// Limits that make a search bounded for real-time use.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SearchBudget {
    /// Stop after this many expansions.
    pub max_expansions: Option<usize>,
    /// Stop once this much wall-clock time has passed since the query began (checked before the
    /// first expansion and then every 64 expansions, so a query returns within the deadline plus
    /// the time of 64 expansions and the path-independent setup).
    pub deadline: Option<Duration>,
}

/// How a per-node penalty enters the search.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum PenaltyMode {
    /// No penalty: plain A*.
    None,
    /// Added to the priority only (`F' = G + H + aS`, eq 5), not carried into `G`.
    Priority,
    /// A traversal cost of entering the node, carried into `G`.
    Accumulated,
}

/// The graph a search runs on: a padded passability mask (a one-cell blocked ring around the map
/// so neighbour reads need no bounds checks) and optional per-node penalties.
#[derive(Debug, Clone)]
pub(crate) struct SearchGraph {
    /// Width of the map in cells.
    pub width: usize,
    /// Height of the map in cells.
    pub height: usize,
    /// `width + 2`.
    pub padded_width: usize,
    /// Padded row-major passability, false on the ring.
    pub passable: Vec<bool>,
    /// Padded row-major bit mask of the legal moves out of each cell (bit k = `MOVES[k]`), with
    /// the corner rule already applied, so an expansion visits only legal neighbours.
    pub moves: Vec<u8>,
    /// Padded row-major penalty (cells of cost), or empty for none.
    pub penalty: Vec<f64>,
    /// How the penalty enters the search.
    pub mode: PenaltyMode,
    /// The heuristic.
    pub heuristic: Heuristic,
    /// Whether a diagonal may pass a blocked orthogonal neighbour.
    pub corner_cutting: bool,
}

impl SearchGraph {
    /// A graph from a row-major (unpadded) passability mask.
    pub fn new(
        width: usize,
        height: usize,
        passable: impl Fn(usize) -> bool,
        corner_cutting: bool,
        heuristic: Heuristic,
    ) -> Self {
        let pw = width + 2;
        let mut padded = vec![false; pw * (height + 2)];
        for y in 0..height {
            for x in 0..width {
                padded[(y + 1) * pw + x + 1] = passable(y * width + x);
            }
        }
        let mut graph = Self {
            width,
            height,
            padded_width: pw,
            passable: padded,
            moves: Vec::new(),
            penalty: Vec::new(),
            mode: PenaltyMode::None,
            heuristic,
            corner_cutting,
        };
        let mut moves = vec![0u8; graph.passable.len()];
        for y in 1..=height {
            let rows = &graph.passable[(y - 1) * pw..(y + 2) * pw];
            let (below, rest) = rows.split_at(pw);
            let (cur, above) = rest.split_at(pw);
            moves_row(
                below,
                cur,
                above,
                &mut moves[y * pw..(y + 1) * pw],
                corner_cutting,
            );
        }
        graph.moves = moves;
        graph
    }

    /// The legal-move mask of padded cell `i` (not on the ring) from the passability around it.
    #[inline]
    fn moves_at(&self, i: usize) -> u8 {
        let padded = &self.passable;
        if !padded[i] {
            return 0;
        }
        let pw = self.padded_width as isize;
        let free = |dx: isize, dy: isize| padded[(i as isize + dx + dy * pw) as usize];
        let mut m = 0u8;
        for (k, &(dx, dy)) in MOVES.iter().enumerate() {
            let legal = free(dx, dy)
                && (dx == 0 || dy == 0 || self.corner_cutting || (free(dx, 0) && free(0, dy)));
            if legal {
                m |= 1 << k;
            }
        }
        m
    }

    /// Re-reads the passability of the map cells in `region` (unpadded row-major index ->
    /// passable) and recomputes the legal moves there and one cell around it, whose moves
    /// depend on it. Cost O(area of `region`).
    pub fn refresh_region(&mut self, region: CellRect, passable: impl Fn(usize) -> bool) {
        let (w, h) = (self.width, self.height);
        if w == 0 || h == 0 {
            return;
        }
        let x1 = region.max.x.min(w - 1);
        let y1 = region.max.y.min(h - 1);
        for y in region.min.y..=y1 {
            for x in region.min.x..=x1 {
                let i = self.padded_index(x, y);
                self.passable[i] = passable(y * w + x);
            }
        }
        let grown = CellRect {
            min: region.min,
            max: Cell::new(x1, y1),
        }
        .expanded(1, w, h);
        for y in grown.min.y..=grown.max.y {
            for x in grown.min.x..=grown.max.x {
                let i = self.padded_index(x, y);
                self.moves[i] = self.moves_at(i);
            }
        }
    }

    /// Sets the penalty of map cell `cell` (no-op without a penalty or outside the map).
    pub fn set_penalty_cell(&mut self, cell: Cell, penalty: f64) {
        if self.mode != PenaltyMode::None && cell.x < self.width && cell.y < self.height {
            let i = self.padded_index(cell.x, cell.y);
            self.penalty[i] = penalty;
        }
    }
}

impl SearchGraph {
    /// Sets the penalty mode with every penalty 0 (then [`SearchGraph::set_penalty_cell`]).
    pub fn set_penalty_mode(&mut self, mode: PenaltyMode) {
        self.mode = mode;
        self.penalty = if mode == PenaltyMode::None {
            Vec::new()
        } else {
            vec![0.0; self.passable.len()]
        };
    }

    /// Padded index of map cell `(x, y)`.
    #[inline]
    pub fn padded_index(&self, x: usize, y: usize) -> usize {
        (y + 1) * self.padded_width + x + 1
    }
}

/// The legal-move masks of one padded row from the passability of it and its two neighbours,
/// the same as [`SearchGraph::moves_at`] cell by cell (tested), in one branch-free pass over
/// the row that the compiler can vectorise: the set-up of a large map is dominated by it.
fn moves_row(below: &[bool], cur: &[bool], above: &[bool], out: &mut [u8], corner_cutting: bool) {
    let n = cur.len();
    if n < 3 || below.len() != n || above.len() != n || out.len() != n {
        return;
    }
    let cc = corner_cutting as u8;
    for x in 1..n - 1 {
        let (l, c, r) = (cur[x - 1] as u8, cur[x] as u8, cur[x + 1] as u8);
        let (bl, b, br) = (below[x - 1] as u8, below[x] as u8, below[x + 1] as u8);
        let (al, a, ar) = (above[x - 1] as u8, above[x] as u8, above[x + 1] as u8);
        // Bit order of MOVES: (1,0) (-1,0) (0,1) (0,-1) (1,1) (-1,1) (1,-1) (-1,-1).
        let m = r
            | l << 1
            | a << 2
            | b << 3
            | (ar & (cc | (r & a))) << 4
            | (al & (cc | (l & a))) << 5
            | (br & (cc | (r & b))) << 6
            | (bl & (cc | (l & b))) << 7;
        out[x] = m * c;
    }
}

/// How a search ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SearchStatus {
    /// A path to the goal was found.
    Found,
    /// The open list ran empty: the goal is unreachable.
    NoPath,
    /// The budget ran out first.
    BudgetExhausted,
}

/// The raw result of one search (the path itself goes into a caller's buffer).
#[derive(Debug, Clone, Copy)]
pub(crate) struct SearchResult {
    pub status: SearchStatus,
    /// `G` at the goal (cells, including accumulated penalties).
    pub cost: f64,
    pub expansions: usize,
}

/// Bits of a stamp that hold the query's tag; the low three bits hold the move (index into
/// [`MOVES`]) by which the cell was last reached, so the parent needs no array of its own.
const TAG_MASK: u8 = !0b111;
/// Tag bit that marks a cell closed (the open tag has it clear).
const CLOSED_BIT: u8 = 0b1000;
/// Tags step by 16 (an open and a closed tag per query, above the three direction bits).
const TAG_STEP: u8 = 0b1_0000;

/// Search buffers reused across queries: no per-query clearing, thanks to a generation tag.
///
/// The stamps are a byte per cell apart from the costs: the test that dominates an expansion
/// ("is this neighbour closed / seen in this query?") then reads a dense array that stays in
/// cache (the 3 rows around a cell are 3 short runs of bytes), and `g` is read only for
/// neighbours already open. The parent is the stamp's move direction, written by the same
/// byte store that opens the cell, so relaxing a neighbour writes 8 bytes of `g` and 1 of stamp:
/// on a maze, whose search touches most of the map, that working set (9 bytes a cell instead
/// of 17 with a 16-byte node) is what decides the time.
#[derive(Debug, Clone, Default)]
pub struct SearchWorkspace {
    /// The current query's open tag (a multiple of [`TAG_STEP`], never 0); a cell's stamp has it
    /// in its [`TAG_MASK`] bits when opened in the current query, with [`CLOSED_BIT`] added once
    /// closed; any other tag means untouched in this query.
    generation: u8,
    stamps: Vec<u8>,
    /// `G` per padded cell, valid where the stamp carries the current tags.
    g: Vec<f64>,
    open: BucketQueue,
    ties: Vec<u32>,
}

impl SearchWorkspace {
    /// An empty workspace; it grows to the first graph it searches.
    pub fn new() -> Self {
        Self::default()
    }

    /// Sizes the buffers for a graph of `cells` (padded) cells ahead of the first query, so that
    /// no query pays the O(cells) allocation (which a deadline cannot interrupt).
    pub(crate) fn size_for(&mut self, cells: usize) {
        if self.g.len() != cells {
            self.g = vec![f64::INFINITY; cells];
            self.stamps = vec![0; cells];
            self.generation = 0;
        }
    }

    fn prepare(&mut self, cells: usize) {
        self.size_for(cells);
        // Two tags per query (open, closed); on wrap-around (every 15 queries), clear once:
        // O(cells) bytes, a small share of any query that the tags save clearing for.
        self.generation = self.generation.wrapping_add(TAG_STEP);
        if self.generation == 0 {
            self.stamps.fill(0);
            self.generation = TAG_STEP;
        }
        self.open.clear();
    }
}

const SQRT_2: f64 = std::f64::consts::SQRT_2;

/// The 8 moves as (dx, dy): straight first, then diagonal.
pub(crate) const MOVES: [(isize, isize); 8] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (-1, 1),
    (1, -1),
    (-1, -1),
];

/// The index in [`MOVES`] of each move's opposite.
const REVERSE: [u8; 8] = [1, 0, 3, 2, 7, 6, 5, 4];

/// Step cost of each move (cells).
pub(crate) const MOVE_COST: [f64; 8] = [1.0, 1.0, 1.0, 1.0, SQRT_2, SQRT_2, SQRT_2, SQRT_2];

#[inline]
fn heuristic(h: Heuristic, dx: f64, dy: f64) -> f64 {
    match h {
        Heuristic::Euclidean => dx.hypot(dy),
        Heuristic::Octile => {
            let (a, b) = (dx.abs(), dy.abs());
            a.max(b) + (SQRT_2 - 1.0) * a.min(b)
        }
    }
}

/// Exact `i / pw` for `i, pw < 2^32` by one multiply-high: an integer division is the slowest
/// instruction of an expansion, and a float reciprocal needs a saturating conversion and a
/// correction step.
#[derive(Debug, Clone, Copy)]
struct RowDivisor {
    /// `floor(2^64 / pw) + 1`.
    magic: u64,
}

impl RowDivisor {
    fn new(pw: usize) -> Self {
        debug_assert!(pw > 1 && (pw as u64) < 1 << 32);
        Self {
            magic: (u64::MAX / pw as u64).wrapping_add(1),
        }
    }

    /// `floor(i / pw)`: with `m = 2^64 / pw + e` (0 < e <= 1), `i * m / 2^64 = i / pw + i e /
    /// 2^64`, and the excess `i e / 2^64 < 2^-32 <= 1 / pw` cannot reach the next integer.
    #[inline]
    fn row(self, i: usize) -> usize {
        ((i as u128 * self.magic as u128) >> 64) as usize
    }
}

/// Expansions between two reads of the clock: small enough that a deadline is overrun by a few
/// microseconds, large enough that the clock costs nothing measurable.
const DEADLINE_POLL_EXPANSIONS: usize = 64;

/// Runs A* from `start` to `goal` (map cells, both passable: the caller checks). The path, start
/// to goal, replaces the contents of `path` (left empty unless found); `started` is when the
/// query began, the origin of the budget's deadline.
pub(crate) fn search(
    graph: &SearchGraph,
    ws: &mut SearchWorkspace,
    start: (usize, usize),
    goal: (usize, usize),
    budget: SearchBudget,
    started: Instant,
    path: &mut Vec<Cell>,
) -> SearchResult {
    path.clear();
    match graph.mode {
        PenaltyMode::None => search_mode::<0>(graph, ws, start, goal, budget, started, path),
        PenaltyMode::Priority => search_mode::<1>(graph, ws, start, goal, budget, started, path),
        PenaltyMode::Accumulated => search_mode::<2>(graph, ws, start, goal, budget, started, path),
    }
}

fn search_mode<const MODE: u8>(
    graph: &SearchGraph,
    ws: &mut SearchWorkspace,
    start: (usize, usize),
    goal: (usize, usize),
    budget: SearchBudget,
    started: Instant,
    path: &mut Vec<Cell>,
) -> SearchResult {
    let pw = graph.padded_width;
    let penalty = &graph.penalty[..];
    ws.prepare(graph.passable.len());
    let open_stamp = ws.generation;
    let closed_stamp = open_stamp | CLOSED_BIT;
    let gs = &mut ws.g[..];
    let stamps = &mut ws.stamps[..];
    let open = &mut ws.open;
    let max_expansions = budget.max_expansions.unwrap_or(usize::MAX);

    let s = graph.padded_index(start.0, start.1);
    let t = graph.padded_index(goal.0, goal.1);
    let (gx, gy) = ((goal.0 + 1) as f64, (goal.1 + 1) as f64);
    let kind = graph.heuristic;
    // Through u32 (padded coordinates are < 2^32): one conversion instruction, the same value.
    let h = |x: usize, y: usize| heuristic(kind, x as u32 as f64 - gx, y as u32 as f64 - gy);

    gs[s] = 0.0;
    stamps[s] = open_stamp;
    let (sx, sy) = (start.0 + 1, start.1 + 1);
    open.push(OpenEntry::new(
        h(sx, sy) + if MODE == 1 { penalty[s] } else { 0.0 },
        0.0,
        s as u32,
    ));

    let pwi = pw as isize;
    let rows = RowDivisor::new(pw);
    let offsets: [isize; 8] = MOVES.map(|(dx, dy)| dx + dy * pwi);
    let moves = &graph.moves[..];

    let mut expansions = 0usize;
    let mut status = SearchStatus::NoPath;
    // Successors that tie with the current minimum f wait here instead of in the heap.
    let ties = &mut ws.ties;
    ties.clear();
    let mut tie_limit = 0.0f64;
    loop {
        let i = if let Some(j) = ties.pop() {
            j as usize
        } else if let Some(entry) = open.pop_live(|j| stamps[j as usize] & TAG_MASK == closed_stamp)
        {
            tie_limit = entry.f() * (1.0 + 1e-12);
            entry.index() as usize
        } else {
            break;
        };
        if stamps[i] & TAG_MASK == closed_stamp {
            continue; // a stale duplicate
        }
        if i == t {
            status = SearchStatus::Found;
            break;
        }
        if expansions >= max_expansions {
            status = SearchStatus::BudgetExhausted;
            break;
        }
        // Polled at 0 too: the workspace's first sizing (O(cells)) may already have used it up.
        if expansions.is_multiple_of(DEADLINE_POLL_EXPANSIONS)
            && let Some(d) = budget.deadline
            && started.elapsed() >= d
        {
            status = SearchStatus::BudgetExhausted;
            break;
        }
        let stamp = stamps[i];
        stamps[i] = stamp | CLOSED_BIT;
        expansions += 1;
        let g = gs[i];
        let y = rows.row(i);
        let x = i - y * pw;

        // The move back to the cell `i` was reached from leads to a closed cell: left out
        // without reading its stamp (in a corridor, the one line of stamps it alone needs).
        let back = if i == s {
            0
        } else {
            1u8 << REVERSE[(stamp & !TAG_MASK) as usize]
        };
        let mut m = moves[i] & !back;
        while m != 0 {
            let k = m.trailing_zeros() as usize;
            m &= m - 1;
            let j = (i as isize + offsets[k]) as usize;
            let tag = stamps[j] & TAG_MASK;
            if tag == closed_stamp {
                continue;
            }
            let ng = g + MOVE_COST[k] + if MODE == 2 { penalty[j] } else { 0.0 };
            if tag != open_stamp || ng < gs[j] {
                gs[j] = ng;
                stamps[j] = open_stamp | k as u8;
                let (dx, dy) = MOVES[k];
                let hj = h(x.wrapping_add_signed(dx), y.wrapping_add_signed(dy));
                let fj = ng + hj + if MODE == 1 { penalty[j] } else { 0.0 };
                if MODE != 1 && fj <= tie_limit {
                    // A tie with the minimum (with a consistent heuristic f never decreases along
                    // an edge): it would be popped next anyway, so skip the heap. `tie_limit`
                    // allows 1e-12 relative rounding noise in g + h, which bounds the returned
                    // cost by optimal * (1 + 1e-12); distinct grid path costs differ by far more.
                    // Not in priority mode, whose per-node term makes f non-monotone.
                    ties.push(j as u32);
                } else {
                    open.push(OpenEntry::new(fj, ng, j as u32));
                }
            }
        }
    }

    if status != SearchStatus::Found {
        return SearchResult {
            status,
            cost: f64::INFINITY,
            expansions,
        };
    }
    let mut i = t;
    loop {
        path.push(Cell::new(i % pw - 1, i / pw - 1));
        if i == s {
            break;
        }
        // Back along the move that last reached `i`: to the cell it was reached from.
        i = (i as isize - offsets[(stamps[i] & !TAG_MASK) as usize]) as usize;
    }
    path.reverse();
    SearchResult {
        status,
        cost: gs[t],
        expansions,
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    /// Each move's opposite is the one [`REVERSE`] names.
    #[test]
    fn reverse_names_the_opposite_move() {
        for (k, &(dx, dy)) in MOVES.iter().enumerate() {
            assert_eq!(MOVES[REVERSE[k] as usize], (-dx, -dy), "move {k}");
        }
    }

    proptest! {
        /// The multiply-high row equals the integer division.
        #[test]
        fn row_divisor_is_exact(pw in 2usize..1 << 20, i in 0usize..u32::MAX as usize) {
            prop_assert_eq!(RowDivisor::new(pw).row(i), i / pw);
        }

        /// A workspace reused over many queries (its tags wrapping around twice, every cell's
        /// stamp left by the queries before) answers each one as a fresh workspace does: the
        /// same status, cost, path and expansions.
        #[test]
        fn reused_workspace_equals_fresh(
            cells in prop::collection::vec(prop::bool::weighted(0.75), 24 * 16),
            ends in prop::collection::vec((0usize..24, 0usize..16, 0usize..24, 0usize..16), 40),
            mode in 0u8..3,
        ) {
            let mut g = SearchGraph::new(24, 16, |i| cells[i], false, Heuristic::Octile);
            if mode > 0 {
                g.set_penalty_mode(if mode == 1 { PenaltyMode::Priority } else { PenaltyMode::Accumulated });
                for (i, &free) in cells.iter().enumerate() {
                    g.set_penalty_cell(Cell::new(i % 24, i / 24), if free { (i % 5) as f64 * 0.3 } else { 0.0 });
                }
            }
            let mut reused = SearchWorkspace::new();
            let (mut a, mut b) = (Vec::new(), Vec::new());
            for &(sx, sy, tx, ty) in &ends {
                if !cells[sy * 24 + sx] || !cells[ty * 24 + tx] {
                    continue;
                }
                let now = Instant::now();
                let r = search(&g, &mut reused, (sx, sy), (tx, ty), SearchBudget::default(), now, &mut a);
                let f = search(&g, &mut SearchWorkspace::new(), (sx, sy), (tx, ty), SearchBudget::default(), now, &mut b);
                prop_assert_eq!(r.status, f.status);
                prop_assert_eq!(r.cost.to_bits(), f.cost.to_bits());
                prop_assert_eq!(r.expansions, f.expansions);
                prop_assert_eq!(&a, &b);
                if r.status == SearchStatus::Found {
                    prop_assert_eq!(a.first(), Some(&Cell::new(sx, sy)));
                    prop_assert_eq!(a.last(), Some(&Cell::new(tx, ty)));
                }
            }
        }

        /// The row pass builds the same move masks as the cell-by-cell rule.
        #[test]
        fn row_moves_equal_cell_moves(
            w in 1usize..40,
            h in 1usize..20,
            cc in any::<bool>(),
            cells in prop::collection::vec(any::<bool>(), 800),
        ) {
            let g = SearchGraph::new(w, h, |i| cells[i % cells.len()], cc, Heuristic::Octile);
            for y in 1..=h {
                for x in 1..=w {
                    let i = y * g.padded_width + x;
                    prop_assert_eq!(g.moves[i], g.moves_at(i), "({}, {})", x, y);
                }
            }
        }
    }
}
