//! `load_map`: dispatch on extension, options, and file-coordinate conversion.

mod common;

use common::data;
use safenav::{Cell, CellState, Point2};
use safenav_io::{LoadedMap, MapError, MapFormat, MapLoadOptions, load_map, to_ascii};

#[test]
fn dispatches_on_extension() {
    let opts = MapLoadOptions::default();
    let ros = load_map(data("ros/TenByTen.yaml"), &opts).unwrap();
    assert_eq!(ros.format, MapFormat::Ros);
    assert!(ros.ros.is_some());
    assert_eq!(ros.source, data("ros/TenByTen.yaml"));

    let pgm = load_map(data("ros/TenByTen.pgm"), &opts).unwrap();
    assert_eq!(pgm.format, MapFormat::Pgm);
    assert_eq!(
        pgm.grid, ros.grid,
        "TenByTen.yaml is trinary 0.65 / 0.196 at 1 m, origin 0"
    );

    let mai = load_map(data("movingai/dao/arena.map"), &opts).unwrap();
    assert_eq!(mai.format, MapFormat::MovingAi);
    assert_eq!((mai.grid.width(), mai.grid.height()), (49, 49));

    let dir = tempfile::tempdir().unwrap();
    for ext in ["txt", "grid", "ASCII"] {
        let p = dir.path().join(format!("m.{ext}"));
        std::fs::write(&p, "S.#\n?.G\n").unwrap();
        let m = load_map(&p, &opts).unwrap();
        assert_eq!(m.format, MapFormat::Ascii);
        assert_eq!(m.start, Some(Cell::new(0, 1)));
        assert_eq!(m.goal, Some(Cell::new(2, 0)));
    }
    let p = dir.path().join("m.png");
    image::GrayImage::from_fn(2, 1, |x, _| image::Luma([if x == 0 { 0 } else { 255 }]))
        .save(&p)
        .unwrap();
    let png = load_map(&p, &opts).unwrap();
    assert_eq!(png.format, MapFormat::Png);
    assert_eq!(png.grid.cells(), &[CellState::Occupied, CellState::Free]);

    let err = load_map(dir.path().join("m.bmp"), &opts).unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, MapError::UnsupportedFormat { .. }), "{msg}");
    assert!(msg.contains("m.bmp") && msg.contains("\"bmp\""), "{msg}");
    let err = load_map(dir.path().join("noext"), &opts).unwrap_err();
    assert!(err.to_string().contains("(none)"), "{err}");
}

#[test]
fn options_set_the_frame_and_override_ros() {
    let opts = MapLoadOptions {
        resolution_m: Some(0.2),
        origin: Some(Point2::new(3.0, 4.0)),
        png_threshold: 128,
        ..MapLoadOptions::default()
    };
    let mai = load_map(data("movingai/dao/arena.map"), &opts).unwrap();
    assert_eq!(mai.grid.resolution_m(), 0.2);
    assert_eq!(mai.grid.origin(), Point2::new(3.0, 4.0));
    let ros = load_map(data("ros/turtlebot3_world.yaml"), &opts).unwrap();
    assert_eq!(ros.grid.resolution_m(), 0.2);
    assert_eq!(ros.grid.origin(), Point2::new(3.0, 4.0));
    // The YAML's own values stay in the metadata.
    assert_eq!(ros.ros.as_ref().unwrap().resolution_m, 0.05);
    let plain = load_map(
        data("ros/turtlebot3_world.yaml"),
        &MapLoadOptions::default(),
    )
    .unwrap();
    assert_eq!(plain.grid.origin(), Point2::new(-10.0, -10.0));
    assert_eq!(plain.grid.cells(), ros.grid.cells());
    // A bad override is refused with the file named.
    let bad = MapLoadOptions {
        resolution_m: Some(-1.0),
        ..MapLoadOptions::default()
    };
    let err = load_map(data("ros/TenByTen.yaml"), &bad).unwrap_err();
    assert!(matches!(err, MapError::Grid { .. }), "{err}");
    assert!(err.to_string().contains("TenByTen.yaml"), "{err}");
}

#[test]
fn file_coordinates_count_rows_from_the_top() {
    let check = |m: &LoadedMap| {
        let h = m.grid.height();
        assert_eq!(m.cell_from_file_coords(0, 0), Some(Cell::new(0, h - 1)));
        assert_eq!(m.cell_from_file_coords(2, h - 1), Some(Cell::new(2, 0)));
        assert_eq!(m.cell_from_file_coords(m.grid.width(), 0), None);
        assert_eq!(m.cell_from_file_coords(0, h), None);
    };
    let opts = MapLoadOptions::default();
    let ros = load_map(data("ros/TenByTen.yaml"), &opts).unwrap();
    check(&ros);
    // TenByTen pixel (column 7, row 8 from the top) is black.
    let c = ros.cell_from_file_coords(7, 8).unwrap();
    assert_eq!(ros.grid.state(c), Some(CellState::Occupied));
    assert_eq!(c, Cell::new(7, 1));

    let mai = load_map(data("movingai/dao/arena.map"), &opts).unwrap();
    check(&mai);
    // Moving AI file coordinates are the .scen coordinates.
    let scen = safenav_io::load_movingai_scen(data("movingai/dao/arena.map.scen")).unwrap();
    let p = &scen[0];
    assert_eq!(
        mai.cell_from_file_coords(p.start.0, p.start.1),
        p.start_cell(&mai.grid)
    );

    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("a.txt");
    std::fs::write(&path, to_ascii(&mai.grid)).unwrap();
    let ascii = load_map(&path, &opts).unwrap();
    check(&ascii);
    assert_eq!(ascii.grid.cells(), mai.grid.cells());
}
