//! Speed of one DWA cycle (targets: paper parameters <= 20 µs, 20 x 20 samples <= 100 µs):
//! - `paper_parameters`: section 5.1's robot and sampling (55 samples, 30 steps) on a 20 x 20
//!   map of 0.2 m cells with a few obstacles and one moving cell-sized square;
//! - `samples_20x20`: the same scene with 20 x 20 counted samples and a 3 s horizon;
//! - both for the safenav and the paper profile.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use safenav::{
    Cell, CellState, ClearanceMap, Dwa, DwaParams, DynamicObstacle, ObstacleShape, ObstacleView,
    OccupancyGrid, Point2, Pose2, Profile, RobotLimits, RobotState, Sampling, Weights,
};

fn scene() -> (OccupancyGrid, ClearanceMap, Vec<DynamicObstacle>) {
    let mut g = OccupancyGrid::new(20, 20, 0.2, Point2::default()).unwrap();
    // A few obstacles: a short wall, a block and scattered cells (the paper's Fig 10 style).
    for y in 6..12 {
        g.set(Cell::new(9, y), CellState::Occupied).unwrap();
    }
    for (x, y) in [
        (4, 14),
        (5, 14),
        (4, 15),
        (5, 15),
        (14, 4),
        (15, 9),
        (13, 16),
        (6, 3),
    ] {
        g.set(Cell::new(x, y), CellState::Occupied).unwrap();
    }
    let c = ClearanceMap::new(&g);
    let dynamic = vec![DynamicObstacle {
        shape: ObstacleShape::Square { half_side_m: 0.1 },
        position: Point2::new(2.4, 1.2),
        velocity_m_s: Point2::new(-0.2, 0.1),
    }];
    (g, c, dynamic)
}

fn bench(c: &mut Criterion) {
    let (g, cl, dynamic) = scene();
    let view = ObstacleView::new(&g, &cl, &dynamic).unwrap();
    let state = RobotState::new(Pose2::new(0.9, 1.3, 0.35), 0.3, 0.05);
    let goal = Point2::new(3.4, 3.2);
    let global = |p: Point2| p.distance(Point2::new(0.6, 1.0)) + p.distance(goal);
    let limits = RobotLimits::paper_simulation();
    for profile in Profile::ALL {
        let params = DwaParams::paper_simulation().with_profile(profile);
        let mut dwa = Dwa::new(limits, params).unwrap();
        c.bench_function(&format!("dwa_cycle/paper_parameters/{profile}"), |b| {
            b.iter(|| {
                let d = dwa
                    .command(
                        black_box(&state),
                        goal,
                        &view,
                        Weights::paper(),
                        Some(&global),
                        Some(3.0),
                    )
                    .unwrap();
                black_box((d.v_m_s, d.omega_rad_s, d.admissible_count))
            })
        });
        let params = DwaParams {
            sampling: Sampling::Counts {
                v_samples: 20,
                omega_samples: 20,
            },
            horizon_s: 3.0,
            ..params
        };
        let mut dwa = Dwa::new(limits, params).unwrap();
        c.bench_function(&format!("dwa_cycle/samples_20x20/{profile}"), |b| {
            b.iter(|| {
                let d = dwa
                    .command(
                        black_box(&state),
                        goal,
                        &view,
                        Weights::paper(),
                        Some(&global),
                        Some(3.0),
                    )
                    .unwrap();
                black_box((d.v_m_s, d.omega_rad_s, d.admissible_count))
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
