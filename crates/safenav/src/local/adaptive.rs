//! The adaptive weight strategy (section 3.2, eqs 17-20), as `docs/paper-notes.md` reads it.
//!
//! With `L` the safety distance, heading outweighs obstacle (`α > γ`) when at least one of these
//! holds, and obstacle outweighs heading (`γ > α`) otherwise:
//! 1. no known obstacle within `3·√2·L/2` of the robot (the robot's exact clearance is larger);
//! 2. the segment from the robot to the current local goal keeps more than `√2·L/2` from every
//!    known obstacle (eqs 18-19, computed exactly over the whole segment against every obstacle,
//!    not only those inside eq 17's bounding box);
//! 3. the robot is within `√2·L/2` of the local goal (eq 20).
//!
//! "Known obstacle" = the map's static squares and its outside, and the dynamic obstacles where
//! they are now. The order is realised by swapping: `α' = max(α, γ)`, `γ' = min(α, γ)` for
//! heading first, the reverse for obstacle first; β and η are kept. (With `α = γ` both orders
//! are the same weights.) Cost: O(1) for conditions 1 and 3, O(segment length × search box) for
//! condition 2, no allocation.

use serde::{Deserialize, Serialize};

use crate::geometry::Point2;
use crate::local::LocalError;
use crate::local::dwa::Weights;
use crate::local::obstacles::ObstacleView;
use crate::local::robot::positive;

/// Which of heading and obstacle weighs more this cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum WeightMode {
    /// `α > γ`: at least one condition holds.
    HeadingFirst,
    /// `γ > α`: no condition holds.
    ObstacleFirst,
}

/// One cycle's adaptive decision.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AdaptiveDecision {
    /// Conditions 1, 2, 3 (see [`AdaptiveWeights`]), in order.
    pub conditions: [bool; 3],
    /// The resulting order.
    pub mode: WeightMode,
    /// The weights to use this cycle.
    pub weights: Weights,
}

/// The adaptive weight strategy (section 3.2, eqs 17-20) with safety distance `L`.
///
/// With `L` the safety distance, heading outweighs obstacle (`α > γ`) when at least one of these
/// holds, and obstacle outweighs heading (`γ > α`) otherwise:
/// 1. no known obstacle within `3·√2·L/2` of the robot (the robot's exact clearance is larger);
/// 2. the segment from the robot to the current local goal keeps more than `√2·L/2` from every
///    known obstacle (eqs 18-19, computed exactly over the whole segment against every obstacle,
///    not only those inside eq 17's bounding box);
/// 3. the robot is within `√2·L/2` of the local goal (eq 20).
///
/// "Known obstacle" = the map's static squares and its outside, and the dynamic obstacles where
/// they are now. The order is realised by swapping: `α' = max(α, γ)`, `γ' = min(α, γ)` for
/// heading first, the reverse for obstacle first; β and η are kept. (With `α = γ` both orders
/// are the same weights.) Cost: O(1) for conditions 1 and 3, O(segment length × search box) for
/// condition 2, no allocation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AdaptiveWeights {
    safety_distance_m: f64,
}

impl AdaptiveWeights {
    /// The strategy for safety distance `L = safety_distance_m` (m, > 0; paper 0.2).
    pub fn new(safety_distance_m: f64) -> Result<Self, LocalError> {
        positive("safety_distance_m", safety_distance_m)?;
        Ok(Self { safety_distance_m })
    }

    /// `L` (m).
    pub fn safety_distance_m(&self) -> f64 {
        self.safety_distance_m
    }

    /// Condition 1's radius `3·√2·L/2` (m).
    pub fn free_radius_m(&self) -> f64 {
        3.0 * std::f64::consts::SQRT_2 * self.safety_distance_m / 2.0
    }

    /// Condition 2's corridor half-width and condition 3's goal radius, `√2·L/2` (m).
    pub fn corridor_half_width_m(&self) -> f64 {
        std::f64::consts::SQRT_2 * self.safety_distance_m / 2.0
    }

    /// The decision for a robot at `robot_position` heading for `local_goal`, from the `base`
    /// weights. Fails on non-finite positions.
    pub fn decide(
        &self,
        base: Weights,
        robot_position: Point2,
        local_goal: Point2,
        view: &ObstacleView<'_>,
    ) -> Result<AdaptiveDecision, LocalError> {
        for (name, value) in [
            ("robot_position.x", robot_position.x),
            ("robot_position.y", robot_position.y),
            ("local_goal.x", local_goal.x),
            ("local_goal.y", local_goal.y),
        ] {
            if !value.is_finite() {
                return Err(LocalError::InvalidInput {
                    name,
                    value,
                    reason: "must be finite",
                });
            }
        }
        base.validate()?;
        let free = self.free_radius_m();
        let half = self.corridor_half_width_m();
        let c1 = view.clearance_m(robot_position, 0.0) > free;
        // Capped search: only "more than half" matters.
        let c2 = view.segment_clearance_m(robot_position, local_goal, 2.0 * half) > half;
        let c3 = robot_position.distance(local_goal) <= half;
        let conditions = [c1, c2, c3];
        let mode = if conditions.iter().any(|&c| c) {
            WeightMode::HeadingFirst
        } else {
            WeightMode::ObstacleFirst
        };
        let (hi, lo) = (
            base.heading.max(base.obstacle),
            base.heading.min(base.obstacle),
        );
        let (heading, obstacle) = match mode {
            WeightMode::HeadingFirst => (hi, lo),
            WeightMode::ObstacleFirst => (lo, hi),
        };
        Ok(AdaptiveDecision {
            conditions,
            mode,
            weights: Weights {
                heading,
                obstacle,
                ..base
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clearance::ClearanceMap;
    use crate::grid::{Cell, CellState, OccupancyGrid};
    use crate::local::obstacles::DynamicObstacle;
    use crate::shape::ObstacleShape;

    const L: f64 = 0.2;

    /// A 30 x 30 map of 0.1 m cells (3 m x 3 m), origin (0, 0), with the given occupied cells.
    fn map(occupied: &[(usize, usize)]) -> (OccupancyGrid, ClearanceMap) {
        let mut g = OccupancyGrid::new(30, 30, 0.1, Point2::default()).unwrap();
        for &(x, y) in occupied {
            g.set(Cell::new(x, y), CellState::Occupied).unwrap();
        }
        let c = ClearanceMap::new(&g);
        (g, c)
    }

    fn decide(
        occupied: &[(usize, usize)],
        dynamic: &[DynamicObstacle],
        robot: Point2,
        goal: Point2,
    ) -> AdaptiveDecision {
        let (g, c) = map(occupied);
        let view = ObstacleView::new(&g, &c, dynamic).unwrap();
        AdaptiveWeights::new(L)
            .unwrap()
            .decide(Weights::paper(), robot, goal, &view)
            .unwrap()
    }

    fn heading_first(d: &AdaptiveDecision) {
        assert_eq!(d.mode, WeightMode::HeadingFirst);
        assert_eq!(d.weights.heading, 0.4);
        assert_eq!(d.weights.obstacle, 0.3);
        assert!(d.weights.heading > d.weights.obstacle);
        assert_eq!((d.weights.velocity, d.weights.global), (0.1, 0.2));
    }

    // Radii for L = 0.2: condition 1 at 0.4243 m, conditions 2 and 3 at 0.1414 m.

    #[test]
    fn only_condition_1() {
        // Robot in the open (1.5, 1.5); goal (2.5, 1.5) 1 m away behind a wall cell at
        // x in [2.0, 2.1], y in [1.4, 1.6]: the segment crosses it.
        let d = decide(
            &[(20, 14), (20, 15)],
            &[],
            Point2::new(1.5, 1.5),
            Point2::new(2.5, 1.5),
        );
        assert_eq!(d.conditions, [true, false, false]);
        heading_first(&d);
    }

    #[test]
    fn only_condition_2() {
        // An obstacle cell 0.3 m above the robot (within 0.4243), goal 1 m to the right with a
        // clear corridor: the segment keeps 0.25 m from the cell.
        let d = decide(
            &[(15, 18)],
            &[],
            Point2::new(1.55, 1.55),
            Point2::new(2.55, 1.55),
        );
        assert_eq!(d.conditions, [false, true, false]);
        heading_first(&d);
    }

    #[test]
    fn only_condition_3() {
        // Goal 0.1 m away, but a dynamic disc sits just beside the segment (0.05 m from it)
        // and within 0.4243 of the robot.
        let disc = DynamicObstacle {
            shape: ObstacleShape::Disc { radius_m: 0.05 },
            position: Point2::new(1.6, 1.6),
            velocity_m_s: Point2::new(0.0, 0.0),
            appears_at_s: 0.0,
            vanishes_at_s: f64::INFINITY,
            hypothetical: false,
        };
        let d = decide(&[], &[disc], Point2::new(1.5, 1.5), Point2::new(1.6, 1.5));
        assert_eq!(d.conditions, [false, false, true]);
        heading_first(&d);
    }

    #[test]
    fn no_condition() {
        // Obstacle near the robot and on the way to a far goal.
        let d = decide(
            &[(17, 15), (17, 14), (17, 16)],
            &[],
            Point2::new(1.55, 1.55),
            Point2::new(2.55, 1.55),
        );
        assert_eq!(d.conditions, [false, false, false]);
        assert_eq!(d.mode, WeightMode::ObstacleFirst);
        assert_eq!(d.weights.heading, 0.3);
        assert_eq!(d.weights.obstacle, 0.4);
        assert!(d.weights.obstacle > d.weights.heading);
    }

    #[test]
    fn condition_2_sees_obstacles_outside_eq_17_box() {
        // Robot (1.5, 1.5), goal (2.5, 1.5): eq 17's box is the degenerate strip y = 1.5, so a
        // cell below it (y in [1.3, 1.4], 0.1 m from the segment) is outside it but must count.
        let d = decide(
            &[(20, 13)],
            &[],
            Point2::new(1.5, 1.5),
            Point2::new(2.5, 1.5),
        );
        assert!(!d.conditions[1]);
    }

    #[test]
    fn rejects_bad_input() {
        assert!(AdaptiveWeights::new(0.0).is_err());
        assert!(AdaptiveWeights::new(f64::NAN).is_err());
        let (g, c) = map(&[]);
        let view = ObstacleView::new(&g, &c, &[]).unwrap();
        let a = AdaptiveWeights::new(L).unwrap();
        assert!(
            a.decide(
                Weights::paper(),
                Point2::new(f64::NAN, 0.0),
                Point2::default(),
                &view
            )
            .is_err()
        );
    }
}
