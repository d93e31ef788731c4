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
//! # blank = true             # optional: the robot has seen none of the map (no prior map;
//! #                         # with the safenav profile its free cells start unknown)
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
//! preset = "paper-simulation" # or "paper-ros-experiment" (limits and DWA sampling, section 5)
//! radius_m = 0.05           # disc footprint (default 0.05)
//! safety_distance_m = 0.2   # L of the safety distance matrix (default 0.2)
//! # max_speed_m_s, max_omega_deg_s, accel_m_s2, omega_accel_deg_s2: override the preset
//! # min_speed_m_s (<= 0: how fast it may reverse), clearance_margin_m (>= 0): override the
//! # profile's defaults (paper: 0 and 0; safenav: -max_speed/4 and 0.05)
//!
//! [dwa]                     # optional overrides of the preset's DWA parameters
//! # v_resolution_m_s, omega_resolution_deg_s, dt_s, predict_s, alpha, beta, gamma, eta, d_max_m
//!
//! [simulation]              # optional
//! # dt_s, max_time_s, sensor_range_m, goal_tolerance_m, waypoint_radius_m, stuck_after_s
//!
//! random_moving_obstacles = 1   # placed from the seed so that they cross the global path
//!
//! [[moving_obstacles]]      # each: constant speed along a segment, bouncing at its ends
//! shape = "square"          # a cell-sized square like the paper's red squares, or "disc"
//! size_m = 0.2              # square side or disc diameter (default: one cell)
//! from_m = [1.0, 2.0]
//! to_m = [3.0, 2.0]
//! speed_m_s = 0.2
//! phase_m = 0.0             # start offset along the segment
//!
//! [[unmapped_obstacles]]    # static obstacles in the world that the map does not show
//! cells = [[5, 6], [5, 7]]  # file convention, like start.cell
//! ```
//! Unknown keys are errors that name the key.

use std::path::{Path, PathBuf};

use safenav::{Cell, MovingObstacle, ObstacleShape, Point2, Pose2};
use serde::Deserialize;

use crate::error::MapError;
use crate::load::{LoadedMap, MapLoadOptions, load_map};
use crate::num::num;
use crate::read::{FileKind, ReadError, ReadLimits, read_bounded};

/// A loaded scenario.
#[derive(Debug)]
pub struct Scenario {
    /// Short name (`paper-20`).
    pub name: String,
    /// What the scenario is for.
    pub description: String,
    /// The map.
    pub map: LoadedMap,
    /// `[map] blank`: the robot has seen none of the map (it starts without one); a navigator
    /// that tracks unknown space ([`safenav::UnknownSpace`]) starts with its free cells unknown.
    pub map_blank: bool,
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
    /// Robot preset and overrides.
    pub robot: RobotSpec,
    /// DWA parameter overrides.
    pub dwa: DwaOverrides,
    /// Simulation settings.
    pub simulation: SimulationSpec,
    /// Moving obstacles given explicitly.
    pub moving_obstacles: Vec<MovingObstacle>,
    /// How many extra moving obstacles to place from the seed across the global path.
    pub random_moving_obstacles: usize,
    /// Static obstacles of the world that the map lacks.
    pub unmapped_cells: Vec<Cell>,
    /// Where the scenario came from (a path, or `builtin:NAME`).
    pub source: PathBuf,
}

/// The robot's named preset.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RobotPreset {
    /// Section 5.1: v_max 1 m/s, ω_max 20°/s, a_v 0.2 m/s², a_ω 50°/s², 0.01 m/s and 1°/s samples.
    #[default]
    PaperSimulation,
    /// Section 5.2: v_max 0.6 m/s, ω_max 0.3 rad/s, 10 x 20 samples, period 0.2 s.
    PaperRosExperiment,
}

/// `[robot]`: a preset and optional overrides of its limits.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RobotSpec {
    /// The preset.
    pub preset: RobotPreset,
    /// Maximum linear speed (m/s).
    pub max_speed_m_s: Option<f64>,
    /// Maximum angular speed (deg/s).
    pub max_omega_deg_s: Option<f64>,
    /// Linear acceleration (m/s²).
    pub accel_m_s2: Option<f64>,
    /// Angular acceleration (deg/s²).
    pub omega_accel_deg_s2: Option<f64>,
    /// Smallest linear speed (m/s, <= 0; negative: the robot may reverse this fast).
    pub min_speed_m_s: Option<f64>,
    /// Clearance the robot keeps from obstacles where there is room (m, >= 0).
    pub clearance_margin_m: Option<f64>,
}

/// `[dwa]`: optional overrides of the DWA parameters.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DwaOverrides {
    /// Linear velocity sample resolution (m/s).
    pub v_resolution_m_s: Option<f64>,
    /// Angular velocity sample resolution (deg/s).
    pub omega_resolution_deg_s: Option<f64>,
    /// Prediction step (s).
    pub dt_s: Option<f64>,
    /// Prediction horizon (s).
    pub predict_s: Option<f64>,
    /// Heading weight α.
    pub alpha: Option<f64>,
    /// Velocity weight β.
    pub beta: Option<f64>,
    /// Obstacle weight γ.
    pub gamma: Option<f64>,
    /// Global path weight η.
    pub eta: Option<f64>,
    /// Obstacle score cap (m).
    pub d_max_m: Option<f64>,
}

/// `[simulation]`: optional simulation settings (the simulator's defaults otherwise).
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Simulation step (s).
    pub dt_s: Option<f64>,
    /// Give up after this much simulated time (s).
    pub max_time_s: Option<f64>,
    /// Sensor range (m).
    pub sensor_range_m: Option<f64>,
    /// The run succeeds within this distance of the goal (m).
    pub goal_tolerance_m: Option<f64>,
    /// A local goal is passed within this distance (m).
    pub waypoint_radius_m: Option<f64>,
    /// No progress for this long means stuck (s).
    pub stuck_after_s: Option<f64>,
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
    /// The scenario file is not a regular file, is too large, or loops (see [`ReadError`]).
    #[error(transparent)]
    Read(ReadError),
    /// The scenario's map could not be loaded.
    #[error(transparent)]
    Map(#[from] MapError),
}

impl From<ReadError> for ScenarioError {
    /// A plain I/O failure stays [`ScenarioError::Io`].
    fn from(e: ReadError) -> Self {
        match e {
            ReadError::Io { path, source } => ScenarioError::Io { path, source },
            other => ScenarioError::Read(other),
        }
    }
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
    #[serde(default)]
    dwa: DwaOverrides,
    #[serde(default)]
    simulation: SimulationSpec,
    #[serde(default)]
    random_moving_obstacles: usize,
    #[serde(default)]
    moving_obstacles: Vec<MovingSection>,
    #[serde(default)]
    unmapped_obstacles: Vec<UnmappedSection>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "lowercase")]
enum ShapeName {
    Square,
    Disc,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MovingSection {
    shape: ShapeName,
    size_m: Option<f64>,
    from_m: [f64; 2],
    to_m: [f64; 2],
    speed_m_s: f64,
    #[serde(default)]
    phase_m: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct UnmappedSection {
    cells: Vec<[i64; 2]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MapSection {
    file: String,
    resolution_m: Option<f64>,
    origin_m: Option<[f64; 2]>,
    #[serde(default)]
    blank: bool,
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
    #[serde(default)]
    preset: RobotPreset,
    #[serde(default = "default_radius")]
    radius_m: f64,
    #[serde(default = "default_safety_distance")]
    safety_distance_m: f64,
    max_speed_m_s: Option<f64>,
    max_omega_deg_s: Option<f64>,
    accel_m_s2: Option<f64>,
    omega_accel_deg_s2: Option<f64>,
    min_speed_m_s: Option<f64>,
    clearance_margin_m: Option<f64>,
}

impl Default for RobotSection {
    fn default() -> Self {
        Self {
            preset: RobotPreset::default(),
            radius_m: default_radius(),
            safety_distance_m: default_safety_distance(),
            max_speed_m_s: None,
            max_omega_deg_s: None,
            accel_m_s2: None,
            omega_accel_deg_s2: None,
            min_speed_m_s: None,
            clearance_margin_m: None,
        }
    }
}

/// Checks that every `Some` value is finite and > 0, naming the field.
fn check_positive(path: &Path, fields: &[(&str, Option<f64>)]) -> Result<(), ScenarioError> {
    for (name, v) in fields {
        if let Some(v) = v
            && !(v.is_finite() && *v > 0.0)
        {
            return Err(ScenarioError::Field {
                path: path.to_path_buf(),
                field: (*name).to_string(),
                reason: format!("must be a finite number > 0, got {}", num(*v)),
            });
        }
    }
    Ok(())
}

/// Checks that every `Some` value is finite and >= 0, naming the field.
fn check_non_negative(path: &Path, fields: &[(&str, Option<f64>)]) -> Result<(), ScenarioError> {
    for (name, v) in fields {
        if let Some(v) = v
            && !(v.is_finite() && *v >= 0.0)
        {
            return Err(ScenarioError::Field {
                path: path.to_path_buf(),
                field: (*name).to_string(),
                reason: format!("must be a finite number >= 0, got {}", num(*v)),
            });
        }
    }
    Ok(())
}

fn default_radius() -> f64 {
    0.05
}

fn default_safety_distance() -> f64 {
    0.2
}

/// Loads a scenario file; its map path is relative to the file's directory.
pub fn load_scenario(path: impl AsRef<Path>) -> Result<Scenario, ScenarioError> {
    load_scenario_with_limits(path, &ReadLimits::default())
}

/// [`load_scenario`] with the size caps `limits`, for the scenario file and its map.
pub fn load_scenario_with_limits(
    path: impl AsRef<Path>,
    limits: &ReadLimits,
) -> Result<Scenario, ScenarioError> {
    let path = path.as_ref();
    let bytes = read_bounded(path, FileKind::Text, limits)?;
    let text = crate::text::utf8(&bytes, path)?;
    let dir = path.parent().unwrap_or(Path::new(".")).to_path_buf();
    parse_scenario_str(text, path, |file, options| {
        let options = MapLoadOptions {
            read_limits: *limits,
            ..*options
        };
        load_map(dir.join(file), &options)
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
            format!("must be a finite number > 0, got {}", num(r)),
        ));
    }
    if let Some([x, y]) = file.map.origin_m
        && !(x.is_finite() && y.is_finite())
    {
        return Err(field(
            "map.origin_m",
            format!("must be finite, got [{}, {}]", num(x), num(y)),
        ));
    }
    let robot = &file.robot;
    if !(robot.radius_m.is_finite() && robot.radius_m >= 0.0) {
        return Err(field(
            "robot.radius_m",
            format!("must be a finite number >= 0, got {}", num(robot.radius_m)),
        ));
    }
    if !(robot.safety_distance_m.is_finite() && robot.safety_distance_m > 0.0) {
        return Err(field(
            "robot.safety_distance_m",
            format!(
                "must be a finite number > 0, got {}",
                num(robot.safety_distance_m)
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
                        let key = format!("{name}.position_m");
                        if !(x.is_finite() && y.is_finite()) {
                            // NaN compares false with every bound: without this check it
                            // would be reported as "outside the map".
                            return Err(field(
                                &key,
                                format!(
                                    "[{}, {}]: {}",
                                    num(x),
                                    num(y),
                                    if x.is_nan() || y.is_nan() {
                                        "not a number"
                                    } else {
                                        "must be finite"
                                    }
                                ),
                            ));
                        }
                        let p = Point2::new(x, y);
                        let cell = map.grid.cell_from_world(p).ok_or_else(|| {
                            let b = map.grid.bounds();
                            field(
                                &key,
                                format!(
                                    "[{}, {}] is outside the map (x {}..{} m, y {}..{} m)",
                                    num(x),
                                    num(y),
                                    num(b.min.x),
                                    num(b.max.x),
                                    num(b.min.y),
                                    num(b.max.y)
                                ),
                            )
                        })?;
                        (cell, p)
                    }
                };
                let yaw = s.yaw_deg.unwrap_or(0.0);
                if !yaw.is_finite() {
                    return Err(field(
                        &format!("{name}.yaw_deg"),
                        format!("must be finite, got {}", num(yaw)),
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

    if let Some(v) = robot.min_speed_m_s
        && !(v.is_finite() && v <= 0.0)
    {
        return Err(field(
            "robot.min_speed_m_s",
            format!("must be a finite number <= 0, got {}", num(v)),
        ));
    }
    if let Some(v) = robot.clearance_margin_m
        && !(v.is_finite() && v >= 0.0)
    {
        return Err(field(
            "robot.clearance_margin_m",
            format!("must be a finite number >= 0, got {}", num(v)),
        ));
    }
    check_positive(
        path,
        &[
            ("robot.max_speed_m_s", robot.max_speed_m_s),
            ("robot.max_omega_deg_s", robot.max_omega_deg_s),
            ("robot.accel_m_s2", robot.accel_m_s2),
            ("robot.omega_accel_deg_s2", robot.omega_accel_deg_s2),
            ("dwa.v_resolution_m_s", file.dwa.v_resolution_m_s),
            (
                "dwa.omega_resolution_deg_s",
                file.dwa.omega_resolution_deg_s,
            ),
            ("dwa.dt_s", file.dwa.dt_s),
            ("dwa.predict_s", file.dwa.predict_s),
            ("dwa.d_max_m", file.dwa.d_max_m),
            ("simulation.dt_s", file.simulation.dt_s),
            ("simulation.max_time_s", file.simulation.max_time_s),
            ("simulation.sensor_range_m", file.simulation.sensor_range_m),
            (
                "simulation.goal_tolerance_m",
                file.simulation.goal_tolerance_m,
            ),
            (
                "simulation.waypoint_radius_m",
                file.simulation.waypoint_radius_m,
            ),
            ("simulation.stuck_after_s", file.simulation.stuck_after_s),
        ],
    )?;
    check_non_negative(
        path,
        &[
            ("dwa.alpha", file.dwa.alpha),
            ("dwa.beta", file.dwa.beta),
            ("dwa.gamma", file.dwa.gamma),
            ("dwa.eta", file.dwa.eta),
        ],
    )?;
    if file.random_moving_obstacles > 100 {
        return Err(field(
            "random_moving_obstacles",
            format!("at most 100, got {}", file.random_moving_obstacles),
        ));
    }
    let r = map.grid.resolution_m();
    let mut moving_obstacles = Vec::with_capacity(file.moving_obstacles.len());
    for (i, m) in file.moving_obstacles.iter().enumerate() {
        let key = |k: &str| format!("moving_obstacles[{i}].{k}");
        let size = m.size_m.unwrap_or(r);
        if !(size.is_finite() && size > 0.0) {
            return Err(field(
                &key("size_m"),
                format!("must be a finite number > 0, got {}", num(size)),
            ));
        }
        let shape = match m.shape {
            ShapeName::Square => ObstacleShape::Square {
                half_side_m: size / 2.0,
            },
            ShapeName::Disc => ObstacleShape::Disc {
                radius_m: size / 2.0,
            },
        };
        let p = |[x, y]: [f64; 2]| Point2::new(x, y);
        let o = MovingObstacle::new(shape, p(m.from_m), p(m.to_m), m.speed_m_s, m.phase_m)
            .map_err(|e| field(&key("*"), e.to_string()))?;
        moving_obstacles.push(o);
    }
    let mut unmapped_cells = Vec::new();
    for (i, u) in file.unmapped_obstacles.iter().enumerate() {
        for &[c, row] in &u.cells {
            let cell = (c >= 0 && row >= 0)
                .then(|| map.cell_from_file_coords(c as usize, row as usize))
                .flatten()
                .ok_or_else(|| {
                    field(
                        &format!("unmapped_obstacles[{i}].cells"),
                        format!(
                            "[{c}, {row}] is outside the {} x {} map",
                            map.grid.width(),
                            map.grid.height()
                        ),
                    )
                })?;
            if cell == start_cell || cell == goal_cell {
                return Err(field(
                    &format!("unmapped_obstacles[{i}].cells"),
                    format!("[{c}, {row}] is the start or the goal"),
                ));
            }
            unmapped_cells.push(cell);
        }
    }
    Ok(Scenario {
        robot: RobotSpec {
            preset: robot.preset,
            max_speed_m_s: robot.max_speed_m_s,
            max_omega_deg_s: robot.max_omega_deg_s,
            accel_m_s2: robot.accel_m_s2,
            omega_accel_deg_s2: robot.omega_accel_deg_s2,
            min_speed_m_s: robot.min_speed_m_s,
            clearance_margin_m: robot.clearance_margin_m,
        },
        dwa: file.dwa,
        simulation: file.simulation,
        moving_obstacles,
        random_moving_obstacles: file.random_moving_obstacles,
        unmapped_cells,
        map_blank: file.map.blank,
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
