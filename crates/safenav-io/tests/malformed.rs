//! Malformed input for every loader: each case asserts the error variant AND that the message
//! names the file and the specific problem.

mod common;

use std::path::{Path, PathBuf};

use safenav::{GridError, Point2};
use safenav_io::{
    GridFrame, MapError, MapLoadOptions, PngOptions, RosThresholds, load_ascii_map, load_map,
    load_movingai_map, load_movingai_scen, load_pgm_map, load_png_map, load_ros_map,
    parse_ascii_str, parse_movingai_scen_str, parse_movingai_str, parse_pgm_bytes, parse_png_bytes,
    parse_ros_yaml,
};

/// Asserts that `result` is an error matching `pattern` whose message starts with the path and
/// contains each needle.
macro_rules! assert_err {
    ($result:expr, $pattern:pat $(if $guard:expr)?, $path:expr, [$($needle:expr),* $(,)?]) => {{
        let err = match $result {
            Ok(_) => panic!("expected an error, got Ok"),
            Err(e) => e,
        };
        let msg = err.to_string();
        assert!(matches!(err, $pattern $(if $guard)?), "wrong variant: {err:?}\nmessage: {msg}");
        let path: &Path = $path.as_ref();
        assert!(
            msg.starts_with(&path.display().to_string()),
            "message does not start with {}: {msg}",
            path.display()
        );
        $(assert!(msg.contains($needle), "message lacks {:?}: {msg}", $needle);)*
        err
    }};
}

struct Dir(tempfile::TempDir);

impl Dir {
    fn new() -> Self {
        Dir(tempfile::tempdir().unwrap())
    }
    fn write(&self, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
        let p = self.0.path().join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    }
}

// ---------------------------------------------------------------- ROS YAML

const GOOD_YAML: &str = "image: TenByTen.pgm\nresolution: 1.0\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

/// A temp dir holding TenByTen.pgm and a YAML made from GOOD_YAML with `line` replaced.
fn ros_case(name: &str, key: &str, replacement: &str) -> (Dir, PathBuf) {
    let dir = Dir::new();
    dir.write(
        "TenByTen.pgm",
        std::fs::read(common::data("ros/TenByTen.pgm")).unwrap(),
    );
    let yaml: String = GOOD_YAML
        .lines()
        .map(|l| {
            if l.starts_with(&format!("{key}:")) {
                replacement.to_string()
            } else {
                l.to_string()
            }
        })
        .filter(|l| !l.is_empty())
        .map(|l| l + "\n")
        .collect();
    let path = dir.write(name, yaml);
    (dir, path)
}

#[test]
fn ros_good_yaml_loads() {
    let (_d, p) = ros_case("good.yaml", "none", "");
    let map = load_ros_map(&p).unwrap();
    assert_eq!(map.grid.width(), 10);
}

#[test]
fn ros_empty_and_missing_files() {
    let dir = Dir::new();
    let p = dir.write("empty.yaml", "");
    assert_err!(
        load_ros_map(&p),
        MapError::Empty { .. },
        p,
        ["empty.yaml", "empty"]
    );
    let p = dir.write("comments.yaml", "# only a comment\n\n");
    assert_err!(
        load_ros_map(&p),
        MapError::Empty { .. },
        p,
        ["file is empty"]
    );
    let p = dir.0.path().join("nope.yaml");
    assert_err!(
        load_ros_map(&p),
        MapError::Io { .. },
        p,
        ["nope.yaml", "cannot read"]
    );
}

#[test]
fn ros_bad_resolution() {
    let (_d, p) = ros_case("abc.yaml", "resolution", "resolution: abc");
    assert_err!(
        load_ros_map(&p),
        MapError::Field { ref field, line: Some(2), .. } if field == "resolution",
        p,
        ["abc.yaml", "field `resolution` (line 2)", "must be a number", "\"abc\""]
    );
    let (_d, p) = ros_case("neg.yaml", "resolution", "resolution: -1");
    assert_err!(
        load_ros_map(&p),
        MapError::Field { ref field, .. } if field == "resolution",
        p,
        ["neg.yaml", "resolution", "> 0", "got -1"]
    );
    let (_d, p) = ros_case("nan.yaml", "resolution", "resolution: .nan");
    assert_err!(
        load_ros_map(&p),
        MapError::Field { ref field, .. } if field == "resolution",
        p,
        ["nan.yaml", "resolution", "finite", "NaN"]
    );
    let (_d, p) = ros_case("zero.yaml", "resolution", "resolution: 0");
    assert_err!(
        load_ros_map(&p),
        MapError::Field { .. },
        p,
        ["resolution", "got 0"]
    );
    let (_d, p) = ros_case("missing.yaml", "resolution", "");
    assert_err!(
        load_ros_map(&p),
        MapError::Field { ref field, line: None, .. } if field == "resolution",
        p,
        ["missing.yaml", "field `resolution`", "is missing"]
    );
}

#[test]
fn ros_bad_origin_and_yaw() {
    let (_d, p) = ros_case("yaw.yaml", "origin", "origin: [1.0, 2.0, 0.5]");
    assert_err!(
        load_ros_map(&p),
        MapError::Field { ref field, line: Some(3), .. } if field == "origin",
        p,
        ["yaw.yaml", "field `origin`", "yaw is 0.5 rad", "only yaw 0"]
    );
    let (_d, p) = ros_case("two.yaml", "origin", "origin: [1.0, 2.0]");
    assert_err!(
        load_ros_map(&p),
        MapError::Field { ref field, .. } if field == "origin",
        p,
        ["two.yaml", "3 elements", "got 2"]
    );
    let (_d, p) = ros_case("str.yaml", "origin", "origin: [1.0, x, 0]");
    assert_err!(
        load_ros_map(&p),
        MapError::Field { .. },
        p,
        ["origin", "y must be a number", "\"x\""]
    );
    let (_d, p) = ros_case("inf.yaml", "origin", "origin: [.inf, 0, 0]");
    assert_err!(
        load_ros_map(&p),
        MapError::Field { .. },
        p,
        ["origin", "x must be a finite number"]
    );
    let (_d, p) = ros_case("scalar.yaml", "origin", "origin: 5");
    assert_err!(
        load_ros_map(&p),
        MapError::Field { .. },
        p,
        ["origin", "list of 3 numbers"]
    );
}

#[test]
fn ros_bad_negate_thresholds_mode_image() {
    let (_d, p) = ros_case("negate.yaml", "negate", "negate: 2");
    assert_err!(
        load_ros_map(&p),
        MapError::Field { .. },
        p,
        ["negate.yaml", "`negate`", "0, 1, true or false", "got 2"]
    );
    let (_d, p) = ros_case("occ.yaml", "occupied_thresh", "occupied_thresh: 1.5");
    assert_err!(
        load_ros_map(&p),
        MapError::Field { .. },
        p,
        ["`occupied_thresh`", "[0, 1]", "1.5"]
    );
    let (_d, p) = ros_case("free.yaml", "free_thresh", "free_thresh: 0.7");
    assert_err!(
        load_ros_map(&p),
        MapError::Field { ref field, .. } if field == "free_thresh",
        p,
        ["free.yaml", "free_thresh 0.7 is greater than occupied_thresh 0.65"]
    );
    let (_d, p) = ros_case("mode.yaml", "negate", "negate: 0\nmode: fancy");
    assert_err!(load_ros_map(&p), MapError::Field { ref field, .. } if field == "mode", p, ["`mode`", "\"fancy\"", "trinary"]);
    let (_d, p) = ros_case("noimg.yaml", "image", "image: \"\"");
    assert_err!(load_ros_map(&p), MapError::Field { ref field, .. } if field == "image", p, ["`image`", "non-empty"]);
    let (_d, p) = ros_case("nullimg.yaml", "image", "image:");
    assert_err!(load_ros_map(&p), MapError::Field { ref field, .. } if field == "image", p, ["`image`"]);
}

#[test]
fn ros_missing_and_broken_image() {
    let (d, p) = ros_case("gone.yaml", "image", "image: sub/gone.pgm");
    let err = assert_err!(
        load_ros_map(&p),
        MapError::MissingImage { .. },
        p,
        [
            "gone.yaml",
            "image \"sub/gone.pgm\" not found",
            "looked for"
        ]
    );
    let MapError::MissingImage { looked_for, .. } = err else {
        unreachable!()
    };
    assert_eq!(looked_for, d.0.path().join("sub/gone.pgm"));

    // A truncated PGM: the error names the PGM and the byte counts.
    let (d, p) = ros_case("trunc.yaml", "image", "image: cut.pgm");
    let full = std::fs::read(common::data("ros/TenByTen.pgm")).unwrap();
    let cut = d.write("cut.pgm", &full[..full.len() - 30]);
    assert_err!(
        load_ros_map(&p),
        MapError::Truncated {
            expected: 100,
            actual: 70,
            unit: "bytes",
            ..
        },
        cut,
        ["cut.pgm", "expected 100 bytes, got 70"]
    );

    // An image that is neither PGM nor PNG.
    let (d, p) = ros_case("txt.yaml", "image", "image: notes.txt");
    let notes = d.write("notes.txt", "hello, not an image");
    assert_err!(
        load_ros_map(&p),
        MapError::UnsupportedFormat { .. },
        notes,
        ["notes.txt", "not a PGM or PNG"]
    );
}

#[test]
fn ros_malformed_yaml_and_non_utf8() {
    let dir = Dir::new();
    let p = dir.write(
        "syntax.yaml",
        "image: a.pgm\nresolution: [0.05\norigin: [0, 0, 0]\n",
    );
    assert_err!(
        load_ros_map(&p),
        MapError::Parse { .. },
        p,
        ["syntax.yaml", "invalid YAML"]
    );
    let p = dir.write("dup.yaml", format!("{GOOD_YAML}resolution: 2.0\n"));
    assert_err!(
        load_ros_map(&p),
        MapError::Parse { .. },
        p,
        ["dup.yaml", "invalid YAML"]
    );
    let p = dir.write("list.yaml", "- 1\n- 2\n");
    assert_err!(
        load_ros_map(&p),
        MapError::Parse { .. },
        p,
        ["list.yaml", "invalid YAML"]
    );
    let mut bytes = b"image: a.pgm\nresolution: 0.0".to_vec();
    bytes.extend_from_slice(&[0xFF, 0xFE]);
    bytes.extend_from_slice(b"5\n");
    let p = dir.write("binary.yaml", bytes);
    assert_err!(
        load_ros_map(&p),
        MapError::Parse { line: 2, .. },
        p,
        ["binary.yaml:2:", "not valid UTF-8", "0xFF", "column 16"]
    );
    // In memory, the name given is used.
    assert_err!(
        parse_ros_yaml("image: x.pgm\n", "inline.yaml"),
        MapError::Field { .. },
        "inline.yaml",
        ["`resolution`", "missing"]
    );
}

// ---------------------------------------------------------------- PGM

fn frame() -> GridFrame {
    GridFrame::default()
}

fn pgm(bytes: &[u8], name: &str) -> Result<safenav::OccupancyGrid, MapError> {
    parse_pgm_bytes(bytes, name, &frame(), &RosThresholds::default())
}

#[test]
fn pgm_empty_truncated_and_bad_headers() {
    let dir = Dir::new();
    let p = dir.write("empty.pgm", "");
    assert_err!(
        load_pgm_map(&p, &frame(), &RosThresholds::default()),
        MapError::Empty { .. },
        p,
        ["empty.pgm", "file is empty", "PGM"]
    );
    let full = std::fs::read(common::data("ros/TenByTen.pgm")).unwrap();
    let p = dir.write("short.pgm", &full[..full.len() - 1]);
    assert_err!(
        load_pgm_map(&p, &frame(), &RosThresholds::default()),
        MapError::Truncated {
            expected: 100,
            actual: 99,
            ..
        },
        p,
        ["short.pgm", "truncated", "expected 100 bytes, got 99"]
    );
    // Header only.
    assert_err!(
        pgm(b"P5\n4 4\n255", "hdr.pgm"),
        MapError::Truncated {
            expected: 16,
            actual: 0,
            ..
        },
        "hdr.pgm",
        ["expected 16 bytes, got 0"]
    );
    assert_err!(
        pgm(b"P5\n4 4\n", "nomax.pgm"),
        MapError::Pgm { .. },
        "nomax.pgm",
        ["before the maxval"]
    );
    // 16-bit samples need two bytes each.
    assert_err!(
        pgm(b"P5 2 2 65535\n\x00\x01\x00\x02\x00", "w.pgm"),
        MapError::Truncated {
            expected: 8,
            actual: 5,
            ..
        },
        "w.pgm",
        ["expected 8 bytes, got 5"]
    );
    // P2 with too few samples.
    assert_err!(
        pgm(b"P2\n3 2\n255\n0 0 0\n0\n", "few.pgm"),
        MapError::Truncated {
            expected: 6,
            actual: 4,
            unit: "samples",
            ..
        },
        "few.pgm",
        ["expected 6 samples, got 4"]
    );
    assert_err!(
        pgm(b"P2\n2 1\n255\n0 abc\n", "bad.pgm"),
        MapError::Parse { line: 4, .. },
        "bad.pgm",
        ["bad.pgm:4:", "\"abc\"", "column 2"]
    );
    assert_err!(
        pgm(b"GIF89a", "magic.pgm"),
        MapError::Pgm { .. },
        "magic.pgm",
        ["bad magic number", "P5"]
    );
    assert_err!(
        pgm(b"P6\n1 1\n255\n\0\0\0", "color.pgm"),
        MapError::UnsupportedFormat { .. },
        "color.pgm",
        ["P6", "not a graymap"]
    );
    assert_err!(
        pgm(b"P5\n# c\nabc 4\n255\n", "w.pgm"),
        MapError::Pgm { .. },
        "w.pgm",
        ["width \"abc\"", "header line 3"]
    );
    assert_err!(
        pgm(b"P5 -3 4 255\n", "neg.pgm"),
        MapError::Pgm { .. },
        "neg.pgm",
        ["width \"-3\"", "not a non-negative integer"]
    );
    assert_err!(
        pgm(b"P5 4 99999999999999999999999 255\n", "big.pgm"),
        MapError::Pgm { .. },
        "big.pgm",
        ["height", "too large"]
    );
    assert_err!(
        pgm(b"P5 1 1 0\n\0", "m0.pgm"),
        MapError::Pgm { .. },
        "m0.pgm",
        ["maxval \"0\"", "1..=65535"]
    );
    assert_err!(
        pgm(b"P5 1 1 70000\n\0\0", "m7.pgm"),
        MapError::Pgm { .. },
        "m7.pgm",
        ["maxval \"70000\""]
    );
    assert_err!(
        pgm(b"P5 0 4 255\n", "zero.pgm"),
        MapError::Grid {
            source: GridError::ZeroSize { .. },
            ..
        },
        "zero.pgm",
        ["zero size"]
    );
    assert_err!(
        pgm(b"P2 2 1 10\n3 11\n", "range.pgm"),
        MapError::Pgm { .. },
        "range.pgm",
        ["sample 11", "exceeds maxval 10"]
    );
}

#[test]
fn pgm_huge_header_is_refused_before_allocating() {
    // 100000 x 100000 = 10^10 cells, in a 24-byte file: refused from the header alone (a
    // truncation error would mean the size was not checked first).
    let err = assert_err!(
        pgm(b"P5\n100000 100000\n255\n\0\0", "huge.pgm"),
        MapError::Grid {
            source: GridError::TooLarge {
                width: 100_000,
                height: 100_000
            },
            ..
        },
        "huge.pgm",
        ["huge.pgm", "100000 x 100000", "exceeds the limit"]
    );
    drop(err);
    // Within the cell limit but far beyond the data: a truncation error, still no big allocation.
    assert_err!(
        pgm(b"P2\n16000 16000\n255\n1 2 3\n", "p2big.pgm"),
        MapError::Truncated {
            expected: 256_000_000,
            actual: 3,
            ..
        },
        "p2big.pgm",
        ["expected 256000000 samples, got 3"]
    );
    // A bad resolution is reported as a grid error too.
    assert_err!(
        parse_pgm_bytes(
            b"P2 1 1 255 0",
            "res.pgm",
            &GridFrame::new(-1.0, Point2::default()),
            &RosThresholds::default()
        ),
        MapError::Grid {
            source: GridError::BadResolution(_),
            ..
        },
        "res.pgm",
        ["resolution", "-1"]
    );
}

// ---------------------------------------------------------------- Moving AI .map

fn mai(text: &str, name: &str) -> Result<safenav::OccupancyGrid, MapError> {
    parse_movingai_str(text, name, &frame())
}

#[test]
fn movingai_empty_truncated_and_wrong_dimensions() {
    let dir = Dir::new();
    let p = dir.write("empty.map", "");
    assert_err!(
        load_movingai_map(&p, &frame()),
        MapError::Empty { .. },
        p,
        ["empty.map", "file is empty", "Moving AI"]
    );
    // Fewer rows than the header says (a truncated real file).
    let full = std::fs::read_to_string(common::data("movingai/dao/arena.map")).unwrap();
    let cut: String = full
        .lines()
        .take(4 + 30)
        .map(|l| format!("{l}\n"))
        .collect();
    let p = dir.write("arena_cut.map", cut);
    assert_err!(
        load_movingai_map(&p, &frame()),
        MapError::Parse { line: 35, .. },
        p,
        ["arena_cut.map:35:", "file ends after 30 of the 49 map rows"]
    );
    let head = "type octile\nheight 2\nwidth 3\nmap\n";
    assert_err!(
        mai(&format!("{head}...\n....\n"), "long.map"),
        MapError::Parse { line: 6, .. },
        "long.map",
        ["long.map:6:", "map row 2 has 4 characters, expected 3"]
    );
    assert_err!(
        mai(&format!("{head}..\n...\n"), "short.map"),
        MapError::Parse { line: 5, .. },
        "short.map",
        ["map row 1 has 2 characters, expected 3"]
    );
    assert_err!(
        mai(&format!("{head}...\n...\n...\n"), "extra.map"),
        MapError::Parse { line: 7, .. },
        "extra.map",
        ["unexpected text after the 2 map rows"]
    );
    assert_err!(
        mai(&format!("{head}..x\n...\n"), "char.map"),
        MapError::Parse { line: 5, .. },
        "char.map",
        ["char.map:5:", "column 3", "'x'"]
    );
    assert_err!(
        mai("type octile\nheight 2\nwidth 3\n", "nomap.map"),
        MapError::Parse { line: 4, .. },
        "nomap.map",
        ["`map` line"]
    );
}

#[test]
fn movingai_bad_header_numbers() {
    assert_err!(
        mai("type octile\nheight -3\nwidth 3\nmap\n", "neg.map"),
        MapError::Parse { line: 2, .. },
        "neg.map",
        ["neg.map:2:", "height must be a positive integer", "\"-3\""]
    );
    assert_err!(
        mai("type octile\nheight 3\nwidth abc\nmap\n", "abc.map"),
        MapError::Parse { line: 3, .. },
        "abc.map",
        ["width must be a positive integer", "\"abc\""]
    );
    assert_err!(
        mai("type octile\nheight 0\nwidth 3\nmap\n", "zero.map"),
        MapError::Parse { line: 2, .. },
        "zero.map",
        ["\"0\""]
    );
    assert_err!(
        mai("type octile\nwidth 3\nmap\n", "noh.map"),
        MapError::Parse { line: 3, .. },
        "noh.map",
        ["lacks `height`"]
    );
    assert_err!(
        mai("height 1\nwidth 1\nmap\n.\n", "notype.map"),
        MapError::Parse { .. },
        "notype.map",
        ["lacks `type`"]
    );
    assert_err!(
        mai("type hex\nheight 1\nwidth 1\nmap\n.\n", "hex.map"),
        MapError::Parse { line: 1, .. },
        "hex.map",
        ["unsupported map type \"hex\""]
    );
    assert_err!(
        mai(
            "type octile\nheight 1\nheight 1\nwidth 1\nmap\n.\n",
            "dup.map"
        ),
        MapError::Parse { line: 3, .. },
        "dup.map",
        ["given twice"]
    );
    assert_err!(
        mai("type octile\ncolour red\n", "key.map"),
        MapError::Parse { line: 2, .. },
        "key.map",
        ["unknown header key \"colour\""]
    );
    // 100000 x 100000 header: refused from the header (not a truncation error).
    assert_err!(
        mai(
            "type octile\nheight 100000\nwidth 100000\nmap\n...\n",
            "huge.map"
        ),
        MapError::Grid {
            source: GridError::TooLarge { .. },
            ..
        },
        "huge.map",
        ["huge.map", "100000 x 100000", "exceeds the limit"]
    );
    assert_err!(
        mai("width 2\r\nmapx\r\n", "crlf.map"),
        MapError::Parse { line: 2, .. },
        "crlf.map",
        ["crlf.map:2:", "unknown header key \"mapx\""]
    );
    assert_err!(
        mai("type octile\nheight\n", "noval.map"),
        MapError::Parse { line: 2, .. },
        "noval.map",
        ["header line must be `height <value>`"]
    );
    // Header keys in any order, CRLF, no final newline.
    let g = mai("height 1\r\nwidth 2\r\ntype octile\r\nmap\r\n.@", "ok.map").unwrap();
    assert_eq!(g.width(), 2);
}

#[test]
fn movingai_non_utf8() {
    let dir = Dir::new();
    let p = dir.write(
        "bin.map",
        b"type octile\nheight 1\nwidth 2\nmap\n.\xC3\x28\n",
    );
    assert_err!(
        load_movingai_map(&p, &frame()),
        MapError::Parse { line: 5, .. },
        p,
        ["bin.map:5:", "not valid UTF-8", "column 2"]
    );
}

// ---------------------------------------------------------------- Moving AI .scen

#[test]
fn scen_malformed() {
    let dir = Dir::new();
    let p = dir.write("empty.scen", "\n\n");
    assert_err!(
        load_movingai_scen(&p),
        MapError::Empty { .. },
        p,
        ["empty.scen", "file is empty"]
    );
    let line = |len: &str| format!("version 1\n0\tarena.map\t49\t49\t1\t11\t1\t12\t{len}\n");
    assert_err!(
        parse_movingai_scen_str(&line("nan"), "nan.scen"),
        MapError::Parse { line: 2, .. },
        "nan.scen",
        [
            "nan.scen:2:",
            "optimal_length",
            "finite number >= 0",
            "\"nan\""
        ]
    );
    assert_err!(
        parse_movingai_scen_str(&line("-1"), "neg.scen"),
        MapError::Parse { line: 2, .. },
        "neg.scen",
        ["\"-1\""]
    );
    assert_err!(
        parse_movingai_scen_str(&line("inf"), "inf.scen"),
        MapError::Parse { line: 2, .. },
        "inf.scen",
        ["\"inf\""]
    );
    assert_err!(
        parse_movingai_scen_str(&line("abc"), "abc.scen"),
        MapError::Parse { line: 2, .. },
        "abc.scen",
        ["\"abc\""]
    );
    let ok = parse_movingai_scen_str(&line("1.5"), "ok.scen").unwrap();
    assert_eq!(ok[0].optimal_length, 1.5);
    assert_err!(
        parse_movingai_scen_str("0\tarena.map\t49\t49\t1\t1\t1\t1\t0\n", "nover.scen"),
        MapError::Parse { line: 1, .. },
        "nover.scen",
        ["expected the header `version 1`"]
    );
    assert_err!(
        parse_movingai_scen_str("version 2\n", "v2.scen"),
        MapError::Parse { line: 1, .. },
        "v2.scen",
        ["unsupported scenario version \"2\""]
    );
    assert!(
        parse_movingai_scen_str("version 1.0\n", "v10.scen")
            .unwrap()
            .is_empty()
    );
    assert_err!(
        parse_movingai_scen_str("version 1\n0\ta.map\t49\t49\t1\t11\n", "few.scen"),
        MapError::Parse { line: 2, .. },
        "few.scen",
        ["expected 9 fields", "found 6"]
    );
    assert_err!(
        parse_movingai_scen_str("version 1\n\n0 a.map 49 49 x 11 1 12 1\n", "x.scen"),
        MapError::Parse { line: 3, .. },
        "x.scen",
        ["x.scen:3:", "`startx`", "\"x\""]
    );
    assert_err!(
        parse_movingai_scen_str("version 1\n0 a.map 49 49 49 0 1 12 1\n", "out.scen"),
        MapError::Parse { line: 2, .. },
        "out.scen",
        ["start (49, 0) is outside the 49 x 49 map"]
    );
    assert_err!(
        parse_movingai_scen_str("version 1\n0 a.map 49 -49 1 0 1 12 1\n", "negh.scen"),
        MapError::Parse { line: 2, .. },
        "negh.scen",
        ["`height`", "\"-49\""]
    );
    let p = dir.write("bin.scen", b"version 1\n\xFF\n");
    assert_err!(
        load_movingai_scen(&p),
        MapError::Parse { line: 2, .. },
        p,
        ["not valid UTF-8"]
    );
}

// ---------------------------------------------------------------- ASCII

#[test]
fn ascii_malformed() {
    let dir = Dir::new();
    let p = dir.write("empty.txt", "");
    assert_err!(
        load_ascii_map(&p, &frame()),
        MapError::Empty { .. },
        p,
        ["empty.txt", "file is empty"]
    );
    let p = dir.write("comments.txt", "; just\n; comments\n\n");
    assert_err!(
        load_ascii_map(&p, &frame()),
        MapError::Empty { .. },
        p,
        ["comments.txt"]
    );
    let p = dir.write("long.txt", "; c\n...\n....\n");
    assert_err!(
        load_ascii_map(&p, &frame()),
        MapError::Parse { line: 3, .. },
        p,
        ["long.txt:3:", "row has 4 cells, expected 3", "line 2"]
    );
    assert_err!(
        parse_ascii_str("...\n..\n", "short.txt", &frame()),
        MapError::Parse { line: 2, .. },
        "short.txt",
        ["row has 2 cells, expected 3"]
    );
    assert_err!(
        parse_ascii_str("...\n\n...\n", "gap.txt", &frame()),
        MapError::Parse { line: 2, .. },
        "gap.txt",
        ["row has 0 cells"]
    );
    assert_err!(
        parse_ascii_str("..x\n", "char.txt", &frame()),
        MapError::Parse { line: 1, .. },
        "char.txt",
        ["column 3", "'x'"]
    );
    assert_err!(
        parse_ascii_str("S..\n..S\n", "two.txt", &frame()),
        MapError::Parse { line: 2, .. },
        "two.txt",
        ["second start marker", "line 1, column 1"]
    );
    assert_err!(
        parse_ascii_str("G.G\n", "twog.txt", &frame()),
        MapError::Parse { line: 1, .. },
        "twog.txt",
        ["second goal marker"]
    );
    let p = dir.write("bin.txt", b"..\n.\x80\n");
    assert_err!(
        load_ascii_map(&p, &frame()),
        MapError::Parse { line: 2, .. },
        p,
        ["bin.txt:2:", "not valid UTF-8", "0x80"]
    );
    assert_err!(
        parse_ascii_str(
            "..\n",
            "res.txt",
            &GridFrame::new(f64::NAN, Point2::default())
        ),
        MapError::Grid {
            source: GridError::BadResolution(_),
            ..
        },
        "res.txt",
        ["resolution", "NaN"]
    );
}

// ---------------------------------------------------------------- PNG

fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = 0xFFFF_FFFFu32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// A tiny PNG file claiming `w` x `h` grey 8-bit pixels: signature, IHDR, a short IDAT, IEND.
fn png_header(w: u32, h: u32) -> Vec<u8> {
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(&w.to_be_bytes());
    ihdr.extend_from_slice(&h.to_be_bytes());
    ihdr.extend_from_slice(&[8, 0, 0, 0, 0]);
    for (kind, data) in [
        (&b"IHDR"[..], &ihdr[..]),
        (b"IDAT", &[0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01]),
        (b"IEND", &[]),
    ] {
        let mut chunk = kind.to_vec();
        chunk.extend_from_slice(data);
        out.extend_from_slice(&(data.len() as u32).to_be_bytes());
        out.extend_from_slice(&chunk);
        out.extend_from_slice(&crc32(&chunk).to_be_bytes());
    }
    out
}

fn small_png() -> Vec<u8> {
    let mut bytes = Vec::new();
    image::GrayImage::from_fn(8, 8, |x, y| image::Luma([((x * 31 + y * 17) % 256) as u8]))
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .unwrap();
    bytes
}

#[test]
fn png_malformed() {
    let dir = Dir::new();
    let opts = PngOptions::default();
    let p = dir.write("empty.png", "");
    assert_err!(
        load_png_map(&p, &opts),
        MapError::Empty { .. },
        p,
        ["empty.png", "file is empty"]
    );
    let p = dir.write("text.png", "this is not a png");
    assert_err!(
        load_png_map(&p, &opts),
        MapError::Png { .. },
        p,
        ["text.png", "invalid image"]
    );
    let good = small_png();
    assert!(parse_png_bytes(&good, "good.png", &opts).is_ok());
    let p = dir.write("cut.png", &good[..good.len() / 2]);
    assert_err!(
        load_png_map(&p, &opts),
        MapError::Png { .. },
        p,
        ["cut.png", "invalid image"]
    );
    assert_err!(
        parse_png_bytes(&png_header(100_000, 100_000), "huge.png", &opts),
        MapError::Grid {
            source: GridError::TooLarge {
                width: 100_000,
                height: 100_000
            },
            ..
        },
        "huge.png",
        ["huge.png", "100000 x 100000", "exceeds the limit"]
    );
    let p = dir.0.path().join("absent.png");
    assert_err!(
        load_png_map(&p, &opts),
        MapError::Io { .. },
        p,
        ["absent.png", "cannot read"]
    );
}

#[test]
fn load_map_passes_errors_through() {
    let dir = Dir::new();
    let p = dir.write("bad.map", "type octile\nheight -3\n");
    assert_err!(
        load_map(&p, &MapLoadOptions::default()),
        MapError::Parse { line: 2, .. },
        p,
        ["bad.map:2:", "height"]
    );
    let p = dir.write("bad.yml", "resolution: abc\n");
    assert_err!(
        load_map(&p, &MapLoadOptions::default()),
        MapError::Field { .. },
        p,
        ["bad.yml", "`image`", "missing"]
    );
    let room = common::data("ros/empty_room.yaml");
    assert_err!(
        load_map(&room, &MapLoadOptions::default()),
        MapError::MissingImage { .. },
        room,
        ["empty_room.yaml", "image \"empty.pgm\" not found"]
    );
}
