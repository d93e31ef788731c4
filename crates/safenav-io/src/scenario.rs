//! Scenario files (TOML): a map, a start pose, a goal, and the robot's safety parameters.
//!
//! ```toml
//! name = "paper-20"
//! description = "what the scenario exercises"
//!
//! [map]
//! file = "paper-20.txt"     # relative to the scenario file
//! resolution_m = 0.2        # for formats without their own (ASCII, Moving AI, PNG, PGM)
//! origin_m = [0.0, 0.0]     # optional, world position of the map's lower-left corner
//!
//! [start]                   # optional: defaults to the map's `S` marker
//! cell = [1, 18]            # column, row in the map file's own convention (row 0 = top line)
//! # position_m = [0.3, 0.3] # ... or a world position in metres
//! yaw_deg = 45.0            # optional, default 0
//!
//! [goal]                    # optional: defaults to the map's `G` marker
//! cell = [17, 1]
//!
//! [robot]
//! radius_m = 0.05           # disc footprint (default 0.05)
//! safety_distance_m = 0.2   # L of the safety distance matrix (default 0.2)
//! ```
//! Unknown keys are errors that name the key.

use std::path::{Path, PathBuf};

use safenav::{Cell, Point2, Pose2};
use serde::Deserialize;

use crate::error::MapError;
use crate::load::{LoadedMap, MapLoadOptions, load_map};

/// A loaded scenario.
#[derive(Debug)]
pub struct Scenario {
    /// Short name (`paper-20`).
    pub name: String,
    /// What the scenario is for.
    pub description: String,
    /// The map.
    pub map: LoadedMap,
    /// Start pose (world metres, radians).
    pub start: Pose2,
    /// The start's cell.
    pub start_cell: Cell,
    /// Goal position (world metres).
    pub goal: Point2,
    /// The goal's cell.
    pub goal_cell: Cell,
    /// Robot disc radius (m).
    pub robot_radius_m: f64,
    /// Safety distance `L` (m).
    pub safety_distance_m: f64,
    /// Where the scenario came from (a path, or `builtin:NAME`).
    pub source: PathBuf,
}

/// Why a scenario could not be loaded.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The scenario file could not be read.
    #[error("{}: cannot read file: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The TOML is malformed, has an unknown key or a value of the wrong type.
    #[error("{}: {message}", path.display())]
    Toml {
        /// The file.
        path: PathBuf,
        /// The TOML parser's message (names the key and the line).
        message: String,
    },
    /// A field has a value out of range or inconsistent with the map.
    #[error("{}: `{field}`: {reason}", path.display())]
    Field {
        /// The file.
        path: PathBuf,
        /// The field, e.g. `start.cell`.
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// The scenario's map could not be loaded.
    #[error(transparent)]
    Map(#[from] MapError),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    name: String,
    #[serde(default)]
    description: String,
    map: MapSection,
    start: Option<PlaceSection>,
    goal: Option<PlaceSection>,
    #[serde(default)]
    robot: RobotSection,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MapSection {
    file: String,
    resolution_m: Option<f64>,
    origin_m: Option<[f64; 2]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PlaceSection {
    cell: Option<[i64; 2]>,
    position_m: Option<[f64; 2]>,
    yaw_deg: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotSection {
    #[serde(default = "default_radius")]
    radius_m: f64,
    #[serde(default = "default_safety_distance")]
    safety_distance_m: f64,
}

impl Default for RobotSection {
    fn default() -> Self {
        Self {
            radius_m: default_radius(),
            safety_distance_m: default_safety_distance(),
        }
    }
}

fn default_radius() -> f64 {
    0.05
}

fn default_safety_distance() -> f64 {
    0.2
}

/// Loads a scenario file; its map path is relative to the file's directory.
pub fn load_scenario(path: impl AsRef<Path>) -> Result<Scenario, ScenarioError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let dir = path.parent().unwrap_or(Path::new(".")).to_path_buf();
    parse_scenario_str(&text, path, |file, options| {
        load_map(dir.join(file), options)
    })
}

/// Parses scenario TOML `text` (named `path` in errors), loading its map with `load`, which
/// receives the `map.file` string and the load options from the `[map]` table.
pub fn parse_scenario_str(
    text: &str,
    path: &Path,
    load: impl FnOnce(&str, &MapLoadOptions) -> Result<LoadedMap, MapError>,
) -> Result<Scenario, ScenarioError> {
    let file: ScenarioFile = toml::from_str(text).map_err(|e| ScenarioError::Toml {
        path: path.to_path_buf(),
        message: e.to_string().trim_end().replace('\n', " "),
    })?;
    let field = |field: &str, reason: String| ScenarioError::Field {
        path: path.to_path_buf(),
        field: field.to_string(),
        reason,
    };
    if let Some(r) = file.map.resolution_m
        && !(r.is_finite() && r > 0.0)
    {
        return Err(field(
            "map.resolution_m",
            format!("must be a finite number > 0, got {r}"),
        ));
    }
    if let Some([x, y]) = file.map.origin_m
        && !(x.is_finite() && y.is_finite())
    {
        return Err(field(
            "map.origin_m",
            format!("must be finite, got [{x}, {y}]"),
        ));
    }
    let robot = &file.robot;
    if !(robot.radius_m.is_finite() && robot.radius_m >= 0.0) {
        return Err(field(
            "robot.radius_m",
            format!("must be a finite number >= 0, got {}", robot.radius_m),
        ));
    }
    if !(robot.safety_distance_m.is_finite() && robot.safety_distance_m > 0.0) {
        return Err(field(
            "robot.safety_distance_m",
            format!(
                "must be a finite number > 0, got {}",
                robot.safety_distance_m
            ),
        ));
    }
    let options = MapLoadOptions {
        resolution_m: file.map.resolution_m,
        origin: file.map.origin_m.map(|[x, y]| Point2::new(x, y)),
        ..MapLoadOptions::default()
    };
    let map = load(&file.map.file, &options)?;

    let place = |name: &str, section: &Option<PlaceSection>, marker: Option<Cell>| {
        let (cell, position, yaw_deg) = match section {
            None => {
                let cell = marker.ok_or_else(|| {
                    field(
                        name,
                        format!(
                            "missing, and the map has no {} marker",
                            if name == "start" { "S" } else { "G" }
                        ),
                    )
                })?;
                (cell, map.grid.world_from_cell(cell), 0.0)
            }
            Some(s) => {
                let (cell, position) = match (s.cell, s.position_m) {
                    (Some(_), Some(_)) => {
                        return Err(field(
                            name,
                            "give either `cell` or `position_m`, not both".into(),
                        ));
                    }
                    (None, None) => {
                        return Err(field(
                            name,
                            "needs `cell = [col, row]` or `position_m = [x, y]`".into(),
                        ));
                    }
                    (Some([c, r]), None) => {
                        let cell = (c >= 0 && r >= 0)
                            .then(|| map.cell_from_file_coords(c as usize, r as usize))
                            .flatten()
                            .ok_or_else(|| {
                                field(
                                    &format!("{name}.cell"),
                                    format!(
                                        "[{c}, {r}] is outside the {} x {} map",
                                        map.grid.width(),
                                        map.grid.height()
                                    ),
                                )
                            })?;
                        (cell, map.grid.world_from_cell(cell))
                    }
                    (None, Some([x, y])) => {
                        let p = Point2::new(x, y);
                        let cell = map.grid.cell_from_world(p).ok_or_else(|| {
                            field(
                                &format!("{name}.position_m"),
                                format!("[{x}, {y}] is outside the map"),
                            )
                        })?;
                        (cell, p)
                    }
                };
                let yaw = s.yaw_deg.unwrap_or(0.0);
                if !yaw.is_finite() {
                    return Err(field(
                        &format!("{name}.yaw_deg"),
                        format!("must be finite, got {yaw}"),
                    ));
                }
                (cell, position, yaw)
            }
        };
        if map.grid.is_blocked(cell) {
            return Err(field(
                name,
                format!("cell {cell} is occupied or unknown in the map"),
            ));
        }
        Ok((cell, position, yaw_deg.to_radians()))
    };
    let (start_cell, start_p, start_yaw) = place("start", &file.start, map.start)?;
    let (goal_cell, goal, _) = place("goal", &file.goal, map.goal)?;
    Ok(Scenario {
        name: file.name,
        description: file.description,
        start: Pose2::new(start_p.x, start_p.y, start_yaw),
        start_cell,
        goal,
        goal_cell,
        robot_radius_m: robot.radius_m,
        safety_distance_m: robot.safety_distance_m,
        map,
        source: path.to_path_buf(),
    })
}
