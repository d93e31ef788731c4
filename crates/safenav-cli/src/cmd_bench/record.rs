//! One benchmark run as a row: what was run, how it ended, its metrics, and (apart) its
//! wall-clock times.

use safenav::Profile;

use super::algorithms::Algorithm;

/// One run. Everything but `timing` is deterministic for a given base seed.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRecord {
    /// Experiment id (`e1`, ..., `maps`).
    pub experiment: &'static str,
    /// Position of the scenario in the experiment (the sort key; names may not sort as listed).
    pub scenario_index: usize,
    pub scenario: String,
    pub profile: Profile,
    pub algorithm: Algorithm,
    /// Run index, 0-based.
    pub run: usize,
    /// The run's seed, derived from (base seed, run).
    pub seed: u64,
    /// `found`, `no_path`, `budget_exhausted` (global planners); `reached`, `collision`,
    /// `stuck`, `timeout`, `aborted` (navigators); `error` when the run could not start.
    pub outcome: String,
    /// A planner found a path / a navigator reached the goal.
    pub success: bool,
    /// Planned or driven path length (m).
    pub path_length_m: Option<f64>,
    /// Distance from the (planned or driven) centre path to the nearest static obstacle (m).
    pub dno_m: Option<f64>,
    pub turns: Option<usize>,
    /// Simulated time to the goal (navigators).
    pub travel_time_s: Option<f64>,
    /// Closest approach to a moving obstacle (m), when there was one.
    pub min_dynamic_distance_m: Option<f64>,
    /// Nodes expanded (global planners).
    pub expansions: Option<usize>,
    /// Global replans (navigators).
    pub replans: Option<usize>,
    /// Why the run could not start, or what it collided with.
    pub note: String,
    /// Smallest gap between the robot's disc and a static obstacle over the run (m, navigators).
    pub min_wall_gap_m: Option<f64>,
    /// Smallest gap between the disc and a moving obstacle (m), when there was one.
    pub min_dynamic_gap_m: Option<f64>,
    /// `moving_into` or `hit_at_rest` for a collision.
    pub collision_kind: Option<&'static str>,
    /// Control cycles that started closer than the robot's clearance margin to an obstacle.
    pub near_misses: Option<usize>,
    pub timing: Timing,
}

/// Wall-clock compute of one run (ms): the only nondeterministic values.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Timing {
    /// The paper's "search time": global planning, plus local planning for navigators.
    pub planning_ms: f64,
    pub global_planning_ms: f64,
    pub local_planning_ms: f64,
}

impl RunRecord {
    /// The deterministic sort key: experiment, scenario, profile, algorithm, run.
    pub fn key(&self) -> (&'static str, usize, Profile, Algorithm, usize) {
        (
            self.experiment,
            self.scenario_index,
            self.profile,
            self.algorithm,
            self.run,
        )
    }
}

/// Sorts rows by [`RunRecord::key`] (paper profile before safenav).
pub fn sort_records(records: &mut [RunRecord]) {
    records.sort_by(|a, b| {
        let ka = a.key();
        let kb = b.key();
        (ka.0, ka.1, ka.2.name(), ka.3, ka.4).cmp(&(kb.0, kb.1, kb.2.name(), kb.3, kb.4))
    });
}
