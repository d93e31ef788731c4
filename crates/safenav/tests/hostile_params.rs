//! Hostile parameters through the library's public API: NaN, infinities, negatives, huge and
//! tiny values in the robot limits, the DWA, the navigator, the simulator and the global
//! planner; start and goal outside the map, on obstacles, non-finite or unreachable. Every call
//! returns a typed error naming the parameter or an honest result: never a panic, never a NaN
//! slipped into a run (checked by `audit_result`).
//!
//! `SAFENAV_FUZZ_CASES` sets the case count (CI default 64).

use proptest::prelude::*;
use safenav::testing::audit_result;
use safenav::{
    Cell, CellState, DwaParams, GlobalPlanner, GridPlanner, GridPlannerParams, NavAlgorithm,
    Navigator, NavigatorParams, OccupancyGrid, Point2, Pose2, Profile, RobotLimits, Sampling,
    SimConfig, World, simulate,
};

fn fuzz_cases(ci: u32) -> u32 {
    std::env::var("SAFENAV_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(ci)
}

/// 20 x 20 cells of 0.2 m, a wall with a gap across the middle, and a walled-in cell at (17, 17).
fn map() -> OccupancyGrid {
    let mut g = OccupancyGrid::new(20, 20, 0.2, Point2::default()).unwrap();
    for x in 0..20 {
        if !(8..11).contains(&x) {
            g.set(Cell::new(x, 10), CellState::Occupied).unwrap();
        }
    }
    for (dx, dy) in [
        (-1i64, -1i64),
        (0, -1),
        (1, -1),
        (-1, 0),
        (1, 0),
        (-1, 1),
        (0, 1),
        (1, 1),
    ] {
        g.set(
            Cell::new((17 + dx) as usize, (17 + dy) as usize),
            CellState::Occupied,
        )
        .unwrap();
    }
    g
}

fn hostile() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(-1.0),
        Just(0.0),
        Just(-0.0),
        Just(1e-300),
        Just(1e300),
        Just(f64::MIN_POSITIVE),
        Just(f64::MAX),
        0.001f64..5.0,
        any::<f64>(),
    ]
}

/// Regression: an absurd safety weight (given, or derived from a vanishing L) made every risky
/// path cost infinite; it is now a named error.
#[test]
fn absurd_safety_weight_is_an_error_not_an_infinite_cost() {
    let grid = map();
    for (a, l) in [(Some(f64::MAX), 0.2), (None, 1e-300)] {
        let mut p = GridPlannerParams::improved(Profile::Paper);
        p.safety_distance_m = l;
        if let Some(sm) = p.safety_matrix.as_mut() {
            sm.weight_a = a;
        }
        let e = GridPlanner::new("p", &grid, p).unwrap_err().to_string();
        assert!(e.contains("weight_a"), "{e}");
    }
}

/// Sets field `k` (mod the field count) of the parameters to `v`.
fn poke(
    k: usize,
    v: f64,
    limits: &mut RobotLimits,
    dwa: &mut DwaParams,
    nav: &mut NavigatorParams,
    sim: &mut SimConfig,
) {
    match k % 24 {
        0 => limits.max_speed_m_s = v,
        1 => limits.min_speed_m_s = v,
        2 => limits.max_angular_speed_rad_s = v,
        3 => limits.linear_accel_m_s2 = v,
        4 => limits.linear_decel_m_s2 = v,
        5 => limits.angular_accel_rad_s2 = v,
        6 => limits.radius_m = v,
        7 => dwa.dt_s = v,
        8 => dwa.horizon_s = v,
        9 => dwa.control_period_s = v,
        10 => dwa.weights.heading = v,
        11 => dwa.weights.velocity = v,
        12 => dwa.weights.obstacle = v,
        13 => dwa.weights.global = v,
        14 => dwa.obstacle_cap_m = v,
        15 => {
            dwa.sampling = Sampling::Resolution {
                v_res_m_s: v,
                omega_res_rad_s: 1f64.to_radians(),
            }
        }
        16 => nav.safety_distance_m = v,
        17 => nav.waypoint_radius_m = v,
        18 => nav.replan_after_s = Some(v),
        19 => sim.dt_s = v,
        20 => sim.sensor_range_m = v,
        21 => sim.goal_tolerance_m = v,
        22 => sim.stuck_after_s = v,
        _ => sim.stuck_progress_m = v,
    }
}

/// One DWA cycle could be up to 10^9 trajectory steps within the DWA's own limits (MAX_SAMPLES x
/// MAX_STEPS): skip simulating those here, they are slow, not wrong.
fn cheap(dwa: &DwaParams, sim: &SimConfig) -> bool {
    let steps = dwa.horizon_s / dwa.dt_s;
    let sampling_ok = match dwa.sampling {
        Sampling::Resolution {
            v_res_m_s,
            omega_res_rad_s,
        } => v_res_m_s >= 1e-3 && omega_res_rad_s >= 1e-3,
        Sampling::Counts {
            v_samples,
            omega_samples,
        } => v_samples * omega_samples <= 2000,
    };
    steps <= 200.0 && sampling_ok && sim.dt_s >= 0.01 && dwa.control_period_s >= 0.01
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: fuzz_cases(64),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn hostile_navigation_parameters(
        pokes in prop::collection::vec((0usize..24, hostile()), 1..4),
        profile in prop::sample::select(Profile::ALL.to_vec()),
        algorithm in prop::sample::select(NavAlgorithm::ALL.to_vec()),
    ) {
        let grid = map();
        let mut limits = RobotLimits::paper_simulation();
        let mut dwa = DwaParams::paper_simulation().with_profile(profile);
        let mut nav = NavigatorParams::paper_simulation(algorithm, profile);
        let mut sim = SimConfig { max_time_s: 3.0, max_recorded_predicted_poses: 0, ..SimConfig::default() };
        for &(k, v) in &pokes {
            poke(k, v, &mut limits, &mut dwa, &mut nav, &mut sim);
        }
        nav.limits = limits;
        nav.dwa = dwa;
        // The simulator enforces the robot's own limits (as `prepare_run` sets them).
        sim.robot_radius_m = limits.radius_m;
        // The simulator's bound is symmetric (|v| <= max): a robot that may reverse faster than
        // it drives forward needs the larger of the two.
        sim.max_speed_m_s = limits.max_speed_m_s.max(-limits.min_speed_m_s);
        sim.max_omega_rad_s = limits.max_angular_speed_rad_s;
        let start = Pose2::new(0.5, 0.5, 0.3);
        let goal = Point2::new(3.5, 0.5);
        let world = World::new(grid.clone(), Vec::new()).unwrap();
        let navigator = Navigator::new(&grid, start, goal, nav);
        if let Err(e) = &navigator {
            prop_assert!(!e.to_string().is_empty());
        }
        if let Ok(mut n) = navigator
            && sim.validate().is_ok()
            && cheap(&dwa, &sim)
            && let Ok(r) = simulate(&world, &grid, start, goal, &sim, &mut n)
        {
            let broken = audit_result(&r, &sim, goal);
            prop_assert!(broken.is_empty(), "{:?} with {:?}", broken, pokes);
        }
    }

    #[test]
    fn hostile_planner_parameters_and_endpoints(
        l in hostile(),
        radius in hostile(),
        a in hostile(),
        d in prop_oneof![Just(None), Just(Some(usize::MAX)), (0usize..50).prop_map(Some)],
        start in (0usize..25, 0usize..25),
        goal in (0usize..25, 0usize..25),
        improved in any::<bool>(),
        profile in prop::sample::select(Profile::ALL.to_vec()),
    ) {
        let grid = map();
        let mut p = if improved { GridPlannerParams::improved(profile) } else { GridPlannerParams::traditional(profile) };
        p.safety_distance_m = l;
        p.robot_radius_m = radius;
        if let Some(sm) = p.safety_matrix.as_mut() {
            sm.weight_a = Some(a);
            sm.window_d = d;
        }
        let Ok(mut planner) = GridPlanner::new("p", &grid, p) else { return Ok(()); };
        match planner.plan(Cell::new(start.0, start.1), Cell::new(goal.0, goal.1)) {
            Ok(plan) => {
                prop_assert!(plan.cost.is_finite() || !plan.found());
                prop_assert!(plan.waypoints.iter().all(|w| w.is_finite()));
                for pair in plan.cells.windows(2) {
                    let (dx, dy) = (pair[0].x.abs_diff(pair[1].x), pair[0].y.abs_diff(pair[1].y));
                    prop_assert!(dx <= 1 && dy <= 1);
                }
            }
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }
}

#[test]
fn bad_start_and_goal_are_errors_or_outcomes() {
    let grid = map();
    let world = World::new(grid.clone(), Vec::new()).unwrap();
    let sim = SimConfig {
        max_time_s: 30.0,
        ..SimConfig::default()
    };
    for algorithm in NavAlgorithm::ALL {
        for profile in Profile::ALL {
            let params = NavigatorParams::paper_simulation(algorithm, profile);
            let ok_start = Pose2::new(0.5, 0.5, 0.0);
            for (what, start, goal) in [
                (
                    "start outside",
                    Pose2::new(-5.0, 0.5, 0.0),
                    Point2::new(3.5, 0.5),
                ),
                (
                    "start NaN",
                    Pose2::new(f64::NAN, 0.5, 0.0),
                    Point2::new(3.5, 0.5),
                ),
                (
                    "yaw infinite",
                    Pose2::new(0.5, 0.5, f64::INFINITY),
                    Point2::new(3.5, 0.5),
                ),
                ("goal outside", ok_start, Point2::new(30.0, 0.5)),
                ("goal NaN", ok_start, Point2::new(0.5, f64::NAN)),
                (
                    "start on the wall",
                    Pose2::new(0.1, 2.1, 0.0),
                    Point2::new(3.5, 0.5),
                ),
                ("goal on the wall", ok_start, Point2::new(0.1, 2.1)),
            ] {
                let nav = Navigator::new(&grid, start, goal, params);
                if let Ok(mut n) = nav {
                    // Whatever a navigator accepts, the simulator refuses with an error or runs
                    // honestly.
                    if let Ok(r) = simulate(&world, &grid, start, goal, &sim, &mut n) {
                        assert!(
                            !r.outcome.is_reached() || r.outcome.t_s() == 0.0,
                            "{algorithm:?} {profile:?} {what}: {:?}",
                            r.outcome
                        );
                        assert!(audit_result(&r, &sim, goal).is_empty(), "{what}");
                    }
                }
            }
            // An unreachable goal (the walled-in cell): the global planners say so.
            let walled = grid.world_from_cell(Cell::new(17, 17));
            match Navigator::new(&grid, ok_start, walled, params) {
                Ok(mut n) => {
                    let r = simulate(&world, &grid, ok_start, walled, &sim, &mut n).unwrap();
                    assert!(!r.outcome.is_reached(), "{algorithm:?}: {:?}", r.outcome);
                    assert!(audit_result(&r, &sim, walled).is_empty());
                }
                Err(e) => assert!(!e.to_string().is_empty()),
            }
        }
    }
}
