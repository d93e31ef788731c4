//! The node's parameters: a TOML file (`--config FILE`), every key optional, with defaults that
//! make `safenav-ros` with no arguments a sensible node (fusion, safenav profile, the paper's
//! section 5.2 robot with a 0.1 m radius, move_base's topic names).

use std::path::Path;

use safenav::{NavAlgorithm, Profile};
use serde::{Deserialize, Serialize};

use crate::map_msg::MapThresholds;
use crate::tracker::TrackerParams;

/// A TOML config larger than this is refused unread.
const MAX_CONFIG_BYTES: u64 = 1 << 20;

/// Robot presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RobotPreset {
    /// Section 5.2: v_max 0.6 m/s, ω_max 0.3 rad/s, 10 x 20 samples, 0.2 s period.
    PaperRosExperiment,
    /// Section 5.1's simulated robot.
    PaperSimulation,
}

/// Topic names.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Topics {
    /// `nav_msgs/OccupancyGrid`, latched.
    pub map: String,
    /// `nav_msgs/Odometry`.
    pub odom: String,
    /// `sensor_msgs/LaserScan`.
    pub scan: String,
    /// `geometry_msgs/PoseStamped`.
    pub goal: String,
    /// `tf2_msgs/TFMessage`.
    pub tf: String,
    /// `geometry_msgs/Twist` (out).
    pub cmd_vel: String,
    /// `nav_msgs/Path` of the key turning nodes (out).
    pub plan: String,
    /// `nav_msgs/Path` of the A* grid path (out).
    pub grid_plan: String,
    /// `nav_msgs/Path` of the chosen predicted trajectory (out).
    pub local_plan: String,
    /// `std_msgs/String` status line (out).
    pub status: String,
}

impl Default for Topics {
    fn default() -> Self {
        Self {
            map: "/map".into(),
            odom: "/odom".into(),
            scan: "/scan".into(),
            goal: "/move_base_simple/goal".into(),
            tf: "/tf".into(),
            cmd_vel: "/cmd_vel".into(),
            plan: "/plan".into(),
            grid_plan: "/plan_grid".into(),
            local_plan: "/local_plan".into(),
            status: "/safenav/status".into(),
        }
    }
}

/// Everything the node reads from its config.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NodeConfig {
    /// ROS node name.
    pub node_name: String,
    /// `fusion`, `astar-dwa`, `dwa` or `improved-dwa`.
    pub algorithm: NavAlgorithm,
    /// `safenav` or `paper`.
    pub profile: Profile,
    /// Robot limits preset.
    pub robot: RobotPreset,
    /// Robot disc radius (m); overrides the preset's.
    pub radius_m: f64,
    /// Safety distance `L` (m).
    pub safety_distance_m: f64,
    /// Control period (s); overrides the preset's.
    pub control_period_s: f64,
    /// The goal counts as reached within this distance of the robot's centre (m).
    pub goal_tolerance_m: f64,
    /// Odometry older than this stops the robot (s).
    pub odom_watchdog_s: f64,
    /// Forward offset of the scanner from the robot's centre (m).
    pub scan_offset_x_m: f64,
    /// The map frame's name.
    pub map_frame: String,
    /// The odometry frame's name.
    pub odom_frame: String,
    /// Topic names.
    pub topics: Topics,
    /// How OccupancyGrid values become cell states.
    pub map_thresholds: MapThresholds,
    /// Scan return tracking.
    pub tracker: TrackerParams,
}

impl Default for NodeConfig {
    fn default() -> Self {
        Self {
            node_name: "safenav".into(),
            algorithm: NavAlgorithm::Fusion,
            profile: Profile::Safenav,
            robot: RobotPreset::PaperRosExperiment,
            radius_m: 0.1,
            safety_distance_m: 0.2,
            control_period_s: 0.2,
            goal_tolerance_m: 0.15,
            odom_watchdog_s: 0.5,
            scan_offset_x_m: 0.0,
            map_frame: "map".into(),
            odom_frame: "odom".into(),
            topics: Topics::default(),
            map_thresholds: MapThresholds::default(),
            tracker: TrackerParams::default(),
        }
    }
}

/// Why a config was refused.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file could not be read.
    #[error("config {path}: {source}")]
    Read {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// Not valid TOML for this schema.
    #[error("config {path}: {reason}")]
    Parse {
        /// The file.
        path: String,
        /// What toml said (line, column, key).
        reason: String,
    },
    /// A value is out of range.
    #[error("config {path}: `{key}` {reason}")]
    Invalid {
        /// The file (or `defaults`).
        path: String,
        /// The key.
        key: &'static str,
        /// What is wrong.
        reason: String,
    },
}

impl NodeConfig {
    /// Reads and checks `path`.
    pub fn load(path: &Path) -> Result<Self, ConfigError> {
        let shown = path.display().to_string();
        let read = |source| ConfigError::Read {
            path: shown.clone(),
            source,
        };
        let len = std::fs::metadata(path).map_err(read)?.len();
        if len > MAX_CONFIG_BYTES {
            return Err(ConfigError::Invalid {
                path: shown,
                key: "(file)",
                reason: format!("is {len} bytes, more than {MAX_CONFIG_BYTES}"),
            });
        }
        let text = std::fs::read_to_string(path).map_err(read)?;
        Self::parse(&text, &shown)
    }

    /// Parses and checks TOML text; `path` names it in errors.
    pub fn parse(text: &str, path: &str) -> Result<Self, ConfigError> {
        let c: NodeConfig = toml::from_str(text).map_err(|e| ConfigError::Parse {
            path: path.into(),
            reason: e.to_string(),
        })?;
        c.validate(path)?;
        Ok(c)
    }

    /// Checks ranges (the navigator checks its own parameters again when it is built).
    pub fn validate(&self, path: &str) -> Result<(), ConfigError> {
        let bad = |key, reason: String| ConfigError::Invalid {
            path: path.into(),
            key,
            reason,
        };
        let positive = [
            ("radius_m", self.radius_m),
            ("safety_distance_m", self.safety_distance_m),
            ("control_period_s", self.control_period_s),
            ("goal_tolerance_m", self.goal_tolerance_m),
            ("odom_watchdog_s", self.odom_watchdog_s),
            ("tracker.cluster_gap_m", self.tracker.cluster_gap_m),
            ("tracker.gate_m", self.tracker.gate_m),
            ("tracker.forget_after_s", self.tracker.forget_after_s),
            ("tracker.min_radius_m", self.tracker.min_radius_m),
        ];
        for (key, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(key, format!("must be a finite number > 0, got {v}")));
            }
        }
        if !self.scan_offset_x_m.is_finite() {
            return Err(bad("scan_offset_x_m", "must be finite".into()));
        }
        if !(self.tracker.moving_speed_m_s.is_finite() && self.tracker.moving_speed_m_s >= 0.0) {
            return Err(bad(
                "tracker.moving_speed_m_s",
                "must be finite and >= 0".into(),
            ));
        }
        if self.tracker.static_frames == 0 {
            return Err(bad("tracker.static_frames", "must be >= 1".into()));
        }
        if self.tracker.min_frames < 2 || self.tracker.history < self.tracker.min_frames {
            return Err(bad(
                "tracker.min_frames",
                "must be >= 2 and <= tracker.history".into(),
            ));
        }
        let t = self.map_thresholds;
        if !(0.0..=1.0).contains(&t.free_thresh)
            || !(0.0..=1.0).contains(&t.occupied_thresh)
            || t.free_thresh > t.occupied_thresh
        {
            return Err(bad(
                "map_thresholds",
                "need 0 <= free_thresh <= occupied_thresh <= 1".into(),
            ));
        }
        if self.algorithm == NavAlgorithm::AcApf {
            return Err(bad(
                "algorithm",
                "ac-apf is not available in the node yet (fusion, astar-dwa, dwa, improved-dwa)"
                    .into(),
            ));
        }
        if self.odom_watchdog_s < self.control_period_s {
            return Err(bad(
                "odom_watchdog_s",
                format!(
                    "({}) must be at least control_period_s ({})",
                    self.odom_watchdog_s, self.control_period_s
                ),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_empty_file_gives_the_defaults() {
        let c = NodeConfig::parse("", "x.toml").unwrap();
        assert_eq!(c, NodeConfig::default());
        assert_eq!(c.topics.goal, "/move_base_simple/goal");
        assert_eq!(c.algorithm, NavAlgorithm::Fusion);
    }

    #[test]
    fn keys_override_and_unknown_keys_are_named() {
        let c = NodeConfig::parse(
            "algorithm = \"astar-dwa\"\nprofile = \"paper\"\nradius_m = 0.05\n[topics]\ncmd_vel = \"/robot/cmd_vel\"\n",
            "x.toml",
        )
        .unwrap();
        assert_eq!(
            (c.algorithm, c.profile, c.radius_m),
            (NavAlgorithm::AstarDwa, Profile::Paper, 0.05)
        );
        assert_eq!(c.topics.cmd_vel, "/robot/cmd_vel");
        let e = NodeConfig::parse("radius = 0.05\n", "x.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("radius") && e.contains("x.toml"), "{e}");
    }

    #[test]
    fn out_of_range_values_are_refused_by_key() {
        for (text, key) in [
            ("radius_m = -1.0", "radius_m"),
            ("control_period_s = nan", "control_period_s"),
            ("algorithm = \"ac-apf\"", "algorithm"),
            ("odom_watchdog_s = 0.1", "odom_watchdog_s"),
            (
                "[map_thresholds]\noccupied_thresh = 0.1\nfree_thresh = 0.5",
                "map_thresholds",
            ),
        ] {
            let e = NodeConfig::parse(text, "x.toml").unwrap_err().to_string();
            assert!(e.contains(key), "{text}: {e}");
        }
    }
}
