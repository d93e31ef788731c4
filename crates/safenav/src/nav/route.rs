//! The route the navigator follows: the global path's waypoints as successive local goals,
//! which one is current, the speed at which each corner can be taken, and the room the robot
//! needs to brake for the next corner or the goal.

use crate::clearance::ClearanceMap;
use crate::geometry::{Point2, point_segment_distance, wrap_angle};
use crate::local::robot::RobotLimits;

/// The local goals and the current one.
#[derive(Debug, Clone)]
pub(crate) struct Route {
    /// The waypoints, world metres: the robot's position when planned first, the exact goal last.
    waypoints: Vec<Point2>,
    /// Index into `waypoints` of the current local goal (at least 1).
    goal_index: usize,
    /// Per waypoint, the speed (m/s) at which the robot can turn onto the next leg there
    /// (infinite where the path does not turn or corner speeds are off; 0 at the goal).
    corner_speed_m_s: Vec<f64>,
    /// Per leg (ending at waypoint i), its exact clearance (m), computed when first asked and
    /// forgotten when the known map changes; NaN until then.
    leg_clearance_m: Vec<f64>,
    /// Per leg (ending at waypoint i), whether it passes closer than `blocked_radius_m` to a
    /// known obstacle, `None` until asked ([`Route::blocked_on_known`]). The known map only
    /// gains obstacles, so `Some(true)` stays; `Some(false)` is forgotten when a learned cell
    /// comes near the leg ([`Route::learned`]).
    leg_blocked: Vec<Option<bool>>,
    blocked_radius_m: f64,
}

impl Route {
    /// Straight from `from` to `goal`.
    pub(crate) fn straight(from: Point2, goal: Point2) -> Self {
        Self {
            waypoints: vec![from, goal],
            goal_index: 1,
            corner_speed_m_s: vec![f64::INFINITY, 0.0],
            leg_clearance_m: vec![f64::NAN; 2],
            leg_blocked: vec![None; 2],
            blocked_radius_m: f64::NAN,
        }
    }

    /// Along `waypoints` (at least two: the start and the goal), the first leg current.
    pub(crate) fn along(waypoints: Vec<Point2>, corner_speed_m_s: Vec<f64>) -> Self {
        Self {
            leg_clearance_m: vec![f64::NAN; waypoints.len()],
            leg_blocked: vec![None; waypoints.len()],
            blocked_radius_m: f64::NAN,
            waypoints,
            goal_index: 1,
            corner_speed_m_s,
        }
    }

    /// The waypoints, the start first.
    pub(crate) fn waypoints(&self) -> &[Point2] {
        &self.waypoints
    }

    /// Index of the current local goal.
    pub(crate) fn goal_index(&self) -> usize {
        self.goal_index
    }

    /// The current local goal.
    pub(crate) fn local_goal(&self) -> Point2 {
        self.waypoints[self.goal_index]
    }

    /// A point on the current leg `lookahead_m` ahead of `position`'s projection onto it (the
    /// leg's end when that is nearer).
    pub(crate) fn carrot(&self, position: Point2, lookahead_m: f64) -> Point2 {
        let (a, b) = self.leg();
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let len = dx.hypot(dy);
        if len <= 1e-9 {
            return b;
        }
        let along = (((position.x - a.x) * dx + (position.y - a.y) * dy) / len).clamp(0.0, len);
        let s = along + lookahead_m;
        if s >= len {
            return b;
        }
        Point2::new(a.x + dx * s / len, a.y + dy * s / len)
    }

    /// The length (m) of the route still to drive from `position`: to the local goal, then along
    /// the remaining legs.
    pub(crate) fn remaining_m(&self, position: Point2) -> f64 {
        let ahead = &self.waypoints[self.goal_index..];
        position.distance(ahead[0]) + ahead.windows(2).map(|w| w[0].distance(w[1])).sum::<f64>()
    }

    /// The current leg `(P_prev, P_next)` for eq 21's path term.
    pub(crate) fn leg(&self) -> (Point2, Point2) {
        let i = self.goal_index;
        (self.waypoints[i - 1], self.waypoints[i])
    }

    /// Passes every local goal within `radius_m` of `position` (never the final goal).
    pub(crate) fn advance(&mut self, position: Point2, radius_m: f64) {
        while self.goal_index + 1 < self.waypoints.len()
            && position.distance(self.waypoints[self.goal_index]) < radius_m
        {
            self.goal_index += 1;
        }
    }

    /// The gap (m) the route leaves the robot's footprint near it: the smallest clearance of the
    /// current and the next leg less `radius_m`, over the legs that are passable at all (a
    /// straight leg through a wall, as the presets without a global planner have, says nothing
    /// about the room); infinite when none is. The navigator keeps its clearance margin only up
    /// to this, so it never asks the robot for more room than the plan has.
    pub(crate) fn room_m(&mut self, clearance: &ClearanceMap, radius_m: f64) -> f64 {
        let last = self.waypoints.len() - 1;
        let mut room = f64::INFINITY;
        for i in self.goal_index..=(self.goal_index + 1).min(last) {
            if self.leg_clearance_m[i].is_nan() {
                self.leg_clearance_m[i] =
                    clearance.segment_clearance_m(self.waypoints[i - 1], self.waypoints[i]);
            }
            let gap = self.leg_clearance_m[i] - radius_m;
            if gap >= 0.0 {
                room = room.min(gap);
            }
        }
        room
    }

    /// The known map gained obstacle cells centred at `centres` (cells `cell_m` wide): forgets
    /// the legs' clearances, and the legs found clear that such a cell may now block (its centre
    /// within the radius plus half a cell's diagonal of the leg, with room for rounding: a
    /// square nearer than the radius to the leg has its centre within that).
    pub(crate) fn learned(&mut self, centres: &[Point2], cell_m: f64) {
        self.leg_clearance_m.fill(f64::NAN);
        let reach_m = (self.blocked_radius_m + cell_m * std::f64::consts::FRAC_1_SQRT_2)
            * (1.0 + 1e-9)
            + 1e-9;
        for i in 1..self.waypoints.len() {
            let (a, b) = (self.waypoints[i - 1], self.waypoints[i]);
            if self.leg_blocked[i] == Some(false)
                && !centres
                    .iter()
                    .all(|&c| point_segment_distance(c, a, b) > reach_m)
            {
                self.leg_blocked[i] = None;
            }
        }
    }

    /// [`Route::blocked`] on the known map's `clearance`, the legs' answers kept until a learned
    /// cell comes near them ([`Route::learned`] must hear of every cell the map gains): the
    /// navigator asks every cycle while obstacles are being learned, and only the segment from
    /// the robot to its local goal changes from cycle to cycle.
    pub(crate) fn blocked_on_known(
        &mut self,
        clearance: &ClearanceMap,
        from: Point2,
        radius_m: f64,
    ) -> bool {
        if radius_m != self.blocked_radius_m {
            self.leg_blocked.fill(None);
            self.blocked_radius_m = radius_m;
        }
        let first = self.waypoints[self.goal_index];
        if clearance.segment_clearance_within_m(from, first, radius_m) < radius_m {
            return true;
        }
        for i in self.goal_index + 1..self.waypoints.len() {
            let (a, b) = (self.waypoints[i - 1], self.waypoints[i]);
            let blocked = *self.leg_blocked[i].get_or_insert_with(|| {
                clearance.segment_clearance_within_m(a, b, radius_m) < radius_m
            });
            if blocked {
                return true;
            }
        }
        false
    }

    /// True when a remaining leg, from `from` on, passes closer than `radius_m` to a known
    /// obstacle.
    pub(crate) fn blocked(&self, clearance: &ClearanceMap, from: Point2, radius_m: f64) -> bool {
        let mut a = from;
        for &b in &self.waypoints[self.goal_index..] {
            // Searched only up to the radius (`segment_clearance_within_m`): the same answer.
            if clearance.segment_clearance_within_m(a, b, radius_m) < radius_m {
                return true;
            }
            a = b;
        }
        false
    }

    /// The room (m) within which the robot must be able to brake to its next corner speed:
    /// the smallest, over the waypoints ahead, of the path distance to where that waypoint is
    /// passed (`pass_m` before it) plus the distance needed to brake from the corner speed to
    /// rest at `decel_m_s2`. Equal to the distance to the goal on the last leg, and always when
    /// there are no corner speeds. The local planner's stop-at-goal cap then keeps
    /// `v <= sqrt(2 decel room)`.
    pub(crate) fn braking_room_m(&self, position: Point2, decel_m_s2: f64, pass_m: f64) -> f64 {
        let goal = self.waypoints[self.waypoints.len() - 1];
        let mut room = position.distance(goal);
        let mut along = position.distance(self.waypoints[self.goal_index]);
        // The goal itself is already in `room`; the interior waypoints ahead follow.
        for i in self.goal_index..self.waypoints.len().saturating_sub(1) {
            if along - pass_m > room {
                break;
            }
            let v = self.corner_speed_m_s.get(i).copied().unwrap_or(0.0);
            if v.is_finite() {
                room = room.min((along - pass_m).max(0.0) + v * v / (2.0 * decel_m_s2));
            }
            if let Some(next) = self.waypoints.get(i + 1) {
                along += self.waypoints[i].distance(*next);
            }
        }
        room
    }
}

/// The speed at which the robot, turning at its largest rate, can turn from the incoming leg
/// onto the outgoing one at each waypoint while its arc cuts the corner by no more than the
/// waypoint's clearance beyond the robot radius (at least a tenth of `safety_distance_m`). A
/// circular arc tangent to two legs that meet at angle `Δ` passes the corner at
/// `R (1 / cos(Δ/2) - 1)`, so `R <= e / (1 / cos(Δ/2) - 1)` and `v = ω_max R`. Infinite at the
/// start and where the path runs straight, 0 at the goal.
pub(crate) fn corner_speeds(
    waypoints: &[Point2],
    clearance: &ClearanceMap,
    limits: &RobotLimits,
    safety_distance_m: f64,
) -> Vec<f64> {
    let n = waypoints.len();
    let min_cut = 0.1 * safety_distance_m;
    (0..n)
        .map(|i| {
            if i + 1 == n {
                return 0.0;
            }
            if i == 0 {
                return f64::INFINITY;
            }
            let (a, k, b) = (waypoints[i - 1], waypoints[i], waypoints[i + 1]);
            let (h_in, h_out) = ((k.y - a.y).atan2(k.x - a.x), (b.y - k.y).atan2(b.x - k.x));
            let turn = wrap_angle(h_out - h_in).abs();
            let excess = 1.0 / (0.5 * turn).cos() - 1.0;
            // A straight pass needs no slowing; a degenerate turn (NaN) stops.
            if excess.is_nan() {
                return 0.0;
            }
            if excess <= 1e-9 {
                return f64::INFINITY;
            }
            let cut = (clearance.point_clearance_m(k) - limits.radius_m).max(min_cut);
            limits.max_angular_speed_rad_s * cut / excess
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Cell, CellState, OccupancyGrid};
    use crate::rng::{seeded, unit_f64};

    /// The kept answers agree with a fresh search after every learned cell: random routes on
    /// grids that gain random cells one batch at a time, robots of several radii.
    #[test]
    fn kept_leg_answers_agree_with_a_fresh_search_as_cells_are_learned() {
        let mut rng = seeded(7);
        let mut checked = (0, 0);
        for trial in 0..40 {
            let res = [0.1, 0.15, 0.05][trial % 3];
            let (w, h) = (40, 30);
            let mut grid = OccupancyGrid::new(w, h, res, Point2::new(-1.0, 0.5)).unwrap();
            let mut clearance = ClearanceMap::new(&grid);
            let at = |rng: &mut _| {
                Point2::new(
                    -1.0 + unit_f64(rng) * w as f64 * res,
                    0.5 + unit_f64(rng) * h as f64 * res,
                )
            };
            let waypoints: Vec<Point2> = (0..6).map(|_| at(&mut rng)).collect();
            let mut route = Route::along(waypoints, vec![f64::INFINITY; 6]);
            let radius_m = res * (0.5 + 2.0 * unit_f64(&mut rng));
            for _ in 0..30 {
                let from = at(&mut rng);
                if unit_f64(&mut rng) < 0.2 {
                    route.advance(route.local_goal(), 1e-6);
                }
                let kept = route.blocked_on_known(&clearance, from, radius_m);
                assert_eq!(
                    kept,
                    route.blocked(&clearance, from, radius_m),
                    "trial {trial}"
                );
                checked.0 += usize::from(kept);
                checked.1 += 1;
                // A few cells learned.
                let cells: Vec<Cell> = (0..1 + trial % 3)
                    .map(|_| {
                        Cell::new(
                            (unit_f64(&mut rng) * w as f64) as usize,
                            (unit_f64(&mut rng) * h as f64) as usize,
                        )
                    })
                    .collect();
                for &c in &cells {
                    grid.set(c, CellState::Occupied).unwrap();
                }
                clearance = ClearanceMap::new(&grid);
                let centres: Vec<Point2> = cells.iter().map(|&c| grid.world_from_cell(c)).collect();
                route.learned(&centres, res);
            }
        }
        // Both answers occur often.
        assert!(
            checked.0 > 100 && checked.1 - checked.0 > 100,
            "{checked:?}"
        );
    }
}
