//! The safe-driving built-ins (issue 10): fixed moving obstacles at the speeds of the random
//! ones, the geometry each description promises, reverses with start and goal swapped, and a
//! static run that reaches the goal (solvable in principle once the obstacles are out of the way).

use safenav::{NavAlgorithm, Profile};
use safenav_io::{
    RunOptions, all_builtin_scenario_names, builtin_scenario_names, load_builtin_scenario,
    run_scenario, safety_scenario_names,
};

const BASES: [&str; 4] = [
    "corridor-head-on",
    "doorway-patrol",
    "overtaking",
    "two-crossers",
];

#[test]
fn every_safety_scenario_has_fixed_obstacles_at_random_speeds_on_the_paper_robot() {
    let names = safety_scenario_names();
    assert_eq!(names.len(), 2 * BASES.len());
    for name in &names {
        let s = load_builtin_scenario(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(&s.name, name);
        assert_eq!(s.random_moving_obstacles, 0, "{name}");
        assert!(!s.moving_obstacles.is_empty(), "{name}");
        for o in &s.moving_obstacles {
            assert!((0.1..=0.3).contains(&o.speed_m_s), "{name}: {o:?}");
        }
        assert!((s.robot_radius_m - 0.05).abs() < 1e-12);
        assert_eq!(s.map.grid.resolution_m(), 0.2);
        assert!(!s.map.grid.is_blocked(s.start_cell), "{name}");
        assert!(!s.map.grid.is_blocked(s.goal_cell), "{name}");
        assert!(
            s.description.len() > 80,
            "{name}: say what a good robot does"
        );
    }
    // The paper's list keeps its scope; the full list has both.
    let all = all_builtin_scenario_names();
    for n in builtin_scenario_names() {
        assert!(all.iter().any(|a| a == n));
        assert!(!names.iter().any(|a| a == n));
    }
    assert!(names.iter().all(|n| all.contains(n)));
}

#[test]
fn reverses_swap_start_and_goal_and_face_the_way_back() {
    for base in BASES {
        let f = load_builtin_scenario(base).unwrap();
        let r = load_builtin_scenario(&format!("{base}-reverse")).unwrap();
        assert_eq!(r.start.position(), f.goal, "{base}");
        assert_eq!(r.goal, f.start.position(), "{base}");
        assert_eq!((r.start_cell, r.goal_cell), (f.goal_cell, f.start_cell));
        let bearing = (f.start.y - f.goal.y).atan2(f.start.x - f.goal.x);
        assert!((r.start.yaw - bearing).abs() < 1e-12, "{base}");
        assert_eq!(r.moving_obstacles, f.moving_obstacles);
    }
    // Only the safety scenarios have reverses.
    assert!(load_builtin_scenario("paper-20-reverse").is_err());
}

#[test]
fn the_corridor_is_five_cells_wide_with_a_niche() {
    let s = load_builtin_scenario("corridor-head-on").unwrap();
    let g = &s.map.grid;
    let free_rows_at = |x: usize| {
        (0..g.height())
            .filter(|&y| !g.is_blocked(safenav::Cell::new(x, y)))
            .count()
    };
    assert_eq!(free_rows_at(6), 5, "1 m = 5 cells of 0.2 m");
    assert_eq!(free_rows_at(15), 7, "the niche adds 2 cells");
    // The obstacle comes down the corridor's centreline toward the start.
    let o = s.moving_obstacles[0];
    assert!((o.from.y - s.start.y).abs() < 1e-9 && (o.to.y - s.start.y).abs() < 1e-9);
    assert!(
        o.position_at(0.0).distance(s.start.position())
            > o.position_at(1.0).distance(s.start.position())
    );
    let w = 1.0_f64;
    let side = 0.5 * (w - o.shape.bounding_radius_m() * 2.0);
    assert!(side > 2.0 * 0.05 + 0.1, "room to pass beside it: {side} m");
}

#[test]
fn every_safety_scenario_is_solvable_without_its_obstacles() {
    for name in safety_scenario_names() {
        let out = safenav_fusion(&name, true);
        assert!(
            out.result.outcome.is_reached(),
            "{name}: {:?}",
            out.result.outcome
        );
    }
}

/// Issue 10's target for the new scenarios: the safenav fusion reaches the goal without a
/// collision in both directions, with the fixed moving obstacles.
#[test]
fn the_safenav_fusion_reaches_every_safety_scenario_without_collision() {
    let mut failed = Vec::new();
    for name in safety_scenario_names() {
        let out = safenav_fusion(&name, false);
        assert_eq!(out.result.invariant_violation_count, 0, "{name}");
        if !out.result.outcome.is_reached() {
            failed.push((name, out.result.outcome.name(), out.result.collision));
        }
    }
    assert!(failed.is_empty(), "{failed:?}");
}

/// The safenav fusion's run of built-in `name` (its fixed obstacles, or none with `static_only`).
fn safenav_fusion(name: &str, static_only: bool) -> safenav_io::RunOutput {
    let s = load_builtin_scenario(name).unwrap();
    let options = RunOptions {
        algorithm: NavAlgorithm::Fusion,
        profile: Profile::Safenav,
        seed: 1,
        static_only,
    };
    run_scenario(&s, &options).unwrap_or_else(|e| panic!("{name}: {e}"))
}
