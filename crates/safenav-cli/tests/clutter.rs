//! `safenav bench clutter` on a few fields (simulation-heavy: run with `--release`), the
//! replay of a run through `safenav clutter` + `simulate`, and the `--no-prior-map` options of
//! `bench soak` and `bench maps`.

use std::path::Path;
use std::process::{Command, Output};

use serde_json::Value;

fn safenav(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_safenav"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run safenav")
}

fn json(dir: &Path, args: &[&str]) -> Value {
    let out = safenav(dir, args);
    assert!(
        out.status.success(),
        "safenav {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

const OUTCOMES: [&str; 6] = [
    "reached",
    "collision",
    "stuck",
    "timeout",
    "aborted",
    "error",
];

/// The CSV's rows as (header name -> value) maps.
fn csv_rows(text: &str) -> Vec<std::collections::HashMap<String, String>> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            assert_eq!(cells.len(), header.len(), "{l}");
            header
                .iter()
                .zip(cells)
                .map(|(h, c)| (h.to_string(), c.to_string()))
                .collect()
        })
        .collect()
}

#[test]
fn bench_clutter_counts_every_run_per_algorithm_and_mode() {
    let dir = tempfile::tempdir().unwrap();
    let r = json(
        dir.path(),
        &[
            "bench", "clutter", "--fields", "3", "--seed", "7", "--json", "--out", "a",
        ],
    );
    assert_eq!(r["fields"], 3);
    assert_eq!(r["profile"], "safenav");
    let groups = r["groups"].as_array().unwrap();
    let keys: Vec<(String, String)> = groups
        .iter()
        .map(|g| {
            (
                g["algorithm"].as_str().unwrap().to_string(),
                g["mode"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    let want: Vec<(String, String)> = [
        ("fusion", "map"),
        ("fusion", "no-map"),
        ("astar-dwa", "map"),
        ("astar-dwa", "no-map"),
    ]
    .iter()
    .map(|(a, m)| (a.to_string(), m.to_string()))
    .collect();
    assert_eq!(keys, want);
    for g in groups {
        let total: u64 = OUTCOMES.iter().map(|k| g[k].as_u64().unwrap()).sum();
        assert_eq!(total, 3, "{g}");
        assert_eq!(g["runs"], 3, "{g}");
        assert!(
            g["stuck_within_20mm"].as_u64().unwrap() <= g["stuck"].as_u64().unwrap(),
            "{g}"
        );
        assert_eq!(g["error"], 0, "{r}");
        assert_eq!(g["invariant_violations"], 0, "{r}");
        let pct = g["reached_pct"].as_f64().unwrap();
        assert!(
            (pct - 100.0 * g["reached"].as_f64().unwrap() / 3.0).abs() < 1e-9,
            "{g}"
        );
        let (p50, p99, max) = (
            g["cycle_ms_p50_median"].as_f64().unwrap(),
            g["cycle_ms_p99_max"].as_f64().unwrap(),
            g["cycle_ms_max"].as_f64().unwrap(),
        );
        assert!(0.0 < p50 && p50 <= max && p99 <= max, "{g}");
        // The thread CPU time of the same cycles: on Linux always measured; each cycle's CPU
        // interval is read inside its wall-clock one.
        if cfg!(target_os = "linux") {
            let (cpu_p99, cpu_max) = (
                g["cycle_cpu_ms_p99_max"].as_f64().unwrap(),
                g["cycle_cpu_ms_max"].as_f64().unwrap(),
            );
            assert!(
                0.0 < cpu_p99 && cpu_p99 <= cpu_max && cpu_max <= max + 1e-3,
                "{g}"
            );
        }
        let failed = 3 - g["reached"].as_u64().unwrap();
        assert_eq!(
            g["first_failed_field_seeds"].as_array().unwrap().len() as u64,
            failed,
            "{g}"
        );
    }
    // One CSV row per run, every field in every (algorithm, mode); the jobs do not change it.
    let csv = std::fs::read_to_string(dir.path().join("a/clutter-runs.csv")).unwrap();
    let rows = csv_rows(&csv);
    assert_eq!(rows.len(), 12);
    for row in &rows {
        assert!(OUTCOMES.contains(&row["outcome"].as_str()), "{row:?}");
        let gap: f64 = row["end_gap_m"].parse().unwrap();
        // No collision: the footprint ends off every block.
        if row["outcome"] != "collision" {
            assert!(gap >= 0.0, "{row:?}");
        }
        let d: f64 = row["density"].parse().unwrap();
        assert!((d - 0.12).abs() < 0.01, "{row:?}");
    }
    json(
        dir.path(),
        &[
            "bench", "clutter", "--fields", "3", "--seed", "7", "--json", "--out", "b", "--jobs",
            "1",
        ],
    );
    let again = std::fs::read_to_string(dir.path().join("b/clutter-runs.csv")).unwrap();
    assert_eq!(csv, again, "the CSV depends on --jobs");
}

#[test]
fn a_bench_row_replays_through_safenav_clutter_and_simulate() {
    let dir = tempfile::tempdir().unwrap();
    json(
        dir.path(),
        &[
            "bench",
            "clutter",
            "--fields",
            "1",
            "--seed",
            "3",
            "--algorithm",
            "fusion",
            "--json",
        ],
    );
    let csv =
        std::fs::read_to_string(dir.path().join("out/bench-clutter/clutter-runs.csv")).unwrap();
    let rows = csv_rows(&csv);
    assert_eq!(rows.len(), 2);
    let seed = rows[0]["field_seed"].clone();
    let out = safenav(dir.path(), &["clutter", "--seed", &seed, "--out", "field"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for row in &rows {
        let toml = format!("field/clutter-{seed}-{}.toml", row["mode"]);
        let sim = json(
            dir.path(),
            &["simulate", "--scenario", &toml, "--seed", &seed, "--json"],
        );
        assert_eq!(sim["outcome"].as_str().unwrap(), row["outcome"], "{toml}");
        assert_eq!(
            format!("{:.1}", sim["outcome_time_s"].as_f64().unwrap()),
            row["outcome_time_s"],
            "{toml}"
        );
        assert_eq!(sim["sensor_range_m"], 2.5);
    }
    // The no-map scenario: an all-free map, every block of the field unmapped.
    let field_map =
        std::fs::read_to_string(dir.path().join(format!("field/clutter-{seed}.txt"))).unwrap();
    let empty = std::fs::read_to_string(dir.path().join(format!("field/clutter-{seed}-empty.txt")))
        .unwrap();
    assert!(!empty.contains('#'));
    assert_eq!(field_map.len(), empty.len());
    let blocks = field_map.matches('#').count();
    let s = safenav_io::load_scenario(dir.path().join(format!("field/clutter-{seed}-no-map.toml")))
        .unwrap();
    assert_eq!(s.unmapped_cells.len(), blocks);
    assert_eq!(s.robot_radius_m, 0.2);
    assert_eq!(s.robot.max_speed_m_s, Some(0.5));
    assert_eq!(s.robot.max_omega_deg_s, Some(90.0));
}

#[test]
fn bad_clutter_arguments_name_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    for (args, needle) in [
        (&["bench", "clutter", "--density", "0.9"][..], "density"),
        (&["bench", "clutter", "--fields", "0"][..], "--fields"),
        (
            &["bench", "clutter", "--jobs", "0", "--fields", "1"][..],
            "--jobs",
        ),
        (
            &["clutter", "--seed", "1", "--density", "nan", "--out", "x"][..],
            "density",
        ),
    ] {
        let out = safenav(dir.path(), args);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn soak_without_a_prior_map_says_so_and_counts_every_run() {
    let dir = tempfile::tempdir().unwrap();
    let r = json(
        dir.path(),
        &[
            "bench",
            "soak",
            "--runs",
            "6",
            "--seed",
            "5",
            "--no-prior-map",
            "--json",
        ],
    );
    assert_eq!(r["prior_map"], false);
    for p in ["safenav", "paper"] {
        let total: u64 = OUTCOMES.iter().map(|k| r[p][k].as_u64().unwrap()).sum();
        assert_eq!(total, 6, "{r}");
        assert_eq!(r[p]["error"], 0, "{r}");
    }
    let with = json(dir.path(), &["bench", "soak", "--runs", "1", "--json"]);
    assert_eq!(with["prior_map"], true);
}

#[test]
fn maps_without_a_prior_map_runs_only_the_navigators() {
    let dir = tempfile::tempdir().unwrap();
    let map = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/ros/TenByTen.yaml");
    let out = safenav(
        dir.path(),
        &[
            "bench",
            "maps",
            "--map",
            map.to_str().unwrap(),
            "--pairs",
            "1",
            "--no-prior-map",
            "--out",
            "m",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report = std::fs::read_to_string(dir.path().join("m/report.md")).unwrap();
    assert!(report.contains("--no-prior-map"), "{report}");
    let csv = std::fs::read_to_string(dir.path().join("m/maps.csv")).unwrap();
    let mut algorithms: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(3).unwrap())
        .collect();
    assert_eq!(
        algorithms.len(),
        6,
        "3 navigators x 2 profiles x 1 pair:\n{csv}"
    );
    algorithms.sort_unstable();
    algorithms.dedup();
    assert_eq!(algorithms, ["ac-apf", "astar-dwa", "fusion"], "{csv}");
}
