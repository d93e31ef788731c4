//! The navigator reports each cycle's thread CPU time beside its wall-clock time, so that the
//! benches can tell a cycle's compute from its thread's preemption on a shared machine; a
//! controller that does not measure it leaves the run's CPU summary empty.

use safenav::{
    Cell, CellState, ControlCommand, Controller, NavAlgorithm, NavigatorParams, OccupancyGrid,
    Point2, Pose2, Profile, RobotState, Sensed, SimConfig, World, simulate,
};
use std::time::Duration;

fn room() -> OccupancyGrid {
    let mut g = OccupancyGrid::new(40, 20, 0.1, Point2::new(0.0, 0.0)).unwrap();
    for x in 0..40 {
        g.set(Cell::new(x, 0), CellState::Occupied).unwrap();
        g.set(Cell::new(x, 19), CellState::Occupied).unwrap();
    }
    for y in 5..20 {
        g.set(Cell::new(20, y), CellState::Occupied).unwrap();
    }
    g
}

fn config(params: &NavigatorParams) -> SimConfig {
    SimConfig {
        robot_radius_m: params.limits.radius_m,
        max_speed_m_s: params.limits.max_speed_m_s,
        max_omega_rad_s: params.limits.max_angular_speed_rad_s,
        control_period_s: params.dwa.control_period_s,
        max_time_s: 60.0,
        ..SimConfig::default()
    }
}

#[test]
fn the_navigator_reports_cpu_time_within_its_wall_time() {
    let map = room();
    let params = NavigatorParams::preset(NavAlgorithm::Fusion, Profile::Safenav);
    let (start, goal) = (Pose2::new(0.5, 1.5, 0.0), Point2::new(3.5, 1.5));
    let world = World::new(map.clone(), Vec::new()).unwrap();
    let mut nav = safenav::Navigator::new(&map, start, goal, params).unwrap();
    let r = simulate(&world, &map, start, goal, &config(&params), &mut nav).unwrap();
    assert!(r.outcome.is_reached(), "{:?}", r.outcome);
    if cfg!(target_os = "linux") {
        assert!(r.compute_cpu.is_some(), "Linux has a thread CPU clock");
    }
    let Some(cpu) = r.compute_cpu else {
        return; // a platform without one
    };
    assert_eq!(cpu.cycles, r.compute.cycles);
    assert!(cpu.p50 <= cpu.p99 && cpu.p99 <= cpu.max, "{cpu:?}");
    assert!(cpu.total > Duration::ZERO);
    // Each CPU interval is read inside its wall-clock one.
    assert!(
        cpu.total <= r.compute.total + Duration::from_millis(1),
        "CPU {:?} > wall {:?}",
        cpu.total,
        r.compute.total
    );
    assert_eq!(r.compute_cpu_times.len(), r.compute_times.len());
    for (cpu, wall) in r.compute_cpu_times.iter().zip(&r.compute_times) {
        assert!(
            *cpu <= *wall + Duration::from_micros(100),
            "{cpu:?} > {wall:?}"
        );
    }
    assert!(
        r.invariant_violations.is_empty(),
        "{:?}",
        r.invariant_violations
    );
}

/// Drives straight at the goal and measures nothing.
struct Straight;

impl Controller for Straight {
    fn control(&mut self, _: &RobotState, _: &Sensed<'_>, _: f64) -> ControlCommand {
        ControlCommand::new(0.3, 0.0)
    }
}

#[test]
fn a_controller_without_cpu_times_leaves_the_summary_empty() {
    let map = room();
    let params = NavigatorParams::preset(NavAlgorithm::Fusion, Profile::Safenav);
    let (start, goal) = (Pose2::new(0.5, 1.5, 0.0), Point2::new(3.5, 1.5));
    let world = World::new(map.clone(), Vec::new()).unwrap();
    let r = simulate(&world, &map, start, goal, &config(&params), &mut Straight).unwrap();
    assert!(r.compute.cycles > 0);
    assert_eq!(r.compute_cpu, None);
    assert!(r.compute_cpu_times.is_empty());
}
