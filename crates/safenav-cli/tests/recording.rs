//! MCAP recordings and the Foxglove live view, checked end to end through the binary and with
//! readers nobody here wrote (PyPI `mcap` + `mcap-protobuf-support`, `websockets`) in the
//! virtualenv that `.ci/run` creates (`.venv` at the workspace root, or `$SAFENAV_PY_VENV`).
//! Without the virtualenv the Python checks are skipped with a printed reason, except under
//! `CI=true`, where they fail.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn safenav(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_safenav"))
        .args(args)
        .output()
        .expect("run safenav")
}

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The virtualenv's python, or None (skip) when it is missing outside CI.
fn python() -> Option<PathBuf> {
    let venv = std::env::var_os("SAFENAV_PY_VENV")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace().join(".venv"));
    let py = venv.join("bin/python");
    if py.exists() {
        return Some(py);
    }
    let reason = format!(
        "no Python virtualenv at {} (.ci/run creates it: python3 -m venv .venv && .venv/bin/pip install mcap mcap-protobuf-support websockets)",
        venv.display()
    );
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("{reason}");
    }
    eprintln!("skipped: {reason}");
    None
}

fn script(name: &str) -> PathBuf {
    workspace().join("scripts").join(name)
}

/// `simulate --json` with extra arguments: the report.
fn simulate_json(extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["simulate", "--json"];
    args.extend_from_slice(extra);
    let out = safenav(&args);
    assert!(
        out.status.success(),
        "safenav {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

/// Runs scripts/check_mcap.py over `file` with what the simulator itself reported.
fn check_mcap(py: &Path, file: &Path, report: &serde_json::Value, scenario: &str, extra: &[&str]) {
    let out = run_check_mcap(py, file, report, scenario, extra, 0);
    assert!(out.0, "check_mcap.py failed:\n{}", out.1);
}

/// Runs scripts/check_mcap.py; `cycles_off` shifts the expected cycle count (to see the
/// checker fail). Returns (passed, its output).
fn run_check_mcap(
    py: &Path,
    file: &Path,
    report: &serde_json::Value,
    scenario: &str,
    extra: &[&str],
    cycles_off: i64,
) -> (bool, String) {
    let s = if let Some(name) = scenario.strip_prefix("builtin:") {
        safenav_io::load_builtin_scenario(name).unwrap()
    } else {
        safenav_io::load_scenario(scenario).unwrap()
    };
    let options = safenav_io::RunOptions {
        algorithm: safenav::NavAlgorithm::Fusion,
        profile: safenav::Profile::Safenav,
        seed: 1,
        static_only: false,
    };
    let tolerance = safenav_io::prepare_run(&s, &options)
        .unwrap()
        .config
        .goal_tolerance_m;
    let cycles = (report["control_cycles"].as_i64().unwrap() + cycles_off).to_string();
    let outcome = report["outcome"].as_str().unwrap();
    let goal = format!("{},{}", s.goal.x, s.goal.y);
    let tol = tolerance.to_string();
    let mut args = vec![
        script("check_mcap.py").display().to_string(),
        file.display().to_string(),
        "--cycles".into(),
        cycles,
        "--outcome".into(),
        outcome.into(),
        "--goal".into(),
        goal,
        "--tolerance".into(),
        tol,
    ];
    args.extend(extra.iter().map(|s| s.to_string()));
    let out = Command::new(py).args(&args).output().expect("run python");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    eprintln!("{text}");
    (out.status.success(), text)
}

#[test]
fn paper_20_recording_reads_back_with_the_python_mcap_reader() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("run.mcap");
    let f = file.to_str().unwrap();
    let report = simulate_json(&[
        "--scenario",
        "builtin:paper-20",
        "--seed",
        "1",
        "--record",
        f,
    ]);
    assert_eq!(report["outcome"], "reached", "{report}");
    assert!(file.exists());
    // No temporary file is left next to it.
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "{names:?}");
    let bytes = std::fs::read(&file).unwrap();
    assert!(bytes.starts_with(b"\x89MCAP0\r\n") && bytes.ends_with(b"\x89MCAP0\r\n"));
    if let Some(py) = python() {
        check_mcap(&py, &file, &report, "builtin:paper-20", &[]);
        // The checker can fail: one cycle off, and without --no-samples on a file that has them.
        let (passed, text) = run_check_mcap(&py, &file, &report, "builtin:paper-20", &[], -1);
        assert!(!passed && text.contains("expected"), "{text}");
        let (passed, text) = run_check_mcap(
            &py,
            &file,
            &report,
            "builtin:paper-20",
            &["--no-samples"],
            0,
        );
        assert!(!passed && text.contains("documented"), "{text}");
    }
}

#[test]
fn no_samples_leaves_the_samples_channel_out() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("run.mcap");
    let f = file.to_str().unwrap();
    let report = simulate_json(&[
        "--scenario",
        "builtin:paper-20",
        "--seed",
        "1",
        "--record",
        f,
        "--no-samples",
    ]);
    let with = dir.path().join("with.mcap");
    simulate_json(&[
        "--scenario",
        "builtin:paper-20",
        "--seed",
        "1",
        "--record",
        with.to_str().unwrap(),
    ]);
    let (small, big) = (
        std::fs::metadata(&file).unwrap().len(),
        std::fs::metadata(&with).unwrap().len(),
    );
    eprintln!("recording sizes: {small} bytes without samples, {big} with");
    assert!(small < big);
    if let Some(py) = python() {
        check_mcap(&py, &file, &report, "builtin:paper-20", &["--no-samples"]);
    }
}

#[test]
fn two_runs_of_the_same_scenario_and_seed_give_byte_identical_recordings() {
    let dir = tempfile::tempdir().unwrap();
    let mut files = Vec::new();
    for name in ["a.mcap", "b.mcap"] {
        let file = dir.path().join(name);
        simulate_json(&[
            "--scenario",
            "builtin:paper-20",
            "--seed",
            "2",
            "--record",
            file.to_str().unwrap(),
            "--record-no-timing",
        ]);
        files.push(std::fs::read(&file).unwrap());
    }
    assert!(files[0].len() > 10_000);
    assert!(
        files[0] == files[1],
        "recordings differ ({} vs {} bytes)",
        files[0].len(),
        files[1].len()
    );
    // With compute times the file differs (they are wall-clock): the option is what makes the
    // files identical, and it changes nothing else of the run.
    let timed = dir.path().join("timed.mcap");
    simulate_json(&[
        "--scenario",
        "builtin:paper-20",
        "--seed",
        "2",
        "--record",
        timed.to_str().unwrap(),
    ]);
    assert!(std::fs::read(&timed).unwrap() != files[0]);
}

#[test]
fn an_unwritable_record_path_fails_before_the_run_and_names_the_path() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("no/such/folder/run.mcap");
    let t0 = Instant::now();
    let out = safenav(&[
        "simulate",
        "--scenario",
        "builtin:paper-20",
        "--record",
        file.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(file.to_str().unwrap()), "{err}");
    // Nothing ran: no summary on stdout.
    assert!(
        out.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    eprintln!("failed in {:?}: {err}", t0.elapsed());
}

#[test]
fn a_collision_run_still_leaves_a_valid_finalised_recording() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("collision.mcap");
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/collision.toml");
    let scenario = scenario.to_str().unwrap();
    let report = simulate_json(&["--scenario", scenario, "--record", file.to_str().unwrap()]);
    assert_eq!(report["outcome"], "collision", "{report}");
    let bytes = std::fs::read(&file).unwrap();
    assert!(bytes.ends_with(b"\x89MCAP0\r\n"), "not finalised");
    if let Some(py) = python() {
        check_mcap(&py, &file, &report, scenario, &[]);
    }
}

/// Starts `simulate --live ADDR`, returns the child and the address it printed.
fn start_live(addr: &str, extra: &[&str]) -> (std::process::Child, String) {
    let mut args = vec!["simulate", "--scenario", "builtin:paper-20", "--live", addr];
    args.extend_from_slice(extra);
    let mut child = Command::new(env!("CARGO_BIN_EXE_safenav"))
        .args(&args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn safenav --live");
    let stderr = child.stderr.take().unwrap();
    let mut lines = BufReader::new(stderr).lines();
    let line = lines
        .next()
        .expect("a first line on stderr")
        .expect("utf-8");
    // Keep draining stderr so the child never blocks on a full pipe.
    std::thread::spawn(move || for _ in lines {});
    let url = line
        .split_whitespace()
        .find(|w| w.starts_with("ws://"))
        .unwrap_or_else(|| panic!("no ws:// address in {line:?}"))
        .to_string();
    (child, url)
}

fn wait_exit(
    child: &mut std::process::Child,
    timeout: Duration,
) -> Option<std::process::ExitStatus> {
    let t0 = Instant::now();
    while t0.elapsed() < timeout {
        if let Some(s) = child.try_wait().unwrap() {
            return Some(s);
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    None
}

#[test]
fn a_websocket_client_gets_server_info_advertisements_and_poses() {
    let Some(py) = python() else { return };
    // Port 0: the OS picks a free loopback port; safenav prints it.
    let (mut child, url) = start_live("127.0.0.1:0", &["--speed", "2"]);
    let pid = child.id().to_string();
    let out = Command::new(&py)
        .args([
            script("check_live.py").to_str().unwrap(),
            &url,
            "--pid",
            &pid,
        ])
        .output()
        .expect("run python");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    eprintln!("{text}");
    // The script stopped the server by its PID; make sure, then reap it.
    let stopped = wait_exit(&mut child, Duration::from_secs(10));
    if stopped.is_none() {
        let _ = child.kill();
        let _ = child.wait();
    }
    assert!(out.status.success(), "check_live.py failed:\n{text}");
    assert!(stopped.is_some(), "the server did not stop on SIGTERM");
}

#[test]
fn live_on_an_address_in_use_says_so_and_exits_1() {
    let taken = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = taken.local_addr().unwrap().to_string();
    let out = safenav(&[
        "simulate",
        "--scenario",
        "builtin:paper-20",
        "--live",
        &addr,
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("in use") && err.contains(&addr), "{err}");
}

#[test]
fn live_help_warns_that_another_address_exposes_the_run() {
    let out = safenav(&["simulate", "--help"]);
    let help = String::from_utf8_lossy(&out.stdout);
    assert!(help.contains("127.0.0.1:8765"), "{help}");
    assert!(help.contains("exposes the run to the network"), "{help}");
}
