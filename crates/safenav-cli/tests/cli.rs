//! The `safenav` binary as a user runs it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn safenav(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_safenav"))
        .args(args)
        .output()
        .expect("run safenav")
}

fn data(rel: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data")
        .join(rel)
        .display()
        .to_string()
}

fn ok_json(args: &[&str]) -> Value {
    let out = safenav(args);
    assert!(
        out.status.success(),
        "safenav {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object on stdout")
}

/// Fails with a non-zero exit and a one-line reason containing every `needle`.
fn fails_with(args: &[&str], needles: &[&str]) {
    let out = safenav(args);
    assert!(!out.status.success(), "safenav {args:?} should fail");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "one line expected: {err}"
    );
    for n in needles {
        assert!(err.contains(n), "{err:?} should mention {n:?}");
    }
}

#[test]
fn plan_json_has_the_promised_fields() {
    let r = ok_json(&["plan", "--map", "builtin:paper-20", "--json"]);
    for key in [
        "planner",
        "profile",
        "found",
        "path_length_m",
        "dno_m",
        "turns",
        "expansions",
        "planning_time_ms",
        "waypoints",
        "cells",
    ] {
        assert!(r.get(key).is_some(), "missing {key}: {r}");
    }
    assert_eq!(r["planner"], "improved-astar");
    assert_eq!(r["profile"], "safenav");
    assert_eq!(r["found"], true);
    let cells = r["cells"].as_array().unwrap();
    // Cells in the file's own convention: the scenario's start [1, 18] and goal [17, 1].
    assert_eq!(cells.first().unwrap(), &serde_json::json!([1, 18]));
    assert_eq!(cells.last().unwrap(), &serde_json::json!([17, 1]));
}

#[test]
fn improved_astar_is_safer_with_fewer_turns_on_paper_20() {
    // The paper's Table 1 direction, in the safenav profile; the paper profile's turns too.
    let get = |planner: &str, profile: &str| {
        ok_json(&[
            "plan",
            "--map",
            "builtin:paper-20",
            "--planner",
            planner,
            "--profile",
            profile,
            "--json",
        ])
    };
    let trad = get("astar", "safenav");
    let imp = get("improved-astar", "safenav");
    assert!(
        imp["dno_m"].as_f64().unwrap() > trad["dno_m"].as_f64().unwrap() + 0.05,
        "{imp} vs {trad}"
    );
    assert!(imp["turns"].as_u64().unwrap() < trad["turns"].as_u64().unwrap());
    let imp_paper = get("improved-astar", "paper");
    let trad_paper = get("astar", "paper");
    assert!(imp_paper["turns"].as_u64().unwrap() < trad_paper["turns"].as_u64().unwrap());
    // Improved A* is longer (it detours around the one-cell gaps).
    assert!(imp["path_length_m"].as_f64().unwrap() > trad["path_length_m"].as_f64().unwrap());
}

#[test]
fn plan_on_a_ros_map_in_world_metres_and_writes_figures() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fig");
    let r = ok_json(&[
        "plan",
        "--map",
        &data("ros/turtlebot3_world.yaml"),
        "--start",
        "-1.8,-0.5",
        "--goal",
        "1.8,0.5",
        "--robot-radius",
        "0.1",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(r["found"], true, "{r}");
    assert!(r["dno_m"].as_f64().unwrap() >= 0.1 - 1e-9);
    for f in ["plan.svg", "plan.png"] {
        assert!(std::fs::metadata(out.join(f)).unwrap().len() > 100, "{f}");
    }
}

#[test]
fn moving_ai_cells_and_benchmark() {
    // Moving AI cells are y-down, as in the .scen files.
    let r = ok_json(&[
        "plan",
        "--map",
        &data("movingai/dao/arena.map"),
        "--start-cell",
        "1,11",
        "--goal-cell",
        "1,13",
        "--planner",
        "astar",
        "--json",
    ]);
    assert_eq!(r["cells"][0], serde_json::json!([1, 11]));
    let r = ok_json(&[
        "movingai",
        "--map",
        &data("movingai/dao/arena.map"),
        "--scen",
        &data("movingai/dao/arena.map.scen"),
        "--json",
    ]);
    assert_eq!(r["problems"], 160);
    assert_eq!(r["solved"], 160);
    assert_eq!(r["mismatches"], 0);
    assert!(r["max_abs_error"].as_f64().unwrap() < 1e-4);
    let r = ok_json(&[
        "movingai",
        "--map",
        &data("movingai/dao/rmtst01.map"),
        "--scen",
        &data("movingai/dao/rmtst01.map.scen"),
        "--limit",
        "100",
        "--json",
    ]);
    assert_eq!(r["problems"], 100);
    assert_eq!(r["mismatches"], 0);
}

#[test]
fn bad_input_gives_one_line_reasons() {
    fails_with(
        &[
            "plan",
            "--map",
            &data("ros/empty_room.yaml"),
            "--start",
            "1,1",
            "--goal",
            "2,2",
        ],
        &["empty_room.yaml", "empty.pgm"],
    );
    fails_with(
        &["plan", "--map", "builtin:paper-20", "--start", "50,50"],
        &["--start", "outside"],
    );
    fails_with(
        &["plan", "--map", "builtin:paper-20", "--start-cell", "0,6"],
        &["start", "occupied"],
    );
    fails_with(&["plan", "--map", "builtin:nope"], &["nope", "paper-20"]);
    fails_with(
        &[
            "plan",
            "--map",
            "builtin:paper-20",
            "--safety-distance",
            "-1",
        ],
        &["safety_distance_m"],
    );
    fails_with(
        &["plan", "--map", "builtin:paper-20", "--window-d", "4"],
        &["window_d"],
    );
    fails_with(
        &["plan", "--map", &data("movingai/dao/arena.map")],
        &["no start"],
    );
    fails_with(
        &[
            "plan",
            "--map",
            "/nonexistent/map.yaml",
            "--start",
            "0,0",
            "--goal",
            "1,1",
        ],
        &["/nonexistent/map.yaml"],
    );
    fails_with(
        &["plan", "--map", "builtin:paper-20", "--start", "abc"],
        &["--start"],
    );
}

#[test]
fn budget_exhaustion_is_reported_not_hidden() {
    let r = ok_json(&[
        "plan",
        "--map",
        "builtin:paper-40",
        "--max-expansions",
        "3",
        "--json",
    ]);
    assert_eq!(r["found"], false);
    assert_eq!(r["status"], "budget_exhausted");
}

#[test]
fn demo_prints_table_one_and_writes_the_figure() {
    let dir = tempfile::tempdir().unwrap();
    let out: PathBuf = dir.path().join("demo");
    let o = safenav(&["demo", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    for needle in [
        "traditional A* (paper)",
        "improved A* (safenav)",
        "DNO (m)",
        "Table 1",
        "Table 3",
        "fusion (safenav)",
        "astar-dwa (safenav)",
    ] {
        assert!(text.contains(needle), "{needle} in {text}");
    }
    for f in ["plan.svg", "plan.png", "run.svg", "run.gif"] {
        assert!(out.join(f).exists(), "{f}");
    }
}

#[test]
fn scenarios_and_help() {
    let o = safenav(&["scenarios"]);
    let text = String::from_utf8_lossy(&o.stdout);
    for n in [
        "paper-20",
        "paper-30a",
        "paper-30b",
        "paper-30c",
        "paper-40",
    ] {
        assert!(text.contains(&format!("builtin:{n}")), "{text}");
    }
    for sub in [
        &["--help"][..],
        &["plan", "--help"],
        &["movingai", "--help"],
        &["demo", "--help"],
    ] {
        let o = safenav(sub);
        assert!(o.status.success() && !o.stdout.is_empty(), "{sub:?}");
    }
}

#[test]
fn simulate_reports_honest_outcomes_deterministically() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sim");
    let args = [
        "simulate",
        "--scenario",
        "builtin:paper-20",
        "--algorithm",
        "astar-dwa",
        "--seed",
        "4",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ];
    let a = ok_json(&args);
    for key in [
        "algorithm",
        "profile",
        "outcome",
        "path_length_m",
        "dno_m",
        "min_dynamic_distance_m",
        "travel_time_s",
        "global_planning_ms",
        "local_planning_ms_total",
        "cycle_ms_p50",
        "cycle_ms_p99",
        "cycle_ms_max",
        "cycle_cpu_ms_p50",
        "cycle_cpu_ms_p99",
        "cycle_cpu_ms_max",
        "replans_between_cycles",
        "between_cycles_cpu_ms_max",
    ] {
        assert!(a.get(key).is_some(), "missing {key}: {a}");
    }
    assert!(["reached", "collision", "stuck", "timeout"].contains(&a["outcome"].as_str().unwrap()));
    assert_eq!(a["moving_obstacles"], 1);
    let trace = std::fs::read_to_string(out.join("trace.csv")).unwrap();
    assert!(trace.starts_with(
        "t_s,x_m,y_m,yaw_rad,v_m_s,omega_rad_s,local_goal_index,clearance_m,weight_mode"
    ));
    assert!(trace.lines().count() > 10);
    for f in ["run.gif", "run.svg", "run.png"] {
        assert!(std::fs::metadata(out.join(f)).unwrap().len() > 1000, "{f}");
    }
    assert!(
        std::fs::read(out.join("run.gif"))
            .unwrap()
            .starts_with(b"GIF89a")
    );
    // Same seed, same run (everything but the wall-clock compute times).
    let b = ok_json(&args);
    for key in [
        "outcome",
        "outcome_time_s",
        "path_length_m",
        "dno_m",
        "min_dynamic_distance_m",
    ] {
        assert_eq!(a[key], b[key], "{key}");
    }
    fails_with(&["simulate", "--scenario", "builtin:nope"], &["nope"]);
}

#[test]
fn plan_with_the_baseline_planners() {
    for planner in ["rrt", "ant-colony"] {
        let args = [
            "plan",
            "--map",
            "builtin:paper-30a",
            "--planner",
            planner,
            "--seed",
            "3",
            "--json",
        ];
        let a = ok_json(&args);
        assert_eq!(a["planner"], planner);
        assert_eq!(a["found"], true);
        assert!(a["path_length_m"].as_f64().unwrap() > 0.0);
        assert!(a["waypoints"].as_array().unwrap().len() >= 2);
        // Deterministic per seed (times aside).
        let b = ok_json(&args);
        assert_eq!(a["waypoints"], b["waypoints"]);
        assert_eq!(a["cells"], b["cells"]);
    }
    // The ant colony returns its grid path and its length too.
    let r = ok_json(&[
        "plan",
        "--map",
        "builtin:paper-20",
        "--planner",
        "ant-colony",
        "--json",
    ]);
    assert!(!r["cells"].as_array().unwrap().is_empty());
    assert!(r["grid_path_length_m"].as_f64().unwrap() >= r["path_length_m"].as_f64().unwrap());
    // A one-iteration RRT is reported as out of budget, not hidden.
    let r = ok_json(&[
        "plan",
        "--map",
        "builtin:paper-30b",
        "--planner",
        "rrt",
        "--max-iterations",
        "1",
        "--json",
    ]);
    assert_eq!(r["found"], false);
    assert_eq!(r["status"], "budget_exhausted");
    fails_with(
        &[
            "plan",
            "--map",
            "builtin:paper-20",
            "--planner",
            "ant-colony",
            "--ants",
            "0",
        ],
        &["ants"],
    );
    fails_with(
        &[
            "plan",
            "--map",
            "builtin:paper-20",
            "--planner",
            "rrt",
            "--goal-bias",
            "2",
        ],
        &["goal_bias"],
    );
}

#[test]
fn simulate_ac_apf_is_deterministic_per_seed() {
    let args = [
        "simulate",
        "--scenario",
        "builtin:paper-20",
        "--algorithm",
        "ac-apf",
        "--seed",
        "2",
        "--json",
    ];
    let a = ok_json(&args);
    let b = ok_json(&args);
    assert_eq!(a["algorithm"], "ac-apf");
    for key in [
        "outcome",
        "outcome_time_s",
        "path_length_m",
        "dno_m",
        "control_cycles",
    ] {
        assert_eq!(a[key], b[key], "{key}");
    }
    assert_eq!(a["invariant_violations"], 0);
}

#[test]
fn plan_jps_has_the_optimal_cost_and_setup_is_reported_apart() {
    let astar = ok_json(&[
        "plan",
        "--map",
        "builtin:paper-20",
        "--planner",
        "astar",
        "--json",
    ]);
    let jps = ok_json(&[
        "plan",
        "--map",
        "builtin:paper-20",
        "--planner",
        "jps",
        "--json",
        "--no-metrics",
    ]);
    assert_eq!(jps["planner"], "jps");
    assert_eq!(jps["found"], true, "{jps}");
    let (a, j) = (
        astar["cost_cells"].as_f64().unwrap(),
        jps["cost_cells"].as_f64().unwrap(),
    );
    assert!((a - j).abs() < 1e-9, "astar {a} vs jps {j}");
    // --no-metrics skips the exact clearance metrics; the length is still reported.
    assert!(jps["dno_m"].is_null(), "{jps}");
    assert!(jps["path_length_m"].as_f64().unwrap() > 0.0);
    for r in [&astar, &jps] {
        let setup = r["setup_ms"].as_f64().unwrap();
        assert!(setup.is_finite() && setup >= 0.0, "{r}");
    }
    assert!(astar["dno_m"].as_f64().is_some());
}
