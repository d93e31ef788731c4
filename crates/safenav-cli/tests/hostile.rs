//! Hostile input to the `safenav` binary: every bad file and argument exits 1 with one line
//! `safenav: error: ...` naming the file, field or flag (never a panic, exit 101), or gives an
//! honest result. The list of cases also writes `docs/robustness.md` (see
//! `robustness_doc_is_up_to_date`), so the documented messages cannot go stale. A bounded random
//! search over argument combinations runs too (`SAFENAV_FUZZ_CASES` for more).

use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use proptest::prelude::*;

mod hostile_io;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_safenav")
}

fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data")
        .join(rel)
}

fn read_data(rel: &str) -> Vec<u8> {
    std::fs::read(data(rel)).unwrap()
}

/// Longest a single run may take: a hostile argument that makes the binary hang fails the test
/// instead of blocking it.
const RUN_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(60);

fn run_in(dir: &Path, args: &[std::ffi::OsString]) -> Output {
    use std::io::Seek as _;
    let mut stdout = tempfile::tempfile().unwrap();
    let mut stderr = tempfile::tempfile().unwrap();
    let mut child = Command::new(bin())
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(stdout.try_clone().unwrap())
        .stderr(stderr.try_clone().unwrap())
        .spawn()
        .expect("run safenav");
    let started = std::time::Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if started.elapsed() > RUN_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            panic!("safenav {args:?} did not return within {RUN_TIMEOUT:?}");
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    };
    let read = |f: &mut std::fs::File| {
        let mut v = Vec::new();
        f.rewind().unwrap();
        f.read_to_end(&mut v).unwrap();
        v
    };
    Output {
        status,
        stdout: read(&mut stdout),
        stderr: read(&mut stderr),
    }
}

/// What a case must give.
#[derive(Clone, Copy)]
enum Expect {
    /// Exit 1, one line, containing this text.
    Error(&'static str),
    /// Exit 0 (an outcome such as "no path", not an error); report these JSON fields.
    Outcome(&'static [&'static str]),
}

struct Case {
    /// The bad input, in words.
    what: &'static str,
    /// Files to write into the case's directory first (name, bytes).
    files: Vec<(&'static str, Vec<u8>)>,
    /// Things that are not regular files to make there next (FIFOs, symlinks, folders, ...).
    special: Vec<(&'static str, hostile_io::Special)>,
    args: Vec<std::ffi::OsString>,
    expect: Expect,
}

fn case(what: &'static str, args: &str, expect: Expect) -> Case {
    Case {
        special: Vec::new(),
        what,
        files: Vec::new(),
        args: args.split_whitespace().map(Into::into).collect(),
        expect,
    }
}

fn with_file(
    what: &'static str,
    name: &'static str,
    bytes: impl Into<Vec<u8>>,
    args: &str,
    expect: Expect,
) -> Case {
    Case {
        files: vec![(name, bytes.into())],
        ..case(what, args, expect)
    }
}

const PLAN: &str = "plan --map builtin:paper-20";
const TEN_YAML: &str = "image: TenByTen.pgm\nresolution: 1.0\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

fn ros_yaml(key: &str, value: &str) -> Vec<u8> {
    TEN_YAML
        .lines()
        .map(|l| {
            if l.starts_with(&format!("{key}:")) {
                format!("{key}: {value}\n")
            } else {
                format!("{l}\n")
            }
        })
        .collect::<String>()
        .into_bytes()
}

/// A scenario on the paper-20 map (written beside it) with `extra` TOML appended or `replace`d.
fn scenario(extra: &str) -> Vec<u8> {
    format!("name = \"hostile\"\n{extra}\n[map]\nfile = \"paper-20.txt\"\nresolution_m = 0.2\n")
        .into_bytes()
}

fn paper_20_txt() -> Vec<u8> {
    std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-20.txt"))
        .unwrap()
}

fn scenario_case(what: &'static str, toml: Vec<u8>, cmd: &str, expect: Expect) -> Case {
    Case {
        special: Vec::new(),
        what,
        files: vec![("s.toml", toml), ("paper-20.txt", paper_20_txt())],
        args: cmd.split_whitespace().map(Into::into).collect(),
        expect,
    }
}

fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = 0xFFFF_FFFFu32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 == 1 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

fn png_chunk(out: &mut Vec<u8>, kind: &[u8; 4], data: &[u8]) {
    let mut chunk = kind.to_vec();
    chunk.extend_from_slice(data);
    out.extend_from_slice(&(data.len() as u32).to_be_bytes());
    out.extend_from_slice(&chunk);
    out.extend_from_slice(&crc32(&chunk).to_be_bytes());
}

/// A well-formed PNG stream claiming w x h 8-bit grey with an empty IDAT: the size must be
/// refused before any pixel memory is allocated.
fn png_header(w: u32, h: u32) -> Vec<u8> {
    let mut ihdr = w.to_be_bytes().to_vec();
    ihdr.extend_from_slice(&h.to_be_bytes());
    ihdr.extend_from_slice(&[8, 0, 0, 0, 0]);
    let mut b = b"\x89PNG\r\n\x1a\n".to_vec();
    png_chunk(&mut b, b"IHDR", &ihdr);
    png_chunk(&mut b, b"IDAT", &[]);
    png_chunk(&mut b, b"IEND", &[]);
    b
}

fn cases() -> Vec<Case> {
    use Expect::{Error, Outcome};
    let arena = read_data("movingai/dao/arena.map");
    let arena_text = String::from_utf8(arena.clone()).unwrap();
    let ten_pgm = read_data("ros/TenByTen.pgm");
    let mut v = vec![
        // --- command line ---
        case("no subcommand", "", Error("a subcommand is required")),
        case(
            "unknown subcommand",
            "fly",
            Error("unrecognized subcommand"),
        ),
        case(
            "unknown flag",
            "plan --map builtin:paper-20 --bogus",
            Error("--bogus"),
        ),
        case("missing required flag", "plan", Error("--map")),
        case(
            "unknown built-in scenario",
            "plan --map builtin:nope",
            Error("nope"),
        ),
        case(
            "--resolution NaN",
            "plan --map m.map --resolution NaN",
            Error("--resolution"),
        ),
        case(
            "--resolution negative",
            "plan --map m.map --resolution -1",
            Error("--resolution"),
        ),
        case(
            "--resolution zero",
            "plan --map m.map --resolution 0",
            Error("--resolution"),
        ),
        case(
            "--resolution infinite",
            "plan --map m.map --resolution inf",
            Error("--resolution"),
        ),
        case(
            "--safety-distance NaN",
            &format!("{PLAN} --safety-distance NaN"),
            Error("safety_distance_m"),
        ),
        case(
            "--safety-distance negative",
            &format!("{PLAN} --safety-distance -0.2"),
            Error("safety_distance_m"),
        ),
        case(
            "--safety-distance zero",
            &format!("{PLAN} --safety-distance 0"),
            Error("safety_distance_m"),
        ),
        case(
            "--robot-radius negative",
            &format!("{PLAN} --robot-radius -1"),
            Error("robot_radius_m"),
        ),
        case(
            "--robot-radius infinite",
            &format!("{PLAN} --robot-radius inf"),
            Error("robot_radius_m"),
        ),
        case(
            "--robot-radius larger than every clearance",
            &format!("{PLAN} --robot-radius 5"),
            Error("in collision"),
        ),
        case(
            "--weight-a NaN",
            &format!("{PLAN} --weight-a NaN"),
            Error("weight_a"),
        ),
        case(
            "--weight-a negative",
            &format!("{PLAN} --weight-a -1"),
            Error("weight_a"),
        ),
        case(
            "--weight-a with traditional A*",
            &format!("{PLAN} --planner astar --weight-a 1"),
            Error("improved-astar only"),
        ),
        case(
            "--window-d even",
            &format!("{PLAN} --window-d 4"),
            Error("window_d"),
        ),
        case(
            "--window-d too small",
            &format!("{PLAN} --window-d 1"),
            Error("window_d"),
        ),
        case(
            "--window-d negative",
            &format!("{PLAN} --window-d -3"),
            Error("--window-d"),
        ),
        case(
            "--window-d usize::MAX (regression: overflow)",
            &format!("{PLAN} --window-d 18446744073709551615 --json"),
            Outcome(&["found", "status"]),
        ),
        case(
            "--safety-distance 1e300 (regression: window overflow)",
            &format!("{PLAN} --safety-distance 1e300 --json"),
            Outcome(&["found", "status", "safety_window_d"]),
        ),
        case(
            "--max-expansions zero",
            &format!("{PLAN} --max-expansions 0"),
            Error("max_expansions"),
        ),
        case(
            "--max-expansions 1: budget runs out",
            &format!("{PLAN} --max-expansions 1 --json"),
            Outcome(&["found", "status"]),
        ),
        case(
            "--deadline-ms NaN",
            &format!("{PLAN} --deadline-ms NaN"),
            Error("--deadline-ms"),
        ),
        case(
            "--deadline-ms negative",
            &format!("{PLAN} --deadline-ms -5"),
            Error("--deadline-ms"),
        ),
        case(
            "--deadline-ms zero",
            &format!("{PLAN} --deadline-ms 0"),
            Error("--deadline-ms"),
        ),
        case(
            "--deadline-ms infinite",
            &format!("{PLAN} --deadline-ms inf"),
            Error("--deadline-ms"),
        ),
        case(
            "--deadline-ms 1e300 (regression: Duration panic)",
            &format!("{PLAN} --deadline-ms 1e300"),
            Error("too large"),
        ),
        case(
            "--start NaN",
            &format!("{PLAN} --start NaN,1"),
            Error("--start"),
        ),
        case(
            "--start one number",
            &format!("{PLAN} --start 1"),
            Error("--start"),
        ),
        case(
            "--start not numbers",
            &format!("{PLAN} --start a,b"),
            Error("--start"),
        ),
        case(
            "--start outside the map",
            &format!("{PLAN} --start 1e9,1e9"),
            Error("outside the map"),
        ),
        case(
            "--start and --start-cell",
            &format!("{PLAN} --start 1,1 --start-cell 1,1"),
            Error("not both"),
        ),
        case(
            "--start-cell negative",
            &format!("{PLAN} --start-cell -1,0"),
            Error("outside"),
        ),
        case(
            "--start-cell outside the map",
            &format!("{PLAN} --start-cell 100,100"),
            Error("outside"),
        ),
        case(
            "--start-cell overflowing i64",
            &format!("{PLAN} --start-cell 99999999999999999999,0"),
            Error("--start-cell"),
        ),
        case(
            "--start-cell on an obstacle",
            &format!("{PLAN} --start-cell 0,6"),
            Error("occupied"),
        ),
        case(
            "--goal-cell on an obstacle",
            &format!("{PLAN} --goal-cell 2,3"),
            Error("occupied"),
        ),
        case(
            "--seed negative",
            "simulate --scenario builtin:paper-20 --seed -1",
            Error("--seed"),
        ),
        case(
            "--seed not an integer",
            "simulate --scenario builtin:paper-20 --seed 1.5",
            Error("--seed"),
        ),
        case(
            "--seed overflowing u64",
            "simulate --scenario builtin:paper-20 --seed 18446744073709551616",
            Error("--seed"),
        ),
        case(
            "--algorithm unknown",
            "simulate --scenario builtin:paper-20 --algorithm teleport",
            Error("--algorithm"),
        ),
        case(
            "--profile unknown",
            "simulate --scenario builtin:paper-20 --profile fast",
            Error("--profile"),
        ),
        case(
            "--scenario missing file",
            "simulate --scenario nope.toml",
            Error("nope.toml"),
        ),
        case(
            "--tolerance NaN",
            "movingai --map m.map --scen m.scen --tolerance NaN",
            Error("--tolerance"),
        ),
        case(
            "bench soak --runs 0",
            "bench soak --runs 0",
            Error("--runs"),
        ),
        case(
            "bench soak --runs negative",
            "bench soak --runs -3",
            Error("--runs"),
        ),
        case(
            "bench soak --runs absurd",
            "bench soak --runs 18446744073709551615",
            Error("--runs"),
        ),
        case(
            "bench soak --threads 0",
            "bench soak --runs 1 --threads 0",
            Error("--threads"),
        ),
        case(
            "bench soak --threads absurd (regression: never returned)",
            "bench soak --runs 1 --threads 2147483647",
            Error("--threads"),
        ),
        case(
            "bench without a subcommand",
            "bench",
            Error("a subcommand is required"),
        ),
        // --- map files ---
        case(
            "map file missing",
            "plan --map nope.yaml",
            Error("nope.yaml: cannot read file"),
        ),
        case(
            "map extension unknown",
            "plan --map map.bmp",
            Error("unsupported format"),
        ),
        with_file(
            "ROS YAML empty",
            "e.yaml",
            "",
            "plan --map e.yaml",
            Error("e.yaml"),
        ),
        Case {
            special: Vec::new(),
            what: "ROS YAML naming an image that does not exist (nav2's empty_room.yaml)",
            files: vec![("empty_room.yaml", read_data("ros/empty_room.yaml"))],
            args: vec!["plan".into(), "--map".into(), "empty_room.yaml".into()],
            expect: Error("not found"),
        },
    ];
    for (what, key, value) in [
        ("ROS YAML resolution NaN", "resolution", ".nan"),
        ("ROS YAML resolution negative", "resolution", "-0.05"),
        ("ROS YAML resolution zero", "resolution", "0"),
        ("ROS YAML resolution infinite", "resolution", ".inf"),
        ("ROS YAML resolution a string", "resolution", "fine"),
        ("ROS YAML origin NaN", "origin", "[.nan, 0.0, 0.0]"),
        ("ROS YAML origin of two numbers", "origin", "[0.0, 0.0]"),
        ("ROS YAML occupied_thresh above 1", "occupied_thresh", "2.0"),
        (
            "ROS YAML free_thresh above occupied_thresh",
            "free_thresh",
            "0.9",
        ),
        ("ROS YAML negate not a boolean", "negate", "maybe"),
        ("ROS YAML image path empty", "image", "\"\""),
    ] {
        v.push(Case {
            special: Vec::new(),
            what,
            files: vec![
                ("m.yaml", ros_yaml(key, value)),
                ("TenByTen.pgm", ten_pgm.clone()),
            ],
            args: vec!["plan".into(), "--map".into(), "m.yaml".into()],
            expect: Error("m.yaml"),
        });
    }
    let mut non_utf8_yaml = TEN_YAML.as_bytes().to_vec();
    non_utf8_yaml.extend_from_slice(b"comment: \xff\xfe\n");
    v.push(with_file(
        "ROS YAML not UTF-8",
        "m.yaml",
        non_utf8_yaml,
        "plan --map m.yaml",
        Error("m.yaml"),
    ));
    let half = ten_pgm[..ten_pgm.len() / 2].to_vec();
    for (what, bytes, needle) in [
        ("PGM empty", Vec::new(), "m.pgm"),
        ("PGM bad magic", b"P7 3 3 255\n".to_vec(), "m.pgm"),
        (
            "PGM header claiming 10^9 x 10^9 cells",
            b"P5 1000000000 1000000000 255\n".to_vec(),
            "m.pgm",
        ),
        (
            "PGM header claiming 10^9 cells (31623 x 31623)",
            b"P5 31623 31623 255\n\0".to_vec(),
            "m.pgm",
        ),
        ("PGM zero width", b"P5 0 10 255\n".to_vec(), "m.pgm"),
        ("PGM maxval 0", b"P5 2 2 0\n\0\0\0\0".to_vec(), "m.pgm"),
        (
            "PGM width overflowing usize",
            b"P5 99999999999999999999999 1 255\n".to_vec(),
            "m.pgm",
        ),
        (
            "PGM raster truncated (TenByTen.pgm cut in half)",
            half,
            "truncated",
        ),
    ] {
        v.push(with_file(
            what,
            "m.pgm",
            bytes,
            "plan --map m.pgm",
            Error(needle),
        ));
    }
    let short_row = arena_text.replacen("\nT", "\n", 1);
    for (what, bytes) in [
        ("Moving AI map empty", Vec::new()),
        (
            "Moving AI header claiming 10^9 x 10^9 cells",
            b"type octile\nheight 1000000000\nwidth 1000000000\nmap\n".to_vec(),
        ),
        (
            "Moving AI zero height",
            b"type octile\nheight 0\nwidth 5\nmap\n".to_vec(),
        ),
        (
            "Moving AI height negative",
            b"type octile\nheight -4\nwidth 5\nmap\n".to_vec(),
        ),
        (
            "Moving AI a row too short (arena.map)",
            short_row.into_bytes(),
        ),
        (
            "Moving AI unknown terrain character",
            b"type octile\nheight 1\nwidth 3\nmap\n.x.\n".to_vec(),
        ),
        (
            "Moving AI map not UTF-8",
            b"type octile\nheight 1\nwidth 3\nmap\n.\xff.\n".to_vec(),
        ),
        (
            "Moving AI fewer rows than the header says (arena.map cut)",
            arena[..arena.len() / 2].to_vec(),
        ),
    ] {
        v.push(with_file(
            what,
            "m.map",
            bytes,
            "plan --map m.map --start-cell 1,1 --goal-cell 2,2",
            Error("m.map"),
        ));
    }
    for (what, scen) in [
        ("Moving AI scen empty", Vec::new()),
        ("Moving AI scen bad version", b"version x\n".to_vec()),
        (
            "Moving AI scen line with too few fields",
            b"version 1\n0\tarena.map\t49\t49\t1\t1\n".to_vec(),
        ),
        (
            "Moving AI scen optimal length NaN",
            b"version 1\n0\tarena.map\t49\t49\t1\t1\t2\t2\tnan\n".to_vec(),
        ),
        (
            "Moving AI scen start outside the map",
            b"version 1\n0\tarena.map\t49\t49\t900\t1\t2\t2\t3.0\n".to_vec(),
        ),
        ("Moving AI scen not UTF-8", b"version 1\n0\t\xff\n".to_vec()),
    ] {
        v.push(Case {
            special: Vec::new(),
            what,
            files: vec![("m.map", arena.clone()), ("m.scen", scen)],
            args: "movingai --map m.map --scen m.scen"
                .split_whitespace()
                .map(Into::into)
                .collect(),
            expect: Error("m.scen"),
        });
    }
    for (what, bytes) in [
        ("ASCII map empty (zero-size)", Vec::new()),
        ("ASCII rows of different lengths", b"...\n..\n".to_vec()),
        ("ASCII unknown character", b"..x\n...\n".to_vec()),
        ("ASCII two start markers", b"S.S\n..G\n".to_vec()),
        ("ASCII not UTF-8", b"..\xff\n...\n".to_vec()),
    ] {
        v.push(with_file(
            what,
            "m.txt",
            bytes,
            "plan --map m.txt",
            Error("m.txt"),
        ));
    }
    v.push(with_file(
        "ASCII goal walled in (unreachable)",
        "m.txt",
        "S..#...\n...#.G.\n...#...\n",
        "plan --map m.txt --json",
        Outcome(&["found", "status"]),
    ));
    v.push(with_file(
        "ASCII map of a single row (2 x 1 cells)",
        "m.txt",
        "SG\n",
        "plan --map m.txt --robot-radius 0 --json",
        Outcome(&["found", "status"]),
    ));
    for (what, bytes) in [
        ("PNG garbage", b"\x89PNG\r\n\x1a\nnot a png at all".to_vec()),
        (
            "PNG header claiming 100000 x 100000 pixels",
            png_header(100_000, 100_000),
        ),
        ("PNG zero width", png_header(0, 10)),
        ("PNG empty", Vec::new()),
    ] {
        v.push(with_file(
            what,
            "m.png",
            bytes,
            "plan --map m.png",
            Error("m.png"),
        ));
    }
    // --- scenario TOML ---
    let sim = "simulate --scenario s.toml";
    let start_goal = "[start]\ncell = [1, 18]\n[goal]\ncell = [17, 1]\n";
    for (what, extra, cmd, needle) in [
        ("scenario not TOML", "= = =", sim, "s.toml"),
        ("scenario unknown key", "colour = \"red\"", sim, "colour"),
        (
            "scenario robot.radius_m negative",
            "[robot]\nradius_m = -1.0",
            sim,
            "robot.radius_m",
        ),
        (
            "scenario robot.radius_m NaN",
            "[robot]\nradius_m = nan",
            sim,
            "robot.radius_m",
        ),
        (
            "scenario robot.safety_distance_m infinite",
            "[robot]\nsafety_distance_m = inf",
            sim,
            "robot.safety_distance_m",
        ),
        (
            "scenario robot.max_speed_m_s zero",
            "[robot]\nmax_speed_m_s = 0.0",
            sim,
            "robot.max_speed_m_s",
        ),
        (
            "scenario robot.accel_m_s2 negative",
            "[robot]\naccel_m_s2 = -0.2",
            sim,
            "robot.accel_m_s2",
        ),
        (
            "scenario dwa.alpha negative",
            "[dwa]\nalpha = -1.0",
            sim,
            "dwa.alpha",
        ),
        (
            "scenario dwa.gamma NaN",
            "[dwa]\ngamma = nan",
            sim,
            "dwa.gamma",
        ),
        (
            "scenario dwa.v_resolution_m_s tiny (10^300 samples)",
            "[dwa]\nv_resolution_m_s = 1e-300",
            sim,
            "velocity samples",
        ),
        (
            "scenario dwa.predict_s huge",
            "[dwa]\npredict_s = 1e300",
            sim,
            "prediction steps",
        ),
        (
            "scenario dwa samples x horizon too much work (regression: 140-310 ms cycles)",
            "[dwa]\nv_resolution_m_s = 1e-5\npredict_s = 999",
            sim,
            "trajectory steps per cycle",
        ),
        (
            "scenario simulation.dt_s NaN",
            "[simulation]\ndt_s = nan",
            sim,
            "simulation.dt_s",
        ),
        (
            "scenario simulation.max_time_s huge",
            "[simulation]\nmax_time_s = 1e12",
            sim,
            "max_time_s",
        ),
        (
            "scenario simulation.sensor_range_m negative",
            "[simulation]\nsensor_range_m = -2.0",
            sim,
            "simulation.sensor_range_m",
        ),
        (
            "scenario random_moving_obstacles 1000",
            "random_moving_obstacles = 1000",
            sim,
            "random_moving_obstacles",
        ),
        (
            "scenario random_moving_obstacles negative",
            "random_moving_obstacles = -1",
            sim,
            "random_moving_obstacles",
        ),
    ] {
        let toml = if extra.starts_with('[') || extra.is_empty() {
            scenario(&format!(
                "{}{extra}",
                if extra.is_empty() { "" } else { start_goal }
            ))
        } else {
            scenario(&format!("{extra}\n{start_goal}"))
        };
        v.push(scenario_case(what, toml, cmd, Error(needle)));
    }
    for (what, place, needle) in [
        (
            "scenario start cell outside the map",
            "[start]\ncell = [50, 50]\n[goal]\ncell = [17, 1]\n",
            "start.cell",
        ),
        (
            "scenario start cell negative",
            "[start]\ncell = [-1, 0]\n[goal]\ncell = [17, 1]\n",
            "start.cell",
        ),
        (
            "scenario start on an obstacle",
            "[start]\ncell = [0, 6]\n[goal]\ncell = [17, 1]\n",
            "start",
        ),
        (
            "scenario goal on an obstacle",
            "[start]\ncell = [1, 18]\n[goal]\ncell = [2, 3]\n",
            "goal",
        ),
        (
            "scenario start position NaN",
            "[start]\nposition_m = [nan, 1.0]\n[goal]\ncell = [17, 1]\n",
            "start.position_m",
        ),
        (
            "scenario start yaw infinite",
            "[start]\ncell = [1, 18]\nyaw_deg = inf\n[goal]\ncell = [17, 1]\n",
            "start.yaw_deg",
        ),
        (
            "scenario start with cell and position",
            "[start]\ncell = [1, 18]\nposition_m = [0.3, 0.3]\n[goal]\ncell = [17, 1]\n",
            "not both",
        ),
    ] {
        v.push(scenario_case(what, scenario(place), sim, Error(needle)));
    }
    for (what, obstacle, needle) in [
        (
            "scenario moving obstacle speed negative",
            "shape = \"disc\"\nfrom_m = [1.0, 1.0]\nto_m = [2.0, 1.0]\nspeed_m_s = -1.0",
            "moving_obstacles[0]",
        ),
        (
            "scenario moving obstacle size NaN",
            "shape = \"square\"\nsize_m = nan\nfrom_m = [1.0, 1.0]\nto_m = [2.0, 1.0]\nspeed_m_s = 0.1",
            "moving_obstacles[0].size_m",
        ),
        (
            "scenario moving obstacle endpoint infinite",
            "shape = \"disc\"\nfrom_m = [inf, 1.0]\nto_m = [2.0, 1.0]\nspeed_m_s = 0.1",
            "moving_obstacles[0]",
        ),
        (
            "scenario moving obstacle shape unknown",
            "shape = \"star\"\nfrom_m = [1.0, 1.0]\nto_m = [2.0, 1.0]\nspeed_m_s = 0.1",
            "star",
        ),
    ] {
        let toml = scenario(&format!("{start_goal}[[moving_obstacles]]\n{obstacle}\n"));
        v.push(scenario_case(what, toml, sim, Error(needle)));
    }
    v.push(scenario_case(
        "scenario unmapped obstacle on the start",
        scenario(&format!(
            "{start_goal}[[unmapped_obstacles]]\ncells = [[1, 18]]\n"
        )),
        sim,
        Error("unmapped_obstacles[0].cells"),
    ));
    v.push(Case {
        special: Vec::new(),
        what: "scenario without a start, on a map without an S marker",
        files: vec![
            (
                "s.toml",
                b"name = \"h\"\n[goal]\ncell = [2, 0]\n[map]\nfile = \"m.txt\"\n".to_vec(),
            ),
            ("m.txt", b"...\n...\n".to_vec()),
        ],
        args: sim.split_whitespace().map(Into::into).collect(),
        expect: Error("start"),
    });
    v.push(Case {
        special: Vec::new(),
        what: "scenario map file missing",
        files: vec![("s.toml", scenario(start_goal))],
        args: sim.split_whitespace().map(Into::into).collect(),
        expect: Error("paper-20.txt: cannot read file"),
    });
    v.push(Case {
        special: Vec::new(),
        what: "scenario map resolution NaN",
        files: vec![
            (
                "s.toml",
                format!(
                    "name = \"h\"\n{start_goal}[map]\nfile = \"paper-20.txt\"\nresolution_m = nan\n"
                )
                .into_bytes(),
            ),
            ("paper-20.txt", paper_20_txt()),
        ],
        args: sim.split_whitespace().map(Into::into).collect(),
        expect: Error("map.resolution_m"),
    });
    v.push(with_file(
        "scenario not UTF-8",
        "s.toml",
        b"name = \"\xff\"\n".to_vec(),
        sim,
        Error("s.toml"),
    ));
    // --- output ---
    v.push(with_file(
        "--out is an existing file",
        "taken",
        "x",
        "plan --map builtin:paper-20 --out taken",
        Error("taken"),
    ));
    for (what, name, args) in [
        (
            "simulate --out is an existing file",
            "taken",
            "simulate --scenario builtin:paper-20 --static-only --out taken",
        ),
        (
            "demo --out is an existing file",
            "taken",
            "demo --out taken",
        ),
    ] {
        v.push(with_file(what, name, "x", args, Error("taken")));
    }
    for (what, args, needle) in [
        (
            "--heuristic unknown",
            "plan --map builtin:paper-20 --heuristic manhattan",
            "--heuristic",
        ),
        (
            "--radius-limit not a boolean",
            "plan --map builtin:paper-20 --radius-limit maybe",
            "--radius-limit",
        ),
        (
            "--key-nodes unknown",
            "plan --map builtin:paper-20 --key-nodes some",
            "--key-nodes",
        ),
        (
            "--planner unknown",
            "plan --map builtin:paper-20 --planner dijkstra",
            "--planner",
        ),
        (
            "movingai map missing",
            "movingai --map nope.map --scen nope.scen",
            "nope.map: cannot read file",
        ),
        (
            "movingai --limit negative",
            "movingai --map m.map --scen m.scen --limit -1",
            "--limit",
        ),
        (
            "--weight-a 1e300 (regression: infinite path costs)",
            "plan --map builtin:paper-20 --profile paper --weight-a 1e300",
            "weight_a",
        ),
        (
            "--safety-distance 1e-300 with the corner check (regression: infinite path costs)",
            "plan --map builtin:paper-20 --profile paper --safety-distance 1e-300",
            "weight_a",
        ),
    ] {
        v.push(case(what, args, Error(needle)));
    }
    // Needs a non-UTF-8 argument, which `split_whitespace` cannot build.
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStringExt as _;
        let mut c = case("argument not UTF-8", "plan --map", Error("UTF-8"));
        c.args
            .push(std::ffi::OsString::from_vec(b"m\xff.map".to_vec()));
        v.push(c);
    }
    v.extend(hostile_io::cases());
    v
}

/// Runs every case; returns the table rows (what, command, exit, message).
fn run_cases() -> Vec<[String; 4]> {
    let root = tempfile::tempdir().unwrap();
    let mut rows = Vec::new();
    let mut failures = Vec::new();
    for (i, c) in cases().into_iter().enumerate() {
        let dir = root.path().join(format!("case{i}"));
        std::fs::create_dir_all(&dir).unwrap();
        for (name, bytes) in &c.files {
            std::fs::write(dir.join(name), bytes).unwrap();
        }
        let _keep = hostile_io::make_special(&dir, &c.special);
        let out = run_in(&dir, &c.args);
        let code = out.status.code();
        // Messages that resolve paths print the case's directory: keep the table stable.
        let stderr = String::from_utf8_lossy(&out.stderr).replace(&*dir.to_string_lossy(), "<dir>");
        let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
        let cmd = format!(
            "safenav {}",
            c.args
                .iter()
                .map(|a| a.to_string_lossy().into_owned())
                .collect::<Vec<_>>()
                .join(" ")
        );
        let problem = |why: String| format!("{} ({cmd}): {why}\nstderr: {stderr}", c.what);
        if stderr.contains("panicked") || code == Some(101) {
            failures.push(problem("panicked".into()));
            continue;
        }
        let message = match c.expect {
            Expect::Error(needle) => {
                let line = stderr.trim_end();
                if code != Some(1) {
                    failures.push(problem(format!("exit {code:?}, expected 1")));
                    continue;
                }
                if line.lines().count() != 1 || !line.starts_with("safenav: error: ") {
                    failures.push(problem("not one `safenav: error:` line".into()));
                    continue;
                }
                if !line.contains(needle) {
                    failures.push(problem(format!("does not mention {needle:?}")));
                    continue;
                }
                line.to_string()
            }
            Expect::Outcome(keys) => {
                if code != Some(0) {
                    failures.push(problem(format!("exit {code:?}, expected 0")));
                    continue;
                }
                let json: serde_json::Value = match serde_json::from_str(&stdout) {
                    Ok(j) => j,
                    Err(e) => {
                        failures.push(problem(format!("stdout is not JSON: {e}")));
                        continue;
                    }
                };
                keys.iter()
                    .map(|k| format!("{k}: {}", json[k]))
                    .collect::<Vec<_>>()
                    .join(", ")
            }
        };
        rows.push([
            c.what.to_string(),
            cmd,
            code.map_or_else(|| "signal".into(), |c| c.to_string()),
            message,
        ]);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
    rows
}

/// A Markdown code span that survives backticks and pipes inside `text`.
fn code(text: &str) -> String {
    format!("`` {} ``", text.replace('|', "\\|"))
}

fn robustness_doc(rows: &[[String; 4]]) -> String {
    let mut s = String::from(
        "# Robustness: hostile input and the errors it gets\n\n\
         **Generated file, do not edit.** The test `robustness_doc_is_up_to_date` in\n\
         `crates/safenav-cli/tests/hostile.rs` runs every case below and fails when this file differs\n\
         from what the binary prints. After changing a message or a case, regenerate it with\n\n\
         ```sh\n\
         SAFENAV_UPDATE_DOCS=1 cargo test --release -p safenav-cli --test hostile robustness_doc\n\
         ```\n\n\
         Every row is one run of the `safenav` binary on a bad input, in a directory holding only the\n\
         files the case writes (so paths print as given; `<dir>` is that directory). An error is always\n\
         exit code 1 and exactly one line on stderr that names the file, field or flag; \"no path\" and\n\
         an exhausted budget are outcomes (exit 0), not errors.\n\n\
         Beyond this table, randomised tests look for panics and NaN: `crates/safenav-io/tests/fuzz.rs`\n\
         (random bytes and mutations of the real files in `../shared/data` through every loader, and\n\
         mutated or hostile scenario TOML built and simulated), `crates/safenav/tests/hostile_params.rs`\n\
         (hostile numbers in every parameter of the library's API) and the `hostile_*` properties of\n\
         `crates/safenav-cli/tests/hostile.rs` (random flags and values through the binary). All take\n\
         `SAFENAV_FUZZ_CASES` for longer runs (see the README's Robustness section).\n\n\
         | # | bad input | command | exit | message or outcome |\n|---|---|---|---|---|\n",
    );
    for (i, [what, cmd, code_, msg]) in rows.iter().enumerate() {
        s.push_str(&format!(
            "| {} | {} | {} | {code_} | {} |\n",
            i + 1,
            what.replace('|', "\\|"),
            code(cmd),
            code(msg)
        ));
    }
    s
}

/// Where the generated part of docs/robustness.md ends.
const HAND_MAINTAINED_MARKER: &str = "\n<!-- hand-maintained below -->\n";

#[test]
fn robustness_doc_is_up_to_date() {
    let rows = run_cases();
    let doc = robustness_doc(&rows);
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/robustness.md");
    let file = std::fs::read_to_string(&path).unwrap_or_default();
    // Sections after this marker are maintained by hand (the ROS node's bad-input cases, each
    // backed by a test in crates/safenav-ros); only the part before it is generated here.
    let (committed, tail) = match file.find(HAND_MAINTAINED_MARKER) {
        Some(i) => (file[..i].to_string(), file[i..].to_string()),
        None => (file.clone(), String::new()),
    };
    if std::env::var_os("SAFENAV_UPDATE_DOCS").is_some_and(|v| v == "1") {
        std::fs::write(&path, format!("{doc}{tail}")).unwrap();
        return;
    }
    assert!(
        committed == doc,
        "docs/robustness.md is stale: regenerate it with\n  SAFENAV_UPDATE_DOCS=1 cargo test --release -p safenav-cli --test hostile robustness_doc\n(first difference at line {})",
        committed
            .lines()
            .zip(doc.lines())
            .position(|(a, b)| a != b)
            .map_or_else(
                || committed.lines().count().min(doc.lines().count()) + 1,
                |i| i + 1
            )
    );
}

/// Regression: `safenav <cmd> | head -1` panicked in `println!` once the reader was gone.
#[test]
fn broken_pipe_is_a_clean_exit() {
    for args in [
        &["scenarios"][..],
        &["plan", "--map", "builtin:paper-20"],
        &["plan", "--map", "builtin:paper-20", "--json"],
        &[
            "simulate",
            "--scenario",
            "builtin:paper-20",
            "--static-only",
        ],
        &["bench", "soak", "--runs", "2"],
    ] {
        let mut child = Command::new(bin())
            .args(args)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Close the reading end before the command writes anything.
        drop(child.stdout.take());
        let mut stderr = String::new();
        child
            .stderr
            .take()
            .unwrap()
            .read_to_string(&mut stderr)
            .unwrap();
        let status = child.wait().unwrap();
        assert!(
            status.success() && stderr.is_empty(),
            "{args:?}: {status:?}, stderr {stderr}"
        );
    }
    // And the real thing through a shell, when there is one.
    if Path::new("/bin/sh").exists() {
        let out = Command::new("/bin/sh")
            .arg("-c")
            .arg(format!("'{}' scenarios | head -1", bin()))
            .output()
            .unwrap();
        assert!(out.status.success());
        assert!(String::from_utf8_lossy(&out.stderr).is_empty());
        assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 1);
    }
}

/// `SAFENAV_FUZZ_CASES` or the CI default.
fn fuzz_cases(default: u32) -> u32 {
    std::env::var("SAFENAV_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn hostile_number() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("NaN".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("-1".to_string()),
        Just("0".to_string()),
        Just("1e308".to_string()),
        Just("1e-308".to_string()),
        Just("18446744073709551616".to_string()),
        Just("-0".to_string()),
        Just("".to_string()),
        Just("1,2,3".to_string()),
        Just("0.2".to_string()),
        Just("3".to_string()),
        any::<f64>().prop_map(|x| x.to_string()),
        any::<i64>().prop_map(|x| x.to_string()),
        (any::<i32>(), any::<i32>()).prop_map(|(a, b)| format!("{a},{b}")),
        (-5.0f64..30.0, -5.0f64..30.0).prop_map(|(a, b)| format!("{a},{b}")),
    ]
}

fn flag() -> impl Strategy<Value = &'static str> {
    prop::sample::select(vec![
        "--resolution",
        "--safety-distance",
        "--robot-radius",
        "--weight-a",
        "--window-d",
        "--max-expansions",
        "--deadline-ms",
        "--start",
        "--goal",
        "--start-cell",
        "--goal-cell",
        "--heuristic",
        "--planner",
        "--profile",
        "--radius-limit",
        "--safety-cost",
        "--max-text-mib",
    ])
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: fuzz_cases(24),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// Random flags with hostile values on `plan`: exit 0 or 1 with one error line, never a
    /// panic.
    #[test]
    fn hostile_argument_combinations(
        map in prop::sample::select(vec!["builtin:paper-20", "builtin:paper-30a", "m.map", "nope.png"]),
        flags in prop::collection::vec((flag(), hostile_number()), 0..5),
    ) {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("m.map"), read_data("movingai/dao/arena.map")).unwrap();
        let mut args: Vec<std::ffi::OsString> = vec!["plan".into(), "--map".into(), map.into(), "--json".into()];
        for (f, v) in &flags {
            args.push(format!("{f}={v}").into());
        }
        let out = run_in(dir.path(), &args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        prop_assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        match out.status.code() {
            Some(0) => {}
            Some(1) => {
                prop_assert_eq!(stderr.trim_end().lines().count(), 1, "{:?}: {}", args, stderr);
                prop_assert!(stderr.starts_with("safenav: error: "), "{:?}: {}", args, stderr);
            }
            other => prop_assert!(false, "{:?}: exit {:?}: {}", args, other, stderr),
        }
    }
}

fn subcommand_flag() -> impl Strategy<Value = (&'static str, &'static str)> {
    prop::sample::select(vec![
        ("simulate", "--seed"),
        ("simulate", "--algorithm"),
        ("simulate", "--profile"),
        ("simulate", "--scenario"),
        ("movingai", "--tolerance"),
        ("movingai", "--limit"),
        ("movingai", "--deadline-ms"),
        ("movingai", "--max-expansions"),
        ("soak", "--seed"),
        ("soak", "--threads"),
    ])
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: fuzz_cases(16),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// Random hostile values for `simulate`, `movingai` and `bench soak`: exit 0 or 1 with one
    /// error line, never a panic.
    #[test]
    fn hostile_subcommand_arguments(
        command in prop::sample::select(vec!["simulate", "movingai", "soak"]),
        flags in prop::collection::vec((subcommand_flag(), hostile_number()), 0..4),
    ) {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("m.map"), read_data("movingai/dao/arena.map")).unwrap();
        std::fs::write(dir.path().join("m.scen"), read_data("movingai/dao/arena.map.scen")).unwrap();
        let mut args: Vec<std::ffi::OsString> = match command {
            "simulate" => vec!["simulate".into(), "--scenario=builtin:paper-20".into(), "--static-only".into()],
            "movingai" => vec!["movingai".into(), "--map=m.map".into(), "--scen=m.scen".into(), "--limit=20".into()],
            _ => vec!["bench".into(), "soak".into(), "--runs=2".into()],
        };
        args.push("--json".into());
        for ((cmd, f), v) in &flags {
            if *cmd == command {
                args.push(format!("{f}={v}").into());
            }
        }
        let out = run_in(dir.path(), &args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        prop_assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        match out.status.code() {
            Some(0) => {}
            Some(1) => {
                prop_assert_eq!(stderr.trim_end().lines().count(), 1, "{:?}: {}", args, stderr);
                prop_assert!(stderr.starts_with("safenav: error: "), "{:?}: {}", args, stderr);
            }
            other => prop_assert!(false, "{:?}: exit {:?}: {}", args, other, stderr),
        }
    }
}
