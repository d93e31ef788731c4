//! The simulation loop: outcomes at the right times, swept collision checks that nothing can
//! tunnel through, command limits, bounded recording, determinism, config validation.

use std::time::{Duration, Instant};

use proptest::prelude::*;
use safenav::{
    Cell, CellState, ClearanceMap, CollisionWith, ControlCommand, Controller, MovingObstacle,
    ObstacleShape, OccupancyGrid, Point2, Pose2, RandomObstacleParams, RobotState, Sensed,
    SimConfig, SimError, SimOutcome, SimResult, StepInfo, World, random_moving_obstacles, simulate,
    wrap_angle,
};

const RES: f64 = 0.2;

fn open_map(w: usize, h: usize) -> OccupancyGrid {
    OccupancyGrid::new(w, h, RES, Point2::default()).unwrap()
}

/// A map with the whole column `x` blocked.
fn wall_map(w: usize, h: usize, x: usize) -> OccupancyGrid {
    let mut g = open_map(w, h);
    for y in 0..h {
        g.set(Cell::new(x, y), CellState::Occupied).unwrap();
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

/// Turns toward the goal and drives, reporting a predicted trajectory, a mode label, a local
/// goal index and its wall-clock compute time.
struct GoToGoal {
    goal: Point2,
    v_max: f64,
    w_max: f64,
    calls: usize,
}

impl GoToGoal {
    fn new(goal: Point2) -> Self {
        Self {
            goal,
            v_max: 0.5,
            w_max: 0.3,
            calls: 0,
        }
    }
}

impl Controller for GoToGoal {
    fn control(&mut self, state: &RobotState, sensed: &Sensed<'_>, _dt_s: f64) -> ControlCommand {
        let started = Instant::now();
        self.calls += 1;
        let p = state.pose;
        let bearing = (self.goal.y - p.y).atan2(self.goal.x - p.x);
        let e = wrap_angle(bearing - p.yaw);
        let w = (2.0 * e).clamp(-self.w_max, self.w_max);
        let v = self.v_max * e.cos().max(0.0).powi(8);
        let mut predicted = Vec::new();
        let mut q = p;
        for _ in 0..10 {
            q = Pose2::new(
                q.x + v * 0.1 * q.yaw.cos(),
                q.y + v * 0.1 * q.yaw.sin(),
                q.yaw + w * 0.1,
            );
            predicted.push(q);
        }
        let near = sensed
            .moving
            .iter()
            .any(|o| o.shape.distance_to_point_m(o.position, p.position()) < 0.5);
        ControlCommand {
            v_m_s: v,
            omega_rad_s: w,
            info: StepInfo {
                local_goal_index: Some(self.calls / 10),
                weight_mode: Some(
                    if near {
                        "obstacle-first"
                    } else {
                        "heading-first"
                    }
                    .into(),
                ),
                compute_time: started.elapsed(),
                predicted,
                note: self
                    .calls
                    .is_multiple_of(5)
                    .then(|| format!("call {}", self.calls)),
                ..StepInfo::default()
            },
        }
    }
}

fn config() -> SimConfig {
    SimConfig {
        robot_radius_m: 0.1,
        stuck_after_s: f64::INFINITY,
        ..SimConfig::default()
    }
}

fn run(
    world: &World,
    start: Pose2,
    goal: Point2,
    config: &SimConfig,
    c: &mut dyn Controller,
) -> SimResult {
    simulate(world, world.truth(), start, goal, config, c).unwrap()
}

fn collision(r: &SimResult) -> (f64, CollisionWith) {
    match r.outcome {
        SimOutcome::Collision { t_s, with } => (t_s, with),
        other => panic!("expected a collision, got {other:?}"),
    }
}

#[test]
fn straight_into_a_wall_collides_at_the_right_time() {
    // Wall at x in [3.0, 3.2]; the robot's disc (r = 0.1) touches it when its centre is at
    // x = 2.9: 1.9 m at 0.5 m/s = 3.8 s.
    let world = World::new(wall_map(20, 20, 15), vec![]).unwrap();
    let r = run(
        &world,
        Pose2::new(1.0, 2.1, 0.0),
        Point2::new(3.6, 2.1),
        &config(),
        &mut Constant { v: 0.5, w: 0.0 },
    );
    let (t, with) = collision(&r);
    assert!((t - 3.8).abs() < 1e-6, "contact at {t}");
    assert!((t - 3.8).abs() <= 0.1);
    assert_eq!(
        with,
        CollisionWith::Static {
            cell: Cell::new(15, 10)
        }
    );
    assert_eq!(r.travel_time_s, t);
    assert!((r.path_length_m - 1.9).abs() < 1e-6);
    // The run stops at contact: DNO of the driven path is the radius.
    assert!((r.min_static_clearance_m - 0.1).abs() < 1e-6);
    let last = r.trace.last().unwrap();
    assert_eq!(last.t_s, t);
    assert!((last.pose.x - 2.9).abs() < 1e-6);
    assert_eq!(r.trace.len(), r.obstacle_positions.len());
    assert!(
        r.invariant_violations.is_empty(),
        "{:?}",
        r.invariant_violations
    );
}

#[test]
fn a_thin_wall_cannot_be_tunnelled_through_in_one_big_step() {
    // One-cell wall at x in [2.0, 2.2]; 1 m steps from x = 0.5: the step ends at 1.5 and 2.5,
    // both clear of the wall, but the swept step crosses it (contact at x = 1.9, t = 1.4 s).
    let world = World::new(wall_map(20, 20, 10), vec![]).unwrap();
    let cfg = SimConfig {
        dt_s: 1.0,
        control_period_s: 1.0,
        ..config()
    };
    let cl = world.truth_clearance();
    assert!(cl.point_clearance_m(Point2::new(1.5, 2.1)) > 0.1);
    assert!(cl.point_clearance_m(Point2::new(2.5, 2.1)) > 0.1);
    let r = run(
        &world,
        Pose2::new(0.5, 2.1, 0.0),
        Point2::new(3.5, 2.1),
        &cfg,
        &mut Constant { v: 1.0, w: 0.0 },
    );
    let (t, with) = collision(&r);
    assert!((t - 1.4).abs() < 1e-6, "contact at {t}");
    assert_eq!(
        with,
        CollisionWith::Static {
            cell: Cell::new(10, 10)
        }
    );
    assert!(r.invariant_violations.is_empty());
}

#[test]
fn driving_off_the_map_is_a_collision_with_the_outside() {
    let world = World::new(open_map(20, 20), vec![]).unwrap();
    let r = run(
        &world,
        Pose2::new(1.0, 2.1, std::f64::consts::PI),
        Point2::new(3.0, 2.1),
        &config(),
        &mut Constant { v: 0.5, w: 0.0 },
    );
    let (t, with) = collision(&r);
    assert_eq!(with, CollisionWith::OutsideMap);
    assert!((t - 1.8).abs() < 1e-6, "{t}"); // 0.9 m to x = 0.1
}

/// A cell-sized square crossing the robot's lane at x = 2.5, going up; `phase_m` decides when.
fn crossing_square(phase_m: f64) -> MovingObstacle {
    MovingObstacle::new(
        ObstacleShape::cell_square(RES),
        Point2::new(2.5, 0.5),
        Point2::new(2.5, 3.7),
        0.5,
        phase_m,
    )
    .unwrap()
}

#[test]
fn a_moving_square_crossing_the_way_is_hit() {
    // Robot centre x(t) = 0.5 + 0.5 t on y = 2.1; with phase -0.2 m the square's centre is at
    // y = 0.3 + 0.5 t (after its bounce at t = 0.4 s), i.e. in the lane from t = 3.4 s; the
    // disc reaches the square's left side x = 2.4 at t = 3.6 s.
    let world = World::new(open_map(20, 20), vec![crossing_square(-0.2)]).unwrap();
    let r = run(
        &world,
        Pose2::new(0.5, 2.1, 0.0),
        Point2::new(3.5, 2.1),
        &config(),
        &mut Constant { v: 0.5, w: 0.0 },
    );
    let (t, with) = collision(&r);
    assert_eq!(with, CollisionWith::Moving { index: 0 });
    assert!((t - 3.6).abs() < 1e-6, "contact at {t}");
    assert!((r.min_dynamic_distance_m.unwrap() - 0.1).abs() < 1e-6);
    // The recorded obstacle positions follow the closed form.
    let o = &world.moving()[0];
    for (row, pos) in r.trace.iter().zip(&r.obstacle_positions) {
        assert_eq!(pos, &vec![o.position_at(row.t_s)]);
    }

    // Two metres further along its path, the square has passed long before: the run succeeds.
    let world = World::new(open_map(20, 20), vec![crossing_square(1.8)]).unwrap();
    let r = run(
        &world,
        Pose2::new(0.5, 2.1, 0.0),
        Point2::new(3.5, 2.1),
        &config(),
        &mut Constant { v: 0.5, w: 0.0 },
    );
    match r.outcome {
        SimOutcome::Reached { t_s } => assert!((t_s - 5.8).abs() < 1e-9, "{t_s}"),
        other => panic!("expected Reached, got {other:?}"),
    }
    assert!(r.min_dynamic_distance_m.unwrap() > 0.1);
}

#[test]
fn a_fast_obstacle_cannot_be_tunnelled_through_in_one_big_step() {
    // 2 s steps: the robot goes from x = 0.5 to 2.5 in one step while a square crosses its lane
    // at x = 1.5 from y = 3.6 down to 0.4; they meet mid-step, far from both step ends.
    let o = MovingObstacle::new(
        ObstacleShape::cell_square(RES),
        Point2::new(1.5, 3.6),
        Point2::new(1.5, 0.4),
        1.6,
        0.0,
    )
    .unwrap();
    let robot = |t: f64| Point2::new(0.5 + t, 2.1);
    for t in [0.0, 2.0] {
        assert!(o.shape.distance_to_point_m(o.position_at(t), robot(t)) > 1.0);
    }
    let world = World::new(open_map(20, 20), vec![o]).unwrap();
    let cfg = SimConfig {
        dt_s: 2.0,
        control_period_s: 2.0,
        ..config()
    };
    let r = run(
        &world,
        Pose2::new(0.5, 2.1, 0.0),
        Point2::new(3.5, 2.1),
        &cfg,
        &mut Constant { v: 1.0, w: 0.0 },
    );
    let (t, with) = collision(&r);
    assert_eq!(with, CollisionWith::Moving { index: 0 });
    let first = brute_force_first_contact(&o, robot, 0.1, 2.0, 1e-5).unwrap();
    assert!((t - first).abs() < 2e-5, "sim {t}, brute force {first}");
}

/// First sampled time at which the robot's centre is nearer than `radius` to the obstacle.
fn brute_force_first_contact(
    o: &MovingObstacle,
    robot: impl Fn(f64) -> Point2,
    radius: f64,
    t_max: f64,
    h: f64,
) -> Option<f64> {
    let n = (t_max / h).ceil() as usize;
    (0..=n)
        .map(|i| i as f64 * h)
        .find(|&t| o.shape.distance_to_point_m(o.position_at(t), robot(t)) < radius)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, .. ProptestConfig::default() })]

    /// The exact swept test against random bouncing obstacles and big steps agrees with fine
    /// brute-force sampling of the same motions. Each obstacle's segment is centred near the
    /// robot's line, so about half of the cases collide.
    #[test]
    fn swept_moving_check_agrees_with_brute_force(
        y0 in 2.5f64..3.5,
        heading in -0.3f64..0.3,
        v in 0.3f64..1.0,
        dt_index in 0usize..4,
        t_cross in 0.5f64..3.5,
        offset in -0.4f64..0.4,
        angle in 0.0f64..std::f64::consts::PI,
        half_len in 0.1f64..1.0,
        speed in 0.0f64..3.0,
        phase in -3.0f64..3.0,
        size in 0.05f64..0.2,
        disc in any::<bool>(),
    ) {
        let robot = |t: f64| Point2::new(0.6 + v * t * heading.cos(), y0 + v * t * heading.sin());
        let c = robot(t_cross);
        let c = Point2::new(c.x - offset * heading.sin(), c.y + offset * heading.cos());
        let (dx, dy) = (half_len * angle.cos(), half_len * angle.sin());
        let from = Point2::new(c.x - dx, c.y - dy);
        let to = Point2::new(c.x + dx, c.y + dy);
        let shape = if disc {
            ObstacleShape::Disc { radius_m: size }
        } else {
            ObstacleShape::Square { half_side_m: size }
        };
        let o = MovingObstacle::new(shape, from, to, speed, phase).unwrap();
        let start = Pose2::new(0.6, y0, heading);
        // Skip cases that start in contact (reported at t = 0, trivially).
        prop_assume!(o.shape.distance_to_point_m(o.position_at(0.0), start.position()) > 0.11);
        let dt = [0.1, 0.5, 1.0, 2.0][dt_index];
        let t_max = 4.0;
        let world = World::new(open_map(30, 30), vec![o]).unwrap();
        let cfg = SimConfig {
            dt_s: dt,
            control_period_s: dt,
            max_time_s: t_max,
            goal_tolerance_m: 1e-3,
            ..config()
        };
        let r = run(&world, start, Point2::new(5.9, 0.1), &cfg, &mut Constant { v, w: 0.0 });
        let h = 1e-4;
        // Sampled with a small margin so that grazing contacts do not make the test flaky.
        let strict = brute_force_first_contact(&o, robot, 0.1 - 1e-6, t_max, h);
        match r.outcome {
            SimOutcome::Collision { t_s, with } => {
                prop_assert_eq!(with, CollisionWith::Moving { index: 0 });
                let d = o.shape.distance_to_point_m(o.position_at(t_s), robot(t_s));
                prop_assert!(d <= 0.1 + 1e-6, "contact at {} but distance {}", t_s, d);
                if let Some(first) = strict {
                    prop_assert!(t_s <= first + 1e-9, "sim {} later than brute force {}", t_s, first);
                }
                // Nothing sampled before the contact was in contact.
                let loose = brute_force_first_contact(&o, robot, 0.1 - 1e-6, t_s, h);
                prop_assert!(loose.is_none_or(|f| f >= t_s - h));
            }
            SimOutcome::Timeout { .. } => {
                prop_assert!(strict.is_none(), "missed a contact at {:?}", strict);
            }
            other => prop_assert!(false, "unexpected outcome {:?}", other),
        }
    }
}

#[test]
fn reaching_the_goal_reports_the_travel_time() {
    // From x = 0.5 to the goal at 3.0 with a 0.1 m tolerance: 2.4 m at 0.5 m/s = 4.8 s.
    let world = World::new(open_map(20, 20), vec![]).unwrap();
    let r = run(
        &world,
        Pose2::new(0.5, 2.1, 0.0),
        Point2::new(3.0, 2.1),
        &config(),
        &mut Constant { v: 0.5, w: 0.0 },
    );
    assert_eq!(
        r.outcome,
        SimOutcome::Reached {
            t_s: r.travel_time_s
        }
    );
    assert!((r.travel_time_s - 4.8).abs() < 1e-9, "{}", r.travel_time_s);
    assert!((r.path_length_m - 2.4).abs() < 1e-9);
    let last = r.trace.last().unwrap();
    assert!(last.pose.position().distance(Point2::new(3.0, 2.1)) <= 0.1);
    // DNO of the driven path, exactly as the clearance map computes it on the trace.
    let pts: Vec<Point2> = r.trace.iter().map(|row| row.pose.position()).collect();
    let dno = ClearanceMap::new(world.truth()).polyline_clearance_m(&pts);
    assert!((r.min_static_clearance_m - dno).abs() < 1e-12);
    assert!(r.min_dynamic_distance_m.is_none());
    assert!(
        r.trace
            .iter()
            .all(|row| row.min_dynamic_distance_m.is_none())
    );
}

#[test]
fn passing_just_outside_the_goal_circle_is_not_reaching_it() {
    let world = World::new(open_map(20, 20), vec![]).unwrap();
    let cfg = SimConfig {
        max_time_s: 7.0,
        ..config()
    };
    // The lane passes 0.1 + 1e-9 m from the goal; the tolerance is 0.1 m.
    let r = run(
        &world,
        Pose2::new(0.5, 2.1, 0.0),
        Point2::new(2.0, 2.2 + 1e-9),
        &cfg,
        &mut Constant { v: 0.5, w: 0.0 },
    );
    assert!(!r.outcome.is_reached(), "{:?}", r.outcome);
}

#[test]
fn a_turning_robot_reaches_a_goal_behind_it() {
    let world = World::new(open_map(30, 30), vec![]).unwrap();
    let goal = Point2::new(1.0, 3.0);
    let r = run(
        &world,
        Pose2::new(3.0, 1.0, 0.0),
        goal,
        &config(),
        &mut GoToGoal::new(goal),
    );
    assert!(r.outcome.is_reached(), "{:?}", r.outcome);
    let last = r.trace.last().unwrap();
    assert!(last.pose.position().distance(goal) <= 0.1);
    assert!(
        r.trace
            .iter()
            .all(|row| row.pose.yaw.abs() <= std::f64::consts::PI)
    );
    assert_eq!(r.compute.cycles, r.compute_times.len());
    assert!(r.compute.p50 <= r.compute.p99 && r.compute.p99 <= r.compute.max);
    assert_eq!(r.compute.total, r.compute_times.iter().sum::<Duration>());
    assert!(r.trace.iter().any(|row| row.weight_mode.is_some()));
    assert!(
        r.invariant_violations.is_empty(),
        "{:?}",
        r.invariant_violations
    );
}

#[test]
fn standing_still_is_stuck_after_stuck_after_s() {
    let world = World::new(open_map(20, 20), vec![]).unwrap();
    let cfg = SimConfig {
        stuck_after_s: 2.0,
        ..config()
    };
    let r = run(
        &world,
        Pose2::new(0.5, 2.1, 0.0),
        Point2::new(3.0, 2.1),
        &cfg,
        &mut Constant { v: 0.0, w: 0.0 },
    );
    assert_eq!(r.outcome, SimOutcome::Stuck { t_s: 2.0 });
    // Rotating in place is no progress either.
    let r = run(
        &world,
        Pose2::new(0.5, 2.1, 0.0),
        Point2::new(3.0, 2.1),
        &cfg,
        &mut Constant { v: 0.0, w: 0.3 },
    );
    assert_eq!(r.outcome, SimOutcome::Stuck { t_s: 2.0 });
    // Nor is creeping by less than stuck_progress_m (0.05 m) in 2 s.
    let r = run(
        &world,
        Pose2::new(0.5, 2.1, 0.0),
        Point2::new(3.0, 2.1),
        &cfg,
        &mut Constant { v: 0.02, w: 0.0 },
    );
    assert!(
        matches!(r.outcome, SimOutcome::Stuck { .. }),
        "{:?}",
        r.outcome
    );
}

#[test]
fn driving_away_from_the_goal_is_not_stuck() {
    // A safe global path may lead away from the goal for a while: moving is progress.
    let world = World::new(open_map(20, 20), vec![]).unwrap();
    let cfg = SimConfig {
        stuck_after_s: 2.0,
        max_time_s: 6.0,
        ..config()
    };
    let r = run(
        &world,
        Pose2::new(3.5, 2.1, 0.0),
        Point2::new(0.5, 2.1),
        &cfg,
        &mut Constant { v: 0.05, w: 0.0 },
    );
    assert!(
        matches!(r.outcome, SimOutcome::Timeout { .. }),
        "{:?}",
        r.outcome
    );
}

#[test]
fn max_time_gives_timeout() {
    let world = World::new(open_map(20, 20), vec![]).unwrap();
    let cfg = SimConfig {
        max_time_s: 3.0,
        stuck_after_s: 10.0,
        ..config()
    };
    let r = run(
        &world,
        Pose2::new(0.5, 2.1, 0.0),
        Point2::new(3.5, 2.1),
        &cfg,
        &mut Constant { v: 0.1, w: 0.0 },
    );
    match r.outcome {
        SimOutcome::Timeout { t_s } => assert!((t_s - 3.0).abs() < 1e-12, "{t_s}"),
        other => panic!("expected Timeout, got {other:?}"),
    }
    // One row per step plus the final state.
    assert_eq!(r.trace.len(), 31);
    assert!((r.trace.last().unwrap().pose.x - 0.8).abs() < 1e-9);
}

#[test]
fn start_states() {
    let world = World::new(wall_map(20, 20, 5), vec![crossing_square(0.0)]).unwrap();
    let cfg = config();
    let mut c = Constant { v: 0.5, w: 0.0 };
    // Start overlapping the wall (x in [1.0, 1.2]).
    let r = run(
        &world,
        Pose2::new(0.95, 2.1, 0.0),
        Point2::new(3.0, 2.1),
        &cfg,
        &mut c,
    );
    assert_eq!(
        r.outcome,
        SimOutcome::Collision {
            t_s: 0.0,
            with: CollisionWith::Static {
                cell: Cell::new(5, 10)
            }
        }
    );
    // Start on the moving square (at (2.5, 0.5) at t = 0).
    let r = run(
        &world,
        Pose2::new(2.5, 0.6, 0.0),
        Point2::new(3.0, 2.1),
        &cfg,
        &mut c,
    );
    assert_eq!(
        r.outcome,
        SimOutcome::Collision {
            t_s: 0.0,
            with: CollisionWith::Moving { index: 0 }
        }
    );
    // Start outside the map.
    let r = run(
        &world,
        Pose2::new(-1.0, 2.1, 0.0),
        Point2::new(3.0, 2.1),
        &cfg,
        &mut c,
    );
    assert_eq!(
        r.outcome,
        SimOutcome::Collision {
            t_s: 0.0,
            with: CollisionWith::OutsideMap
        }
    );
    // Start at the goal.
    let r = run(
        &world,
        Pose2::new(3.3, 2.1, 0.0),
        Point2::new(3.35, 2.1),
        &cfg,
        &mut c,
    );
    assert_eq!(r.outcome, SimOutcome::Reached { t_s: 0.0 });
    assert_eq!(r.trace.len(), 1);
}

#[test]
fn commands_beyond_the_limits_are_clamped_and_recorded() {
    let world = World::new(open_map(20, 20), vec![]).unwrap();
    let cfg = SimConfig {
        max_time_s: 1.0,
        ..config()
    };
    let r = run(
        &world,
        Pose2::new(0.5, 2.1, 0.0),
        Point2::new(3.5, 2.1),
        &cfg,
        &mut Constant { v: 5.0, w: -2.0 },
    );
    assert_eq!(r.invariant_violation_count, 20); // v and ω at each of 10 calls
    assert!(r.invariant_violations[0].contains("v_m_s"));
    assert!(r.invariant_violations[1].contains("omega_rad_s"));
    for row in &r.trace {
        assert_eq!(row.v_m_s, cfg.max_speed_m_s);
        assert_eq!(row.omega_rad_s, -cfg.max_omega_rad_s);
    }
    // Non-finite commands become 0 and are recorded.
    let r = run(
        &world,
        Pose2::new(0.5, 2.1, 0.0),
        Point2::new(3.5, 2.1),
        &cfg,
        &mut Constant {
            v: f64::NAN,
            w: f64::INFINITY,
        },
    );
    assert_eq!(r.invariant_violation_count, 20);
    assert!(
        r.trace
            .iter()
            .all(|row| row.v_m_s == 0.0 && row.omega_rad_s == 0.0)
    );
    assert!(r.trace.iter().all(|row| row.pose.x == 0.5));
    // Exactly at the limit (or a rounding error past it) is fine.
    let r = run(
        &world,
        Pose2::new(0.5, 2.1, 0.0),
        Point2::new(3.5, 2.1),
        &cfg,
        &mut Constant {
            v: 100.0 * 0.01,
            w: 0.0,
        },
    );
    assert_eq!(r.invariant_violation_count, 0);
}

/// Counts its calls; commands a different speed each call.
struct Counting {
    calls: Vec<f64>,
    pose_len: usize,
}

impl Controller for Counting {
    fn control(&mut self, _: &RobotState, sensed: &Sensed<'_>, _dt_s: f64) -> ControlCommand {
        let t_s = sensed.t_s;
        self.calls.push(t_s);
        let mut c = ControlCommand::new(0.1 * (self.calls.len() % 3) as f64, 0.0);
        c.info.predicted = vec![Pose2::default(); self.pose_len];
        c
    }
}

#[test]
fn control_period_holds_commands_between_calls() {
    let world = World::new(open_map(20, 20), vec![]).unwrap();
    let cfg = SimConfig {
        control_period_s: 0.3,
        max_time_s: 1.5,
        ..config()
    };
    let mut c = Counting {
        calls: vec![],
        pose_len: 0,
    };
    let r = run(
        &world,
        Pose2::new(0.5, 2.1, 0.0),
        Point2::new(3.5, 2.1),
        &cfg,
        &mut c,
    );
    assert_eq!(c.calls.len(), 5);
    for (i, t) in c.calls.iter().enumerate() {
        assert!((t - 0.3 * i as f64).abs() < 1e-12);
    }
    for row in &r.trace[..15] {
        let call = ((row.t_s / 0.3) + 1e-9).floor() as usize + 1;
        assert_eq!(row.v_m_s, 0.1 * (call % 3) as f64, "at {}", row.t_s);
    }
    let bad = SimConfig {
        control_period_s: 0.25,
        ..config()
    };
    assert!(matches!(
        bad.validate(),
        Err(SimError::InvalidParameter {
            name: "control_period_s",
            ..
        })
    ));
}

#[test]
fn predicted_trajectories_stay_within_their_memory_bound() {
    let world = World::new(open_map(20, 20), vec![]).unwrap();
    let cfg = SimConfig {
        max_time_s: 10.0,
        max_recorded_predicted_poses: 300,
        ..config()
    };
    let mut c = Counting {
        calls: vec![],
        pose_len: 30,
    };
    let r = run(
        &world,
        Pose2::new(0.5, 2.1, 0.0),
        Point2::new(3.5, 2.1),
        &cfg,
        &mut c,
    );
    assert_eq!(c.calls.len(), 100);
    let poses: usize = r.predicted.iter().map(|p| p.poses.len()).sum();
    assert!(poses <= 300, "{poses}");
    assert!(r.predicted_stride.is_power_of_two() && r.predicted_stride > 1);
    assert!(r.predicted.len() >= 300 / 30 / 2);
    for p in &r.predicted {
        assert_eq!(p.control_index % r.predicted_stride, 0);
        assert!((p.t_s - 0.1 * p.control_index as f64).abs() < 1e-9);
    }
    // Spread over the whole run, not only its start.
    assert!(r.predicted.last().unwrap().control_index >= 100 - 2 * r.predicted_stride);

    // Short runs keep them all.
    let cfg = SimConfig {
        max_time_s: 1.0,
        ..config()
    };
    let r = run(
        &world,
        Pose2::new(0.5, 2.1, 0.0),
        Point2::new(3.5, 2.1),
        &cfg,
        &mut c,
    );
    assert_eq!(r.predicted.len(), 10);
    assert_eq!(r.predicted_stride, 1);
}

#[test]
fn same_seed_same_run() {
    let mut map = open_map(30, 20);
    for y in 0..8 {
        map.set(Cell::new(14, y), CellState::Occupied).unwrap();
    }
    let (start, goal) = (Pose2::new(0.7, 3.1, 0.0), Point2::new(5.3, 0.9));
    let path = [start.position(), Point2::new(2.9, 2.0), goal];
    let make = |seed| {
        let obstacles =
            random_moving_obstacles(3, seed, &map, &path, &RandomObstacleParams::default())
                .unwrap();
        World::new(map.clone(), obstacles).unwrap()
    };
    let go = |world: &World| {
        let cfg = SimConfig {
            max_time_s: 40.0,
            ..config()
        };
        run(world, start, goal, &cfg, &mut GoToGoal::new(goal))
    };
    let w7 = make(7);
    let (a, b) = (go(&w7), go(&w7));
    let w7_again = make(7);
    let c = go(&w7_again);
    for other in [&b, &c] {
        // Every field, except the wall-clock compute times.
        assert_eq!(a.outcome, other.outcome);
        assert_eq!(a.trace, other.trace);
        assert_eq!(a.obstacle_positions, other.obstacle_positions);
        assert_eq!(a.predicted, other.predicted);
        assert_eq!(a.predicted_stride, other.predicted_stride);
        assert_eq!(a.notes, other.notes);
        assert_eq!(a.path_length_m.to_bits(), other.path_length_m.to_bits());
        assert_eq!(
            a.min_static_clearance_m.to_bits(),
            other.min_static_clearance_m.to_bits()
        );
        assert_eq!(a.min_dynamic_distance_m, other.min_dynamic_distance_m);
        assert_eq!(a.travel_time_s.to_bits(), other.travel_time_s.to_bits());
        assert_eq!(a.discovered_cells, other.discovered_cells);
        assert_eq!(a.compute_times.len(), other.compute_times.len());
        assert_eq!(a.invariant_violations, other.invariant_violations);
    }
    assert!(a.trace.len() > 10);
    assert!(!a.notes.is_empty());
    // Another seed moves other obstacles: another run.
    let w8 = make(8);
    assert_ne!(w7.moving(), w8.moving());
    let d = go(&w8);
    assert_ne!(a.obstacle_positions, d.obstacle_positions);
}

#[test]
fn bad_inputs_are_typed_errors_naming_the_field() {
    let name = |cfg: SimConfig| match cfg.validate() {
        Err(SimError::InvalidParameter { name, .. }) => name,
        other => panic!("expected InvalidParameter, got {other:?}"),
    };
    let d = SimConfig::default();
    assert!(d.validate().is_ok());
    assert_eq!(
        name(SimConfig {
            dt_s: f64::NAN,
            ..d.clone()
        }),
        "dt_s"
    );
    assert_eq!(
        name(SimConfig {
            dt_s: 0.0,
            ..d.clone()
        }),
        "dt_s"
    );
    assert_eq!(
        name(SimConfig {
            control_period_s: 0.05,
            ..d.clone()
        }),
        "control_period_s"
    );
    assert_eq!(
        name(SimConfig {
            max_time_s: -1.0,
            ..d.clone()
        }),
        "max_time_s"
    );
    assert_eq!(
        name(SimConfig {
            max_time_s: f64::INFINITY,
            ..d.clone()
        }),
        "max_time_s"
    );
    assert_eq!(
        name(SimConfig {
            sensor_range_m: -1.0,
            ..d.clone()
        }),
        "sensor_range_m"
    );
    assert_eq!(
        name(SimConfig {
            sensor_range_m: f64::NAN,
            ..d.clone()
        }),
        "sensor_range_m"
    );
    assert_eq!(
        name(SimConfig {
            robot_radius_m: 0.0,
            ..d.clone()
        }),
        "robot_radius_m"
    );
    assert_eq!(
        name(SimConfig {
            goal_tolerance_m: f64::NAN,
            ..d.clone()
        }),
        "goal_tolerance_m"
    );
    assert_eq!(
        name(SimConfig {
            stuck_after_s: 0.0,
            ..d.clone()
        }),
        "stuck_after_s"
    );
    assert_eq!(
        name(SimConfig {
            stuck_progress_m: -0.1,
            ..d.clone()
        }),
        "stuck_progress_m"
    );
    assert_eq!(
        name(SimConfig {
            max_speed_m_s: f64::INFINITY,
            ..d.clone()
        }),
        "max_speed_m_s"
    );
    assert_eq!(
        name(SimConfig {
            max_omega_rad_s: -1.0,
            ..d.clone()
        }),
        "max_omega_rad_s"
    );
    assert!(
        SimConfig {
            sensor_range_m: f64::INFINITY,
            ..d.clone()
        }
        .validate()
        .is_ok()
    );
    assert!(
        SimConfig {
            stuck_after_s: f64::INFINITY,
            ..d.clone()
        }
        .validate()
        .is_ok()
    );
    assert!(matches!(
        SimConfig {
            max_time_s: 1e9,
            ..d.clone()
        }
        .validate(),
        Err(SimError::TooManySteps { .. })
    ));

    // simulate refuses the same, and bad starts, goals and maps.
    let world = World::new(open_map(10, 10), vec![]).unwrap();
    let mut c = Constant { v: 0.0, w: 0.0 };
    let start = Pose2::new(1.0, 1.0, 0.0);
    let goal = Point2::new(1.5, 1.5);
    let bad_dt = SimConfig {
        dt_s: f64::NAN,
        ..d.clone()
    };
    let err = simulate(&world, world.truth(), start, goal, &bad_dt, &mut c).unwrap_err();
    assert!(matches!(
        err,
        SimError::InvalidParameter { name: "dt_s", .. }
    ));
    assert!(err.to_string().contains("dt_s"));
    let err = simulate(
        &world,
        world.truth(),
        Pose2::new(1.0, f64::NAN, 0.0),
        goal,
        &d,
        &mut c,
    )
    .unwrap_err();
    assert!(matches!(
        err,
        SimError::InvalidParameter { name: "start", .. }
    ));
    let err = simulate(
        &world,
        world.truth(),
        start,
        Point2::new(f64::INFINITY, 0.0),
        &d,
        &mut c,
    )
    .unwrap_err();
    assert!(matches!(
        err,
        SimError::InvalidParameter { name: "goal", .. }
    ));
    let other_map = open_map(11, 10);
    let err = simulate(&world, &other_map, start, goal, &d, &mut c).unwrap_err();
    assert!(matches!(err, SimError::MapMismatch { field: "width", .. }));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]

    /// The swept static check on random cluttered grids and big steps agrees with fine
    /// brute-force sampling of the exact point clearance, and names an obstacle in contact.
    #[test]
    fn swept_static_check_agrees_with_brute_force(
        blocked in proptest::collection::vec(proptest::bool::weighted(0.08), 30 * 30),
        sx in 1.0f64..5.0, sy in 1.0f64..5.0,
        heading in -std::f64::consts::PI..std::f64::consts::PI,
        v in 0.2f64..1.0,
        dt_index in 0usize..4,
    ) {
        let mut grid = open_map(30, 30);
        for (i, &b) in blocked.iter().enumerate() {
            if b {
                grid.set(grid.cell_at(i), CellState::Occupied).unwrap();
            }
        }
        let world = World::new(grid, vec![]).unwrap();
        let cl = world.truth_clearance();
        let start = Point2::new(sx, sy);
        prop_assume!(cl.point_clearance_m(start) > 0.11);
        let robot = |t: f64| Point2::new(sx + v * t * heading.cos(), sy + v * t * heading.sin());
        let dt = [0.1, 0.5, 1.0, 2.0][dt_index];
        let t_max = 6.0;
        let cfg = SimConfig {
            dt_s: dt,
            control_period_s: dt,
            max_time_s: t_max,
            goal_tolerance_m: 1e-3,
            ..config()
        };
        let r = run(
            &world,
            Pose2::new(sx, sy, heading),
            Point2::new(-5.0, -5.0),
            &cfg,
            &mut Constant { v, w: 0.0 },
        );
        let h = 1e-4;
        let first = |t_end: f64| {
            let n = (t_end / h).ceil() as usize;
            (0..=n).map(|i| i as f64 * h).find(|&t| cl.point_clearance_m(robot(t)) < 0.1 - 1e-6)
        };
        let strict = first(t_max);
        match r.outcome {
            SimOutcome::Collision { t_s, with } => {
                let p = robot(t_s);
                prop_assert!(cl.point_clearance_m(p) <= 0.1 + 1e-6);
                if let Some(f) = strict {
                    prop_assert!(t_s <= f + 1e-9, "sim {} later than brute force {}", t_s, f);
                }
                prop_assert!(first(t_s).is_none_or(|f| f >= t_s - h));
                match with {
                    CollisionWith::Static { cell } => {
                        prop_assert!(world.truth().is_blocked(cell));
                        prop_assert!(world.truth().cell_rect(cell).distance_to_point(p) <= 0.1 + 1e-6);
                    }
                    CollisionWith::OutsideMap => {
                        let b = world.truth().bounds();
                        let edge = (p.x - b.min.x).min(b.max.x - p.x).min(p.y - b.min.y).min(b.max.y - p.y);
                        prop_assert!(edge <= 0.1 + 1e-6);
                    }
                    CollisionWith::Moving { .. } => prop_assert!(false, "no moving obstacles"),
                }
            }
            SimOutcome::Timeout { .. } => prop_assert!(strict.is_none(), "missed a contact at {:?}", strict),
            other => prop_assert!(false, "unexpected outcome {:?}", other),
        }
        prop_assert!(r.invariant_violations.is_empty(), "{:?}", r.invariant_violations);
    }
}
