//! Prints expansions and time per expansion of traditional A* on a Moving AI map (a quick
//! probe for tuning; the real measurements are the criterion benchmarks).
use safenav::{
    Cell, CellState, GlobalPlanner, GridPlanner, GridPlannerParams, OccupancyGrid, Point2, Profile,
};
use std::time::Instant;

fn main() {
    let path = std::env::args().nth(1).expect("map path");
    let text = std::fs::read_to_string(&path).unwrap();
    let scen = std::fs::read_to_string(format!("{path}.scen")).unwrap();
    let mut lines = text.lines().map(|l| l.trim_end_matches('\r'));
    let (mut w, mut h) = (0, 0);
    for l in lines.by_ref() {
        let mut it = l.split_whitespace();
        match (it.next(), it.next()) {
            (Some("height"), Some(v)) => h = v.parse().unwrap(),
            (Some("width"), Some(v)) => w = v.parse().unwrap(),
            (Some("map"), None) => break,
            _ => {}
        }
    }
    let mut cells = vec![CellState::Free; w * h];
    for (r, l) in lines.take(h).enumerate() {
        for (x, c) in l.chars().enumerate() {
            if !matches!(c, '.' | 'G' | 'S') {
                cells[(h - 1 - r) * w + x] = CellState::Occupied;
            }
        }
    }
    let grid = OccupancyGrid::from_cells(w, h, 1.0, Point2::default(), cells).unwrap();
    let mut probs: Vec<(Cell, Cell, f64)> = scen
        .lines()
        .skip(1)
        .filter_map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            let p = |i: usize| f[i].parse::<usize>().unwrap();
            Some((
                Cell::new(p(4), h - 1 - p(5)),
                Cell::new(p(6), h - 1 - p(7)),
                f[8].parse().ok()?,
            ))
        })
        .collect();
    probs.sort_by(|a, b| b.2.total_cmp(&a.2));
    probs.truncate(10);
    let mut params = GridPlannerParams::traditional(Profile::Safenav);
    if std::env::args().nth(2).as_deref() == Some("improved") {
        params = GridPlannerParams::improved(Profile::Safenav);
        params.safety_distance_m = 1.0;
        params.robot_radius_m = 0.0;
    }
    let mut planner = GridPlanner::new("astar", &grid, params).unwrap();
    let mut best = f64::INFINITY;
    let mut exp = 0;
    for _ in 0..5 {
        let t = Instant::now();
        exp = 0;
        for &(s, g, _) in &probs {
            exp += planner.plan(s, g).unwrap().expansions;
        }
        best = best.min(t.elapsed().as_secs_f64());
    }
    let mut peer = f64::INFINITY;
    for _ in 0..3 {
        let t = Instant::now();
        for &(s, g, _) in &probs {
            std::hint::black_box(peer_astar(&grid, s, g));
        }
        peer = peer.min(t.elapsed().as_secs_f64());
    }
    println!(
        "{path}: {exp} expansions, {:.1} ms, {:.1} ns/expansion; pathfinding {:.1} ms; ratio {:.2}",
        best * 1e3,
        best * 1e9 / exp as f64,
        peer * 1e3,
        peer / best
    );
}

fn peer_astar(grid: &OccupancyGrid, s: Cell, t: Cell) -> Option<f64> {
    use ordered_float::OrderedFloat;
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let free = |x: i64, y: i64| x >= 0 && y >= 0 && x < w && y < h && grid.is_free_signed(x, y);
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
        |&(x, y)| {
            let (a, b) = ((x - t.x as i64).abs() as f64, (y - t.y as i64).abs() as f64);
            OrderedFloat(a.max(b) + (2f64.sqrt() - 1.0) * a.min(b))
        },
        |&(x, y)| (x, y) == (t.x as i64, t.y as i64),
    )
    .map(|(_, c)| c.0)
}
