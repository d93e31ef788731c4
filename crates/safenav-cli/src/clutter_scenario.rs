//! A cluttered field ([`safenav::clutter_field`]) as a runnable scenario, with the map given or
//! with no prior map (an empty map, every block an `[[unmapped_obstacles]]` cell sensed within
//! the sensor range). The scenario is made as TOML + ASCII map text and parsed back with the
//! ordinary scenario reader, so `bench clutter` runs exactly what `safenav clutter --out DIR`
//! writes and `safenav simulate --scenario DIR/...toml` replays.
//!
//! The clutter robot (issue 15): a 0.2 m radius disc, v_max 0.5 m/s, ω_max 90°/s, linear
//! acceleration and braking 0.5 m/s² (a small indoor base: from v_max to rest in 1 s over
//! 0.25 m, a tenth of the sensor range), angular acceleration 180°/s² (full turn rate within 0.5 s), a
//! 2.5 m sensor, safety distance L = the radius. The DWA samples of the paper's simulation
//! preset (0.01 m/s x 1°/s, 3 s horizon). Time limit 120 s (about five times the 24 s a
//! straight 12 m crossing takes at v_max), the simulator's default 10 s stuck rule.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use safenav::{Cell, ClutterField, ClutterParams, OccupancyGrid};
use safenav_io::{
    GridFrame, LoadedMap, MapFormat, Scenario, parse_ascii_str, parse_scenario_str, to_ascii,
};

/// The clutter robot's disc radius (m), the library's ([`safenav::clutter_robot_limits`]).
pub const ROBOT_RADIUS_M: f64 = safenav::CLUTTER_ROBOT_RADIUS_M;
/// Its top speed (m/s).
pub const MAX_SPEED_M_S: f64 = safenav::CLUTTER_ROBOT_MAX_SPEED_M_S;
/// Its top turn rate (°/s).
pub const MAX_OMEGA_DEG_S: f64 = safenav::CLUTTER_ROBOT_MAX_OMEGA_DEG_S;
/// Its linear acceleration and braking (m/s²).
pub const ACCEL_M_S2: f64 = safenav::CLUTTER_ROBOT_ACCEL_M_S2;
/// Its angular acceleration (°/s²).
pub const OMEGA_ACCEL_DEG_S2: f64 = safenav::CLUTTER_ROBOT_OMEGA_ACCEL_DEG_S2;
/// Its sensor range (m).
pub const SENSOR_RANGE_M: f64 = 2.5;
/// Simulated time limit of one run (s).
pub const MAX_TIME_S: f64 = 120.0;

/// What the navigator is told about the field.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, clap::ValueEnum)]
pub enum PriorMap {
    /// The field's blocks are in the map.
    #[value(name = "map")]
    Given,
    /// The map is empty: every block is unmapped, learnt only by sensing.
    #[value(name = "no-map")]
    None,
}

impl PriorMap {
    /// Both modes, map given first.
    pub const ALL: [PriorMap; 2] = [PriorMap::Given, PriorMap::None];

    /// `map` or `no-map`: the scenario name's suffix and the CSV's `mode` column.
    pub fn name(self) -> &'static str {
        match self {
            PriorMap::Given => "map",
            PriorMap::None => "no-map",
        }
    }
}

/// The field parameters of the clutter benches: the library's defaults with the clutter
/// robot's radius and the asked density.
pub fn field_params(density: f64) -> ClutterParams {
    ClutterParams {
        density,
        robot_radius_m: ROBOT_RADIUS_M,
        ..ClutterParams::default()
    }
}

/// The text files of one field in one mode.
pub struct ScenarioFiles {
    /// The scenario's name (`clutter-SEED-map`, `clutter-SEED-no-map`): also the TOML's stem.
    pub name: String,
    /// The map file's name, relative to the TOML.
    pub map_file: String,
    /// The ASCII map.
    pub map_text: String,
    /// The scenario TOML.
    pub toml: String,
}

/// `[col, row]` in the file convention (row 0 = the top line), as the scenario reader expects.
fn file_cell(grid: &OccupancyGrid, c: Cell) -> String {
    format!("[{}, {}]", c.x, grid.height() - 1 - c.y)
}

/// The scenario files of `field` (drawn with `params`) in `mode`.
pub fn scenario_files(
    field: &ClutterField,
    params: &ClutterParams,
    mode: PriorMap,
) -> ScenarioFiles {
    let seed = field.seed;
    let name = format!("clutter-{seed}-{}", mode.name());
    let (map_file, map_grid) = match mode {
        PriorMap::Given => (format!("clutter-{seed}.txt"), field.grid.clone()),
        PriorMap::None => (format!("clutter-{seed}-empty.txt"), field.empty_map()),
    };
    let g = &field.grid;
    let mut toml = format!(
        "name = \"{name}\"\n\
         description = \"cluttered field, seed {seed}: {w} x {h} cells of {res:?} m, blocks of {blo}-{bhi} cells at density {density:.4} (asked {asked:?}); {prior}\"\n\n\
         [map]\nfile = \"{map_file}\"\nresolution_m = {res:?}\n{blank}\n\
         [start]\ncell = {start}\nyaw_deg = {yaw:?}\n\n\
         [goal]\ncell = {goal}\n\n\
         [robot]\npreset = \"paper-simulation\"\nradius_m = {radius:?}\nsafety_distance_m = {radius:?}\n\
         max_speed_m_s = {MAX_SPEED_M_S:?}\nmax_omega_deg_s = {MAX_OMEGA_DEG_S:?}\n\
         accel_m_s2 = {ACCEL_M_S2:?}\nomega_accel_deg_s2 = {OMEGA_ACCEL_DEG_S2:?}\n\n\
         [simulation]\nsensor_range_m = {SENSOR_RANGE_M:?}\nmax_time_s = {MAX_TIME_S:?}\n",
        w = g.width(),
        h = g.height(),
        res = g.resolution_m(),
        blo = params.block_cells.0,
        bhi = params.block_cells.1,
        density = field.density,
        asked = params.density,
        prior = match mode {
            PriorMap::Given => "the map shows every block",
            PriorMap::None => "no prior map: every block is an unmapped obstacle",
        },
        start = file_cell(g, field.start_cell),
        yaw = field.start.yaw.to_degrees(),
        goal = file_cell(g, field.goal_cell),
        radius = params.robot_radius_m,
        blank = match mode {
            PriorMap::Given => "",
            PriorMap::None => "blank = true\n",
        },
    );
    if mode == PriorMap::None && !field.obstacle_cells.is_empty() {
        toml.push_str("\n[[unmapped_obstacles]]\ncells = [\n");
        for chunk in field.obstacle_cells.chunks(12) {
            let line: Vec<String> = chunk.iter().map(|&c| file_cell(g, c)).collect();
            toml.push_str("  ");
            toml.push_str(&line.join(", "));
            toml.push_str(",\n");
        }
        toml.push_str("]\n");
    }
    ScenarioFiles {
        name,
        map_file,
        map_text: to_ascii(&map_grid),
        toml,
    }
}

impl ScenarioFiles {
    /// The scenario, parsed from the text in memory as `dir/NAME.toml` would be read.
    pub fn scenario(&self, dir: &Path) -> Result<Scenario> {
        let toml_path = dir.join(format!("{}.toml", self.name));
        let s = parse_scenario_str(&self.toml, &toml_path, |file, options| {
            let path = dir.join(file);
            let frame = GridFrame::new(
                options.resolution_m.unwrap_or(1.0),
                options.origin.unwrap_or_default(),
            );
            let ascii = parse_ascii_str(&self.map_text, &path, &frame)?;
            Ok(LoadedMap {
                grid: ascii.grid,
                format: MapFormat::Ascii,
                start: ascii.start,
                goal: ascii.goal,
                source: path,
                ros: None,
            })
        })
        .with_context(|| format!("clutter scenario {}", self.name))?;
        Ok(s)
    }

    /// Writes the map and the TOML into `dir` (created if needed); returns their paths.
    pub fn write(&self, dir: &Path) -> Result<[PathBuf; 2]> {
        crate::output::create_out_dir(dir)?;
        let map = dir.join(&self.map_file);
        let toml = dir.join(format!("{}.toml", self.name));
        crate::output::write_output(&map, &self.map_text)?;
        crate::output::write_output(&toml, &self.toml)?;
        Ok([map, toml])
    }
}
