//! Minimal reader of the warehouse ROS map (binary PGM, trinary mode, negate 0) for the
//! benchmarks only: the real loader lives in safenav-io, which this crate cannot depend on.

use std::path::Path;

use safenav::{CellState, OccupancyGrid, Point2};

/// `../shared/data/ros` relative to the workspace checkout.
pub const ROS_DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data/ros");

/// The warehouse map (1006 x 1674 cells of 3 cm), as `safenav plan --map warehouse.yaml` reads
/// it: occupancy `(255 - v) / 255`, occupied above 0.65, free below 0.1, else unknown; row 0 at
/// the bottom.
pub fn warehouse() -> OccupancyGrid {
    let bytes = std::fs::read(Path::new(ROS_DATA).join("warehouse.pgm")).expect("warehouse.pgm");
    // Header: magic, width, height, maxval, separated by whitespace, `#` comments to line end.
    let mut fields = Vec::new();
    let mut i = 0;
    while fields.len() < 4 {
        match bytes[i] {
            b'#' => {
                while bytes[i] != b'\n' {
                    i += 1;
                }
            }
            c if c.is_ascii_whitespace() => i += 1,
            _ => {
                let start = i;
                while !bytes[i].is_ascii_whitespace() {
                    i += 1;
                }
                fields.push(String::from_utf8_lossy(&bytes[start..i]).into_owned());
            }
        }
    }
    assert_eq!(fields[0], "P5", "binary PGM");
    let (w, h): (usize, usize) = (fields[1].parse().unwrap(), fields[2].parse().unwrap());
    let maxval: f64 = fields[3].parse().unwrap();
    let data = &bytes[i + 1..i + 1 + w * h];
    let mut cells = vec![CellState::Free; w * h];
    for (row, line) in data.chunks(w).enumerate() {
        for (x, &v) in line.iter().enumerate() {
            let occupancy = 1.0 - v as f64 / maxval;
            cells[(h - 1 - row) * w + x] = if occupancy > 0.65 {
                CellState::Occupied
            } else if occupancy < 0.1 {
                CellState::Free
            } else {
                CellState::Unknown
            };
        }
    }
    OccupancyGrid::from_cells(w, h, 0.03, Point2::new(-15.1, -25.0), cells).unwrap()
}
