//! [`load_map`]: one entry point for every map format, chosen by file extension.

use std::fmt;
use std::path::{Path, PathBuf};

use safenav::{Cell, OccupancyGrid, Point2};

use crate::ascii::load_ascii_map_with_limits;
use crate::movingai::load_movingai_map_with_limits;
use crate::pgm::load_pgm_map_with_limits;
use crate::png_map::load_png_map_with_limits;
use crate::read::ReadLimits;
use crate::ros::load_ros_map_with_limits;
use crate::{GridFrame, MapError, PngOptions, RosMapMeta, RosThresholds};

/// Options of [`load_map`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapLoadOptions {
    /// Side of one cell (m). `None`: the file's own (ROS YAML), else 1 m. `Some` overrides even a
    /// ROS YAML's resolution.
    pub resolution_m: Option<f64>,
    /// World position of the map's lower-left corner (m). `None`: the file's own (ROS YAML), else
    /// (0, 0). `Some` overrides even a ROS YAML's origin.
    pub origin: Option<Point2>,
    /// PNG maps: a pixel with 8-bit luma below this is occupied. Default 128.
    pub png_threshold: u8,
    /// Size caps of the files read (the map, and a ROS YAML's image).
    pub read_limits: ReadLimits,
}

impl Default for MapLoadOptions {
    fn default() -> Self {
        Self {
            resolution_m: None,
            origin: None,
            png_threshold: 128,
            read_limits: ReadLimits::default(),
        }
    }
}

/// The format a map was read from.
///
/// Every one of these formats stores its top row first: a cell given "in file coordinates"
/// `(column, row)` counts rows DOWN from the top row of the file (for ROS, the image's pixel
/// coordinates). [`LoadedMap::cell_from_file_coords`] converts such a cell to the grid's
/// convention (row 0 at the bottom).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MapFormat {
    /// ROS map_server YAML plus image (`.yaml`, `.yml`).
    Ros,
    /// Moving AI benchmark map (`.map`).
    MovingAi,
    /// ASCII grid (`.txt`, `.grid`, `.ascii`).
    Ascii,
    /// PNG picture (`.png`).
    Png,
    /// Bare PGM image, ROS trinary thresholds 0.65 / 0.196 (`.pgm`).
    Pgm,
}

impl MapFormat {
    /// The format that [`load_map`] uses for `path`'s extension (case-insensitive), if any.
    pub fn from_path(path: &Path) -> Option<MapFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        Some(match ext.as_str() {
            "yaml" | "yml" => MapFormat::Ros,
            "map" => MapFormat::MovingAi,
            "png" => MapFormat::Png,
            "pgm" => MapFormat::Pgm,
            "txt" | "grid" | "ascii" => MapFormat::Ascii,
            _ => return None,
        })
    }

    /// A short human name: `ROS map_server`, `Moving AI`, `ASCII`, `PNG`, `PGM`.
    pub fn name(self) -> &'static str {
        match self {
            MapFormat::Ros => "ROS map_server",
            MapFormat::MovingAi => "Moving AI",
            MapFormat::Ascii => "ASCII",
            MapFormat::Png => "PNG",
            MapFormat::Pgm => "PGM",
        }
    }
}

impl fmt::Display for MapFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A map loaded by [`load_map`].
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedMap {
    /// The grid, row 0 at the bottom.
    pub grid: OccupancyGrid,
    /// The file's format.
    pub format: MapFormat,
    /// The start marker (ASCII maps only), in grid coordinates.
    pub start: Option<Cell>,
    /// The goal marker (ASCII maps only), in grid coordinates.
    pub goal: Option<Cell>,
    /// The file the map was read from.
    pub source: PathBuf,
    /// The YAML's metadata, for ROS maps.
    pub ros: Option<RosMapMeta>,
}

impl LoadedMap {
    /// The grid cell of `(col, row)` given in the file's own convention (row 0 = the top row of
    /// the file or image, rows counted downwards), or `None` outside the map.
    pub fn cell_from_file_coords(&self, col: usize, row: usize) -> Option<Cell> {
        let (w, h) = (self.grid.width(), self.grid.height());
        (col < w && row < h).then(|| Cell::new(col, h - 1 - row))
    }
}

/// Loads a map, choosing the loader by extension: `.yaml` / `.yml` ROS map_server, `.map`
/// Moving AI, `.png` PNG, `.pgm` bare PGM (ROS trinary thresholds 0.65 / 0.196, not negated),
/// `.txt` / `.grid` / `.ascii` ASCII grid. Any other extension is
/// [`MapError::UnsupportedFormat`].
pub fn load_map(path: impl AsRef<Path>, options: &MapLoadOptions) -> Result<LoadedMap, MapError> {
    let path = path.as_ref();
    let format = MapFormat::from_path(path).ok_or_else(|| MapError::UnsupportedFormat {
        path: path.to_path_buf(),
        reason: format!(
            "unknown map file extension {} (expected .yaml/.yml ROS map, .map Moving AI, .png, .pgm, .txt/.grid/.ascii)",
            path.extension()
                .map_or_else(|| "(none)".to_string(), |e| format!("{:?}", e.to_string_lossy()))
        ),
    })?;
    let frame = GridFrame::new(
        options.resolution_m.unwrap_or(1.0),
        options.origin.unwrap_or_default(),
    );
    let (grid, start, goal, ros) = match format {
        MapFormat::Ros => {
            let map = load_ros_map_with_limits(path, &options.read_limits)?;
            let grid = if options.resolution_m.is_some() || options.origin.is_some() {
                let g = &map.grid;
                OccupancyGrid::from_cells(
                    g.width(),
                    g.height(),
                    options.resolution_m.unwrap_or(g.resolution_m()),
                    options.origin.unwrap_or(g.origin()),
                    g.cells().to_vec(),
                )
                .map_err(|source| MapError::Grid {
                    path: path.to_path_buf(),
                    source,
                })?
            } else {
                map.grid
            };
            (grid, None, None, Some(map.meta))
        }
        MapFormat::MovingAi => {
            let grid = load_movingai_map_with_limits(path, &frame, &options.read_limits)?;
            (grid, None, None, None)
        }
        MapFormat::Png => {
            let png = PngOptions {
                frame,
                threshold: options.png_threshold,
            };
            let grid = load_png_map_with_limits(path, &png, &options.read_limits)?;
            (grid, None, None, None)
        }
        MapFormat::Pgm => {
            let thresholds = RosThresholds::default();
            let grid = load_pgm_map_with_limits(path, &frame, &thresholds, &options.read_limits)?;
            (grid, None, None, None)
        }
        MapFormat::Ascii => {
            let map = load_ascii_map_with_limits(path, &frame, &options.read_limits)?;
            (map.grid, map.start, map.goal, None)
        }
    };
    Ok(LoadedMap {
        grid,
        format,
        start,
        goal,
        source: path.to_path_buf(),
        ros,
    })
}
