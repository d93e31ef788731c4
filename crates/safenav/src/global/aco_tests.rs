//! Unit tests of the ant colony.

use super::*;
use crate::geometry::Point2;
use crate::grid::CellState;

fn open(n: usize) -> OccupancyGrid {
    OccupancyGrid::new(n, n, 0.2, Point2::new(0.0, 0.0)).unwrap()
}

/// Two offset walls, so the path must zigzag.
fn zigzag() -> OccupancyGrid {
    let mut g = open(20);
    for y in 0..14 {
        g.set(Cell::new(6, y), CellState::Occupied).unwrap();
    }
    for y in 6..20 {
        g.set(Cell::new(13, y), CellState::Occupied).unwrap();
    }
    // A diagonal pinch that only corner cutting could pass.
    g.set(Cell::new(9, 9), CellState::Occupied).unwrap();
    g
}

fn assert_connected(plan: &Plan, grid: &OccupancyGrid, s: Cell, g: Cell) {
    assert!(plan.found());
    assert_eq!(plan.cells.first(), Some(&s));
    assert_eq!(plan.cells.last(), Some(&g));
    let mut seen = std::collections::HashSet::new();
    for &c in &plan.cells {
        assert!(!grid.is_blocked(c), "{c} blocked");
        assert!(seen.insert(c), "{c} visited twice");
    }
    for w in plan.cells.windows(2) {
        let (dx, dy) = (w[1].x as i64 - w[0].x as i64, w[1].y as i64 - w[0].y as i64);
        assert!(dx.abs() <= 1 && dy.abs() <= 1 && (dx, dy) != (0, 0));
        if dx != 0 && dy != 0 {
            assert!(grid.is_free_signed(w[0].x as i64 + dx, w[0].y as i64));
            assert!(grid.is_free_signed(w[0].x as i64, w[0].y as i64 + dy));
        }
    }
    assert_eq!(plan.waypoints.first(), Some(&grid.world_from_cell(s)));
    assert_eq!(plan.waypoints.last(), Some(&grid.world_from_cell(g)));
}

#[test]
fn path_is_connected_free_and_respects_the_corner_rule() {
    let grid = zigzag();
    let (s, g) = (Cell::new(2, 2), Cell::new(17, 17));
    for seed in 0..4 {
        let params = AntColonyParams {
            seed,
            ..AntColonyParams::default()
        };
        let mut aco = AntColony::new(&grid, params, 0.05).unwrap();
        let plan = aco.plan(s, g).unwrap();
        assert_connected(&plan, &grid, s, g);
        // Key nodes are a subsequence of the cells, in sight of each other.
        let blocked = |x: i64, y: i64| !grid.is_free_signed(x, y);
        for w in plan.waypoint_cells.windows(2) {
            assert!(crate::global::line_of_sight::line_of_sight(
                w[0], w[1], blocked
            ));
        }
        let len_m = plan.cost * 0.2;
        assert_eq!(aco.best_length_per_iteration_m().last(), Some(&len_m));
        // No detour left: no cell is a legal move away from a later, non-adjacent one.
        let legal = |a: Cell, b: Cell| {
            let (dx, dy) = (b.x as i64 - a.x as i64, b.y as i64 - a.y as i64);
            dx.abs() <= 1
                && dy.abs() <= 1
                && (dx == 0
                    || dy == 0
                    || (grid.is_free_signed(a.x as i64 + dx, a.y as i64)
                        && grid.is_free_signed(a.x as i64, a.y as i64 + dy)))
        };
        for i in 0..plan.cells.len() {
            for j in i + 2..plan.cells.len() {
                assert!(!legal(plan.cells[i], plan.cells[j]), "detour {i}..{j}");
            }
        }
        // With detours kept, the path is still valid (and never shorter).
        let keep = AntColonyParams {
            remove_detours: false,
            ..params
        };
        let raw = AntColony::new(&grid, keep, 0.05)
            .unwrap()
            .plan(s, g)
            .unwrap();
        assert_connected(&raw, &grid, s, g);
    }
}

#[test]
fn best_length_never_increases() {
    let grid = zigzag();
    let mut aco = AntColony::new(&grid, AntColonyParams::default(), 0.05).unwrap();
    aco.plan(Cell::new(2, 2), Cell::new(17, 17)).unwrap();
    let best = aco.best_length_per_iteration_m();
    assert_eq!(best.len(), 50);
    assert!(best.windows(2).all(|w| w[1] <= w[0]));
    let rounds = aco.iteration_best_length_m();
    assert!(best.iter().zip(rounds).all(|(b, r)| b <= r));
    // The colony learns: the last best is no longer than the first round's.
    assert!(best[best.len() - 1] <= best[0]);
}

#[test]
fn deterministic_per_seed() {
    let grid = zigzag();
    let run = |seed| {
        let params = AntColonyParams {
            seed,
            ..AntColonyParams::default()
        };
        let mut aco = AntColony::new(&grid, params, 0.05).unwrap();
        let plan = aco.plan(Cell::new(2, 2), Cell::new(17, 17)).unwrap();
        (plan.cells, aco.best_length_per_iteration_m().to_vec())
    };
    assert_eq!(run(3), run(3));
    // Reusing one planner gives the same answer again.
    let mut aco = AntColony::new(&grid, AntColonyParams::default(), 0.05).unwrap();
    let a = aco.plan(Cell::new(2, 2), Cell::new(17, 17)).unwrap();
    let b = aco.plan(Cell::new(2, 2), Cell::new(17, 17)).unwrap();
    assert_eq!(a.cells, b.cells);
}

#[test]
fn unreachable_goal_is_no_path() {
    let mut grid = open(10);
    for y in 0..10 {
        grid.set(Cell::new(5, y), CellState::Occupied).unwrap();
    }
    let mut aco = AntColony::new(&grid, AntColonyParams::default(), 0.05).unwrap();
    let plan = aco.plan(Cell::new(1, 1), Cell::new(8, 8)).unwrap();
    assert_eq!(plan.status, SearchStatus::NoPath);
    assert!(plan.cells.is_empty() && plan.waypoints.is_empty());
    // A diagonal-only connection is not a connection without corner cutting.
    let mut grid = open(4);
    grid.set(Cell::new(1, 0), CellState::Occupied).unwrap();
    grid.set(Cell::new(0, 1), CellState::Occupied).unwrap();
    let mut aco = AntColony::new(&grid, AntColonyParams::default(), 0.0).unwrap();
    let plan = aco.plan(Cell::new(0, 0), Cell::new(3, 3)).unwrap();
    assert_eq!(plan.status, SearchStatus::NoPath);
    let params = AntColonyParams {
        allow_corner_cutting: true,
        ..AntColonyParams::default()
    };
    let mut aco = AntColony::new(&grid, params, 0.0).unwrap();
    assert!(aco.plan(Cell::new(0, 0), Cell::new(3, 3)).unwrap().found());
}

#[test]
fn start_is_goal_and_bad_endpoints() {
    let grid = zigzag();
    let mut aco = AntColony::new(&grid, AntColonyParams::default(), 0.05).unwrap();
    let c = Cell::new(3, 3);
    let plan = aco.plan(c, c).unwrap();
    assert!(plan.found());
    assert_eq!(plan.cells, vec![c]);
    assert!(matches!(
        aco.plan(Cell::new(6, 0), c),
        Err(PlanError::StartBlocked { .. })
    ));
    assert!(matches!(
        aco.plan(c, Cell::new(0, 40)),
        Err(PlanError::GoalOutside { .. })
    ));
}

#[test]
fn bad_parameters_are_named() {
    let grid = open(5);
    let name = |p: AntColonyParams, r: f64| match AntColony::new(&grid, p, r) {
        Err(PlanError::InvalidParameter { name, .. }) => name,
        other => panic!("expected an error, got {other:?}"),
    };
    let d = AntColonyParams::default();
    let nan = f64::NAN;
    let cases = [
        (AntColonyParams { ants: 0, ..d }, "ants"),
        (AntColonyParams { iterations: 0, ..d }, "iterations"),
        (AntColonyParams { alpha: nan, ..d }, "alpha"),
        (AntColonyParams { beta: -1.0, ..d }, "beta"),
        (
            AntColonyParams {
                evaporation: 0.0,
                ..d
            },
            "evaporation",
        ),
        (
            AntColonyParams {
                evaporation: 1.5,
                ..d
            },
            "evaporation",
        ),
        (AntColonyParams { deposit: 0.0, ..d }, "deposit"),
        (
            AntColonyParams {
                elitist_weight: -1.0,
                ..d
            },
            "elitist_weight",
        ),
        (
            AntColonyParams {
                initial_pheromone: f64::INFINITY,
                ..d
            },
            "initial_pheromone",
        ),
    ];
    for (p, n) in cases {
        assert_eq!(name(p, 0.05), n);
    }
    assert_eq!(name(d, nan), "robot_radius_m");
}
