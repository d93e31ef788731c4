//! Traditional and improved A* as one configurable grid planner.
//!
//! Traditional A* is the kernel alone; improved A* adds the safety distance matrix (eqs 4-7), the
//! key turning node extraction (section 2.2) and, in the safenav profile, a hard limit that keeps
//! the robot disc off obstacles. Each part is an option, so the paper's ablation (Fig. 5) is a
//! matter of switching them.

use std::sync::OnceLock;
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::clearance::ClearanceMap;
use crate::global::astar::{
    Heuristic, PenaltyMode, SearchBudget, SearchGraph, SearchStatus, SearchWorkspace, search,
};
use crate::global::endpoint::{check_cell, check_endpoint};
use crate::global::plan::{GlobalPlanner, Plan, PlanError};
use crate::global::safety::{
    SafetyCheck, SafetyCost, SafetyMatrixParams, derived_weight_a, derived_window_d, risk_region,
    update_risk_map,
};
use crate::global::turning::{KeyNodeRule, TurningBuffers, key_turning_nodes_into};
use crate::grid::{Cell, CellRect, CellState, OccupancyGrid};
use crate::profile::Profile;

mod entry_cost;
pub use entry_cost::MAX_ENTRY_COST_CELLS;

/// The largest safety weight `a` (cells of cost) a planner accepts, given or derived.
pub const MAX_WEIGHT_A: f64 = 1e12;

/// Everything that configures a grid planner.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GridPlannerParams {
    /// `H(n)`.
    pub heuristic: Heuristic,
    /// Allow a diagonal move past a blocked orthogonal neighbour (touching its corner).
    pub allow_corner_cutting: bool,
    /// Expansion / time limits.
    pub budget: SearchBudget,
    /// Safety distance `L` (m): the robot radius for a round robot (eqs 6-7, key node rule).
    pub safety_distance_m: f64,
    /// Radius of the robot's disc footprint (m).
    pub robot_radius_m: f64,
    /// The safety distance matrix, or `None` for none.
    pub safety_matrix: Option<SafetyMatrixParams>,
    /// Key turning node extraction, or `None` to return every cell of the grid path.
    pub key_nodes: Option<KeyNodeRule>,
    /// Make cells whose clearance is below `robot_radius_m` impassable.
    pub radius_limit: bool,
}

impl GridPlannerParams {
    /// Traditional A*: the kernel alone (Euclidean heuristic in the paper profile, octile in
    /// safenav's; both optimal), no corner cutting.
    pub fn traditional(profile: Profile) -> Self {
        Self {
            heuristic: match profile {
                Profile::Paper => Heuristic::Euclidean,
                Profile::Safenav => Heuristic::Octile,
            },
            allow_corner_cutting: false,
            budget: SearchBudget::default(),
            safety_distance_m: 0.2,
            robot_radius_m: 0.05,
            safety_matrix: None,
            key_nodes: None,
            radius_limit: false,
        }
    }

    /// Improved A* in `profile`: paper = priority cost, corner check, plain key nodes;
    /// safenav = accumulated cost, clearance check, clearance-preserving key nodes, radius limit.
    pub fn improved(profile: Profile) -> Self {
        let base = Self::traditional(profile);
        match profile {
            Profile::Paper => Self {
                safety_matrix: Some(SafetyMatrixParams {
                    weight_a: None,
                    window_d: None,
                    cost: SafetyCost::Priority,
                    check: SafetyCheck::Corners,
                }),
                key_nodes: Some(KeyNodeRule::Plain),
                ..base
            },
            Profile::Safenav => Self {
                safety_matrix: Some(SafetyMatrixParams {
                    weight_a: None,
                    window_d: None,
                    cost: SafetyCost::Accumulated,
                    check: SafetyCheck::Clearance,
                }),
                key_nodes: Some(KeyNodeRule::ClearancePreserving),
                radius_limit: true,
                ..base
            },
        }
    }

    fn validate(&self) -> Result<(), PlanError> {
        let bad = |name, reason: String| Err(PlanError::InvalidParameter { name, reason });
        if !(self.safety_distance_m.is_finite() && self.safety_distance_m > 0.0) {
            return bad(
                "safety_distance_m",
                format!(
                    "must be a finite number > 0, got {}",
                    self.safety_distance_m
                ),
            );
        }
        if !(self.robot_radius_m.is_finite() && self.robot_radius_m >= 0.0) {
            return bad(
                "robot_radius_m",
                format!("must be a finite number >= 0, got {}", self.robot_radius_m),
            );
        }
        if self.budget.max_expansions == Some(0) {
            return bad("max_expansions", "must be at least 1".into());
        }
        if let Some(sm) = &self.safety_matrix {
            if let Some(a) = sm.weight_a
                && !(a.is_finite() && a >= 0.0)
            {
                return bad("weight_a", format!("must be a finite number >= 0, got {a}"));
            }
            if let Some(d) = sm.window_d
                && (d < 3 || d % 2 == 0)
            {
                return bad("window_d", format!("must be odd and at least 3, got {d}"));
            }
        }
        Ok(())
    }
}

/// The safety term as resolved for one map.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ResolvedSafety {
    /// Weight `a` (cells of cost).
    pub weight_a: f64,
    /// Window size `d` (cells).
    pub window_d: usize,
}

/// A grid planner bound to one map: traditional or improved A* depending on its parameters.
///
/// Construction precomputes, once per map, the risk map `S(n)`, the passability and the search
/// buffers (O(cells)), and the clearance only when the search reads it (radius limit, clearance
/// check, clearance-preserving key nodes; otherwise on the first [`GridPlanner::clearance`]
/// call); each query then costs one A* search plus the key node extraction, and
/// [`GridPlanner::plan_into`] makes it allocation-free once warm. New obstacles are folded in
/// with [`GridPlanner::add_obstacle_cells`] at the cost of the region they change.
#[derive(Debug, Clone)]
pub struct GridPlanner {
    name: String,
    params: GridPlannerParams,
    grid: OccupancyGrid,
    /// Computed at construction when the search needs it (radius limit, clearance check,
    /// clearance-preserving key nodes), else on the first [`GridPlanner::clearance`] call.
    clearance: OnceLock<ClearanceMap>,
    graph: SearchGraph,
    safety: Option<ResolvedSafety>,
    buffers: QueryBuffers,
    /// Row-major costs of entering each cell added by [`GridPlanner::add_entry_cost`] (empty
    /// for none); kept here so that safety-term updates keep them.
    entry_cost: Vec<f64>,
}

/// A grid planner's per-query buffers: the search's workspace and the key node extraction's
/// scratch. A planner has its own; [`GridPlanner::swap_buffers`] lends it others.
#[derive(Debug, Clone, Default)]
pub struct QueryBuffers {
    workspace: SearchWorkspace,
    turning: TurningBuffers,
    /// The indices of the path's cells kept as waypoints.
    keep: Vec<usize>,
}

impl GridPlanner {
    /// A planner for `grid`. `name` is how reports refer to it.
    pub fn new(
        name: impl Into<String>,
        grid: &OccupancyGrid,
        params: GridPlannerParams,
    ) -> Result<Self, PlanError> {
        params.validate()?;
        let clearance = OnceLock::new();
        if Self::needs_clearance(&params) {
            let _ = clearance.set(ClearanceMap::new(grid));
        }
        Self::build(
            name.into(),
            grid,
            clearance,
            params,
            QueryBuffers::default(),
        )
    }

    /// Whether the search itself reads the clearance (else only reports do, lazily).
    fn needs_clearance(params: &GridPlannerParams) -> bool {
        params.radius_limit
            || params
                .safety_matrix
                .is_some_and(|sm| sm.check == SafetyCheck::Clearance)
            || params.key_nodes == Some(KeyNodeRule::ClearancePreserving)
    }

    /// A planner for `grid` reusing an already computed clearance of the same grid.
    pub fn with_clearance(
        name: impl Into<String>,
        grid: &OccupancyGrid,
        clearance: ClearanceMap,
        params: GridPlannerParams,
    ) -> Result<Self, PlanError> {
        Self::with_clearance_and_buffers(name, grid, clearance, params, QueryBuffers::default())
    }

    /// [`GridPlanner::with_clearance`] with `buffers` as its query buffers (sized for `grid` now,
    /// which costs nothing when they were last used on a map of its size): a caller that builds
    /// a planner per plan passes the buffers of the last one ([`GridPlanner::swap_buffers`]
    /// takes them back), and the new planner neither allocates nor grows its own.
    pub fn with_clearance_and_buffers(
        name: impl Into<String>,
        grid: &OccupancyGrid,
        clearance: ClearanceMap,
        params: GridPlannerParams,
        buffers: QueryBuffers,
    ) -> Result<Self, PlanError> {
        params.validate()?;
        if clearance.width() != grid.width() || clearance.height() != grid.height() {
            return Err(PlanError::InvalidParameter {
                name: "clearance",
                reason: "computed for a grid of another size".into(),
            });
        }
        Self::build(
            name.into(),
            grid,
            OnceLock::from(clearance),
            params,
            buffers,
        )
    }

    fn build(
        name: String,
        grid: &OccupancyGrid,
        clearance: OnceLock<ClearanceMap>,
        params: GridPlannerParams,
        mut buffers: QueryBuffers,
    ) -> Result<Self, PlanError> {
        let cells = grid.cells();
        let mut graph = match (params.radius_limit, clearance.get()) {
            (true, Some(c)) => {
                let (values, limit) = (c.values_m(), params.robot_radius_m);
                SearchGraph::new(
                    grid.width(),
                    grid.height(),
                    |i| cells[i] == CellState::Free && values[i] >= limit,
                    params.allow_corner_cutting,
                    params.heuristic,
                )
            }
            _ => SearchGraph::new(
                grid.width(),
                grid.height(),
                |i| cells[i] == CellState::Free,
                params.allow_corner_cutting,
                params.heuristic,
            ),
        };
        if let Some(sm) = params.safety_matrix {
            let weight_a = sm
                .weight_a
                .unwrap_or_else(|| derived_weight_a(grid, params.safety_distance_m));
            // Costs are sums of up to `cells` penalties: past this bound they could overflow to
            // infinity (a degenerate search that reports an infinite cost). Eq 6 gives a few
            // hundred on real maps; only an absurd `a` or a vanishing L gets here.
            if !(weight_a.is_finite() && weight_a <= MAX_WEIGHT_A) {
                return Err(PlanError::InvalidParameter {
                    name: "weight_a",
                    reason: format!(
                        "{weight_a:e} exceeds {MAX_WEIGHT_A:e} (given, or derived by eq 6 from safety_distance_m = {:e} m)",
                        params.safety_distance_m
                    ),
                });
            }
        }
        let safety = params.safety_matrix.map(|sm| {
            let resolved = ResolvedSafety {
                weight_a: sm
                    .weight_a
                    .unwrap_or_else(|| derived_weight_a(grid, params.safety_distance_m)),
                window_d: sm.window_d.unwrap_or_else(|| {
                    derived_window_d(grid.resolution_m(), params.safety_distance_m)
                }),
            };
            let mode = match sm.cost {
                SafetyCost::Priority => PenaltyMode::Priority,
                SafetyCost::Accumulated => PenaltyMode::Accumulated,
            };
            // a·S(n) straight into the search graph's (zeroed) padded penalties.
            graph.set_penalty_mode(mode);
            let (w, h) = (grid.width(), grid.height());
            let whole = CellRect {
                min: Cell::new(0, 0),
                max: Cell::new(w - 1, h - 1),
            };
            update_risk_map(
                grid,
                clearance.get(),
                sm.check,
                resolved.window_d,
                params.safety_distance_m,
                whole,
                |cell, s| {
                    if s != 0.0 {
                        graph.set_penalty_cell(cell, s * resolved.weight_a);
                    }
                },
            );
            resolved
        });
        // Sized now, with the rest of the O(cells) set-up: the first query is then as bounded by
        // a deadline as every other.
        buffers.workspace.size_for(graph.passable.len());
        Ok(Self {
            name,
            params,
            grid: grid.clone(),
            clearance,
            graph,
            safety,
            buffers,
            entry_cost: Vec::new(),
        })
    }

    /// Exchanges this planner's query buffers with `other`. A caller that builds a planner per
    /// query (a navigator replanning on a map that changed) keeps one set warm across the
    /// planners this way ([`GridPlanner::with_clearance_and_buffers`] lends them, this takes
    /// them back), instead of each new planner's first query paying for cold, freshly grown
    /// buffers (on a small map most of a replan's search time). Results do not depend on the
    /// buffers a planner has: a reused workspace answers as a fresh one (tested), and buffers
    /// sized for another map are resized at the next query.
    pub fn swap_buffers(&mut self, other: &mut QueryBuffers) {
        std::mem::swap(&mut self.buffers, other);
    }

    /// The parameters.
    pub fn params(&self) -> &GridPlannerParams {
        &self.params
    }

    /// The safety term's `a` and `d` as resolved for this map, if the matrix is on.
    pub fn safety(&self) -> Option<ResolvedSafety> {
        self.safety
    }

    /// The map's clearance (computed on the first call if the search did not need it).
    pub fn clearance(&self) -> &ClearanceMap {
        self.clearance.get_or_init(|| ClearanceMap::new(&self.grid))
    }

    /// The map.
    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    /// Marks `cells` as occupied on the planner's map and updates, only where that changes
    /// them, the clearance ([`ClearanceMap::add_obstacle_cells`]), the passability and legal
    /// moves, and the safety penalties `a·S(n)`: afterwards the planner plans exactly as one
    /// built from scratch on the new map would (property-tested). Returns the box of cells whose
    /// passability, moves or penalty may have changed (`None` if every cell was already
    /// blocked); the clearance itself may change farther out (see
    /// [`ClearanceMap::add_obstacle_cells`]).
    ///
    /// Cost: the clearance update (proportional to the region whose clearance changes) plus
    /// O(box of the added cells grown by max(L, robot radius, d / 2))), not O(map).
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] (`cells`) naming the first cell outside the map; the
    /// planner is then unchanged.
    pub fn add_obstacle_cells(&mut self, cells: &[Cell]) -> Result<Option<CellRect>, PlanError> {
        let fresh: Vec<Cell> = cells
            .iter()
            .copied()
            .filter(|&c| !self.grid.contains(c) || !self.grid.is_blocked(c))
            .collect();
        if let Some(&cell) = fresh.iter().find(|c| !self.grid.contains(**c)) {
            return Err(PlanError::InvalidParameter {
                name: "cells",
                reason: format!(
                    "cell {cell} is outside the {} x {} map",
                    self.grid.width(),
                    self.grid.height()
                ),
            });
        }
        let Some(first) = fresh.first() else {
            return Ok(None);
        };
        for &c in &fresh {
            // In the map: checked above.
            let _ = self.grid.set(c, CellState::Occupied);
        }
        let added = fresh
            .iter()
            .fold(CellRect::of_cell(*first), |r, &c| r.including(c));
        let (w, h) = (self.grid.width(), self.grid.height());
        // A clearance drops below a threshold T only within T of an added square (the added
        // squares are the only ones that got nearer): the cells around the added ones, one cell
        // of margin for the half cell between a centre and a square's edge.
        let res = self.grid.resolution_m();
        let within = |threshold_m: f64| {
            let cells = (threshold_m / res).ceil().max(0.0) as usize;
            added.expanded(cells.saturating_add(1), w, h)
        };
        // A clearance not computed yet will be computed from the updated grid when asked for.
        if let Some(c) = self.clearance.get_mut() {
            c.add_obstacle_cells(&fresh)
                .map_err(|e| PlanError::InvalidParameter {
                    name: "cells",
                    reason: e.to_string(),
                })?;
        }
        let cells = self.grid.cells();
        let passability = match (self.params.radius_limit, self.clearance.get()) {
            (true, Some(c)) => {
                let region = within(self.params.robot_radius_m);
                let (values, limit) = (c.values_m(), self.params.robot_radius_m);
                self.graph.refresh_region(region, |i| {
                    cells[i] == CellState::Free && values[i] >= limit
                });
                region
            }
            _ => {
                self.graph
                    .refresh_region(added, |i| cells[i] == CellState::Free);
                added
            }
        };
        // The moves of the cells around a passability change change too.
        let mut touched = passability.expanded(1, w, h);
        if let (Some(sm), Some(resolved)) = (self.params.safety_matrix, self.safety) {
            let clearance_region = within(self.params.safety_distance_m);
            if let Some(region) = risk_region(
                &self.grid,
                sm.check,
                resolved.window_d,
                &fresh,
                Some(clearance_region),
            ) {
                let (graph, entry) = (&mut self.graph, &self.entry_cost);
                let w = self.grid.width();
                let entry_of = |c: Cell| {
                    if entry.is_empty() {
                        0.0
                    } else {
                        entry[c.y * w + c.x]
                    }
                };
                update_risk_map(
                    &self.grid,
                    self.clearance.get(),
                    sm.check,
                    resolved.window_d,
                    self.params.safety_distance_m,
                    region,
                    |cell, s| graph.set_penalty_cell(cell, s * resolved.weight_a + entry_of(cell)),
                );
                touched = touched.union(region);
            }
        }
        Ok(Some(touched))
    }

    fn check_endpoint(&self, cell: Cell, is_start: bool) -> Result<(), PlanError> {
        if self.params.radius_limit {
            let radius = Some(self.params.robot_radius_m);
            check_endpoint(&self.grid, self.clearance(), radius, cell, is_start)
        } else {
            check_cell(&self.grid, cell, is_start)
        }
    }
}

impl GridPlanner {
    /// [`GlobalPlanner::plan`] into a caller's `plan`, reusing its vectors: once the planner's
    /// buffers and `plan`'s have grown to the queries at hand (after a warm-up query of at least
    /// that size), a query makes no heap allocation, for real-time loops. `plan` is overwritten
    /// entirely (on an error it is left as an empty not-found plan); the result is the one
    /// [`GlobalPlanner::plan`] returns.
    pub fn plan_into(&mut self, start: Cell, goal: Cell, plan: &mut Plan) -> Result<(), PlanError> {
        let t0 = Instant::now();
        plan.status = SearchStatus::NoPath;
        plan.cells.clear();
        plan.waypoints.clear();
        plan.waypoint_cells.clear();
        plan.cost = f64::INFINITY;
        plan.expansions = 0;
        plan.search_time = Duration::ZERO;
        plan.simplify_time = Duration::ZERO;
        self.check_endpoint(start, true)?;
        self.check_endpoint(goal, false)?;
        let result = search(
            &self.graph,
            &mut self.buffers.workspace,
            (start.x, start.y),
            (goal.x, goal.y),
            self.params.budget,
            t0,
            &mut plan.cells,
        );
        let search_time = t0.elapsed();
        let t1 = Instant::now();
        let cells = &plan.cells;
        match (result.status, self.params.key_nodes) {
            (SearchStatus::Found, Some(rule)) => key_turning_nodes_into(
                cells,
                &self.grid,
                self.clearance.get(),
                rule,
                self.params.safety_distance_m,
                &mut self.buffers.turning,
                &mut self.buffers.keep,
            ),
            _ => {
                self.buffers.keep.clear();
                self.buffers.keep.extend(0..cells.len());
            }
        }
        plan.waypoint_cells.extend(
            self.buffers
                .keep
                .iter()
                .filter_map(|&i| cells.get(i).copied()),
        );
        plan.waypoints.extend(
            plan.waypoint_cells
                .iter()
                .map(|&c| self.grid.world_from_cell(c)),
        );
        plan.status = result.status;
        plan.cost = result.cost;
        plan.expansions = result.expansions;
        plan.search_time = search_time;
        plan.simplify_time = t1.elapsed();
        Ok(())
    }
}

impl GlobalPlanner for GridPlanner {
    fn name(&self) -> &str {
        &self.name
    }

    fn plan(&mut self, start: Cell, goal: Cell) -> Result<Plan, PlanError> {
        let mut plan = Plan::empty();
        self.plan_into(start, goal, &mut plan)?;
        Ok(plan)
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::geometry::Point2;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(60))]
        /// After `add_obstacle_cells` the planner's graph (passability, moves, penalties) and its
        /// plans equal those of a planner built from scratch on the new map, in every preset.
        #[test]
        fn incremental_planner_equals_rebuild(
            w in 2usize..36,
            h in 2usize..36,
            density in 0.0f64..0.3,
            seed in any::<u64>(),
            batch in prop::collection::vec((0usize..36, 0usize..36), 1..6),
        ) {
            let mut state = seed | 1;
            let mut next = move || {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1u64 << 53) as f64
            };
            let mut g = OccupancyGrid::new(w, h, 0.05, Point2::default()).unwrap();
            for i in 0..w * h {
                if next() < density {
                    g.set(g.cell_at(i), CellState::Occupied).unwrap();
                }
            }
            let cells: Vec<Cell> = batch.iter().map(|&(x, y)| Cell::new(x % w, y % h)).collect();
            let mut after = g.clone();
            for &c in &cells {
                after.set(c, CellState::Occupied).unwrap();
            }
            for params in [
                GridPlannerParams::traditional(Profile::Paper),
                GridPlannerParams::improved(Profile::Paper),
                GridPlannerParams::improved(Profile::Safenav),
            ] {
                let mut inc = GridPlanner::new("p", &g, params).unwrap();
                inc.add_obstacle_cells(&cells).unwrap();
                let mut full = GridPlanner::new("p", &after, params).unwrap();
                prop_assert_eq!(inc.grid(), full.grid());
                prop_assert_eq!(inc.clearance(), full.clearance());
                prop_assert_eq!(&inc.graph.passable, &full.graph.passable);
                prop_assert_eq!(&inc.graph.moves, &full.graph.moves);
                prop_assert_eq!(&inc.graph.penalty, &full.graph.penalty);
                let (s, t) = (Cell::new(0, 0), Cell::new(w - 1, h - 1));
                let (a, b) = (inc.plan(s, t), full.plan(s, t));
                // Buffers lent by a planner of another map (used, and sized for 7 x 5 cells)
                // give the same plan, waypoints and expansions as the planner's own.
                let small = OccupancyGrid::new(7, 5, 0.05, Point2::default()).unwrap();
                let mut other = GridPlanner::new("q", &small, params).unwrap();
                let _ = other.plan(Cell::new(0, 0), Cell::new(6, 4));
                let mut lent = QueryBuffers::default();
                other.swap_buffers(&mut lent);
                let mut borrower = GridPlanner::new("p", &after, params).unwrap();
                borrower.swap_buffers(&mut lent);
                let key = |p: Plan| (p.cells, p.waypoints, p.cost.to_bits(), p.expansions);
                let c = borrower.plan(s, t);
                prop_assert_eq!(c.map(key), full.plan(s, t).map(key));
                prop_assert_eq!(a.map(|p| (p.cells, p.cost.to_bits())), b.map(|p| (p.cells, p.cost.to_bits())));
            }
        }
    }

    #[test]
    fn cells_outside_the_map_are_refused() {
        let g = OccupancyGrid::new(4, 4, 0.05, Point2::default()).unwrap();
        let mut p =
            GridPlanner::new("p", &g, GridPlannerParams::improved(Profile::Safenav)).unwrap();
        let err = p.add_obstacle_cells(&[Cell::new(4, 1)]).unwrap_err();
        assert!(matches!(
            err,
            PlanError::InvalidParameter { name: "cells", .. }
        ));
        assert_eq!(p.grid(), &g);
    }
}
