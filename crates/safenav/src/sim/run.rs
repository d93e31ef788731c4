//! The simulation loop.

use std::borrow::Cow;

use crate::geometry::{Point2, Pose2, wrap_angle};
use crate::grid::{Cell, OccupancyGrid};
use crate::local::robot::RobotState;
use crate::nav::{Controller, NavStatus, Recovery, RecoveryCounts, Sensed};
use crate::sim::collision::{
    centre_crosses_wall, goal_crossing, moving_sweep, nearest_moving_at, nearest_static,
    static_sweep,
};
use crate::sim::config::SimConfig;
use crate::sim::contact::{self, CollisionReport};
use crate::sim::error::{SimError, invalid};
use crate::sim::outcome::{CollisionWith, SimOutcome};
use crate::sim::result::{
    ComputeStats, ControlNote, MAX_NOTES, MAX_VIOLATIONS, PredictedTrajectory, SimResult, TraceRow,
};
use crate::sim::sensing::Sensor;
use crate::sim::world::World;

/// Runs `controller` in `world` from `start` to `goal`.
///
/// `map` is what the robot was given (the planner's map); it must have the true grid's size,
/// resolution and origin. The robot knows `map` plus what its sensor has seen (see
/// [`Sensor`]).
///
/// Each step `k` (time `t = k dt`, computed from the step count, so there is no drift):
/// 1. sense the static world at the current pose (newly seen cells are queued for the
///    controller);
/// 2. at every control period, call the controller with the robot state, the queued cells and a
///    snapshot of the moving obstacles in range; sanitise its command (a non-finite component
///    becomes 0, |v| and |ω| are clamped to `max_speed_m_s`, `max_omega_rad_s`; both recorded as
///    invariant violations) and hold it until the next call;
/// 3. record a trace row;
/// 4. integrate the unicycle as eq 8 is read (heading at the start of the step):
///    `x += v dt cos θ`, `y += v dt sin θ`, `θ += ω dt` — the unicycle follows the command
///    instantly; acceleration limits are the controller's business;
/// 5. check the swept step against the true grid and the moving obstacles (exact, see the
///    collision module), and whether the centre entered the goal circle during the step;
///    the earliest event ends the run at its exact time (a collision wins a tie with arrival);
/// 6. otherwise end with `Stuck` (the robot has stayed within `stuck_progress_m` of the point
///    where it last made progress for `stuck_after_s`, three times that for a controller that
///    [gives up by itself](Controller::gives_up_when_stuck), which ends the run `Stuck` when it
///    reports [`NavStatus::Stuck`]) or `Timeout` (`max_time_s` reached).
///    Progress is measured by motion, not by the distance to the goal: a safe global path may
///    lead away from the goal for a while, and that is not being stuck.
///
/// At t = 0 a start pose overlapping an obstacle is a collision and one within the goal
/// tolerance is an arrival. Deterministic: the controller's reported compute time is recorded
/// and never read; no clock is read here.
///
/// Errors: an invalid `config`, a non-finite `start` or `goal`, a `map` that does not match the
/// true grid. Cost per step: O(obstacles + cells near the step), plus the controller.
///
/// ```
/// use safenav::{
///     Cell, CollisionWith, ControlCommand, Controller, OccupancyGrid, Point2, Pose2, RobotState,
///     Sensed, SimConfig, SimOutcome, World, simulate, with_unmapped_obstacles,
/// };
///
/// /// Drives straight ahead at 0.5 m/s.
/// struct Straight;
/// impl Controller for Straight {
///     fn control(&mut self, _: &RobotState, _: &Sensed<'_>, _dt_s: f64) -> ControlCommand {
///         ControlCommand::new(0.5, 0.0)
///     }
/// }
///
/// // A 4 m x 4 m map; the truth has a wall the map does not show, at x in [3.0, 3.2].
/// let map = OccupancyGrid::new(20, 20, 0.2, Point2::new(0.0, 0.0)).unwrap();
/// let wall: Vec<Cell> = (0..20).map(|y| Cell::new(15, y)).collect();
/// let world = World::new(with_unmapped_obstacles(&map, &wall).unwrap(), vec![]).unwrap();
/// let config = SimConfig { robot_radius_m: 0.1, ..SimConfig::default() };
/// let result = simulate(
///     &world, &map, Pose2::new(1.0, 2.1, 0.0), Point2::new(3.6, 2.1), &config, &mut Straight,
/// )
/// .unwrap();
/// // The disc touches the wall when its centre reaches x = 2.9: after 1.9 m, at t = 3.8 s.
/// match result.outcome {
///     SimOutcome::Collision { t_s, with } => {
///         assert!((t_s - 3.8).abs() < 1e-6);
///         assert_eq!(with, CollisionWith::Static { cell: Cell::new(15, 10) });
///     }
///     other => panic!("{other:?}"),
/// }
/// // On the way, the whole hidden wall came within the 2 m sensor range.
/// assert_eq!(result.discovered_cells.len(), 20);
/// ```
pub fn simulate<C: Controller + ?Sized>(
    world: &World,
    map: &OccupancyGrid,
    start: Pose2,
    goal: Point2,
    config: &SimConfig,
    controller: &mut C,
) -> Result<SimResult, SimError> {
    let plan = config.step_plan()?;
    if !(start.x.is_finite() && start.y.is_finite() && start.yaw.is_finite()) {
        return Err(invalid("start", format!("must be finite, got {start:?}")));
    }
    if !goal.is_finite() {
        return Err(invalid("goal", format!("must be finite, got {goal:?}")));
    }
    let mut sensor = Sensor::new(map, world.truth(), config.sensor_range_m)?;
    let mut rec = Recorder::new(config.max_recorded_predicted_poses);
    let dt = config.dt_s;
    let radius = config.robot_radius_m;
    let tol = config.goal_tolerance_m;
    let truth_clearance = world.truth_clearance();

    let mut pose = Pose2::new(start.x, start.y, wrap_angle(start.yaw));
    let (mut v, mut w) = (0.0_f64, 0.0_f64);
    let mut pending_cells: Vec<Cell> = Vec::new();
    let mut path_length_m = 0.0;
    let mut min_static = truth_clearance.point_clearance_m(pose.position());
    let mut min_dynamic = nearest_moving_at(world, pose.position(), 0.0).map(|(d, _)| d);

    // The start itself.
    let p0 = pose.position();
    let start_outcome = if min_static < radius {
        Some(SimOutcome::Collision {
            t_s: 0.0,
            with: nearest_static(world.truth(), p0, p0, radius),
        })
    } else if let Some((d, index)) = nearest_moving_at(world, p0, 0.0)
        && d < radius
    {
        Some(SimOutcome::Collision {
            t_s: 0.0,
            with: CollisionWith::Moving { index },
        })
    } else if p0.distance(goal) <= tol {
        Some(SimOutcome::Reached { t_s: 0.0 })
    } else {
        None
    };
    if let Some(outcome) = start_outcome {
        sensor.sense_static(p0, &mut pending_cells);
        rec.row(world, 0.0, pose, v, w);
        if let SimOutcome::Collision { with, .. } = outcome {
            // At rest at t = 0: whatever overlaps the start was there first.
            rec.collision = Some(contact::report(
                world,
                with,
                0.0,
                p0,
                Point2::new(0.0, 0.0),
                radius,
            ));
        }
        return Ok(rec.finish(
            outcome,
            path_length_m,
            min_static,
            min_dynamic,
            radius,
            sensor.seen_cells(),
        ));
    }

    let mut progress_anchor = p0;
    let mut last_progress_step = 0usize;
    // A controller that gives up by itself gets the no-motion rule as a safety net only.
    let stuck_factor = if controller.gives_up_when_stuck() {
        3
    } else {
        1
    };
    let mut control_index = 0usize;
    let mut outcome = SimOutcome::Timeout {
        t_s: plan.max_steps as f64 * dt,
    };

    for k in 0..plan.max_steps {
        let t0 = k as f64 * dt;
        let t1 = (k + 1) as f64 * dt;
        let a = pose.position();
        sensor.sense_static(a, &mut pending_cells);

        if k % plan.control_every == 0 {
            rec.near_miss_check(world, a, t0, radius, config.clearance_margin_m);
            let moving = sensor.sense_moving(world, a, t0);
            let sensed = Sensed {
                t_s: t0,
                new_static_cells: &pending_cells,
                moving: &moving,
                // The sensor sees its disc whole (no occlusion).
                clear_within_m: Some(config.sensor_range_m),
                free_segments: &[],
            };
            let state = RobotState {
                pose,
                v_m_s: v,
                omega_rad_s: w,
            };
            let cmd = controller.control(&state, &sensed, config.control_period_s);
            pending_cells.clear();
            if cmd.info.status == NavStatus::Stuck {
                // The controller gave up (every recovery tried): the run ends here, at rest.
                rec.gave_up = true;
                rec.control_info(control_index, t0, cmd.info);
                (v, w) = (0.0, 0.0);
                // The last row (at t0, at rest) is written after the loop.
                outcome = SimOutcome::Stuck { t_s: t0 };
                break;
            }
            v = rec.sanitise(t0, "v_m_s", cmd.v_m_s, config.max_speed_m_s);
            w = rec.sanitise(t0, "omega_rad_s", cmd.omega_rad_s, config.max_omega_rad_s);
            // A controller running a recovery behaviour is not stuck: it says when it gives up.
            if cmd.info.recovery.is_some() {
                last_progress_step = k;
                progress_anchor = a;
            }
            rec.control_info(control_index, t0, cmd.info);
            // The command is on its way: the work the cycle left for before the next one.
            rec.between_cycles(controller.between_cycles());
            control_index += 1;
        }
        rec.row(world, t0, pose, v, w);

        // Integrate (eq 8, heading at the start of the step).
        let b = Point2::new(a.x + v * dt * pose.yaw.cos(), a.y + v * dt * pose.yaw.sin());
        let yaw_end = wrap_angle(pose.yaw + w * dt);
        if !(b.is_finite() && yaw_end.is_finite()) {
            rec.violation(format!(
                "t = {t0:.3} s: the pose became non-finite ({b:?}, yaw {yaw_end})"
            ));
            outcome = SimOutcome::Aborted { t_s: t0 };
            break;
        }

        let st = static_sweep(world, a, b, radius);
        let mv = moving_sweep(world, a, b, t0, t1, radius);
        let arrival = goal_crossing(a, b, goal, tol);

        // The earliest event in the step; collisions first on ties.
        let mut event: Option<(f64, SimOutcome)> = None;
        let mut consider = |s: f64, make: &dyn Fn(f64) -> SimOutcome| {
            if event.as_ref().is_none_or(|(es, _)| s < *es) {
                event = Some((s, make(t0 + s * dt)));
            }
        };
        if let Some((s, with)) = st.contact {
            consider(s, &|t_s| SimOutcome::Collision { t_s, with });
        }
        if let Some((s, index)) = mv.contact {
            consider(s, &|t_s| SimOutcome::Collision {
                t_s,
                with: CollisionWith::Moving { index },
            });
        }
        if let Some(s) = arrival {
            consider(s, &|t_s| SimOutcome::Reached { t_s });
        }

        if let Some((s, ev)) = event {
            // Truncate the step at the event.
            let end = Point2::new(a.x + (b.x - a.x) * s, a.y + (b.y - a.y) * s);
            let t_end = ev.t_s();
            path_length_m += a.distance(end);
            min_static = min_static.min(truth_clearance.segment_clearance_m(a, end));
            let mv_part = moving_sweep(world, a, end, t0, t_end, radius);
            min_dynamic = min_opt(min_dynamic, mv_part.min_distance_m);
            let yaw0 = pose.yaw;
            let yaw = wrap_angle(pose.yaw + w * dt * s);
            pose = Pose2::new(end.x, end.y, yaw);
            rec.row(world, t_end, pose, v, w);
            if let SimOutcome::Collision { t_s, with } = ev {
                // The velocity held during the step, along the heading at its start (eq 8).
                let velocity = Point2::new(v * yaw0.cos(), v * yaw0.sin());
                rec.collision = Some(contact::report(world, with, t_s, end, velocity, radius));
            }
            outcome = ev;
            return Ok(rec.finish(
                outcome,
                path_length_m,
                min_static,
                min_dynamic,
                radius,
                sensor.seen_cells(),
            ));
        }

        // A free step.
        if centre_crosses_wall(world.truth(), a, b) {
            rec.violation(format!(
                "t = {t0:.3} s: the centre moved through a blocked cell or off the map from \
                 {a:?} to {b:?} without a collision being detected"
            ));
        }
        path_length_m += a.distance(b);
        min_static = min_static.min(st.clearance_m);
        min_dynamic = min_opt(min_dynamic, mv.min_distance_m);
        pose = Pose2::new(b.x, b.y, yaw_end);

        let steps_done = k + 1;
        if b.distance(progress_anchor) > config.stuck_progress_m {
            progress_anchor = b;
            last_progress_step = steps_done;
        }
        if let Some(stuck_steps) = plan.stuck_steps
            && steps_done - last_progress_step >= stuck_steps.saturating_mul(stuck_factor)
        {
            outcome = SimOutcome::Stuck { t_s: t1 };
            break;
        }
        if steps_done == plan.max_steps {
            outcome = SimOutcome::Timeout { t_s: t1 };
        }
    }
    rec.row(world, outcome.t_s(), pose, v, w);
    Ok(rec.finish(
        outcome,
        path_length_m,
        min_static,
        min_dynamic,
        radius,
        sensor.seen_cells(),
    ))
}

fn min_opt(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(x), Some(y)) => Some(x.min(y)),
        (x, None) => x,
        (None, y) => y,
    }
}

/// Accumulates everything the run records.
struct Recorder {
    trace: Vec<TraceRow>,
    obstacle_positions: Vec<Vec<Point2>>,
    predicted: Vec<PredictedTrajectory>,
    predicted_stride: usize,
    predicted_poses: usize,
    predicted_budget: usize,
    notes: Vec<ControlNote>,
    compute_times: Vec<std::time::Duration>,
    /// The reported CPU times; `None` once a call reported none.
    compute_cpu_times: Option<Vec<std::time::Duration>>,
    /// The CPU time of the work after each control call (zero for none).
    between_cycles_cpu_times: Vec<std::time::Duration>,
    between_cycles_work: usize,
    violations: Vec<String>,
    violation_count: usize,
    local_goal_index: Option<usize>,
    weight_mode: Option<Cow<'static, str>>,
    collision: Option<CollisionReport>,
    near_misses: usize,
    near_misses_static: usize,
    near_misses_dynamic: usize,
    recovery: Option<Recovery>,
    recoveries: RecoveryCounts,
    gave_up: bool,
}

impl Recorder {
    fn new(predicted_budget: usize) -> Self {
        Self {
            trace: Vec::new(),
            obstacle_positions: Vec::new(),
            predicted: Vec::new(),
            predicted_stride: 1,
            predicted_poses: 0,
            predicted_budget,
            notes: Vec::new(),
            compute_times: Vec::new(),
            compute_cpu_times: Some(Vec::new()),
            between_cycles_cpu_times: Vec::new(),
            between_cycles_work: 0,
            violations: Vec::new(),
            violation_count: 0,
            local_goal_index: None,
            weight_mode: None,
            collision: None,
            near_misses: 0,
            near_misses_static: 0,
            near_misses_dynamic: 0,
            recovery: None,
            recoveries: RecoveryCounts::default(),
            gave_up: false,
        }
    }

    /// Counts a near miss when the footprint at `p` (time `t_s`) is closer than `margin_m` to
    /// a static or a moving obstacle. Called at the start of every control cycle.
    fn near_miss_check(&mut self, world: &World, p: Point2, t_s: f64, radius: f64, margin_m: f64) {
        let static_gap = world.truth_clearance().point_clearance_m(p) - radius;
        let dynamic_gap = nearest_moving_at(world, p, t_s).map(|(d, _)| d - radius);
        let near_static = static_gap < margin_m;
        let near_dynamic = dynamic_gap.is_some_and(|g| g < margin_m);
        self.near_misses_static += usize::from(near_static);
        self.near_misses_dynamic += usize::from(near_dynamic);
        self.near_misses += usize::from(near_static || near_dynamic);
    }

    fn violation(&mut self, message: String) {
        self.violation_count += 1;
        if self.violations.len() < MAX_VIOLATIONS {
            self.violations.push(message);
        }
    }

    /// A finite command component within `[-max, max]`; anything else is recorded.
    fn sanitise(&mut self, t_s: f64, name: &str, value: f64, max: f64) -> f64 {
        if !value.is_finite() {
            self.violation(format!(
                "t = {t_s:.3} s: commanded {name} = {value} is not finite; replaced by 0"
            ));
            return 0.0;
        }
        // A relative slack of 1e-9 forgives sampling grids that land a rounding error past the
        // limit (100 x 0.01 m/s); the value is clamped either way.
        if value.abs() > max * (1.0 + 1e-9) {
            self.violation(format!(
                "t = {t_s:.3} s: commanded {name} = {value} exceeds the limit {max}; clamped"
            ));
        }
        value.clamp(-max, max)
    }

    fn control_info(&mut self, control_index: usize, t_s: f64, info: crate::nav::StepInfo) {
        self.local_goal_index = info.local_goal_index;
        if let Some(r) = info.recovery
            && self.recovery != Some(r)
        {
            self.recoveries.add(r);
        }
        self.recovery = info.recovery;
        self.weight_mode = info.weight_mode;
        self.compute_times.push(info.compute_time);
        self.compute_cpu_times = match (self.compute_cpu_times.take(), info.compute_cpu_time) {
            (Some(mut all), Some(t)) => {
                all.push(t);
                Some(all)
            }
            _ => None,
        };
        if let Some(note) = info.note
            && self.notes.len() < MAX_NOTES
        {
            self.notes.push(ControlNote { t_s, note });
        }
        self.record_predicted(control_index, t_s, info.predicted);
    }

    /// The work a controller did after a control call (`None`: nothing): its CPU time (the
    /// wall-clock time where there is no CPU clock). Its note is the next call's to give (a
    /// replan is reported by the cycle that drives on it).
    fn between_cycles(&mut self, work: Option<crate::nav::BetweenCycles>) {
        let t = work.map_or(std::time::Duration::ZERO, |w| {
            self.between_cycles_work += 1;
            w.compute_cpu_time.unwrap_or(w.compute_time)
        });
        self.between_cycles_cpu_times.push(t);
    }

    /// Keeps every `stride`-th control call's trajectory; past the budget, drops every other one
    /// and doubles the stride.
    fn record_predicted(&mut self, control_index: usize, t_s: f64, poses: Vec<Pose2>) {
        if poses.is_empty()
            || self.predicted_budget == 0
            || !control_index.is_multiple_of(self.predicted_stride)
        {
            return;
        }
        self.predicted_poses += poses.len();
        self.predicted.push(PredictedTrajectory {
            control_index,
            t_s,
            poses,
        });
        while self.predicted_poses > self.predicted_budget {
            if self.predicted.len() <= 1 {
                self.predicted.clear();
                self.predicted_poses = 0;
                break;
            }
            self.predicted_stride = self.predicted_stride.saturating_mul(2);
            let stride = self.predicted_stride;
            self.predicted
                .retain(|p| p.control_index.is_multiple_of(stride));
            self.predicted_poses = self.predicted.iter().map(|p| p.poses.len()).sum();
        }
    }

    fn row(&mut self, world: &World, t_s: f64, pose: Pose2, v: f64, w: f64) {
        let p = pose.position();
        self.trace.push(TraceRow {
            t_s,
            pose,
            v_m_s: v,
            omega_rad_s: w,
            local_goal_index: self.local_goal_index,
            clearance_m: world.truth_clearance().point_clearance_m(p),
            min_dynamic_distance_m: nearest_moving_at(world, p, t_s).map(|(d, _)| d),
            weight_mode: self.weight_mode.clone(),
            recovery: self.recovery,
        });
        self.obstacle_positions
            .push(world.obstacle_positions_at(t_s));
    }

    fn finish(
        self,
        outcome: SimOutcome,
        path_length_m: f64,
        min_static_clearance_m: f64,
        min_dynamic_distance_m: Option<f64>,
        radius: f64,
        discovered: &[Cell],
    ) -> SimResult {
        SimResult {
            outcome,
            compute: ComputeStats::of(&self.compute_times),
            compute_cpu: self
                .compute_cpu_times
                .as_ref()
                .filter(|t| !t.is_empty())
                .map(|t| ComputeStats::of(t)),
            compute_cpu_times: self.compute_cpu_times.unwrap_or_default(),
            between_cycles_work: self.between_cycles_work,
            between_cycles_cpu_times: self.between_cycles_cpu_times,
            trace: self.trace,
            obstacle_positions: self.obstacle_positions,
            predicted: self.predicted,
            predicted_stride: self.predicted_stride,
            notes: self.notes,
            path_length_m,
            min_static_clearance_m,
            min_dynamic_distance_m,
            min_wall_gap_m: (min_static_clearance_m - radius).max(0.0),
            min_dynamic_gap_m: min_dynamic_distance_m.map(|d| (d - radius).max(0.0)),
            collision: self.collision,
            near_misses: self.near_misses,
            near_misses_static: self.near_misses_static,
            near_misses_dynamic: self.near_misses_dynamic,
            recoveries: self.recoveries,
            gave_up: self.gave_up,
            travel_time_s: outcome.t_s(),
            discovered_cells: discovered.to_vec(),
            compute_times: self.compute_times,
            invariant_violations: self.violations,
            invariant_violation_count: self.violation_count,
        }
    }
}
