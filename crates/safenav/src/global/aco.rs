//! Ant colony optimisation on the grid (Ant System, Dorigo et al. 1996): the paper's ref [7] /
//! [11] baseline (section 5.1, Fig. 6(b) / 7(b), Table 2) and the global half of AC-APF (ref [20],
//! section 5.1, Tables 3-4).
//!
//! Each of `iterations` rounds sends `ants` ants from the start. An ant at cell `i` moves to a
//! legal, not yet visited neighbour `j` (8-connected, the same corner rule as A*: a diagonal
//! needs both orthogonal neighbours free) with probability proportional to `τ_ij^α η_j^β`, with
//! `η_j = 1 / d(j, goal)` the straight-line distance in cells; a legal move onto the goal is
//! always taken (its `η` is infinite). Loop avoidance: every cell an ant has entered is tabu for
//! it. Dead ends: the ant **backtracks** (it steps back along its path; the dead-end cell stays
//! tabu), so its path is always a simple path and an ant fails only when its whole reachable
//! region is exhausted. An arrived ant's path then has its detours cut out (option
//! [`AntColonyParams::remove_detours`], on by default: wherever a later cell of the path is a
//! legal move away from an earlier one, the cells between are dropped). After every round the
//! pheromone evaporates, `τ <- (1 - ρ) τ`, and each ant that reached the goal deposits `Q / L`
//! (L its length in cells) on both directions of every edge it used; an optional elitist term
//! (`elitist_weight`, off by default) reinforces the best path so far. The best path over all
//! rounds is returned.
//!
//! The returned [`Plan`] carries the grid path in `cells` and, as `waypoints`, its key turning
//! nodes under the paper's plain rule (section 2.2), the local goals of AC-APF. A goal that the
//! start cannot reach is detected first by a flood fill (O(cells)) and reported as
//! [`SearchStatus::NoPath`] without sending ants. `Plan::expansions` counts ant steps (moves and
//! backtracks, all ants), `Plan::cost` is the best length in cells.
//!
//! Complexity: each ant enters every cell at most once and leaves it at most once, so a round
//! costs O(ants x cells) in the worst case (O(ants x path length) on open maps), plus O(cells)
//! for evaporation; memory O(cells) in flat arrays reused across queries, no allocation per
//! step.

use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::clearance::ClearanceMap;
use crate::global::astar::{Heuristic, MOVE_COST, MOVES, SearchGraph, SearchStatus};
use crate::global::endpoint::{check_clearance_size, check_endpoint};
use crate::global::plan::{GlobalPlanner, Plan, PlanError};
use crate::global::rrt::check_radius;
use crate::global::turning::{KeyNodeRule, key_turning_nodes};
use crate::grid::{Cell, OccupancyGrid};
use crate::rng::{seeded, unit_f64};

/// `MOVES[OPPOSITE[k]]` is the reverse of `MOVES[k]`.
const OPPOSITE: [usize; 8] = [1, 0, 3, 2, 7, 6, 5, 4];

/// Parameters of [`AntColony`]. The paper gives none; the defaults are the usual Ant System
/// values (docs/paper-notes.md).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AntColonyParams {
    /// Ants per round (>= 1). Default 20.
    pub ants: usize,
    /// Rounds (>= 1). Default 50.
    pub iterations: usize,
    /// Pheromone exponent α (finite, >= 0). Default 1.
    pub alpha: f64,
    /// Heuristic exponent β (finite, >= 0). Default 5.
    pub beta: f64,
    /// Evaporation rate ρ per round (in `(0, 1]`). Default 0.3.
    pub evaporation: f64,
    /// Deposit `Q` (cells, finite, > 0): an ant with a path of L cells adds `Q / L`. Default 10.
    pub deposit: f64,
    /// Initial pheromone `τ0` on every edge (finite, > 0). Default 1.
    pub initial_pheromone: f64,
    /// Elitist reinforcement `e` (finite, >= 0; 0 is the plain Ant System): after every round
    /// the best path so far also receives `e Q / L_best`. Default 0.
    pub elitist_weight: f64,
    /// Allow a diagonal move past a blocked orthogonal neighbour. Default false (A*'s rule).
    pub allow_corner_cutting: bool,
    /// Before depositing, cut every detour out of an arrived ant's path: whenever a later cell
    /// of the path is a legal move away from an earlier one, the cells between are dropped
    /// (O(path length), the path stays simple and legal). Default true.
    pub remove_detours: bool,
    /// Seed of the Xoshiro256++ generator. Default 0.
    pub seed: u64,
}

impl Default for AntColonyParams {
    fn default() -> Self {
        Self {
            ants: 20,
            iterations: 50,
            alpha: 1.0,
            beta: 5.0,
            evaporation: 0.3,
            deposit: 10.0,
            initial_pheromone: 1.0,
            elitist_weight: 0.0,
            allow_corner_cutting: false,
            remove_detours: true,
            seed: 0,
        }
    }
}

impl AntColonyParams {
    /// Checks every field, naming the first bad one.
    pub fn validate(&self) -> Result<(), PlanError> {
        let bad = |name, reason: String| Err(PlanError::InvalidParameter { name, reason });
        if self.ants == 0 {
            return bad("ants", "must be at least 1".into());
        }
        if self.iterations == 0 {
            return bad("iterations", "must be at least 1".into());
        }
        for (name, v) in [
            ("alpha", self.alpha),
            ("beta", self.beta),
            ("elitist_weight", self.elitist_weight),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(name, format!("must be a finite number >= 0, got {v}"));
            }
        }
        if !(self.evaporation.is_finite() && self.evaporation > 0.0 && self.evaporation <= 1.0) {
            return bad(
                "evaporation",
                format!("must be in (0, 1], got {}", self.evaporation),
            );
        }
        for (name, v) in [
            ("deposit", self.deposit),
            ("initial_pheromone", self.initial_pheromone),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(name, format!("must be a finite number > 0, got {v}"));
            }
        }
        Ok(())
    }
}

/// The ant colony global planner bound to one map (see the module docs).
///
/// ```
/// use safenav::prelude::*;
/// use safenav::{AntColony, AntColonyParams};
///
/// let mut grid = OccupancyGrid::new(20, 20, 0.2, Point2::new(0.0, 0.0)).unwrap();
/// for y in 0..14 {
///     grid.set(Cell::new(10, y), CellState::Occupied).unwrap();
/// }
/// let params = AntColonyParams { seed: 1, ..AntColonyParams::default() };
/// let mut colony = AntColony::new(&grid, params, 0.05).unwrap();
/// let plan = colony.plan(Cell::new(2, 2), Cell::new(17, 2)).unwrap();
/// assert!(plan.found());
/// assert_eq!(plan.waypoint_cells.first(), Some(&Cell::new(2, 2)));
/// assert_eq!(plan.waypoint_cells.last(), Some(&Cell::new(17, 2)));
/// // Same seed, same path.
/// let again = AntColony::new(&grid, params, 0.05).unwrap().plan(Cell::new(2, 2), Cell::new(17, 2));
/// assert_eq!(again.unwrap().waypoints, plan.waypoints);
/// ```
#[derive(Debug, Clone)]
pub struct AntColony {
    params: AntColonyParams,
    grid: OccupancyGrid,
    clearance: ClearanceMap,
    robot_radius_m: f64,
    graph: SearchGraph,
    /// Per padded cell and move: τ.
    pheromone: Vec<f64>,
    /// Per padded cell: `η^β`.
    eta_beta: Vec<f64>,
    /// Per padded cell: the ant (generation) that last entered it.
    visited: Vec<u32>,
    /// Per padded cell: its index in the current ant's path (valid only where the path agrees).
    position: Vec<u32>,
    generation: u32,
    /// The current ant's path (padded indices) and its moves.
    stack: Vec<u32>,
    moves: Vec<u8>,
    /// Successful paths of the current round, concatenated, and (end, length) of each.
    round_moves: Vec<(u32, u8)>,
    round_paths: Vec<(usize, f64)>,
    best: Vec<u32>,
    best_per_iteration_m: Vec<f64>,
    iteration_best_m: Vec<f64>,
}

impl AntColony {
    /// A planner for `grid` with a robot disc of `robot_radius_m` (m, >= 0): cells whose
    /// clearance is below the radius are impassable.
    pub fn new(
        grid: &OccupancyGrid,
        params: AntColonyParams,
        robot_radius_m: f64,
    ) -> Result<Self, PlanError> {
        Self::with_clearance(grid, ClearanceMap::new(grid), params, robot_radius_m)
    }

    /// A planner reusing an already computed clearance of the same grid.
    pub fn with_clearance(
        grid: &OccupancyGrid,
        clearance: ClearanceMap,
        params: AntColonyParams,
        robot_radius_m: f64,
    ) -> Result<Self, PlanError> {
        params.validate()?;
        check_radius(robot_radius_m)?;
        check_clearance_size(grid, &clearance)?;
        let values = clearance.values_m();
        let blocked = clearance.blocked();
        let graph = SearchGraph::new(
            grid.width(),
            grid.height(),
            |i| !blocked[i] && values[i] >= robot_radius_m,
            params.allow_corner_cutting,
            Heuristic::Euclidean,
        );
        let padded = graph.passable.len();
        Ok(Self {
            params,
            grid: grid.clone(),
            clearance,
            robot_radius_m,
            graph,
            pheromone: vec![0.0; padded * 8],
            eta_beta: vec![0.0; padded],
            visited: vec![0; padded],
            position: vec![0; padded],
            generation: 0,
            stack: Vec::new(),
            moves: Vec::new(),
            round_moves: Vec::new(),
            round_paths: Vec::new(),
            best: Vec::new(),
            best_per_iteration_m: Vec::new(),
            iteration_best_m: Vec::new(),
        })
    }

    /// The parameters.
    pub fn params(&self) -> &AntColonyParams {
        &self.params
    }

    /// The map's clearance.
    pub fn clearance(&self) -> &ClearanceMap {
        &self.clearance
    }

    /// The robot radius (m).
    pub fn robot_radius_m(&self) -> f64 {
        self.robot_radius_m
    }

    /// Length (m) of the best path found so far after each round of the last query (infinite
    /// while none was found): never increases.
    pub fn best_length_per_iteration_m(&self) -> &[f64] {
        &self.best_per_iteration_m
    }

    /// Length (m) of the shortest path found in each round of the last query (infinite when no
    /// ant of the round arrived).
    pub fn iteration_best_length_m(&self) -> &[f64] {
        &self.iteration_best_m
    }

    fn cell_of_padded(&self, i: u32) -> Cell {
        let pw = self.graph.padded_width;
        let i = i as usize;
        Cell::new(i % pw - 1, i / pw - 1)
    }

    /// True when a flood fill over legal moves reaches `goal` from `start` (uses `visited`).
    fn reachable(&mut self, start: usize, goal: usize) -> bool {
        let generation = self.next_generation();
        let offsets = self.offsets();
        self.stack.clear();
        self.stack.push(start as u32);
        self.visited[start] = generation;
        while let Some(i) = self.stack.pop() {
            let i = i as usize;
            if i == goal {
                return true;
            }
            let m = self.graph.moves[i];
            for (k, &off) in offsets.iter().enumerate() {
                if m & (1 << k) != 0 {
                    let j = (i as isize + off) as usize;
                    if self.visited[j] != generation {
                        self.visited[j] = generation;
                        self.stack.push(j as u32);
                    }
                }
            }
        }
        false
    }

    fn offsets(&self) -> [isize; 8] {
        let pw = self.graph.padded_width as isize;
        MOVES.map(|(dx, dy)| dx + dy * pw)
    }

    fn next_generation(&mut self) -> u32 {
        if self.generation == u32::MAX {
            self.visited.iter_mut().for_each(|v| *v = 0);
            self.generation = 0;
        }
        self.generation += 1;
        self.generation
    }

    /// Cuts the detours out of the path in `stack` / `moves` (see
    /// [`AntColonyParams::remove_detours`]) and returns its new length (cells).
    fn remove_detours(&mut self) -> f64 {
        let n = self.stack.len();
        for (idx, &c) in self.stack.iter().enumerate() {
            self.position[c as usize] = idx as u32;
        }
        let offsets = self.offsets();
        let (mut out, mut i) = (0usize, 0usize);
        // In place: `out <= i`, and only indices above `i` are read ahead.
        while i + 1 < n {
            let c = self.stack[i] as usize;
            self.stack[out] = c as u32;
            let (mut best_j, mut best_k) = (i + 1, self.moves[i]);
            let m = self.graph.moves[c];
            for (k, &off) in offsets.iter().enumerate() {
                if m & (1 << k) == 0 {
                    continue;
                }
                let nb = (c as isize + off) as usize;
                let j = self.position[nb] as usize;
                if j > best_j && j < n && self.stack[j] as usize == nb {
                    best_j = j;
                    best_k = k as u8;
                }
            }
            self.moves[out] = best_k;
            out += 1;
            i = best_j;
        }
        if let Some(&last) = self.stack.last() {
            self.stack[out] = last;
        }
        self.stack.truncate(out + 1);
        self.moves.truncate(out);
        self.moves.iter().map(|&k| MOVE_COST[k as usize]).sum()
    }

    /// One ant's walk; on success its path is in `stack` / `moves` and its length (cells) is
    /// returned.
    fn walk(
        &mut self,
        start: usize,
        goal: usize,
        rng: &mut rand::rngs::Xoshiro256PlusPlus,
        steps: &mut usize,
    ) -> Option<f64> {
        let generation = self.next_generation();
        let offsets = self.offsets();
        let alpha = self.params.alpha;
        self.stack.clear();
        self.moves.clear();
        self.stack.push(start as u32);
        self.visited[start] = generation;
        // The candidates of one step: their moves and the running sum of their weights.
        let mut cand = [0u8; 8];
        let mut cumulative = [0.0f64; 8];
        while let Some(&top) = self.stack.last() {
            let i = top as usize;
            if i == goal {
                // Summed once here rather than carried through backtracking (no drift).
                return Some(self.moves.iter().map(|&k| MOVE_COST[k as usize]).sum());
            }
            *steps += 1;
            let mut bits = self.graph.moves[i];
            let mut count = 0;
            let mut total = 0.0;
            let mut to_goal = None;
            while bits != 0 {
                let k = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                let j = (i as isize + offsets[k]) as usize;
                if self.visited[j] == generation {
                    continue;
                }
                if j == goal {
                    to_goal = Some(k);
                    break;
                }
                let tau = self.pheromone[i * 8 + k];
                let t = if alpha == 1.0 { tau } else { tau.powf(alpha) };
                let w = t * self.eta_beta[j];
                if w.is_finite() {
                    total += w;
                }
                cand[count] = k as u8;
                cumulative[count] = total;
                count += 1;
            }
            let chosen = if let Some(k) = to_goal {
                Some(k)
            } else if count == 0 {
                None
            } else if total > 0.0 && total.is_finite() {
                let r = unit_f64(rng) * total;
                // The first candidate whose running sum exceeds r (the last one if rounding
                // leaves r at the total).
                let at = cumulative[..count]
                    .iter()
                    .position(|&c| r < c)
                    .unwrap_or(count - 1);
                Some(cand[at] as usize)
            } else {
                // Every weight underflowed to 0: uniform among the candidates.
                let at = ((unit_f64(rng) * count as f64) as usize).min(count - 1);
                Some(cand[at] as usize)
            };
            match chosen {
                Some(k) => {
                    let j = (i as isize + offsets[k]) as usize;
                    self.visited[j] = generation;
                    self.stack.push(j as u32);
                    self.moves.push(k as u8);
                }
                None => {
                    // Dead end: step back; the cell stays tabu.
                    self.stack.pop();
                    self.moves.pop();
                }
            }
        }
        None
    }
}

impl GlobalPlanner for AntColony {
    fn name(&self) -> &str {
        "ant-colony"
    }

    fn plan(&mut self, start: Cell, goal: Cell) -> Result<Plan, PlanError> {
        let radius = Some(self.robot_radius_m);
        check_endpoint(&self.grid, &self.clearance, radius, start, true)?;
        check_endpoint(&self.grid, &self.clearance, radius, goal, false)?;
        let t0 = Instant::now();
        let p = self.params;
        let s = self.graph.padded_index(start.x, start.y);
        let g = self.graph.padded_index(goal.x, goal.y);
        self.best.clear();
        self.best_per_iteration_m.clear();
        self.iteration_best_m.clear();
        let r = self.grid.resolution_m();
        let empty = |status, search_time, expansions| Plan {
            status,
            cells: Vec::new(),
            waypoints: Vec::new(),
            waypoint_cells: Vec::new(),
            cost: f64::INFINITY,
            expansions,
            search_time,
            simplify_time: std::time::Duration::ZERO,
        };
        if !self.reachable(s, g) {
            return Ok(empty(SearchStatus::NoPath, t0.elapsed(), 0));
        }
        // η^β of every cell for this goal.
        let pw = self.graph.padded_width;
        for (i, e) in self.eta_beta.iter_mut().enumerate() {
            let (x, y) = ((i % pw) as f64, (i / pw) as f64);
            let (gx, gy) = ((g % pw) as f64, (g / pw) as f64);
            let d = ((x - gx).powi(2) + (y - gy).powi(2)).sqrt();
            *e = if d > 0.0 { d.powf(-p.beta) } else { 1.0 };
        }
        self.pheromone.fill(p.initial_pheromone);
        let mut rng = seeded(p.seed);
        let mut steps = 0usize;
        let mut best_len = f64::INFINITY;
        for _ in 0..p.iterations {
            self.round_moves.clear();
            self.round_paths.clear();
            let mut round_best = f64::INFINITY;
            for _ in 0..p.ants {
                let Some(mut len) = self.walk(s, g, &mut rng, &mut steps) else {
                    continue;
                };
                if p.remove_detours {
                    len = self.remove_detours();
                }
                for (&cell, &k) in self.stack.iter().zip(&self.moves) {
                    self.round_moves.push((cell, k));
                }
                self.round_paths.push((self.round_moves.len(), len));
                round_best = round_best.min(len);
                if len < best_len {
                    best_len = len;
                    self.best.clear();
                    self.best.extend_from_slice(&self.stack);
                }
            }
            let keep = 1.0 - p.evaporation;
            self.pheromone.iter_mut().for_each(|t| *t *= keep);
            let offsets = self.offsets();
            let mut from = 0;
            for &(end, len) in &self.round_paths {
                let add = p.deposit / len.max(1.0);
                for &(cell, k) in &self.round_moves[from..end] {
                    let (i, k) = (cell as usize, k as usize);
                    let j = (i as isize + offsets[k]) as usize;
                    self.pheromone[i * 8 + k] += add;
                    self.pheromone[j * 8 + OPPOSITE[k]] += add;
                }
                from = end;
            }
            if p.elitist_weight > 0.0 && best_len.is_finite() {
                let add = p.elitist_weight * p.deposit / best_len.max(1.0);
                for w in self.best.windows(2) {
                    let (i, j) = (w[0] as usize, w[1] as usize);
                    if let Some(k) = offsets.iter().position(|&o| i as isize + o == j as isize) {
                        self.pheromone[i * 8 + k] += add;
                        self.pheromone[j * 8 + OPPOSITE[k]] += add;
                    }
                }
            }
            self.iteration_best_m.push(round_best * r);
            self.best_per_iteration_m.push(best_len * r);
        }
        let search_time = t0.elapsed();
        if self.best.is_empty() {
            // Cannot happen after a successful flood fill (ants backtrack), but stay honest.
            return Ok(empty(SearchStatus::NoPath, search_time, steps));
        }
        let t1 = Instant::now();
        let cells: Vec<Cell> = self.best.iter().map(|&i| self.cell_of_padded(i)).collect();
        let keep = key_turning_nodes(
            &cells,
            &self.grid,
            &self.clearance,
            KeyNodeRule::Plain,
            self.robot_radius_m,
        );
        let waypoint_cells: Vec<Cell> =
            keep.iter().filter_map(|&i| cells.get(i).copied()).collect();
        let waypoints = waypoint_cells
            .iter()
            .map(|&c| self.grid.world_from_cell(c))
            .collect();
        Ok(Plan {
            status: SearchStatus::Found,
            cells,
            waypoints,
            waypoint_cells,
            cost: best_len,
            expansions: steps,
            search_time,
            simplify_time: t1.elapsed(),
        })
    }
}

#[cfg(test)]
#[path = "aco_tests.rs"]
mod tests;
