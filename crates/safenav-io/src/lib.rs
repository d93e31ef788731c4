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
//!
//! ## Reading and writing files
//!
//! Every loader reads through [`read_bounded`]: only regular files (a FIFO, device, directory or
//! socket is a [`ReadError::NotRegularFile`], and a FIFO with no writer never blocks), symbolic
//! links followed once (a loop is [`ReadError::SymlinkLoop`]), and a size cap per
//! [`FileKind`] checked from the metadata and again while reading ([`ReadLimits`]: 16 MiB for
//! text, [`MAX_IMAGE_FILE_BYTES`] for images). [`load_map`] takes the caps in
//! [`MapLoadOptions::read_limits`]; the `*_with_limits` loaders take them directly.
//!
//! Every file this project writes goes through [`write_atomic`] (a closure writing to an
//! `impl Write`) or the [`AtomicFile`] guard (`Write + Seek`, replaced on
//! [`AtomicFile::commit`]): a temporary file in the same folder, synced and renamed over the
//! final name when complete, removed on failure.
#![deny(missing_docs)]

mod ascii;
mod builtin;
mod error;
mod frame;
mod image_decode;
mod load;
mod movingai;
mod num;
mod occupancy_rule;
mod pgm;
mod png_map;
mod read;
mod record;
mod render;
mod ros;
mod ros_export;
mod run_setup;
mod scenario;
mod sim_defaults;
mod text;
mod write;

pub use ascii::{AsciiMap, load_ascii_map, parse_ascii_str, to_ascii};
pub use builtin::{
    all_builtin_scenario_names, builtin_scenario_names, builtin_scenarios, load_builtin_scenario,
    safety_scenario_names,
};
pub use error::MapError;
pub use frame::GridFrame;
pub use load::{LoadedMap, MapFormat, MapLoadOptions, load_map};
pub use movingai::{
    ScenProblem, load_movingai_map, load_movingai_map_with_limits, load_movingai_scen,
    load_movingai_scen_with_limits, movingai_cell, parse_movingai_scen_str, parse_movingai_str,
};
pub use num::{Num, num};
pub use occupancy_rule::{RosMapMode, RosThresholds};
pub use pgm::{PgmImage, decode_pgm, load_pgm_map, parse_pgm_bytes};
pub use png_map::{PngOptions, load_png_map, parse_png_bytes};
pub use read::{
    FileKind, MAX_IMAGE_FILE_BYTES, MAX_TEXT_FILE_BYTES, ReadError, ReadLimits, read_bounded,
    read_capped,
};
pub use record::{
    BASE_FRAME, CYCLE_SCHEMA_NAME, Cadence, CycleRecord, DEFAULT_LIVE_ADDR, LiveServer, MAP_FRAME,
    Pacer, RECORDING_EPOCH_S, RecordError, RecordOptions, Recorder, Recording, TOPICS, Topic,
    cycle_json_schema, log_time_ns, parse_live_addr, record_scenario,
};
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
pub use ros::{RosMap, RosMapMeta, load_ros_map, parse_ros_map_bytes, parse_ros_yaml};
pub use ros_export::{
    FREE_PIXEL, OCCUPIED_PIXEL, UNKNOWN_PIXEL, ros_pgm_bytes, ros_yaml_text, write_ros_map,
};
pub use run_setup::{
    PreparedRun, RunError, RunOptions, RunOutput, prepare_run, robot_and_dwa, run_scenario,
};
pub use scenario::{
    DwaOverrides, RobotPreset, RobotSpec, Scenario, ScenarioError, SimulationSpec, load_scenario,
    load_scenario_with_limits, parse_scenario_str,
};
pub use sim_defaults::{
    ROUTE_TIME_FACTOR, ROUTE_TIME_SLACK_S, TimeLimit, TimeLimitSource, apply_time_limit,
    remaining_along_route_m, scenario_time_limit, time_limit_for_route,
};
pub use write::{AtomicFile, WriteError, write_atomic, write_file_atomic};
