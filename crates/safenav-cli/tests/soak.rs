//! `safenav bench soak` as CI runs it (a small N), and the per-cycle compute statistics that
//! `simulate --json` reports.

use std::process::Command;

use serde_json::Value;

fn json(args: &[&str]) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_safenav"))
        .args(args)
        .output()
        .expect("run safenav");
    assert!(
        out.status.success(),
        "safenav {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

/// Everything but the wall-clock fields.
fn counts(v: &Value) -> Value {
    let mut v = v.clone();
    let o = v.as_object_mut().unwrap();
    o.remove("elapsed_s");
    for p in ["safenav", "paper"] {
        let c = o.get_mut(p).unwrap().as_object_mut().unwrap();
        c.retain(|k, _| !k.starts_with("cycle_ms") && !k.starts_with("cycle_cpu_ms"));
        // The replans between cycles: how many is a count, what they cost is timing.
        let b = c
            .get_mut("between_cycles")
            .unwrap()
            .as_object_mut()
            .unwrap();
        b.retain(|k, _| k == "work");
    }
    v
}

#[test]
fn soak_counts_every_run_in_both_profiles_without_violations() {
    let r = json(&["bench", "soak", "--runs", "10", "--seed", "3", "--json"]);
    assert_eq!(r["runs"], 10);
    assert_eq!(r["algorithm"], "fusion");
    for p in ["safenav", "paper"] {
        let c = &r[p];
        let total: u64 = [
            "reached",
            "collision",
            "stuck",
            "timeout",
            "aborted",
            "error",
        ]
        .iter()
        .map(|k| c[k].as_u64().unwrap())
        .sum();
        assert_eq!(total, 10, "{p}: {c}");
        assert_eq!(c["error"], 0, "{r}");
        assert_eq!(c["aborted"], 0, "{r}");
        let (p50, p99, max) = (
            c["cycle_ms_p50_median"].as_f64().unwrap(),
            c["cycle_ms_p99_max"].as_f64().unwrap(),
            c["cycle_ms_max"].as_f64().unwrap(),
        );
        assert!(0.0 < p50 && p50 <= max && p99 <= max, "{c}");
        // The thread CPU time of the same cycles: on Linux always measured; each cycle's CPU
        // interval is read inside its wall-clock one.
        if cfg!(target_os = "linux") {
            let (cpu_p99, cpu_max) = (
                c["cycle_cpu_ms_p99_max"].as_f64().unwrap(),
                c["cycle_cpu_ms_max"].as_f64().unwrap(),
            );
            assert!(
                0.0 < cpu_p99 && cpu_p99 <= cpu_max && cpu_max <= max + 1e-3,
                "{c}"
            );
        }
    }
    assert_eq!(r["invariant_violations"]["count"], 0, "{r}");
    assert_eq!(r["invariant_violations"]["first"], serde_json::json!([]));
    let layouts: u64 = r["layouts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .sum();
    assert_eq!(layouts, 10);
}

#[test]
fn soak_results_do_not_depend_on_the_thread_count() {
    let one = json(&[
        "bench",
        "soak",
        "--runs",
        "6",
        "--seed",
        "9",
        "--threads",
        "1",
        "--json",
    ]);
    let two = json(&[
        "bench",
        "soak",
        "--runs",
        "6",
        "--seed",
        "9",
        "--threads",
        "2",
        "--json",
    ]);
    assert_eq!(counts(&one), counts(&two));
    let other = json(&["bench", "soak", "--runs", "6", "--seed", "10", "--json"]);
    assert_eq!(other["runs"], 6);
}

#[test]
fn simulate_reports_per_cycle_p50_p99_max() {
    let r = json(&[
        "simulate",
        "--scenario",
        "builtin:paper-20",
        "--algorithm",
        "fusion",
        "--json",
    ]);
    let get = |k: &str| r[k].as_f64().unwrap_or_else(|| panic!("{k} in {r}"));
    let (p50, p99, max, total) = (
        get("cycle_ms_p50"),
        get("cycle_ms_p99"),
        get("cycle_ms_max"),
        get("local_planning_ms_total"),
    );
    let cycles = r["control_cycles"].as_u64().unwrap();
    assert!(cycles > 10, "{r}");
    assert!(0.0 < p50 && p50 <= p99 && p99 <= max && max <= total, "{r}");
    // Nearest-rank: the total is at least the cycles above the median times the median.
    assert!(total >= p50 * (cycles as f64 / 2.0).floor(), "{r}");
    assert_eq!(r["invariant_violations"], 0);
}
