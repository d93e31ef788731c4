//! Simulation defaults that scale with the scenario, and what is left of the route when a run
//! ends early.
//!
//! The simulator's fixed default time limit (120 s, [`SimConfig::default`]) suits the paper's
//! 4-8 m maps but cuts off a long route on a building-size map while the robot is still making
//! progress (the warehouse map's ~67 m route at a 1 m/s robot timed out at 37.8 m). So when a
//! scenario sets no `simulation.max_time_s`, the time limit derives from the planned route and the
//! robot's speed: `3 x route length / v_max + 60 s`, never below the fixed default (short routes
//! keep exactly the limit they always had) and never beyond [`MAX_SIM_STEPS`] steps. The factor 3
//! covers the DWA's slower-than-v_max cruising, acceleration and turning on a cluttered route;
//! the 60 s covers waiting for moving obstacles and turning on the spot at the start.
//!
//! The simulator's other fixed defaults do not depend on the map's size: the stuck window
//! (10 s without 0.05 m of progress) and the sensor range (2 m) are about the robot, not the map,
//! and stay as they are.

use safenav::{
    GlobalPlanner, GridPlanner, GridPlannerParams, MAX_SIM_STEPS, Point2, Profile, SimConfig,
};

use crate::run_setup::robot_and_dwa;
use crate::scenario::Scenario;

/// Route length is driven this many times slower than at v_max, in the derived time limit.
pub const ROUTE_TIME_FACTOR: f64 = 3.0;

/// Seconds added to the derived time limit, whatever the route.
pub const ROUTE_TIME_SLACK_S: f64 = 60.0;

/// Where a run's time limit came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TimeLimitSource {
    /// The scenario's `simulation.max_time_s`.
    Scenario,
    /// Derived from the route ([`time_limit_for_route`]).
    Route,
}

/// A run's time limit and how it was found.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TimeLimit {
    /// The limit (s).
    pub max_time_s: f64,
    /// Where it came from.
    pub source: TimeLimitSource,
    /// The route it was derived from (m): the improved A* path from start to goal (the straight
    /// line when there is none). `None` when the scenario set the limit.
    pub route_length_m: Option<f64>,
}

/// `3 x route_length_m / max_speed_m_s + 60 s`, at least the simulator's default limit and at
/// most what [`MAX_SIM_STEPS`] steps of `dt_s` allow. Non-finite or non-positive inputs give the
/// default limit.
pub fn time_limit_for_route(route_length_m: f64, max_speed_m_s: f64, dt_s: f64) -> f64 {
    let floor = SimConfig::default().max_time_s;
    let derived = ROUTE_TIME_FACTOR * route_length_m / max_speed_m_s + ROUTE_TIME_SLACK_S;
    if !(derived.is_finite() && route_length_m >= 0.0 && max_speed_m_s > 0.0) {
        return floor;
    }
    let ceiling = if dt_s.is_finite() && dt_s > 0.0 {
        // One step below the bound, so that rounding in the step count cannot exceed it.
        (MAX_SIM_STEPS - 1) as f64 * dt_s
    } else {
        f64::INFINITY
    };
    derived.max(floor).min(ceiling.max(floor))
}

/// The time limit of a run of `s` in `profile`: the scenario's own, or derived from the route
/// (the same improved A* path, safenav profile, that random moving obstacles are placed on) and
/// the robot's speed.
pub fn scenario_time_limit(s: &Scenario, profile: Profile) -> TimeLimit {
    if let Some(t) = s.simulation.max_time_s {
        return TimeLimit {
            max_time_s: t,
            source: TimeLimitSource::Scenario,
            route_length_m: None,
        };
    }
    let route = route_length_m(s);
    let (limits, _) = robot_and_dwa(s, profile);
    let dt_s = s.simulation.dt_s.unwrap_or(SimConfig::default().dt_s);
    TimeLimit {
        max_time_s: time_limit_for_route(route, limits.max_speed_m_s, dt_s),
        source: TimeLimitSource::Route,
        route_length_m: Some(route),
    }
}

/// The scenario with its time limit filled in (see [`scenario_time_limit`]); returns the limit.
pub fn apply_time_limit(s: &mut Scenario, profile: Profile) -> TimeLimit {
    let limit = scenario_time_limit(s, profile);
    s.simulation.max_time_s = Some(limit.max_time_s);
    limit
}

/// Length of the improved A* path of `s` (m), or of the straight line when there is none.
fn route_length_m(s: &Scenario) -> f64 {
    let straight = s.start.position().distance(s.goal);
    let mut p = GridPlannerParams::improved(Profile::Safenav);
    p.safety_distance_m = s.safety_distance_m;
    p.robot_radius_m = s.robot_radius_m;
    let Ok(mut planner) = GridPlanner::new("route", &s.map.grid, p) else {
        return straight;
    };
    match planner.plan(s.start_cell, s.goal_cell) {
        Ok(plan) if plan.found() => polyline_length_m(&plan.waypoints),
        _ => straight,
    }
}

fn polyline_length_m(points: &[Point2]) -> f64 {
    points.windows(2).map(|w| w[0].distance(w[1])).sum()
}

/// How far `position` still is from the end of the polyline `route` (start first), along it:
/// from the nearest point of the route to `position`, plus the rest of the route. With fewer
/// than two points, the straight distance to the last one (0 for an empty route).
pub fn remaining_along_route_m(route: &[Point2], position: Point2) -> f64 {
    if route.len() < 2 {
        return route.last().map_or(0.0, |&g| position.distance(g));
    }
    // Suffix sums: rest[i] = length of route[i..].
    let mut rest = vec![0.0; route.len()];
    for i in (0..route.len() - 1).rev() {
        rest[i] = rest[i + 1] + route[i].distance(route[i + 1]);
    }
    let mut best = (f64::INFINITY, 0.0);
    for (i, w) in route.windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        let ab = Point2::new(b.x - a.x, b.y - a.y);
        let len2 = ab.x * ab.x + ab.y * ab.y;
        let t = if len2 > 0.0 {
            (((position.x - a.x) * ab.x + (position.y - a.y) * ab.y) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let q = Point2::new(a.x + t * ab.x, a.y + t * ab.y);
        let off = position.distance(q);
        if off < best.0 {
            best = (off, q.distance(b) + rest[i + 1]);
        }
    }
    best.1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_routes_keep_the_fixed_default_and_long_ones_scale() {
        assert_eq!(time_limit_for_route(5.0, 1.0, 0.1), 120.0);
        // The warehouse route: 67 m at 1 m/s.
        assert_eq!(time_limit_for_route(67.0, 1.0, 0.1), 261.0);
        assert_eq!(time_limit_for_route(67.0, 0.5, 0.1), 462.0);
        // Bounded by the simulator's step limit.
        let huge = time_limit_for_route(1e12, 1.0, 0.1);
        assert!(huge <= MAX_SIM_STEPS as f64 * 0.1, "{huge}");
        assert_eq!(time_limit_for_route(f64::NAN, 1.0, 0.1), 120.0);
        assert_eq!(time_limit_for_route(10.0, 0.0, 0.1), 120.0);
    }

    #[test]
    fn remaining_route_is_measured_along_the_polyline() {
        let route = [
            Point2::new(0.0, 0.0),
            Point2::new(10.0, 0.0),
            Point2::new(10.0, 10.0),
        ];
        assert!((remaining_along_route_m(&route, Point2::new(0.0, 0.0)) - 20.0).abs() < 1e-12);
        assert!((remaining_along_route_m(&route, Point2::new(4.0, 0.5)) - 16.0).abs() < 1e-12);
        assert!((remaining_along_route_m(&route, Point2::new(10.5, 7.0)) - 3.0).abs() < 1e-12);
        assert_eq!(
            remaining_along_route_m(&route[..1], Point2::new(3.0, 4.0)),
            5.0
        );
        assert_eq!(remaining_along_route_m(&[], Point2::new(3.0, 4.0)), 0.0);
    }
}
