//! The safenav fusion replans when an obstacle the map did not show blocks its path.

use safenav::{NavAlgorithm, Profile, SimOutcome};
use safenav_io::{RunOptions, load_scenario, run_scenario};

#[test]
fn unmapped_wall_triggers_a_replan_and_no_collision() {
    let dir = tempfile::tempdir().unwrap();
    // An empty 20 x 20 room; the world has a wall across the straight route (rows 3-16 of
    // column 10) that the map lacks, so the planned straight line is blocked.
    let map: String = (0..20).map(|_| "....................\n").collect();
    std::fs::write(dir.path().join("room.txt"), map).unwrap();
    let cells: Vec<String> = (3..17).map(|r| format!("[10, {r}]")).collect();
    let toml = format!(
        "name = \"unmapped\"\n[map]\nfile = \"room.txt\"\nresolution_m = 0.2\n\
         [start]\ncell = [3, 10]\n[goal]\ncell = [16, 10]\n\
         [[unmapped_obstacles]]\ncells = [{}]\n",
        cells.join(", ")
    );
    let path = dir.path().join("unmapped.toml");
    std::fs::write(&path, toml).unwrap();
    let scenario = load_scenario(&path).unwrap();
    let options = RunOptions {
        algorithm: NavAlgorithm::Fusion,
        profile: Profile::Safenav,
        seed: 1,
        static_only: true,
    };
    let out = run_scenario(&scenario, &options).unwrap();
    assert!(out.replans >= 1, "no replan: {:?}", out.result.outcome);
    assert!(
        !matches!(out.result.outcome, SimOutcome::Collision { .. }),
        "{:?}",
        out.result.outcome
    );
    // The final plan goes around the wall: some waypoint lies beyond its ends.
    assert!(
        out.waypoints.iter().any(|p| p.y < 0.6 || p.y > 3.4),
        "{:?}",
        out.waypoints
    );
    println!("outcome {:?}, replans {}", out.result.outcome, out.replans);
}

#[test]
fn the_paper_profile_never_replans() {
    let dir = tempfile::tempdir().unwrap();
    let map: String = (0..20).map(|_| "....................\n").collect();
    std::fs::write(dir.path().join("room.txt"), map).unwrap();
    let toml = "name = \"u\"\n[map]\nfile = \"room.txt\"\nresolution_m = 0.2\n\
                [start]\ncell = [3, 10]\n[goal]\ncell = [16, 10]\n\
                [[unmapped_obstacles]]\ncells = [[10, 8], [10, 9], [10, 10], [10, 11], [10, 12]]\n";
    let path = dir.path().join("u.toml");
    std::fs::write(&path, toml).unwrap();
    let scenario = load_scenario(&path).unwrap();
    let options = RunOptions {
        algorithm: NavAlgorithm::Fusion,
        profile: Profile::Paper,
        seed: 1,
        static_only: true,
    };
    assert_eq!(run_scenario(&scenario, &options).unwrap().replans, 0);
}
