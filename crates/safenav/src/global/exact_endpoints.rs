//! A plan between world points: the planner works on cells, the robot stands at an exact point.
//! The exact start and goal replace their cells' centres, and the end legs are checked again.

use crate::clearance::ClearanceMap;
use crate::geometry::Point2;
use crate::global::grid_planner::GridPlanner;
use crate::global::plan::{GlobalPlanner, Plan, PlanError};

/// What a leg of a plan must keep clear.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum LegRule {
    /// Cross no obstacle (exact clearance > 0): the paper's point robot.
    Point,
    /// Keep the disc of this radius off every obstacle (exact clearance >= radius).
    Disc(f64),
}

impl LegRule {
    /// (The clearance is searched only as far as the rule reads it:
    /// `segment_clearance_within_m`, the same answer.)
    fn holds(self, clearance: &ClearanceMap, a: Point2, b: Point2) -> bool {
        match self {
            LegRule::Point => clearance.segment_clearance_within_m(a, b, f64::MIN_POSITIVE) > 0.0,
            LegRule::Disc(r) => clearance.segment_clearance_within_m(a, b, r) >= r,
        }
    }
}

/// The planner's waypoints with the exact `from` and `goal` in place of their cells' centres (a
/// one-cell plan gives `[from, goal]`), and the end legs checked with the exact segment
/// clearance against `rule`, the standard the planner kept between cell centres.
///
/// Moving an end by up to 0.7 of a cell can push its leg through a wall (issue 16); where the
/// first (last) leg fails, the start (goal) cell's centre stays as a waypoint: the leg from the
/// exact point to its own cell's centre stays in that cell, and the leg from the centre on is
/// the planner's own, checked one.
pub(crate) fn exact_waypoints(
    planned: &[Point2],
    (from, goal): (Point2, Point2),
    (start_centre, goal_centre): (Point2, Point2),
    clearance: &ClearanceMap,
    rule: LegRule,
) -> Vec<Point2> {
    let mut w = if planned.len() < 2 {
        vec![from, goal]
    } else {
        let mut w = planned.to_vec();
        w[0] = from;
        let last = w.len() - 1;
        w[last] = goal;
        w
    };
    if w[0] != start_centre && !rule.holds(clearance, w[0], w[1]) {
        w.insert(1, start_centre);
    }
    let n = w.len();
    if w[n - 1] != goal_centre
        && w[n - 2] != goal_centre
        && !rule.holds(clearance, w[n - 2], w[n - 1])
    {
        w.insert(n - 1, goal_centre);
    }
    w
}

impl GridPlanner {
    /// Plans between two world points (m): the cells containing them are planned between, and
    /// the found plan's `waypoints` start at `start` and end at `goal` exactly. Its end legs keep
    /// the planner's own standard (the robot's disc with the radius limit, a point without):
    /// where the exact point would make a leg cut a wall, the end cell's centre is kept as an
    /// extra waypoint (so `waypoints` may then hold one point more than `waypoint_cells` at that
    /// end).
    ///
    /// ```
    /// use safenav::prelude::*;
    ///
    /// let mut grid = OccupancyGrid::new(13, 4, 0.2, Point2::new(0.0, 0.0)).unwrap();
    /// grid.set(Cell::new(3, 0), CellState::Occupied).unwrap();
    /// let mut planner =
    ///     GridPlanner::new("astar", &grid, GridPlannerParams::traditional(Profile::Paper)).unwrap();
    /// let (start, goal) = (Point2::new(1.669, 0.132), Point2::new(0.400, 0.246));
    /// let plan = planner.plan_between(start, goal).unwrap();
    /// assert_eq!(plan.waypoints.first(), Some(&start));
    /// assert_eq!(plan.waypoints.last(), Some(&goal));
    /// for leg in plan.waypoints.windows(2) {
    ///     assert!(planner.clearance().segment_clearance_m(leg[0], leg[1]) > 0.0);
    /// }
    /// ```
    ///
    /// Errors: a point that is not finite or lies outside the map
    /// ([`PlanError::InvalidParameter`] naming `start` or `goal`), and every refusal of
    /// [`GlobalPlanner::plan`].
    pub fn plan_between(&mut self, start: Point2, goal: Point2) -> Result<Plan, PlanError> {
        let cell_of = |name: &'static str, p: Point2| {
            self.grid()
                .cell_from_world(p)
                .ok_or_else(|| PlanError::InvalidParameter {
                    name,
                    reason: format!("({}, {}) m is not a point of the map", p.x, p.y),
                })
        };
        let (s, g) = (cell_of("start", start)?, cell_of("goal", goal)?);
        let mut plan = self.plan(s, g)?;
        if plan.found() {
            let rule = if self.params().radius_limit {
                LegRule::Disc(self.params().robot_radius_m)
            } else {
                LegRule::Point
            };
            let centres = (
                self.grid().world_from_cell(s),
                self.grid().world_from_cell(g),
            );
            plan.waypoints = exact_waypoints(
                &plan.waypoints,
                (start, goal),
                centres,
                self.clearance(),
                rule,
            );
        }
        Ok(plan)
    }
}
