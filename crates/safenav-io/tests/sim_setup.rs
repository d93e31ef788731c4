//! How a run is set up from a scenario: the simulator's speed bound for a robot that may reverse
//! faster than it drives forward, and the time limit that scales with the route.

use safenav::{
    ControlCommand, Controller, NavAlgorithm, OccupancyGrid, Point2, Pose2, Profile, RobotState,
    Sensed, SimConfig, World, simulate,
};
use safenav_io::{
    RunOptions, TimeLimitSource, builtin_scenario_names, load_builtin_scenario, prepare_run,
    scenario_time_limit,
};

/// Every built-in scenario, profile and algorithm: the simulator's symmetric bound (|v| <=
/// max_speed_m_s) covers the robot's whole speed range, reverse included.
#[test]
fn prepared_runs_bound_speed_by_the_larger_of_forward_and_reverse() {
    for name in builtin_scenario_names() {
        let s = load_builtin_scenario(name).unwrap();
        for profile in Profile::ALL {
            for algorithm in NavAlgorithm::ALL {
                let options = RunOptions {
                    algorithm,
                    profile,
                    seed: 1,
                    static_only: true,
                };
                let p = prepare_run(&s, &options).unwrap();
                let l = &p.params.limits;
                let needed = l.max_speed_m_s.max(-l.min_speed_m_s);
                assert!(
                    p.config.max_speed_m_s >= needed,
                    "{name} {profile:?} {algorithm:?}: bound {} < {needed}",
                    p.config.max_speed_m_s
                );
            }
        }
    }
}

/// Drives backwards at a fixed speed.
struct Reverse(f64);

impl Controller for Reverse {
    fn control(&mut self, _state: &RobotState, _sensed: &Sensed<'_>, _dt_s: f64) -> ControlCommand {
        ControlCommand::new(self.0, 0.0)
    }
}

/// The simulator's bound itself: with the larger of the two limits, a robot reversing at 1.2
/// m/s (forward limit 0.5, reverse 1.5) drives at 1.2 m/s with no violation; with only the forward
/// limit it is clamped and the clamp is recorded.
#[test]
fn the_simulator_bound_is_symmetric_and_covers_fast_reversing() {
    let grid = OccupancyGrid::new(40, 10, 0.2, Point2::default()).unwrap();
    let world = World::new(grid.clone(), Vec::new()).unwrap();
    // Facing away from the goal, which is behind the robot.
    let start = Pose2::new(7.0, 1.0, 0.0);
    let goal = Point2::new(1.0, 1.0);
    let (forward_max, reverse_max) = (0.5, 1.5);
    let config = |max_speed_m_s: f64| SimConfig {
        max_time_s: 3.0,
        max_speed_m_s,
        stuck_after_s: f64::INFINITY,
        ..SimConfig::default()
    };
    let right = config(f64::max(forward_max, reverse_max));
    let r = simulate(&world, &grid, start, goal, &right, &mut Reverse(-1.2)).unwrap();
    assert_eq!(
        r.invariant_violation_count, 0,
        "{:?}",
        r.invariant_violations
    );
    assert!(
        r.trace
            .iter()
            .skip(1)
            .all(|row| (row.v_m_s + 1.2).abs() < 1e-12)
    );
    assert!(
        (r.path_length_m - 1.2 * 3.0).abs() < 1e-6,
        "{}",
        r.path_length_m
    );
    let forward_only = config(forward_max);
    let r = simulate(
        &world,
        &grid,
        start,
        goal,
        &forward_only,
        &mut Reverse(-1.2),
    )
    .unwrap();
    assert!(r.invariant_violation_count > 0);
    assert!(
        r.trace
            .iter()
            .skip(1)
            .all(|row| (row.v_m_s + 0.5).abs() < 1e-12)
    );
}

/// The built-in scenarios are short: their derived limit is the fixed default, so `simulate`
/// on them is unchanged; a long route scales.
#[test]
fn built_in_scenarios_keep_the_fixed_limit() {
    for name in builtin_scenario_names() {
        let s = load_builtin_scenario(name).unwrap();
        let limit = scenario_time_limit(&s, Profile::Safenav);
        if s.simulation.max_time_s.is_none() {
            assert_eq!(limit.source, TimeLimitSource::Route);
            assert_eq!(limit.max_time_s, SimConfig::default().max_time_s, "{name}");
            let route = limit.route_length_m.unwrap();
            assert!(route > 0.0 && route < 20.0, "{name}: {route}");
        } else {
            assert_eq!(limit.source, TimeLimitSource::Scenario);
        }
    }
}
