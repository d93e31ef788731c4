//! ASCII grids, PNG pictures, and ROS maps with PNG / 16-bit / raw / scale / negate images.

mod common;

use std::path::Path;

use image::{ImageBuffer, Luma, LumaA, Rgb, Rgba};
use safenav::{Cell, CellState, OccupancyGrid, Point2};
use safenav_io::{
    GridFrame, PngOptions, RosMapMode, load_ascii_map, load_png_map, load_ros_map, parse_ascii_str,
    parse_png_bytes, to_ascii,
};

fn write(dir: &Path, name: &str, bytes: &[u8]) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

#[test]
fn ascii_markers_comments_crlf_and_flip() {
    let text = "; a comment\r\n\r\n#.G#\r\n; comment between rows\r\n?S..\r\n\r\n\r\n";
    let frame = GridFrame::new(0.5, Point2::new(1.0, -2.0));
    let m = parse_ascii_str(text, "mem.txt", &frame).unwrap();
    let g = &m.grid;
    assert_eq!((g.width(), g.height()), (4, 2));
    assert_eq!(g.resolution_m(), 0.5);
    assert_eq!(g.origin(), Point2::new(1.0, -2.0));
    // Top text line = grid row 1.
    assert_eq!(g.state(Cell::new(0, 1)), Some(CellState::Occupied));
    assert_eq!(g.state(Cell::new(3, 1)), Some(CellState::Occupied));
    assert_eq!(g.state(Cell::new(0, 0)), Some(CellState::Unknown));
    assert_eq!(g.state(Cell::new(2, 0)), Some(CellState::Free));
    assert_eq!(m.goal, Some(Cell::new(2, 1)));
    assert_eq!(m.start, Some(Cell::new(1, 0)));
    assert_eq!(g.state(Cell::new(2, 1)), Some(CellState::Free));
    assert_eq!(g.state(Cell::new(1, 0)), Some(CellState::Free));
    assert_eq!(m.to_ascii(), "#.G#\n?S..\n");
    assert_eq!(to_ascii(g), "#..#\n?...\n");
}

#[test]
fn ascii_round_trip_of_real_maps() {
    let frame = GridFrame::default();
    for file in ["ros/TenByTen.yaml", "ros/turtlebot3_world.yaml"] {
        let g = load_ros_map(common::data(file)).unwrap().grid;
        let text = to_ascii(&g);
        assert_eq!(text.lines().count(), g.height());
        let back = parse_ascii_str(
            &text,
            "rt.txt",
            &GridFrame::new(g.resolution_m(), g.origin()),
        )
        .unwrap();
        assert_eq!(back.grid, g, "{file}");
        assert_eq!((back.start, back.goal), (None, None));
    }
    let dir = tempfile::tempdir().unwrap();
    let g = safenav_io::load_movingai_map(common::data("movingai/dao/arena.map"), &frame).unwrap();
    let mut m = parse_ascii_str(&to_ascii(&g), "x", &frame).unwrap();
    m.start = Some(Cell::new(1, 37));
    m.goal = Some(Cell::new(1, 36));
    let p = write(dir.path(), "arena.grid", m.to_ascii().as_bytes());
    let back = load_ascii_map(&p, &frame).unwrap();
    assert_eq!(back, m);
}

#[test]
fn png_threshold_alpha_and_flip() {
    // 3 x 2 RGBA, top row first: black, luma-127 grey, luma-128 grey / white, transparent, red.
    let img: ImageBuffer<Rgba<u8>, Vec<u8>> = ImageBuffer::from_fn(3, 2, |x, y| match (x, y) {
        (0, 0) => Rgba([0, 0, 0, 255]),
        (1, 0) => Rgba([127, 127, 127, 255]),
        (2, 0) => Rgba([128, 128, 128, 255]),
        (0, 1) => Rgba([255, 255, 255, 255]),
        (1, 1) => Rgba([0, 0, 0, 0]),
        _ => Rgba([255, 0, 0, 255]), // luma 54
    });
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("pic.png");
    img.save(&p).unwrap();
    let opts = PngOptions {
        frame: GridFrame::new(0.1, Point2::new(0.0, 0.0)),
        threshold: 128,
    };
    let g = load_png_map(&p, &opts).unwrap();
    assert_eq!((g.width(), g.height()), (3, 2));
    assert_eq!(g.resolution_m(), 0.1);
    let s = |x, y| g.state(Cell::new(x, y)).unwrap();
    // Image row 0 (top) -> grid row 1.
    assert_eq!(s(0, 1), CellState::Occupied);
    assert_eq!(s(1, 1), CellState::Occupied);
    assert_eq!(s(2, 1), CellState::Free);
    assert_eq!(s(0, 0), CellState::Free);
    assert_eq!(s(1, 0), CellState::Unknown);
    assert_eq!(s(2, 0), CellState::Occupied);
    // A lower threshold frees the greys and the red.
    let g = load_png_map(
        &p,
        &PngOptions {
            threshold: 50,
            ..opts
        },
    )
    .unwrap();
    assert_eq!(g.state(Cell::new(1, 1)), Some(CellState::Free));
    assert_eq!(g.state(Cell::new(2, 0)), Some(CellState::Free));
    assert_eq!(g.state(Cell::new(0, 1)), Some(CellState::Occupied));
}

#[test]
fn png_of_other_colour_types() {
    let mut bytes = Vec::new();
    let gray16: ImageBuffer<Luma<u16>, Vec<u16>> =
        ImageBuffer::from_fn(2, 1, |x, _| Luma([if x == 0 { 1000 } else { 60000 }]));
    gray16
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .unwrap();
    let g = parse_png_bytes(&bytes, "g16.png", &PngOptions::default()).unwrap();
    assert_eq!(g.cells(), &[CellState::Occupied, CellState::Free]);

    let mut bytes = Vec::new();
    let rgb: ImageBuffer<Rgb<u8>, Vec<u8>> = ImageBuffer::from_fn(1, 2, |_, y| {
        if y == 0 {
            Rgb([10, 10, 10])
        } else {
            Rgb([250, 250, 250])
        }
    });
    rgb.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    )
    .unwrap();
    let g = parse_png_bytes(&bytes, "rgb.png", &PngOptions::default()).unwrap();
    // Top pixel (dark) is grid row 1.
    assert_eq!(g.cells(), &[CellState::Free, CellState::Occupied]);
}

const YAML_TAIL: &str =
    "resolution: 0.5\norigin: [1.5, -2.0, 0.0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

#[test]
fn ros_map_with_a_png_image_and_modes() {
    let dir = tempfile::tempdir().unwrap();
    // 4 x 1 grey+alpha: black, white, ROS-unknown grey 205, white half transparent.
    let img: ImageBuffer<LumaA<u8>, Vec<u8>> = ImageBuffer::from_fn(4, 1, |x, _| match x {
        0 => LumaA([0, 255]),
        1 => LumaA([255, 255]),
        2 => LumaA([205, 255]),
        _ => LumaA([255, 128]),
    });
    img.save(dir.path().join("m.png")).unwrap();
    let yaml = write(
        dir.path(),
        "m.yaml",
        format!("image: m.png\nnegate: false\n{YAML_TAIL}").as_bytes(),
    );
    let map = load_ros_map(&yaml).unwrap();
    assert_eq!(map.meta.thresholds.mode, RosMapMode::Trinary);
    assert_eq!(map.grid.origin(), Point2::new(1.5, -2.0));
    use CellState::*;
    // Trinary averages the alpha channel in as a fourth channel (nav2's map_io does): the opaque
    // grey 205 becomes (3 * 205/255 + 1) / 4 = 0.853 -> occ 0.147 -> free, and the half
    // transparent white (3 + 128/255) / 4 = 0.875 -> occ 0.125 -> free.
    assert_eq!(map.grid.cells(), &[Occupied, Free, Free, Free]);

    let yaml = write(
        dir.path(),
        "s.yaml",
        format!("image: m.png\nmode: scale\nnegate: 0\n{YAML_TAIL}").as_bytes(),
    );
    let map = load_ros_map(&yaml).unwrap();
    assert_eq!(map.meta.thresholds.mode, RosMapMode::Scale);
    // Scale: the not-opaque pixel is unknown.
    assert_eq!(map.grid.cells(), &[Occupied, Free, Unknown, Unknown]);

    // Negate, on an opaque grey image without alpha channel: black 0, white 255, grey 205.
    let grey: ImageBuffer<Luma<u8>, Vec<u8>> =
        ImageBuffer::from_fn(3, 1, |x, _| Luma([[0, 255, 205][x as usize]]));
    grey.save(dir.path().join("g.png")).unwrap();
    let yaml = write(
        dir.path(),
        "n.yaml",
        format!("image: g.png\nnegate: 1\n{YAML_TAIL}").as_bytes(),
    );
    let map = load_ros_map(&yaml).unwrap();
    assert!(map.meta.thresholds.negate);
    // Negate: occ = shade, so black is free, white occupied, grey 205 (occ 0.804) occupied.
    assert_eq!(map.grid.cells(), &[Free, Occupied, Occupied]);
}

#[test]
fn ros_map_with_16_bit_and_raw_pgms() {
    let dir = tempfile::tempdir().unwrap();
    // 16-bit P5, 2 x 2, top row first: [0, 65535] / [52685 (= 205 * 257), 65535].
    let mut pgm = b"P5\n# sixteen bits\n2 2\n65535\n".to_vec();
    for v in [0u16, 65535, 52685, 65535] {
        pgm.extend_from_slice(&v.to_be_bytes());
    }
    write(dir.path(), "w.pgm", &pgm);
    let yaml = write(
        dir.path(),
        "w.yaml",
        format!("image: w.pgm\nnegate: 0\n{YAML_TAIL}").as_bytes(),
    );
    let g = load_ros_map(&yaml).unwrap().grid;
    use CellState::*;
    // Grid row 0 = bottom = file row 1.
    assert_eq!(g.cells(), &[Unknown, Free, Occupied, Free]);

    // Raw mode, P2 ASCII: values are ROS occupancy percentages; > 100 is unknown.
    write(dir.path(), "r.pgm", b"P2\n5 1\n255\n0 19 50 100 255\n");
    let yaml = write(
        dir.path(),
        "r.yaml",
        format!("image: r.pgm\nmode: raw\nnegate: 0\n{YAML_TAIL}").as_bytes(),
    );
    let map = load_ros_map(&yaml).unwrap();
    assert_eq!(map.meta.thresholds.mode, RosMapMode::Raw);
    assert_eq!(map.grid.cells(), &[Free, Free, Unknown, Occupied, Unknown]);
}

#[test]
fn ros_image_absolute_path_and_extra_keys() {
    let dir = tempfile::tempdir().unwrap();
    let pgm = common::data("ros/TenByTen.pgm");
    let yaml = write(
        dir.path(),
        "abs.yaml",
        format!(
            "image: {}\nnegate: 0\nextra_key: [1, 2]\nelevation_image: nope.pgm\n{YAML_TAIL}",
            pgm.display()
        )
        .as_bytes(),
    );
    let map = load_ros_map(&yaml).unwrap();
    assert_eq!(map.meta.image_path, pgm);
    let reference = load_ros_map(common::data("ros/TenByTen.yaml"))
        .unwrap()
        .grid;
    assert_eq!(map.grid.cells(), reference.cells());
    assert_eq!(map.grid.resolution_m(), 0.5);
}

#[test]
fn parse_ascii_default_frame() {
    let m = parse_ascii_str("..\n##\n", Path::new("inline"), &GridFrame::default()).unwrap();
    let expected = OccupancyGrid::from_cells(
        2,
        2,
        1.0,
        Point2::default(),
        vec![
            CellState::Occupied,
            CellState::Occupied,
            CellState::Free,
            CellState::Free,
        ],
    )
    .unwrap();
    assert_eq!(m.grid, expected);
}
