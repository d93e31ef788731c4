//! Unit tests of jump point search: against traditional A* on random and room grids.

use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

use super::*;
use crate::geometry::Point2;
use crate::global::grid_planner::{GridPlanner, GridPlannerParams};
use crate::grid::CellState;
use crate::profile::Profile;

/// Same optimal cost as traditional A* (octile), a valid path (adjacent free cells, no
/// corner cutting) whose step costs add up to it, and the same found / no-path outcome.
fn agrees_with_astar(
    jps: &mut JumpPointSearch,
    g: &OccupancyGrid,
    s: Cell,
    t: Cell,
) -> Result<(), TestCaseError> {
    let mut params = GridPlannerParams::traditional(Profile::Safenav);
    params.robot_radius_m = 0.0;
    let mut astar = GridPlanner::new("astar", g, params).unwrap();
    let (a, b) = (jps.plan(s, t), astar.plan(s, t));
    prop_assert_eq!(a.is_err(), b.is_err());
    let (Ok(a), Ok(b)) = (a, b) else {
        return Ok(());
    };
    prop_assert_eq!(a.status, b.status);
    if b.found() {
        prop_assert!(
            (a.cost - b.cost).abs() <= 1e-9 * b.cost.max(1.0),
            "{:?} -> {:?}: {} vs {}",
            s,
            t,
            a.cost,
            b.cost
        );
        prop_assert_eq!(a.cells.first(), Some(&s));
        prop_assert_eq!(a.cells.last(), Some(&t));
        let mut len = 0.0;
        for p in a.cells.windows(2) {
            let (dx, dy) = (p[0].x.abs_diff(p[1].x), p[0].y.abs_diff(p[1].y));
            prop_assert!(dx <= 1 && dy <= 1 && dx + dy > 0);
            prop_assert!(!g.is_blocked(p[1]));
            if dx + dy == 2 {
                prop_assert!(!g.is_blocked(Cell::new(p[1].x, p[0].y)));
                prop_assert!(!g.is_blocked(Cell::new(p[0].x, p[1].y)));
                len += SQRT_2;
            } else {
                len += 1.0;
            }
        }
        prop_assert!((len - a.cost).abs() < 1e-9);
    }
    Ok(())
}

fn xorshift(state: &mut u64) -> f64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]
    #[test]
    fn same_cost_as_astar_and_a_valid_path(
        w in 1usize..70,
        h in 1usize..70,
        density in 0.0f64..0.45,
        seed in any::<u64>(),
        ends in (0usize..70, 0usize..70, 0usize..70, 0usize..70),
    ) {
        let mut state = seed | 1;
        let mut g = OccupancyGrid::new(w, h, 1.0, Point2::default()).unwrap();
        for i in 0..w * h {
            if xorshift(&mut state) < density {
                g.set(g.cell_at(i), CellState::Occupied).unwrap();
            }
        }
        let s = Cell::new(ends.0 % w, ends.1 % h);
        let t = Cell::new(ends.2 % w, ends.3 % h);
        let mut jps = JumpPointSearch::new("jps", &g);
        agrees_with_astar(&mut jps, &g, s, t)?;
    }

    /// Rooms like 8room_000's (walls every `room` cells with random doorways, a few
    /// obstacles), wider than the 64-bit words and 32-cell blocks of the masks, several
    /// queries on one planner (its stamps reused): every door and wall end is a source of
    /// forced neighbours, and many diagonal stops are pruned.
    #[test]
    fn same_cost_as_astar_in_rooms(
        w in 2usize..150,
        h in 2usize..150,
        room in 3usize..12,
        door in 0.05f64..0.5,
        clutter in 0.0f64..0.05,
        seed in any::<u64>(),
    ) {
        let mut state = seed | 1;
        let mut g = OccupancyGrid::new(w, h, 1.0, Point2::default()).unwrap();
        for y in 0..h {
            for x in 0..w {
                let wall = x % room == 0 || y % room == 0;
                let blocked = if wall {
                    xorshift(&mut state) >= door
                } else {
                    xorshift(&mut state) < clutter
                };
                if blocked {
                    g.set(Cell::new(x, y), CellState::Occupied).unwrap();
                }
            }
        }
        let mut jps = JumpPointSearch::new("jps", &g);
        for _ in 0..6 {
            let mut cell = || {
                Cell::new(
                    (xorshift(&mut state) * w as f64) as usize % w,
                    (xorshift(&mut state) * h as f64) as usize % h,
                )
            };
            let (s, t) = (cell(), cell());
            agrees_with_astar(&mut jps, &g, s, t)?;
        }
    }

    /// The multiply-high row is the division, for every width and index a grid can have.
    #[test]
    fn row_divisor_is_exact(w in 1usize..1 << 20, i in 0usize..1 << 32) {
        prop_assert_eq!(RowDivisor::new(w).row(i), i / w);
    }
}

#[test]
fn budget_and_endpoints() {
    let g = OccupancyGrid::new(30, 30, 1.0, Point2::default()).unwrap();
    let jps = JumpPointSearch::new("jps", &g);
    assert!(
        jps.clone()
            .with_budget(SearchBudget {
                max_expansions: Some(0),
                deadline: None
            })
            .is_err()
    );
    let mut one = jps
        .with_budget(SearchBudget {
            max_expansions: Some(1),
            deadline: None,
        })
        .unwrap();
    let wall = {
        let mut g = g.clone();
        for y in 0..29 {
            g.set(Cell::new(15, y), CellState::Occupied).unwrap();
        }
        g
    };
    let mut walled = JumpPointSearch::new("jps", &wall)
        .with_budget(SearchBudget {
            max_expansions: Some(1),
            deadline: None,
        })
        .unwrap();
    let p = walled.plan(Cell::new(0, 0), Cell::new(29, 0)).unwrap();
    assert_eq!(p.status, SearchStatus::BudgetExhausted);
    assert!(one.plan(Cell::new(30, 0), Cell::new(1, 1)).is_err());
    let same = one.plan(Cell::new(3, 3), Cell::new(3, 3)).unwrap();
    assert!(same.found());
    assert_eq!(same.cells, vec![Cell::new(3, 3)]);
    assert_eq!(same.cost, 0.0);
}
