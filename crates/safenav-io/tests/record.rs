//! The recording module in-process: recording changes no result, the JSON schema of
//! `/nav/cycle` declares exactly the fields written, addresses and speeds are validated, and
//! times are simulated time from the fixed epoch. (The files themselves are read back with the
//! Python `mcap` reader in crates/safenav-cli/tests/recording.rs.)

use safenav::{NavAlgorithm, Profile};
use safenav_io::{
    CycleRecord, Pacer, RECORDING_EPOCH_S, RecordError, RecordOptions, Recording, RunOptions,
    TOPICS, cycle_json_schema, load_builtin_scenario, log_time_ns, parse_live_addr,
    record_scenario, run_scenario,
};

fn options(algorithm: NavAlgorithm) -> RunOptions {
    RunOptions {
        algorithm,
        profile: Profile::Safenav,
        seed: 1,
        static_only: false,
    }
}

#[test]
fn recording_changes_no_result() {
    let scenario = load_builtin_scenario("paper-20").unwrap();
    for algorithm in [NavAlgorithm::Fusion, NavAlgorithm::Dwa] {
        let plain = run_scenario(&scenario, &options(algorithm)).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.mcap");
        let mut rec = Recording::open(Some(&path), None, RecordOptions::default()).unwrap();
        let recorded = record_scenario(&scenario, &options(algorithm), &mut rec, None).unwrap();
        let (written, live) = rec.finish().unwrap();
        assert!(live.is_none());
        assert_eq!(written.as_deref(), Some(path.as_path()));
        assert_eq!(
            plain.result.outcome, recorded.result.outcome,
            "{algorithm:?}"
        );
        assert_eq!(plain.result.trace, recorded.result.trace, "{algorithm:?}");
        assert_eq!(plain.waypoints, recorded.waypoints);
        let bytes = std::fs::read(&path).unwrap();
        assert!(bytes.starts_with(b"\x89MCAP0\r\n") && bytes.ends_with(b"\x89MCAP0\r\n"));
    }
}

#[test]
fn a_recording_with_no_sink_still_runs() {
    let scenario = load_builtin_scenario("paper-20").unwrap();
    let mut rec = Recording::open(None, None, RecordOptions::default()).unwrap();
    let out = record_scenario(&scenario, &options(NavAlgorithm::Fusion), &mut rec, None).unwrap();
    assert_eq!(out.result.outcome.name(), "reached");
    assert_eq!(rec.finish().unwrap().0, None);
}

#[test]
fn the_cycle_schema_declares_exactly_the_fields_written() {
    let schema: serde_json::Value = serde_json::from_str(&cycle_json_schema()).unwrap();
    let declared: std::collections::BTreeSet<String> = schema["properties"]
        .as_object()
        .unwrap()
        .keys()
        .cloned()
        .collect();
    let record = CycleRecord {
        t_s: 0.1,
        cycle: 1,
        status: "driving",
        v_m_s: 0.1,
        omega_rad_s: 0.0,
        state_v_m_s: 0.0,
        state_omega_rad_s: 0.0,
        weight_mode: None,
        condition_1: None,
        condition_2: None,
        condition_3: None,
        weight_heading: None,
        weight_velocity: None,
        weight_obstacle: None,
        weight_global: None,
        score_heading: None,
        score_velocity: None,
        score_obstacle: None,
        score_global: None,
        score_total: None,
        samples: 0,
        admissible_samples: 0,
        local_goal_index: None,
        clearance_walls_m: 1.0,
        clearance_moving_m: None,
        moving_obstacles: 0,
        replans: 0,
        compute_time_ms: 0.0,
    };
    let written: std::collections::BTreeSet<String> = serde_json::to_value(&record)
        .unwrap()
        .as_object()
        .unwrap()
        .keys()
        .cloned()
        .collect();
    assert_eq!(declared, written);
}

#[test]
fn the_channel_list_has_unique_topics_and_the_documented_schemas() {
    let topics: std::collections::BTreeSet<_> = TOPICS.iter().map(|t| t.name).collect();
    assert_eq!(topics.len(), TOPICS.len());
    for t in TOPICS {
        assert!(
            t.schema.starts_with("foxglove.") || t.schema == "safenav.Cycle",
            "{t:?}"
        );
    }
    // The README's table lists every channel.
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md")).unwrap();
    for t in TOPICS {
        assert!(
            readme.contains(&format!("| `{}` |", t.name)),
            "README lacks {}",
            t.name
        );
    }
}

#[test]
fn times_are_simulated_time_from_the_fixed_epoch() {
    let epoch = RECORDING_EPOCH_S * 1_000_000_000;
    assert_eq!(log_time_ns(0.0), epoch);
    assert_eq!(log_time_ns(0.1), epoch + 100_000_000);
    assert_eq!(log_time_ns(f64::NAN), epoch);
    assert_eq!(log_time_ns(-1.0), epoch);
    let mut last = 0;
    for k in 0..10_000 {
        let t = log_time_ns(k as f64 * 0.1);
        assert!(t >= last);
        last = t;
    }
}

#[test]
fn live_addresses_and_speeds_are_validated() {
    assert_eq!(
        parse_live_addr("127.0.0.1:8765").unwrap(),
        ("127.0.0.1".into(), 8765)
    );
    assert_eq!(parse_live_addr("[::1]:9000").unwrap(), ("::1".into(), 9000));
    assert_eq!(
        parse_live_addr("localhost:0").unwrap(),
        ("localhost".into(), 0)
    );
    for bad in [
        "8765",
        "127.0.0.1",
        "127.0.0.1:99999",
        ":8765",
        "example.com:80",
        "1.2.3.4:x",
    ] {
        let e = parse_live_addr(bad).unwrap_err();
        assert!(matches!(e, RecordError::BadAddress { .. }), "{bad}: {e}");
        assert!(e.to_string().contains(bad), "{e}");
    }
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(Pacer::new(bad), Err(RecordError::BadSpeed { .. })));
    }
    assert!(Pacer::new(2.0).is_ok());
}

#[test]
fn a_directory_or_missing_folder_is_refused_before_anything_runs() {
    let dir = tempfile::tempdir().unwrap();
    let e = Recording::open(Some(dir.path()), None, RecordOptions::default()).unwrap_err();
    assert!(
        e.to_string().contains(&dir.path().display().to_string()),
        "{e}"
    );
    let missing = dir.path().join("nope/run.mcap");
    let e = Recording::open(Some(&missing), None, RecordOptions::default()).unwrap_err();
    assert!(
        e.to_string().contains(&missing.display().to_string()),
        "{e}"
    );
    // Nothing was left behind.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}
