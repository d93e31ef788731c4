//! RRT, the rapidly-exploring random tree (LaValle 1998): the paper's ref [8] and its first
//! global baseline (section 5.1, Fig. 6(a) / 7(a), Table 2).
//!
//! The tree grows in continuous space over the map's rectangle. Each iteration draws a sample
//! (the goal with probability `goal_bias`, else uniform over the map), finds the nearest tree
//! node, and steers at most `step_size_m` toward the sample; the new node is kept when the whole
//! segment from its parent is valid. The search ends as soon as a new node lies within
//! `goal_tolerance_m` of the goal and the segment to the goal is valid; the goal is then added as
//! the last node. The paper's RRT is plain: no rewiring (not RRT*), no smoothing; a greedy
//! shortcut pass is available as the named option [`RrtParams::shortcut`], off by default.
//!
//! Validity is exact: a segment is valid when its exact Euclidean clearance
//! ([`ClearanceMap::segment_clearance_m`]) is at least the robot radius, and positive (so a
//! point robot may not touch an obstacle either).
//!
//! The [`Plan`]'s `waypoints` are the tree path from the start cell's centre to the goal cell's
//! centre (world metres); `cells` and `waypoint_cells` stay empty (the tree does not live on
//! cells); `expansions` counts the samples drawn and `cost` is the path length in cells. RRT
//! cannot prove that no path exists, so a failure is always [`SearchStatus::BudgetExhausted`].
//!
//! Complexity: K iterations with a linear nearest-neighbour scan over the N <= K nodes and one
//! exact segment query each, O(K (N + step / resolution)) time, O(N) memory. The 30 x 30 maps
//! need a few hundred nodes.

use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::clearance::ClearanceMap;
use crate::geometry::Point2;
use crate::global::astar::SearchStatus;
use crate::global::endpoint::{check_clearance_size, check_endpoint};
use crate::global::plan::{GlobalPlanner, Plan, PlanError};
use crate::grid::{Cell, OccupancyGrid};
use crate::metrics::path_length_m;
use crate::rng::{seeded, unit_f64};

/// Parameters of [`Rrt`]. The paper gives none; the defaults are ours (docs/paper-notes.md).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RrtParams {
    /// Largest distance a new node is placed from its nearest tree node (m, finite, > 0).
    /// Default 0.4 (two cells of the paper's 0.2 m maps).
    pub step_size_m: f64,
    /// Probability of sampling the goal instead of a uniform point (in `[0, 1]`). Default 0.1.
    pub goal_bias: f64,
    /// Samples drawn before giving up with [`SearchStatus::BudgetExhausted`] (>= 1).
    /// Default 20 000.
    pub max_iterations: usize,
    /// A node this close to the goal (m, finite, >= 0) connects to it when the segment is valid.
    /// Default 0.4 (= the default step).
    pub goal_tolerance_m: f64,
    /// Seed of the Xoshiro256++ generator. Default 0.
    pub seed: u64,
    /// After the search, replace the tree path by a greedy shortcut (from each kept node, jump to
    /// the farthest later node in valid sight). Not in the paper; default false.
    pub shortcut: bool,
}

impl Default for RrtParams {
    fn default() -> Self {
        Self {
            step_size_m: 0.4,
            goal_bias: 0.1,
            max_iterations: 20_000,
            goal_tolerance_m: 0.4,
            seed: 0,
            shortcut: false,
        }
    }
}

impl RrtParams {
    /// Checks every field, naming the first bad one.
    pub fn validate(&self) -> Result<(), PlanError> {
        let bad = |name, reason: String| Err(PlanError::InvalidParameter { name, reason });
        if !(self.step_size_m.is_finite() && self.step_size_m > 0.0) {
            return bad(
                "step_size_m",
                format!("must be a finite number > 0, got {}", self.step_size_m),
            );
        }
        if !(self.goal_bias.is_finite() && (0.0..=1.0).contains(&self.goal_bias)) {
            return bad(
                "goal_bias",
                format!("must be a probability in [0, 1], got {}", self.goal_bias),
            );
        }
        if self.max_iterations == 0 {
            return bad("max_iterations", "must be at least 1".into());
        }
        if !(self.goal_tolerance_m.is_finite() && self.goal_tolerance_m >= 0.0) {
            return bad(
                "goal_tolerance_m",
                format!(
                    "must be a finite number >= 0, got {}",
                    self.goal_tolerance_m
                ),
            );
        }
        Ok(())
    }
}

/// Checks a robot radius given to a planner constructor.
pub(crate) fn check_radius(robot_radius_m: f64) -> Result<(), PlanError> {
    if robot_radius_m.is_finite() && robot_radius_m >= 0.0 {
        Ok(())
    } else {
        Err(PlanError::InvalidParameter {
            name: "robot_radius_m",
            reason: format!("must be a finite number >= 0, got {robot_radius_m}"),
        })
    }
}

/// The RRT global planner bound to one map (see the module docs).
///
/// ```
/// use safenav::prelude::*;
/// use safenav::{Rrt, RrtParams};
///
/// let mut grid = OccupancyGrid::new(20, 20, 0.2, Point2::new(0.0, 0.0)).unwrap();
/// for y in 0..14 {
///     grid.set(Cell::new(10, y), CellState::Occupied).unwrap();
/// }
/// let params = RrtParams { seed: 3, ..RrtParams::default() };
/// let mut rrt = Rrt::new(&grid, params, 0.05).unwrap();
/// let plan = rrt.plan(Cell::new(2, 2), Cell::new(17, 2)).unwrap();
/// assert!(plan.found());
/// // Every leg of the tree's path keeps the robot's disc off the wall.
/// let clearance = ClearanceMap::new(&grid);
/// assert!(clearance.polyline_clearance_m(&plan.waypoints) >= 0.05);
/// ```
#[derive(Debug, Clone)]
pub struct Rrt {
    params: RrtParams,
    grid: OccupancyGrid,
    clearance: ClearanceMap,
    robot_radius_m: f64,
    tree_size: usize,
}

impl Rrt {
    /// A planner for `grid` with a robot disc of `robot_radius_m` (m, >= 0).
    pub fn new(
        grid: &OccupancyGrid,
        params: RrtParams,
        robot_radius_m: f64,
    ) -> Result<Self, PlanError> {
        Self::with_clearance(grid, ClearanceMap::new(grid), params, robot_radius_m)
    }

    /// A planner reusing an already computed clearance of the same grid.
    pub fn with_clearance(
        grid: &OccupancyGrid,
        clearance: ClearanceMap,
        params: RrtParams,
        robot_radius_m: f64,
    ) -> Result<Self, PlanError> {
        params.validate()?;
        check_radius(robot_radius_m)?;
        check_clearance_size(grid, &clearance)?;
        Ok(Self {
            params,
            grid: grid.clone(),
            clearance,
            robot_radius_m,
            tree_size: 0,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &RrtParams {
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

    /// Nodes in the tree of the last query (the start included).
    pub fn tree_size(&self) -> usize {
        self.tree_size
    }

    /// True when the robot disc can sweep the closed segment `a`-`b` without touching an
    /// obstacle: exact clearance at least the radius, and positive.
    pub fn segment_valid(&self, a: Point2, b: Point2) -> bool {
        let c = self.clearance.segment_clearance_m(a, b);
        c > 0.0 && c >= self.robot_radius_m
    }

    /// Greedy shortcut: from each kept node, the farthest later node in valid sight.
    fn shortcut(&self, path: &[Point2]) -> Vec<Point2> {
        let mut out = Vec::with_capacity(path.len());
        let mut i = 0;
        while let Some(&p) = path.get(i) {
            out.push(p);
            if i + 1 >= path.len() {
                break;
            }
            // i + 1 is always in sight (it is a tree edge), so the loop ends.
            let mut j = path.len() - 1;
            while j > i + 1 && !self.segment_valid(p, path[j]) {
                j -= 1;
            }
            i = j;
        }
        out
    }
}

impl GlobalPlanner for Rrt {
    fn name(&self) -> &str {
        "rrt"
    }

    fn plan(&mut self, start: Cell, goal: Cell) -> Result<Plan, PlanError> {
        let radius = Some(self.robot_radius_m);
        check_endpoint(&self.grid, &self.clearance, radius, start, true)?;
        check_endpoint(&self.grid, &self.clearance, radius, goal, false)?;
        let p = self.params;
        let t0 = Instant::now();
        let s = self.grid.world_from_cell(start);
        let g = self.grid.world_from_cell(goal);
        let bounds = self.grid.bounds();
        let mut rng = seeded(p.seed);
        let mut nodes: Vec<Point2> = vec![s];
        let mut parent: Vec<usize> = vec![0];
        let mut reached = None;
        let mut iterations = 0;
        // The root itself may already see the goal.
        if s.distance(g) <= p.goal_tolerance_m && self.segment_valid(s, g) {
            reached = Some(0);
        }
        while reached.is_none() && iterations < p.max_iterations {
            iterations += 1;
            let sample = if unit_f64(&mut rng) < p.goal_bias {
                g
            } else {
                Point2::new(
                    bounds.min.x + (bounds.max.x - bounds.min.x) * unit_f64(&mut rng),
                    bounds.min.y + (bounds.max.y - bounds.min.y) * unit_f64(&mut rng),
                )
            };
            let mut nearest = 0;
            let mut best = f64::INFINITY;
            for (i, n) in nodes.iter().enumerate() {
                let d2 = (n.x - sample.x).powi(2) + (n.y - sample.y).powi(2);
                if d2 < best {
                    best = d2;
                    nearest = i;
                }
            }
            let near = nodes[nearest];
            let d = best.sqrt();
            if d <= 1e-12 {
                continue;
            }
            let new = if d <= p.step_size_m {
                sample
            } else {
                let k = p.step_size_m / d;
                Point2::new(
                    near.x + (sample.x - near.x) * k,
                    near.y + (sample.y - near.y) * k,
                )
            };
            if !self.segment_valid(near, new) {
                continue;
            }
            nodes.push(new);
            parent.push(nearest);
            let last = nodes.len() - 1;
            if new.distance(g) <= p.goal_tolerance_m && self.segment_valid(new, g) {
                reached = Some(last);
            }
        }
        self.tree_size = nodes.len();
        let mut waypoints = Vec::new();
        if let Some(mut i) = reached {
            if nodes[i] != g || i == 0 {
                waypoints.push(g);
            }
            loop {
                waypoints.push(nodes[i]);
                if i == 0 {
                    break;
                }
                i = parent[i];
            }
            waypoints.reverse();
        }
        let search_time = t0.elapsed();
        let t1 = Instant::now();
        if p.shortcut && waypoints.len() > 2 {
            waypoints = self.shortcut(&waypoints);
        }
        let simplify_time = t1.elapsed();
        let status = if reached.is_some() {
            SearchStatus::Found
        } else {
            SearchStatus::BudgetExhausted
        };
        Ok(Plan {
            status,
            cells: Vec::new(),
            cost: if reached.is_some() {
                path_length_m(&waypoints) / self.grid.resolution_m()
            } else {
                f64::INFINITY
            },
            waypoints,
            waypoint_cells: Vec::new(),
            expansions: iterations,
            search_time,
            simplify_time,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::CellState;

    fn open(n: usize) -> OccupancyGrid {
        OccupancyGrid::new(n, n, 0.2, Point2::new(0.0, 0.0)).unwrap()
    }

    /// A vertical wall at x = 10 with a 3-cell gap at y = 2..5.
    fn walled() -> OccupancyGrid {
        let mut g = open(20);
        for y in 5..20 {
            g.set(Cell::new(10, y), CellState::Occupied).unwrap();
        }
        for y in 0..2 {
            g.set(Cell::new(10, y), CellState::Occupied).unwrap();
        }
        g
    }

    fn assert_valid(rrt: &Rrt, plan: &Plan, grid: &OccupancyGrid, s: Cell, g: Cell) {
        assert!(plan.found());
        assert_eq!(plan.waypoints.first(), Some(&grid.world_from_cell(s)));
        assert_eq!(plan.waypoints.last(), Some(&grid.world_from_cell(g)));
        for w in plan.waypoints.windows(2) {
            let c = rrt.clearance().segment_clearance_m(w[0], w[1]);
            assert!(c >= rrt.robot_radius_m() && c > 0.0, "segment {w:?}: {c}");
        }
    }

    #[test]
    fn reaches_the_goal_on_an_open_map_with_valid_segments() {
        let grid = open(30);
        let (s, g) = (Cell::new(2, 2), Cell::new(27, 27));
        for seed in 0..5 {
            let params = RrtParams {
                seed,
                ..RrtParams::default()
            };
            let mut rrt = Rrt::new(&grid, params, 0.05).unwrap();
            let plan = rrt.plan(s, g).unwrap();
            assert_valid(&rrt, &plan, &grid, s, g);
            // Within tolerance, not somewhere else.
            let before_goal = plan.waypoints[plan.waypoints.len() - 2];
            assert!(before_goal.distance(grid.world_from_cell(g)) <= 0.4 + 1e-12);
        }
    }

    #[test]
    fn respects_the_robot_radius_through_a_gap() {
        let grid = walled();
        let (s, g) = (Cell::new(2, 15), Cell::new(17, 15));
        for radius in [0.0, 0.05, 0.15] {
            let mut rrt = Rrt::new(&grid, RrtParams::default(), radius).unwrap();
            let plan = rrt.plan(s, g).unwrap();
            assert_valid(&rrt, &plan, &grid, s, g);
        }
        // The gap is 0.6 m wide: a 0.35 m robot cannot pass.
        let params = RrtParams {
            max_iterations: 3000,
            ..RrtParams::default()
        };
        let mut rrt = Rrt::new(&grid, params, 0.35).unwrap();
        let plan = rrt.plan(s, g).unwrap();
        assert_eq!(plan.status, SearchStatus::BudgetExhausted);
        assert!(plan.waypoints.is_empty());
    }

    #[test]
    fn deterministic_per_seed() {
        let grid = walled();
        let (s, g) = (Cell::new(2, 15), Cell::new(17, 15));
        let run = |seed| {
            let params = RrtParams {
                seed,
                ..RrtParams::default()
            };
            Rrt::new(&grid, params, 0.05)
                .unwrap()
                .plan(s, g)
                .unwrap()
                .waypoints
        };
        assert_eq!(run(7), run(7));
        assert_ne!(run(7), run(8));
    }

    #[test]
    fn one_iteration_fails_honestly() {
        let grid = walled();
        let params = RrtParams {
            max_iterations: 1,
            ..RrtParams::default()
        };
        let mut rrt = Rrt::new(&grid, params, 0.05).unwrap();
        let plan = rrt.plan(Cell::new(2, 15), Cell::new(17, 15)).unwrap();
        assert_eq!(plan.status, SearchStatus::BudgetExhausted);
        assert!(!plan.found() && plan.waypoints.is_empty());
        assert_eq!(plan.expansions, 1);
        assert!(rrt.tree_size() <= 2);
    }

    #[test]
    fn shortcut_is_valid_and_never_longer() {
        let grid = walled();
        let (s, g) = (Cell::new(2, 15), Cell::new(17, 15));
        for seed in 0..5 {
            let plain = RrtParams {
                seed,
                ..RrtParams::default()
            };
            let short = RrtParams {
                shortcut: true,
                ..plain
            };
            let a = Rrt::new(&grid, plain, 0.05).unwrap().plan(s, g).unwrap();
            let mut rrt = Rrt::new(&grid, short, 0.05).unwrap();
            let b = rrt.plan(s, g).unwrap();
            assert_valid(&rrt, &b, &grid, s, g);
            assert!(path_length_m(&b.waypoints) <= path_length_m(&a.waypoints) + 1e-9);
        }
    }

    #[test]
    fn start_equal_to_goal_and_bad_endpoints() {
        let grid = walled();
        let mut rrt = Rrt::new(&grid, RrtParams::default(), 0.05).unwrap();
        let c = Cell::new(3, 3);
        let plan = rrt.plan(c, c).unwrap();
        assert!(plan.found());
        assert_eq!(plan.waypoints.len(), 2);
        assert!(matches!(
            rrt.plan(Cell::new(10, 10), c),
            Err(PlanError::StartBlocked { .. })
        ));
        assert!(matches!(
            rrt.plan(c, Cell::new(99, 0)),
            Err(PlanError::GoalOutside { .. })
        ));
        let mut fat = Rrt::new(&grid, RrtParams::default(), 0.15).unwrap();
        assert!(matches!(
            fat.plan(Cell::new(9, 10), c),
            Err(PlanError::StartInCollision { .. })
        ));
    }

    #[test]
    fn bad_parameters_are_named() {
        let grid = open(5);
        let name = |p: RrtParams, r: f64| match Rrt::new(&grid, p, r) {
            Err(PlanError::InvalidParameter { name, .. }) => name,
            other => panic!("expected an error, got {other:?}"),
        };
        let d = RrtParams::default();
        let nan = f64::NAN;
        let cases = [
            (
                RrtParams {
                    step_size_m: nan,
                    ..d
                },
                "step_size_m",
            ),
            (
                RrtParams {
                    step_size_m: 0.0,
                    ..d
                },
                "step_size_m",
            ),
            (
                RrtParams {
                    goal_bias: 1.5,
                    ..d
                },
                "goal_bias",
            ),
            (
                RrtParams {
                    goal_bias: nan,
                    ..d
                },
                "goal_bias",
            ),
            (
                RrtParams {
                    max_iterations: 0,
                    ..d
                },
                "max_iterations",
            ),
            (
                RrtParams {
                    goal_tolerance_m: -1.0,
                    ..d
                },
                "goal_tolerance_m",
            ),
        ];
        for (p, n) in cases {
            assert_eq!(name(p, 0.05), n);
        }
        assert_eq!(name(d, -0.1), "robot_radius_m");
        assert_eq!(name(d, f64::INFINITY), "robot_radius_m");
    }
}
