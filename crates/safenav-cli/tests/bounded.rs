//! The binary on inputs that never end, under a memory limit: each gives a clean one-line error
//! within two seconds (before the bounded reader, `/dev/zero` as a map grew to 4.6 GB in 8 s and
//! a FIFO blocked forever). And a long route on the real warehouse map is not cut off by a fixed
//! default time limit.
#![cfg(unix)]

use std::os::unix::process::CommandExt as _;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_safenav")
}

fn data(rel: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data")
        .join(rel)
}

/// Address-space limit of every run: far below what reading `/dev/zero` to its end would take,
/// far above what the binary needs for a small map.
const MEMORY_LIMIT_BYTES: u64 = 512 << 20;

/// Longest a run on an unbounded input may take.
const ANSWER_WITHIN: Duration = Duration::from_secs(2);

struct Run {
    code: Option<i32>,
    stderr: String,
    stdout: String,
    elapsed: Duration,
}

/// Runs the binary in `dir` under [`MEMORY_LIMIT_BYTES`]; kills it (and fails) after 20 s.
fn run_limited(dir: &Path, args: &[&str]) -> Run {
    let mut cmd = Command::new(bin());
    cmd.args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    // SAFETY: only async-signal-safe setrlimit between fork and exec.
    unsafe {
        cmd.pre_exec(|| {
            let lim = libc::rlimit {
                rlim_cur: MEMORY_LIMIT_BYTES as libc::rlim_t,
                rlim_max: MEMORY_LIMIT_BYTES as libc::rlim_t,
            };
            if libc::setrlimit(libc::RLIMIT_AS, &lim) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    let started = Instant::now();
    let mut child = cmd.spawn().expect("run safenav");
    loop {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        if started.elapsed() > Duration::from_secs(20) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("safenav {args:?} did not return within 20 s");
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let elapsed = started.elapsed();
    let out = child.wait_with_output().unwrap();
    Run {
        code: out.status.code(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        elapsed,
    }
}

fn mkfifo(path: &Path) {
    use std::os::unix::ffi::OsStrExt as _;
    let c = std::ffi::CString::new(path.as_os_str().as_bytes()).unwrap();
    // SAFETY: `c` is a valid NUL-terminated path for the duration of the call.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0);
}

#[test]
fn unbounded_inputs_get_a_clean_error_quickly_under_a_memory_limit() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // The control: a real map plans fine under the same limit, so the errors below are the
    // reader's refusals, not the limit's.
    let control = run_limited(d, &["plan", "--map", "builtin:paper-20", "--json"]);
    assert_eq!(control.code, Some(0), "{}", control.stderr);
    assert!(
        control.stdout.contains("\"found\":true"),
        "{}",
        control.stdout
    );

    mkfifo(&d.join("fifo.pgm"));
    mkfifo(&d.join("fifo.toml"));
    std::os::unix::fs::symlink("/dev/zero", d.join("zero.pgm")).unwrap();
    std::os::unix::fs::symlink("/dev/urandom", d.join("random.png")).unwrap();
    std::os::unix::fs::symlink("/dev/zero", d.join("zero.txt")).unwrap();
    let yaml = "resolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    std::fs::write(d.join("zero.yaml"), format!("image: /dev/zero\n{yaml}")).unwrap();
    std::fs::write(d.join("fifo.yaml"), format!("image: fifo.pgm\n{yaml}")).unwrap();
    std::fs::write(
        d.join("zero-map.toml"),
        "name = \"z\"\n[map]\nfile = \"zero.txt\"\n",
    )
    .unwrap();
    // Sparse files just over the caps: refused from the metadata, nothing allocated.
    std::fs::File::create(d.join("big.txt"))
        .unwrap()
        .set_len((16 << 20) + 1)
        .unwrap();
    std::fs::File::create(d.join("huge.png"))
        .unwrap()
        .set_len(3 << 30)
        .unwrap();
    std::fs::copy(data("movingai/dao/arena.map"), d.join("arena.map")).unwrap();
    mkfifo(&d.join("fifo.scen"));

    for (args, needle) in [
        (&["plan", "--map", "fifo.pgm"][..], "fifo.pgm: is a FIFO"),
        (
            &["plan", "--map", "zero.pgm"],
            "zero.pgm: is a character device",
        ),
        (
            &["plan", "--map", "random.png"],
            "random.png: is a character device",
        ),
        (
            &["plan", "--map", "zero.txt"],
            "zero.txt: is a character device",
        ),
        (
            &["plan", "--map", "zero.yaml"],
            "/dev/zero: is a character device",
        ),
        (&["plan", "--map", "fifo.yaml"], "fifo.pgm: is a FIFO"),
        (
            &["simulate", "--scenario", "fifo.toml"],
            "fifo.toml: is a FIFO",
        ),
        (
            &["simulate", "--scenario", "zero-map.toml"],
            "zero.txt: is a character device",
        ),
        (
            &["plan", "--map", "big.txt"],
            "big.txt: file of 16777217 bytes",
        ),
        (
            &["plan", "--map", "huge.png"],
            "huge.png: file of 3221225472 bytes",
        ),
        (
            &["movingai", "--map", "arena.map", "--scen", "fifo.scen"],
            "fifo.scen: is a FIFO",
        ),
    ] {
        let r = run_limited(d, args);
        let line = r.stderr.trim_end();
        assert_eq!(r.code, Some(1), "{args:?}: {line}");
        assert_eq!(line.lines().count(), 1, "{args:?}: {line}");
        assert!(line.starts_with("safenav: error: "), "{args:?}: {line}");
        assert!(
            line.contains(needle),
            "{args:?}: {line:?} should say {needle:?}"
        );
        assert!(
            r.elapsed < ANSWER_WITHIN,
            "{args:?} took {:?} (more than {ANSWER_WITHIN:?})",
            r.elapsed
        );
    }
}

#[test]
fn outputs_are_complete_or_absent() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("figs");
    let r = run_limited(
        dir.path(),
        &[
            "plan",
            "--map",
            "builtin:paper-20",
            "--out",
            "figs",
            "--json",
        ],
    );
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    // Only the finished files: no temporary file left beside them.
    assert_eq!(names, ["plan.png", "plan.svg"]);
    let svg = std::fs::read_to_string(out.join("plan.svg")).unwrap();
    assert!(svg.trim_end().ends_with("</svg>"), "SVG is complete");
    let png = std::fs::read(out.join("plan.png")).unwrap();
    assert!(
        png.ends_with(&[0xAE, 0x42, 0x60, 0x82]),
        "PNG ends with its IEND chunk"
    );
    // An output that cannot be written names the path and leaves nothing under the final name.
    std::fs::remove_file(out.join("plan.png")).unwrap();
    std::fs::create_dir(out.join("plan.png")).unwrap();
    let r = run_limited(
        dir.path(),
        &[
            "plan",
            "--map",
            "builtin:paper-20",
            "--out",
            "figs",
            "--json",
        ],
    );
    assert_eq!(r.code, Some(1));
    assert!(
        r.stderr.contains("figs/plan.png: cannot write"),
        "{}",
        r.stderr
    );
    let leftovers: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

/// The case: the real warehouse map (0.03 m cells, 1000 x 1600), a 0.2 m robot from cell
/// (100, 100) to (900, 1500), static. With the fixed 120 s limit it timed out after about 40 m
/// of a ~67 m route while still making progress.
#[test]
fn a_long_route_on_the_warehouse_map_is_not_cut_off() {
    let dir = tempfile::tempdir().unwrap();
    let yaml = data("ros/warehouse.yaml");
    std::fs::write(
        dir.path().join("warehouse.toml"),
        format!(
            "name = \"warehouse\"\n[map]\nfile = {:?}\n[start]\ncell = [100, 100]\n[goal]\ncell = [900, 1500]\n[robot]\nradius_m = 0.2\n",
            yaml.display().to_string()
        ),
    )
    .unwrap();
    let out = Command::new(bin())
        .args([
            "simulate",
            "--scenario",
            "warehouse.toml",
            "--static-only",
            "--json",
        ])
        .current_dir(dir.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let limit = &json["time_limit"];
    assert_eq!(limit["source"], "route", "{json}");
    let route = limit["route_length_m"].as_f64().unwrap();
    assert!((60.0..75.0).contains(&route), "route {route} m");
    let max_time = limit["max_time_s"].as_f64().unwrap();
    // 3 x route / v_max (1 m/s) + 60 s.
    assert!((max_time - (3.0 * route + 60.0)).abs() < 1e-9, "{max_time}");
    assert_eq!(json["outcome"], "reached", "{json}");
    assert!(json["outcome_time_s"].as_f64().unwrap() < max_time);
    assert!(
        json["distance_to_goal_m"].as_f64().unwrap() <= 0.1 + 1e-9,
        "{json}"
    );
}

/// A timeout reports what was still to go: the same map and route with the scenario's own short
/// limit.
#[test]
fn a_timeout_reports_the_distance_still_to_go() {
    let dir = tempfile::tempdir().unwrap();
    let yaml = data("ros/warehouse.yaml");
    std::fs::write(
        dir.path().join("warehouse.toml"),
        format!(
            "name = \"warehouse\"\n[map]\nfile = {:?}\n[start]\ncell = [100, 100]\n[goal]\ncell = [900, 1500]\n[robot]\nradius_m = 0.2\n[simulation]\nmax_time_s = 30\n",
            yaml.display().to_string()
        ),
    )
    .unwrap();
    let out = Command::new(bin())
        .args([
            "simulate",
            "--scenario",
            "warehouse.toml",
            "--static-only",
            "--json",
        ])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["outcome"], "timeout", "{json}");
    assert_eq!(json["time_limit"]["source"], "scenario");
    assert_eq!(json["time_limit"]["max_time_s"], 30.0);
    let driven = json["path_length_m"].as_f64().unwrap();
    let remaining = json["remaining_route_m"].as_f64().unwrap();
    let straight = json["distance_to_goal_m"].as_f64().unwrap();
    // About 67 m of route: what was driven plus what is left is roughly the route, and the
    // straight line is shorter than the rest of the route.
    assert!(driven > 5.0, "{json}");
    assert!(
        (55.0..80.0).contains(&(driven + remaining)),
        "{driven} + {remaining}"
    );
    assert!(straight <= remaining + 1e-9, "{straight} vs {remaining}");
}
