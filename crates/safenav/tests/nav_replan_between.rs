//! Replanning between cycles (`NavigatorParams::replan_between_cycles`): the cycle that finds
//! the route blocked drives on and asks; the replan runs after its command, on the same map, and
//! gives the route an in-cycle replan gives; the next cycle reports it; a host that never calls
//! `between_cycles` still gets it before the next command; the simulator times it apart.

use safenav::{
    Cell, CellState, Controller, NavAlgorithm, NavStatus, Navigator, NavigatorParams,
    OccupancyGrid, Point2, Pose2, Profile, RobotState, Sensed, SimConfig, SimOutcome, World,
    simulate,
};

/// A 3.0 x 2.2 m field of 0.1 m cells split by a wall at x = 1.5 m with a gap at the bottom
/// (y 0.1-0.6 m) and one at the top (y 1.6-2.1 m).
fn two_gaps() -> OccupancyGrid {
    let mut g = OccupancyGrid::new(30, 22, 0.1, Point2::new(0.0, 0.0)).unwrap();
    for y in (0..22).filter(|y| !(1..=5).contains(y) && !(16..=20).contains(y)) {
        for x in 14..16 {
            g.set(Cell::new(x, y), CellState::Occupied).unwrap();
        }
    }
    g
}

/// The top gap's cells: sensed, they block the route through it.
fn top_gap_cells() -> Vec<Cell> {
    (16..=20)
        .flat_map(|y| (14..16).map(move |x| Cell::new(x, y)))
        .collect()
}

fn params(between: bool) -> NavigatorParams {
    let mut p = NavigatorParams::preset(NavAlgorithm::Fusion, Profile::Safenav);
    p.limits.radius_m = 0.1;
    p.safety_distance_m = 0.1;
    p.replan_between_cycles = between;
    p
}

/// Start and goal nearer the top gap: the first plan takes it.
const START: Pose2 = Pose2 {
    x: 0.5,
    y: 1.5,
    yaw: 0.0,
};
const GOAL: Point2 = Point2 { x: 2.5, y: 1.5 };

fn through_top(nav: &Navigator) -> bool {
    nav.waypoints()
        .iter()
        .filter(|p| (1.0..=2.0).contains(&p.x))
        .all(|p| p.y > 1.1)
}

fn sensed(cells: &[Cell]) -> Sensed<'_> {
    Sensed {
        t_s: 0.0,
        new_static_cells: cells,
        moving: &[],
        clear_within_m: None,
        free_segments: &[],
    }
}

#[test]
fn the_blocking_cycle_asks_and_the_replan_runs_after_its_command() {
    let state = RobotState::new(START, 0.0, 0.0);
    let blocks = top_gap_cells();

    // In the cycle: that cycle replans and drives on the new route.
    let mut inline = Navigator::new(&two_gaps(), START, GOAL, params(false)).unwrap();
    assert!(through_top(&inline), "{:?}", inline.waypoints());
    let c = inline.step(&state, &sensed(&blocks), 0.1).unwrap();
    assert_eq!(c.info.status, NavStatus::Replanned, "{:?}", c.info.note);
    assert_eq!(inline.replans(), 1);
    assert!(!through_top(&inline), "{:?}", inline.waypoints());
    assert!(inline.between_cycles().is_none());

    // Between cycles: the cycle drives on the old route and says a replan is coming.
    let mut nav = Navigator::new(&two_gaps(), START, GOAL, params(true)).unwrap();
    let old = nav.waypoints().to_vec();
    let c = nav.step(&state, &sensed(&blocks), 0.1).unwrap();
    assert_eq!(c.info.status, NavStatus::Driving);
    let note = c.info.note.unwrap_or_default();
    assert!(note.contains("between cycles"), "{note}");
    assert_eq!(nav.waypoints(), &old[..]);
    assert_eq!((nav.replans(), c.info.replans), (0, 0));
    // After the command: the replan, timed, on the same map: the in-cycle replan's route.
    let work = nav.between_cycles().expect("a replan was pending");
    assert!(work.note.starts_with("replanned"), "{}", work.note);
    assert!(work.compute_time > std::time::Duration::ZERO);
    assert_eq!(nav.replans(), 1);
    assert_eq!(nav.waypoints(), inline.waypoints());
    assert!(nav.between_cycles().is_none(), "run once");
    // The next cycle drives on it and reports it, once.
    let c = nav.step(&state, &sensed(&[]), 0.1).unwrap();
    assert_eq!(c.info.status, NavStatus::Replanned, "{:?}", c.info.note);
    assert_eq!(c.info.replans, 1);
    let c = nav.step(&state, &sensed(&[]), 0.1).unwrap();
    assert_ne!(c.info.status, NavStatus::Replanned);

    // A host that never calls it: the next cycle replans before it drives.
    let mut lazy = Navigator::new(&two_gaps(), START, GOAL, params(true)).unwrap();
    lazy.step(&state, &sensed(&blocks), 0.1).unwrap();
    let c = lazy.step(&state, &sensed(&[]), 0.1).unwrap();
    assert_eq!(c.info.status, NavStatus::Replanned);
    assert_eq!(lazy.waypoints(), inline.waypoints());

    // A new goal drops the pending replan (it plans anyway).
    let mut moved = Navigator::new(&two_gaps(), START, GOAL, params(true)).unwrap();
    moved.step(&state, &sensed(&blocks), 0.1).unwrap();
    moved.set_goal(START, Point2::new(2.5, 0.5)).unwrap();
    assert!(moved.between_cycles().is_none());
    let c = moved.step(&state, &sensed(&[]), 0.1).unwrap();
    assert_ne!(c.info.status, NavStatus::Replanned);
}

#[test]
fn the_simulator_runs_and_times_the_work_between_cycles() {
    // The world blocks the top gap; the map does not show it.
    let map = two_gaps();
    let mut truth = map.clone();
    for c in top_gap_cells() {
        truth.set(c, CellState::Occupied).unwrap();
    }
    let world = World::new(truth, Vec::new()).unwrap();
    let p = params(true);
    let config = SimConfig {
        robot_radius_m: p.limits.radius_m,
        max_speed_m_s: p.limits.max_speed_m_s,
        max_omega_rad_s: p.limits.max_angular_speed_rad_s,
        control_period_s: p.dwa.control_period_s,
        sensor_range_m: 1.0,
        goal_tolerance_m: p.goal_tolerance_m,
        clearance_margin_m: p.limits.clearance_margin_m,
        ..SimConfig::default()
    };
    let mut nav = Navigator::new(&map, START, GOAL, p).unwrap();
    let r = simulate(&world, &map, START, GOAL, &config, &mut nav).unwrap();
    assert!(
        matches!(r.outcome, SimOutcome::Reached { .. }),
        "{:?}",
        r.outcome
    );
    assert!(nav.replans() >= 1);
    assert_eq!(r.between_cycles_work, nav.replans());
    assert_eq!(r.between_cycles_cpu_times.len(), r.compute_times.len());
    let worked = r
        .between_cycles_cpu_times
        .iter()
        .filter(|t| !t.is_zero())
        .count();
    assert!(worked >= 1 && worked <= r.between_cycles_work);
    // Nothing left pending at the end.
    assert!(Controller::between_cycles(&mut nav).is_none());
}
