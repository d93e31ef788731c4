//! Random navigation scenarios from a seed, for soak tests: a small map of one of three layouts
//! (rooms with doors, straight wall segments, random blocks), a start and a goal on well-clear
//! free cells that a robot disc can travel between, and random moving obstacles across the
//! path. No I/O.
//!
//! Deterministic and portable: everything is drawn from `Xoshiro256PlusPlus` streams derived
//! from the seed, so a soak run's scenario depends on (base seed, run index) only.

use rand::RngExt as _;
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;

use crate::clearance::ClearanceMap;
use crate::geometry::{Point2, Pose2};
use crate::global::grid_planner::{GridPlanner, GridPlannerParams};
use crate::global::plan::GlobalPlanner;
use crate::grid::{Cell, CellState, OccupancyGrid};
use crate::profile::Profile;
use crate::rng::stream_seed;
use crate::sim::error::SimError;
use crate::sim::random_obstacles::{RandomObstacleParams, random_moving_obstacles};
use crate::sim::world::MovingObstacle;

/// The shape of a random map.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MapLayout {
    /// One or two walls across the map, each with one or two doors three to four cells wide.
    Rooms,
    /// Straight horizontal and vertical wall segments of random length.
    Walls,
    /// Random rectangular blocks of one to three cells a side.
    Blocks,
}

impl MapLayout {
    /// Every layout.
    pub const ALL: [MapLayout; 3] = [MapLayout::Rooms, MapLayout::Walls, MapLayout::Blocks];

    /// `rooms`, `walls` or `blocks`.
    pub fn name(self) -> &'static str {
        match self {
            MapLayout::Rooms => "rooms",
            MapLayout::Walls => "walls",
            MapLayout::Blocks => "blocks",
        }
    }
}

/// Parameters of [`random_scenario`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RandomScenarioParams {
    /// Map side range in cells `(min, max)`, inclusive, each side drawn independently, at least
    /// 8. Default (15, 40).
    pub size_cells: (usize, usize),
    /// Cell side (m), finite, > 0. Default 0.2.
    pub resolution_m: f64,
    /// The robot's disc radius (m), finite, >= 0: the start and goal must be joined by a path
    /// that keeps at least this clearance. Default 0.05.
    pub robot_radius_m: f64,
    /// Smallest clearance of the start and goal cells (m), finite, >= 0. Default 0.3.
    pub endpoint_clearance_m: f64,
    /// Smallest straight distance from start to goal, as a fraction of the map's diagonal, in
    /// `[0, 1)`. Default 0.4.
    pub min_start_goal_fraction: f64,
    /// Range of the number of moving obstacles `(min, max)`, inclusive, max <= 20. Default (0, 2).
    pub moving_obstacles: (usize, usize),
    /// Maps drawn before falling back to an empty map, >= 1. Default 50.
    pub max_attempts: usize,
}

impl Default for RandomScenarioParams {
    fn default() -> Self {
        Self {
            size_cells: (15, 40),
            resolution_m: 0.2,
            robot_radius_m: 0.05,
            endpoint_clearance_m: 0.3,
            min_start_goal_fraction: 0.4,
            moving_obstacles: (0, 2),
            max_attempts: 50,
        }
    }
}

impl RandomScenarioParams {
    fn validate(&self) -> Result<(), SimError> {
        let bad = |name, reason: String| Err(SimError::InvalidParameter { name, reason });
        let (lo, hi) = self.size_cells;
        if !(8 <= lo && lo <= hi && hi <= 4096) {
            return bad(
                "size_cells",
                format!("needs 8 <= min <= max <= 4096, got ({lo}, {hi})"),
            );
        }
        if !(self.resolution_m.is_finite() && self.resolution_m > 0.0) {
            return bad(
                "resolution_m",
                format!("must be a finite number > 0, got {}", self.resolution_m),
            );
        }
        for (name, v) in [
            ("robot_radius_m", self.robot_radius_m),
            ("endpoint_clearance_m", self.endpoint_clearance_m),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(name, format!("must be a finite number >= 0, got {v}"));
            }
        }
        let f = self.min_start_goal_fraction;
        if !(f.is_finite() && (0.0..1.0).contains(&f)) {
            return bad(
                "min_start_goal_fraction",
                format!("must be in [0, 1), got {f}"),
            );
        }
        let (mlo, mhi) = self.moving_obstacles;
        if !(mlo <= mhi && mhi <= 20) {
            return bad(
                "moving_obstacles",
                format!("needs min <= max <= 20, got ({mlo}, {mhi})"),
            );
        }
        if self.max_attempts == 0 {
            return bad("max_attempts", "must be at least 1".into());
        }
        Ok(())
    }
}

/// A generated scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct RandomScenario {
    /// The seed it was generated from.
    pub seed: u64,
    /// The map's layout (`Blocks` with no blocks for the empty fallback map).
    pub layout: MapLayout,
    /// The map (also the true world's static obstacles: nothing unmapped).
    pub grid: OccupancyGrid,
    /// Start pose; the yaw is random.
    pub start: Pose2,
    /// The start's cell.
    pub start_cell: Cell,
    /// The goal (the centre of its cell).
    pub goal: Point2,
    /// The goal's cell.
    pub goal_cell: Cell,
    /// Moving obstacles placed across the robot-radius path (possibly fewer than drawn, when the
    /// path is too short or crowded to place them).
    pub moving: Vec<MovingObstacle>,
    /// How many maps were drawn before this one was accepted (0 = the first).
    pub rejected_maps: usize,
}

/// A random scenario from `seed`: see the module docs. Errors only on invalid `params`; when no
/// drawn map gives a connected start / goal pair within `max_attempts` (rare), the map is empty.
/// O(max_attempts x cells log cells).
pub fn random_scenario(
    seed: u64,
    params: &RandomScenarioParams,
) -> Result<RandomScenario, SimError> {
    params.validate()?;
    for attempt in 0..params.max_attempts {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(stream_seed(seed, attempt as u64));
        let (lo, hi) = params.size_cells;
        let w = rng.random_range(lo..=hi);
        let h = rng.random_range(lo..=hi);
        let layout = MapLayout::ALL[rng.random_range(0..MapLayout::ALL.len())];
        let mut grid = empty_grid(w, h, params.resolution_m)?;
        match layout {
            MapLayout::Rooms => rooms(&mut grid, &mut rng),
            MapLayout::Walls => walls(&mut grid, &mut rng),
            MapLayout::Blocks => blocks(&mut grid, &mut rng),
        }
        if let Some(s) = finish(seed, layout, grid, attempt, params, &mut rng)? {
            return Ok(s);
        }
    }
    // Fallback: an empty map of the smallest size always has a far-apart pair.
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(stream_seed(seed, u64::MAX));
    let grid = empty_grid(
        params.size_cells.1,
        params.size_cells.1,
        params.resolution_m,
    )?;
    let relaxed = RandomScenarioParams {
        endpoint_clearance_m: params.endpoint_clearance_m.min(params.resolution_m),
        min_start_goal_fraction: 0.0,
        ..*params
    };
    finish(
        seed,
        MapLayout::Blocks,
        grid,
        params.max_attempts,
        &relaxed,
        &mut rng,
    )?
    .ok_or_else(|| SimError::InvalidParameter {
        name: "robot_radius_m",
        reason: format!(
            "no start / goal pair even on an empty {0} x {0} map",
            params.size_cells.1
        ),
    })
}

fn empty_grid(w: usize, h: usize, resolution_m: f64) -> Result<OccupancyGrid, SimError> {
    OccupancyGrid::new(w, h, resolution_m, Point2::default()).map_err(|e| {
        SimError::InvalidParameter {
            name: "size_cells",
            reason: e.to_string(),
        }
    })
}

fn occupy(grid: &mut OccupancyGrid, x: usize, y: usize) {
    // Off-grid cells are simply skipped: the layouts draw inside the map by construction.
    let _ = grid.set(Cell::new(x, y), CellState::Occupied);
}

/// Walls across the map with doors.
fn rooms(grid: &mut OccupancyGrid, rng: &mut Xoshiro256PlusPlus) {
    let (w, h) = (grid.width(), grid.height());
    let vertical = rng.random_range(0..=2usize);
    let horizontal = rng.random_range(usize::from(vertical == 0)..=1usize);
    let wall = |grid: &mut OccupancyGrid, along_x: bool, rng: &mut Xoshiro256PlusPlus| {
        let (len, across) = if along_x { (w, h) } else { (h, w) };
        let at = rng.random_range(across / 4..=across - 1 - across / 4);
        let doors = rng.random_range(1..=2usize);
        let mut open = vec![false; len];
        for _ in 0..doors {
            let width = rng.random_range(3..=4usize).min(len);
            let from = rng.random_range(0..=len - width);
            open[from..from + width].fill(true);
        }
        for (i, &is_door) in open.iter().enumerate() {
            if !is_door {
                if along_x {
                    occupy(grid, i, at);
                } else {
                    occupy(grid, at, i);
                }
            }
        }
    };
    for _ in 0..vertical {
        wall(grid, false, rng);
    }
    for _ in 0..horizontal {
        wall(grid, true, rng);
    }
}

/// Straight wall segments.
fn walls(grid: &mut OccupancyGrid, rng: &mut Xoshiro256PlusPlus) {
    let (w, h) = (grid.width(), grid.height());
    let n = rng.random_range(2..=(w + h) / 8 + 2);
    for _ in 0..n {
        let along_x = rng.random_bool(0.5);
        let (len_max, across) = if along_x { (w, h) } else { (h, w) };
        let len = rng.random_range(3..=(len_max / 2).max(3));
        let from = rng.random_range(0..=len_max.saturating_sub(len));
        let at = rng.random_range(0..across);
        for i in from..(from + len).min(len_max) {
            if along_x {
                occupy(grid, i, at);
            } else {
                occupy(grid, at, i);
            }
        }
    }
}

/// Random blocks covering about 8-18 % of the map.
fn blocks(grid: &mut OccupancyGrid, rng: &mut Xoshiro256PlusPlus) {
    let (w, h) = (grid.width(), grid.height());
    let target = (w * h) as f64 * rng.random_range(0.08..0.18);
    let mut covered = 0.0;
    while covered < target {
        let bw = rng.random_range(1..=3usize);
        let bh = rng.random_range(1..=3usize);
        let x0 = rng.random_range(0..=w - bw);
        let y0 = rng.random_range(0..=h - bh);
        for y in y0..y0 + bh {
            for x in x0..x0 + bw {
                occupy(grid, x, y);
            }
        }
        covered += (bw * bh) as f64;
    }
}

/// Picks start and goal on `grid` and places the moving obstacles; `None` when no pair of
/// well-clear cells far enough apart is connected for the robot disc.
fn finish(
    seed: u64,
    layout: MapLayout,
    grid: OccupancyGrid,
    rejected_maps: usize,
    params: &RandomScenarioParams,
    rng: &mut Xoshiro256PlusPlus,
) -> Result<Option<RandomScenario>, SimError> {
    let clearance = ClearanceMap::new(&grid);
    let candidates: Vec<Cell> = (0..grid.len())
        .map(|i| grid.cell_at(i))
        .filter(|&c| !grid.is_blocked(c) && clearance.at(c) >= params.endpoint_clearance_m)
        .collect();
    if candidates.len() < 2 {
        return Ok(None);
    }
    let min_dist = params.min_start_goal_fraction * grid.width_m().hypot(grid.height_m());
    // Connectivity for the robot disc: traditional A* with the radius limit.
    let mut planner_params = GridPlannerParams::traditional(Profile::Safenav);
    planner_params.robot_radius_m = params.robot_radius_m;
    planner_params.radius_limit = true;
    let mut planner = GridPlanner::with_clearance("connectivity", &grid, clearance, planner_params)
        .map_err(|e| SimError::InvalidParameter {
            name: "robot_radius_m",
            reason: e.to_string(),
        })?;
    for _ in 0..20 {
        let pick = |rng: &mut Xoshiro256PlusPlus| candidates[rng.random_range(0..candidates.len())];
        let (s, g) = (pick(rng), pick(rng));
        let (ps, pg) = (grid.world_from_cell(s), grid.world_from_cell(g));
        if s == g || ps.distance(pg) < min_dist {
            continue;
        }
        let Ok(plan) = planner.plan(s, g) else {
            continue;
        };
        if !plan.found() {
            continue;
        }
        let yaw = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
        let (mlo, mhi) = params.moving_obstacles;
        let n = rng.random_range(mlo..=mhi);
        // Placed across the grid path; a path too short for the end margins gets none.
        let moving = if n == 0 {
            Vec::new()
        } else {
            random_moving_obstacles(
                n,
                stream_seed(seed, 0x0B57),
                &grid,
                &plan.waypoints,
                &RandomObstacleParams::default(),
            )
            .unwrap_or_default()
        };
        return Ok(Some(RandomScenario {
            seed,
            layout,
            start: Pose2::new(ps.x, ps.y, yaw),
            start_cell: s,
            goal: pg,
            goal_cell: g,
            moving,
            rejected_maps,
            grid,
        }));
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_scenario_and_seeds_differ() {
        let p = RandomScenarioParams::default();
        let a = random_scenario(7, &p).unwrap();
        assert_eq!(a, random_scenario(7, &p).unwrap());
        let b = random_scenario(8, &p).unwrap();
        assert!(a.grid != b.grid || a.start_cell != b.start_cell);
    }

    #[test]
    fn invalid_params_are_named() {
        let p = RandomScenarioParams {
            resolution_m: f64::NAN,
            ..RandomScenarioParams::default()
        };
        let e = random_scenario(1, &p).unwrap_err().to_string();
        assert!(e.contains("resolution_m"), "{e}");
        let p = RandomScenarioParams {
            size_cells: (3, 2),
            ..RandomScenarioParams::default()
        };
        assert!(random_scenario(1, &p).is_err());
    }
}
