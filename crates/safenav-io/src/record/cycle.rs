//! The per-cycle numbers of `/nav/cycle`: one JSON object per control cycle, flat and numeric
//! where it can be, so Foxglove's Plot panel can plot `/nav/cycle.v_m_s` and friends directly.

use serde::Serialize;

/// Schema name of `/nav/cycle`.
pub const CYCLE_SCHEMA_NAME: &str = "safenav.Cycle";

/// One control cycle's numbers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CycleRecord {
    /// Simulated time of the cycle (s).
    pub t_s: f64,
    /// 0-based index of the control cycle.
    pub cycle: u64,
    /// Navigator status (`driving`, `evading`, ...).
    pub status: &'static str,
    /// Commanded linear velocity (m/s).
    pub v_m_s: f64,
    /// Commanded angular velocity (rad/s).
    pub omega_rad_s: f64,
    /// The robot's measured linear velocity when the command was computed (m/s).
    pub state_v_m_s: f64,
    /// The robot's measured angular velocity (rad/s).
    pub state_omega_rad_s: f64,
    /// Which weight set is in force (`heading-first`, `obstacle-first`, `fixed`, `apf`).
    pub weight_mode: Option<String>,
    /// Adaptive conditions 1-3 of eqs 17-20, when the adaptive strategy is in force.
    pub condition_1: Option<bool>,
    /// Condition 2.
    pub condition_2: Option<bool>,
    /// Condition 3.
    pub condition_3: Option<bool>,
    /// Weight α of the heading term.
    pub weight_heading: Option<f64>,
    /// Weight β of the velocity term.
    pub weight_velocity: Option<f64>,
    /// Weight γ of the obstacle term.
    pub weight_obstacle: Option<f64>,
    /// Weight η of the global path term.
    pub weight_global: Option<f64>,
    /// Normalised heading score of the chosen sample (0..1), when the DWA sampled.
    pub score_heading: Option<f64>,
    /// Normalised velocity score of the chosen sample.
    pub score_velocity: Option<f64>,
    /// Normalised obstacle score of the chosen sample.
    pub score_obstacle: Option<f64>,
    /// Normalised global path score of the chosen sample.
    pub score_global: Option<f64>,
    /// Total score of the chosen sample.
    pub score_total: Option<f64>,
    /// DWA samples this cycle.
    pub samples: u64,
    /// Admissible DWA samples this cycle.
    pub admissible_samples: u64,
    /// Index of the local goal (into the waypoints).
    pub local_goal_index: Option<u64>,
    /// Clearance of the robot's centre to the known static obstacles (m, the navigator's map).
    pub clearance_walls_m: f64,
    /// Distance from the robot's centre to the nearest tracked moving obstacle's surface (m).
    pub clearance_moving_m: Option<f64>,
    /// Tracked moving obstacles.
    pub moving_obstacles: u64,
    /// Global replans so far.
    pub replans: u64,
    /// Wall-clock time the navigator spent on this cycle (ms); 0 when the recording was made
    /// with compute times left out (for byte-identical files).
    pub compute_time_ms: f64,
}

/// The JSON Schema of [`CycleRecord`] (Foxglove uses it for autocompletion in the Plot panel).
pub fn cycle_json_schema() -> String {
    let number = r#"{"type":"number"}"#;
    let opt_number = r#"{"type":["number","null"]}"#;
    let opt_bool = r#"{"type":["boolean","null"]}"#;
    let opt_string = r#"{"type":["string","null"]}"#;
    let fields: [(&str, &str); 28] = [
        ("t_s", number),
        ("cycle", r#"{"type":"integer"}"#),
        ("status", r#"{"type":"string"}"#),
        ("v_m_s", number),
        ("omega_rad_s", number),
        ("state_v_m_s", number),
        ("state_omega_rad_s", number),
        ("weight_mode", opt_string),
        ("condition_1", opt_bool),
        ("condition_2", opt_bool),
        ("condition_3", opt_bool),
        ("weight_heading", opt_number),
        ("weight_velocity", opt_number),
        ("weight_obstacle", opt_number),
        ("weight_global", opt_number),
        ("score_heading", opt_number),
        ("score_velocity", opt_number),
        ("score_obstacle", opt_number),
        ("score_global", opt_number),
        ("score_total", opt_number),
        ("samples", r#"{"type":"integer"}"#),
        ("admissible_samples", r#"{"type":"integer"}"#),
        ("local_goal_index", r#"{"type":["integer","null"]}"#),
        ("clearance_walls_m", number),
        ("clearance_moving_m", opt_number),
        ("moving_obstacles", r#"{"type":"integer"}"#),
        ("replans", r#"{"type":"integer"}"#),
        ("compute_time_ms", number),
    ];
    let props: Vec<String> = fields
        .iter()
        .map(|(name, ty)| format!("\"{name}\":{ty}"))
        .collect();
    format!(
        "{{\"$schema\":\"https://json-schema.org/draft/2020-12/schema\",\"title\":\"{CYCLE_SCHEMA_NAME}\",\"type\":\"object\",\"properties\":{{{}}}}}",
        props.join(",")
    )
}
