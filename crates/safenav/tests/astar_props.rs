//! A* against Dijkstra, and the path properties every planner must keep, on random grids.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use proptest::prelude::*;
use safenav::{
    Cell, CellState, ClearanceMap, GlobalPlanner, GridPlanner, GridPlannerParams, Heuristic,
    OccupancyGrid, Point2, Profile, SearchStatus, line_of_sight,
};

fn random_grid() -> impl Strategy<Value = OccupancyGrid> {
    (2usize..30, 2usize..30, 0u32..45).prop_flat_map(|(w, h, density)| {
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

#[derive(PartialEq)]
struct Entry(f64, usize);
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Entry {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0)
    }
}

/// Reference Dijkstra with the same moves: 8-connected, no corner cutting unless `cut`.
fn dijkstra(grid: &OccupancyGrid, s: Cell, t: Cell, cut: bool) -> Option<f64> {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let free = |x: i64, y: i64| grid.is_free_signed(x, y);
    let mut dist = vec![f64::INFINITY; grid.len()];
    let mut heap = BinaryHeap::new();
    let si = grid.index(s);
    dist[si] = 0.0;
    heap.push(Entry(0.0, si));
    while let Some(Entry(d, i)) = heap.pop() {
        if d > dist[i] {
            continue;
        }
        if i == grid.index(t) {
            return Some(d);
        }
        let (x, y) = ((i as i64) % w, (i as i64) / w);
        for dx in -1..=1i64 {
            for dy in -1..=1i64 {
                if (dx, dy) == (0, 0) || !free(x + dx, y + dy) {
                    continue;
                }
                if dx != 0 && dy != 0 && !cut && !(free(x + dx, y) && free(x, y + dy)) {
                    continue;
                }
                let nd = d + if dx != 0 && dy != 0 { 2f64.sqrt() } else { 1.0 };
                let j = ((y + dy) * w + x + dx) as usize;
                if nd < dist[j] {
                    dist[j] = nd;
                    heap.push(Entry(nd, j));
                }
            }
        }
        let _ = h;
    }
    None
}

fn free_cells(grid: &OccupancyGrid) -> Vec<Cell> {
    (0..grid.len())
        .map(|i| grid.cell_at(i))
        .filter(|&c| !grid.is_blocked(c))
        .collect()
}

/// Connected, on free cells, and diagonal steps obey the corner rule.
fn check_grid_path(grid: &OccupancyGrid, cells: &[Cell], cut: bool) -> Result<(), String> {
    for w in cells.windows(2) {
        let (dx, dy) = (w[1].x as i64 - w[0].x as i64, w[1].y as i64 - w[0].y as i64);
        if dx.abs() > 1 || dy.abs() > 1 || (dx, dy) == (0, 0) {
            return Err(format!("not adjacent: {} -> {}", w[0], w[1]));
        }
        if dx != 0 && dy != 0 && !cut {
            let (x, y) = (w[0].x as i64, w[0].y as i64);
            if !(grid.is_free_signed(x + dx, y) && grid.is_free_signed(x, y + dy)) {
                return Err(format!("corner cut: {} -> {}", w[0], w[1]));
            }
        }
    }
    if let Some(c) = cells.iter().find(|&&c| grid.is_blocked(c)) {
        return Err(format!("blocked cell {c} on path"));
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn astar_cost_equals_dijkstra(grid in random_grid(), a in any::<prop::sample::Index>(),
        b in any::<prop::sample::Index>(), cut in any::<bool>(), octile in any::<bool>()) {
        let free = free_cells(&grid);
        prop_assume!(!free.is_empty());
        let (s, t) = (free[a.index(free.len())], free[b.index(free.len())]);
        let mut params = GridPlannerParams::traditional(Profile::Paper);
        params.allow_corner_cutting = cut;
        params.heuristic = if octile { Heuristic::Octile } else { Heuristic::Euclidean };
        let mut planner = GridPlanner::new("astar", &grid, params).unwrap();
        // Query twice to exercise the reused workspace.
        let _ = planner.plan(t, s).unwrap();
        let plan = planner.plan(s, t).unwrap();
        match dijkstra(&grid, s, t, cut) {
            None => prop_assert_eq!(plan.status, SearchStatus::NoPath),
            Some(d) => {
                prop_assert_eq!(plan.status, SearchStatus::Found);
                prop_assert!((plan.cost - d).abs() < 1e-9, "A* {} vs Dijkstra {}", plan.cost, d);
                let len: f64 = plan.cells.windows(2).map(|w| {
                    if w[0].x != w[1].x && w[0].y != w[1].y { 2f64.sqrt() } else { 1.0 }
                }).sum();
                prop_assert!((len - d).abs() < 1e-9);
                prop_assert_eq!(plan.cells.first(), Some(&s));
                prop_assert_eq!(plan.cells.last(), Some(&t));
                if let Err(e) = check_grid_path(&grid, &plan.cells, cut) {
                    prop_assert!(false, "{}", e);
                }
            }
        }
    }

    #[test]
    fn improved_paths_are_valid_and_simplification_is_safe(grid in random_grid(),
        a in any::<prop::sample::Index>(), b in any::<prop::sample::Index>(), paper in any::<bool>()) {
        let profile = if paper { Profile::Paper } else { Profile::Safenav };
        let free = free_cells(&grid);
        prop_assume!(!free.is_empty());
        let (s, t) = (free[a.index(free.len())], free[b.index(free.len())]);
        let params = GridPlannerParams::improved(profile);
        let mut planner = GridPlanner::new("improved-astar", &grid, params).unwrap();
        let Ok(plan) = planner.plan(s, t) else {
            // Only the radius limit may refuse free cells, and only in the safenav profile.
            prop_assert!(!paper);
            return Ok(());
        };
        if !plan.found() {
            return Ok(());
        }
        if let Err(e) = check_grid_path(&grid, &plan.cells, false) {
            prop_assert!(false, "{}", e);
        }
        // Waypoints are a subsequence of the grid path with start and goal kept.
        prop_assert_eq!(plan.waypoint_cells.first(), Some(&s));
        prop_assert_eq!(plan.waypoint_cells.last(), Some(&t));
        let mut it = plan.cells.iter();
        for w in &plan.waypoint_cells {
            prop_assert!(it.any(|c| c == w), "waypoint {} not on the grid path in order", w);
        }
        // Every leg of the simplified path is collision-free (exact supercover).
        for w in plan.waypoint_cells.windows(2) {
            prop_assert!(line_of_sight(w[0], w[1], |x, y| !grid.is_free_signed(x, y)),
                "leg {} -> {} crosses an obstacle", w[0], w[1]);
        }
        let clearance = ClearanceMap::new(&grid);
        let simplified = clearance.polyline_clearance_m(&plan.waypoints);
        if !paper {
            // The guarantee the docs give, exactly: clearance(simplified) >= min(L, clearance(grid
            // path)). Clearance beyond the safety distance L is not worth extra turns.
            let raw: Vec<Point2> = plan.cells.iter().map(|&c| grid.world_from_cell(c)).collect();
            let raw_clear = clearance.polyline_clearance_m(&raw);
            let l = params.safety_distance_m;
            prop_assert!(simplified >= l.min(raw_clear) - 1e-9,
                "simplified path clearance {} < min(L {}, grid path clearance {})", simplified, l, raw_clear);
        }
    }
}
