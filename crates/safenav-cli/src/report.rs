//! What a plan reports: the JSON object of `plan --json`, and the human table.

use safenav::{Cell, GridPlanner, PathMetrics, Plan, Profile, SearchStatus};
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
    /// The path to follow, world metres.
    pub waypoints: Vec<[f64; 2]>,
    /// The grid path, in the map file's own (column, row) convention (row 0 = top).
    pub cells: Vec<[usize; 2]>,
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
        let metrics = plan
            .found()
            .then(|| PathMetrics::of_polyline(&plan.waypoints, planner.clearance()));
        let safety = planner.safety();
        let world = |c: Cell| {
            let p = map.grid.world_from_cell(c);
            [p.x, p.y]
        };
        Self {
            planner: name.to_string(),
            profile,
            map: map_label.to_string(),
            found: plan.found(),
            status: plan.status,
            path_length_m: metrics.map(|m| m.path_length_m),
            dno_m: metrics.map(|m| m.dno_m),
            turns: metrics.map(|m| m.turns),
            expansions: plan.expansions,
            planning_time_ms: plan.planning_time_ms(),
            search_time_ms: plan.search_time.as_secs_f64() * 1e3,
            simplify_time_ms: plan.simplify_time.as_secs_f64() * 1e3,
            cost_cells: plan.found().then_some(plan.cost),
            safety_weight_a: safety.map(|s| s.weight_a),
            safety_window_d: safety.map(|s| s.window_d),
            safety_distance_m: planner.params().safety_distance_m,
            robot_radius_m: planner.params().robot_radius_m,
            start_m: world(start),
            goal_m: world(goal),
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
