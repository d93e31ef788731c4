//! Parameters of a simulated run.

use serde::{Deserialize, Serialize};

use crate::sim::error::{SimError, invalid, positive};

/// The largest number of steps a run may take (`max_time_s / dt_s`): bounds the memory of the
/// trace (about 150 bytes per step plus 16 bytes per moving obstacle per step): 10^6 steps of
/// 0.1 s are almost 28 simulated hours.
pub const MAX_SIM_STEPS: usize = 1_000_000;

/// Parameters of [`simulate`](crate::simulate). Validated by [`SimConfig::validate`]; every error
/// names the field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SimConfig {
    /// Integration step (s), finite and > 0. Default 0.1 (the paper's time resolution).
    pub dt_s: f64,
    /// Control period (s): the controller is asked for a command every this often, and the
    /// command is held in between. A whole multiple of `dt_s` (to 1e-9 relative). Default 0.1.
    pub control_period_s: f64,
    /// Time limit (s), finite and > 0: the run ends with `Timeout` when it is reached. At most
    /// [`MAX_SIM_STEPS`] steps. Default 120.
    pub max_time_s: f64,
    /// Sensor range (m), >= 0, `+inf` to see everything. Default 2.0 (the paper is silent; ten
    /// cells of its 0.2 m maps).
    pub sensor_range_m: f64,
    /// Radius of the robot's disc (m), finite and > 0; collisions use the disc. Default 0.05 (the
    /// built-in paper scenarios' radius).
    pub robot_radius_m: f64,
    /// The run succeeds when the robot's centre comes within this distance of the goal (m),
    /// finite and > 0. Default 0.1.
    pub goal_tolerance_m: f64,
    /// The run is `Stuck` when the robot has not moved more than `stuck_progress_m` away from
    /// where it last made progress for this long (s), > 0; `+inf` disables it. Default 10.
    pub stuck_after_s: f64,
    /// The displacement that counts as progress (m), finite and > 0. Default 0.05.
    pub stuck_progress_m: f64,
    /// Largest |v| the robot can drive (m/s), finite and > 0: commands beyond it are clamped
    /// and recorded as violations. Default 1.0 (the paper's v_max).
    pub max_speed_m_s: f64,
    /// Largest |ω| (rad/s), finite and > 0, clamped and recorded likewise. Default 20°/s (the
    /// paper's ω_max).
    pub max_omega_rad_s: f64,
    /// Memory bound for the recorded predicted trajectories, in poses. When the stored ones
    /// exceed it, every other stored trajectory is dropped and the recording stride doubles,
    /// so the record stays evenly spread over the run. Default 200 000 (about 5 MB).
    pub max_recorded_predicted_poses: usize,
    /// The safety margin the robot should keep from every obstacle (m), finite and >= 0: a
    /// control cycle at whose start the footprint's gap to an obstacle is below it counts as a
    /// near miss ([`SimResult::near_misses`](crate::SimResult::near_misses)). Measurement only:
    /// the simulation never reads it otherwise. Default 0 (no near misses counted); the scenario
    /// runner sets it from the robot's `clearance_margin_m`.
    pub clearance_margin_m: f64,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            dt_s: 0.1,
            control_period_s: 0.1,
            max_time_s: 120.0,
            sensor_range_m: 2.0,
            robot_radius_m: 0.05,
            goal_tolerance_m: 0.1,
            stuck_after_s: 10.0,
            stuck_progress_m: 0.05,
            max_speed_m_s: 1.0,
            max_omega_rad_s: 20f64.to_radians(),
            max_recorded_predicted_poses: 200_000,
            clearance_margin_m: 0.0,
        }
    }
}

/// Step counts derived from a validated configuration.
#[derive(Debug, Clone, Copy)]
pub(crate) struct StepPlan {
    /// Steps per control period (>= 1).
    pub control_every: usize,
    /// Steps until the time limit.
    pub max_steps: usize,
    /// Steps without progress that make the run stuck (`None`: never).
    pub stuck_steps: Option<usize>,
}

impl SimConfig {
    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), SimError> {
        self.step_plan().map(|_| ())
    }

    pub(crate) fn step_plan(&self) -> Result<StepPlan, SimError> {
        positive("dt_s", self.dt_s)?;
        positive("control_period_s", self.control_period_s)?;
        let ratio = self.control_period_s / self.dt_s;
        let k = ratio.round();
        if k < 1.0 || (ratio - k).abs() > 1e-9 * ratio.max(1.0) {
            return Err(invalid(
                "control_period_s",
                format!(
                    "must be a whole multiple of dt_s = {} s, got {} s",
                    self.dt_s, self.control_period_s
                ),
            ));
        }
        positive("max_time_s", self.max_time_s)?;
        if self.sensor_range_m.is_nan() || self.sensor_range_m < 0.0 {
            return Err(invalid(
                "sensor_range_m",
                format!("must be >= 0 (or +inf), got {}", self.sensor_range_m),
            ));
        }
        positive("robot_radius_m", self.robot_radius_m)?;
        positive("goal_tolerance_m", self.goal_tolerance_m)?;
        if self.stuck_after_s.is_nan() || self.stuck_after_s <= 0.0 {
            return Err(invalid(
                "stuck_after_s",
                format!("must be > 0 (or +inf), got {}", self.stuck_after_s),
            ));
        }
        positive("stuck_progress_m", self.stuck_progress_m)?;
        positive("max_speed_m_s", self.max_speed_m_s)?;
        positive("max_omega_rad_s", self.max_omega_rad_s)?;
        if !(self.clearance_margin_m.is_finite() && self.clearance_margin_m >= 0.0) {
            return Err(invalid(
                "clearance_margin_m",
                format!("must be finite and >= 0, got {}", self.clearance_margin_m),
            ));
        }
        let steps = steps_for(self.max_time_s, self.dt_s);
        if steps.is_nan() || steps > MAX_SIM_STEPS as f64 {
            return Err(SimError::TooManySteps {
                steps,
                max: MAX_SIM_STEPS,
            });
        }
        let stuck_steps = if self.stuck_after_s.is_finite() {
            let s = steps_for(self.stuck_after_s, self.dt_s);
            (s <= MAX_SIM_STEPS as f64).then_some(s as usize)
        } else {
            None
        };
        Ok(StepPlan {
            control_every: k as usize,
            max_steps: steps as usize,
            stuck_steps,
        })
    }
}

/// Whole steps of `dt_s` needed to cover `duration_s` (at least 1), forgiving rounding in the
/// quotient (0.3 / 0.1 is 3 steps, not 4).
fn steps_for(duration_s: f64, dt_s: f64) -> f64 {
    (duration_s / dt_s - 1e-9).ceil().max(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_valid_and_plans_steps() {
        let c = SimConfig::default();
        let p = c.step_plan().unwrap();
        assert_eq!(p.control_every, 1);
        assert_eq!(p.max_steps, 1200);
        assert_eq!(p.stuck_steps, Some(100));
        let c = SimConfig {
            control_period_s: 0.3,
            max_time_s: 0.3,
            ..SimConfig::default()
        };
        let p = c.step_plan().unwrap();
        assert_eq!(p.control_every, 3);
        assert_eq!(p.max_steps, 3);
    }
}
