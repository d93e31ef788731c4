//! After warm-up, an A* query through `GridPlanner::plan_into` makes no heap allocation
//! (counted by a wrapping global allocator, so this file is its own test binary), for
//! traditional and improved A* in both profiles, on real maps.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell as StdCell;

use safenav::{Cell, GlobalPlanner, GridPlanner, GridPlannerParams, OccupancyGrid, Plan, Profile};
use safenav_io::{GridFrame, load_movingai_map, load_ros_map};

struct Counting;

thread_local! {
    static ALLOCATIONS: StdCell<usize> = const { StdCell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

/// Up to `n` query pairs of free, well-clear cells spread over the map.
fn queries(planner: &GridPlanner, n: usize) -> Vec<(Cell, Cell)> {
    let g = planner.grid();
    let free: Vec<Cell> = (0..g.height())
        .flat_map(|y| (0..g.width()).map(move |x| Cell::new(x, y)))
        .filter(|&c| !g.is_blocked(c) && planner.clearance().at(c) >= 0.3)
        .collect();
    let step = (free.len() / (2 * n)).max(1);
    (0..n)
        .filter_map(|i| Some((*free.get(i * step)?, *free.get(free.len() - 1 - i * step)?)))
        .collect()
}

fn check(name: &str, grid: &OccupancyGrid) {
    for profile in Profile::ALL {
        for improved in [false, true] {
            let params = if improved {
                GridPlannerParams::improved(profile)
            } else {
                GridPlannerParams::traditional(profile)
            };
            let mut planner = GridPlanner::new("p", grid, params).unwrap();
            let qs = queries(&planner, 8);
            let mut plan = Plan::empty();
            let counted = allocations();
            // Warm-up: every query once sizes the workspace, the open list and the buffers.
            let mut found = 0;
            for &(s, g) in &qs {
                planner.plan_into(s, g, &mut plan).unwrap();
                found += usize::from(plan.found());
            }
            assert!(allocations() > counted, "the counter works");
            assert!(found > 0, "{name}: some queries are solvable");
            let before = allocations();
            let mut expansions = 0;
            for &(s, g) in qs.iter().rev() {
                planner.plan_into(s, g, &mut plan).unwrap();
                expansions += plan.expansions;
            }
            let after = allocations();
            assert_eq!(
                after - before,
                0,
                "{name} improved={improved} {profile}: {} allocations in {} queries ({expansions} expansions)",
                after - before,
                qs.len()
            );
            // Same answers as the allocating API.
            for &(s, g) in &qs {
                planner.plan_into(s, g, &mut plan).unwrap();
                let mut other = plan.clone();
                let fresh = planner.plan(s, g).unwrap();
                other.search_time = fresh.search_time;
                other.simplify_time = fresh.simplify_time;
                assert_eq!(other, fresh);
            }
        }
    }
}

#[test]
fn astar_queries_do_not_allocate_after_warm_up() {
    let ros = load_ros_map(common::data("ros/turtlebot3_world.yaml")).unwrap();
    check("turtlebot3_world", &ros.grid);
    let frame = GridFrame::new(0.2, safenav::Point2::default());
    let arena = load_movingai_map(common::data("movingai/dao/arena2.map"), &frame).unwrap();
    check("arena2", &arena);
}
