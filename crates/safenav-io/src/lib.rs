//! # safenav-io
//!
//! File formats and pictures for safenav: map loaders with typed errors that name the file and the
//! problem, scenario files, SVG / PNG pictures of plans and simulated runs, and GIF animations of
//! runs.
//!
//! ## Map loaders
//!
//! | format | file | loader | in memory |
//! |---|---|---|---|
//! | ROS map_server | `.yaml` + `.pgm` / `.png` | [`load_ros_map`] | [`parse_ros_map_bytes`] |
//! | bare PGM (P5 8/16-bit, P2) | `.pgm` | [`load_pgm_map`] | [`parse_pgm_bytes`] |
//! | Moving AI benchmark | `.map`, `.scen` | [`load_movingai_map`], [`load_movingai_scen`] | [`parse_movingai_str`], [`parse_movingai_scen_str`] |
//! | ASCII grid | `.txt`, `.grid`, `.ascii` | [`load_ascii_map`] | [`parse_ascii_str`] |
//! | PNG picture | `.png` | [`load_png_map`] | [`parse_png_bytes`] |
//!
//! [`load_map`] picks the loader from the file extension. Every loader returns an
//! [`OccupancyGrid`](safenav::OccupancyGrid) with row 0 at the BOTTOM (y up): all these file
//! formats store the top row first, so the loaders flip rows. Every error is a [`MapError`] whose
//! message starts with the file's path and says what is wrong; no loader panics on any input.
//!
//! ```
//! use safenav::{Cell, CellState};
//! use safenav_io::{GridFrame, parse_ascii_str};
//!
//! let map = parse_ascii_str("#..G\nS.?#\n", "inline.txt", &GridFrame::default()).unwrap();
//! // The top line of the text is the top row of the grid (row 1 here).
//! assert_eq!(map.grid.state(Cell::new(0, 1)), Some(CellState::Occupied));
//! assert_eq!(map.grid.state(Cell::new(2, 0)), Some(CellState::Unknown));
//! assert_eq!(map.start, Some(Cell::new(0, 0)));
//! assert_eq!(map.goal, Some(Cell::new(3, 1)));
//! ```
#![deny(missing_docs)]

mod ascii;
mod builtin;
mod error;
mod frame;
mod image_decode;
mod load;
mod movingai;
mod pgm;
mod png_map;
mod render;
mod ros;
mod ros_export;
mod run_setup;
mod scenario;
mod text;

pub use ascii::{AsciiMap, load_ascii_map, parse_ascii_str, to_ascii};
pub use builtin::{builtin_scenario_names, builtin_scenarios, load_builtin_scenario};
pub use error::MapError;
pub use frame::GridFrame;
pub use load::{LoadedMap, MapFormat, MapLoadOptions, load_map};
pub use movingai::{
    ScenProblem, load_movingai_map, load_movingai_scen, movingai_cell, parse_movingai_scen_str,
    parse_movingai_str,
};
pub use pgm::{PgmImage, decode_pgm, load_pgm_map, parse_pgm_bytes};
pub use png_map::{PngOptions, load_png_map, parse_png_bytes};
pub use render::{
    ANIMATION_FINAL_HOLD_S, ANIMATION_MAX_PIXELS_PER_CELL, ANIMATION_TARGET_WIDTH_PX,
    AUTO_GRID_LINES_MIN_PX, AUTO_MAX_PIXELS_PER_CELL, AUTO_MIN_PIXELS_PER_CELL,
    AUTO_TARGET_WIDTH_PX, AnimationOptions, FigureMarker, FigurePath, GLOBAL_PATH_COLOUR,
    MARKER_COLOUR, MAX_IMAGE_PIXELS, OBSTACLE_COLOUR, PALETTE, PIXELS_PER_CELL_RANGE, PlanFigure,
    ROBOT_COLOUR, RenderError, RenderOptions, Rgb, RunFigure, RunTrack, SVG_MAX_CELL_RECTS,
    SWEEP_COLOUR, UNMAPPED_COLOUR, animation_pixel_from_world, auto_animation_pixels_per_cell,
    auto_pixels_per_cell, outcome_text, pixel_from_world, render_panels_png, render_panels_svg,
    render_png, render_run_gif, render_run_png, render_run_svg, render_svg,
};
pub use ros::{
    RosMap, RosMapMeta, RosMapMode, RosThresholds, load_ros_map, parse_ros_map_bytes,
    parse_ros_yaml,
};
pub use ros_export::{
    FREE_PIXEL, OCCUPIED_PIXEL, UNKNOWN_PIXEL, ros_pgm_bytes, ros_yaml_text, write_ros_map,
};
pub use run_setup::{
    PreparedRun, RunError, RunOptions, RunOutput, prepare_run, robot_and_dwa, run_scenario,
};
pub use scenario::{
    DwaOverrides, RobotPreset, RobotSpec, Scenario, ScenarioError, SimulationSpec, load_scenario,
    parse_scenario_str,
};
