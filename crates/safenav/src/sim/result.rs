//! What a simulated run records: the trace, animation data, metrics and timings.

use std::borrow::Cow;
use std::time::Duration;

use serde::{Deserialize, Serialize};

use crate::geometry::{Point2, Pose2};
use crate::grid::Cell;
use crate::nav::{Recovery, RecoveryCounts};
use crate::sim::contact::CollisionReport;
use crate::sim::outcome::SimOutcome;

/// The state of the run at one instant.
///
/// One row per integration step at `t = k dt` (the state at the start of the step and the
/// command held during it), plus a last row at the outcome time (the pose where the run ended:
/// the contact point, the arrival point, or the pose at the time limit).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TraceRow {
    /// Simulated time (s).
    pub t_s: f64,
    /// Pose (world m, rad; yaw wrapped to (-π, π]).
    pub pose: Pose2,
    /// Linear velocity in force from this instant (m/s), after clamping.
    pub v_m_s: f64,
    /// Angular velocity in force from this instant (rad/s), after clamping.
    pub omega_rad_s: f64,
    /// The controller's last reported local goal index.
    pub local_goal_index: Option<usize>,
    /// Exact distance from the robot's centre to the nearest blocked square of the true grid or
    /// the map's outside (m).
    pub clearance_m: f64,
    /// Distance from the robot's centre to the nearest moving obstacle's surface (m); `None`
    /// without moving obstacles.
    pub min_dynamic_distance_m: Option<f64>,
    /// The controller's last reported mode label.
    pub weight_mode: Option<Cow<'static, str>>,
    /// The recovery behaviour the controller reported in force at its last call.
    #[serde(default)]
    pub recovery: Option<Recovery>,
}

/// A predicted trajectory the controller reported, kept for animations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PredictedTrajectory {
    /// Index of the control call (0, 1, 2, ...).
    pub control_index: usize,
    /// Simulated time of the call (s).
    pub t_s: f64,
    /// The poses (world m, rad).
    pub poses: Vec<Pose2>,
}

/// A controller's note, with its time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControlNote {
    /// Simulated time of the control call (s).
    pub t_s: f64,
    /// The note.
    pub note: String,
}

/// Summary of the controller's reported compute times (wall clock or thread CPU time; the
/// simulation never reads them).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ComputeStats {
    /// Control calls.
    pub cycles: usize,
    /// Sum over calls.
    pub total: Duration,
    /// Median, nearest-rank (the smallest time with at least half of the calls at or below it).
    pub p50: Duration,
    /// 99th percentile, nearest-rank.
    pub p99: Duration,
    /// Largest.
    pub max: Duration,
}

impl ComputeStats {
    /// Stats of `times`; all zero for an empty slice. O(n log n).
    pub fn of(times: &[Duration]) -> Self {
        if times.is_empty() {
            return Self::default();
        }
        let mut sorted = times.to_vec();
        sorted.sort_unstable();
        let n = sorted.len();
        let rank = |p: f64| {
            let k = ((p * n as f64).ceil() as usize).clamp(1, n);
            sorted[k - 1]
        };
        Self {
            cycles: n,
            total: sorted.iter().sum(),
            p50: rank(0.50),
            p99: rank(0.99),
            max: sorted[n - 1],
        }
    }
}

/// Everything a run produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimResult {
    /// How it ended.
    pub outcome: SimOutcome,
    /// One row per step, plus the final state (see [`TraceRow`]).
    pub trace: Vec<TraceRow>,
    /// The centres of the moving obstacles at each trace row's time (same length as `trace`;
    /// each entry in [`World::moving`](crate::World::moving) order), for animations.
    pub obstacle_positions: Vec<Vec<Point2>>,
    /// Predicted trajectories, for animations, bounded by
    /// [`SimConfig::max_recorded_predicted_poses`](crate::SimConfig::max_recorded_predicted_poses):
    /// those of every `predicted_stride`-th control call (all of them for short runs).
    pub predicted: Vec<PredictedTrajectory>,
    /// Control calls between two recorded predicted trajectories (a power of two, 1 unless the
    /// memory bound was hit).
    pub predicted_stride: usize,
    /// The controller's notes (at most [`MAX_NOTES`]).
    pub notes: Vec<ControlNote>,
    /// Length of the driven centre path (m).
    pub path_length_m: f64,
    /// DNO of the driven trajectory: the exact minimum over the continuous centre path of the
    /// distance to the nearest blocked square of the true grid or the map's outside (m).
    pub min_static_clearance_m: f64,
    /// The exact minimum over the continuous run of the distance from the robot's centre to the
    /// nearest moving obstacle's surface (m); `None` without moving obstacles.
    pub min_dynamic_distance_m: Option<f64>,
    /// The smallest gap between the robot's footprint (its disc) and a static obstacle (a
    /// blocked square of the true grid or the map's outside) over the continuous run (m):
    /// `min_static_clearance_m - robot_radius_m`, exact, and 0 (never negative) once they touch.
    #[serde(default)]
    pub min_wall_gap_m: f64,
    /// Likewise for the moving obstacles (m), exact over the continuous run; `None` without
    /// moving obstacles.
    #[serde(default)]
    pub min_dynamic_gap_m: Option<f64>,
    /// How the collision happened (who drove into whom, speeds at contact); `None` unless the
    /// outcome is a collision.
    #[serde(default)]
    pub collision: Option<CollisionReport>,
    /// Control cycles at whose start the footprint's gap to some obstacle (static or moving) was
    /// below [`SimConfig::clearance_margin_m`](crate::SimConfig::clearance_margin_m).
    #[serde(default)]
    pub near_misses: usize,
    /// Control cycles at whose start the gap to a static obstacle was below the margin.
    #[serde(default)]
    pub near_misses_static: usize,
    /// Control cycles at whose start the gap to a moving obstacle was below the margin.
    #[serde(default)]
    pub near_misses_dynamic: usize,
    /// How many times the controller started each recovery behaviour.
    #[serde(default)]
    pub recoveries: RecoveryCounts,
    /// True when the run ended because the controller declared itself stuck
    /// ([`NavStatus::Stuck`](crate::NavStatus::Stuck): every recovery tried); false for a stuck
    /// outcome of the simulator's own no-motion rule.
    #[serde(default)]
    pub gave_up: bool,
    /// Simulated time of the outcome (s): the travel time when the goal was reached.
    pub travel_time_s: f64,
    /// Every unmapped static cell the sensor discovered, in the order seen.
    pub discovered_cells: Vec<Cell>,
    /// The controller's reported compute time of each control call.
    pub compute_times: Vec<Duration>,
    /// Summary of `compute_times`.
    pub compute: ComputeStats,
    /// The controller's reported CPU time of each control call
    /// ([`StepInfo::compute_cpu_time`](crate::StepInfo::compute_cpu_time)); empty unless every
    /// call reported one.
    #[serde(default)]
    pub compute_cpu_times: Vec<Duration>,
    /// Summary of the controller's reported CPU times
    /// ([`StepInfo::compute_cpu_time`](crate::StepInfo::compute_cpu_time)): the compute without
    /// preemption; `None` unless every control call reported one.
    #[serde(default)]
    pub compute_cpu: Option<ComputeStats>,
    /// How many control calls left work for between cycles
    /// ([`Controller::between_cycles`](crate::Controller::between_cycles): a replan).
    #[serde(default)]
    pub between_cycles_work: usize,
    /// The CPU time of that work after each control call, zero where there was none (aligned
    /// with `compute_times`): outside the cycle's latency, inside its period.
    #[serde(default)]
    pub between_cycles_cpu_times: Vec<Duration>,
    /// What went wrong that should not have (a command beyond the limits or not finite, a
    /// non-finite pose, the centre through a wall), at most [`MAX_VIOLATIONS`] messages.
    pub invariant_violations: Vec<String>,
    /// How many violations there were in all (may exceed the messages kept).
    pub invariant_violation_count: usize,
}

/// At most this many controller notes are kept.
pub const MAX_NOTES: usize = 10_000;

/// At most this many violation messages are kept (all are counted).
pub const MAX_VIOLATIONS: usize = 100;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_percentiles() {
        let t: Vec<Duration> = (1..=100).rev().map(Duration::from_millis).collect();
        let s = ComputeStats::of(&t);
        assert_eq!(s.cycles, 100);
        assert_eq!(s.p50, Duration::from_millis(50));
        assert_eq!(s.p99, Duration::from_millis(99));
        assert_eq!(s.max, Duration::from_millis(100));
        assert_eq!(s.total, Duration::from_millis(5050));
        assert_eq!(ComputeStats::of(&[]), ComputeStats::default());
        let one = ComputeStats::of(&[Duration::from_micros(7)]);
        assert_eq!(one.p99, Duration::from_micros(7));
    }
}
