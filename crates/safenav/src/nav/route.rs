//! The route the navigator follows: the global path's waypoints as successive local goals,
//! which one is current, the speed at which each corner can be taken, and the room the robot
//! needs to brake for the next corner or the goal.

use crate::clearance::ClearanceMap;
use crate::geometry::{Point2, wrap_angle};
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
}

impl Route {
    /// Straight from `from` to `goal`.
    pub(crate) fn straight(from: Point2, goal: Point2) -> Self {
        Self {
            waypoints: vec![from, goal],
            goal_index: 1,
            corner_speed_m_s: vec![f64::INFINITY, 0.0],
            leg_clearance_m: vec![f64::NAN; 2],
        }
    }

    /// Along `waypoints` (at least two: the start and the goal), the first leg current.
    pub(crate) fn along(waypoints: Vec<Point2>, corner_speed_m_s: Vec<f64>) -> Self {
        Self {
            leg_clearance_m: vec![f64::NAN; waypoints.len()],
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

    /// Forgets the legs' clearances (the known map changed).
    pub(crate) fn forget_clearance(&mut self) {
        self.leg_clearance_m.fill(f64::NAN);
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
