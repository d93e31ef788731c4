//! The DWA cycle's benchmark scene, shared by `benches/local_planning.rs` and
//! `examples/dwa_loop.rs` (which profiles it and checks that a speed change leaves every sample
//! record identical).

use safenav::{
    Cell, CellState, ClearanceMap, DwaParams, DynamicObstacle, LocalRequest, ObstacleShape,
    ObstacleView, OccupancyGrid, Point2, Pose2, Profile, RobotState, Sampling, Weights,
};

/// A 20 x 20 map of 0.2 m cells with a short wall, a block and scattered cells (the paper's
/// Fig 10 style), and one moving cell-sized square.
pub fn scene() -> (OccupancyGrid, ClearanceMap, Vec<DynamicObstacle>) {
    let mut g = OccupancyGrid::new(20, 20, 0.2, Point2::default()).unwrap();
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

/// The scene's local goal.
pub const GOAL: Point2 = Point2 { x: 3.4, y: 3.2 };

/// The fusion's global term along the current leg (eq 21) of the scene.
pub fn global_cost(p: Point2) -> f64 {
    p.distance(Point2::new(0.6, 1.0)) + p.distance(GOAL)
}

/// The benchmark's request from `state`: the scene's goal and global term, the paper's weights,
/// 3 m of braking room, the caller's period `dt_s`.
pub fn request(state: RobotState, view: ObstacleView<'_>, dt_s: f64) -> LocalRequest<'_> {
    LocalRequest {
        state,
        local_goal: GOAL,
        view,
        weights: Some(Weights::paper()),
        global_cost: Some(&global_cost),
        braking_room_m: Some(3.0),
        dt_s,
        clearance_margin_m: None,
    }
}

/// The two robot states of the benchmark: `approach` (0.3 m/s, the trajectories end at the wall
/// ahead) and `cruise` (0.6 m/s, 10° further to the left).
pub fn states() -> [(&'static str, RobotState); 2] {
    [
        (
            "approach",
            RobotState::new(Pose2::new(0.9, 1.3, 0.35), 0.3, 0.05),
        ),
        (
            "cruise",
            RobotState::new(Pose2::new(0.9, 1.3, 0.52), 0.6, 0.05),
        ),
    ]
}

/// The benchmark's two parameter sets for `profile`: section 5.1's (`paper_parameters`) and 20
/// x 20 counted samples over 3 s (`samples_20x20`).
pub fn param_sets(profile: Profile) -> [(&'static str, DwaParams); 2] {
    let paper = DwaParams::paper_simulation().with_profile(profile);
    let square = DwaParams {
        sampling: Sampling::Counts {
            v_samples: 20,
            omega_samples: 20,
        },
        horizon_s: 3.0,
        ..paper
    };
    [("paper_parameters", paper), ("samples_20x20", square)]
}
