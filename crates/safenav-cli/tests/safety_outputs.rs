//! The safety measures of issue 10 in every output: `simulate --json`, `trace.csv`,
//! `bench soak --json`, and the new built-ins in `safenav scenarios`.

use std::process::{Command, Output};

use serde_json::Value;

fn safenav(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_safenav"))
        .args(args)
        .output()
        .expect("run safenav")
}

fn ok_json(args: &[&str]) -> Value {
    let o = safenav(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("one JSON object")
}

#[test]
fn simulate_json_and_trace_report_gaps_kinds_and_near_misses() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sim");
    let a = ok_json(&[
        "simulate",
        "--scenario",
        "builtin:paper-20",
        "--seed",
        "1",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    let radius = 0.05;
    let dno = a["dno_m"].as_f64().unwrap();
    let gap = a["min_wall_gap_m"].as_f64().unwrap();
    assert!((gap - (dno - radius).max(0.0)).abs() < 1e-12, "{a}");
    let planned = a["planned_wall_gap_m"].as_f64().unwrap();
    assert!((planned - (a["planned_dno_m"].as_f64().unwrap() - radius)).abs() < 1e-12);
    let dyn_gap = a["min_dynamic_gap_m"].as_f64().unwrap();
    let dyn_dist = a["min_dynamic_distance_m"].as_f64().unwrap();
    assert!(
        (dyn_gap - (dyn_dist - radius).max(0.0)).abs() < 1e-12,
        "{a}"
    );
    assert_eq!(
        a["clearance_margin_m"].as_f64(),
        Some(0.05),
        "the safenav profile's margin"
    );
    let nm = a["near_misses"].as_u64().unwrap();
    let (ns, nd) = (
        a["near_misses_static"].as_u64().unwrap(),
        a["near_misses_dynamic"].as_u64().unwrap(),
    );
    assert!(nm <= ns + nd && nm >= ns.max(nd), "{a}");
    match a["outcome"].as_str().unwrap() {
        "collision" => {
            let k = a["collision_kind"].as_str().unwrap();
            assert!(["moving_into", "hit_at_rest"].contains(&k));
            assert_eq!(a["collision"]["kind"], k);
            assert!(a["collision"]["robot_speed_m_s"].as_f64().is_some());
        }
        _ => {
            assert!(
                a["collision_kind"].is_null() && a["collision"].is_null(),
                "{a}"
            );
        }
    }
    let trace = std::fs::read_to_string(out.join("trace.csv")).unwrap();
    let mut lines = trace.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let (cl, wg, dg) = (col("clearance_m"), col("wall_gap_m"), col("dynamic_gap_m"));
    let mut min_row_gap = f64::INFINITY;
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        let c: f64 = f[cl].parse().unwrap();
        let w: f64 = f[wg].parse().unwrap();
        assert!((w - (c - radius).max(0.0)).abs() < 2e-4, "{line}");
        assert!(!f[dg].is_empty(), "a moving obstacle: a gap every row");
        min_row_gap = min_row_gap.min(w);
    }
    // The per-row (sampled) gaps never go below the exact continuous minimum.
    assert!(min_row_gap >= gap - 1e-4, "{min_row_gap} < {gap}");
}

#[test]
fn static_runs_have_no_dynamic_gap() {
    let a = ok_json(&[
        "simulate",
        "--scenario",
        "builtin:paper-30a",
        "--static-only",
        "--profile",
        "paper",
        "--json",
    ]);
    assert!(a["min_dynamic_gap_m"].is_null(), "{a}");
    assert_eq!(
        a["clearance_margin_m"].as_f64(),
        Some(0.0),
        "the paper profile's margin"
    );
    assert_eq!(a["near_misses"], 0);
}

#[test]
fn soak_counts_collisions_by_kind() {
    let a = ok_json(&["bench", "soak", "--runs", "12", "--seed", "3", "--json"]);
    for p in ["safenav", "paper"] {
        let c = &a[p];
        let (col, mi, har) = (
            c["collision"].as_u64().unwrap(),
            c["moving_into"].as_u64().unwrap(),
            c["hit_at_rest"].as_u64().unwrap(),
        );
        assert_eq!(col, mi + har, "{p}: {c}");
        assert!(c["near_misses"].as_u64().is_some());
        assert!(c["runs_with_near_misses"].as_u64().unwrap() <= 12);
        assert!(c.get("min_wall_gap_m").is_some() && c.get("min_dynamic_gap_m").is_some());
        assert!(c["first_moving_into"].as_array().unwrap().len() as u64 <= mi.min(5));
    }
    let o = safenav(&["bench", "soak", "--runs", "2", "--seed", "3"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("moving_into") && text.contains("hit_at_rest"),
        "{text}"
    );
}

#[test]
fn scenarios_lists_the_safe_driving_builtins_and_their_reverses() {
    let o = safenav(&["scenarios"]);
    let text = String::from_utf8_lossy(&o.stdout);
    for n in [
        "corridor-head-on",
        "doorway-patrol",
        "overtaking",
        "two-crossers",
    ] {
        assert!(text.contains(&format!("builtin:{n} ")), "{text}");
        assert!(text.contains(&format!("builtin:{n}-reverse ")), "{text}");
    }
    let a = ok_json(&[
        "simulate",
        "--scenario",
        "builtin:corridor-head-on-reverse",
        "--json",
    ]);
    assert_eq!(a["moving_obstacles"], 1);
}
