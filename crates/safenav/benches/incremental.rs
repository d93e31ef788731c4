//! Cost of adding one obstacle cell to the warehouse map (1006 x 1674 cells of 3 cm), beside the
//! full rebuild it replaces, in the same run:
//! - `clearance+risk`: [`ClearanceMap::add_obstacle_cells`] plus the safety risk update over the
//!   region it returns (through `GridPlanner::add_obstacle_cells` of the improved A* in both
//!   profiles, which also refreshes passability and moves);
//! - `rebuild`: `ClearanceMap::new` of the whole map (what the navigator did before);
//! - `navigator/fusion-*`: [`Navigator::add_obstacle_cells`] of the fused navigator planned
//!   across the map (issue 9's target: <= 1 ms per cell), which updates its known map, clearance
//!   and eq 21's risk map.
//!
//! Each iteration adds a different free cell (a fixed pseudo-random sequence over the whole map),
//! so the cost is an average over the map's cells; the map is restored every `POOL` cells.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use safenav::{
    Cell, ClearanceMap, GridPlanner, GridPlannerParams, NavAlgorithm, Navigator, NavigatorParams,
    OccupancyGrid, Point2, Pose2, Profile,
};

#[path = "common/ros_pgm.rs"]
mod ros_pgm;

const POOL: usize = 256;

/// `n` distinct free cells spread over the map (xorshift, fixed seed).
fn free_cells(grid: &OccupancyGrid, n: usize) -> Vec<Cell> {
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    let mut out = Vec::new();
    while out.len() < n {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        let c = grid.cell_at((state % grid.len() as u64) as usize);
        if !grid.is_blocked(c) && !out.contains(&c) {
            out.push(c);
        }
    }
    out
}

/// Times `add` over `iters` cells, restoring a fresh copy of `base` (untimed) every `POOL` cells.
fn timed<T: Clone>(base: &T, cells: &[Cell], iters: u64, add: impl Fn(&mut T, Cell)) -> Duration {
    let mut total = Duration::ZERO;
    let mut done = 0u64;
    while done < iters {
        let mut state = base.clone();
        for &c in cells.iter().take((iters - done).min(POOL as u64) as usize) {
            let t = Instant::now();
            add(&mut state, c);
            total += t.elapsed();
            done += 1;
        }
        black_box(&state);
    }
    total
}

fn bench_add_one_cell(c: &mut Criterion) {
    let grid = ros_pgm::warehouse();
    let cells = free_cells(&grid, POOL);
    let mut group = c.benchmark_group("warehouse_add_one_cell");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(4));
    let clearance = ClearanceMap::new(&grid);
    group.bench_function("clearance", |b| {
        b.iter_custom(|iters| {
            timed(&clearance, &cells, iters, |m, c| {
                black_box(m.add_obstacle_cells(&[c]).unwrap());
            })
        })
    });
    for profile in [Profile::Paper, Profile::Safenav] {
        let planner =
            GridPlanner::new("improved", &grid, GridPlannerParams::improved(profile)).unwrap();
        group.bench_function(format!("clearance+risk+graph/improved-{profile:?}"), |b| {
            b.iter_custom(|iters| {
                timed(&planner, &cells, iters, |p, c| {
                    black_box(p.add_obstacle_cells(&[c]).unwrap());
                })
            })
        });
    }
    group.sample_size(10);
    group.bench_function("rebuild/ClearanceMap::new", |b| {
        b.iter(|| black_box(ClearanceMap::new(&grid)))
    });
    group.finish();
}

/// The fused navigator on the warehouse, cell (100, 100) to (900, 1500), a 0.2 m robot.
fn warehouse_navigator(grid: &OccupancyGrid, profile: Profile) -> Navigator {
    let mut p = NavigatorParams::preset(NavAlgorithm::Fusion, profile);
    p.limits.radius_m = 0.2;
    let start = grid.world_from_cell(Cell::new(100, 100));
    let goal = grid.world_from_cell(Cell::new(900, 1500));
    Navigator::new(grid, Pose2::new(start.x, start.y, 0.0), goal, p).unwrap()
}

fn bench_navigator_add_one_cell(c: &mut Criterion) {
    let grid = ros_pgm::warehouse();
    // A navigator is not cheap to clone (it owns its planners): one navigator takes a long
    // sequence of distinct cells, rebuilt (untimed) when the sequence runs out.
    let cells = free_cells(&grid, 4 * POOL);
    let mut group = c.benchmark_group("warehouse_add_one_cell");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(4));
    for profile in [Profile::Paper, Profile::Safenav] {
        let mut nav = warehouse_navigator(&grid, profile);
        let mut next = 0usize;
        group.bench_function(format!("navigator/fusion-{profile:?}"), |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    if next == cells.len() {
                        nav = warehouse_navigator(&grid, profile);
                        next = 0;
                    }
                    let t = Instant::now();
                    nav.add_obstacle_cells(&cells[next..=next]);
                    total += t.elapsed();
                    next += 1;
                }
                black_box(nav.clearance().point_clearance_m(Point2::new(1.0, 1.0)));
                total
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_add_one_cell, bench_navigator_add_one_cell);
criterion_main!(benches);
