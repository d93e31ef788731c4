//! After warm-up, a DWA cycle makes no heap allocation (counted by a wrapping global allocator,
//! so this file is its own test binary). Adaptive weights are checked too.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use safenav::{
    AdaptiveWeights, Cell as GridCell, CellState, ClearanceMap, Dwa, DwaParams, DynamicObstacle,
    ObstacleShape, ObstacleView, OccupancyGrid, Point2, Pose2, Profile, RobotLimits, RobotState,
    Sampling, Weights, step,
};

#[path = "common/dwa_ask.rs"]
mod dwa_ask;
use dwa_ask::ask;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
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

#[test]
fn dwa_cycles_do_not_allocate_after_warm_up() {
    let mut g = OccupancyGrid::new(20, 20, 0.2, Point2::default()).unwrap();
    for y in 4..14 {
        g.set(GridCell::new(12, y), CellState::Occupied).unwrap();
    }
    let c = ClearanceMap::new(&g);
    let dynamic = [DynamicObstacle {
        shape: ObstacleShape::Square { half_side_m: 0.1 },
        position: Point2::new(3.0, 3.0),
        velocity_m_s: Point2::new(-0.2, -0.1),
        appears_at_s: 0.0,
        vanishes_at_s: f64::INFINITY,
        hypothetical: false,
    }];
    let view = ObstacleView::new(&g, &c, &dynamic).unwrap();
    let goal = Point2::new(3.5, 3.5);
    let global = |p: Point2| p.distance(goal);
    let adaptive = AdaptiveWeights::new(0.2).unwrap();
    for profile in Profile::ALL {
        for sampling in [
            DwaParams::paper_simulation().sampling,
            Sampling::Counts {
                v_samples: 20,
                omega_samples: 20,
            },
        ] {
            let params = DwaParams {
                sampling,
                ..DwaParams::paper_simulation().with_profile(profile)
            };
            let counted = allocations();
            let mut dwa = Dwa::new(RobotLimits::paper_simulation(), params).unwrap();
            // The counter works: building the planner allocates its buffers.
            assert!(allocations() > counted);
            let mut state = RobotState::new(Pose2::new(0.5, 0.5, 0.3), 0.0, 0.0);
            // Warm-up cycle (sizes the index for this map).
            ask(
                &mut dwa,
                &state,
                goal,
                &view,
                Weights::paper(),
                Some(&global),
                Some(4.0),
            )
            .unwrap();
            let before = allocations();
            for _ in 0..200 {
                let a = adaptive
                    .decide(Weights::paper(), state.pose.position(), goal, &view)
                    .unwrap();
                let dist = state.pose.position().distance(goal);
                let d = ask(
                    &mut dwa,
                    &state,
                    goal,
                    &view,
                    a.weights,
                    Some(&global),
                    Some(dist),
                )
                .unwrap();
                state = step(&state, d.v_m_s, d.omega_rad_s, params.control_period_s);
            }
            let after = allocations();
            assert_eq!(
                after - before,
                0,
                "{profile} {sampling:?}: {} allocations",
                after - before
            );
        }
    }
}
