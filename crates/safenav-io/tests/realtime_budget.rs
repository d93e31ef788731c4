//! Real-time budgets of the global planner on the largest real map (the nav2 warehouse,
//! 1006 x 1674 cells): a query with a deadline returns within the deadline plus a small bound,
//! with status `budget_exhausted`, for traditional and improved A* in both profiles, cold (the
//! first query) and warm.
//!
//! The bound is a correctness bound, not a speed target: the deadline is polled before the first
//! expansion and every 64 expansions (a few microseconds), and the search buffers are sized when
//! the planner is built, so the overrun is the growth of the open list plus scheduling noise on
//! a shared machine. The generous 50 ms is there for that noise.

mod common;

use std::time::{Duration, Instant};

use safenav::{
    Cell, GlobalPlanner, GridPlanner, GridPlannerParams, OccupancyGrid, Plan, Profile, SearchStatus,
};
use safenav_io::load_ros_map;

const DEADLINE: Duration = Duration::from_millis(5);
const BOUND: Duration = Duration::from_millis(50);

fn warehouse() -> OccupancyGrid {
    load_ros_map(common::data("ros/warehouse.yaml"))
        .expect("warehouse map")
        .grid
}

/// The free cells with at least 0.3 m clearance nearest to the bottom-left and top-right
/// corners: a query across the whole map.
fn far_apart(planner: &GridPlanner) -> (Cell, Cell) {
    let g = planner.grid();
    let ok = |c: Cell| !g.is_blocked(c) && planner.clearance().at(c) >= 0.3;
    let mut cells: Vec<Cell> = (0..g.height())
        .flat_map(|y| (0..g.width()).map(move |x| Cell::new(x, y)))
        .filter(|&c| ok(c))
        .collect();
    cells.sort_by_key(|c| c.x + c.y);
    (cells[0], cells[cells.len() - 1])
}

#[test]
fn astar_deadline_holds_on_the_warehouse() {
    let grid = warehouse();
    assert_eq!((grid.width(), grid.height()), (1006, 1674));
    let mut report = Vec::new();
    for profile in Profile::ALL {
        for improved in [false, true] {
            let mut params = if improved {
                GridPlannerParams::improved(profile)
            } else {
                GridPlannerParams::traditional(profile)
            };
            let name = format!(
                "{} ({profile})",
                if improved { "improved-astar" } else { "astar" }
            );
            // How long the whole query takes without a deadline (on a planner of its own, so
            // that the bounded planner below starts cold).
            let mut free = GridPlanner::new(&name, &grid, params).unwrap();
            let (start, goal) = far_apart(&free);
            let unbounded = free.plan(start, goal).unwrap();
            assert!(unbounded.found(), "{name}: the far corners are connected");

            params.budget.deadline = Some(DEADLINE);
            let mut planner = GridPlanner::new(&name, &grid, params).unwrap();
            let mut plan = Plan::empty();
            for round in ["cold", "warm", "warm"] {
                let t0 = Instant::now();
                planner.plan_into(start, goal, &mut plan).unwrap();
                let took = t0.elapsed();
                report.push(format!(
                    "{name} {round}: {:.2} ms (unbounded {:.1} ms, {} expansions), {:?} after {} expansions",
                    took.as_secs_f64() * 1e3,
                    unbounded.planning_time_ms(),
                    unbounded.expansions,
                    plan.status,
                    plan.expansions
                ));
                assert!(
                    took <= DEADLINE + BOUND,
                    "{name} {round}: returned after {took:?}, deadline {DEADLINE:?} + {BOUND:?}"
                );
                // A search that needs far longer than the deadline must report it ran out.
                if unbounded.search_time > DEADLINE * 4 {
                    assert_eq!(plan.status, SearchStatus::BudgetExhausted, "{name} {round}");
                    assert!(plan.cells.is_empty() && plan.waypoints.is_empty());
                    assert!(plan.expansions < unbounded.expansions);
                }
            }
        }
    }
    eprintln!("{}", report.join("\n"));
}

#[test]
fn an_unreachable_goal_within_a_deadline_is_budget_exhausted_or_no_path() {
    // A free cell walled in on the warehouse: the search floods the start's whole component.
    let mut grid = warehouse();
    let free = GridPlanner::new(
        "astar",
        &grid,
        GridPlannerParams::traditional(Profile::Paper),
    )
    .unwrap();
    let (start, goal) = far_apart(&free);
    for dx in -1i64..=1 {
        for dy in -1i64..=1 {
            if dx != 0 || dy != 0 {
                let c = Cell::new((goal.x as i64 + dx) as usize, (goal.y as i64 + dy) as usize);
                grid.set(c, safenav::CellState::Occupied).unwrap();
            }
        }
    }
    let mut params = GridPlannerParams::traditional(Profile::Paper);
    let mut unbounded = GridPlanner::new("astar", &grid, params).unwrap();
    let full = unbounded.plan(start, goal).unwrap();
    assert_eq!(full.status, SearchStatus::NoPath);
    params.budget.deadline = Some(DEADLINE);
    let mut planner = GridPlanner::new("astar", &grid, params).unwrap();
    let t0 = Instant::now();
    let plan = planner.plan(start, goal).unwrap();
    let took = t0.elapsed();
    assert!(took <= DEADLINE + BOUND, "{took:?}");
    if full.search_time > DEADLINE * 4 {
        assert_eq!(plan.status, SearchStatus::BudgetExhausted);
    }
}
