//! Speed of the paper's global baselines on the built-in 30 x 30 maps (Table 2's setting), beside
//! improved A* on the same query: RRT (default parameters) and the ant colony (20 ants x 50
//! rounds), one full query per iteration, seed 1.

use std::hint::black_box;
use std::path::Path;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use safenav::{
    AntColony, AntColonyParams, Cell, CellState, GlobalPlanner, GridPlanner, GridPlannerParams,
    OccupancyGrid, Point2, Profile, Rrt, RrtParams,
};

const SCENARIOS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios");

/// Minimal reader of a built-in ASCII map ('#' occupied, ';' comments, top row first); the real
/// loader lives in safenav-io, which this crate cannot depend on.
fn load_ascii(file: &str) -> OccupancyGrid {
    let text = std::fs::read_to_string(Path::new(SCENARIOS).join(file)).expect("scenario map");
    let rows: Vec<&str> = text
        .lines()
        .filter(|l| !l.starts_with(';') && !l.trim().is_empty())
        .collect();
    let (w, h) = (rows[0].len(), rows.len());
    let mut cells = vec![CellState::Free; w * h];
    for (r, line) in rows.iter().enumerate() {
        for (x, ch) in line.chars().enumerate() {
            if ch == '#' {
                cells[(h - 1 - r) * w + x] = CellState::Occupied;
            }
        }
    }
    OccupancyGrid::from_cells(w, h, 0.2, Point2::default(), cells).unwrap()
}

fn bench_baselines(c: &mut Criterion) {
    // (map, start, goal) with cells converted from the file's top-down rows.
    let maps = [
        ("paper-30a", (1, 28), (28, 1)),
        ("paper-30b", (1, 28), (28, 2)),
    ];
    let mut group = c.benchmark_group("baselines");
    for (name, (sx, sy), (gx, gy)) in maps {
        let grid = load_ascii(&format!("{name}.txt"));
        let flip = |x: usize, y: usize| Cell::new(x, grid.height() - 1 - y);
        let (s, g) = (flip(sx, sy), flip(gx, gy));
        let radius = 0.05;
        let mut improved = GridPlannerParams::improved(Profile::Safenav);
        improved.robot_radius_m = radius;
        let mut astar = GridPlanner::new("improved-astar", &grid, improved).unwrap();
        group.bench_function(BenchmarkId::new("improved-astar", name), |b| {
            b.iter(|| black_box(astar.plan(s, g).unwrap()))
        });
        let rrt_params = RrtParams {
            seed: 1,
            ..RrtParams::default()
        };
        let mut rrt = Rrt::new(&grid, rrt_params, radius).unwrap();
        group.bench_function(BenchmarkId::new("rrt", name), |b| {
            b.iter(|| black_box(rrt.plan(s, g).unwrap()))
        });
        let aco_params = AntColonyParams {
            seed: 1,
            ..AntColonyParams::default()
        };
        let mut aco = AntColony::new(&grid, aco_params, radius).unwrap();
        group.bench_function(BenchmarkId::new("ant-colony", name), |b| {
            b.iter(|| black_box(aco.plan(s, g).unwrap()))
        });
    }
    group.finish();
}

criterion_group!(benches, bench_baselines);
criterion_main!(benches);
