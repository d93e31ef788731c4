//! Where the DWA judges the heading (`DwaParams::heading_point`): at the horizon's end a
//! trajectory that would pass the look-ahead point within the horizon ends past it and scores as
//! facing away, so a robot that brakes quickly creeps at `look-ahead / horizon`; judged at the
//! braking time it drives at its top speed where the way is open.

use safenav::{
    Cell, CellState, HeadingPoint, NavAlgorithm, NavigatorParams, OccupancyGrid, Point2, Pose2,
    Profile, SimConfig, SimOutcome, World, simulate,
};

/// An empty 8 m x 3 m room of 0.1 m cells, walled.
fn room() -> OccupancyGrid {
    let (w, h) = (80, 30);
    let mut g = OccupancyGrid::new(w, h, 0.1, Point2::new(0.0, 0.0)).unwrap();
    for x in 0..w {
        g.set(Cell::new(x, 0), CellState::Occupied).unwrap();
        g.set(Cell::new(x, h - 1), CellState::Occupied).unwrap();
    }
    for y in 0..h {
        g.set(Cell::new(0, y), CellState::Occupied).unwrap();
        g.set(Cell::new(w - 1, y), CellState::Occupied).unwrap();
    }
    g
}

/// The clutter benchmark's robot (0.2 m radius, 0.5 m/s, 90°/s, 0.5 m/s², 180°/s²) driving 6.5 m
/// across the room: (travel time s, top speed m/s).
fn drive(heading_point: HeadingPoint) -> (f64, f64) {
    let map = room();
    let mut params = NavigatorParams::preset(NavAlgorithm::Fusion, Profile::Safenav);
    let l = &mut params.limits;
    l.radius_m = 0.2;
    l.max_speed_m_s = 0.5;
    l.max_angular_speed_rad_s = 90f64.to_radians();
    l.linear_accel_m_s2 = 0.5;
    l.linear_decel_m_s2 = 0.5;
    l.angular_accel_rad_s2 = 180f64.to_radians();
    params.dwa.heading_point = heading_point;
    let (start, goal) = (Pose2::new(0.75, 1.5, 0.0), Point2::new(7.25, 1.5));
    let config = SimConfig {
        robot_radius_m: params.limits.radius_m,
        max_speed_m_s: params.limits.max_speed_m_s,
        max_omega_rad_s: params.limits.max_angular_speed_rad_s,
        control_period_s: params.dwa.control_period_s,
        goal_tolerance_m: params.goal_tolerance_m,
        clearance_margin_m: params.limits.clearance_margin_m,
        max_time_s: 120.0,
        ..SimConfig::default()
    };
    let world = World::new(map.clone(), Vec::new()).unwrap();
    let mut nav = safenav::Navigator::new(&map, start, goal, params).unwrap();
    let r = simulate(&world, &map, start, goal, &config, &mut nav).unwrap();
    let SimOutcome::Reached { t_s } = r.outcome else {
        panic!("{heading_point:?}: {:?}", r.outcome);
    };
    let top = r.trace.iter().map(|row| row.v_m_s).fold(0.0, f64::max);
    (t_s, top)
}

#[test]
fn judged_at_the_braking_time_the_robot_drives_at_its_top_speed() {
    let (t_brake, top_brake) = drive(HeadingPoint::BrakingTime);
    let (t_end, top_end) = drive(HeadingPoint::HorizonEnd);
    // 6.5 m at 0.5 m/s is 13 s, plus about 1 s to speed up and 1 s to stop.
    assert!(top_brake >= 0.45, "top speed {top_brake} m/s");
    assert!(t_brake <= 18.0, "{t_brake} s");
    // The horizon's end: the look-ahead point (2 turning radii, 0.64 m) over the 3 s horizon.
    assert!(
        top_end <= 0.3,
        "top speed {top_end} m/s at the horizon's end"
    );
    assert!(t_end >= 1.5 * t_brake, "{t_end} s vs {t_brake} s");
}

#[test]
fn the_heading_step_is_the_braking_time_within_the_horizon() {
    let safenav = safenav::DwaParams::paper_simulation().with_profile(Profile::Safenav);
    let paper = safenav.with_profile(Profile::Paper);
    assert_eq!(safenav.heading_point, HeadingPoint::BrakingTime);
    assert_eq!(paper.heading_point, HeadingPoint::HorizonEnd);
    let (quarter_turn, half_turn) = (90f64.to_radians(), 180f64.to_radians());
    // The clutter robot (0.5 m/s, 0.5 m/s²): 0.1 s + 0.5 / 0.5 s = 1.1 s, 11 steps of 0.1 s,
    // whatever the cycle's speeds.
    for top in [0.0, 0.2, 0.5] {
        assert_eq!(
            safenav.heading_step(0.5, top, 0.5, quarter_turn, half_turn),
            11
        );
    }
    // The paper's robot (1 m/s, 0.2 m/s²) needs 5 s to stop from its top speed, beyond the
    // 3 s horizon: the cycle's fastest sample sets the time, at least a full-rate turn's stop
    // (20°/s at 50°/s²: 0.4 s). At 0.3 m/s: 0.1 s + 1.5 s.
    let (w, dw) = (20f64.to_radians(), 50f64.to_radians());
    assert_eq!(safenav.heading_step(1.0, 0.3, 0.2, w, dw), 16);
    assert_eq!(safenav.heading_step(1.0, 0.0, 0.2, w, dw), 5);
    // At 1 m/s: the horizon's end, as the paper.
    assert_eq!(safenav.heading_step(1.0, 1.0, 0.2, w, dw), safenav.steps());
    assert_eq!(paper.heading_step(1.0, 0.3, 0.2, w, dw), paper.steps());
    // Never before the first step.
    assert_eq!(safenav.heading_step(0.0, 0.0, 0.5, 0.0, half_turn), 1);
}
