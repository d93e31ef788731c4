//! Benchmark maps: a minimal Moving AI reader and seeded random grids (the real loaders live in
//! safenav-io, which this crate cannot depend on).

use std::path::Path;

use safenav::{Cell, CellState, OccupancyGrid, Point2};

/// `../shared/data/movingai` relative to the workspace checkout.
pub const MOVINGAI: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data/movingai");

/// The Moving AI map `rel` (under [`MOVINGAI`]) with row 0 at the bottom, and all its `.scen`
/// problems with a positive optimal length as (start, goal, optimal length), in file order.
pub fn load_movingai(rel: &str) -> (OccupancyGrid, Vec<(Cell, Cell, f64)>) {
    let text = std::fs::read_to_string(Path::new(MOVINGAI).join(rel)).expect("benchmark map");
    let mut lines = text.lines().map(|l| l.trim_end_matches('\r'));
    let mut height = 0;
    let mut width = 0;
    for line in lines.by_ref() {
        let mut it = line.split_whitespace();
        match (it.next(), it.next()) {
            (Some("height"), Some(v)) => height = v.parse().unwrap(),
            (Some("width"), Some(v)) => width = v.parse().unwrap(),
            (Some("map"), None) => break,
            _ => {}
        }
    }
    let mut cells = vec![CellState::Free; width * height];
    for (row, line) in lines.take(height).enumerate() {
        for (x, ch) in line.chars().enumerate() {
            if !matches!(ch, '.' | 'G' | 'S') {
                cells[(height - 1 - row) * width + x] = CellState::Occupied;
            }
        }
    }
    let grid = OccupancyGrid::from_cells(width, height, 1.0, Point2::default(), cells).unwrap();
    let scen = std::fs::read_to_string(Path::new(MOVINGAI).join(format!("{rel}.scen"))).unwrap();
    let all = scen
        .lines()
        .skip(1)
        .filter_map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            if f.len() < 9 {
                return None;
            }
            let p = |i: usize| f[i].parse::<usize>().unwrap();
            let len: f64 = f[8].parse().unwrap();
            Some((
                Cell::new(p(4), height - 1 - p(5)),
                Cell::new(p(6), height - 1 - p(7)),
                len,
            ))
        })
        .filter(|p| p.2 > 0.0)
        .collect();
    (grid, all)
}

/// The `n` longest problems of `problems` (the last buckets, where search speed matters).
pub fn longest(mut problems: Vec<(Cell, Cell, f64)>, n: usize) -> Vec<(Cell, Cell, f64)> {
    problems.sort_by(|a, b| b.2.total_cmp(&a.2));
    problems.truncate(n);
    problems
}

/// A random grid with `density` percent occupied cells (xorshift, fixed seed), plus problems
/// between random free cells far apart.
pub fn random_grid(
    size: usize,
    density: u64,
    problems: usize,
) -> (OccupancyGrid, Vec<(Cell, Cell)>) {
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let cells = (0..size * size)
        .map(|_| {
            if next() % 100 < density {
                CellState::Occupied
            } else {
                CellState::Free
            }
        })
        .collect();
    let grid = OccupancyGrid::from_cells(size, size, 1.0, Point2::default(), cells).unwrap();
    let mut out = Vec::new();
    while out.len() < problems {
        let s = Cell::new((next() % 64) as usize, (next() as usize) % size);
        let t = Cell::new(size - 1 - (next() % 64) as usize, (next() as usize) % size);
        if !grid.is_blocked(s) && !grid.is_blocked(t) {
            out.push((s, t));
        }
    }
    (grid, out)
}
