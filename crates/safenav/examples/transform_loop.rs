//! Runs the exact distance transform (`ClearanceMap::new`) of a 1024 x 1024 random grid in a
//! loop, for profiling: `cargo run --release -p safenav --example transform_loop -- DENSITY
//! SECONDS` (DENSITY in percent, as in the benchmark's `distance_transform` group, or
//! `warehouse` for issue 13's ROS map).

// Shared with the benchmarks, which use more of it.
#[allow(dead_code)]
#[path = "../benches/common/maps.rs"]
mod maps;
#[path = "../benches/common/ros_pgm.rs"]
mod ros_pgm;

use std::hint::black_box;
use std::time::{Duration, Instant};

use safenav::ClearanceMap;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let which = args.get(1).map(String::as_str).unwrap_or("5");
    let seconds: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(5.0);
    let grid = match which.parse::<u64>() {
        Ok(density) => maps::random_grid(1024, density, 0).0,
        Err(_) => ros_pgm::warehouse(),
    };
    let t0 = Instant::now();
    let mut times = Vec::new();
    while t0.elapsed() < Duration::from_secs_f64(seconds) || times.is_empty() {
        let q = Instant::now();
        black_box(ClearanceMap::new(&grid));
        times.push(q.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    let cells = grid.len() as f64;
    println!(
        "{which} ({} x {}): {} runs, median {:.2} ms ({:.1} ns/cell), min {:.2} ms ({:.1} ns/cell)",
        grid.width(),
        grid.height(),
        times.len(),
        times[times.len() / 2],
        times[times.len() / 2] * 1e6 / cells,
        times[0],
        times[0] * 1e6 / cells
    );
}
