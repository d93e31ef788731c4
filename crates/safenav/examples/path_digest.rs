//! Prints one line per (map, planner) with a digest of every plan's path, waypoints, cost bits
//! and expansions, so that a speed change to the search kernel can be checked for identical
//! results (same paths, same tie-breaking), not just the same costs: run it before and after
//! and `diff` the outputs.
//!
//! `cargo run --release -p safenav --example path_digest > digest.txt`

#[path = "../benches/common/maps.rs"]
mod maps;
#[path = "../benches/common/ros_pgm.rs"]
mod ros_pgm;

use safenav::{Cell, GlobalPlanner, GridPlanner, GridPlannerParams, OccupancyGrid, Profile};

/// FNV-1a over 64-bit words.
struct Digest(u64);

impl Digest {
    fn add(&mut self, v: u64) {
        for b in v.to_le_bytes() {
            self.0 ^= b as u64;
            self.0 = self.0.wrapping_mul(0x100_0000_01b3);
        }
    }
}

fn planners() -> Vec<(&'static str, GridPlannerParams)> {
    let mut cc = GridPlannerParams::traditional(Profile::Safenav);
    cc.allow_corner_cutting = true;
    vec![
        (
            "astar-paper",
            GridPlannerParams::traditional(Profile::Paper),
        ),
        (
            "astar-safenav",
            GridPlannerParams::traditional(Profile::Safenav),
        ),
        ("astar-safenav-cc", cc),
        (
            "improved-paper",
            GridPlannerParams::improved(Profile::Paper),
        ),
        (
            "improved-safenav",
            GridPlannerParams::improved(Profile::Safenav),
        ),
    ]
}

fn digest(name: &str, grid: &OccupancyGrid, problems: &[(Cell, Cell)]) {
    for (planner_name, params) in planners() {
        let mut planner = GridPlanner::new(planner_name, grid, params).unwrap();
        let mut d = Digest(0xcbf2_9ce4_8422_2325);
        let (mut found, mut expansions) = (0, 0);
        for &(s, t) in problems {
            match planner.plan(s, t) {
                Ok(p) => {
                    d.add(p.cost.to_bits());
                    d.add(p.expansions as u64);
                    d.add(p.cells.len() as u64);
                    for c in p.cells.iter().chain(&p.waypoint_cells) {
                        d.add(((c.x as u64) << 32) | c.y as u64);
                    }
                    found += p.found() as usize;
                    expansions += p.expansions;
                }
                Err(e) => d.add(e.to_string().len() as u64),
            }
        }
        println!(
            "{name} {planner_name}: {found}/{} found, {expansions} expansions, digest {:016x}",
            problems.len(),
            d.0
        );
    }
}

fn main() {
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
        let (grid, all) = maps::load_movingai(rel);
        // The 8 longest problems and 12 spread over the file (all lengths).
        let step = (all.len() / 12).max(1);
        let mut problems: Vec<(Cell, Cell)> =
            all.iter().step_by(step).map(|p| (p.0, p.1)).collect();
        problems.extend(maps::longest(all, 8).into_iter().map(|p| (p.0, p.1)));
        digest(rel, &grid, &problems);
    }
    for density in [10, 20, 35] {
        let (grid, problems) = maps::random_grid(1024, density, 6);
        digest(&format!("random1024-{density}"), &grid, &problems);
    }
    let grid = ros_pgm::warehouse();
    let h = grid.height();
    let problems = [
        (Cell::new(100, h - 1 - 100), Cell::new(900, h - 1 - 1500)),
        (Cell::new(500, h - 1 - 300), Cell::new(200, h - 1 - 1600)),
    ];
    digest("warehouse", &grid, &problems);
}
