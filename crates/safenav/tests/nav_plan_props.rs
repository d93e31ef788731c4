//! Every leg of every navigator plan, the exact start and goal included, keeps the standard its
//! global planner keeps between cell centres: the robot's disc off every obstacle where the
//! planner enforces the radius (the safenav profile's improved A*), a point off
//! every obstacle otherwise (issue 16: the exact endpoints could push the end legs through a
//! wall).

use proptest::prelude::*;
use safenav::GlobalChoice;
use safenav::prelude::*;

const RADIUS_M: f64 = 0.05;

fn random_case() -> impl Strategy<Value = (OccupancyGrid, Vec<(f64, f64)>)> {
    (4usize..16, 3usize..10, 0u32..35).prop_flat_map(|(w, h, density)| {
        (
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
            }),
            proptest::collection::vec((0.0..1.0f64, 0.0..1.0f64), 4),
        )
    })
}

/// A point inside a free cell chosen by `(u, v)`, where the robot's disc fits.
fn point(grid: &OccupancyGrid, clearance: &ClearanceMap, (u, v): (f64, f64)) -> Option<Point2> {
    let p = Point2::new(u * grid.width_m(), v * grid.height_m());
    (clearance.point_clearance_m(p) >= RADIUS_M).then_some(p)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    #[test]
    fn every_leg_meets_the_planners_own_standard((grid, uv) in random_case()) {
        let clearance = ClearanceMap::new(&grid);
        let (Some(from), Some(goal)) = (point(&grid, &clearance, uv[0]), point(&grid, &clearance, uv[1])) else {
            return Ok(());
        };
        for algorithm in [NavAlgorithm::Fusion, NavAlgorithm::AstarDwa, NavAlgorithm::AcApf] {
            for profile in Profile::ALL {
                let mut p = NavigatorParams::preset(algorithm, profile);
                p.limits.radius_m = RADIUS_M;
                if let GlobalChoice::AntColony(c) = &mut p.global {
                    c.seed = 7;
                    c.iterations = 5;
                }
                let disc = match p.global {
                    GlobalChoice::Grid(g) => g.radius_limit,
                    GlobalChoice::AntColony(_) => false,
                    GlobalChoice::None => continue,
                };
                let Ok(nav) = Navigator::new(&grid, Pose2::new(from.x, from.y, 0.0), goal, p) else {
                    continue;
                };
                let w = nav.waypoints();
                prop_assert_eq!(w.first(), Some(&from));
                prop_assert_eq!(w.last(), Some(&goal));
                for (k, leg) in w.windows(2).enumerate() {
                    let c = clearance.segment_clearance_m(leg[0], leg[1]);
                    let ok = if disc { c >= RADIUS_M - 1e-12 } else { c > 0.0 };
                    prop_assert!(ok, "{} {}: leg {} of {:?} has clearance {} (disc rule: {})",
                        algorithm.name(), profile, k, w, c, disc);
                }
            }
        }
    }
}

#[test]
fn the_reviews_example_keeps_the_goal_cell_centre() {
    // Issue 16's shape: the last leg from a key node to the exact goal cut the occupied square
    // [0.6, 0.8] x [0, 0.2] although the leg to the goal cell's centre did not.
    let mut grid = OccupancyGrid::new(13, 4, 0.2, Point2::default()).unwrap();
    grid.set(Cell::new(3, 0), CellState::Occupied).unwrap();
    let clearance = ClearanceMap::new(&grid);
    for profile in Profile::ALL {
        let mut p = NavigatorParams::preset(NavAlgorithm::AstarDwa, profile);
        p.limits.radius_m = RADIUS_M;
        let from = Pose2::new(1.669, 0.132, 0.0);
        let goal = Point2::new(0.400, 0.246);
        let nav = Navigator::new(&grid, from, goal, p).unwrap();
        for leg in nav.waypoints().windows(2) {
            assert!(
                clearance.segment_clearance_m(leg[0], leg[1]) > 0.0,
                "{profile}: {:?}",
                nav.waypoints()
            );
        }
    }
}
