//! Writing a grid as a ROS map_server map: `<stem>.pgm` (binary P5, 8 bit) and `<stem>.yaml`,
//! the files `map_saver` writes, so built-in scenarios can be served by map_server or a fake
//! robot. Pixels follow map_saver: free 254, occupied 0, unknown 205; with the default
//! thresholds (0.65 / 0.196, not negated) they read back as the same cells. Row 0 of the image
//! is the map's top row (our row 0 is at the bottom); the YAML's origin is the grid's origin.

use std::path::{Path, PathBuf};

use safenav::{Cell, CellState, OccupancyGrid};

use crate::MapError;

/// The PGM shade of a free cell (map_saver's value).
pub const FREE_PIXEL: u8 = 254;
/// The PGM shade of an occupied cell.
pub const OCCUPIED_PIXEL: u8 = 0;
/// The PGM shade of an unknown cell: occupancy 1 - 205/255 = 0.196 sits between the
/// thresholds (map_saver's value).
pub const UNKNOWN_PIXEL: u8 = 205;

/// The P5 bytes of `grid`, top row first.
pub fn ros_pgm_bytes(grid: &OccupancyGrid) -> Vec<u8> {
    let (w, h) = (grid.width(), grid.height());
    let mut out = format!("P5\n# safenav export-map\n{w} {h}\n255\n").into_bytes();
    out.reserve(w * h);
    for row in (0..h).rev() {
        for col in 0..w {
            out.push(match grid.state(Cell::new(col, row)) {
                Some(CellState::Free) => FREE_PIXEL,
                Some(CellState::Occupied) => OCCUPIED_PIXEL,
                _ => UNKNOWN_PIXEL,
            });
        }
    }
    out
}

/// The YAML text naming `image` for `grid`.
pub fn ros_yaml_text(grid: &OccupancyGrid, image: &str) -> String {
    let o = grid.origin();
    format!(
        "image: {image}\nresolution: {}\norigin: [{}, {}, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
        grid.resolution_m(),
        o.x,
        o.y
    )
}

/// Writes `<dir>/<stem>.pgm` and `<dir>/<stem>.yaml`; returns the YAML's path.
pub fn write_ros_map(grid: &OccupancyGrid, dir: &Path, stem: &str) -> Result<PathBuf, MapError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| MapError::Io { path, source }
    };
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let pgm = dir.join(format!("{stem}.pgm"));
    let yaml = dir.join(format!("{stem}.yaml"));
    std::fs::write(&pgm, ros_pgm_bytes(grid)).map_err(io(&pgm))?;
    std::fs::write(&yaml, ros_yaml_text(grid, &format!("{stem}.pgm"))).map_err(io(&yaml))?;
    Ok(yaml)
}

#[cfg(test)]
mod tests {
    use super::*;
    use safenav::Point2;

    #[test]
    fn a_grid_round_trips_through_the_ros_loader() {
        let mut g = OccupancyGrid::new(5, 3, 0.25, Point2::new(-1.0, 2.5)).unwrap();
        g.set(Cell::new(0, 0), CellState::Occupied).unwrap();
        g.set(Cell::new(4, 2), CellState::Unknown).unwrap();
        g.set(Cell::new(2, 1), CellState::Occupied).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let yaml = write_ros_map(&g, dir.path(), "room").unwrap();
        let back = crate::load_ros_map(&yaml).unwrap();
        assert_eq!(back.grid, g);
    }
}
