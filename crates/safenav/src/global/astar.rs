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

use std::collections::BinaryHeap;
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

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
    /// Stop once this much wall-clock time has passed (checked every 256 expansions).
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
    /// Padded row-major penalty (cells of cost), or empty for none.
    pub penalty: Vec<f64>,
    /// How the penalty enters the search.
    pub mode: PenaltyMode,
    /// Allow diagonal moves past a blocked orthogonal neighbour.
    pub corner_cutting: bool,
    /// The heuristic.
    pub heuristic: Heuristic,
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
        Self {
            width,
            height,
            padded_width: pw,
            passable: padded,
            penalty: Vec::new(),
            mode: PenaltyMode::None,
            corner_cutting,
            heuristic,
        }
    }

    /// Sets per-node penalties from an unpadded row-major vector.
    pub fn set_penalty(&mut self, mode: PenaltyMode, penalty: &[f64]) {
        self.mode = mode;
        if mode == PenaltyMode::None {
            self.penalty.clear();
            return;
        }
        let pw = self.padded_width;
        self.penalty = vec![0.0; self.passable.len()];
        for y in 0..self.height {
            for x in 0..self.width {
                self.penalty[(y + 1) * pw + x + 1] = penalty[y * self.width + x];
            }
        }
    }

    /// Padded index of map cell `(x, y)`.
    #[inline]
    pub fn padded_index(&self, x: usize, y: usize) -> usize {
        (y + 1) * self.padded_width + x + 1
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

/// The raw result of one search.
#[derive(Debug, Clone)]
pub(crate) struct SearchResult {
    pub status: SearchStatus,
    /// Map cells `(x, y)` from start to goal (empty unless found).
    pub path: Vec<(usize, usize)>,
    /// `G` at the goal (cells, including accumulated penalties).
    pub cost: f64,
    pub expansions: usize,
}

#[derive(Debug, Clone, Copy)]
struct OpenEntry {
    f: f64,
    g: f64,
    index: u32,
}

impl PartialEq for OpenEntry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == std::cmp::Ordering::Equal
    }
}
impl Eq for OpenEntry {}
impl PartialOrd for OpenEntry {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for OpenEntry {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        // BinaryHeap is a max-heap: smallest f first, then largest g.
        other
            .f
            .total_cmp(&self.f)
            .then_with(|| self.g.total_cmp(&other.g))
    }
}

/// Search buffers reused across queries: no per-query clearing, thanks to a generation stamp.
#[derive(Debug, Clone, Default)]
pub struct SearchWorkspace {
    generation: u32,
    stamp: Vec<u32>,
    closed: Vec<bool>,
    g: Vec<f64>,
    parent: Vec<u32>,
    open: BinaryHeap<OpenEntry>,
}

impl SearchWorkspace {
    /// An empty workspace; it grows to the first graph it searches.
    pub fn new() -> Self {
        Self::default()
    }

    fn prepare(&mut self, cells: usize) {
        if self.stamp.len() != cells {
            self.stamp = vec![0; cells];
            self.closed = vec![false; cells];
            self.g = vec![f64::INFINITY; cells];
            self.parent = vec![u32::MAX; cells];
            self.generation = 0;
        }
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.stamp.fill(0);
            self.generation = 1;
        }
        self.open.clear();
    }

    #[inline]
    fn touch(&mut self, i: usize) {
        if self.stamp[i] != self.generation {
            self.stamp[i] = self.generation;
            self.closed[i] = false;
            self.g[i] = f64::INFINITY;
        }
    }
}

const SQRT_2: f64 = std::f64::consts::SQRT_2;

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

/// Runs A* from `start` to `goal` (map cells, both passable: the caller checks).
pub(crate) fn search(
    graph: &SearchGraph,
    ws: &mut SearchWorkspace,
    start: (usize, usize),
    goal: (usize, usize),
    budget: SearchBudget,
) -> SearchResult {
    match graph.mode {
        PenaltyMode::None => search_mode::<0>(graph, ws, start, goal, budget),
        PenaltyMode::Priority => search_mode::<1>(graph, ws, start, goal, budget),
        PenaltyMode::Accumulated => search_mode::<2>(graph, ws, start, goal, budget),
    }
}

fn search_mode<const MODE: u8>(
    graph: &SearchGraph,
    ws: &mut SearchWorkspace,
    start: (usize, usize),
    goal: (usize, usize),
    budget: SearchBudget,
) -> SearchResult {
    let pw = graph.padded_width;
    let passable = &graph.passable[..];
    let penalty = &graph.penalty[..];
    ws.prepare(passable.len());
    let started = Instant::now();
    let max_expansions = budget.max_expansions.unwrap_or(usize::MAX);

    let s = graph.padded_index(start.0, start.1);
    let t = graph.padded_index(goal.0, goal.1);
    let (gx, gy) = ((goal.0 + 1) as f64, (goal.1 + 1) as f64);
    let h = |x: usize, y: usize| heuristic(graph.heuristic, x as f64 - gx, y as f64 - gy);
    let pen = |i: usize| if MODE == 0 { 0.0 } else { penalty[i] };

    ws.touch(s);
    ws.g[s] = 0.0;
    ws.parent[s] = u32::MAX;
    let (sx, sy) = (start.0 + 1, start.1 + 1);
    ws.open.push(OpenEntry {
        f: h(sx, sy) + if MODE == 1 { pen(s) } else { 0.0 },
        g: 0.0,
        index: s as u32,
    });

    // Neighbour offsets: 4 straight, then 4 diagonal (dx, dy).
    const STRAIGHT: [(isize, isize); 4] = [(1, 0), (-1, 0), (0, 1), (0, -1)];
    const DIAGONAL: [(isize, isize); 4] = [(1, 1), (-1, 1), (1, -1), (-1, -1)];

    let mut expansions = 0usize;
    let mut status = SearchStatus::NoPath;
    while let Some(OpenEntry { g, index, .. }) = ws.open.pop() {
        let i = index as usize;
        if ws.closed[i] || g > ws.g[i] {
            continue;
        }
        if i == t {
            status = SearchStatus::Found;
            break;
        }
        if expansions >= max_expansions {
            status = SearchStatus::BudgetExhausted;
            break;
        }
        if expansions & 255 == 255
            && let Some(d) = budget.deadline
            && started.elapsed() >= d
        {
            status = SearchStatus::BudgetExhausted;
            break;
        }
        ws.closed[i] = true;
        expansions += 1;
        let (x, y) = (i % pw, i / pw);

        let mut open_side = [false; 4];
        for (k, &(dx, dy)) in STRAIGHT.iter().enumerate() {
            let j = (i as isize + dx + dy * pw as isize) as usize;
            open_side[k] = passable[j];
            if passable[j] {
                relax::<MODE>(ws, i, j, g + 1.0, x.wrapping_add_signed(dx), y.wrapping_add_signed(dy), &h, &pen);
            }
        }
        for &(dx, dy) in DIAGONAL.iter() {
            let j = (i as isize + dx + dy * pw as isize) as usize;
            if !passable[j] {
                continue;
            }
            // open_side: [+x, -x, +y, -y]
            let side_x = if dx > 0 { open_side[0] } else { open_side[1] };
            let side_y = if dy > 0 { open_side[2] } else { open_side[3] };
            if !graph.corner_cutting && !(side_x && side_y) {
                continue;
            }
            relax::<MODE>(ws, i, j, g + SQRT_2, x.wrapping_add_signed(dx), y.wrapping_add_signed(dy), &h, &pen);
        }
    }

    if status != SearchStatus::Found {
        return SearchResult {
            status,
            path: Vec::new(),
            cost: f64::INFINITY,
            expansions,
        };
    }
    let mut path = Vec::new();
    let mut i = t;
    loop {
        path.push((i % pw - 1, i / pw - 1));
        let p = ws.parent[i];
        if p == u32::MAX {
            break;
        }
        i = p as usize;
    }
    path.reverse();
    SearchResult {
        status,
        path,
        cost: ws.g[t],
        expansions,
    }
}

#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn relax<const MODE: u8>(
    ws: &mut SearchWorkspace,
    from: usize,
    to: usize,
    step_g: f64,
    x: usize,
    y: usize,
    h: &impl Fn(usize, usize) -> f64,
    pen: &impl Fn(usize) -> f64,
) {
    ws.touch(to);
    if ws.closed[to] {
        return;
    }
    let g = if MODE == 2 { step_g + pen(to) } else { step_g };
    if g < ws.g[to] {
        ws.g[to] = g;
        ws.parent[to] = from as u32;
        let f = g + h(x, y) + if MODE == 1 { pen(to) } else { 0.0 };
        ws.open.push(OpenEntry {
            f,
            g,
            index: to as u32,
        });
    }
}
