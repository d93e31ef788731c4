//! One global plan on the navigator's known map, whatever the global planner: the waypoints
//! with the exact start and goal, and how eq 21's risk term is computed for it.

use crate::clearance::ClearanceMap;
use crate::geometry::Point2;
use crate::global::aco::AntColony;
use crate::global::astar::SearchStatus;
use crate::global::grid_planner::GridPlanner;
use crate::global::plan::{GlobalPlanner, Plan};
use crate::global::safety::SafetyCheck;
use crate::grid::{Cell, OccupancyGrid};
use crate::nav::error::NavError;
use crate::nav::params::{GlobalChoice, NavigatorParams};
use crate::nav::path_term::RiskSpec;
use crate::nav::route::with_exact_endpoints;

/// A global plan, ready to follow.
pub(crate) struct GlobalPath {
    /// `from` first, the exact goal last.
    pub(crate) waypoints: Vec<Point2>,
    /// The planner's waypoints as cells (for the path term's accepted cells).
    pub(crate) waypoint_cells: Vec<Cell>,
    /// The risk term the planner resolved (`None` without a safety matrix).
    pub(crate) risk: Option<RiskSpec>,
}

/// Plans from `from` to `goal` on `known` with the global planner of `params` (`None` for
/// [`GlobalChoice::None`]).
pub(crate) fn plan(
    params: &NavigatorParams,
    known: &OccupancyGrid,
    clearance: &ClearanceMap,
    from: Point2,
    goal: Point2,
) -> Result<Option<GlobalPath>, NavError> {
    if matches!(params.global, GlobalChoice::None) {
        return Ok(None);
    }
    let start_cell = known.cell_from_world(from).ok_or(NavError::OutsideMap {
        what: "start",
        at: from,
    })?;
    let goal_cell = known.cell_from_world(goal).ok_or(NavError::OutsideMap {
        what: "goal",
        at: goal,
    })?;
    let (plan, risk, required) = match params.global {
        GlobalChoice::None => return Ok(None),
        GlobalChoice::Grid(base) => {
            let p = params.grid_params(base);
            let mut planner = GridPlanner::with_clearance("global", known, clearance.clone(), p)?;
            let plan = planner.plan(start_cell, goal_cell)?;
            let risk = planner.safety().map(|s| RiskSpec {
                weight_a: s.weight_a,
                window_d: s.window_d,
                check: p.safety_matrix.map_or(SafetyCheck::Clearance, |m| m.check),
                safety_distance_m: p.safety_distance_m,
            });
            // The standard every leg of this planner meets: the robot's disc where the planner
            // keeps it clear of obstacles, a point otherwise (the paper's point robot).
            let required = if p.radius_limit {
                LegRule::Disc(p.robot_radius_m)
            } else {
                LegRule::Point
            };
            (plan, risk, required)
        }
        GlobalChoice::AntColony(p) => {
            let mut colony =
                AntColony::with_clearance(known, clearance.clone(), p, params.limits.radius_m)?;
            // Its cells keep the disc clear, but its key nodes use the plain rule.
            let required = LegRule::Point;
            (colony.plan(start_cell, goal_cell)?, None, required)
        }
    };
    found(&plan)?;
    let centres = (
        known.world_from_cell(start_cell),
        known.world_from_cell(goal_cell),
    );
    let waypoints = with_exact_endpoints(&plan.waypoints, from, goal);
    Ok(Some(GlobalPath {
        waypoints: keep_end_legs_clear(waypoints, centres, clearance, required),
        waypoint_cells: plan.waypoint_cells,
        risk,
    }))
}

/// What a leg of a plan must keep clear.
#[derive(Debug, Clone, Copy)]
enum LegRule {
    /// Cross no obstacle (exact clearance > 0).
    Point,
    /// Keep the disc of this radius off every obstacle (exact clearance >= radius).
    Disc(f64),
}

impl LegRule {
    fn holds(self, clearance: &ClearanceMap, a: Point2, b: Point2) -> bool {
        let c = clearance.segment_clearance_m(a, b);
        match self {
            LegRule::Point => c > 0.0,
            LegRule::Disc(r) => c >= r,
        }
    }
}

/// The planner checked its legs between cell centres; the exact start and goal moved the first
/// and last waypoint by up to 0.7 of a cell, which can push those legs through a wall (issue
/// 16). Where the first (last) leg from the exact point fails `rule`, the start (goal) cell's
/// centre is kept as a waypoint: the leg from the exact point to its own cell's centre stays in
/// that cell, and the leg from the centre is the planner's own, checked one.
fn keep_end_legs_clear(
    mut waypoints: Vec<Point2>,
    (start_centre, goal_centre): (Point2, Point2),
    clearance: &ClearanceMap,
    rule: LegRule,
) -> Vec<Point2> {
    if waypoints.len() >= 2
        && waypoints[0] != start_centre
        && !rule.holds(clearance, waypoints[0], waypoints[1])
    {
        waypoints.insert(1, start_centre);
    }
    let n = waypoints.len();
    if waypoints[n - 1] != goal_centre
        && waypoints[n - 2] != goal_centre
        && !rule.holds(clearance, waypoints[n - 2], waypoints[n - 1])
    {
        waypoints.insert(n - 1, goal_centre);
    }
    waypoints
}

/// "No path" and "budget exhausted" as errors: a navigator needs a path.
fn found(plan: &Plan) -> Result<(), NavError> {
    if plan.found() {
        return Ok(());
    }
    Err(NavError::NoGlobalPath {
        status: match plan.status {
            SearchStatus::NoPath => "no path",
            _ => "budget exhausted",
        },
    })
}
