//! What a plan reports: the JSON object of `plan --json`, and the human table.

use safenav::{
    Cell, ClearanceMap, GridPlanner, PathMetrics, Plan, Profile, ResolvedSafety, SearchStatus,
    path_length_m,
};
use safenav_io::LoadedMap;
use serde::Serialize;

use crate::map_arg::file_coords;

/// One planning result, as `plan --json` prints it.
#[derive(Debug, Clone, Serialize)]
pub struct PlanReport {
    pub planner: String,
    pub profile: Profile,
    pub map: String,
    pub found: bool,
    pub status: SearchStatus,
    pub path_length_m: Option<f64>,
    pub dno_m: Option<f64>,
    pub turns: Option<usize>,
    pub expansions: usize,
    /// Map -> planner ready (clearance, risk map, search graph, buffers), before the query;
    /// `None` where the caller did not time it.
    pub setup_ms: Option<f64>,
    pub planning_time_ms: f64,
    pub search_time_ms: f64,
    pub simplify_time_ms: f64,
    /// Search cost in cells (length plus accumulated safety penalties).
    pub cost_cells: Option<f64>,
    pub safety_weight_a: Option<f64>,
    pub safety_window_d: Option<usize>,
    pub safety_distance_m: f64,
    pub robot_radius_m: f64,
    pub start_m: [f64; 2],
    pub goal_m: [f64; 2],
    /// Length of the grid path through every cell centre (m), for planners that return one;
    /// `path_length_m` is the length of the waypoints.
    pub grid_path_length_m: Option<f64>,
    /// The path to follow, world metres.
    pub waypoints: Vec<[f64; 2]>,
    /// The grid path, in the map file's own (column, row) convention (row 0 = top).
    pub cells: Vec<[usize; 2]>,
}

/// What a report needs to know about the planner besides its plan.
#[derive(Debug, Clone, Copy)]
pub struct PlannerFacts<'a> {
    /// The map's clearance (for DNO); `None` skips the exact clearance metrics.
    pub clearance: Option<&'a ClearanceMap>,
    /// The safety matrix's `a` and `d`, where the planner has one.
    pub safety: Option<ResolvedSafety>,
    /// L (m).
    pub safety_distance_m: f64,
    /// The robot radius (m).
    pub robot_radius_m: f64,
}

impl<'a> PlannerFacts<'a> {
    /// The facts of a grid planner.
    pub fn of_grid_planner(planner: &'a GridPlanner) -> Self {
        Self {
            clearance: Some(planner.clearance()),
            safety: planner.safety(),
            safety_distance_m: planner.params().safety_distance_m,
            robot_radius_m: planner.params().robot_radius_m,
        }
    }
}

impl PlanReport {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        planner: &GridPlanner,
        name: &str,
        profile: Profile,
        map: &LoadedMap,
        map_label: &str,
        start: Cell,
        goal: Cell,
        plan: &Plan,
    ) -> Self {
        Self::from_facts(
            PlannerFacts::of_grid_planner(planner),
            name,
            profile,
            map,
            map_label,
            start,
            goal,
            plan,
        )
    }

    #[allow(clippy::too_many_arguments)]
    pub fn from_facts(
        facts: PlannerFacts<'_>,
        name: &str,
        profile: Profile,
        map: &LoadedMap,
        map_label: &str,
        start: Cell,
        goal: Cell,
        plan: &Plan,
    ) -> Self {
        let metrics = facts
            .clearance
            .filter(|_| plan.found())
            .map(|c| PathMetrics::of_polyline(&plan.waypoints, c));
        let safety = facts.safety;
        let world = |c: Cell| {
            let p = map.grid.world_from_cell(c);
            [p.x, p.y]
        };
        let centres: Vec<_> = plan
            .cells
            .iter()
            .map(|&c| map.grid.world_from_cell(c))
            .collect();
        Self {
            planner: name.to_string(),
            profile,
            map: map_label.to_string(),
            found: plan.found(),
            status: plan.status,
            path_length_m: metrics
                .map(|m| m.path_length_m)
                .or_else(|| plan.found().then(|| path_length_m(&plan.waypoints))),
            dno_m: metrics.map(|m| m.dno_m),
            turns: metrics
                .map(|m| m.turns)
                .or_else(|| plan.found().then(|| safenav::turns(&plan.waypoints))),
            expansions: plan.expansions,
            setup_ms: None,
            planning_time_ms: plan.planning_time_ms(),
            search_time_ms: plan.search_time.as_secs_f64() * 1e3,
            simplify_time_ms: plan.simplify_time.as_secs_f64() * 1e3,
            cost_cells: plan.found().then_some(plan.cost),
            safety_weight_a: safety.map(|s| s.weight_a),
            safety_window_d: safety.map(|s| s.window_d),
            safety_distance_m: facts.safety_distance_m,
            robot_radius_m: facts.robot_radius_m,
            start_m: world(start),
            goal_m: world(goal),
            grid_path_length_m: (plan.found() && !centres.is_empty())
                .then(|| path_length_m(&centres)),
            waypoints: plan.waypoints.iter().map(|p| [p.x, p.y]).collect(),
            cells: plan.cells.iter().map(|&c| file_coords(map, c)).collect(),
        }
    }
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "-".to_string(), |v| format!("{v:.digits$}"))
}

/// A fixed-width table of reports, one row each.
pub fn table(rows: &[PlanReport]) -> String {
    let mut out = format!(
        "{:<28} {:>8} {:>12} {:>8} {:>6} {:>11} {:>10}\n",
        "planner", "found", "length (m)", "DNO (m)", "turns", "expansions", "time (ms)"
    );
    for r in rows {
        out += &format!(
            "{:<28} {:>8} {:>12} {:>8} {:>6} {:>11} {:>10.3}\n",
            format!("{} ({})", r.planner, r.profile),
            match r.status {
                SearchStatus::Found => "yes",
                SearchStatus::NoPath => "no path",
                SearchStatus::BudgetExhausted => "budget",
            },
            opt(r.path_length_m, 3),
            opt(r.dno_m, 3),
            r.turns.map_or_else(|| "-".into(), |t| t.to_string()),
            r.expansions,
            r.planning_time_ms,
        );
    }
    out
}
