//! What happened at a collision: who drove into whom.
//!
//! A collision ends a run (see [`SimOutcome::Collision`](crate::SimOutcome::Collision)); this
//! module says how it happened, so a robot that drives into a wall or a person can be told apart
//! from one that stood still and was run into. The direction of contact is the unit vector from
//! the robot's centre to the nearest point of what it touched (the obstacle's surface, exact for
//! grid squares, the map's edge and both obstacle shapes); the robot's approach speed is its
//! velocity's component along that direction.

use serde::{Deserialize, Serialize};

use crate::geometry::{Point2, Rect};
use crate::shape::ObstacleShape;
use crate::sim::collision::for_blocked_cells_near;
use crate::sim::outcome::CollisionWith;
use crate::sim::world::World;

/// A robot approaching the obstacle faster than this at contact (m/s) drove into it; at or
/// below it the robot was at rest (or backing away) and the obstacle drove into the robot.
/// 0.02 m/s is the "small threshold": above the rounding of a stopped robot, below any
/// speed a planner drives on purpose (the paper's velocity resolution is 0.01 m/s per sample).
pub const MOVING_INTO_THRESHOLD_M_S: f64 = 0.02;

/// Who drove into whom.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CollisionKind {
    /// The robot's speed toward the obstacle at contact was above
    /// [`MOVING_INTO_THRESHOLD_M_S`]: the robot drove into it.
    MovingInto,
    /// The robot was stopped or moving away; the obstacle drove into it.
    HitAtRest,
}

impl CollisionKind {
    /// `moving_into` or `hit_at_rest`, as in the JSON and CSV outputs.
    pub fn name(&self) -> &'static str {
        match self {
            CollisionKind::MovingInto => "moving_into",
            CollisionKind::HitAtRest => "hit_at_rest",
        }
    }
}

/// How a collision happened: the kind and the speeds at the instant of contact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CollisionReport {
    /// Who drove into whom.
    pub kind: CollisionKind,
    /// What was hit (as in the outcome).
    pub with: CollisionWith,
    /// Time of contact (s).
    pub t_s: f64,
    /// |v| of the robot at contact (m/s).
    pub robot_speed_m_s: f64,
    /// The robot's velocity component toward the contact point (m/s; negative: moving away).
    pub robot_approach_speed_m_s: f64,
    /// |velocity| of the obstacle at contact (m/s); 0 for a wall or the map's edge.
    pub obstacle_speed_m_s: f64,
    /// The obstacle's velocity component toward the robot's centre (m/s); 0 for a wall.
    pub obstacle_approach_speed_m_s: f64,
}

/// The kind of a contact whose robot approach speed is `approach_m_s`.
pub fn classify(approach_m_s: f64) -> CollisionKind {
    if approach_m_s > MOVING_INTO_THRESHOLD_M_S {
        CollisionKind::MovingInto
    } else {
        CollisionKind::HitAtRest
    }
}

fn closest_on_rect(r: &Rect, p: Point2) -> Point2 {
    Point2::new(p.x.clamp(r.min.x, r.max.x), p.y.clamp(r.min.y, r.max.y))
}

/// Nearest point of the map's outside to `p` (a point on the edge of the map's rectangle).
fn closest_outside(bounds: &Rect, p: Point2) -> (f64, Point2) {
    let candidates = [
        (p.x - bounds.min.x, Point2::new(bounds.min.x, p.y)),
        (bounds.max.x - p.x, Point2::new(bounds.max.x, p.y)),
        (p.y - bounds.min.y, Point2::new(p.x, bounds.min.y)),
        (bounds.max.y - p.y, Point2::new(p.x, bounds.max.y)),
    ];
    candidates.into_iter().fold(
        (f64::INFINITY, p),
        |best, c| if c.0 < best.0 { c } else { best },
    )
}

/// Nearest point of the shape placed at `centre` to `p`.
fn closest_on_shape(shape: &ObstacleShape, centre: Point2, p: Point2) -> Point2 {
    match shape.square_at(centre) {
        Some(r) => closest_on_rect(&r, p),
        None => {
            let ObstacleShape::Disc { radius_m } = *shape else {
                return centre;
            };
            let d = centre.distance(p);
            if d <= radius_m || d == 0.0 {
                return p;
            }
            let k = radius_m / d;
            Point2::new(
                centre.x + (p.x - centre.x) * k,
                centre.y + (p.y - centre.y) * k,
            )
        }
    }
}

/// Unit vector from `p` to `q`, or `None` when they coincide (the centre on the obstacle).
fn direction(p: Point2, q: Point2) -> Option<Point2> {
    let d = p.distance(q);
    (d > 0.0 && d.is_finite()).then(|| Point2::new((q.x - p.x) / d, (q.y - p.y) / d))
}

fn dot(a: Point2, b: Point2) -> f64 {
    a.x * b.x + a.y * b.y
}

/// Classifies a contact with `with` at time `t_s`, the robot's centre at `p` moving with
/// velocity vector `robot_velocity` (m/s). `search_m` bounds the search for the touched grid
/// square (the robot's radius: at contact the square is within it).
///
/// When the centre lies on the obstacle (no direction; only a start inside an obstacle), the
/// robot's approach speed is taken as its full speed: any motion there is into the obstacle.
pub(crate) fn report(
    world: &World,
    with: CollisionWith,
    t_s: f64,
    p: Point2,
    robot_velocity: Point2,
    search_m: f64,
) -> CollisionReport {
    let robot_speed_m_s = robot_velocity.x.hypot(robot_velocity.y);
    let (contact, obstacle_velocity) = match with {
        CollisionWith::Static { .. } | CollisionWith::OutsideMap => {
            let truth = world.truth();
            let (mut best_d, mut best) = closest_outside(&truth.bounds(), p);
            for_blocked_cells_near(truth, p, p, search_m, |_, rect| {
                let q = closest_on_rect(&rect, p);
                let d = p.distance(q);
                if d < best_d {
                    best_d = d;
                    best = q;
                }
            });
            (best, Point2::new(0.0, 0.0))
        }
        CollisionWith::Moving { index } => match world.moving().get(index) {
            Some(o) => (
                closest_on_shape(&o.shape, o.position_at(t_s), p),
                o.velocity_at(t_s),
            ),
            None => (p, Point2::new(0.0, 0.0)),
        },
    };
    let (robot_approach_speed_m_s, obstacle_approach_speed_m_s) = match direction(p, contact) {
        Some(n) => (dot(robot_velocity, n), -dot(obstacle_velocity, n)),
        None => (
            robot_speed_m_s,
            obstacle_velocity.x.hypot(obstacle_velocity.y),
        ),
    };
    CollisionReport {
        kind: classify(robot_approach_speed_m_s),
        with,
        t_s,
        robot_speed_m_s,
        robot_approach_speed_m_s,
        obstacle_speed_m_s: obstacle_velocity.x.hypot(obstacle_velocity.y),
        obstacle_approach_speed_m_s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn threshold_splits_kinds() {
        assert_eq!(classify(0.5), CollisionKind::MovingInto);
        assert_eq!(
            classify(MOVING_INTO_THRESHOLD_M_S),
            CollisionKind::HitAtRest
        );
        assert_eq!(classify(0.0), CollisionKind::HitAtRest);
        assert_eq!(classify(-0.3), CollisionKind::HitAtRest);
    }

    #[test]
    fn closest_points() {
        let disc = ObstacleShape::Disc { radius_m: 1.0 };
        let q = closest_on_shape(&disc, Point2::new(0.0, 0.0), Point2::new(3.0, 0.0));
        assert!((q.x - 1.0).abs() < 1e-12 && q.y.abs() < 1e-12);
        let sq = ObstacleShape::Square { half_side_m: 0.5 };
        let q = closest_on_shape(&sq, Point2::new(0.0, 0.0), Point2::new(2.0, 2.0));
        assert_eq!(q, Point2::new(0.5, 0.5));
    }
}
