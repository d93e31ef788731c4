//! RRT and ant colony on random grids: valid paths whenever they find one, and the ant colony
//! finds one exactly when A* (the same moves) does.

use proptest::prelude::*;
use safenav::{
    AntColony, AntColonyParams, Cell, CellState, GlobalPlanner, GridPlanner, GridPlannerParams,
    OccupancyGrid, Point2, Profile, Rrt, RrtParams, SearchStatus,
};

fn random_grid() -> impl Strategy<Value = OccupancyGrid> {
    (2usize..20, 2usize..20, 0u32..45).prop_flat_map(|(w, h, density)| {
        proptest::collection::vec(0u32..100, w * h).prop_map(move |v| {
            let cells = v
                .into_iter()
                .map(|x| {
                    if x < density {
                        CellState::Occupied
                    } else {
                        CellState::Free
                    }
                })
                .collect();
            OccupancyGrid::from_cells(w, h, 0.2, Point2::default(), cells).unwrap()
        })
    })
}

fn free_cells(grid: &OccupancyGrid) -> Vec<Cell> {
    (0..grid.len())
        .map(|i| grid.cell_at(i))
        .filter(|&c| !grid.is_blocked(c))
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn ant_colony_finds_a_legal_path_exactly_when_astar_does(
        grid in random_grid(),
        a in any::<prop::sample::Index>(),
        b in any::<prop::sample::Index>(),
        seed in 0u64..1000,
        radius in prop::sample::select(vec![0.0, 0.05, 0.12]),
    ) {
        let free = free_cells(&grid);
        prop_assume!(!free.is_empty());
        let (s, g) = (free[a.index(free.len())], free[b.index(free.len())]);
        let mut ap = GridPlannerParams::traditional(Profile::Safenav);
        ap.robot_radius_m = radius;
        ap.radius_limit = true;
        let mut astar = GridPlanner::new("astar", &grid, ap).unwrap();
        let params = AntColonyParams { ants: 5, iterations: 5, seed, ..AntColonyParams::default() };
        let mut aco = AntColony::new(&grid, params, radius).unwrap();
        match (astar.plan(s, g), aco.plan(s, g)) {
            (Ok(reference), Ok(plan)) => {
                prop_assert_eq!(reference.found(), plan.found());
                if plan.found() {
                    prop_assert_eq!(plan.cells.first(), Some(&s));
                    prop_assert_eq!(plan.cells.last(), Some(&g));
                    for &c in &plan.cells {
                        prop_assert!(!grid.is_blocked(c));
                        prop_assert!(aco.clearance().at(c) >= radius);
                    }
                    for w in plan.cells.windows(2) {
                        let (dx, dy) = (w[1].x as i64 - w[0].x as i64, w[1].y as i64 - w[0].y as i64);
                        prop_assert!(dx.abs() <= 1 && dy.abs() <= 1 && (dx, dy) != (0, 0));
                        if dx != 0 && dy != 0 {
                            prop_assert!(grid.is_free_signed(w[0].x as i64 + dx, w[0].y as i64));
                            prop_assert!(grid.is_free_signed(w[0].x as i64, w[0].y as i64 + dy));
                        }
                    }
                    // Never shorter than the optimum.
                    prop_assert!(plan.cost >= reference.cost - 1e-9);
                    let best = aco.best_length_per_iteration_m();
                    prop_assert!(best.windows(2).all(|w| w[1] <= w[0]));
                } else {
                    prop_assert_eq!(plan.status, SearchStatus::NoPath);
                }
            }
            // Both refuse the same endpoints (in collision with the radius).
            (Err(e1), Err(e2)) => prop_assert_eq!(e1, e2),
            (r1, r2) => prop_assert!(false, "A* {:?} vs ant colony {:?}", r1.map(|p| p.status), r2.map(|p| p.status)),
        }
    }

    #[test]
    fn rrt_paths_are_valid_with_the_radius(
        grid in random_grid(),
        a in any::<prop::sample::Index>(),
        b in any::<prop::sample::Index>(),
        seed in 0u64..1000,
        radius in prop::sample::select(vec![0.0, 0.05, 0.12]),
    ) {
        let free = free_cells(&grid);
        prop_assume!(!free.is_empty());
        let (s, g) = (free[a.index(free.len())], free[b.index(free.len())]);
        let params = RrtParams { seed, max_iterations: 2000, ..RrtParams::default() };
        let mut rrt = Rrt::new(&grid, params, radius).unwrap();
        if let Ok(plan) = rrt.plan(s, g) {
            if plan.found() {
                prop_assert_eq!(plan.waypoints.first(), Some(&grid.world_from_cell(s)));
                prop_assert_eq!(plan.waypoints.last(), Some(&grid.world_from_cell(g)));
                for w in plan.waypoints.windows(2) {
                    let c = rrt.clearance().segment_clearance_m(w[0], w[1]);
                    prop_assert!(c >= radius && c > 0.0, "segment {:?} clearance {}", w, c);
                    prop_assert!(w[0].distance(w[1]) <= 0.4 + 1e-9);
                }
            } else {
                prop_assert_eq!(plan.status, SearchStatus::BudgetExhausted);
                prop_assert!(plan.waypoints.is_empty());
            }
        }
    }
}
