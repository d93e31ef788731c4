//! The navigator as a library user drives it: own control loops at several rates, typed errors,
//! new goals, map updates, and every preset through the one `Navigator`.

use safenav::prelude::*;
use safenav::{GlobalChoice, LocalChoice, PlanError, step};

/// 20 x 20 cells of 0.2 m with a wall across the middle and a 6-cell opening on the right.
fn walled() -> OccupancyGrid {
    let mut g = OccupancyGrid::new(20, 20, 0.2, Point2::new(0.0, 0.0)).unwrap();
    for x in 0..14 {
        g.set(Cell::new(x, 10), CellState::Occupied).unwrap();
    }
    g
}

fn params(algorithm: NavAlgorithm, profile: Profile) -> NavigatorParams {
    let mut p = NavigatorParams::preset(algorithm, profile);
    p.limits.radius_m = 0.05;
    p
}

fn sensed<'a>(t_s: f64, moving: &'a [TrackedObstacle]) -> Sensed<'a> {
    Sensed {
        t_s,
        new_static_cells: &[],
        moving,
        clear_within_m: None,
        free_segments: &[],
    }
}

/// Drives `nav` with a perfect robot at `dt` until it reports arrival (or `max_s` passes);
/// returns the commands in order with the state each was computed from.
fn drive(
    nav: &mut Navigator,
    start: Pose2,
    dt: f64,
    max_s: f64,
) -> (bool, Vec<(RobotState, ControlCommand)>) {
    let mut state = RobotState {
        pose: start,
        v_m_s: 0.0,
        omega_rad_s: 0.0,
    };
    let mut log = Vec::new();
    let steps = (max_s / dt).ceil() as usize;
    for k in 0..steps {
        let c = nav.step(&state, &sensed(k as f64 * dt, &[]), dt).unwrap();
        let arrived = c.info.status == NavStatus::Arrived;
        log.push((state, c.clone()));
        if arrived {
            return (true, log);
        }
        state = step(&state, c.v_m_s, c.omega_rad_s, dt);
    }
    (false, log)
}

#[test]
fn commands_respect_the_acceleration_limits_at_the_callers_rate() {
    let map = walled();
    let start = Pose2::new(0.5, 0.5, 0.0);
    let goal = Point2::new(0.7, 3.5);
    for hz in [5.0, 10.0, 20.0] {
        let dt = 1.0 / hz;
        for profile in Profile::ALL {
            let p = params(NavAlgorithm::Fusion, profile);
            let mut nav = Navigator::new(&map, start, goal, p).unwrap();
            let (_, log) = drive(&mut nav, start, dt, 60.0);
            assert!(log.len() > 10, "{hz} Hz {profile}: {} cycles", log.len());
            let l = p.limits;
            let tol = 1e-9;
            for (k, (s, c)) in log.iter().enumerate() {
                let dv = c.v_m_s - s.v_m_s;
                let dw = c.omega_rad_s - s.omega_rad_s;
                assert!(
                    dv <= l.linear_accel_m_s2 * dt + tol && -dv <= l.linear_decel_m_s2 * dt + tol,
                    "{hz} Hz {profile} cycle {k}: v {} -> {} (dt {dt})",
                    s.v_m_s,
                    c.v_m_s
                );
                assert!(
                    dw.abs() <= l.angular_accel_rad_s2 * dt + tol,
                    "{hz} Hz {profile} cycle {k}: w {} -> {} (dt {dt})",
                    s.omega_rad_s,
                    c.omega_rad_s
                );
            }
        }
    }
}

#[test]
fn every_preset_reaches_the_goal_through_the_opening() {
    let map = walled();
    let start = Pose2::new(0.5, 0.5, 0.0);
    let goal = Point2::new(0.7, 3.5);
    for algorithm in [
        NavAlgorithm::Fusion,
        NavAlgorithm::AstarDwa,
        NavAlgorithm::AcApf,
    ] {
        let mut p = params(algorithm, Profile::Safenav);
        if let GlobalChoice::AntColony(c) = &mut p.global {
            c.seed = 1;
        }
        let mut nav = Navigator::new(&map, start, goal, p).unwrap();
        assert_eq!(nav.waypoints().first(), Some(&start.position()));
        assert_eq!(nav.waypoints().last(), Some(&goal));
        let (arrived, log) = drive(&mut nav, start, 0.1, 120.0);
        assert!(
            arrived,
            "{}: not arrived after {} cycles",
            algorithm.name(),
            log.len()
        );
        let (last_state, _) = log.last().unwrap();
        assert!(last_state.pose.position().distance(goal) <= p.goal_tolerance_m);
    }
}

#[test]
fn a_global_planner_pairs_with_any_local_planner() {
    // Improved A* with the potential field: no new navigator type needed.
    let map = walled();
    let start = Pose2::new(0.5, 0.5, 0.0);
    let goal = Point2::new(0.7, 3.5);
    let mut p = params(NavAlgorithm::Fusion, Profile::Safenav);
    p.local = LocalChoice::Apf;
    p.adaptive_weights = false;
    let mut nav = Navigator::new(&map, start, goal, p).unwrap();
    assert!(nav.waypoints().len() > 2);
    let (_, log) = drive(&mut nav, start, 0.1, 5.0);
    assert_eq!(log[0].1.info.weight_mode.as_deref(), Some("apf"));
    assert!(log.iter().any(|(_, c)| c.v_m_s > 0.0));
}

#[test]
fn a_one_cell_plan_keeps_the_exact_start_and_goal() {
    let map = walled();
    let start = Pose2::new(0.52, 0.55, 0.0);
    let goal = Point2::new(0.58, 0.45);
    for algorithm in [
        NavAlgorithm::Fusion,
        NavAlgorithm::AstarDwa,
        NavAlgorithm::AcApf,
    ] {
        let nav = Navigator::new(&map, start, goal, params(algorithm, Profile::Safenav)).unwrap();
        assert_eq!(
            nav.waypoints(),
            &[start.position(), goal],
            "{}",
            algorithm.name()
        );
    }
}

#[test]
fn bad_input_is_a_typed_error_and_a_stop_never_a_silent_zero() {
    let map = walled();
    let start = Pose2::new(0.5, 0.5, 0.0);
    let mut nav = Navigator::new(
        &map,
        start,
        Point2::new(0.7, 3.5),
        params(NavAlgorithm::Fusion, Profile::Safenav),
    )
    .unwrap();
    let ok = RobotState {
        pose: start,
        v_m_s: 0.0,
        omega_rad_s: 0.0,
    };
    let err = |state: RobotState, dt: f64, moving: &[TrackedObstacle]| {
        let mut n = Navigator::new(&map, start, Point2::new(0.7, 3.5), *nav.params()).unwrap();
        n.step(&state, &sensed(0.0, moving), dt).unwrap_err()
    };
    let nan_pose = RobotState {
        pose: Pose2::new(f64::NAN, 0.5, 0.0),
        ..ok
    };
    assert!(
        matches!(err(nan_pose, 0.1, &[]), NavError::InvalidInput { name, .. } if name == "state.pose.x")
    );
    assert!(matches!(err(ok, 0.0, &[]), NavError::InvalidInput { name, .. } if name == "dt_s"));
    assert!(
        matches!(err(ok, f64::INFINITY, &[]), NavError::InvalidInput { name, .. } if name == "dt_s")
    );
    let outside = RobotState {
        pose: Pose2::new(-1.0, 0.5, 0.0),
        ..ok
    };
    assert!(matches!(
        err(outside, 0.1, &[]),
        NavError::OutsideMap { what: "pose", .. }
    ));
    let inside = RobotState {
        pose: Pose2::new(1.1, 2.1, 0.0),
        ..ok
    };
    assert!(matches!(
        err(inside, 0.1, &[]),
        NavError::InsideObstacle { what: "pose", .. }
    ));
    let walker = TrackedObstacle {
        id: 3,
        shape: ObstacleShape::Disc { radius_m: 0.1 },
        position: Point2::new(2.0, 1.0),
        velocity_m_s: Point2::new(f64::NAN, 0.0),
    };
    assert!(
        matches!(err(ok, 0.1, &[walker]), NavError::InvalidInput { name, .. } if name == "moving[0].velocity_m_s.x")
    );
    // Through the Controller seam the same error is a stop with a status and a note.
    let c = nav.control(&nan_pose, &sensed(0.0, &[]), 0.1);
    assert_eq!((c.v_m_s, c.omega_rad_s), (0.0, 0.0));
    assert_eq!(c.info.status, NavStatus::Stopped);
    assert!(
        c.info.note.as_deref().unwrap().contains("state.pose.x"),
        "{:?}",
        c.info.note
    );
}

#[test]
fn refusals_at_construction_are_errors_not_panics() {
    let grid = walled();
    let start = Pose2::new(0.5, 0.5, 0.0);
    let p = params(NavAlgorithm::AcApf, Profile::Safenav);
    assert!(matches!(
        Navigator::new(&grid, start, Point2::new(9.0, 1.0), p),
        Err(NavError::OutsideMap { what: "goal", .. })
    ));
    assert!(matches!(
        Navigator::new(&grid, start, Point2::new(1.1, 2.1), p),
        Err(NavError::Plan(PlanError::GoalBlocked { .. }))
    ));
    let mut closed = grid.clone();
    for x in 14..20 {
        closed.set(Cell::new(x, 10), CellState::Occupied).unwrap();
    }
    for algorithm in [NavAlgorithm::Fusion, NavAlgorithm::AcApf] {
        assert!(matches!(
            Navigator::new(
                &closed,
                start,
                Point2::new(0.7, 3.5),
                params(algorithm, Profile::Safenav)
            ),
            Err(NavError::NoGlobalPath { status: "no path" })
        ));
    }
    let mut bad = p;
    if let GlobalChoice::AntColony(c) = &mut bad.global {
        c.ants = 0;
    }
    assert!(matches!(
        Navigator::new(&grid, start, Point2::new(0.7, 3.5), bad),
        Err(NavError::Plan(PlanError::InvalidParameter {
            name: "ants",
            ..
        }))
    ));
    let mut bad = p;
    bad.apf.heading_gain = f64::NAN;
    assert!(matches!(
        Navigator::new(&grid, start, Point2::new(0.7, 3.5), bad),
        Err(NavError::Local(safenav::LocalError::InvalidParameter {
            name: "heading_gain",
            ..
        }))
    ));
    let mut bad = params(NavAlgorithm::Fusion, Profile::Safenav);
    bad.goal_tolerance_m = f64::NAN;
    assert!(matches!(
        Navigator::new(&grid, start, Point2::new(0.7, 3.5), bad),
        Err(NavError::InvalidParameter {
            name: "goal_tolerance_m",
            ..
        })
    ));
}

#[test]
fn a_new_goal_replans_and_a_failed_one_keeps_the_route() {
    let map = walled();
    let start = Pose2::new(0.5, 0.5, 0.0);
    let mut nav = Navigator::new(
        &map,
        start,
        Point2::new(0.7, 3.5),
        params(NavAlgorithm::Fusion, Profile::Safenav),
    )
    .unwrap();
    let before = nav.waypoints().to_vec();
    assert!(nav.set_goal(start, Point2::new(1.1, 2.1)).is_err());
    assert_eq!(nav.waypoints(), &before[..]);
    nav.set_goal(start, Point2::new(3.5, 0.5)).unwrap();
    assert_eq!(nav.goal(), Point2::new(3.5, 0.5));
    assert_eq!(nav.waypoints().last(), Some(&Point2::new(3.5, 0.5)));
    let (arrived, _) = drive(&mut nav, start, 0.1, 60.0);
    assert!(arrived);
}

#[test]
fn learned_cells_update_the_clearance_and_a_new_map_replans() {
    let map = walled();
    let start = Pose2::new(0.5, 0.5, 0.0);
    let goal = Point2::new(0.7, 3.5);
    let mut nav = Navigator::new(
        &map,
        start,
        goal,
        params(NavAlgorithm::Fusion, Profile::Safenav),
    )
    .unwrap();
    let p = Point2::new(3.1, 0.5);
    let before = nav.clearance().point_clearance_m(p);
    nav.add_obstacle_cells(&[Cell::new(16, 2), Cell::new(16, 2), Cell::new(99, 99)]);
    assert_eq!(
        nav.known_map().state(Cell::new(16, 2)),
        Some(CellState::Occupied)
    );
    let after = nav.clearance().point_clearance_m(p);
    assert!(after < before, "{before} -> {after}");
    assert_eq!(
        after,
        ClearanceMap::new(nav.known_map()).point_clearance_m(p)
    );
    // A new map closes the opening on the right and opens one on the left.
    let mut other = OccupancyGrid::new(20, 20, 0.2, Point2::new(0.0, 0.0)).unwrap();
    for x in 6..20 {
        other.set(Cell::new(x, 10), CellState::Occupied).unwrap();
    }
    nav.update_map(&other, start).unwrap();
    assert!(
        nav.waypoints().iter().all(|w| w.x < 1.4),
        "{:?}",
        nav.waypoints()
    );
}

#[test]
fn extreme_but_finite_inputs_never_panic_and_never_give_nan() {
    let map = walled();
    let start = Pose2::new(0.5, 0.5, 0.0);
    let goal = Point2::new(0.7, 3.5);
    let huge = TrackedObstacle {
        id: usize::MAX,
        shape: ObstacleShape::Disc { radius_m: 0.1 },
        position: Point2::new(1e300, -1e300),
        velocity_m_s: Point2::new(1e300, 1e300),
    };
    let near = TrackedObstacle {
        id: 1,
        shape: ObstacleShape::Disc { radius_m: 0.1 },
        position: Point2::new(0.8, 0.5),
        velocity_m_s: Point2::new(-1e6, 0.0),
    };
    for algorithm in [
        NavAlgorithm::Fusion,
        NavAlgorithm::AstarDwa,
        NavAlgorithm::Dwa,
        NavAlgorithm::AcApf,
    ] {
        for profile in Profile::ALL {
            let mut nav = Navigator::new(&map, start, goal, params(algorithm, profile)).unwrap();
            for (dt, v, w, t) in [
                (1e300, 0.0, 0.0, 0.0),
                (1e-300, 0.0, 0.0, 1e-300),
                (0.1, 1e300, -1e300, 1e300),
                (0.1, 0.3, 0.2, f64::MAX),
            ] {
                let state = RobotState {
                    pose: start,
                    v_m_s: v,
                    omega_rad_s: w,
                };
                for moving in [&[huge][..], &[near][..], &[huge, near][..]] {
                    let s = Sensed {
                        t_s: t,
                        new_static_cells: &[Cell::new(usize::MAX, 0), Cell::new(3, 3)],
                        moving,
                        clear_within_m: Some(2.0),
                        free_segments: &[(Point2::new(0.0, 0.0), Point2::new(1.0, 1.0))],
                    };
                    let c = nav.control(&state, &s, dt);
                    assert!(
                        c.v_m_s.is_finite() && c.omega_rad_s.is_finite(),
                        "{} {profile} dt {dt} v {v}: {c:?}",
                        algorithm.name()
                    );
                }
            }
        }
    }
}
