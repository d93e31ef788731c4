//! The built-in scenarios load, and scenario files give errors that name the key.

use std::path::Path;

use safenav_io::{ScenarioError, builtin_scenario_names, load_builtin_scenario, load_scenario};

#[test]
fn every_builtin_loads_with_free_start_and_goal() {
    let names = builtin_scenario_names();
    assert!(names.len() >= 5);
    for name in names {
        let s = load_builtin_scenario(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(s.name, name);
        assert!(!s.map.grid.is_blocked(s.start_cell), "{name}");
        assert!(!s.map.grid.is_blocked(s.goal_cell), "{name}");
        assert_eq!(s.map.grid.resolution_m(), 0.2);
        assert!((s.safety_distance_m - 0.2).abs() < 1e-12);
        assert!(!s.description.is_empty());
    }
    let s = load_builtin_scenario("paper-20").unwrap();
    assert_eq!((s.map.grid.width(), s.map.grid.height()), (20, 20));
    // File row 18 (from the top) is grid row 1.
    assert_eq!((s.start_cell.x, s.start_cell.y), (1, 1));
    assert!((s.start.yaw - 45f64.to_radians()).abs() < 1e-12);
}

#[test]
fn unknown_builtin_lists_the_known_ones() {
    let e = load_builtin_scenario("paper-99").unwrap_err().to_string();
    assert!(e.contains("paper-99") && e.contains("paper-20"), "{e}");
}

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn scenario_file_errors_name_the_key() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "m.txt", "S...\n.##.\n...G\n");
    let ok = "name = \"t\"\n[map]\nfile = \"m.txt\"\nresolution_m = 0.5\n";
    let p = write(dir.path(), "ok.toml", ok);
    let s = load_scenario(&p).unwrap();
    assert_eq!((s.start_cell.x, s.start_cell.y), (0, 2));
    assert_eq!((s.goal.x, s.goal.y), (1.75, 0.25));

    let cases: &[(&str, &str)] = &[
        (
            "name = \"t\"\nbogus = 1\n[map]\nfile = \"m.txt\"\n",
            "bogus",
        ),
        (
            "name = \"t\"\n[map]\nfile = \"m.txt\"\nresolution_m = -1.0\n",
            "map.resolution_m",
        ),
        (
            "name = \"t\"\n[map]\nfile = \"m.txt\"\n[start]\ncell = [9, 0]\n",
            "start.cell",
        ),
        (
            "name = \"t\"\n[map]\nfile = \"m.txt\"\n[goal]\ncell = [1, 1]\n",
            "occupied",
        ),
        (
            "name = \"t\"\n[map]\nfile = \"m.txt\"\n[robot]\nradius_m = nan\n",
            "robot.radius_m",
        ),
        (
            "name = \"t\"\n[map]\nfile = \"missing.txt\"\n",
            "missing.txt",
        ),
        (
            "name = \"t\"\n[map]\nfile = \"m.txt\"\n[start]\nyaw_deg = 3.0\n",
            "start",
        ),
        ("[map]\nfile = \"m.txt\"\n", "name"),
        ("name = 3\n[map]\nfile = \"m.txt\"\n", "name"),
        (
            concat!(
                "name = \"t\"\n[map]\nfile = \"m.txt\"\n[[moving_obstacles]]\nshape = \"square\"\n",
                "from_m = [0.0, 0.0]\nto_m = [1.0, 0.0]\nspeed_m_s = -1.0\n"
            ),
            "moving_obstacles[0]",
        ),
        (
            concat!(
                "name = \"t\"\n[map]\nfile = \"m.txt\"\n[[moving_obstacles]]\nshape = \"hexagon\"\n",
                "from_m = [0.0, 0.0]\nto_m = [1.0, 0.0]\nspeed_m_s = 1.0\n"
            ),
            "hexagon",
        ),
        (
            concat!(
                "name = \"t\"\n[map]\nfile = \"m.txt\"\n[[moving_obstacles]]\nshape = \"disc\"\n",
                "from_m = [0.0, 0.0]\nto_m = [1.0, 0.0]\nspeed_m_s = 1.0\nspeeed = 2\n"
            ),
            "speeed",
        ),
        (
            "name = \"t\"\n[map]\nfile = \"m.txt\"\n[[unmapped_obstacles]]\ncells = [[9, 9]]\n",
            "unmapped_obstacles[0].cells",
        ),
        (
            "name = \"t\"\n[map]\nfile = \"m.txt\"\n[dwa]\nalpha = -0.5\n",
            "dwa.alpha",
        ),
        (
            "name = \"t\"\n[map]\nfile = \"m.txt\"\n[simulation]\nsensor_range_m = 0.0\n",
            "simulation.sensor_range_m",
        ),
        (
            "name = \"t\"\n[map]\nfile = \"m.txt\"\n[robot]\npreset = \"turbo\"\n",
            "turbo",
        ),
        (
            "name = \"t\"\n[map]\nfile = \"m.txt\"\n[robot]\nmax_speed_m_s = inf\n",
            "robot.max_speed_m_s",
        ),
    ];
    for (i, (text, needle)) in cases.iter().enumerate() {
        let p = write(dir.path(), &format!("bad{i}.toml"), text);
        let e = load_scenario(&p).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains(&format!("bad{i}.toml")) || matches!(e, ScenarioError::Map(_)),
            "{msg}"
        );
        assert!(
            msg.contains(needle),
            "case {i}: {msg:?} should mention {needle:?}"
        );
    }
    let e = load_scenario(dir.path().join("nope.toml")).unwrap_err();
    assert!(matches!(e, ScenarioError::Io { .. }), "{e}");
}

#[test]
fn scenario_dynamics_parse() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "m.txt", "S...\n.##.\n...G\n");
    let text = concat!(
        "name = \"t\"\nrandom_moving_obstacles = 2\n[map]\nfile = \"m.txt\"\nresolution_m = 0.5\n",
        "[robot]\npreset = \"paper-ros-experiment\"\nmax_speed_m_s = 0.5\n",
        "[dwa]\nalpha = 0.5\n[simulation]\nsensor_range_m = 1.5\n",
        "[[moving_obstacles]]\nshape = \"disc\"\nsize_m = 0.3\nfrom_m = [0.25, 0.75]\nto_m = [1.75, 0.75]\nspeed_m_s = 0.2\n",
        "[[unmapped_obstacles]]\ncells = [[3, 1]]\n",
    );
    let s = load_scenario(write(dir.path(), "dyn.toml", text)).unwrap();
    assert_eq!(s.random_moving_obstacles, 2);
    assert_eq!(s.robot.preset, safenav_io::RobotPreset::PaperRosExperiment);
    assert_eq!(s.robot.max_speed_m_s, Some(0.5));
    assert_eq!(s.dwa.alpha, Some(0.5));
    assert_eq!(s.simulation.sensor_range_m, Some(1.5));
    assert_eq!(s.moving_obstacles.len(), 1);
    assert_eq!(
        s.moving_obstacles[0].shape,
        safenav::ObstacleShape::Disc { radius_m: 0.15 }
    );
    // File row 1 of a 3-row map is grid row 1.
    assert_eq!(s.unmapped_cells, vec![safenav::Cell::new(3, 1)]);
}
