//! The artificial potential field (Khatib 1986): the local half of the paper's AC-APF baseline
//! (ref [20], section 5.1, Fig. 10(d), Tables 3-4). The paper gives no equations or parameters
//! for it; this is the textbook form, with every choice below recorded in docs/paper-notes.md.
//!
//! Forces are virtual velocities (m/s) at the robot's centre `p`:
//!
//! - attraction toward the local goal `g`: `F_att = k_att (g - p)`, its magnitude capped at
//!   `k_att · attractive_saturation_m` (the conic well beyond that distance, so far goals do not
//!   swamp the repulsion);
//! - repulsion from the nearest static obstacle and from every dynamic obstacle within the
//!   influence distance `d0` of the robot disc: with `ρ` the distance from the disc's surface
//!   to the obstacle (floored at [`APF_MIN_DISTANCE_M`] so it never divides by zero),
//!   `|F_rep| = k_rep (1/ρ - 1/d0) / ρ²`, pointing away from the obstacle's nearest point. The
//!   static distance is the map's exact clearance ([`ObstacleView::static_clearance_m`]); its
//!   direction is the clearance's gradient (central differences, 1 cm apart; none on the medial
//!   axis, where it is undefined). Dynamic obstacles are taken where they are now.
//!
//! The total force `F` becomes a command: heading error `e = wrap(atan2 F - θ)`,
//! `ω = k_ω e` and `v = min(|F|, v_max) · max(cos e, 0)`; `v` is further capped so the circle
//! the robot drives at `ω_max` can still pass through the local goal
//! (`v <= ω_max · |g - p| / (2 |sin e|)`, no orbiting), and, when the caller gives the braking
//! room `D`, so the robot can stop within it (`v <= sqrt(2 v̇_b D)`), and (option
//! [`ApfParams::brake_to_clearance`], on by default) so it can stop within its clearance. The
//! command is then clipped
//! to the robot's reachable window `V_m ∩ V_d` over the caller's control period `dt_s`
//! (eqs 9-10). A zero force away from the goal (a local minimum: the APF's known weakness) stops
//! the robot and turns it toward the goal, reported as [`crate::LocalOutcome::NoAdmissible`]. Every output is finite.
//!
//! Complexity: O(1) exact clearance queries (five) plus O(dynamic obstacles) per command.

use serde::{Deserialize, Serialize};

use crate::geometry::{Point2, wrap_angle};
use crate::local::obstacles::{DynamicObstacle, ObstacleView};
use crate::local::robot::{RobotLimits, RobotState, non_negative, positive};
use crate::local::{LocalCommand, LocalError, LocalOutcome, LocalPlanner, LocalRequest};
use crate::shape::ObstacleShape;

/// The surface distance below which the repulsion stops growing (m): the robot is then already
/// touching, and a finite force is more useful than an infinite one.
pub const APF_MIN_DISTANCE_M: f64 = 1e-3;

/// Spacing of the central differences of the clearance gradient (m).
const GRADIENT_STEP_M: f64 = 0.01;

/// Parameters of [`Apf`]. The paper gives none; the defaults are ours (docs/paper-notes.md).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ApfParams {
    /// Attraction gain `k_att` (1/s, finite, > 0). Default 5.0.
    pub attractive_gain: f64,
    /// Distance beyond which the attraction stops growing (m, finite, > 0). Default 0.2 (the
    /// waypoint radius), so the attraction toward a local goal is a constant 1 m/s until the
    /// goal is passed: the local goals are key turning nodes, next to obstacles, where a
    /// distance-proportional pull would lose against the repulsion.
    pub attractive_saturation_m: f64,
    /// Repulsion gain `k_rep` (m³/s, finite, >= 0; 0 turns repulsion off). Default 0.0005:
    /// with `d0` = 0.3 m, 3.3 m/s at 0.05 m from the disc's surface, 0.33 m/s at 0.1 m and
    /// 0.03 m/s at 0.2 m.
    pub repulsive_gain: f64,
    /// Influence distance `d0` from the robot disc's surface (m, finite, > 0). Default 0.3
    /// (one and a half cells of the paper's maps).
    pub influence_distance_m: f64,
    /// Heading gain `k_ω` (1/s, finite, > 0): `ω = k_ω e` before the limits. Default 2.0.
    pub heading_gain: f64,
    /// Configured control period (s, finite, > 0), the default a caller passes as the request's
    /// `dt_s` (over which the window of reachable velocities, eq 10, is taken). Default 0.1 (the
    /// paper's simulation).
    pub control_period_s: f64,
    /// Cap the speed so the robot can brake to a stop within its current clearance after
    /// holding the command for one period, `v T + v² / (2 v̇_b) <= c - r` with `c` the exact
    /// clearance to every known obstacle and `r` the radius (not in Khatib's APF: without it the paper's 0.2 m/s² robot cannot stop in
    /// the 0.6 m passages it is sent through). Default true.
    pub brake_to_clearance: bool,
    /// Cap the speed so the robot can stop within the request's `braking_room_m` (at the goal;
    /// safenav). Off: the room is ignored (the paper). Default true.
    #[serde(default = "default_true")]
    pub stop_at_goal: bool,
}

fn default_true() -> bool {
    true
}

impl Default for ApfParams {
    fn default() -> Self {
        Self {
            attractive_gain: 5.0,
            attractive_saturation_m: 0.2,
            repulsive_gain: 0.0005,
            influence_distance_m: 0.3,
            heading_gain: 2.0,
            control_period_s: 0.1,
            brake_to_clearance: true,
            stop_at_goal: true,
        }
    }
}

impl ApfParams {
    /// Checks every field, naming the first bad one.
    pub fn validate(&self) -> Result<(), LocalError> {
        positive("attractive_gain", self.attractive_gain)?;
        positive("attractive_saturation_m", self.attractive_saturation_m)?;
        non_negative("repulsive_gain", self.repulsive_gain)?;
        positive("influence_distance_m", self.influence_distance_m)?;
        positive("heading_gain", self.heading_gain)?;
        positive("control_period_s", self.control_period_s)?;
        Ok(())
    }
}

/// The forces at one position (virtual velocities, m/s).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ApfForces {
    /// Toward the local goal.
    pub attractive: Point2,
    /// Away from the static obstacles and the dynamic ones, summed.
    pub repulsive: Point2,
}

impl ApfForces {
    /// `attractive + repulsive`.
    pub fn total(&self) -> Point2 {
        Point2::new(
            self.attractive.x + self.repulsive.x,
            self.attractive.y + self.repulsive.y,
        )
    }
}

/// The APF local planner (see the module docs).
#[derive(Debug, Clone)]
pub struct Apf {
    limits: RobotLimits,
    params: ApfParams,
}

impl Apf {
    /// A planner for a robot with `limits`.
    pub fn new(limits: RobotLimits, params: ApfParams) -> Result<Self, LocalError> {
        limits.validate()?;
        params.validate()?;
        Ok(Self { limits, params })
    }

    /// The parameters.
    pub fn params(&self) -> &ApfParams {
        &self.params
    }

    /// The robot limits.
    pub fn limits(&self) -> &RobotLimits {
        &self.limits
    }

    /// Repulsion magnitude at surface distance `rho_m` (0 beyond `d0`).
    fn repulsion(&self, rho_m: f64) -> f64 {
        let d0 = self.params.influence_distance_m;
        if rho_m.is_nan() || rho_m >= d0 {
            return 0.0;
        }
        let rho = rho_m.max(APF_MIN_DISTANCE_M);
        self.params.repulsive_gain * (1.0 / rho - 1.0 / d0) / (rho * rho)
    }

    /// The attractive and repulsive forces at `p` for `local_goal` (finite inputs give finite
    /// forces).
    pub fn forces(&self, p: Point2, local_goal: Point2, view: &ObstacleView<'_>) -> ApfForces {
        let mut out = ApfForces::default();
        if !(p.is_finite() && local_goal.is_finite()) {
            return out;
        }
        let (dx, dy) = (local_goal.x - p.x, local_goal.y - p.y);
        let dist = dx.hypot(dy);
        let k = self.params.attractive_gain;
        let cap = self.params.attractive_saturation_m;
        let scale = if dist > cap { k * cap / dist } else { k };
        out.attractive = Point2::new(dx * scale, dy * scale);

        let radius = self.limits.radius_m;
        let d0 = self.params.influence_distance_m;
        let mut rep = Point2::new(0.0, 0.0);
        let clearance = view.static_clearance_m(p);
        let magnitude = self.repulsion(clearance - radius);
        if magnitude > 0.0 {
            let h = GRADIENT_STEP_M;
            let c = |x: f64, y: f64| view.static_clearance_m(Point2::new(x, y));
            let gx = c(p.x + h, p.y) - c(p.x - h, p.y);
            let gy = c(p.x, p.y + h) - c(p.x, p.y - h);
            let n = gx.hypot(gy);
            if n > 1e-12 && n.is_finite() {
                rep.x += magnitude * gx / n;
                rep.y += magnitude * gy / n;
            }
        }
        for o in view.dynamic() {
            let Some((dir, distance)) = away_from(o, p) else {
                continue;
            };
            if distance - radius >= d0 {
                continue;
            }
            let m = self.repulsion(distance - radius);
            rep.x += m * dir.x;
            rep.y += m * dir.y;
        }
        out.repulsive = rep;
        out
    }
}

/// The unit vector from `o`'s nearest point to `p`, and the distance; `None` when `p` is the
/// obstacle's centre (no direction).
fn away_from(o: &DynamicObstacle, p: Point2) -> Option<(Point2, f64)> {
    let q = Point2::new(p.x - o.position.x, p.y - o.position.y);
    let d = match o.shape {
        ObstacleShape::Square { half_side_m: h } => {
            let nearest = Point2::new(q.x.clamp(-h, h), q.y.clamp(-h, h));
            let d = Point2::new(q.x - nearest.x, q.y - nearest.y);
            // Inside the square: push away from its centre.
            if d.x == 0.0 && d.y == 0.0 { q } else { d }
        }
        ObstacleShape::Disc { .. } => q,
    };
    let n = d.x.hypot(d.y);
    if !(n > 1e-12 && n.is_finite()) {
        return None;
    }
    let distance = o.distance_to_point(p, 0.0);
    Some((Point2::new(d.x / n, d.y / n), distance))
}

impl LocalPlanner for Apf {
    fn name(&self) -> &str {
        "apf"
    }

    fn command(&mut self, request: &LocalRequest<'_>) -> Result<LocalCommand, LocalError> {
        request.validate()?;
        let state: &RobotState = &request.state;
        let p = state.pose.position();
        let goal = request.local_goal;
        let f = self.forces(p, goal, &request.view).total();
        let force = f.x.hypot(f.y);
        let goal_distance = p.distance(goal);
        let limits = &self.limits;
        let mut outcome = LocalOutcome::Selected;
        let (v_des, w_des) = if force > 1e-9 && force.is_finite() {
            let e = wrap_angle(f.y.atan2(f.x) - state.pose.yaw);
            let mut v = force.min(limits.max_speed_m_s) * e.cos().max(0.0);
            let s = e.sin().abs();
            if s > 1e-9 {
                v = v.min(limits.max_angular_speed_rad_s * goal_distance / (2.0 * s));
            }
            (v, self.params.heading_gain * e)
        } else if goal_distance > 1e-9 {
            // A local minimum: stop and face the goal.
            outcome = LocalOutcome::NoAdmissible;
            let e = wrap_angle((goal.y - p.y).atan2(goal.x - p.x) - state.pose.yaw);
            (0.0, self.params.heading_gain * e)
        } else {
            (0.0, 0.0)
        };
        let mut v_des = v_des;
        if let Some(d) = request.braking_room_m
            && self.params.stop_at_goal
        {
            v_des = v_des.min((2.0 * limits.linear_decel_m_s2 * d).sqrt());
        }
        if self.params.brake_to_clearance {
            // The largest v that can still stop within the free distance when the command is
            // held for one period (the caller's dt) first: v T + v² / (2 v̇_b) <= free.
            let free = (request.view.clearance_m(p, 0.0) - limits.radius_m).max(0.0);
            let at = limits.linear_decel_m_s2 * request.dt_s;
            let a = limits.linear_decel_m_s2;
            v_des = v_des.min((at * at + 2.0 * a * free).sqrt() - at);
        }
        let w_des = w_des.clamp(
            -limits.max_angular_speed_rad_s,
            limits.max_angular_speed_rad_s,
        );
        let window = limits.reachable_window(state, request.dt_s);
        let v = v_des.clamp(window.v_min_m_s, window.v_max_m_s);
        let w = w_des.clamp(window.omega_min_rad_s, window.omega_max_rad_s);
        // Everything above is finite for finite inputs; never hand out NaN regardless.
        let (v, w) = if v.is_finite() && w.is_finite() {
            (v, w)
        } else {
            (
                0.0f64.clamp(window.v_min_m_s, window.v_max_m_s),
                0.0f64.clamp(window.omega_min_rad_s, window.omega_max_rad_s),
            )
        };
        Ok(LocalCommand {
            v_m_s: v,
            omega_rad_s: w,
            outcome,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clearance::ClearanceMap;
    use crate::geometry::Pose2;
    use crate::grid::{Cell, CellState, OccupancyGrid};

    /// 20 x 20 cells of 0.2 m with a wall along x = 2.0..2.2 m.
    fn walled() -> OccupancyGrid {
        let mut g = OccupancyGrid::new(20, 20, 0.2, Point2::new(0.0, 0.0)).unwrap();
        for y in 0..20 {
            g.set(Cell::new(10, y), CellState::Occupied).unwrap();
        }
        g
    }

    fn request<'a>(state: RobotState, goal: Point2, view: ObstacleView<'a>) -> LocalRequest<'a> {
        LocalRequest {
            state,
            local_goal: goal,
            view,
            weights: None,
            global_cost: None,
            braking_room_m: None,
            dt_s: ApfParams::default().control_period_s,
            clearance_margin_m: None,
        }
    }

    fn apf() -> Apf {
        Apf::new(RobotLimits::paper_simulation(), ApfParams::default()).unwrap()
    }

    #[test]
    fn repulsion_pushes_away_from_a_nearby_wall() {
        let grid = walled();
        let cm = ClearanceMap::new(&grid);
        let view = ObstacleView::new(&grid, &cm, &[]).unwrap();
        let planner = apf();
        // 0.15 m left of the wall (x = 1.85), goal straight up along the wall.
        let p = Point2::new(1.85, 2.0);
        let f = planner.forces(p, Point2::new(1.85, 3.5), &view);
        assert!(f.repulsive.x < 0.0, "{f:?}");
        assert!(f.repulsive.y.abs() < 1e-9);
        // Closer means stronger.
        let g = planner.forces(Point2::new(1.9, 2.0), Point2::new(1.9, 3.5), &view);
        assert!(g.repulsive.x < f.repulsive.x);
        // Far from the wall: no repulsion (0.4 m influence + 0.05 m radius).
        let far = planner.forces(Point2::new(1.0, 2.0), Point2::new(1.0, 3.5), &view);
        assert_eq!(far.repulsive, Point2::new(0.0, 0.0));
        // Heading north along the wall, the command turns away from it (left, ω > 0).
        let state = RobotState::new(Pose2::new(1.9, 2.0, std::f64::consts::FRAC_PI_2), 0.3, 0.0);
        let c = apf()
            .command(&request(state, Point2::new(1.9, 3.5), view))
            .unwrap();
        assert!(c.omega_rad_s > 0.0, "{c:?}");
    }

    #[test]
    fn a_moving_obstacle_repels_too() {
        let grid = OccupancyGrid::new(20, 20, 0.2, Point2::new(0.0, 0.0)).unwrap();
        let cm = ClearanceMap::new(&grid);
        let o = [DynamicObstacle {
            shape: ObstacleShape::cell_square(0.2),
            position: Point2::new(2.0, 2.3),
            velocity_m_s: Point2::new(0.1, 0.0),
            appears_at_s: 0.0,
            vanishes_at_s: f64::INFINITY,
            hypothetical: false,
        }];
        let view = ObstacleView::new(&grid, &cm, &o).unwrap();
        let f = apf().forces(Point2::new(2.0, 2.0), Point2::new(2.0, 3.5), &view);
        assert!(f.repulsive.y < 0.0 && f.repulsive.x.abs() < 1e-12, "{f:?}");
    }

    #[test]
    fn attraction_pulls_toward_the_goal() {
        let grid = OccupancyGrid::new(20, 20, 0.2, Point2::new(0.0, 0.0)).unwrap();
        let cm = ClearanceMap::new(&grid);
        let view = ObstacleView::new(&grid, &cm, &[]).unwrap();
        let p = Point2::new(2.0, 2.0);
        let f = apf().forces(p, Point2::new(3.5, 2.0), &view);
        assert!(f.attractive.x > 0.0 && f.attractive.y == 0.0);
        assert_eq!(f.repulsive, Point2::new(0.0, 0.0));
        // Saturated at k_att · 0.2 m.
        assert!((f.attractive.x - 1.0).abs() < 1e-12);
        // Goal to the left of the heading: turn left; goal ahead: speed up.
        let state = RobotState::new(Pose2::new(2.0, 2.0, 0.0), 0.2, 0.0);
        let mut planner = apf();
        let left = planner
            .command(&request(state, Point2::new(2.0, 3.5), view))
            .unwrap();
        assert!(left.omega_rad_s > 0.0);
        let ahead = planner
            .command(&request(state, Point2::new(3.5, 2.0), view))
            .unwrap();
        assert!(ahead.v_m_s > 0.2 && ahead.omega_rad_s.abs() < 1e-12);
    }

    #[test]
    fn commands_stay_inside_the_limits_and_the_window() {
        let grid = walled();
        let cm = ClearanceMap::new(&grid);
        let limits = RobotLimits::paper_simulation();
        let mut planner = Apf::new(limits, ApfParams::default()).unwrap();
        let o = [DynamicObstacle {
            shape: ObstacleShape::Disc { radius_m: 0.1 },
            position: Point2::new(1.0, 1.0),
            velocity_m_s: Point2::new(0.0, 0.0),
            appears_at_s: 0.0,
            vanishes_at_s: f64::INFINITY,
            hypothetical: false,
        }];
        let view = ObstacleView::new(&grid, &cm, &o).unwrap();
        for i in 0..400 {
            let t = i as f64;
            let p = Point2::new(0.1 + (t * 0.37) % 3.8, 0.1 + (t * 0.61) % 3.8);
            let state = RobotState::new(
                Pose2::new(p.x, p.y, wrap_angle(t * 0.9)),
                ((t * 0.13) % 1.2) - 0.1,
                ((t * 0.07) % 0.8) - 0.4,
            );
            let goal = Point2::new((t * 0.53) % 4.0, (t * 0.29) % 4.0);
            let mut r = request(state, goal, view);
            r.braking_room_m = (i % 2 == 0).then_some(p.distance(goal));
            let c = planner.command(&r).unwrap();
            assert!(c.v_m_s.is_finite() && c.omega_rad_s.is_finite());
            let window = limits.reachable_window(&state, 0.1);
            assert!(window.contains(c.v_m_s, c.omega_rad_s, 1e-12), "{c:?}");
            if limits
                .velocity_limits()
                .contains(state.v_m_s, state.omega_rad_s, 0.0)
            {
                assert!(
                    limits
                        .velocity_limits()
                        .contains(c.v_m_s, c.omega_rad_s, 1e-12)
                );
            }
        }
    }

    #[test]
    fn degenerate_inputs_give_no_nan() {
        let grid = walled();
        let cm = ClearanceMap::new(&grid);
        let view = ObstacleView::new(&grid, &cm, &[]).unwrap();
        let mut planner = apf();
        let at = |x, y| RobotState::new(Pose2::new(x, y, 0.0), 0.0, 0.0);
        // On the goal, in the open: stand still.
        let c = planner
            .command(&request(at(1.0, 1.0), Point2::new(1.0, 1.0), view))
            .unwrap();
        assert_eq!((c.v_m_s, c.omega_rad_s), (0.0, 0.0));
        // Inside the wall, outside the map, on the goal next to the wall: finite.
        for (x, y) in [(2.1, 2.0), (-1.0, 5.0), (1.96, 2.0)] {
            let c = planner
                .command(&request(at(x, y), Point2::new(x, y), view))
                .unwrap();
            assert!(c.v_m_s.is_finite() && c.omega_rad_s.is_finite());
        }
        // A dynamic obstacle centred on the robot has no direction: ignored, finite.
        let o = [DynamicObstacle {
            shape: ObstacleShape::Disc { radius_m: 0.1 },
            position: Point2::new(1.0, 1.0),
            velocity_m_s: Point2::new(0.0, 0.0),
            appears_at_s: 0.0,
            vanishes_at_s: f64::INFINITY,
            hypothetical: false,
        }];
        let view2 = ObstacleView::new(&grid, &cm, &o).unwrap();
        let c = planner
            .command(&request(at(1.0, 1.0), Point2::new(1.5, 1.0), view2))
            .unwrap();
        assert!(c.v_m_s.is_finite() && c.omega_rad_s.is_finite());
        // Attraction exactly cancelled by repulsion: a local minimum, reported as a fallback.
        let p = Point2::new(1.85, 2.0);
        let f = planner.forces(p, Point2::new(5.0, 2.0), &view);
        let params = ApfParams {
            // Pick the gain that cancels the saturated attraction at this point.
            repulsive_gain: ApfParams::default().repulsive_gain * 1.0 / (-f.repulsive.x),
            ..ApfParams::default()
        };
        let mut balanced = Apf::new(RobotLimits::paper_simulation(), params).unwrap();
        let c = balanced
            .command(&request(at(1.85, 2.0), Point2::new(5.0, 2.0), view))
            .unwrap();
        assert!(
            c.outcome == LocalOutcome::NoAdmissible && c.v_m_s == 0.0,
            "{c:?}"
        );
        // Non-finite input is refused, naming it.
        let bad = RobotState::new(Pose2::new(f64::NAN, 1.0, 0.0), 0.0, 0.0);
        assert!(matches!(
            planner.command(&request(bad, Point2::new(1.0, 1.0), view)),
            Err(LocalError::InvalidInput {
                name: "state.pose.x",
                ..
            })
        ));
        let mut r = request(at(1.0, 1.0), Point2::new(1.0, 1.0), view);
        r.braking_room_m = Some(-1.0);
        assert!(matches!(
            planner.command(&r),
            Err(LocalError::InvalidInput {
                name: "braking_room_m",
                ..
            })
        ));
        let mut r = request(at(1.0, 1.0), Point2::new(1.5, 1.0), view);
        for dt in [0.0, -0.1, f64::NAN, f64::INFINITY] {
            r.dt_s = dt;
            assert!(matches!(
                planner.command(&r),
                Err(LocalError::InvalidInput { name: "dt_s", .. })
            ));
        }
    }

    #[test]
    fn bad_parameters_are_named() {
        let l = RobotLimits::paper_simulation();
        let d = ApfParams::default();
        let name = |p: ApfParams| match Apf::new(l, p) {
            Err(LocalError::InvalidParameter { name, .. }) => name,
            other => panic!("expected an error, got {other:?}"),
        };
        assert_eq!(
            name(ApfParams {
                attractive_gain: f64::NAN,
                ..d
            }),
            "attractive_gain"
        );
        assert_eq!(
            name(ApfParams {
                repulsive_gain: -1.0,
                ..d
            }),
            "repulsive_gain"
        );
        assert_eq!(
            name(ApfParams {
                influence_distance_m: 0.0,
                ..d
            }),
            "influence_distance_m"
        );
        assert_eq!(
            name(ApfParams {
                heading_gain: f64::INFINITY,
                ..d
            }),
            "heading_gain"
        );
        assert_eq!(
            name(ApfParams {
                control_period_s: 0.0,
                ..d
            }),
            "control_period_s"
        );
        assert_eq!(
            name(ApfParams {
                attractive_saturation_m: -1.0,
                ..d
            }),
            "attractive_saturation_m"
        );
    }
}
