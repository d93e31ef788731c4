//! No parser panics: random bytes, and random mutations of real small files, fed to every
//! parser must give `Ok` or an `Err` whose message starts with the name given.

mod common;

use proptest::prelude::*;
use safenav::{CellState, OccupancyGrid};
use safenav_io::{
    GridFrame, MapError, PngOptions, RosThresholds, parse_ascii_str, parse_movingai_scen_str,
    parse_movingai_str, parse_pgm_bytes, parse_png_bytes, parse_ros_map_bytes, parse_ros_yaml,
};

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
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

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
