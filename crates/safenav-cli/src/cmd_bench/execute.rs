//! Executing one benchmark case (a planner query or a simulated run) into a [`RunRecord`].

use safenav::{
    ClearanceMap, CollisionWith, NavError, PathMetrics, Point2, Profile, SearchStatus, SimOutcome,
};
use safenav_io::{RunError, RunOptions, RunOutput, Scenario, run_scenario};

use super::algorithms::{Algorithm, Kind};
use super::record::{RunRecord, Timing};

/// One thing to run. Cases borrow their scenario so that a sweep shares one copy of each map.
pub struct Case<'a> {
    pub experiment: &'static str,
    pub scenario_index: usize,
    pub scenario: &'a Scenario,
    /// The clearance of the scenario's map (DNO of planned paths; shared by every case).
    pub clearance: &'a ClearanceMap,
    pub profile: Profile,
    pub algorithm: Algorithm,
    pub run: usize,
    pub seed: u64,
    /// Simulate the scenario's moving obstacles (explicit and random).
    pub moving_obstacles: bool,
    /// Keep the path or the whole run for figures (only the first run of each row is drawn).
    pub keep_detail: bool,
}

/// What a figure needs from a run.
pub enum Detail {
    /// A planned path (world metres).
    Plan(Vec<Point2>),
    /// A simulated run.
    Run(Box<RunOutput>),
}

/// A finished case.
pub struct Finished {
    pub record: RunRecord,
    pub detail: Option<Detail>,
}

/// Runs `case`. Never fails: a run that cannot start is a row with outcome `error` (or
/// `no_path` when the navigator's global planner finds none), so one bad pair does not lose a
/// sweep.
pub fn execute(case: &Case<'_>) -> Finished {
    let mut record = RunRecord {
        experiment: case.experiment,
        scenario_index: case.scenario_index,
        scenario: case.scenario.name.clone(),
        profile: case.profile,
        algorithm: case.algorithm,
        run: case.run,
        seed: case.seed,
        outcome: String::new(),
        success: false,
        path_length_m: None,
        dno_m: None,
        turns: None,
        travel_time_s: None,
        min_dynamic_distance_m: None,
        expansions: None,
        replans: None,
        min_wall_gap_m: None,
        min_dynamic_gap_m: None,
        collision_kind: None,
        near_misses: None,
        note: String::new(),
        timing: Timing::default(),
    };
    let detail = match case.algorithm.kind() {
        Kind::Global => plan(case, &mut record),
        Kind::Navigator(nav) => simulate(case, nav, &mut record),
    };
    Finished {
        record,
        detail: detail.filter(|_| case.keep_detail),
    }
}

fn plan(case: &Case<'_>, record: &mut RunRecord) -> Option<Detail> {
    let s = case.scenario;
    let planner = case.algorithm.global_planner(
        &s.map.grid,
        case.clearance,
        case.profile,
        s.safety_distance_m,
        s.robot_radius_m,
        case.seed,
    );
    let result = planner.and_then(|mut p| Ok(p.plan(s.start_cell, s.goal_cell)?));
    let plan = match result {
        Ok(plan) => plan,
        Err(e) => {
            record.outcome = "error".into();
            record.note = format!("{e:#}");
            return None;
        }
    };
    record.outcome = match plan.status {
        SearchStatus::Found => "found",
        SearchStatus::NoPath => "no_path",
        SearchStatus::BudgetExhausted => "budget_exhausted",
    }
    .into();
    record.success = plan.found();
    record.expansions = Some(plan.expansions);
    let ms = plan.planning_time_ms();
    record.timing = Timing {
        planning_ms: ms,
        global_planning_ms: ms,
        local_planning_ms: 0.0,
    };
    if !plan.found() {
        return None;
    }
    let metrics = PathMetrics::of_polyline(&plan.waypoints, case.clearance);
    record.path_length_m = Some(metrics.path_length_m);
    record.dno_m = Some(metrics.dno_m);
    record.turns = Some(metrics.turns);
    Some(Detail::Plan(plan.waypoints))
}

fn simulate(
    case: &Case<'_>,
    algorithm: safenav::NavAlgorithm,
    record: &mut RunRecord,
) -> Option<Detail> {
    let options = RunOptions {
        algorithm,
        profile: case.profile,
        seed: case.seed,
        static_only: !case.moving_obstacles,
    };
    let out = match run_scenario(case.scenario, &options) {
        Ok(out) => out,
        Err(RunError::Nav {
            source: NavError::NoGlobalPath { status },
            ..
        }) => {
            record.outcome = "no_path".into();
            record.note = format!("no global path ({status})");
            return None;
        }
        Err(e) => {
            record.outcome = "error".into();
            record.note = e.to_string();
            return None;
        }
    };
    let r = &out.result;
    record.outcome = r.outcome.name().into();
    record.success = r.outcome.is_reached();
    if let SimOutcome::Collision { with, .. } = &r.outcome {
        record.note = collision_note(with);
    }
    record.path_length_m = Some(r.path_length_m);
    record.dno_m = Some(r.min_static_clearance_m);
    // A driven trajectory curves at every step, so its vertex count says nothing; the turns of
    // a navigator are those of the global path it followed (0 for DWA straight at the goal).
    record.turns = Some(safenav::turns(&out.waypoints));
    record.travel_time_s = Some(r.travel_time_s);
    record.min_dynamic_distance_m = r.min_dynamic_distance_m;
    record.replans = Some(out.replans);
    record.min_wall_gap_m = Some(r.min_wall_gap_m);
    record.min_dynamic_gap_m = r.min_dynamic_gap_m;
    record.collision_kind = r.collision.map(|c| c.kind.name());
    record.near_misses = Some(r.near_misses);
    let local_ms = r.compute.total.as_secs_f64() * 1e3;
    record.timing = Timing {
        planning_ms: out.global_planning_ms + local_ms,
        global_planning_ms: out.global_planning_ms,
        local_planning_ms: local_ms,
    };
    Some(Detail::Run(Box::new(out)))
}

/// What a run hit, for a CSV's `note` column.
pub fn collision_note(with: &CollisionWith) -> String {
    match with {
        CollisionWith::Static { cell } => {
            format!("hit the static obstacle at cell ({}, {})", cell.x, cell.y)
        }
        CollisionWith::Moving { index } => format!("hit moving obstacle {index}"),
        CollisionWith::OutsideMap => "left the map".into(),
    }
}
