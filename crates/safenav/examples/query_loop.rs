//! Runs one planner's queries in a loop, for profiling (`perf record`) without the benchmark's
//! set-up: `cargo run --release -p safenav --example query_loop -- MAP PLANNER SECONDS`, MAP being
//! `warehouse` (issue 13's problem) or a Moving AI map under `../shared/data/movingai` (its 10
//! longest problems), PLANNER one of astar-safenav, astar-paper, improved-safenav,
//! improved-paper, jps.

// Shared with the benchmarks, which use more of it.
#[allow(dead_code)]
#[path = "../benches/common/maps.rs"]
mod maps;
#[path = "../benches/common/ros_pgm.rs"]
mod ros_pgm;

use std::time::{Duration, Instant};

use safenav::{Cell, GlobalPlanner, GridPlanner, GridPlannerParams, JumpPointSearch, Profile};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let map = args.get(1).map(String::as_str).unwrap_or("warehouse");
    let which = args
        .get(2)
        .map(String::as_str)
        .unwrap_or("improved-safenav");
    let seconds: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(5.0);
    let (grid, problems): (_, Vec<(Cell, Cell)>) = if map == "warehouse" {
        let grid = ros_pgm::warehouse();
        let h = grid.height();
        let p = vec![(Cell::new(100, h - 1 - 100), Cell::new(900, h - 1 - 1500))];
        (grid, p)
    } else {
        let (grid, all) = maps::load_movingai(map);
        let p = maps::longest(all, 10)
            .into_iter()
            .map(|p| (p.0, p.1))
            .collect();
        (grid, p)
    };
    let mut planner: Box<dyn GlobalPlanner> = match which {
        "jps" => Box::new(JumpPointSearch::new("jps", &grid)),
        _ => {
            let params = match which {
                "astar-safenav" => GridPlannerParams::traditional(Profile::Safenav),
                "astar-paper" => GridPlannerParams::traditional(Profile::Paper),
                "improved-paper" => GridPlannerParams::improved(Profile::Paper),
                _ => GridPlannerParams::improved(Profile::Safenav),
            };
            Box::new(GridPlanner::new(which, &grid, params).unwrap())
        }
    };
    let t0 = Instant::now();
    let mut times = Vec::new();
    while t0.elapsed() < Duration::from_secs_f64(seconds) || times.is_empty() {
        let q = Instant::now();
        for &(s, t) in &problems {
            assert!(planner.plan(s, t).unwrap().found());
        }
        times.push(q.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    println!(
        "{map} {which}: {} rounds of {} queries, median {:.2} ms, min {:.2} ms",
        times.len(),
        problems.len(),
        times[times.len() / 2],
        times[0]
    );
}
