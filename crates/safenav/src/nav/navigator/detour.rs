//! The navigator's detour around patrolling obstacles (issue 10: never freeze): when the robot
//! waits and a patrol's sweep closes its route, plan around the sweep.

use crate::clearance::ClearanceMap;
use crate::geometry::Point2;
use crate::grid::{Cell, CellState};
use crate::nav::controller::Sensed;
use crate::nav::global_plan;
use crate::nav::params::GlobalChoice;

use super::{Navigator, clamped_cell};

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
        if matches!(self.params.global, GlobalChoice::None)
            || t - self.last_progress_t_s < after
            || t - self.last_detour_t_s < after
        {
            return None;
        }
        let sweeps = self.patrol.sweeps(sensed.moving);
        if sweeps.is_empty() {
            return None;
        }
        self.last_detour_t_s = t;
        let radius = self.params.limits.radius_m;
        let mut grid = self.known.clone();
        let res = grid.resolution_m();
        let keep_free = radius + res;
        for (a, b, shape) in sweeps {
            let reach = shape.bounding_radius_m() + 0.5 * res;
            let lo = Point2::new(a.x.min(b.x) - reach, a.y.min(b.y) - reach);
            let hi = Point2::new(a.x.max(b.x) + reach, a.y.max(b.y) + reach);
            let (Some(c0), Some(c1)) = (clamped_cell(&grid, lo), clamped_cell(&grid, hi)) else {
                continue;
            };
            for y in c0.y..=c1.y {
                for x in c0.x..=c1.x {
                    let cell = Cell::new(x, y);
                    let c = grid.world_from_cell(cell);
                    if crate::geometry::point_segment_distance(c, a, b) <= reach
                        && c.distance(position) > keep_free
                    {
                        let _ = grid.set(cell, CellState::Occupied);
                    }
                }
            }
        }
        let clearance = ClearanceMap::new(&grid);
        // Only when a sweep closes the route does going around it help.
        if !self.route.blocked(&clearance, position, radius) {
            return None;
        }
        let path = global_plan::plan(
            &self.params,
            &grid,
            &clearance,
            self.seen.as_ref(),
            position,
            self.goal,
        )
        .ok()
        .flatten()?;
        self.adopt(path);
        self.replans += 1;
        self.last_progress_t_s = t;
        self.best_goal_distance_m = goal_distance_m;
        Some(format!(
            "detour around a patrolling obstacle ({} waypoints)",
            self.route.waypoints().len()
        ))
    }
}
