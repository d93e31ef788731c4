//! The exact distance transform and the point / segment queries against brute force.

use proptest::prelude::*;
use safenav::{Cell, CellState, ClearanceMap, OccupancyGrid, Point2, Rect};

fn random_grid() -> impl Strategy<Value = OccupancyGrid> {
    (1usize..24, 1usize..24, 0.05f64..2.0, 0u32..100).prop_flat_map(|(w, h, r, density)| {
        proptest::collection::vec(0u32..100, w * h).prop_map(move |v| {
            let cells = v
                .into_iter()
                .map(|x| {
                    if x < density / 2 {
                        CellState::Occupied
                    } else if x < density / 2 + 3 {
                        CellState::Unknown
                    } else {
                        CellState::Free
                    }
                })
                .collect();
            OccupancyGrid::from_cells(w, h, r, Point2::new(-1.5, 2.25), cells).unwrap()
        })
    })
}

/// Brute force: nearest blocked square or the map's outside.
fn brute(grid: &OccupancyGrid, dist: impl Fn(&Rect) -> f64, boundary: f64) -> f64 {
    let mut best = boundary;
    for y in 0..grid.height() {
        for x in 0..grid.width() {
            let c = Cell::new(x, y);
            if grid.is_blocked(c) {
                best = best.min(dist(&grid.cell_rect(c)));
            }
        }
    }
    best
}

fn boundary_distance(grid: &OccupancyGrid, p: Point2) -> f64 {
    let b = grid.bounds();
    (p.x - b.min.x)
        .min(b.max.x - p.x)
        .min(p.y - b.min.y)
        .min(b.max.y - p.y)
        .max(0.0)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn transform_equals_brute_force(grid in random_grid()) {
        let cl = ClearanceMap::new(&grid);
        for y in 0..grid.height() {
            for x in 0..grid.width() {
                let c = Cell::new(x, y);
                let p = grid.world_from_cell(c);
                let expected = if grid.is_blocked(c) {
                    0.0
                } else {
                    brute(&grid, |sq| sq.distance_to_point(p), boundary_distance(&grid, p))
                };
                let got = cl.at(c);
                prop_assert!((got - expected).abs() <= 1e-9 * (1.0 + expected),
                    "cell {c}: got {got}, expected {expected}");
            }
        }
    }

    #[test]
    fn point_and_segment_queries_equal_brute_force(
        grid in random_grid(),
        t in proptest::collection::vec((-0.1f64..1.1, -0.1f64..1.1), 4),
    ) {
        let cl = ClearanceMap::new(&grid);
        let b = grid.bounds();
        let pt = |(u, v): (f64, f64)| Point2::new(b.min.x + u * (b.max.x - b.min.x), b.min.y + v * (b.max.y - b.min.y));
        let (p, q) = (pt(t[0]), pt(t[1]));
        let inside = |p: Point2| grid.cell_from_world(p).is_some();
        let expected_p = if !inside(p) || grid.is_blocked(grid.cell_from_world(p).unwrap()) {
            0.0
        } else {
            brute(&grid, |sq| sq.distance_to_point(p), boundary_distance(&grid, p))
        };
        let got_p = cl.point_clearance_m(p);
        prop_assert!((got_p - expected_p).abs() <= 1e-9 * (1.0 + expected_p), "point {p:?}: {got_p} vs {expected_p}");

        let expected_s = if !inside(p) || !inside(q) {
            0.0
        } else {
            brute(&grid, |sq| sq.distance_to_segment(p, q),
                boundary_distance(&grid, p).min(boundary_distance(&grid, q)))
        };
        let got_s = cl.segment_clearance_m(p, q);
        prop_assert!((got_s - expected_s).abs() <= 1e-9 * (1.0 + expected_s), "segment {p:?}-{q:?}: {got_s} vs {expected_s}");
    }
}
