//! Traditional A* against the Moving AI optimal lengths (an oracle nobody here wrote): every
//! line of the small maps, sampled lines of every 512 x 512 and 768 x 768 map.

use std::path::{Path, PathBuf};

use safenav::{GlobalPlanner, GridPlanner, GridPlannerParams, Heuristic, Profile, SearchStatus};
use safenav_io::{GridFrame, load_movingai_map, load_movingai_scen};

fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/movingai")
        .join(rel)
}

/// Solves the problems of `rel` (every `stride`-th line) with both heuristics; returns how many
/// were checked.
fn check(rel: &str, stride: usize) -> usize {
    let grid = load_movingai_map(data(rel), &GridFrame::default()).unwrap();
    let problems = load_movingai_scen(data(&format!("{rel}.scen"))).unwrap();
    let mut checked = 0;
    for heuristic in [Heuristic::Euclidean, Heuristic::Octile] {
        let mut params = GridPlannerParams::traditional(Profile::Paper);
        params.heuristic = heuristic;
        let mut planner = GridPlanner::new("astar", &grid, params).unwrap();
        for (i, p) in problems.iter().enumerate().step_by(stride) {
            let (s, g) = (p.start_cell(&grid).unwrap(), p.goal_cell(&grid).unwrap());
            let plan = planner.plan(s, g).unwrap();
            if p.optimal_length == 0.0 && p.start != p.goal {
                assert_eq!(
                    plan.status,
                    SearchStatus::NoPath,
                    "{rel} line {}: expected no path",
                    i + 2
                );
            } else {
                assert!(plan.found(), "{rel} line {}: no path found", i + 2);
                let len = safenav::path_length_m(&plan.waypoints);
                let tol = 1e-5 * p.optimal_length.max(1.0);
                assert!(
                    (len - p.optimal_length).abs() <= tol,
                    "{rel} line {} ({heuristic:?}): length {len} vs optimal {}",
                    i + 2,
                    p.optimal_length
                );
                assert!((plan.cost - len).abs() < 1e-9);
            }
            checked += 1;
        }
    }
    checked
}

#[test]
fn every_line_of_the_small_maps() {
    assert_eq!(check("dao/arena.map", 1), 2 * 160);
    assert_eq!(check("dao/arena2.map", 1), 2 * 910);
    assert_eq!(check("dao/rmtst01.map", 1), 2 * 470);
}

#[test]
fn sampled_lines_of_the_512_maps() {
    for rel in [
        "maze/maze512-1-0.map",
        "maze/maze512-32-9.map",
        "random/random512-10-0.map",
        "room/8room_000.map",
        "street/Berlin_0_512.map",
    ] {
        assert!(check(rel, 97) >= 20, "{rel}");
    }
}

#[test]
fn sampled_lines_of_the_768_map() {
    assert!(check("sc1/AcrosstheCape.map", 97) >= 20);
}

/// Jump point search against the same oracle: every line of the small maps, sampled lines of
/// the 512 and 768 maps (its cost equals the optimal length; the path may be another optimal one).
#[test]
fn jump_point_search_matches_the_optimal_lengths() {
    use safenav::JumpPointSearch;
    for (rel, stride) in [
        ("dao/arena.map", 1),
        ("dao/arena2.map", 1),
        ("dao/rmtst01.map", 1),
        ("maze/maze512-1-0.map", 37),
        ("maze/maze512-32-9.map", 37),
        ("random/random512-10-0.map", 37),
        ("room/8room_000.map", 37),
        ("street/Berlin_0_512.map", 37),
        ("sc1/AcrosstheCape.map", 37),
    ] {
        let grid = load_movingai_map(data(rel), &GridFrame::default()).unwrap();
        let problems = load_movingai_scen(data(&format!("{rel}.scen"))).unwrap();
        let mut jps = JumpPointSearch::new("jps", &grid);
        let mut checked = 0;
        for (i, p) in problems.iter().enumerate().step_by(stride) {
            let (s, g) = (p.start_cell(&grid).unwrap(), p.goal_cell(&grid).unwrap());
            let plan = jps.plan(s, g).unwrap();
            if p.optimal_length == 0.0 && p.start != p.goal {
                assert_eq!(plan.status, SearchStatus::NoPath, "{rel} line {}", i + 2);
                continue;
            }
            assert!(plan.found(), "{rel} line {}: no path found", i + 2);
            let len = safenav::path_length_m(&plan.waypoints);
            let tol = 1e-5 * p.optimal_length.max(1.0);
            assert!(
                (len - p.optimal_length).abs() <= tol,
                "{rel} line {}: jps length {len} vs optimal {}",
                i + 2,
                p.optimal_length
            );
            assert!((plan.cost - len).abs() < 1e-6);
            checked += 1;
        }
        assert!(checked >= 20, "{rel}: {checked}");
    }
}
