//! The navigator: one shell around a global planner and a local planner. It keeps the known
//! map (the map plus what the robot sensed), the route of local goals, the path term of eq 21
//! and the moving obstacles' patrol turns, and produces one velocity command per cycle.

use std::time::{Duration, Instant};

use crate::clearance::ClearanceMap;
use crate::geometry::{Point2, Pose2};
use crate::global::grid_planner::QueryBuffers;
use crate::grid::{Cell, CellState, OccupancyGrid};
use crate::local::adaptive::{AdaptiveWeights, WeightMode};
use crate::local::apf::Apf;
use crate::local::dwa::{Dwa, SampleEvaluation};
use crate::local::obstacles::{DynamicObstacle, ObstacleView};
use crate::local::patrol::PatrolTracker;
use crate::local::robot::RobotState;
use crate::local::{LocalOutcome, LocalPlanner, LocalRequest};
use crate::nav::controller::{
    BetweenCycles, ControlCommand, Controller, NavStatus, Sensed, StepInfo,
};
use crate::nav::cpu_clock;
use crate::nav::error::NavError;
use crate::nav::global_plan;
use crate::nav::inputs::{check_inputs, check_point};
use crate::nav::occupancy::OccupancyLayer;
use crate::nav::params::{GlobalChoice, LocalChoice, NavigatorParams};
use crate::nav::path_term::PathTerm;
use crate::nav::recovery::{Decision, Recoveries, Recovery, RecoveryCounts};
use crate::nav::route::{Route, corner_speeds};

mod crossing;
mod detour;
mod recovering;
mod replanning;

/// How much of the route's room the clearance margin leaves the DWA's constant-curvature arcs
/// to follow a leg whose room is exactly the margin (m).
const MARGIN_SLACK_M: f64 = 0.005;

/// The navigator (section 4): a global plan on the known map, its waypoints as successive local
/// goals, a local planner that scores eq 21's path term, obstacles sensed on the way.
///
/// Drive it with [`Navigator::step`] once per control cycle (or through [`Controller`]):
///
/// ```
/// use safenav::prelude::*;
///
/// // 4 m x 4 m of 0.2 m cells with a wall and a gap; the fusion in the safenav profile.
/// let mut map = OccupancyGrid::new(20, 20, 0.2, Point2::new(0.0, 0.0)).unwrap();
/// for y in 0..14 {
///     map.set(Cell::new(10, y), CellState::Occupied).unwrap();
/// }
/// let mut params = NavigatorParams::default();
/// params.limits.radius_m = 0.1;
/// let start = Pose2::new(0.5, 0.5, 0.0);
/// let goal = Point2::new(3.5, 0.5);
/// let mut nav = Navigator::new(&map, start, goal, params).unwrap();
///
/// // Our own 10 Hz loop with a perfect robot (the command is followed exactly) and one walker.
/// let dt = 0.1;
/// let mut state = RobotState { pose: start, v_m_s: 0.0, omega_rad_s: 0.0 };
/// let mut arrived = false;
/// for k in 0..600 {
///     let t = k as f64 * dt;
///     let walker = TrackedObstacle {
///         id: 7,
///         shape: ObstacleShape::Disc { radius_m: 0.1 },
///         position: Point2::new(3.0, 2.0 + 0.3 * (0.5 * t).sin()),
///         velocity_m_s: Point2::new(0.0, 0.15 * (0.5 * t).cos()),
///     };
///     let sensed = Sensed {
///         t_s: t,
///         new_static_cells: &[],
///         moving: &[walker],
///         clear_within_m: None,
///         free_segments: &[],
///     };
///     let command = nav.step(&state, &sensed, dt).unwrap();
///     if command.info.status == NavStatus::Arrived {
///         arrived = true;
///         break;
///     }
///     state = safenav::step(&state, command.v_m_s, command.omega_rad_s, dt);
/// }
/// assert!(arrived);
/// ```
pub struct Navigator {
    params: NavigatorParams,
    known: OccupancyGrid,
    clearance: ClearanceMap,
    route: Route,
    path_term: PathTerm,
    goal: Point2,
    local: Box<dyn LocalPlanner + Send>,
    adaptive: Option<AdaptiveWeights>,
    /// This cycle's moving obstacles, and the same plus their predicted mirror images.
    dynamic: Vec<DynamicObstacle>,
    dynamic_with_turns: Vec<DynamicObstacle>,
    patrol: PatrolTracker,
    /// Scratch: the cells of one `add_obstacle_cells` call that were not occupied yet.
    fresh: Vec<Cell>,
    /// Scratch: their centres (world metres).
    fresh_centres: Vec<Point2>,
    /// The grid planner's query buffers, kept warm across the planners of successive plans.
    plan_buffers: QueryBuffers,
    global_planning_time: Duration,
    replans: usize,
    /// Obstacles the map did not show were learned since the last global plan.
    learned_since_plan: bool,
    best_goal_distance_m: f64,
    last_progress_t_s: f64,
    /// When the last detour around a patrol was tried (s; -inf: never).
    last_detour_t_s: f64,
    /// The cruise speed of the patrol crossing under way (m/s; `None`: none).
    crossing_cruise_m_s: Option<f64>,
    /// The recovery behaviours' state (`None` without [`NavigatorParams::recovery`]).
    recoveries: Option<Recoveries>,
    /// What the sensor has seen (`None` without [`NavigatorParams::unknown_space`]).
    seen: Option<OccupancyLayer>,
    /// False after [`Navigator::update_map`] failed to plan on the new map: the old route no
    /// longer describes the world, and `step` refuses to drive on it.
    route_valid: bool,
    /// A replan a cycle asked for, to run between cycles.
    pending_replan: Option<replanning::PendingReplan>,
    /// The status and note of a replan run between cycles, for the next cycle to report.
    replan_done: Option<(NavStatus, String)>,
}

impl Navigator {
    /// A navigator on `map` from `start` to `goal`: plans globally (for the presets that do).
    ///
    /// Errors: invalid parameters, a start or goal outside the map or refused by the global
    /// planner (blocked, too close to an obstacle), no global path.
    pub fn new(
        map: &OccupancyGrid,
        start: Pose2,
        goal: Point2,
        params: NavigatorParams,
    ) -> Result<Self, NavError> {
        params.validate()?;
        let local: Box<dyn LocalPlanner + Send> = match params.local {
            LocalChoice::Dwa => Box::new(Dwa::new(params.limits, params.dwa)?),
            LocalChoice::Apf => Box::new(Apf::new(params.limits, params.apf)?),
        };
        let adaptive = if params.adaptive_weights {
            Some(AdaptiveWeights::new(params.safety_distance_m)?)
        } else {
            None
        };
        let (known, seen) = known_and_seen(map, &params);
        let mut nav = Self {
            params,
            clearance: ClearanceMap::new(&known),
            known,
            route: Route::straight(start.position(), goal),
            path_term: PathTerm::new(params.charge_accepted_risk),
            goal,
            local,
            adaptive,
            dynamic: Vec::new(),
            dynamic_with_turns: Vec::new(),
            patrol: PatrolTracker::new(),
            fresh: Vec::new(),
            fresh_centres: Vec::new(),
            plan_buffers: QueryBuffers::default(),
            global_planning_time: Duration::ZERO,
            replans: 0,
            learned_since_plan: false,
            best_goal_distance_m: f64::INFINITY,
            last_progress_t_s: 0.0,
            last_detour_t_s: f64::NEG_INFINITY,
            crossing_cruise_m_s: None,
            recoveries: params.recovery.map(Recoveries::new),
            seen,
            route_valid: true,
            pending_replan: None,
            replan_done: None,
        };
        nav.set_goal(start, goal)?;
        Ok(nav)
    }

    /// A new goal: replans from `from` (the global plan, for the presets that have one) and
    /// restarts the progress bookkeeping. The known map and the moving obstacles' tracks are
    /// kept. On an error the previous route stays in force.
    pub fn set_goal(&mut self, from: Pose2, goal: Point2) -> Result<(), NavError> {
        check_point("goal", goal)?;
        check_point("start", from.position())?;
        let previous = self.goal;
        self.goal = goal;
        self.forget_pending_replan();
        if let Err(e) = self.plan_global(from.position()) {
            self.goal = previous;
            return Err(e);
        }
        self.best_goal_distance_m = f64::INFINITY;
        self.crossing_cruise_m_s = None;
        if let Some(r) = &mut self.recoveries {
            r.reset();
        }
        Ok(())
    }

    /// Replaces the known map (e.g. a new `/map` from a mapping node) and replans from `from`.
    /// The new map may have another size, resolution or origin. On an error (no path on the new
    /// map, `from` outside it) the new map is kept and [`Navigator::step`] refuses to drive on the
    /// old route ([`NavError::NoGlobalPath`]) until [`Navigator::set_goal`] succeeds.
    pub fn update_map(&mut self, map: &OccupancyGrid, from: Pose2) -> Result<(), NavError> {
        self.forget_pending_replan();
        (self.known, self.seen) = known_and_seen(map, &self.params);
        self.clearance = ClearanceMap::new(&self.known);
        let planned = self.plan_global(from.position());
        self.route_valid = planned.is_ok();
        if let Some(r) = &mut self.recoveries {
            r.reset();
        }
        planned
    }

    /// Marks `cells` occupied in the known map (obstacles the map did not show, seen by the
    /// robot) and updates the clearance and the path term incrementally: the cost is that of the
    /// region whose clearance changes, not of the map (about 0.2-0.3 ms per cell on a 1006 x 1674
    /// building map). Cells outside the map and cells already occupied are ignored. The route is kept: it is replanned when it turns out
    /// blocked and the robot stops making progress ([`NavigatorParams::replan_after_s`]).
    pub fn add_obstacle_cells(&mut self, cells: &[Cell]) {
        if cells.is_empty() {
            return;
        }
        // Any report of cells counts as learning (the replanning rule asks for it), even when
        // they were known already.
        self.learned_since_plan = true;
        self.fresh.clear();
        for &c in cells {
            if matches!(
                self.known.state(c),
                Some(CellState::Free | CellState::Unknown)
            ) {
                let _ = self.known.set(c, CellState::Occupied);
                self.fresh.push(c);
            }
        }
        if let Some(seen) = &mut self.seen {
            seen.mark_occupied(cells);
        }
        if self.fresh.is_empty() {
            return;
        }
        self.fresh_centres.clear();
        let known = &self.known;
        self.fresh_centres
            .extend(self.fresh.iter().map(|&c| known.world_from_cell(c)));
        self.route
            .learned(&self.fresh_centres, self.known.resolution_m());
        // Exact and equal to a rebuild, at the cost of the region whose clearance changes.
        match self.clearance.add_obstacle_cells(&self.fresh) {
            Ok(changed) => {
                self.path_term
                    .update(&self.known, &self.clearance, &self.fresh, changed)
            }
            // Unreachable (every fresh cell is on the map); rebuild rather than trust it.
            Err(_) => {
                self.clearance = ClearanceMap::new(&self.known);
                self.path_term.rebuild(&self.known, &self.clearance);
            }
        }
    }

    /// (Re)plans from `from` on the known map and sets the route.
    fn plan_global(&mut self, from: Point2) -> Result<(), NavError> {
        let t0 = Instant::now();
        let planned = global_plan::plan(
            &self.params,
            &self.known,
            &self.clearance,
            self.seen.as_ref(),
            &mut self.plan_buffers,
            from,
            self.goal,
        )?;
        let Some(path) = planned else {
            self.route = Route::straight(from, self.goal);
            self.route_valid = true;
            if let Some(r) = &mut self.recoveries {
                r.route_changed();
            }
            return Ok(());
        };
        self.adopt(path);
        self.learned_since_plan = false;
        self.global_planning_time += t0.elapsed();
        Ok(())
    }

    /// Follows `path` (planned on the known map, or on a copy with more obstacles).
    fn adopt(&mut self, path: global_plan::GlobalPath) {
        self.adopt_as(path, true);
    }

    /// [`Navigator::adopt`]; `world_changed`: the route changed because the world did (not a
    /// recovery's own replan), so the recoveries measure its length afresh.
    fn adopt_as(&mut self, path: global_plan::GlobalPath, world_changed: bool) {
        self.path_term.set_plan(
            path.risk,
            &path.waypoint_cells,
            &self.known,
            &self.clearance,
        );
        let speeds = if self.params.corner_speed_cap {
            corner_speeds(
                &path.waypoints,
                &self.clearance,
                &self.params.limits,
                self.params.safety_distance_m,
            )
        } else {
            vec![f64::INFINITY; path.waypoints.len()]
        };
        self.route = Route::along(path.waypoints, speeds);
        self.route_valid = true;
        if let Some(r) = &mut self.recoveries
            && world_changed
        {
            r.route_changed();
        }
    }

    /// How far ahead (s) moving obstacles are predicted, their turns included: the DWA's horizon,
    /// plus, with passive safety, the longest stop and the time at rest it checks.
    fn prediction_reach_s(&self) -> f64 {
        let d = &self.params.dwa;
        if d.passive_safety {
            let l = &self.params.limits;
            let stop_s = l.max_speed_m_s.max(-l.min_speed_m_s) / l.linear_decel_m_s2;
            d.horizon_s
                .max(d.control_period_s + stop_s + d.rest_horizon_s)
        } else {
            d.horizon_s
        }
    }

    /// The current local goals (world metres), the start first, the goal last.
    pub fn waypoints(&self) -> &[Point2] {
        self.route.waypoints()
    }

    /// The goal (world metres).
    pub fn goal(&self) -> Point2 {
        self.goal
    }

    /// Total wall-clock time spent in global planning (initial plan and replans).
    pub fn global_planning_time(&self) -> Duration {
        self.global_planning_time
    }

    /// How many times the navigator replanned (a new goal does not count).
    pub fn replans(&self) -> usize {
        self.replans
    }

    /// How many times each recovery behaviour ran (all zero without
    /// [`NavigatorParams::recovery`]).
    pub fn recovery_counts(&self) -> RecoveryCounts {
        self.recoveries
            .as_ref()
            .map_or_else(RecoveryCounts::default, Recoveries::counts)
    }

    /// The parameters.
    pub fn params(&self) -> &NavigatorParams {
        &self.params
    }

    /// What the navigator knows of the static world: the map plus every obstacle cell learned.
    pub fn known_map(&self) -> &OccupancyGrid {
        &self.known
    }

    /// The exact clearance of the known map.
    pub fn clearance(&self) -> &ClearanceMap {
        &self.clearance
    }

    /// Every sample of the local planner's last cycle with its scores (the DWA's; empty for
    /// planners that do not sample).
    pub fn last_samples(&self) -> &[SampleEvaluation] {
        self.local.last_samples()
    }

    /// One control cycle: the command to hold for the next `dt_s` seconds, from the robot's
    /// `state` and what it `sensed`. The command's changes from `state`'s velocities respect the
    /// acceleration limits over `dt_s`. At the goal (within
    /// [`NavigatorParams::goal_tolerance_m`]) the status is [`NavStatus::Arrived`] and the
    /// command brakes to rest within the limits.
    ///
    /// Errors (typed, the robot must stop): a non-finite state, time, `dt_s` or tracked
    /// obstacle; a pose outside the map or inside a known obstacle; a local planner refusal;
    /// no route after a failed [`Navigator::update_map`].
    pub fn step(
        &mut self,
        state: &RobotState,
        sensed: &Sensed<'_>,
        dt_s: f64,
    ) -> Result<ControlCommand, NavError> {
        check_inputs(state, sensed, dt_s)?;
        // The host did not run the last cycle's replan between cycles: run it before driving.
        self.between_cycles();
        if !self.route_valid {
            return Err(NavError::NoGlobalPath {
                status: "no path on the updated map",
            });
        }
        let position = state.pose.position();
        let Some(cell) = self.known.cell_from_world(position) else {
            return Err(NavError::OutsideMap {
                what: "pose",
                at: position,
            });
        };
        self.add_obstacle_cells(sensed.new_static_cells);
        if let Some(seen) = &mut self.seen {
            if let Some(range_m) = sensed.clear_within_m {
                seen.clear_disc(position, range_m);
            }
            for &(a, b) in sensed.free_segments {
                seen.clear_segment(a, b);
            }
        }
        if self.known.state(cell) == Some(CellState::Occupied) {
            return Err(NavError::InsideObstacle {
                what: "pose",
                at: position,
            });
        }
        self.dynamic.clear();
        self.dynamic
            .extend(sensed.moving.iter().map(|o| DynamicObstacle {
                shape: o.shape,
                position: o.position,
                velocity_m_s: o.velocity_m_s,
                // A tracked obstacle is there now (predicted futures appear later).
                appears_at_s: 0.0,
                vanishes_at_s: f64::INFINITY,
                hypothetical: false,
            }));

        let goal_distance = position.distance(self.goal);
        if goal_distance <= self.params.goal_tolerance_m {
            return Ok(self.arrived(state, dt_s));
        }
        let (mut status, mut note) = self.replan_if_blocked(sensed.t_s, position, goal_distance);
        if status == NavStatus::Driving
            && let Some(n) = self.detour_if_waiting(sensed, position, goal_distance)
        {
            status = NavStatus::Replanned;
            note = Some(n);
        }
        self.route.advance(position, self.params.waypoint_radius_m);
        let mut recovery = None;
        match self.recovery_decision(state, sensed, dt_s, position) {
            Decision::Drive => {}
            Decision::Command {
                recovery,
                started,
                v_m_s,
                omega_rad_s,
            } => return Ok(self.recovery_command(recovery, started, v_m_s, omega_rad_s)),
            Decision::Replan => {
                recovery = Some(Recovery::Replan);
                status = NavStatus::Replanned;
                let (planned, n) = self.recovery_replan(position);
                if !planned && self.recoveries.as_mut().is_some_and(|r| r.replan_failed()) {
                    let mut c = self.give_up(state, dt_s);
                    c.info.recovery = recovery;
                    c.info.note = Some(format!("{n}; stuck: every recovery behaviour tried"));
                    return Ok(c);
                }
                note = Some(n);
                self.route.advance(position, self.params.waypoint_radius_m);
            }
            Decision::GiveUp => return Ok(self.give_up(state, dt_s)),
        }
        let has_global = !matches!(self.params.global, GlobalChoice::None);
        // Head for a point on the leg rather than its end (see the switch's documentation).
        let local_goal = match self.params.lookahead_turn_radii {
            Some(k) if has_global => {
                let l = &self.params.limits;
                self.route
                    .carrot(position, k * l.max_speed_m_s / l.max_angular_speed_rad_s)
            }
            _ => self.route.local_goal(),
        };

        let view = ObstacleView::new(&self.known, &self.clearance, &self.dynamic)?;
        let base = self.params.dwa.weights;
        let (weights, mode, conditions) = match (&self.adaptive, self.params.local) {
            (Some(a), _) => {
                let d = a.decide(base, position, local_goal, &view)?;
                let mode = match d.mode {
                    WeightMode::HeadingFirst => "heading-first",
                    WeightMode::ObstacleFirst => "obstacle-first",
                };
                (d.weights, mode, Some(d.conditions))
            }
            (None, LocalChoice::Apf) => (base, "apf", None),
            (None, LocalChoice::Dwa) => (base, "fixed", None),
        };
        let (prev, next) = self.route.leg();
        let known = &self.known;
        let path_term = &self.path_term;
        let global_term = |p: Point2| path_term.cost(known, prev, next, p);
        let braking_room_m = self.route.braking_room_m(
            position,
            self.params.limits.linear_decel_m_s2,
            self.params.waypoint_radius_m,
        );
        // Keep the margin only as far as the route has room for it (less the 5 mm the DWA's
        // arcs need to follow a leg that has exactly the margin's room).
        let room_m = self
            .route
            .room_m(&self.clearance, self.params.limits.radius_m);
        let margin_m = self
            .params
            .limits
            .clearance_margin_m
            .min((room_m - MARGIN_SLACK_M).max(0.0));
        self.dynamic_with_turns.clear();
        self.dynamic_with_turns.extend_from_slice(&self.dynamic);
        if self.params.predict_turns {
            self.patrol.observe(sensed.moving, sensed.t_s);
            self.patrol.mirrors(
                sensed.moving,
                known,
                self.prediction_reach_s(),
                &mut self.dynamic_with_turns,
            );
        }
        let request = LocalRequest {
            state: *state,
            local_goal,
            view: ObstacleView::new(known, &self.clearance, &self.dynamic_with_turns)?,
            weights: Some(weights),
            global_cost: if has_global { Some(&global_term) } else { None },
            braking_room_m: Some(braking_room_m),
            dt_s,
            clearance_margin_m: Some(margin_m),
        };
        let mut command = self.local.command(&request)?;
        if let Some((v, w, started)) =
            self.crossing_command(state, sensed, dt_s, command.v_m_s, margin_m)
        {
            (command.v_m_s, command.omega_rad_s) = (v, w);
            command.outcome = LocalOutcome::Selected;
            if started {
                note.get_or_insert_with(|| {
                    format!(
                        "crossing a patrol's line at up to {:.2} m/s",
                        self.crossing_cruise_m_s.unwrap_or(v)
                    )
                });
            }
        }
        match command.outcome {
            LocalOutcome::Selected => {}
            LocalOutcome::NoAdmissible => {
                status = NavStatus::NoAdmissibleCommand;
                note.get_or_insert_with(|| "no admissible command: stop and turn".into());
            }
            LocalOutcome::Evading => {
                status = NavStatus::Evading;
                note.get_or_insert_with(|| {
                    "every command meets a moving obstacle: evading (latest contact)".into()
                });
            }
        }
        Ok(ControlCommand {
            v_m_s: command.v_m_s,
            omega_rad_s: command.omega_rad_s,
            info: StepInfo {
                status,
                local_goal_index: Some(self.route.goal_index()),
                local_goal: Some(local_goal),
                weight_mode: Some(mode.into()),
                weights: (self.params.local == LocalChoice::Dwa).then_some(weights),
                adaptive_conditions: conditions,
                replans: self.replans,
                compute_time: Duration::ZERO,
                compute_cpu_time: None,
                predicted: self.local.predicted_trajectory().to_vec(),
                note,
                recovery,
            },
        })
    }

    /// At the goal: brake toward rest as fast as the limits allow over `dt_s` (a robot that
    /// arrives moving is not stopped dead in one cycle).
    fn arrived(&self, state: &RobotState, dt_s: f64) -> ControlCommand {
        let l = &self.params.limits;
        let toward_zero = |x: f64, step: f64| x.signum() * (x.abs() - step).max(0.0);
        let mut c = ControlCommand::new(
            toward_zero(state.v_m_s, l.linear_decel_m_s2 * dt_s),
            toward_zero(state.omega_rad_s, l.angular_accel_rad_s2 * dt_s),
        );
        c.info.status = NavStatus::Arrived;
        c.info.local_goal_index = Some(self.route.goal_index());
        c.info.local_goal = Some(self.goal);
        c.info.replans = self.replans;
        c
    }
}

/// The known map a navigator plans and drives on, and what it has seen, from the `map` handed
/// to it: with [`NavigatorParams::unknown_space`] the map's unknown cells are planned through as
/// free (and costed, the layer says which); without, the map is taken as it is.
fn known_and_seen(
    map: &OccupancyGrid,
    params: &NavigatorParams,
) -> (OccupancyGrid, Option<OccupancyLayer>) {
    match &params.unknown_space {
        Some(space) => {
            let seen = OccupancyLayer::new(map, space);
            let known = if map.count(CellState::Unknown) > 0 {
                map.with_unknown_as(CellState::Free)
            } else {
                map.clone()
            };
            (known, Some(seen))
        }
        None => (map.clone(), None),
    }
}

/// The cell of `p` clamped into the grid (`None` for a non-finite point).
fn clamped_cell(grid: &OccupancyGrid, p: Point2) -> Option<Cell> {
    let o = grid.origin();
    let e = 1e-9 * grid.resolution_m();
    grid.cell_from_world(Point2::new(
        p.x.clamp(o.x, o.x + grid.width_m() - e),
        p.y.clamp(o.y, o.y + grid.height_m() - e),
    ))
}

impl Controller for Navigator {
    fn control(&mut self, state: &RobotState, sensed: &Sensed<'_>, dt_s: f64) -> ControlCommand {
        // The CPU interval nested inside the wall-clock one: never the longer of the two.
        let t0 = Instant::now();
        let cpu0 = cpu_clock::thread_cpu_time();
        let mut command = match self.step(state, sensed, dt_s) {
            Ok(c) => c,
            // Never drive on an error: stop, and say why.
            Err(e) => {
                let mut c = ControlCommand::new(0.0, 0.0);
                c.info.status = NavStatus::Stopped;
                c.info.replans = self.replans;
                c.info.note = Some(format!("navigator error: {e}"));
                c
            }
        };
        command.info.compute_cpu_time = cpu_clock::cpu_elapsed(cpu0, cpu_clock::thread_cpu_time());
        command.info.compute_time = t0.elapsed();
        command
    }

    fn between_cycles(&mut self) -> Option<BetweenCycles> {
        Navigator::between_cycles(self)
    }

    fn gives_up_when_stuck(&self) -> bool {
        self.params.recovery.is_some()
    }
}
