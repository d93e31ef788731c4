//! The Moving AI loaders on every `.map` / `.scen` in `shared/data/movingai`.
//!
//! Cell counts per character were counted independently from the file bytes.

mod common;

use common::data;
use safenav::{Cell, CellState};
use safenav_io::{GridFrame, load_movingai_map, load_movingai_scen, movingai_cell};

struct Expect {
    map: &'static str,
    width: usize,
    height: usize,
    /// Lines of the .scen after its header.
    problems: usize,
    /// Blocked cells (`@`, `T`, `O`, `W`).
    blocked: usize,
}

const MAPS: &[Expect] = &[
    Expect {
        map: "movingai/dao/arena.map",
        width: 49,
        height: 49,
        problems: 160,
        blocked: 347,
    },
    Expect {
        map: "movingai/dao/arena2.map",
        width: 281,
        height: 209,
        problems: 910,
        blocked: 31_147 + 3271,
    },
    Expect {
        map: "movingai/dao/rmtst01.map",
        width: 182,
        height: 50,
        problems: 470,
        blocked: 1704 + 1773,
    },
    Expect {
        map: "movingai/maze/maze512-1-0.map",
        width: 512,
        height: 512,
        problems: 12_120,
        blocked: 131_073,
    },
    Expect {
        map: "movingai/maze/maze512-32-9.map",
        width: 512,
        height: 512,
        problems: 8010,
        blocked: 8352,
    },
    Expect {
        map: "movingai/random/random512-10-0.map",
        width: 512,
        height: 512,
        problems: 1780,
        blocked: 26_214 + 30,
    },
    Expect {
        map: "movingai/room/8room_000.map",
        width: 512,
        height: 512,
        problems: 2140,
        blocked: 54_913 + 589,
    },
    Expect {
        map: "movingai/street/Berlin_0_512.map",
        width: 512,
        height: 512,
        problems: 1870,
        blocked: 65_477,
    },
    Expect {
        map: "movingai/sc1/AcrosstheCape.map",
        width: 768,
        height: 768,
        problems: 2940,
        blocked: 167_922 + 29_615,
    },
];

#[test]
fn every_map_and_scen_loads_and_every_problem_is_on_passable_cells() {
    for e in MAPS {
        let g = load_movingai_map(data(e.map), &GridFrame::default())
            .unwrap_or_else(|err| panic!("{err}"));
        assert_eq!((g.width(), g.height()), (e.width, e.height), "{}", e.map);
        assert_eq!(g.resolution_m(), 1.0);
        assert_eq!(g.count(CellState::Occupied), e.blocked, "{}", e.map);
        assert_eq!(g.count(CellState::Unknown), 0, "{}", e.map);
        assert_eq!(
            g.count(CellState::Free),
            e.width * e.height - e.blocked,
            "{}",
            e.map
        );

        let scen = format!("{}.scen", e.map);
        let problems = load_movingai_scen(data(&scen)).unwrap_or_else(|err| panic!("{err}"));
        assert_eq!(problems.len(), e.problems, "{scen}");
        let expected_name = e.map.rsplit('/').next().unwrap();
        for (i, p) in problems.iter().enumerate() {
            let line = i + 2;
            assert_eq!(
                (p.map_width, p.map_height),
                (e.width, e.height),
                "{scen}:{line}"
            );
            assert!(
                p.map_name.ends_with(expected_name),
                "{scen}:{line}: {}",
                p.map_name
            );
            assert!(p.optimal_length.is_finite() && p.optimal_length >= 0.0);
            for (what, cell) in [("start", p.start_cell(&g)), ("goal", p.goal_cell(&g))] {
                let cell = cell.unwrap_or_else(|| panic!("{scen}:{line}: {what} off the map"));
                assert_eq!(
                    g.state(cell),
                    Some(CellState::Free),
                    "{scen}:{line}: {what} {cell} is not passable"
                );
            }
        }
    }
}

#[test]
fn rows_are_flipped_and_coordinates_convert() {
    let g = load_movingai_map(data("movingai/dao/arena.map"), &GridFrame::default()).unwrap();
    // arena.map: the top row (y = 0) is all trees; the first problem starts at (1, 11).
    for x in 0..49 {
        assert_eq!(g.state(Cell::new(x, 48)), Some(CellState::Occupied));
    }
    assert_eq!(movingai_cell(&g, 1, 11), Some(Cell::new(1, 37)));
    assert_eq!(movingai_cell(&g, 0, 0), Some(Cell::new(0, 48)));
    assert_eq!(movingai_cell(&g, 48, 48), Some(Cell::new(48, 0)));
    assert_eq!(movingai_cell(&g, 49, 0), None);
    assert_eq!(movingai_cell(&g, 0, 49), None);

    let problems = load_movingai_scen(data("movingai/dao/arena.map.scen")).unwrap();
    let first = &problems[0];
    assert_eq!(first.bucket, 0);
    assert_eq!(first.map_name, "maps/dao/arena.map");
    assert_eq!((first.start, first.goal), ((1, 11), (1, 12)));
    assert_eq!(first.optimal_length, 1.0);
    let last = problems.last().unwrap();
    assert_eq!((last.start, last.goal), ((1, 7), (47, 46)));
    assert_eq!(last.optimal_length, 62.1543);
}

#[test]
fn berlin_crlf_without_final_newline_matches_an_lf_copy() {
    let path = data("movingai/street/Berlin_0_512.map");
    let bytes = std::fs::read(&path).unwrap();
    assert!(bytes.windows(2).any(|w| w == b"\r\n") && !bytes.ends_with(b"\n"));
    let crlf = load_movingai_map(&path, &GridFrame::default()).unwrap();
    let lf = String::from_utf8(bytes).unwrap().replace("\r\n", "\n") + "\n";
    let lf = safenav_io::parse_movingai_str(&lf, "lf.map", &GridFrame::default()).unwrap();
    assert_eq!(crlf, lf);
}

#[test]
fn gppc_no_path_lines_are_kept() {
    // rmtst01 has two "no path" lines: length 0 with start != goal.
    let problems = load_movingai_scen(data("movingai/dao/rmtst01.map.scen")).unwrap();
    let no_path = problems
        .iter()
        .filter(|p| p.optimal_length == 0.0 && p.start != p.goal)
        .count();
    assert_eq!(no_path, 2);
}

#[test]
fn frame_parameter_is_applied() {
    let frame = GridFrame::new(0.25, safenav::Point2::new(-1.0, 2.0));
    let g = load_movingai_map(data("movingai/dao/arena.map"), &frame).unwrap();
    assert_eq!(g.resolution_m(), 0.25);
    assert_eq!(g.origin(), safenav::Point2::new(-1.0, 2.0));
}
