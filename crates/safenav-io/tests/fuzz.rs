//! No parser panics: random bytes, and random mutations of real small files, fed to every
//! parser must give `Ok` or an `Err` whose message starts with the name given. The same for the
//! loaders through files on disk (raw bytes, non-UTF-8 included), and for scenario TOML, whose
//! accepted scenarios are also built into a navigator and simulated briefly (no panic, no NaN).
//!
//! Case counts are bounded for CI; `SAFENAV_FUZZ_CASES=N` sets every property's count (for a
//! run of minutes: `SAFENAV_FUZZ_CASES=200000 cargo test --release -p safenav-io --test fuzz`).

mod common;

use proptest::prelude::*;
use safenav::{CellState, OccupancyGrid};
use safenav_io::{
    GridFrame, MapError, PngOptions, RosThresholds, parse_ascii_str, parse_movingai_scen_str,
    parse_movingai_str, parse_pgm_bytes, parse_png_bytes, parse_ros_map_bytes, parse_ros_yaml,
};

/// `SAFENAV_FUZZ_CASES` when set, else the CI default `ci`.
fn fuzz_cases(ci: u32) -> u32 {
    std::env::var("SAFENAV_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(ci)
}

fn seed(rel: &str) -> Vec<u8> {
    std::fs::read(common::data(rel)).unwrap()
}

fn small_png() -> Vec<u8> {
    let mut bytes = Vec::new();
    image::RgbaImage::from_fn(6, 5, |x, y| {
        image::Rgba([(x * 40) as u8, (y * 50) as u8, 0, 255])
    })
    .write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    )
    .unwrap();
    bytes
}

#[derive(Debug, Clone)]
enum Edit {
    Flip(usize, u8),
    Set(usize, u8),
    Insert(usize, u8),
    Delete(usize),
    Truncate(usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), 1..=255u8).prop_map(|(i, b)| Edit::Flip(i, b)),
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Edit::Set(i, b)),
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Edit::Insert(i, b)),
        any::<usize>().prop_map(Edit::Delete),
        any::<usize>().prop_map(Edit::Truncate),
    ]
}

/// Applies the edits; edits aim at the first 64 bytes (the header) half of the time.
fn mutate(mut bytes: Vec<u8>, edits: &[Edit]) -> Vec<u8> {
    for e in edits {
        let n = bytes.len().max(1);
        let at = |i: usize| {
            if i.is_multiple_of(2) {
                (i / 2) % n.min(64)
            } else {
                (i / 2) % n
            }
        };
        match *e {
            Edit::Flip(i, b) => {
                let i = at(i);
                if let Some(x) = bytes.get_mut(i) {
                    *x ^= b;
                }
            }
            Edit::Set(i, b) => {
                let i = at(i);
                if let Some(x) = bytes.get_mut(i) {
                    *x = b;
                }
            }
            Edit::Insert(i, b) => {
                let i = at(i).min(bytes.len());
                bytes.insert(i, b);
            }
            Edit::Delete(i) => {
                let i = at(i);
                if i < bytes.len() {
                    bytes.remove(i);
                }
            }
            Edit::Truncate(i) => bytes.truncate(i % (bytes.len() + 1)),
        }
    }
    bytes
}

fn check_grid(r: Result<OccupancyGrid, MapError>, name: &str) -> Result<(), TestCaseError> {
    match r {
        Ok(g) => {
            prop_assert_eq!(g.len(), g.width() * g.height());
            prop_assert_eq!(
                g.count(CellState::Free)
                    + g.count(CellState::Occupied)
                    + g.count(CellState::Unknown),
                g.len()
            );
        }
        Err(e) => prop_assert!(e.to_string().starts_with(name), "{}", e),
    }
    Ok(())
}

fn check<T>(r: Result<T, MapError>, name: &str) -> Result<(), TestCaseError> {
    if let Err(e) = r {
        prop_assert!(e.to_string().starts_with(name), "{}", e);
    }
    Ok(())
}

fn all_parsers(bytes: &[u8]) -> Result<(), TestCaseError> {
    let f = GridFrame::default();
    let text = String::from_utf8_lossy(bytes);
    check_grid(
        parse_pgm_bytes(bytes, "f.pgm", &f, &RosThresholds::default()),
        "f.pgm",
    )?;
    check_grid(
        parse_png_bytes(bytes, "f.png", &PngOptions::default()),
        "f.png",
    )?;
    check_grid(parse_movingai_str(&text, "f.map", &f), "f.map")?;
    check(parse_movingai_scen_str(&text, "f.scen"), "f.scen")?;
    check(parse_ascii_str(&text, "f.txt", &f).map(|m| m.grid), "f.txt")?;
    check(parse_ros_yaml(&text, "f.yaml"), "f.yaml")?;
    Ok(())
}

const YAML: &str = "image: TenByTen.pgm\nmode: trinary\nresolution: 1.0\norigin: [0,0,0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

proptest! {
    #![proptest_config(ProptestConfig {
        cases: fuzz_cases(256),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        all_parsers(&bytes)?;
    }

    #[test]
    fn random_text_in_the_formats_alphabets(
        body in "[.@TGSOW#?;\\- \\r\\n0-9a-z:\\[\\],]{0,300}",
        header in prop_oneof![
            Just("type octile\nheight 4\nwidth 5\nmap\n"),
            Just("version 1\n"),
            Just("P2\n3 3\n9\n"),
            Just("image: x.pgm\n"),
            Just(""),
        ],
    ) {
        all_parsers(format!("{header}{body}").as_bytes())?;
    }

    #[test]
    fn mutated_ten_by_ten_pgm(edits in proptest::collection::vec(edit(), 1..6)) {
        let bytes = mutate(seed("ros/TenByTen.pgm"), &edits);
        check_grid(
            parse_pgm_bytes(&bytes, "m.pgm", &GridFrame::default(), &RosThresholds::default()),
            "m.pgm",
        )?;
        // The same image behind a ROS YAML.
        check(parse_ros_map_bytes(YAML, &bytes, "r.yaml").map(|m| m.grid), "")?;
    }

    #[test]
    fn mutated_arena_map(edits in proptest::collection::vec(edit(), 1..6)) {
        let bytes = mutate(seed("movingai/dao/arena.map"), &edits);
        let text = String::from_utf8_lossy(&bytes);
        check_grid(parse_movingai_str(&text, "m.map", &GridFrame::default()), "m.map")?;
        check(parse_ascii_str(&text, "m.txt", &GridFrame::default()), "m.txt")?;
    }

    #[test]
    fn mutated_arena_scen(edits in proptest::collection::vec(edit(), 1..6)) {
        let bytes = mutate(seed("movingai/dao/arena.map.scen"), &edits);
        check(parse_movingai_scen_str(&String::from_utf8_lossy(&bytes), "m.scen"), "m.scen")?;
    }

    #[test]
    fn mutated_ros_yaml(edits in proptest::collection::vec(edit(), 1..6)) {
        let bytes = mutate(YAML.as_bytes().to_vec(), &edits);
        let text = String::from_utf8_lossy(&bytes);
        check(parse_ros_yaml(&text, "m.yaml"), "m.yaml")?;
        check(parse_ros_map_bytes(&text, &seed("ros/TenByTen.pgm"), "m.yaml"), "")?;
    }

    #[test]
    fn mutated_png(edits in proptest::collection::vec(edit(), 1..4)) {
        let bytes = mutate(small_png(), &edits);
        check_grid(parse_png_bytes(&bytes, "m.png", &PngOptions::default()), "m.png")?;
        check(parse_ros_map_bytes(YAML, &bytes, "r.yaml").map(|m| m.grid), "")?;
    }
}

/// A built-in scenario's file (TOML or map) from `scenarios/`.
fn scenario_file(name: &str) -> Vec<u8> {
    std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/").to_string() + name)
        .unwrap()
}

/// Real files and the extension they are loaded under.
fn real_files() -> Vec<(&'static str, Vec<u8>)> {
    vec![
        ("pgm", seed("ros/TenByTen.pgm")),
        ("pgm", seed("ros/lse_arena.pgm")),
        ("yaml", seed("ros/TenByTen.yaml")),
        ("yaml", seed("ros/lse_arena.yaml")),
        ("map", seed("movingai/dao/arena.map")),
        ("map", seed("movingai/dao/rmtst01.map")),
        ("txt", scenario_file("paper-20.txt")),
        ("txt", scenario_file("paper-30a.txt")),
        ("png", small_png()),
    ]
}

/// Loads `bytes` through `load_map` from a file `m.EXT` in `dir` (a ROS YAML finds the real
/// images it names beside it).
fn load_file(dir: &std::path::Path, ext: &str, bytes: &[u8]) -> Result<(), TestCaseError> {
    let path = dir.join(format!("m.{ext}"));
    std::fs::write(&path, bytes).unwrap();
    match safenav_io::load_map(&path, &safenav_io::MapLoadOptions::default()) {
        Ok(m) => prop_assert_eq!(m.grid.len(), m.grid.width() * m.grid.height()),
        Err(e) => {
            let msg = e.to_string();
            prop_assert!(msg.contains("m."), "the error names the file: {}", msg);
        }
    }
    Ok(())
}

fn files_dir() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for image in ["TenByTen.pgm", "lse_arena.pgm"] {
        std::fs::write(dir.path().join(image), seed(&format!("ros/{image}"))).unwrap();
    }
    std::fs::write(
        dir.path().join("paper-20.txt"),
        scenario_file("paper-20.txt"),
    )
    .unwrap();
    dir
}

/// Parses scenario TOML (its map `paper-20.txt` beside it); when accepted, builds the run in both
/// profiles and simulates a few seconds: no panic, and nothing NaN in what comes back.
fn check_scenario(dir: &std::path::Path, text: &str) -> Result<(), TestCaseError> {
    use safenav::testing::audit_result;
    use safenav::{NavAlgorithm, Navigator, Profile, simulate};
    use safenav_io::{RunOptions, parse_scenario_str, prepare_run, robot_and_dwa};
    let path = dir.join("s.toml");
    let s = match parse_scenario_str(text, &path, |file, options| {
        safenav_io::load_map(dir.join(file), options)
    }) {
        Ok(s) => s,
        Err(e) => {
            let msg = e.to_string();
            // Map errors name the map file, every other error the scenario file.
            prop_assert!(
                msg.contains("s.toml")
                    || msg.contains(".txt")
                    || msg.contains(dir.to_str().unwrap()),
                "{}",
                msg
            );
            return Ok(());
        }
    };
    for profile in Profile::ALL {
        let (_, dwa) = robot_and_dwa(&s, profile);
        // Skip the simulation when one DWA cycle alone would be huge work (up to 10^9 steps
        // within the DWA's own limits): a bound to raise with the lead, not a panic.
        let steps = dwa.horizon_s / dwa.dt_s;
        if let safenav::Sampling::Resolution {
            v_res_m_s,
            omega_res_rad_s,
        } = dwa.sampling
            && (v_res_m_s < 1e-3 || omega_res_rad_s < 1e-3 || steps > 200.0)
        {
            continue;
        }
        let options = RunOptions {
            algorithm: NavAlgorithm::Fusion,
            profile,
            seed: 1,
            static_only: false,
        };
        let Ok(mut prepared) = prepare_run(&s, &options) else {
            continue;
        };
        prepared.config.max_time_s = prepared.config.max_time_s.min(3.0);
        if prepared.config.dt_s < 0.01 {
            continue;
        }
        let Ok(mut nav) = Navigator::new(&s.map.grid, s.start, s.goal, prepared.params) else {
            continue;
        };
        if let Ok(r) = simulate(
            &prepared.world,
            &s.map.grid,
            s.start,
            s.goal,
            &prepared.config,
            &mut nav,
        ) {
            let broken = audit_result(&r, &prepared.config, s.goal);
            prop_assert!(broken.is_empty(), "{:?}\n{}", broken, text);
        }
    }
    Ok(())
}

fn hostile_f64() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("-1.0".to_string()),
        Just("0.0".to_string()),
        Just("-0.0".to_string()),
        Just("1e-300".to_string()),
        Just("1e300".to_string()),
        Just("1e9".to_string()),
        Just("\"text\"".to_string()),
        Just("[1.0, 2.0]".to_string()),
        Just("18446744073709551616".to_string()),
        (1e-3f64..5.0).prop_map(|x| format!("{x:?}")),
        any::<f64>().prop_map(|x| format!("{x:?}").replace("NaN", "nan")),
    ]
}

fn scenario_key() -> impl Strategy<Value = (&'static str, &'static str)> {
    prop::sample::select(vec![
        ("map", "resolution_m"),
        ("map", "origin_m"),
        ("start", "yaw_deg"),
        ("start", "position_m"),
        ("goal", "position_m"),
        ("robot", "radius_m"),
        ("robot", "safety_distance_m"),
        ("robot", "max_speed_m_s"),
        ("robot", "max_omega_deg_s"),
        ("robot", "accel_m_s2"),
        ("robot", "omega_accel_deg_s2"),
        ("dwa", "v_resolution_m_s"),
        ("dwa", "omega_resolution_deg_s"),
        ("dwa", "dt_s"),
        ("dwa", "predict_s"),
        ("dwa", "alpha"),
        ("dwa", "beta"),
        ("dwa", "gamma"),
        ("dwa", "eta"),
        ("dwa", "d_max_m"),
        ("simulation", "dt_s"),
        ("simulation", "max_time_s"),
        ("simulation", "sensor_range_m"),
        ("simulation", "goal_tolerance_m"),
        ("simulation", "waypoint_radius_m"),
        ("simulation", "stuck_after_s"),
        ("", "random_moving_obstacles"),
    ])
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: fuzz_cases(128),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// Every loader through a file on disk: mutated real files (headers half of the time).
    #[test]
    fn mutated_real_files_through_load_map(
        which in 0usize..9,
        edits in proptest::collection::vec(edit(), 1..6),
    ) {
        let dir = files_dir();
        let files = real_files();
        let (ext, bytes) = &files[which % files.len()];
        load_file(dir.path(), ext, &mutate(bytes.clone(), &edits))?;
    }

    /// Random bytes under every extension.
    #[test]
    fn random_bytes_through_load_map(
        ext in prop::sample::select(vec!["pgm", "yaml", "map", "txt", "png"]),
        bytes in proptest::collection::vec(any::<u8>(), 0..300),
    ) {
        let dir = files_dir();
        load_file(dir.path(), ext, &bytes)?;
    }

    /// The built-in scenario files, mutated byte-wise.
    #[test]
    fn mutated_scenario_toml(
        which in prop::sample::select(vec!["paper-20.toml", "paper-30a.toml", "paper-40.toml"]),
        edits in proptest::collection::vec(edit(), 1..6),
    ) {
        let dir = files_dir();
        let mut base = String::from_utf8(scenario_file(which)).unwrap();
        // Every built-in is checked against the paper-20 map: the map line points there.
        base = base
            .lines()
            .map(|l| if l.starts_with("file = ") { "file = \"paper-20.txt\"".to_string() } else { l.to_string() })
            .collect::<Vec<_>>()
            .join("\n");
        let bytes = mutate(base.into_bytes(), &edits);
        check_scenario(dir.path(), &String::from_utf8_lossy(&bytes))?;
    }

    /// A valid scenario with hostile values (NaN, infinities, negatives, huge, tiny, wrong types)
    /// in random fields.
    #[test]
    fn hostile_scenario_values(
        values in proptest::collection::vec((scenario_key(), hostile_f64()), 1..5),
    ) {
        let dir = files_dir();
        let mut sections: std::collections::BTreeMap<&str, Vec<String>> = Default::default();
        sections.entry("map").or_default().push("file = \"paper-20.txt\"".into());
        for ((section, key), value) in &values {
            let pair = |v: &str| if key.ends_with("position_m") || key.ends_with("origin_m") {
                format!("{key} = [{v}, 1.0]")
            } else {
                format!("{key} = {v}")
            };
            sections.entry(section).or_default().push(pair(value));
        }
        let mut text = String::from("name = \"fuzz\"\n");
        if let Some(top) = sections.remove("") {
            text.push_str(&top.join("\n"));
            text.push('\n');
        }
        if !sections.contains_key("start") {
            text.push_str("[start]\ncell = [1, 18]\n");
        }
        if !sections.contains_key("goal") {
            text.push_str("[goal]\ncell = [17, 1]\n");
        }
        for (section, lines) in &sections {
            text.push_str(&format!("[{section}]\n"));
            let mut seen = std::collections::HashSet::new();
            for l in lines {
                // A duplicate key is a TOML error: keep the first.
                if seen.insert(l.split(" = ").next().unwrap_or_default().to_string()) {
                    text.push_str(l);
                    text.push('\n');
                }
            }
            if *section == "start" && !lines.iter().any(|l| l.starts_with("position_m")) {
                text.push_str("cell = [1, 18]\n");
            }
            if *section == "goal" && !lines.iter().any(|l| l.starts_with("position_m")) {
                text.push_str("cell = [17, 1]\n");
            }
        }
        check_scenario(dir.path(), &text)?;
    }
}
