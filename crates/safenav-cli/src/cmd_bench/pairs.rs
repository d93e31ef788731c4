//! Random start/goal pairs on a real map: both cells free with clearance at least the robot
//! radius, connected through such cells (8-connected, no corner cutting, so every planner of the
//! benchmark can reach one from the other), and a straight-line distance within given bounds.

use std::collections::VecDeque;

use safenav::{Cell, ClearanceMap, OccupancyGrid};

use safenav::testing::run_seed;

/// A seeded stream of uniform indices from SplitMix64-mixed counters: portable and independent
/// of any library's sampling algorithm, so pairs never change with a dependency update.
struct Stream {
    seed: u64,
    counter: u64,
}

impl Stream {
    fn below(&mut self, n: usize) -> usize {
        self.counter += 1;
        let x = run_seed(self.seed, self.counter);
        ((u128::from(x) * n as u128) >> 64) as usize
    }
}

/// Bounds on a pair's straight-line distance (m).
#[derive(Debug, Clone, Copy)]
pub struct PairBounds {
    pub robot_radius_m: f64,
    pub min_distance_m: f64,
    pub max_distance_m: f64,
}

/// Draws pair `index` of the map with seed `seed`; `None` when 200 start cells gave no goal.
pub fn draw_pair(
    grid: &OccupancyGrid,
    clearance: &ClearanceMap,
    bounds: PairBounds,
    seed: u64,
    index: u64,
) -> Option<(Cell, Cell)> {
    let (w, h) = (grid.width(), grid.height());
    let passable: Vec<bool> = (0..w * h)
        .map(|i| clearance.at(Cell::new(i % w, i / w)) >= bounds.robot_radius_m)
        .collect();
    let free: Vec<usize> = (0..w * h).filter(|&i| passable[i]).collect();
    if free.is_empty() {
        return None;
    }
    let mut stream = Stream {
        seed: run_seed(seed, index),
        counter: 0,
    };
    let r = grid.resolution_m();
    for _ in 0..200 {
        let start = free[stream.below(free.len())];
        let reachable = reachable_from(start, w, h, &passable);
        let (sx, sy) = ((start % w) as f64, (start / w) as f64);
        let goals: Vec<usize> = reachable
            .into_iter()
            .filter(|&g| {
                let d = ((g % w) as f64 - sx).hypot((g / w) as f64 - sy) * r;
                d >= bounds.min_distance_m && d <= bounds.max_distance_m
            })
            .collect();
        if goals.is_empty() {
            continue;
        }
        let goal = goals[stream.below(goals.len())];
        return Some((
            Cell::new(start % w, start / w),
            Cell::new(goal % w, goal / w),
        ));
    }
    None
}

/// Every cell reachable from `start` (ascending index order), breadth first.
fn reachable_from(start: usize, w: usize, h: usize, passable: &[bool]) -> Vec<usize> {
    let mut seen = vec![false; w * h];
    let mut queue = VecDeque::from([start]);
    seen[start] = true;
    while let Some(i) = queue.pop_front() {
        let (x, y) = ((i % w) as i64, (i / w) as i64);
        for (dx, dy) in [
            (1, 0),
            (-1, 0),
            (0, 1),
            (0, -1),
            (1, 1),
            (1, -1),
            (-1, 1),
            (-1, -1),
        ] {
            let ok = |x: i64, y: i64| {
                x >= 0
                    && y >= 0
                    && (x as usize) < w
                    && (y as usize) < h
                    && passable[y as usize * w + x as usize]
            };
            let (nx, ny) = (x + dx, y + dy);
            // A diagonal needs both orthogonal neighbours (the no-corner-cutting rule).
            if !ok(nx, ny) || (dx != 0 && dy != 0 && !(ok(x + dx, y) && ok(x, y + dy))) {
                continue;
            }
            let j = ny as usize * w + nx as usize;
            if !seen[j] {
                seen[j] = true;
                queue.push_back(j);
            }
        }
    }
    (0..w * h).filter(|&i| seen[i]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use safenav::{CellState, Point2};

    #[test]
    fn pairs_are_connected_free_and_within_bounds() {
        let mut grid = OccupancyGrid::new(20, 20, 0.2, Point2::new(0.0, 0.0)).unwrap();
        // A wall with no gap: the right side is unreachable from the left.
        for y in 0..20 {
            grid.set(Cell::new(10, y), CellState::Occupied).unwrap();
        }
        let clearance = ClearanceMap::new(&grid);
        let bounds = PairBounds {
            robot_radius_m: 0.1,
            min_distance_m: 1.0,
            max_distance_m: 1.5,
        };
        for i in 0..20 {
            let (s, g) = draw_pair(&grid, &clearance, bounds, 5, i).unwrap();
            assert_eq!(s.x < 10, g.x < 10, "same side of the wall");
            let d = ((s.x as f64 - g.x as f64).hypot(s.y as f64 - g.y as f64)) * 0.2;
            assert!((1.0..=1.5).contains(&d));
            assert!(clearance.at(s) >= 0.1 && clearance.at(g) >= 0.1);
            assert_eq!(draw_pair(&grid, &clearance, bounds, 5, i), Some((s, g)));
        }
    }
}
