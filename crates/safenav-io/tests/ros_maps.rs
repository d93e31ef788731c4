//! The ROS map_server loader on every real map in `shared/data/ros`.
//!
//! Expected cell counts and pixel facts were computed independently (a few lines of Python over
//! the PGM bytes with nav2's trinary rule), not with this crate.

mod common;

use common::data;
use safenav::{Cell, CellState, OccupancyGrid, Point2};
use safenav_io::{MapError, RosMapMode, load_ros_map};

struct Expect {
    file: &'static str,
    width: usize,
    height: usize,
    resolution_m: f64,
    origin: (f64, f64),
    free_thresh: f64,
    mode: RosMapMode,
    /// (free, occupied, unknown) cells.
    counts: (usize, usize, usize),
}

const MAPS: &[Expect] = &[
    Expect {
        file: "ros/turtlebot3_world.yaml",
        width: 384,
        height: 384,
        resolution_m: 0.05,
        origin: (-10.0, -10.0),
        free_thresh: 0.196,
        mode: RosMapMode::Trinary,
        counts: (7903, 870, 138_683),
    },
    Expect {
        file: "ros/depot.yaml",
        width: 604,
        height: 307,
        resolution_m: 0.05,
        origin: (0.0, 0.0),
        free_thresh: 0.25,
        mode: RosMapMode::Trinary,
        // free_thresh 0.25 makes the grey 205 (occ 0.196) free: depot has no unknown cell.
        counts: (179_481, 5947, 0),
    },
    Expect {
        file: "ros/warehouse.yaml",
        width: 1006,
        height: 1674,
        resolution_m: 0.03,
        origin: (-15.1, -25.0),
        free_thresh: 0.1,
        mode: RosMapMode::Trinary,
        counts: (1_422_292, 30_951, 230_801),
    },
    Expect {
        file: "ros/TenByTen.yaml",
        width: 10,
        height: 10,
        resolution_m: 1.0,
        origin: (0.0, 0.0),
        free_thresh: 0.196,
        mode: RosMapMode::Trinary,
        counts: (78, 20, 2),
    },
    Expect {
        file: "ros/lse_arena.yaml",
        width: 80,
        height: 60,
        resolution_m: 0.05,
        origin: (0.0, 0.0),
        free_thresh: 0.196,
        mode: RosMapMode::Trinary,
        counts: (4455, 345, 0),
    },
    Expect {
        file: "ros/willow-full.yaml",
        width: 584,
        height: 526,
        resolution_m: 0.1,
        origin: (0.0, 0.0),
        free_thresh: 0.196,
        mode: RosMapMode::Trinary,
        counts: (134_715, 6961, 165_508),
    },
];

fn counts(g: &OccupancyGrid) -> (usize, usize, usize) {
    (
        g.count(CellState::Free),
        g.count(CellState::Occupied),
        g.count(CellState::Unknown),
    )
}

#[test]
fn every_real_ros_map_loads_with_its_known_facts() {
    for e in MAPS {
        let map = load_ros_map(data(e.file)).unwrap_or_else(|err| panic!("{}: {err}", e.file));
        let g = &map.grid;
        assert_eq!((g.width(), g.height()), (e.width, e.height), "{}", e.file);
        assert_eq!(g.resolution_m(), e.resolution_m, "{}", e.file);
        assert_eq!(map.meta.resolution_m, e.resolution_m, "{}", e.file);
        assert_eq!(
            g.origin(),
            Point2::new(e.origin.0, e.origin.1),
            "{}",
            e.file
        );
        assert_eq!(map.meta.origin, g.origin(), "{}", e.file);
        assert_eq!(map.meta.thresholds.occupied_thresh, 0.65, "{}", e.file);
        assert_eq!(map.meta.thresholds.free_thresh, e.free_thresh, "{}", e.file);
        assert_eq!(map.meta.thresholds.mode, e.mode, "{}", e.file);
        assert!(!map.meta.thresholds.negate, "{}", e.file);
        assert!(map.meta.image_path.is_file(), "{}", e.file);
        let (free, occ, unk) = counts(g);
        assert!(
            free > 0 && occ > 0,
            "{}: needs free and occupied cells",
            e.file
        );
        assert_eq!(
            (free, occ, unk),
            e.counts,
            "{}: (free, occupied, unknown)",
            e.file
        );
        // The world extent follows from origin + size x resolution.
        let b = g.bounds();
        assert!((b.max.x - (e.origin.0 + e.width as f64 * e.resolution_m)).abs() < 1e-9);
        assert!((b.max.y - (e.origin.1 + e.height as f64 * e.resolution_m)).abs() < 1e-9);
    }
}

#[test]
fn ten_by_ten_cells_match_the_pgm_pixels_flipped() {
    // TenByTen.pgm rows, top row first (pixel values):
    //  0: 255 x10            5: 179 179 255 ...      8: 255 x7, 0 0 0
    //  2: 255 x7, 26 26 26   3/4: 255 255 255 255 51 255 255 26 26 26
    //  7: 255 255 255 26 26 26 255 ...               9: 255 x7, 0 0 0
    let g = load_ros_map(data("ros/TenByTen.yaml")).unwrap().grid;
    let at = |col: usize, file_row: usize| g.state(Cell::new(col, 9 - file_row)).unwrap();
    // Black (0) bottom-right block: file rows 8-9, columns 7-9 -> grid rows 0-1.
    for col in 7..10 {
        assert_eq!(g.state(Cell::new(col, 0)), Some(CellState::Occupied));
        assert_eq!(g.state(Cell::new(col, 1)), Some(CellState::Occupied));
        // Its mirror at the top of the grid is free (file rows 0-1 are white).
        assert_eq!(g.state(Cell::new(col, 9)), Some(CellState::Free));
        assert_eq!(g.state(Cell::new(col, 8)), Some(CellState::Free));
    }
    // 26 -> occ 0.898: occupied.
    assert_eq!(at(7, 2), CellState::Occupied);
    assert_eq!(g.state(Cell::new(7, 7)), Some(CellState::Occupied));
    assert_eq!(at(3, 7), CellState::Occupied);
    assert_eq!(g.state(Cell::new(3, 2)), Some(CellState::Occupied));
    // 51 -> occ 0.8: occupied.
    assert_eq!(at(4, 3), CellState::Occupied);
    assert_eq!(at(4, 4), CellState::Occupied);
    // 179 -> occ 0.298, between the thresholds: unknown (file row 5 = grid row 4).
    assert_eq!(g.state(Cell::new(0, 4)), Some(CellState::Unknown));
    assert_eq!(g.state(Cell::new(1, 4)), Some(CellState::Unknown));
    assert_eq!(g.state(Cell::new(2, 4)), Some(CellState::Free));
    // 255 -> free.
    assert_eq!(g.state(Cell::new(0, 0)), Some(CellState::Free));
    assert_eq!(g.state(Cell::new(0, 9)), Some(CellState::Free));
    // World frame: the centre of grid cell (7, 0) is at (7.5, 0.5).
    assert_eq!(g.world_from_cell(Cell::new(7, 0)), Point2::new(7.5, 0.5));
}

#[test]
fn large_maps_are_flipped() {
    // (yaml, file column, file row, state at that file pixel, state at its vertical mirror),
    // from the PGM bytes.
    let cases = [
        (
            "ros/depot.yaml",
            157,
            0,
            CellState::Occupied,
            CellState::Free,
        ),
        (
            "ros/lse_arena.yaml",
            40,
            13,
            CellState::Occupied,
            CellState::Free,
        ),
        (
            "ros/turtlebot3_world.yaml",
            178,
            132,
            CellState::Occupied,
            CellState::Unknown,
        ),
        (
            "ros/warehouse.yaml",
            9,
            0,
            CellState::Occupied,
            CellState::Unknown,
        ),
        (
            "ros/willow-full.yaml",
            454,
            0,
            CellState::Free,
            CellState::Unknown,
        ),
    ];
    for (file, col, file_row, at, mirror) in cases {
        let g = load_ros_map(data(file)).unwrap().grid;
        let h = g.height();
        assert_eq!(
            g.state(Cell::new(col, h - 1 - file_row)),
            Some(at),
            "{file}"
        );
        assert_eq!(g.state(Cell::new(col, file_row)), Some(mirror), "{file}");
    }
}

#[test]
fn empty_room_names_a_missing_image() {
    let yaml = data("ros/empty_room.yaml");
    let err = load_ros_map(&yaml).unwrap_err();
    let msg = err.to_string();
    match &err {
        MapError::MissingImage {
            path,
            image,
            looked_for,
        } => {
            assert_eq!(path, &yaml);
            assert_eq!(image.to_str(), Some("empty.pgm"));
            assert!(looked_for.is_absolute(), "{msg}");
            assert!(looked_for.ends_with("ros/empty.pgm"), "{msg}");
        }
        other => panic!("expected MissingImage, got {other:?}"),
    }
    assert!(msg.starts_with(&yaml.display().to_string()), "{msg}");
    assert!(msg.contains("empty_room.yaml"), "{msg}");
    assert!(msg.contains("image \"empty.pgm\" not found"), "{msg}");
    // The PGM that does exist beside it is a valid 200 x 200 image.
    let pgm = safenav_io::load_pgm_map(
        data("ros/empty_room.pgm"),
        &safenav_io::GridFrame::new(0.1, Point2::new(-10.0, -10.0)),
        &safenav_io::RosThresholds::default(),
    )
    .unwrap();
    assert_eq!((pgm.width(), pgm.height()), (200, 200));
    assert_eq!(counts(&pgm), (39_604, 396, 0));
}
