//! Speed of one DWA cycle (targets: paper parameters <= 20 µs, 20 x 20 samples <= 50 µs, issue 13):
//! - `paper_parameters`: section 5.1's robot and sampling (55 samples, 30 steps) on a 20 x 20
//!   map of 0.2 m cells with a few obstacles and one moving cell-sized square;
//! - `samples_20x20`: the same scene with 20 x 20 counted samples and a 3 s horizon;
//! - both for the safenav and the paper profile, and from two states: `approach` (0.3 m/s, the
//!   trajectories end at the wall ahead, so most of them need exact clearance near their end) and
//!   `cruise` (0.6 m/s, 10° to the left: fewer trajectories admissible in the paper profile).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use safenav::{
    Cell, CellState, ClearanceMap, Dwa, DwaParams, DynamicObstacle, LocalPlanner, LocalRequest,
    ObstacleShape, ObstacleView, OccupancyGrid, Point2, Pose2, Profile, RobotLimits, RobotState,
    Sampling, Weights,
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
        appears_at_s: 0.0,
        vanishes_at_s: f64::INFINITY,
        hypothetical: false,
    }];
    (g, c, dynamic)
}

fn bench(c: &mut Criterion) {
    let (g, cl, dynamic) = scene();
    let view = ObstacleView::new(&g, &cl, &dynamic).unwrap();
    let goal = Point2::new(3.4, 3.2);
    // The fusion's global term along the current leg (eq 21).
    let global = |p: Point2| p.distance(Point2::new(0.6, 1.0)) + p.distance(goal);
    let limits = RobotLimits::paper_simulation();
    let states = [
        (
            "approach",
            RobotState::new(Pose2::new(0.9, 1.3, 0.35), 0.3, 0.05),
        ),
        (
            "cruise",
            RobotState::new(Pose2::new(0.9, 1.3, 0.52), 0.6, 0.05),
        ),
    ];
    for profile in Profile::ALL {
        let paper = DwaParams::paper_simulation().with_profile(profile);
        let square = DwaParams {
            sampling: Sampling::Counts {
                v_samples: 20,
                omega_samples: 20,
            },
            horizon_s: 3.0,
            ..paper
        };
        for (name, params) in [("paper_parameters", paper), ("samples_20x20", square)] {
            let mut dwa = Dwa::new(limits, params).unwrap();
            for (state_name, state) in states {
                c.bench_function(&format!("dwa_cycle/{name}/{profile}/{state_name}"), |b| {
                    b.iter(|| {
                        let request = LocalRequest {
                            state: *black_box(&state),
                            local_goal: goal,
                            view,
                            weights: Some(Weights::paper()),
                            global_cost: Some(&global),
                            braking_room_m: Some(3.0),
                            dt_s: params.control_period_s,
                            clearance_margin_m: None,
                        };
                        let d = dwa.command(&request).unwrap();
                        black_box((d.v_m_s, d.omega_rad_s, dwa.last_cycle().admissible_count))
                    })
                });
            }
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
