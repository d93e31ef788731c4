//! The navigator's detour around patrolling obstacles (issue 10: never freeze): when the robot
//! waits and a patrol's sweep closes its route, plan around the sweep; where every way crosses
//! a sweep, take the way that spends the least time inside one.

use crate::clearance::ClearanceMap;
use crate::geometry::{Point2, point_segment_distance};
use crate::grid::{Cell, CellState, OccupancyGrid};
use crate::local::patrol::PatrolTracker;
use crate::local::tracked::TrackedObstacle;
use crate::nav::controller::Sensed;
use crate::nav::global_plan::{self, EntryCost, GlobalPath};
use crate::nav::params::GlobalChoice;

use super::{Navigator, clamped_cell};

/// Entry cost of a cell inside a patrol's sweep (cells of path length) for the crossing plan:
/// a way round may be this many cells longer per sweep cell it avoids. A patrol that gates a
/// corridor is crossed where the crossing is short (straight across its line), not along it.
const SWEEP_CELL_COST_CELLS: f64 = 5.0;

/// The region a patrolling obstacle's footprint covers: within `reach_m` of the segment `a b`
/// its centre patrols.
pub(super) struct Sweep {
    pub(super) a: Point2,
    pub(super) b: Point2,
    pub(super) reach_m: f64,
}

impl Sweep {
    pub(super) fn contains(&self, p: Point2) -> bool {
        point_segment_distance(p, self.a, self.b) <= self.reach_m
    }
}

/// The sweeps of the obstacles in `moving` whose two ends `patrol` has seen, each with the
/// obstacle's bounding radius and half a cell (`res_m`) around its line.
pub(super) fn sweeps_of(
    patrol: &PatrolTracker,
    moving: &[TrackedObstacle],
    res_m: f64,
) -> Vec<Sweep> {
    patrol
        .sweeps(moving)
        .into_iter()
        .map(|(a, b, shape)| Sweep {
            a,
            b,
            reach_m: shape.bounding_radius_m() + 0.5 * res_m,
        })
        .collect()
}

impl Navigator {
    /// After [`NavigatorParams::detour_patrols_after_s`] without progress, plans around the
    /// sweeps of patrolling obstacles that cross the route (see there); the note when it did.
    pub(super) fn detour_if_waiting(
        &mut self,
        sensed: &Sensed<'_>,
        position: Point2,
        goal_distance_m: f64,
    ) -> Option<String> {
        let after = self.params.detour_patrols_after_s?;
        let t = sensed.t_s;
        // Not while crossing a patrol's line: the crossing follows the route it was checked on.
        if matches!(self.params.global, GlobalChoice::None)
            || self.crossing_cruise_m_s.is_some()
            || t - self.last_progress_t_s < after
            || t - self.last_detour_t_s < after
        {
            return None;
        }
        let res = self.known.resolution_m();
        let sweeps = sweeps_of(&self.patrol, sensed.moving, res);
        if sweeps.is_empty() {
            return None;
        }
        self.last_detour_t_s = t;
        let radius = self.params.limits.radius_m;
        let keep_free = radius + res;
        let mut grid = self.known.clone();
        let closed: Vec<Cell> = sweep_cells(&self.known, &sweeps)
            .filter(|&c| self.known.world_from_cell(c).distance(position) > keep_free)
            .collect();
        for cell in closed {
            let _ = grid.set(cell, CellState::Occupied);
        }
        let clearance = ClearanceMap::new(&grid);
        // Only when a sweep closes the route does going around it help.
        if !self.route.blocked(&clearance, position, radius) {
            return None;
        }
        let around = global_plan::plan(
            &self.params,
            &grid,
            &clearance,
            self.seen.as_ref(),
            &mut self.plan_buffers,
            position,
            self.goal,
        );
        let (path, what) = match around {
            Ok(Some(path)) => (path, "detour around"),
            _ => (self.crossing(&sweeps, position)?, "crossing"),
        };
        self.adopt(path);
        self.replans += 1;
        self.last_progress_t_s = t;
        self.best_goal_distance_m = goal_distance_m;
        Some(format!(
            "{what} a patrolling obstacle ({} waypoints)",
            self.route.waypoints().len()
        ))
    }

    /// Every way to the goal crosses a sweep: the plan on the known map that charges
    /// [`SWEEP_CELL_COST_CELLS`] per sweep cell, when it spends at least a cell's length less
    /// inside the sweeps than the rest of the current route does (else the robot keeps its
    /// route and waits for the way to clear).
    fn crossing(&mut self, sweeps: &[Sweep], position: Point2) -> Option<GlobalPath> {
        let w = self.known.width();
        let mut costed = vec![false; w * self.known.height()];
        for c in sweep_cells(&self.known, sweeps) {
            costed[c.y * w + c.x] = true;
        }
        let is_costed = |c: Cell| costed[c.y * w + c.x];
        let path = global_plan::plan_costed(
            &self.params,
            &self.known,
            &self.clearance,
            self.seen.as_ref(),
            &mut self.plan_buffers,
            position,
            self.goal,
            Some(EntryCost {
                cost_cells: SWEEP_CELL_COST_CELLS,
                costed: &is_costed,
            }),
        )
        .ok()
        .flatten()?;
        let res = self.known.resolution_m();
        let mut current = vec![position];
        current.extend_from_slice(&self.route.waypoints()[self.route.goal_index()..]);
        let now_m = inside_length_m(&current, sweeps, res);
        let new_m = inside_length_m(&path.waypoints, sweeps, res);
        (new_m < now_m - res).then_some(path)
    }
}

/// The cells of `grid` whose centres lie in a sweep.
fn sweep_cells<'a>(
    grid: &'a OccupancyGrid,
    sweeps: &'a [Sweep],
) -> impl Iterator<Item = Cell> + 'a {
    sweeps.iter().flat_map(move |s| {
        let lo = Point2::new(s.a.x.min(s.b.x) - s.reach_m, s.a.y.min(s.b.y) - s.reach_m);
        let hi = Point2::new(s.a.x.max(s.b.x) + s.reach_m, s.a.y.max(s.b.y) + s.reach_m);
        let range = clamped_cell(grid, lo).zip(clamped_cell(grid, hi));
        range
            .into_iter()
            .flat_map(|(c0, c1)| {
                (c0.y..=c1.y).flat_map(move |y| (c0.x..=c1.x).map(move |x| Cell::new(x, y)))
            })
            .filter(move |&c| s.contains(grid.world_from_cell(c)))
    })
}

/// Length of the polyline `points` inside any sweep (m), sampled every quarter cell.
fn inside_length_m(points: &[Point2], sweeps: &[Sweep], res: f64) -> f64 {
    let step = 0.25 * res;
    let mut inside = 0.0;
    for leg in points.windows(2) {
        let len = leg[0].distance(leg[1]);
        let n = (len / step).ceil().max(1.0) as usize;
        for k in 0..n {
            let f = (k as f64 + 0.5) / n as f64;
            let p = Point2::new(
                leg[0].x + f * (leg[1].x - leg[0].x),
                leg[0].y + f * (leg[1].y - leg[0].y),
            );
            if sweeps.iter().any(|s| s.contains(p)) {
                inside += len / n as f64;
            }
        }
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn length_inside_a_sweep_across_and_along_its_line() {
        let sweeps = [Sweep {
            a: Point2::new(0.0, 0.0),
            b: Point2::new(0.0, 2.0),
            reach_m: 0.2,
        }];
        let res = 0.1;
        // Straight across: the sweep's width, to the sampling step.
        let across = [Point2::new(-1.0, 1.0), Point2::new(1.0, 1.0)];
        assert!((inside_length_m(&across, &sweeps, res) - 0.4).abs() <= 0.025 + 1e-12);
        // Along its line from the middle out past the end: 1 m + the reach.
        let along = [Point2::new(0.0, 1.0), Point2::new(0.0, 3.0)];
        assert!((inside_length_m(&along, &sweeps, res) - 1.2).abs() <= 0.025 + 1e-12);
        // Beside it: nothing.
        let beside = [Point2::new(0.5, -1.0), Point2::new(0.5, 3.0)];
        assert_eq!(inside_length_m(&beside, &sweeps, res), 0.0);
    }
}
