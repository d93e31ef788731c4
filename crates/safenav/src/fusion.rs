//! The fused navigator (section 4, eq 21) and its baselines, as a simulator [`Controller`].
//!
//! - `fusion`: improved A* once, its key turning nodes after the start as successive local goals,
//!   improved DWA (adaptive weights) with the global path term `η G'`,
//!   `G'(p) = F(p) = |p - P_prev| + |p - P_next| + a S(p)` (cells), P_prev / P_next the key nodes
//!   around the current local goal.
//! - `astar-dwa` (ref \[15\]): the same machinery with traditional A*, plain key node extraction,
//!   fixed weights and `F` without `a S`; an ablation of the fusion.
//! - `dwa` / `improved-dwa`: no global planner, straight at the goal (the paper's Fig. 8).
//!
//! The safenav profile adds, beyond the paper: dynamic obstacles predicted at their observed
//! velocity, a stop-at-goal speed cap (both in the DWA), and replanning on the known map when an
//! obstacle the map did not show blocks the path and the robot stops making progress.

use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::clearance::ClearanceMap;
use crate::geometry::{Point2, Pose2, wrap_angle};
use crate::global::grid_planner::{GridPlanner, GridPlannerParams};
use crate::global::line_of_sight::supercover;
use crate::global::plan::{GlobalPlanner, PlanError};
use crate::global::safety::{SafetyCheck, risk_map};
use crate::global::turning::KeyNodeRule;
use crate::grid::{Cell, CellState, OccupancyGrid};
use crate::local::adaptive::{AdaptiveWeights, WeightMode};
use crate::local::dwa::{Dwa, DwaParams, SampleEvaluation};
use crate::local::obstacles::{DynamicObstacle, ObstacleView};
use crate::local::patrol::PatrolTracker;
use crate::local::robot::{RobotLimits, RobotState};
use crate::local::{LocalError, LocalOutcome, LocalPlanner, LocalRequest};
use crate::profile::Profile;
use crate::sim::{ControlCommand, Controller, Sensed, StepInfo};

/// Which navigation algorithm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NavAlgorithm {
    /// Improved A* + improved DWA with the global path term (the paper's method).
    Fusion,
    /// Traditional A* + traditional DWA with the global term (ref \[15\]).
    AstarDwa,
    /// Traditional DWA straight at the goal.
    Dwa,
    /// Improved (adaptive-weight) DWA straight at the goal.
    ImprovedDwa,
    /// Ant colony global path + artificial potential field (ref \[20\]); run by
    /// [`crate::AcApfNavigator`], not by [`Navigator`].
    AcApf,
}

impl NavAlgorithm {
    /// Every algorithm, in report order.
    pub const ALL: [NavAlgorithm; 5] = [
        NavAlgorithm::Fusion,
        NavAlgorithm::AstarDwa,
        NavAlgorithm::Dwa,
        NavAlgorithm::ImprovedDwa,
        NavAlgorithm::AcApf,
    ];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            NavAlgorithm::Fusion => "fusion",
            NavAlgorithm::AstarDwa => "astar-dwa",
            NavAlgorithm::Dwa => "dwa",
            NavAlgorithm::ImprovedDwa => "improved-dwa",
            NavAlgorithm::AcApf => "ac-apf",
        }
    }

    fn has_global_planner(self) -> bool {
        matches!(self, NavAlgorithm::Fusion | NavAlgorithm::AstarDwa)
    }

    fn adaptive(self) -> bool {
        matches!(self, NavAlgorithm::Fusion | NavAlgorithm::ImprovedDwa)
    }
}

/// Everything that configures a navigator.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NavigatorParams {
    /// The algorithm.
    pub algorithm: NavAlgorithm,
    /// The reading of the paper.
    pub profile: Profile,
    /// Robot limits (its `radius_m` is the footprint).
    pub limits: RobotLimits,
    /// DWA parameters (weights α β γ η among them).
    pub dwa: DwaParams,
    /// Safety distance `L` (m).
    pub safety_distance_m: f64,
    /// A local goal counts as passed within this distance (m). Default 0.2.
    pub waypoint_radius_m: f64,
    /// Replan when the path is blocked and no progress was made for this long (s); `None`
    /// never replans (the paper). Default: 2 s in the safenav profile.
    pub replan_after_s: Option<f64>,
    /// Slow down before each turn of the global path to the speed at which the robot can make
    /// it ([`Navigator`]'s corner speeds; safenav). The paper's robot turns at most 20°/s, a
    /// 0.86 m radius at 0.3 m/s, too wide for the 0.6-0.8 m openings of its own maps.
    pub corner_speed_cap: bool,
    /// Charge `a S(p)` of eq 21 also on the cells the global path passes through (the paper,
    /// literally). safenav charges it only off the path: the planner accepted that risk.
    pub charge_accepted_risk: bool,
    /// Predict that moving obstacles turn back at walls and where they were seen turning
    /// ([`PatrolTracker`]; safenav): the DWA then also avoids their mirror images.
    pub predict_turns: bool,
}

impl NavigatorParams {
    /// The paper's simulation parameters (section 5.1) for `algorithm` in `profile`.
    pub fn paper_simulation(algorithm: NavAlgorithm, profile: Profile) -> Self {
        Self {
            algorithm,
            profile,
            limits: RobotLimits::paper_simulation(),
            dwa: DwaParams::paper_simulation().with_profile(profile),
            safety_distance_m: 0.2,
            waypoint_radius_m: 0.2,
            replan_after_s: (profile == Profile::Safenav).then_some(2.0),
            corner_speed_cap: profile == Profile::Safenav,
            charge_accepted_risk: profile == Profile::Paper,
            predict_turns: profile == Profile::Safenav,
        }
    }

    fn validate(&self) -> Result<(), NavError> {
        let bad = |name, value: f64| {
            Err(NavError::InvalidParameter {
                name,
                reason: format!("must be a finite number > 0, got {value}"),
            })
        };
        if !(self.safety_distance_m.is_finite() && self.safety_distance_m > 0.0) {
            return bad("safety_distance_m", self.safety_distance_m);
        }
        if !(self.waypoint_radius_m.is_finite() && self.waypoint_radius_m > 0.0) {
            return bad("waypoint_radius_m", self.waypoint_radius_m);
        }
        if let Some(r) = self.replan_after_s
            && !(r.is_finite() && r > 0.0)
        {
            return bad("replan_after_s", r);
        }
        Ok(())
    }
}

/// Why a navigator could not be built or run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NavError {
    /// The global planner refused the query.
    #[error("global planning: {0}")]
    Plan(#[from] PlanError),
    /// The local planner refused its parameters or input.
    #[error("local planning: {0}")]
    Local(#[from] LocalError),
    /// The global planner found no path (or ran out of budget).
    #[error("no global path from the start to the goal ({status})")]
    NoGlobalPath {
        /// How the search ended.
        status: &'static str,
    },
    /// A parameter is out of range.
    #[error("parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// What is wrong.
        reason: String,
    },
}

/// The current leg of the global path, for eq 21's `F(p)`.
struct Leg<'a> {
    prev: Point2,
    next: Point2,
    weight_a: f64,
    known: &'a OccupancyGrid,
    risk: &'a [f64],
}

impl Leg<'_> {
    /// `F(p) = |p - P_prev| + |p - P_next| + a S(p)`, in cells (eq 2's G and H along the leg).
    fn cost(&self, p: Point2) -> f64 {
        let r = self.known.resolution_m();
        let mut f = (p.distance(self.prev) + p.distance(self.next)) / r;
        if self.weight_a > 0.0
            && let Some(c) = self.known.cell_from_world(p)
            && let Some(&s) = self.risk.get(self.known.index(c))
        {
            f += self.weight_a * s;
        }
        f
    }
}

/// The fused navigator: global plan, successive local goals, DWA.
pub struct Navigator {
    params: NavigatorParams,
    known: OccupancyGrid,
    clearance: ClearanceMap,
    planner_params: Option<GridPlannerParams>,
    /// `a` of the global term (0 for A*-DWA), and `S` per cell of the known map.
    weight_a: f64,
    risk: Vec<f64>,
    /// Cells the global path's legs pass through (indices into the known map), whose risk the
    /// global plan accepted ([`NavigatorParams::charge_accepted_risk`]).
    path_cells: Vec<usize>,
    /// The local goals: the global path's waypoints (start first), the exact goal last.
    waypoints: Vec<Point2>,
    /// Index into `waypoints` of the current local goal.
    goal_index: usize,
    /// Per waypoint, the speed (m/s) at which the robot can turn onto the next leg there
    /// (infinite where the path does not turn; 0 at the final goal).
    corner_speed_m_s: Vec<f64>,
    goal: Point2,
    dwa: Dwa,
    adaptive: Option<AdaptiveWeights>,
    dynamic: Vec<DynamicObstacle>,
    /// The dynamic obstacles plus their predicted mirror images, for the DWA.
    dynamic_with_turns: Vec<DynamicObstacle>,
    patrol: PatrolTracker,
    global_planning_time: Duration,
    replans: usize,
    /// Obstacles the map did not show were learned since the last global plan.
    learned_since_plan: bool,
    best_goal_distance_m: f64,
    last_progress_t_s: f64,
}

impl Navigator {
    /// Plans globally (for the algorithms that do) from `start` to `goal` on `map`.
    pub fn new(
        map: &OccupancyGrid,
        start: Pose2,
        goal: Point2,
        params: NavigatorParams,
    ) -> Result<Self, NavError> {
        params.validate()?;
        if params.algorithm == NavAlgorithm::AcApf {
            return Err(NavError::InvalidParameter {
                name: "algorithm",
                reason: "ac-apf is run by AcApfNavigator".into(),
            });
        }
        let dwa = Dwa::new(params.limits, params.dwa)?;
        let adaptive = if params.algorithm.adaptive() {
            Some(AdaptiveWeights::new(params.safety_distance_m)?)
        } else {
            None
        };
        let planner_params = params.algorithm.has_global_planner().then(|| {
            let mut p = match params.algorithm {
                NavAlgorithm::Fusion => GridPlannerParams::improved(params.profile),
                _ => {
                    let mut p = GridPlannerParams::traditional(params.profile);
                    p.key_nodes = Some(KeyNodeRule::Plain);
                    p
                }
            };
            p.safety_distance_m = params.safety_distance_m;
            p.robot_radius_m = params.limits.radius_m;
            p
        });
        let clearance = ClearanceMap::new(map);
        let mut nav = Self {
            params,
            known: map.clone(),
            clearance,
            planner_params,
            weight_a: 0.0,
            risk: Vec::new(),
            path_cells: Vec::new(),
            waypoints: vec![start.position(), goal],
            goal_index: 1,
            corner_speed_m_s: vec![f64::INFINITY, 0.0],
            goal,
            dwa,
            adaptive,
            dynamic: Vec::new(),
            dynamic_with_turns: Vec::new(),
            patrol: PatrolTracker::new(),
            global_planning_time: Duration::ZERO,
            replans: 0,
            learned_since_plan: false,
            best_goal_distance_m: f64::INFINITY,
            last_progress_t_s: 0.0,
        };
        if nav.planner_params.is_some() {
            nav.plan_global(start.position())?;
        }
        Ok(nav)
    }

    /// (Re)plans from `from` on the known map; sets the local goals.
    fn plan_global(&mut self, from: Point2) -> Result<(), NavError> {
        let Some(params) = self.planner_params else {
            return Ok(());
        };
        let t0 = Instant::now();
        let outside = |name: &'static str, p: Point2| NavError::InvalidParameter {
            name,
            reason: format!("({}, {}) m is outside the map", p.x, p.y),
        };
        let start_cell = self
            .known
            .cell_from_world(from)
            .ok_or_else(|| outside("start", from))?;
        let goal_cell = self
            .known
            .cell_from_world(self.goal)
            .ok_or_else(|| outside("goal", self.goal))?;
        let mut planner =
            GridPlanner::with_clearance("global", &self.known, self.clearance.clone(), params)?;
        let plan = planner.plan(start_cell, goal_cell)?;
        if !plan.found() {
            return Err(NavError::NoGlobalPath {
                status: match plan.status {
                    crate::global::astar::SearchStatus::NoPath => "no path",
                    _ => "budget exhausted",
                },
            });
        }
        self.weight_a = match (self.params.algorithm, planner.safety()) {
            (NavAlgorithm::Fusion, Some(s)) => s.weight_a,
            _ => 0.0,
        };
        if self.weight_a > 0.0 {
            let check = params
                .safety_matrix
                .map_or(SafetyCheck::Clearance, |m| m.check);
            let d = planner.safety().map_or(3, |s| s.window_d);
            self.risk = risk_map(
                &self.known,
                &self.clearance,
                check,
                d,
                params.safety_distance_m,
            );
        }
        let mut waypoints = plan.waypoints.clone();
        // The exact start and goal replace their cell centres.
        if let Some(first) = waypoints.first_mut() {
            *first = from;
        }
        if let Some(last) = waypoints.last_mut() {
            *last = self.goal;
        }
        if waypoints.len() < 2 {
            waypoints.push(self.goal);
        }
        self.waypoints = waypoints;
        self.path_cells = self.leg_cells(&plan.waypoint_cells);
        self.forgive_accepted_risk();
        self.corner_speed_m_s = self.corner_speeds();
        self.goal_index = 1;
        self.learned_since_plan = false;
        self.global_planning_time += t0.elapsed();
        Ok(())
    }

    /// The current local goals (world metres), the start first.
    pub fn waypoints(&self) -> &[Point2] {
        &self.waypoints
    }

    /// Total wall-clock time spent in global planning (initial plan and replans).
    pub fn global_planning_time(&self) -> Duration {
        self.global_planning_time
    }

    /// How many times the navigator replanned.
    pub fn replans(&self) -> usize {
        self.replans
    }

    /// The parameters.
    pub fn params(&self) -> &NavigatorParams {
        &self.params
    }

    /// Every sample of the DWA's last cycle with its scores (for diagnosis and teaching).
    pub fn last_dwa_samples(&self) -> &[SampleEvaluation] {
        self.dwa.last_samples()
    }

    /// [`NavigatorParams::corner_speed_cap`]: the speed at which the robot, turning at its
    /// largest rate, can turn from the incoming leg onto the outgoing one at each waypoint while
    /// its arc cuts the corner by no more than the waypoint's clearance beyond the robot radius
    /// (at least a tenth of the safety distance). A circular arc tangent to two legs that meet at
    /// angle `Δ` passes the corner at `R (1 / cos(Δ/2) - 1)`, so `R <= e / (1 / cos(Δ/2) - 1)`
    /// and `v = ω_max R`.
    fn corner_speeds(&self) -> Vec<f64> {
        let n = self.waypoints.len();
        let radius = self.params.limits.radius_m;
        let w_max = self.params.limits.max_angular_speed_rad_s;
        let min_cut = 0.1 * self.params.safety_distance_m;
        (0..n)
            .map(|i| {
                if i + 1 == n {
                    return 0.0;
                }
                if i == 0 {
                    return f64::INFINITY;
                }
                let (a, k, b) = (
                    self.waypoints[i - 1],
                    self.waypoints[i],
                    self.waypoints[i + 1],
                );
                let (h_in, h_out) = ((k.y - a.y).atan2(k.x - a.x), (b.y - k.y).atan2(b.x - k.x));
                let turn = wrap_angle(h_out - h_in).abs();
                let excess = 1.0 / (0.5 * turn).cos() - 1.0;
                // A straight pass needs no slowing; a degenerate turn (NaN) stops.
                if excess.is_nan() {
                    return 0.0;
                }
                if excess <= 1e-9 {
                    return f64::INFINITY;
                }
                let cut = (self.clearance.point_clearance_m(k) - radius).max(min_cut);
                w_max * cut / excess
            })
            .collect()
    }

    /// The room (m) within which the robot must be able to brake to its next corner speed:
    /// the smallest, over the waypoints ahead, of the path distance to where that waypoint
    /// is passed plus the distance needed to brake from the corner speed to rest. Equal to the
    /// distance to the goal on the last leg. Passed to the DWA's stop-at-goal cap, which then
    /// keeps `v <= sqrt(2 v̇_b room)`.
    fn braking_room_m(&self, position: Point2) -> f64 {
        let decel = self.params.limits.linear_decel_m_s2;
        let pass = self.params.waypoint_radius_m;
        let mut room = position.distance(self.goal);
        if !self.params.corner_speed_cap {
            return room;
        }
        let mut along = position.distance(self.waypoints[self.goal_index]);
        // The goal itself is already in `room`; the interior waypoints ahead follow.
        for i in self.goal_index..self.waypoints.len().saturating_sub(1) {
            if along - pass > room {
                break;
            }
            let v = self.corner_speed_m_s.get(i).copied().unwrap_or(0.0);
            if v.is_finite() {
                room = room.min((along - pass).max(0.0) + v * v / (2.0 * decel));
            }
            if let Some(next) = self.waypoints.get(i + 1) {
                along += self.waypoints[i].distance(*next);
            }
        }
        room
    }

    /// True when a remaining leg of the path passes closer than the robot radius to a known
    /// obstacle (only asked once obstacles the map did not show have been learned).
    fn path_blocked(&self, from: Point2) -> bool {
        let radius = self.params.limits.radius_m;
        let mut a = from;
        for &b in &self.waypoints[self.goal_index.min(self.waypoints.len())..] {
            if self.clearance.segment_clearance_m(a, b) < radius {
                return true;
            }
            a = b;
        }
        false
    }

    fn learn(&mut self, sensed: &Sensed<'_>) {
        if sensed.new_static_cells.is_empty() {
            return;
        }
        for &c in sensed.new_static_cells {
            let _ = self.known.set(c, CellState::Occupied);
        }
        self.learned_since_plan = true;
        self.clearance = ClearanceMap::new(&self.known);
        if self.weight_a > 0.0
            && let Some(p) = self.planner_params
        {
            let check = p.safety_matrix.map_or(SafetyCheck::Clearance, |m| m.check);
            let d = crate::global::safety::derived_window_d(
                self.known.resolution_m(),
                p.safety_distance_m,
            );
            let d = p.safety_matrix.and_then(|m| m.window_d).unwrap_or(d);
            self.risk = risk_map(&self.known, &self.clearance, check, d, p.safety_distance_m);
            self.forgive_accepted_risk();
        }
    }

    /// Every cell the straight legs between consecutive waypoint cells touch (exact supercover).
    fn leg_cells(&self, waypoint_cells: &[Cell]) -> Vec<usize> {
        let mut out = Vec::new();
        for pair in waypoint_cells.windows(2) {
            supercover(pair[0], pair[1], |x, y| {
                if x >= 0 && y >= 0 {
                    let c = Cell::new(x as usize, y as usize);
                    if self.known.contains(c) {
                        out.push(self.known.index(c));
                    }
                }
                true
            });
        }
        out.sort_unstable();
        out.dedup();
        out
    }

    /// Unless the paper's literal `F` is asked for, the risk of cells the global path passes
    /// through is not charged again: the planner already weighed it against the alternatives,
    /// and charging it would make the DWA refuse to follow a path through a narrow passage.
    fn forgive_accepted_risk(&mut self) {
        if self.params.charge_accepted_risk {
            return;
        }
        for &i in &self.path_cells {
            if let Some(s) = self.risk.get_mut(i) {
                *s = 0.0;
            }
        }
    }

    fn compute(
        &mut self,
        t_s: f64,
        state: &RobotState,
        sensed: &Sensed<'_>,
    ) -> Result<ControlCommand, NavError> {
        let position = state.pose.position();
        self.learn(sensed);
        self.dynamic.clear();
        self.dynamic
            .extend(sensed.moving.iter().map(|o| DynamicObstacle {
                shape: o.shape,
                position: o.position,
                velocity_m_s: o.velocity_m_s,
                appears_at_s: 0.0,
            }));

        // Progress bookkeeping for replanning.
        let goal_distance = position.distance(self.goal);
        if goal_distance < self.best_goal_distance_m - 0.05 {
            self.best_goal_distance_m = goal_distance;
            self.last_progress_t_s = t_s;
        }
        let mut note = None;
        if let Some(after) = self.params.replan_after_s
            && self.planner_params.is_some()
            && self.learned_since_plan
            && t_s - self.last_progress_t_s >= after
            && self.path_blocked(position)
        {
            match self.plan_global(position) {
                Ok(()) => {
                    self.replans += 1;
                    note = Some(format!("replanned ({} waypoints)", self.waypoints.len()));
                }
                Err(e) => note = Some(format!("replanning failed: {e}")),
            }
            self.last_progress_t_s = t_s;
        }

        // Pass local goals within the waypoint radius (never the final goal).
        while self.goal_index + 1 < self.waypoints.len()
            && position.distance(self.waypoints[self.goal_index]) < self.params.waypoint_radius_m
        {
            self.goal_index += 1;
        }
        let local_goal = self.waypoints[self.goal_index];

        let view = ObstacleView::new(&self.known, &self.clearance, &self.dynamic)?;
        let base = self.params.dwa.weights;
        let (weights, mode) = match &self.adaptive {
            Some(a) => {
                let d = a.decide(base, position, local_goal, &view)?;
                let mode = match d.mode {
                    WeightMode::HeadingFirst => "heading-first",
                    WeightMode::ObstacleFirst => "obstacle-first",
                };
                (d.weights, mode)
            }
            None => (base, "fixed"),
        };
        let i = self.goal_index.min(self.waypoints.len() - 1);
        let leg = Leg {
            prev: self.waypoints[i.saturating_sub(1)],
            next: self.waypoints[i],
            weight_a: self.weight_a,
            known: &self.known,
            risk: &self.risk,
        };
        let global_term = |p: Point2| leg.cost(p);
        let global: Option<&dyn Fn(Point2) -> f64> = if self.planner_params.is_some() {
            Some(&global_term)
        } else {
            None
        };
        let final_distance =
            (self.params.profile == Profile::Safenav).then(|| self.braking_room_m(position));
        self.dynamic_with_turns.clear();
        self.dynamic_with_turns.extend_from_slice(&self.dynamic);
        if self.params.predict_turns {
            self.patrol.observe(sensed.moving);
            self.patrol.mirrors(
                sensed.moving,
                &self.known,
                self.params.dwa.horizon_s,
                &mut self.dynamic_with_turns,
            );
        }
        let dwa_view = ObstacleView::new(&self.known, &self.clearance, &self.dynamic_with_turns)?;
        let d = self.dwa.command(&LocalRequest {
            state: *state,
            local_goal,
            view: dwa_view,
            weights: Some(weights),
            global_cost: global,
            braking_room_m: final_distance,
            dt_s: self.dwa.params().control_period_s,
        })?;
        let (v, w, outcome) = (d.v_m_s, d.omega_rad_s, d.outcome);
        let predicted = self.dwa.predicted_trajectory().to_vec();
        if note.is_none() {
            note = match outcome {
                LocalOutcome::Selected => None,
                LocalOutcome::NoAdmissible => Some("no admissible command: stop and turn".into()),
                LocalOutcome::Evading => {
                    Some("every command meets a moving obstacle: evading (latest contact)".into())
                }
            };
        }
        Ok(ControlCommand {
            v_m_s: v,
            omega_rad_s: w,
            info: StepInfo {
                local_goal_index: Some(self.goal_index),
                weight_mode: Some(mode.into()),
                compute_time: Duration::ZERO,
                predicted,
                note,
            },
        })
    }
}

impl Controller for Navigator {
    fn control(&mut self, t_s: f64, state: &RobotState, sensed: &Sensed<'_>) -> ControlCommand {
        let t0 = Instant::now();
        let mut command = match self.compute(t_s, state, sensed) {
            Ok(c) => c,
            // Never drive on an error: stop, and say why.
            Err(e) => {
                let mut c = ControlCommand::new(0.0, 0.0);
                c.info.note = Some(format!("navigator error: {e}"));
                c
            }
        };
        command.info.compute_time = t0.elapsed();
        command
    }
}
