//! Speed of the global planning core, each measured beside a peer in the same run:
//! - traditional A* vs the `pathfinding` crate's `astar` (same grid, moves, costs, heuristic and
//!   path cost) on every Moving AI map in `../shared/data/movingai` and on 1024 x 1024 random
//!   grids;
//! - improved A* vs traditional A* per expansion (throughput = expansions);
//! - jump point search in the same group (same problems, same optimal cost), and the warehouse
//!   ROS map (1006 x 1674 cells of 3 cm, issue 13's problem) as one more case;
//! - the warehouse problem: query and set-up times of A*, JPS and improved A* (both profiles);
//! - the exact distance transform of a 1024 x 1024 grid (throughput = cells).

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use ordered_float::OrderedFloat;
use safenav::{
    Cell, ClearanceMap, GlobalPlanner, GridPlanner, GridPlannerParams, Heuristic, JumpPointSearch,
    OccupancyGrid, Profile,
};

#[path = "common/maps.rs"]
mod maps;
#[path = "common/ros_pgm.rs"]
mod ros_pgm;

/// The warehouse problem of issue 13: `--start-cell 100,100 --goal-cell 900,1500` in the PGM's
/// convention (row 0 = top), as map cells (row 0 = bottom).
fn warehouse_problem(grid: &OccupancyGrid) -> (Cell, Cell) {
    let h = grid.height();
    (Cell::new(100, h - 1 - 100), Cell::new(900, h - 1 - 1500))
}

/// The map `rel` and its `problems` longest `.scen` problems.
fn load_movingai(rel: &str, problems: usize) -> (OccupancyGrid, Vec<(Cell, Cell, f64)>) {
    let (grid, all) = maps::load_movingai(rel);
    (grid, maps::longest(all, problems))
}

use maps::random_grid;

/// The peer: `pathfinding::directed::astar::astar` with the same 8-connected moves, no corner
/// cutting, costs 1 / sqrt 2 and the octile heuristic.
fn peer_astar(grid: &OccupancyGrid, s: Cell, t: Cell) -> Option<f64> {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let free = |x: i64, y: i64| x >= 0 && y >= 0 && x < w && y < h && grid.is_free_signed(x, y);
    let octile = |x: i64, y: i64| {
        let (a, b) = ((x - t.x as i64).abs() as f64, (y - t.y as i64).abs() as f64);
        OrderedFloat(a.max(b) + (2f64.sqrt() - 1.0) * a.min(b))
    };
    pathfinding::directed::astar::astar(
        &(s.x as i64, s.y as i64),
        |&(x, y)| {
            let mut v = Vec::with_capacity(8);
            for (dx, dy) in [
                (1, 0),
                (-1, 0),
                (0, 1),
                (0, -1),
                (1, 1),
                (-1, 1),
                (1, -1),
                (-1, -1),
            ] {
                if !free(x + dx, y + dy) {
                    continue;
                }
                if dx != 0 && dy != 0 {
                    if !(free(x + dx, y) && free(x, y + dy)) {
                        continue;
                    }
                    v.push(((x + dx, y + dy), OrderedFloat(2f64.sqrt())));
                } else {
                    v.push(((x + dx, y + dy), OrderedFloat(1.0)));
                }
            }
            v
        },
        |&(x, y)| octile(x, y),
        |&(x, y)| (x, y) == (t.x as i64, t.y as i64),
    )
    .map(|(_, c)| c.0)
}

fn octile_params() -> GridPlannerParams {
    let mut p = GridPlannerParams::traditional(Profile::Safenav);
    p.heuristic = Heuristic::Octile;
    p
}

/// A named grid with its start/goal problems.
type Case = (String, OccupancyGrid, Vec<(Cell, Cell)>);

fn bench_vs_peer(c: &mut Criterion) {
    let mut group = c.benchmark_group("astar_vs_pathfinding");
    group.sample_size(10);
    let mut cases: Vec<Case> = Vec::new();
    for rel in [
        "maze/maze512-1-0.map",
        "maze/maze512-32-9.map",
        "random/random512-10-0.map",
        "room/8room_000.map",
        "street/Berlin_0_512.map",
        "dao/arena.map",
        "dao/arena2.map",
        "dao/rmtst01.map",
        "sc1/AcrosstheCape.map",
    ] {
        let (grid, problems) = load_movingai(rel, 10);
        let name = rel
            .rsplit('/')
            .next()
            .unwrap()
            .trim_end_matches(".map")
            .to_string();
        cases.push((
            name,
            grid,
            problems.into_iter().map(|p| (p.0, p.1)).collect(),
        ));
    }
    let (grid, problems) = random_grid(1024, 20, 10);
    cases.push(("random1024-20".into(), grid, problems));
    let grid = ros_pgm::warehouse();
    let problem = warehouse_problem(&grid);
    cases.push(("warehouse".into(), grid, vec![problem]));

    for (name, grid, problems) in &cases {
        let mut ours = GridPlanner::new("astar", grid, octile_params()).unwrap();
        let mut jps = JumpPointSearch::new("jps", grid);
        // Same path cost, checked before timing anything.
        for &(s, t) in problems {
            let a = ours.plan(s, t).unwrap();
            let j = jps.plan(s, t).unwrap();
            let b = peer_astar(grid, s, t);
            match b {
                Some(b) => {
                    assert!((a.cost - b).abs() < 1e-6, "{name}: {} vs {b}", a.cost);
                    assert!((j.cost - b).abs() < 1e-6, "{name}: jps {} vs {b}", j.cost);
                }
                None => assert!(!a.found() && !j.found()),
            }
        }
        group.throughput(Throughput::Elements(problems.len() as u64));
        group.bench_function(BenchmarkId::new("safenav", name), |bench| {
            bench.iter(|| {
                for &(s, t) in problems {
                    black_box(ours.plan(s, t).unwrap().cost);
                }
            })
        });
        group.bench_function(BenchmarkId::new("jps", name), |bench| {
            bench.iter(|| {
                for &(s, t) in problems {
                    black_box(jps.plan(s, t).unwrap().cost);
                }
            })
        });
        group.bench_function(BenchmarkId::new("pathfinding", name), |bench| {
            bench.iter(|| {
                for &(s, t) in problems {
                    black_box(peer_astar(grid, s, t));
                }
            })
        });
    }
    group.finish();
}

fn bench_improved_per_expansion(c: &mut Criterion) {
    let mut group = c.benchmark_group("improved_vs_traditional_per_expansion");
    group.sample_size(10);
    let (grid, problems) = load_movingai("room/8room_000.map", 10);
    let problems: Vec<(Cell, Cell)> = problems.into_iter().map(|p| (p.0, p.1)).collect();
    let mut variants = Vec::new();
    for profile in Profile::ALL {
        variants.push((
            format!("traditional-{profile}"),
            GridPlannerParams::traditional(profile),
        ));
        let mut p = GridPlannerParams::improved(profile);
        // 1 m cells: L = 1 cell, the robot a point, so the same cells are passable.
        p.safety_distance_m = 1.0;
        p.robot_radius_m = 0.0;
        variants.push((format!("improved-{profile}"), p));
    }
    for (name, params) in variants {
        let mut planner = GridPlanner::new(&name, &grid, params).unwrap();
        let expansions: usize = problems
            .iter()
            .map(|&(s, t)| planner.plan(s, t).unwrap().expansions)
            .sum();
        group.throughput(Throughput::Elements(expansions as u64));
        group.bench_function(BenchmarkId::new("8room_000", &name), |bench| {
            bench.iter(|| {
                for &(s, t) in &problems {
                    black_box(planner.plan(s, t).unwrap().expansions);
                }
            })
        });
    }
    group.finish();
}

/// Issue 13's warehouse problem: each planner's query (search + key nodes), and its set-up
/// (map -> planner ready), in one group so the ratios are from the same run.
fn bench_warehouse(c: &mut Criterion) {
    let grid = ros_pgm::warehouse();
    let (s, t) = warehouse_problem(&grid);
    let mut group = c.benchmark_group("warehouse");
    group.sample_size(10);
    let mut jps = JumpPointSearch::new("jps", &grid);
    group.bench_function("query/jps", |b| {
        b.iter(|| black_box(jps.plan(s, t).unwrap().cost))
    });
    let planners = [
        (
            "astar-safenav",
            GridPlannerParams::traditional(Profile::Safenav),
        ),
        (
            "improved-safenav",
            GridPlannerParams::improved(Profile::Safenav),
        ),
        (
            "improved-paper",
            GridPlannerParams::improved(Profile::Paper),
        ),
    ];
    for (name, params) in planners {
        let mut planner = GridPlanner::new(name, &grid, params).unwrap();
        assert!(planner.plan(s, t).unwrap().found(), "{name}");
        group.bench_function(format!("query/{name}"), |b| {
            b.iter(|| black_box(planner.plan(s, t).unwrap().cost))
        });
    }
    group.bench_function("setup/jps", |b| {
        b.iter(|| black_box(JumpPointSearch::new("jps", &grid)))
    });
    for (name, params) in planners {
        group.bench_function(format!("setup/{name}"), |b| {
            b.iter(|| black_box(GridPlanner::new(name, &grid, params).unwrap()))
        });
    }
    group.finish();
}

fn bench_distance_transform(c: &mut Criterion) {
    let mut group = c.benchmark_group("distance_transform");
    for density in [5u64, 30] {
        let (grid, _) = random_grid(1024, density, 0);
        group.throughput(Throughput::Elements(grid.len() as u64));
        group.bench_function(
            BenchmarkId::new("1024x1024", format!("{density}pct")),
            |bench| bench.iter(|| black_box(ClearanceMap::new(&grid))),
        );
    }
    group.finish();
}

criterion_group!(
    benches,
    bench_vs_peer,
    bench_improved_per_expansion,
    bench_warehouse,
    bench_distance_transform
);
criterion_main!(benches);
