//! Crossing a patrol's line from a wait (issue 10: never freeze).
//!
//! The DWA rolls out constant velocities within one cycle's reach of the current one. A robot at
//! rest beside a patrol's sweep therefore sees only creeping into it, which the patrol meets
//! whenever it comes back: every forward sample is unsafe, standing still is safe, and it waits
//! until the recoveries give up (paper-30b seeds 30 and 42: 25 s beside a sweep 0.5 m long, the
//! patrol passing 3-150 mm from the footprint every 2.5 s). A crossing is planned instead as one
//! manoeuvre: straight along the heading, accelerating at the limit to a cruise speed, braking
//! to rest once the footprint is out of every sweep, and resting there. It is taken only when
//! the whole manoeuvre, the rest included, keeps the margin from every predicted obstacle (the
//! tracked ones, their mirror images through their turns, and every place an obstacle whose
//! end was never seen may be by then), and when the straight line keeps the margin from the
//! known walls and follows the route. It is checked again every cycle from the state reached;
//! when the check fails, the local planner has the robot again.

use crate::geometry::{Point2, point_segment_distance};
use crate::local::obstacles::DynamicObstacle;
use crate::local::robot::{RobotLimits, RobotState};
use crate::nav::controller::Sensed;
use crate::nav::recovery::toward;

use super::Navigator;
use super::detour::{Sweep, sweeps_of};

/// A sweep further ahead along the route than this (m) is not crossed from here: the local
/// planner drives up to it first.
const LOOKAHEAD_M: f64 = 2.0;
/// The robot waits when it and its command are this slow (m/s).
const WAIT_SPEED_M_S: f64 = 0.02;
/// Cruise speeds tried, as fractions of the top speed, fastest (least time in the sweep) first.
const CRUISE_FRACTIONS: [f64; 4] = [1.0, 0.7, 0.5, 0.3];
/// Substeps of a control period in the check.
const SUBSTEPS: usize = 2;

/// What a crossing needs to know of the robot and its world.
struct CrossingCheck<'a> {
    limits: &'a RobotLimits,
    obstacles: &'a [DynamicObstacle],
    clearance: &'a crate::clearance::ClearanceMap,
    /// From the walls.
    margin_m: f64,
    /// From the moving obstacles.
    dynamic_margin_m: f64,
    rest_s: f64,
    reach_s: f64,
    dt_s: f64,
}

impl Navigator {
    /// This cycle's crossing command `(v, ω, started)`, or `None` to use the local planner's
    /// (see the module docs). `commanded_v_m_s`: the local planner's choice; `margin_m`: the
    /// clearance margin of this cycle.
    pub(super) fn crossing_command(
        &mut self,
        state: &RobotState,
        sensed: &Sensed<'_>,
        dt_s: f64,
        commanded_v_m_s: f64,
        margin_m: f64,
    ) -> Option<(f64, f64, bool)> {
        if !self.params.cross_patrols {
            return None;
        }
        let active = self.crossing_cruise_m_s.take();
        let waiting =
            state.v_m_s.abs() <= WAIT_SPEED_M_S && commanded_v_m_s.abs() <= WAIT_SPEED_M_S;
        if (active.is_none() && !waiting) || state.v_m_s < 0.0 {
            return None;
        }
        let l = self.params.limits;
        // The straight line holds only while the turn rate can be zeroed this cycle.
        if state.omega_rad_s.abs() > l.angular_accel_rad_s2 * dt_s {
            return None;
        }
        let res = self.known.resolution_m();
        let sweeps = sweeps_of(&self.patrol, sensed.moving, res);
        if sweeps.is_empty() {
            return None;
        }
        let position = state.pose.position();
        let mut ahead = vec![position];
        ahead.extend_from_slice(&self.route.waypoints()[self.route.goal_index()..]);
        let (s_in, s_out) = first_inside(&ahead, &sweeps, 0.25 * res)?;
        if s_in > LOOKAHEAD_M {
            return None;
        }
        let s_clear = s_out + l.radius_m + margin_m;
        let yaw = state.pose.yaw;
        let dir = Point2::new(yaw.cos(), yaw.sin());
        let along = |s: f64| Point2::new(position.x + s * dir.x, position.y + s * dir.y);
        // The line must be the route's way through (within half a cell).
        if !samples(s_clear, 0.25 * res).all(|s| polyline_distance(&ahead, along(s)) <= 0.5 * res) {
            return None;
        }
        // A robot waiting closer to a patrol than the margin (it passes by) may cross keeping
        // half its present gap: no closer than waiting there lets it come.
        let gap_now_m = self
            .dynamic
            .iter()
            .map(|o| o.shape.distance_to_point_m(o.position, position) - l.radius_m)
            .fold(f64::INFINITY, f64::min);
        let check = CrossingCheck {
            limits: &l,
            obstacles: &self.dynamic_with_turns,
            clearance: &self.clearance,
            margin_m,
            dynamic_margin_m: margin_m.min(0.5 * gap_now_m),
            rest_s: self.params.dwa.rest_horizon_s,
            reach_s: self.prediction_reach_s(),
            dt_s,
        };
        let cruise = active
            .into_iter()
            .chain(CRUISE_FRACTIONS.iter().map(|f| f * l.max_speed_m_s))
            .find(|&v_c| v_c > 0.0 && check.safe(position, dir, state.v_m_s, v_c, s_clear))?;
        self.crossing_cruise_m_s = Some(cruise);
        let v = toward(state.v_m_s, cruise, l.linear_accel_m_s2 * dt_s);
        Some((v, 0.0, active.is_none()))
    }
}

impl CrossingCheck<'_> {
    /// The manoeuvre from `p0` along `dir` at `v0`: speed toward `v_c` at the limit each
    /// period until `s_clear` is passed, then braking to rest, then `rest_s` at rest; true when
    /// every position keeps the margin from the walls and from every predicted obstacle.
    fn safe(&self, p0: Point2, dir: Point2, v0: f64, v_c: f64, s_clear: f64) -> bool {
        let l = self.limits;
        let h = self.dt_s / SUBSTEPS as f64;
        let u_max = self.fastest_obstacle();
        let (mut s, mut v, mut t) = (0.0, v0, 0.0);
        let mut rest_from: Option<f64> = None;
        loop {
            // This period's command (the first is this cycle's).
            v = if s < s_clear {
                toward(v, v_c, l.linear_accel_m_s2 * self.dt_s)
            } else {
                toward(v, 0.0, l.linear_decel_m_s2 * self.dt_s)
            };
            if v == 0.0 && s >= s_clear && rest_from.is_none() {
                rest_from = Some(t);
            }
            if rest_from.is_some_and(|r| t > r + self.rest_s) {
                return true;
            }
            if t > self.reach_s {
                return false;
            }
            for _ in 0..SUBSTEPS {
                // The distances are 1-Lipschitz in both positions: a substep's start with the
                // substep's relative motion as slack covers all of it.
                let p = Point2::new(p0.x + s * dir.x, p0.y + s * dir.y);
                let slack = (v + u_max) * h;
                if self.clearance.point_clearance_m(p) < l.radius_m + self.margin_m + v * h
                    || !self.clear_of_obstacles(p, t, slack)
                {
                    return false;
                }
                s += v * h;
                t += h;
            }
        }
    }

    fn fastest_obstacle(&self) -> f64 {
        self.obstacles
            .iter()
            .map(|o| o.velocity_m_s.x.hypot(o.velocity_m_s.y))
            .fold(0.0, f64::max)
    }

    /// The robot's disc at `p` at prediction time `t` keeps the margin (plus `slack`) from
    /// every obstacle there at `t`; an obstacle that may turn back any moment may be anywhere
    /// on `position ± velocity t`.
    fn clear_of_obstacles(&self, p: Point2, t: f64, slack: f64) -> bool {
        let need = self.limits.radius_m + self.dynamic_margin_m + slack;
        self.obstacles.iter().all(|o| {
            if o.hypothetical {
                let (ux, uy) = (o.velocity_m_s.x * t, o.velocity_m_s.y * t);
                let a = Point2::new(o.position.x - ux, o.position.y - uy);
                let b = Point2::new(o.position.x + ux, o.position.y + uy);
                point_segment_distance(p, a, b) - o.shape.bounding_radius_m() >= need
            } else if o.appears_at_s <= t && t < o.vanishes_at_s {
                let c = Point2::new(
                    o.position.x + o.velocity_m_s.x * t,
                    o.position.y + o.velocity_m_s.y * t,
                );
                o.shape.distance_to_point_m(c, p) >= need
            } else {
                true
            }
        })
    }
}

/// `0, step, 2 step, ..., len` (the end included).
fn samples(len: f64, step: f64) -> impl Iterator<Item = f64> {
    let n = (len / step).ceil().max(1.0) as usize;
    (0..=n).map(move |k| len * k as f64 / n as f64)
}

/// Distance from `p` to the polyline `points`.
fn polyline_distance(points: &[Point2], p: Point2) -> f64 {
    points
        .windows(2)
        .map(|w| point_segment_distance(p, w[0], w[1]))
        .fold(f64::INFINITY, f64::min)
}

/// Arc lengths `(in, out)` along `points` of the first stretch inside any sweep, sampled every
/// `step` (in is 0 when the polyline starts inside).
fn first_inside(points: &[Point2], sweeps: &[Sweep], step: f64) -> Option<(f64, f64)> {
    let mut start: Option<f64> = None;
    let mut s0 = 0.0;
    for leg in points.windows(2) {
        let len = leg[0].distance(leg[1]);
        for f in samples(len, step) {
            let q = if len > 0.0 { f / len } else { 0.0 };
            let p = Point2::new(
                leg[0].x + q * (leg[1].x - leg[0].x),
                leg[0].y + q * (leg[1].y - leg[0].y),
            );
            let inside = sweeps.iter().any(|w| w.contains(p));
            match (start, inside) {
                (None, true) => start = Some(s0 + f),
                (Some(a), false) => return Some((a, s0 + f)),
                _ => {}
            }
        }
        s0 += len;
    }
    // Inside to the end of the route (the goal in a sweep): nothing to cross to.
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clearance::ClearanceMap;
    use crate::grid::OccupancyGrid;
    use crate::shape::ObstacleShape;

    fn obstacle(x: f64, y: f64, ux: f64, uy: f64, hypothetical: bool) -> DynamicObstacle {
        DynamicObstacle {
            shape: ObstacleShape::Square { half_side_m: 0.1 },
            position: Point2::new(x, y),
            velocity_m_s: Point2::new(ux, uy),
            appears_at_s: 0.0,
            vanishes_at_s: f64::INFINITY,
            hypothetical,
        }
    }

    /// The paper robot at rest at (1, 2) facing +x in an open 4 m room, crossing to 0.6 m.
    fn crosses(obstacles: &[DynamicObstacle]) -> bool {
        let grid = OccupancyGrid::new(40, 40, 0.1, Point2::default()).unwrap();
        let clearance = ClearanceMap::new(&grid);
        let limits = RobotLimits::paper_simulation();
        let check = CrossingCheck {
            limits: &limits,
            obstacles,
            clearance: &clearance,
            margin_m: 0.05,
            dynamic_margin_m: 0.05,
            rest_s: 4.0,
            reach_s: 9.1,
            dt_s: 0.1,
        };
        let dir = Point2::new(1.0, 0.0);
        check.safe(Point2::new(1.0, 2.0), dir, 0.0, 1.0, 0.6)
    }

    #[test]
    fn a_crossing_is_taken_only_when_all_of_it_and_the_rest_stay_clear() {
        // Nothing about: clear (the walls are 1 m away and more).
        assert!(crosses(&[]));
        // A patrol across the line at x = 1.3 m, now at its far end and leaving: clear.
        assert!(crosses(&[obstacle(1.3, 3.5, 0.0, 0.3, false)]));
        // Coming down the line from 1.5 m away: the robot is past x = 1.3 m (at about 1.8 s)
        // while the obstacle is still near y = 2.9 m, and it rests beyond the line: clear.
        // From 0.6 m away the obstacle is at the line when the robot is: not clear.
        assert!(crosses(&[obstacle(1.3, 3.5, 0.0, -0.3, false)]));
        assert!(!crosses(&[obstacle(1.3, 2.6, 0.0, -0.3, false)]));
        // Where the robot comes to rest (about 1.8 m along): a walker coming along the line
        // toward that spot meets it at rest.
        assert!(!crosses(&[obstacle(3.5, 2.0, -0.3, 0.0, false)]));
        // Receding from the line with its far end unseen: it may turn back any moment, and
        // from 0.5 m it could be back before the robot is through.
        assert!(!crosses(&[obstacle(1.3, 2.5, 0.0, -0.3, true)]));
        assert!(crosses(&[obstacle(1.3, 3.9, 0.0, -0.05, true)]));
    }

    #[test]
    fn the_first_stretch_inside_a_sweep_along_a_polyline() {
        let sweeps = [Sweep {
            a: Point2::new(1.0, 0.0),
            b: Point2::new(1.0, 2.0),
            reach_m: 0.2,
        }];
        let route = [
            Point2::new(0.0, 1.0),
            Point2::new(0.5, 1.0),
            Point2::new(3.0, 1.0),
        ];
        let (a, b) = first_inside(&route, &sweeps, 0.01).unwrap();
        assert!(
            (a - 0.8).abs() <= 0.011 && (b - 1.2).abs() <= 0.011,
            "{a} {b}"
        );
        // Starting inside: from 0.
        let (a, b) = first_inside(&route[1..], &sweeps, 0.01).unwrap();
        assert!(a == 0.0 || a <= 0.31, "{a}");
        assert!((b - 0.7).abs() <= 0.011, "{b}");
        // Ending inside: nothing to cross to.
        assert!(
            first_inside(
                &[Point2::new(0.0, 1.0), Point2::new(1.0, 1.0)],
                &sweeps,
                0.01
            )
            .is_none()
        );
    }
}
