//! Safety measures of a simulated run (issue 10): footprint gaps exact over the continuous
//! motion, collisions classified by who drove into whom, near misses against the margin.

use safenav::{
    Cell, CellState, CollisionKind, CollisionWith, ControlCommand, Controller, MovingObstacle,
    ObstacleShape, OccupancyGrid, Point2, Pose2, RobotState, Sensed, SimConfig, SimOutcome,
    SimResult, World, simulate,
};

const RES: f64 = 0.2;

fn open_map(w: usize, h: usize) -> OccupancyGrid {
    OccupancyGrid::new(w, h, RES, Point2::default()).unwrap()
}

fn blocked(mut g: OccupancyGrid, cells: impl IntoIterator<Item = Cell>) -> OccupancyGrid {
    for c in cells {
        g.set(c, CellState::Occupied).unwrap();
    }
    g
}

/// Always the same command.
struct Constant {
    v: f64,
    w: f64,
}

impl Controller for Constant {
    fn control(&mut self, _: &RobotState, _: &Sensed<'_>, _dt_s: f64) -> ControlCommand {
        ControlCommand::new(self.v, self.w)
    }
}

fn config() -> SimConfig {
    SimConfig {
        robot_radius_m: 0.1,
        stuck_after_s: f64::INFINITY,
        ..SimConfig::default()
    }
}

fn run(world: &World, start: Pose2, goal: Point2, config: &SimConfig, v: f64) -> SimResult {
    simulate(
        world,
        world.truth(),
        start,
        goal,
        config,
        &mut Constant { v, w: 0.0 },
    )
    .unwrap()
}

fn disc_along_x(y: f64, x_from: f64, x_to: f64, speed_m_s: f64) -> MovingObstacle {
    MovingObstacle::new(
        ObstacleShape::Disc { radius_m: 0.1 },
        Point2::new(x_from, y),
        Point2::new(x_to, y),
        speed_m_s,
        0.0,
    )
    .unwrap()
}

#[test]
fn driving_into_a_wall_is_moving_into_with_the_approach_speed() {
    // Wall at x in [3.0, 3.2]; the robot drives at 0.5 m/s, 30° off the wall's normal: it
    // approaches the wall at 0.5 cos 30°.
    let wall = blocked(open_map(20, 20), (0..20).map(|y| Cell::new(15, y)));
    let world = World::new(wall, vec![]).unwrap();
    let yaw = 30f64.to_radians();
    let r = run(
        &world,
        Pose2::new(1.0, 1.0, yaw),
        Point2::new(3.6, 3.6),
        &config(),
        0.5,
    );
    let SimOutcome::Collision { t_s, with } = r.outcome else {
        panic!("expected a collision, got {:?}", r.outcome);
    };
    let c = r.collision.expect("a collision report");
    assert_eq!(c.kind, CollisionKind::MovingInto);
    assert_eq!(c.with, with);
    assert!(matches!(with, CollisionWith::Static { .. }), "{with:?}");
    assert_eq!(c.t_s, t_s);
    // Contact when the centre reaches x = 2.9: 1.9 m along x at 0.5 cos 30° m/s.
    assert!((t_s - 1.9 / (0.5 * yaw.cos())).abs() < 1e-6, "{t_s}");
    assert!((c.robot_speed_m_s - 0.5).abs() < 1e-12);
    assert!(
        (c.robot_approach_speed_m_s - 0.5 * yaw.cos()).abs() < 1e-6,
        "{c:?}"
    );
    assert_eq!(c.obstacle_speed_m_s, 0.0);
    assert_eq!(c.obstacle_approach_speed_m_s, 0.0);
    assert_eq!(r.min_wall_gap_m, 0.0);
    assert_eq!(r.min_dynamic_gap_m, None);
}

#[test]
fn an_obstacle_driving_into_a_stopped_robot_is_hit_at_rest() {
    // The robot stands at (1, 2); a disc of radius 0.1 comes from x = 3 at 0.2 m/s. Centres meet
    // at 0.2 m: the obstacle's centre at x = 1.2 after 1.8 m, t = 9 s.
    let world = World::new(open_map(20, 20), vec![disc_along_x(2.0, 3.0, 0.3, 0.2)]).unwrap();
    let r = run(
        &world,
        Pose2::new(1.0, 2.0, 0.0),
        Point2::new(3.5, 3.5),
        &config(),
        0.0,
    );
    let SimOutcome::Collision { t_s, with } = r.outcome else {
        panic!("expected a collision, got {:?}", r.outcome);
    };
    assert_eq!(with, CollisionWith::Moving { index: 0 });
    assert!((t_s - 9.0).abs() < 1e-6, "{t_s}");
    let c = r.collision.unwrap();
    assert_eq!(c.kind, CollisionKind::HitAtRest);
    assert_eq!(c.robot_speed_m_s, 0.0);
    assert!((c.obstacle_speed_m_s - 0.2).abs() < 1e-12);
    assert!((c.obstacle_approach_speed_m_s - 0.2).abs() < 1e-6, "{c:?}");
    assert_eq!(r.min_dynamic_gap_m, Some(0.0));
}

#[test]
fn backing_away_from_a_faster_obstacle_is_hit_at_rest_and_driving_at_it_is_moving_into() {
    let world = World::new(open_map(20, 20), vec![disc_along_x(2.0, 3.0, 0.3, 0.3)]).unwrap();
    // Backing away at 0.1 m/s (yaw 0, v < 0): the robot moves away from the contact.
    let away = run(
        &world,
        Pose2::new(2.0, 2.0, 0.0),
        Point2::new(3.5, 3.5),
        &config(),
        -0.1,
    );
    let c = away.collision.expect("caught up");
    assert_eq!(c.kind, CollisionKind::HitAtRest);
    assert!((c.robot_speed_m_s - 0.1).abs() < 1e-12);
    assert!((c.robot_approach_speed_m_s + 0.1).abs() < 1e-6, "{c:?}");
    // Driving toward it at 0.3 m/s.
    let into = run(
        &world,
        Pose2::new(1.0, 2.0, 0.0),
        Point2::new(3.5, 3.5),
        &config(),
        0.3,
    );
    let c = into.collision.expect("met head-on");
    assert_eq!(c.kind, CollisionKind::MovingInto);
    assert!((c.robot_approach_speed_m_s - 0.3).abs() < 1e-6, "{c:?}");
    assert!((c.obstacle_approach_speed_m_s - 0.3).abs() < 1e-6, "{c:?}");
    // Just below the threshold counts as at rest.
    let creep = run(
        &world,
        Pose2::new(1.0, 2.0, 0.0),
        Point2::new(3.5, 3.5),
        &config(),
        0.5 * safenav::MOVING_INTO_THRESHOLD_M_S,
    );
    assert_eq!(creep.collision.unwrap().kind, CollisionKind::HitAtRest);
}

#[test]
fn min_wall_gap_is_exact_over_the_continuous_motion() {
    // A lone blocked cell [2.0, 2.2] x [2.4, 2.6]; the robot (radius 0.05) drives along y = 2.3
    // in 0.5 m steps that sample x = 0.45, 0.95, 1.45, 1.95, 2.45, ...: the nearest sampled
    // centre is 0.112 m from the square, the continuous minimum (under it) 0.1 m.
    let g = blocked(open_map(20, 20), [Cell::new(10, 12)]);
    let world = World::new(g, vec![]).unwrap();
    let cfg = SimConfig {
        robot_radius_m: 0.05,
        dt_s: 1.0,
        control_period_s: 1.0,
        ..config()
    };
    let r = run(
        &world,
        Pose2::new(0.45, 2.3, 0.0),
        Point2::new(3.45, 2.3),
        &cfg,
        0.5,
    );
    assert!(r.outcome.is_reached(), "{:?}", r.outcome);
    assert!(
        (r.min_wall_gap_m - 0.05).abs() < 1e-9,
        "{}",
        r.min_wall_gap_m
    );
    assert!((r.min_wall_gap_m - (r.min_static_clearance_m - 0.05)).abs() < 1e-12);
    let sampled = r
        .trace
        .iter()
        .map(|row| row.clearance_m - 0.05)
        .fold(f64::INFINITY, f64::min);
    assert!(sampled > r.min_wall_gap_m + 0.01, "sampled {sampled}");

    // A straight run beside a wall at a known distance: wall row y in [3.0, 3.2], centre at
    // y = 2.7, radius 0.1: gap 0.2 m all the way.
    let wall = blocked(open_map(20, 20), (0..20).map(|x| Cell::new(x, 15)));
    let world = World::new(wall, vec![]).unwrap();
    let r = run(
        &world,
        Pose2::new(0.6, 2.7, 0.0),
        Point2::new(3.4, 2.7),
        &config(),
        0.4,
    );
    assert!(r.outcome.is_reached(), "{:?}", r.outcome);
    assert!(
        (r.min_wall_gap_m - 0.2).abs() < 1e-9,
        "{}",
        r.min_wall_gap_m
    );
}

#[test]
fn min_dynamic_gap_is_exact_for_an_obstacle_passing_by() {
    // The robot stands at (1, 1) (radius 0.1); a disc of radius 0.1 passes along y = 1.5 at
    // 0.3 m/s, sampled every 0.3 m from x = 0.05 (never right above the robot): the continuous
    // closest approach is 0.5 - 0.1 between centre and surface, a gap of 0.3.
    let world = World::new(open_map(20, 20), vec![disc_along_x(1.5, 0.05, 3.0, 0.3)]).unwrap();
    let cfg = SimConfig {
        dt_s: 1.0,
        control_period_s: 1.0,
        max_time_s: 8.0,
        ..config()
    };
    let r = run(
        &world,
        Pose2::new(1.0, 1.0, 0.0),
        Point2::new(3.5, 3.5),
        &cfg,
        0.0,
    );
    assert!(
        matches!(r.outcome, SimOutcome::Timeout { .. }),
        "{:?}",
        r.outcome
    );
    let gap = r.min_dynamic_gap_m.unwrap();
    assert!((gap - 0.3).abs() < 1e-9, "{gap}");
    assert!(r.collision.is_none());
}

#[test]
fn near_misses_count_control_cycles_closer_than_the_margin() {
    // Static: the robot stands 0.04 m (footprint gap) from a wall for 1 s = 10 control cycles.
    let wall = blocked(open_map(20, 20), (0..20).map(|y| Cell::new(15, y)));
    let world = World::new(wall, vec![]).unwrap();
    let start = Pose2::new(3.0 - 0.1 - 0.04, 2.0, 0.0);
    let goal = Point2::new(1.0, 1.0);
    let with_margin = |m: f64| SimConfig {
        max_time_s: 1.0,
        clearance_margin_m: m,
        ..config()
    };
    let r = run(&world, start, goal, &with_margin(0.05), 0.0);
    assert_eq!(r.compute.cycles, 10);
    assert_eq!(
        (r.near_misses, r.near_misses_static, r.near_misses_dynamic),
        (10, 10, 0)
    );
    let r = run(&world, start, goal, &with_margin(0.03), 0.0);
    assert_eq!(r.near_misses, 0);
    let r = run(&world, start, goal, &config(), 0.0);
    assert_eq!(r.near_misses, 0, "the default margin 0 counts nothing");

    // Dynamic: the robot stands at (1, 1); a disc (radius 0.1) passes along y = 1.3 at 0.2 m/s
    // from x = 0. The gap at t is hypot(0.2 t - 1, 0.3) - 0.2, below 0.15 m for
    // |0.2 t - 1| < 0.1803: the cycles at t = 4.1, 4.2, ..., 5.9 s.
    let world = World::new(open_map(20, 20), vec![disc_along_x(1.3, 0.0, 3.0, 0.2)]).unwrap();
    let far = Point2::new(3.8, 3.8);
    let cfg = SimConfig {
        max_time_s: 10.0,
        clearance_margin_m: 0.15,
        ..config()
    };
    let r = run(&world, Pose2::new(1.0, 1.0, 0.0), far, &cfg, 0.0);
    assert_eq!(r.near_misses_dynamic, 19);
    assert_eq!(r.near_misses_static, 0);
    assert_eq!(r.near_misses, 19);
    // Every other step a control cycle: the cycles at 4.2, 4.4, ..., 5.8 s.
    let cfg = SimConfig {
        control_period_s: 0.2,
        ..cfg
    };
    let r = run(&world, Pose2::new(1.0, 1.0, 0.0), far, &cfg, 0.0);
    assert_eq!(r.near_misses_dynamic, 9);
}

#[test]
fn a_bad_margin_is_rejected_by_name() {
    for m in [-0.01, f64::NAN, f64::INFINITY] {
        let cfg = SimConfig {
            clearance_margin_m: m,
            ..SimConfig::default()
        };
        let e = cfg.validate().unwrap_err().to_string();
        assert!(e.contains("clearance_margin_m"), "{e}");
    }
}
