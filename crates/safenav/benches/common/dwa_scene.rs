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

/// The fusion's global term along the current leg (eq 21) of the scene, computed as the
/// navigator's path term computes it (`nav/path_term.rs`): plain norms, not
/// `Point2::distance`'s libm `hypot`, which was 2-4% of the benchmark's cycle and is not what
/// a robot's cycle pays.
pub fn global_cost(p: Point2) -> f64 {
    let norm = |q: Point2| ((p.x - q.x) * (p.x - q.x) + (p.y - q.y) * (p.y - q.y)).sqrt();
    norm(Point2::new(0.6, 1.0)) + norm(GOAL)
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

/// Issue 15's clutter robot ([`safenav::clutter_robot_limits`]; the paper's sampling lattice,
/// 0.01 m/s by 1°/s) in the safenav profile, as `bench clutter` drives it.
pub fn clutter_robot() -> (safenav::RobotLimits, DwaParams) {
    (
        safenav::clutter_robot_limits(Profile::Safenav),
        DwaParams::paper_simulation().with_profile(Profile::Safenav),
    )
}

/// A cycle of the clutter scene: the robot's state and its local goal.
pub type GapCycle = (RobotState, Point2);

/// The slow cycles of the no-prior-map clutter runs, reproducibly: a field of the clutter
/// generator (`safenav::clutter_field`, seed 1, default parameters, every block known) and eight
/// robot states threading its gaps: points whose clearance is 0.5-2 cm above the radius plus
/// the margin, facing along the nearest block's face (the way nearer the field's goal) with a
/// local goal 1.5 m ahead, at 0.18 m/s (the speed at which the
/// fusion drives there), where nearly every sample is admissible and passes close to a block
/// (the cycles that set the pooled p99 in `docs/performance.md`).
pub fn clutter_scene() -> (OccupancyGrid, ClearanceMap, Vec<GapCycle>) {
    let field = safenav::clutter_field(1, &safenav::ClutterParams::default())
        .expect("the default clutter parameters are valid");
    let grid = field.grid;
    let clearance = ClearanceMap::new(&grid);
    let (limits, _) = clutter_robot();
    let (lo, hi) = (
        limits.radius_m + limits.clearance_margin_m + 0.005,
        limits.radius_m + limits.clearance_margin_m + 0.02,
    );
    let goal = field.goal;
    let mut cycles = Vec::new();
    // Points on a 3 cm lattice, every 97th of those in the band: states spread over the field.
    let (w_m, h_m) = (grid.width_m(), grid.height_m());
    let o = grid.origin();
    let (nx, ny) = ((w_m / 0.03) as usize, (h_m / 0.03) as usize);
    let mut found = 0usize;
    for i in 0..nx * ny {
        let p = Point2::new(
            o.x + 0.015 + 0.03 * (i % nx) as f64,
            o.y + 0.015 + 0.03 * (i / nx) as f64,
        );
        if !(lo..=hi).contains(&clearance.point_clearance_m(p)) {
            continue;
        }
        found += 1;
        if found % 97 != 1 {
            continue;
        }
        // Along the nearest block's face (across the clearance's gradient), the way that is
        // nearer the goal's: the trajectories skim the block.
        let e = 1e-3;
        let c = |x: f64, y: f64| clearance.point_clearance_m(Point2::new(x, y));
        let (gx, gy) = (
            c(p.x + e, p.y) - c(p.x - e, p.y),
            c(p.x, p.y + e) - c(p.x, p.y - e),
        );
        let (mut tx, mut ty) = (-gy, gx);
        if tx * (goal.x - p.x) + ty * (goal.y - p.y) < 0.0 {
            (tx, ty) = (gy, -gx);
        }
        let t = (tx * tx + ty * ty).sqrt();
        if t.is_nan() || t <= 0.0 {
            continue;
        }
        let local_goal = Point2::new(p.x + 1.5 * tx / t, p.y + 1.5 * ty / t);
        let state = RobotState::new(Pose2::new(p.x, p.y, ty.atan2(tx)), 0.18, 0.0);
        cycles.push((state, local_goal));
        if cycles.len() == 8 {
            break;
        }
    }
    (grid, clearance, cycles)
}

/// The clutter scene's request for one cycle: no moving obstacles, the paper's weights, the
/// distance to the local goal as the global term (a norm, as the navigator's path term), 3 m of
/// braking room, the robot's margin.
pub fn clutter_request<'a>(
    cycle: &GapCycle,
    view: ObstacleView<'a>,
    global_cost: &'a dyn Fn(Point2) -> f64,
    margin_m: f64,
    dt_s: f64,
) -> LocalRequest<'a> {
    LocalRequest {
        state: cycle.0,
        local_goal: cycle.1,
        view,
        weights: Some(Weights::paper()),
        global_cost: Some(global_cost),
        braking_room_m: Some(3.0),
        dt_s,
        clearance_margin_m: Some(margin_m),
    }
}
