//! The recovery behaviours and unknown space, end to end: a navigator driven by the simulator
//! into a dead end it could not know of tries every recovery and then says it is stuck (and the
//! soak's audit agrees); the paper profile has neither; unknown space is planned through as free
//! but costed, and cleared by what the sensor sees.

use safenav::testing::audit_stuck;
use safenav::{
    Cell, CellState, NavAlgorithm, NavStatus, Navigator, NavigatorParams, OccupancyGrid, Point2,
    Pose2, Profile, RobotState, Sensed, SimConfig, SimOutcome, UnknownSpace, World, simulate,
};

/// A 4 m x 1.2 m corridor of 0.1 m cells with walls on its long sides.
fn corridor() -> OccupancyGrid {
    let mut g = OccupancyGrid::new(40, 12, 0.1, Point2::new(0.0, 0.0)).unwrap();
    for x in 0..40 {
        g.set(Cell::new(x, 0), CellState::Occupied).unwrap();
        g.set(Cell::new(x, 11), CellState::Occupied).unwrap();
    }
    g
}

fn config_for(params: &NavigatorParams) -> SimConfig {
    SimConfig {
        robot_radius_m: params.limits.radius_m,
        max_speed_m_s: params.limits.max_speed_m_s,
        max_omega_rad_s: params.limits.max_angular_speed_rad_s,
        control_period_s: params.dwa.control_period_s,
        sensor_range_m: 1.0,
        goal_tolerance_m: params.goal_tolerance_m,
        clearance_margin_m: params.limits.clearance_margin_m,
        max_time_s: 200.0,
        ..SimConfig::default()
    }
}

#[test]
fn a_dead_end_the_map_did_not_show_ends_stuck_after_every_recovery() {
    let map = corridor();
    // The world closes the corridor across its middle: no way to the goal.
    let mut truth = map.clone();
    for y in 1..11 {
        truth.set(Cell::new(22, y), CellState::Occupied).unwrap();
    }
    let world = World::new(truth, Vec::new()).unwrap();
    for algorithm in [NavAlgorithm::Fusion, NavAlgorithm::AstarDwa] {
        let mut params = NavigatorParams::preset(algorithm, Profile::Safenav);
        params.limits.radius_m = 0.1;
        let recovery = params.recovery.expect("safenav presets recover");
        let (start, goal) = (Pose2::new(0.5, 0.6, 0.0), Point2::new(3.5, 0.6));
        let mut nav = Navigator::new(&map, start, goal, params).unwrap();
        let config = config_for(&params);
        let r = simulate(&world, &map, start, goal, &config, &mut nav).unwrap();
        assert!(
            matches!(r.outcome, SimOutcome::Stuck { .. }) && r.gave_up,
            "{algorithm:?}: {:?}, gave up {}",
            r.outcome,
            r.gave_up
        );
        assert_eq!(audit_stuck(&r, true), None, "{algorithm:?}");
        // Every behaviour of the list was tried, at least once each, before giving up.
        for b in recovery.order.as_slice() {
            let n = match b {
                safenav::Recovery::BackUp => r.recoveries.back_up,
                safenav::Recovery::Rotate => r.recoveries.rotate,
                safenav::Recovery::Replan => r.recoveries.replan,
            };
            assert!(
                n >= 1,
                "{algorithm:?}: {b:?} never tried: {:?}",
                r.recoveries
            );
        }
        assert_eq!(nav.recovery_counts(), r.recoveries, "{algorithm:?}");
        // Never in the wall, and the trace shows the behaviours.
        assert!(
            r.min_static_clearance_m >= params.limits.radius_m,
            "{algorithm:?}"
        );
        assert!(r.trace.iter().any(|row| row.recovery.is_some()));
        // The end was an honest stop: at rest.
        let last = r.trace.last().unwrap();
        assert!(
            last.v_m_s.abs() < 1e-9,
            "{algorithm:?}: ends moving at {}",
            last.v_m_s
        );
    }
}

#[test]
fn the_paper_profile_has_no_recovery_and_no_unknown_space() {
    for a in NavAlgorithm::ALL {
        let p = NavigatorParams::preset(a, Profile::Paper);
        assert!(p.recovery.is_none() && p.unknown_space.is_none(), "{a:?}");
        assert!(
            !p.replan_when_blocked && p.lookahead_turn_radii.is_none(),
            "{a:?}"
        );
    }
    let s = NavigatorParams::preset(NavAlgorithm::Fusion, Profile::Safenav);
    assert_eq!(s.unknown_space, Some(UnknownSpace::default()));
}

/// A 3.0 x 2.2 m field of 0.1 m cells split by a wall at x = 1.5 m with two gaps: one at the
/// bottom, one at the top, at equal detours from the start and goal on the centre line. The
/// top gap's cells are `top` (free or unknown).
fn two_gaps(top: CellState) -> OccupancyGrid {
    let mut g = OccupancyGrid::new(30, 22, 0.1, Point2::new(0.0, 0.0)).unwrap();
    for y in 0..22 {
        let state = match y {
            1..=5 => CellState::Free,
            16..=20 => top,
            _ => CellState::Occupied,
        };
        for x in 14..16 {
            g.set(Cell::new(x, y), state).unwrap();
        }
    }
    g
}

/// Whether the route crosses the wall through the top gap (its waypoints at the wall are
/// above the field's centre line).
fn through_top(nav: &Navigator) -> bool {
    let at_wall: Vec<&Point2> = nav
        .waypoints()
        .iter()
        .filter(|p| (1.0..=2.0).contains(&p.x))
        .collect();
    assert!(!at_wall.is_empty(), "{:?}", nav.waypoints());
    at_wall.iter().all(|p| p.y > 1.1)
}

fn params_with(unknown: Option<UnknownSpace>) -> NavigatorParams {
    let mut p = NavigatorParams::preset(NavAlgorithm::Fusion, Profile::Safenav);
    p.limits.radius_m = 0.1;
    p.safety_distance_m = 0.1;
    p.unknown_space = unknown;
    p
}

#[test]
fn unknown_cells_are_planned_through_at_a_cost_and_cleared_by_the_sensor() {
    // Start and goal nearer the top gap: the top is the shorter way.
    let (start, goal) = (Pose2::new(0.5, 1.5, 0.0), Point2::new(2.5, 1.5));
    let unknown_top = two_gaps(CellState::Unknown);
    // Without unknown space the unknown gap is a wall: the plan takes the bottom gap.
    let nav = Navigator::new(&unknown_top, start, goal, params_with(None)).unwrap();
    assert!(!through_top(&nav), "{:?}", nav.waypoints());
    // Free at the top: the top, the shorter way.
    let free_top = two_gaps(CellState::Free);
    let nav = Navigator::new(&free_top, start, goal, params_with(None)).unwrap();
    assert!(through_top(&nav), "{:?}", nav.waypoints());
    // Unknown, costed a little: still the top (planned through, as free).
    let cheap = UnknownSpace {
        cost_cells: 0.1,
        blank_map: false,
    };
    let nav = Navigator::new(&unknown_top, start, goal, params_with(Some(cheap))).unwrap();
    assert!(through_top(&nav), "{:?}", nav.waypoints());
    // Costed heavily: the bottom gap, which the map shows free, wins.
    let dear = UnknownSpace {
        cost_cells: 20.0,
        blank_map: false,
    };
    let mut nav = Navigator::new(&unknown_top, start, goal, params_with(Some(dear))).unwrap();
    assert!(!through_top(&nav), "{:?}", nav.waypoints());
    // The robot looks at the top gap from where it stands (the sensor sees 1.5 m): cleared,
    // a new plan takes it.
    let state = RobotState::new(start, 0.0, 0.0);
    let sensed = Sensed {
        t_s: 0.0,
        new_static_cells: &[],
        moving: &[],
        clear_within_m: Some(1.5),
        free_segments: &[],
    };
    let c = nav.step(&state, &sensed, 0.1).unwrap();
    assert_ne!(c.info.status, NavStatus::Stopped);
    nav.set_goal(start, goal).unwrap();
    assert!(through_top(&nav), "{:?}", nav.waypoints());
    // A bad range is refused by name; the robot must stop.
    let bad = Sensed {
        clear_within_m: Some(f64::NAN),
        ..sensed
    };
    let e = nav.step(&state, &bad, 0.1).unwrap_err().to_string();
    assert!(e.contains("clear_within_m"), "{e}");

    // A scanner's beams through the gap clear it the same way (segments, no disc).
    let mut nav = Navigator::new(&unknown_top, start, goal, params_with(Some(dear))).unwrap();
    assert!(!through_top(&nav), "{:?}", nav.waypoints());
    let beams: Vec<(Point2, Point2)> = (0..5)
        .map(|k| {
            let y = 1.65 + 0.1 * f64::from(k);
            (Point2::new(1.25, y), Point2::new(1.75, y))
        })
        .collect();
    let scan = Sensed {
        clear_within_m: None,
        free_segments: &beams,
        ..sensed
    };
    nav.step(&state, &scan, 0.1).unwrap();
    nav.set_goal(start, goal).unwrap();
    assert!(through_top(&nav), "{:?}", nav.waypoints());
    let nan_beam = [(Point2::new(1.0, 1.0), Point2::new(f64::NAN, 1.0))];
    let bad = Sensed {
        free_segments: &nan_beam,
        ..scan
    };
    let e = nav.step(&state, &bad, 0.1).unwrap_err().to_string();
    assert!(e.contains("free_segments[0].1.x"), "{e}");
}

#[test]
fn a_blank_map_starts_unknown_and_its_plans_still_reach_the_goal() {
    let map = OccupancyGrid::new(30, 22, 0.1, Point2::new(0.0, 0.0)).unwrap();
    let (start, goal) = (Pose2::new(0.5, 1.1, 0.0), Point2::new(2.5, 1.1));
    let blank = UnknownSpace {
        blank_map: true,
        ..UnknownSpace::default()
    };
    let mut params = params_with(Some(blank));
    params.safety_distance_m = 0.2;
    // The world has a block on the straight line, which the blank map does not show.
    let mut truth = map.clone();
    for y in 8..14 {
        for x in 14..16 {
            truth.set(Cell::new(x, y), CellState::Occupied).unwrap();
        }
    }
    let world = World::new(truth, Vec::new()).unwrap();
    let mut nav = Navigator::new(&map, start, goal, params).unwrap();
    let r = simulate(&world, &map, start, goal, &config_for(&params), &mut nav).unwrap();
    assert!(
        matches!(r.outcome, SimOutcome::Reached { .. }),
        "{:?}",
        r.outcome
    );
}
