//! One global plan on the navigator's known map, whatever the global planner: the waypoints
//! with the exact start and goal (end legs checked), and how eq 21's risk term is computed for it.

use crate::clearance::ClearanceMap;
use crate::geometry::Point2;
use crate::global::aco::AntColony;
use crate::global::astar::SearchStatus;
use crate::global::exact_endpoints::{LegRule, exact_waypoints};
use crate::global::grid_planner::{GridPlanner, QueryBuffers};
use crate::global::plan::{GlobalPlanner, Plan};
use crate::global::safety::SafetyCheck;
use crate::grid::{Cell, OccupancyGrid};
use crate::nav::error::NavError;
use crate::nav::occupancy::OccupancyLayer;
use crate::nav::params::{GlobalChoice, NavigatorParams};
use crate::nav::path_term::RiskSpec;

/// A global plan, ready to follow.
pub(crate) struct GlobalPath {
    /// `from` first, the exact goal last.
    pub(crate) waypoints: Vec<Point2>,
    /// The planner's waypoints as cells (for the path term's accepted cells).
    pub(crate) waypoint_cells: Vec<Cell>,
    /// The risk term the planner resolved (`None` without a safety matrix).
    pub(crate) risk: Option<RiskSpec>,
}

/// A cost of entering chosen cells (see [`GridPlanner::add_entry_cost`]).
pub(crate) struct EntryCost<'a> {
    /// Cells of path length per costed cell entered.
    pub(crate) cost_cells: f64,
    /// Which cells are costed.
    pub(crate) costed: &'a dyn Fn(Cell) -> bool,
}

/// Plans from `from` to `goal` on `known` with the global planner of `params` (`None` for
/// [`GlobalChoice::None`]). With `seen` and [`NavigatorParams::unknown_space`], a grid planner
/// charges the unknown cells' entry cost (the ant colony plans on `known` alone). A grid
/// planner is built for each plan (the map changes between them) and searches with `buffers`,
/// the caller's, kept warm across plans.
pub(crate) fn plan(
    params: &NavigatorParams,
    known: &OccupancyGrid,
    clearance: &ClearanceMap,
    seen: Option<&OccupancyLayer>,
    buffers: &mut QueryBuffers,
    from: Point2,
    goal: Point2,
) -> Result<Option<GlobalPath>, NavError> {
    plan_costed(params, known, clearance, seen, buffers, from, goal, None)
}

/// [`plan`], a grid planner also charging `extra`'s entry cost (the ant colony cannot: an
/// error).
#[allow(clippy::too_many_arguments)] // plan's inputs and the one extra
pub(crate) fn plan_costed(
    params: &NavigatorParams,
    known: &OccupancyGrid,
    clearance: &ClearanceMap,
    seen: Option<&OccupancyLayer>,
    buffers: &mut QueryBuffers,
    from: Point2,
    goal: Point2,
    extra: Option<EntryCost<'_>>,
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
    let (plan, risk) = match params.global {
        GlobalChoice::None => return Ok(None),
        GlobalChoice::Grid(base) => {
            let p = params.grid_params(base);
            let mut planner = GridPlanner::with_clearance_and_buffers(
                "global",
                known,
                clearance.clone(),
                p,
                std::mem::take(buffers),
            )?;
            let mut costed_plan = || {
                if let (Some(space), Some(layer)) = (params.unknown_space, seen)
                    && layer.unknown_cells() > 0
                {
                    planner.add_entry_cost(space.cost_cells, |c| layer.is_unknown(c))?;
                }
                if let Some(e) = &extra {
                    planner.add_entry_cost(e.cost_cells, e.costed)?;
                }
                planner.plan_between(from, goal)
            };
            let plan = costed_plan();
            // The buffers back, whether it planned or failed.
            planner.swap_buffers(buffers);
            let plan = plan?;
            let risk = planner.safety().map(|s| RiskSpec {
                weight_a: s.weight_a,
                window_d: s.window_d,
                check: p.safety_matrix.map_or(SafetyCheck::Clearance, |m| m.check),
                safety_distance_m: p.safety_distance_m,
            });
            (plan, risk)
        }
        GlobalChoice::AntColony(_) if extra.is_some() => {
            return Err(NavError::InvalidParameter {
                name: "entry_cost_cells",
                reason: "the ant colony plans without entry costs".into(),
            });
        }
        GlobalChoice::AntColony(p) => {
            let mut colony =
                AntColony::with_clearance(known, clearance.clone(), p, params.limits.radius_m)?;
            let mut plan = colony.plan(start_cell, goal_cell)?;
            // Its cells keep the disc clear, but its key nodes use the plain rule: a point.
            let centres = (
                known.world_from_cell(start_cell),
                known.world_from_cell(goal_cell),
            );
            if plan.found() {
                plan.waypoints = exact_waypoints(
                    &plan.waypoints,
                    (from, goal),
                    centres,
                    clearance,
                    LegRule::Point,
                );
            }
            (plan, None)
        }
    };
    found(&plan)?;
    Ok(Some(GlobalPath {
        waypoints: plan.waypoints,
        waypoint_cells: plan.waypoint_cells,
        risk,
    }))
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
