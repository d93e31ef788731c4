//! The random scenario generator of the soak test: sizes in range, start and goal well clear and
//! connected for the robot disc, deterministic per seed, every layout drawn; and the run audit
//! on real simulations of them.

use std::collections::HashSet;

use safenav::testing::{MapLayout, RandomScenarioParams, audit_result, random_scenario, run_seed};
use safenav::{
    Cell, ClearanceMap, GlobalPlanner, GridPlanner, GridPlannerParams, NavAlgorithm, Navigator,
    NavigatorParams, Profile, SimConfig, World, simulate,
};

#[test]
fn scenarios_are_in_range_clear_and_connected() {
    let p = RandomScenarioParams::default();
    let mut layouts = HashSet::new();
    let mut with_moving = 0;
    for i in 0..60 {
        let seed = run_seed(11, i);
        let s = random_scenario(seed, &p).unwrap();
        let (w, h) = (s.grid.width(), s.grid.height());
        assert!(
            (15..=40).contains(&w) && (15..=40).contains(&h),
            "{w} x {h}"
        );
        assert_eq!(s.grid.resolution_m(), 0.2);
        layouts.insert(s.layout);
        with_moving += usize::from(!s.moving.is_empty());
        let c = ClearanceMap::new(&s.grid);
        for cell in [s.start_cell, s.goal_cell] {
            assert!(!s.grid.is_blocked(cell));
            assert!(c.at(cell) >= p.endpoint_clearance_m - 1e-12, "seed {seed}");
        }
        assert_eq!(s.grid.world_from_cell(s.goal_cell), s.goal);
        assert!(s.start.x.is_finite() && s.start.y.is_finite() && s.start.yaw.is_finite());
        let diag = s.grid.width_m().hypot(s.grid.height_m());
        assert!(s.start.position().distance(s.goal) >= p.min_start_goal_fraction * diag);
        // Connected for the robot disc: an independent planner agrees.
        let mut params = GridPlannerParams::traditional(Profile::Paper);
        params.robot_radius_m = p.robot_radius_m;
        params.radius_limit = true;
        let mut planner = GridPlanner::new("check", &s.grid, params).unwrap();
        assert!(
            planner.plan(s.start_cell, s.goal_cell).unwrap().found(),
            "seed {seed}"
        );
        assert!(s.moving.len() <= p.moving_obstacles.1);
    }
    assert_eq!(layouts.len(), MapLayout::ALL.len(), "every layout is drawn");
    assert!(
        with_moving > 10,
        "moving obstacles are placed ({with_moving} of 60)"
    );
}

#[test]
fn scenarios_depend_on_the_seed_only() {
    let p = RandomScenarioParams::default();
    let a: Vec<_> = (0..10)
        .map(|i| random_scenario(run_seed(3, i), &p).unwrap())
        .collect();
    let b: Vec<_> = (0..10)
        .rev()
        .map(|i| random_scenario(run_seed(3, i), &p).unwrap())
        .collect();
    assert!(a.iter().eq(b.iter().rev()));
    let distinct: HashSet<Vec<Cell>> = a
        .iter()
        .map(|s| {
            vec![
                s.start_cell,
                s.goal_cell,
                Cell::new(s.grid.width(), s.grid.height()),
            ]
        })
        .collect();
    assert!(distinct.len() > 5);
    assert_ne!(run_seed(3, 0), run_seed(3, 1));
    assert_ne!(run_seed(3, 0), run_seed(4, 0));
}

#[test]
fn invalid_parameters_are_named_errors() {
    let base = RandomScenarioParams::default();
    for (name, p) in [
        (
            "size_cells",
            RandomScenarioParams {
                size_cells: (40, 15),
                ..base
            },
        ),
        (
            "size_cells",
            RandomScenarioParams {
                size_cells: (2, 3),
                ..base
            },
        ),
        (
            "resolution_m",
            RandomScenarioParams {
                resolution_m: -0.2,
                ..base
            },
        ),
        (
            "robot_radius_m",
            RandomScenarioParams {
                robot_radius_m: f64::INFINITY,
                ..base
            },
        ),
        (
            "endpoint_clearance_m",
            RandomScenarioParams {
                endpoint_clearance_m: f64::NAN,
                ..base
            },
        ),
        (
            "min_start_goal_fraction",
            RandomScenarioParams {
                min_start_goal_fraction: 1.0,
                ..base
            },
        ),
        (
            "moving_obstacles",
            RandomScenarioParams {
                moving_obstacles: (3, 1),
                ..base
            },
        ),
        (
            "max_attempts",
            RandomScenarioParams {
                max_attempts: 0,
                ..base
            },
        ),
    ] {
        let e = random_scenario(1, &p).unwrap_err().to_string();
        assert!(e.contains(name), "{e}");
    }
}

#[test]
fn an_impossible_request_falls_back_to_an_empty_map() {
    // Start and goal 0.6 m clear cannot exist on 0.2 m maps crowded with walls every time; the
    // fallback map is empty, so the call still returns a scenario.
    let p = RandomScenarioParams {
        endpoint_clearance_m: 100.0,
        max_attempts: 2,
        ..RandomScenarioParams::default()
    };
    let s = random_scenario(5, &p).unwrap();
    assert_eq!(s.rejected_maps, 2);
    assert_eq!(s.grid.count(safenav::CellState::Occupied), 0);
}

#[test]
fn fused_runs_on_random_scenarios_pass_the_audit() {
    for i in 0..6 {
        let s = random_scenario(run_seed(21, i), &RandomScenarioParams::default()).unwrap();
        for profile in Profile::ALL {
            let params = NavigatorParams::paper_simulation(NavAlgorithm::Fusion, profile);
            let config = SimConfig {
                robot_radius_m: params.limits.radius_m,
                max_recorded_predicted_poses: 0,
                ..SimConfig::default()
            };
            let world = World::new(s.grid.clone(), s.moving.clone()).unwrap();
            let mut nav = Navigator::new(&s.grid, s.start, s.goal, params).unwrap();
            let r = simulate(&world, &s.grid, s.start, s.goal, &config, &mut nav).unwrap();
            assert_eq!(audit_result(&r, &config, s.goal), Vec::<String>::new());
            // The audit notices a doctored result.
            let mut bad = r.clone();
            if let Some(row) = bad.trace.get_mut(1) {
                row.v_m_s = f64::NAN;
            }
            bad.path_length_m = -1.0;
            assert!(audit_result(&bad, &config, s.goal).len() >= 2);
        }
    }
}
