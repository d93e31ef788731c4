//! The checks every global planner makes on its map and on a query's start and goal cells.

use crate::clearance::ClearanceMap;
use crate::global::plan::PlanError;
use crate::grid::{Cell, OccupancyGrid};

/// Refuses a start (`is_start`) or goal cell that is outside `grid`, blocked, or — when
/// `robot_radius_m` is given — closer to an obstacle than the robot radius.
pub(crate) fn check_endpoint(
    grid: &OccupancyGrid,
    clearance: &ClearanceMap,
    robot_radius_m: Option<f64>,
    cell: Cell,
    is_start: bool,
) -> Result<(), PlanError> {
    check_cell(grid, cell, is_start)?;
    let clearance_m = clearance.at(cell);
    if let Some(robot_radius_m) = robot_radius_m
        && clearance_m < robot_radius_m
    {
        return Err(if is_start {
            PlanError::StartInCollision {
                cell,
                clearance_m,
                robot_radius_m,
            }
        } else {
            PlanError::GoalInCollision {
                cell,
                clearance_m,
                robot_radius_m,
            }
        });
    }
    Ok(())
}

/// Refuses a start (`is_start`) or goal cell that is outside `grid` or blocked.
pub(crate) fn check_cell(
    grid: &OccupancyGrid,
    cell: Cell,
    is_start: bool,
) -> Result<(), PlanError> {
    let (width, height) = (grid.width(), grid.height());
    if !grid.contains(cell) {
        return Err(if is_start {
            PlanError::StartOutside {
                cell,
                width,
                height,
            }
        } else {
            PlanError::GoalOutside {
                cell,
                width,
                height,
            }
        });
    }
    if grid.is_blocked(cell) {
        return Err(if is_start {
            PlanError::StartBlocked { cell }
        } else {
            PlanError::GoalBlocked { cell }
        });
    }
    Ok(())
}

/// Refuses a clearance map computed for a grid of another size than `grid`.
pub(crate) fn check_clearance_size(
    grid: &OccupancyGrid,
    clearance: &ClearanceMap,
) -> Result<(), PlanError> {
    if clearance.width() != grid.width() || clearance.height() != grid.height() {
        return Err(PlanError::InvalidParameter {
            name: "clearance",
            reason: "computed for a grid of another size".into(),
        });
    }
    Ok(())
}
