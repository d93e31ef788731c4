//! The recording controller: wraps a [`Navigator`] as a [`Controller`], passes every cycle
//! through unchanged and writes what the navigator saw and decided to a [`Recording`]. The
//! simulator drives it exactly as it drives the navigator, so recording changes no result.

use std::collections::HashSet;

use foxglove::messages::log::Level;
use foxglove::messages::{ArrowPrimitive, SceneUpdate, TextPrimitive};
use safenav::{
    BetweenCycles, Cell, CellState, ControlCommand, Controller, NavStatus, Navigator,
    OccupancyGrid, Point2, Pose2, RobotState, SampleEvaluation, Sensed, SimResult,
};

use super::convert::{
    BASE_FRAME, disc, entity, line_strip, marker, polyline_poses, poses_in_map, position, rgba,
    score_colour, shape_at, square,
};
use super::cycle::CycleRecord;
use super::live::Pacer;
use super::session::{Recording, log_time_ns};

/// Drawn heights (m): obstacles stand a little taller than the robot so both show.
const ROBOT_HEIGHT_M: f64 = 0.05;
const OBSTACLE_HEIGHT_M: f64 = 0.08;
/// At most this many segments per drawn sample trajectory (the samples channel is the largest).
const SAMPLE_SEGMENTS: usize = 10;
/// Constant-velocity predictions of a moving obstacle drawn over the DWA horizon.
const PREDICTION_GHOSTS: usize = 3;

/// Wraps `nav` and records every control cycle to `rec`.
pub struct Recorder<'a> {
    nav: &'a mut Navigator,
    rec: &'a Recording,
    /// The map the run started with: sensed cells it lacked are drawn on `/map/sensed`.
    map: &'a OccupancyGrid,
    pacer: Option<Pacer>,
    cycle: u64,
    last_waypoints: Vec<Point2>,
    last_goal_index: Option<usize>,
    last_status: Option<NavStatus>,
    sensed_cells: Vec<Cell>,
    sensed_set: HashSet<Cell>,
}

impl<'a> Recorder<'a> {
    /// Records the static layers (map, clearance, global path) at t = 0 and returns the
    /// controller to hand to the simulator. `pacer` paces the run for a live view.
    pub fn new(
        nav: &'a mut Navigator,
        rec: &'a Recording,
        map: &'a OccupancyGrid,
        pacer: Option<Pacer>,
    ) -> Self {
        let ns = log_time_ns(0.0);
        rec.ch
            .map
            .log_with_time(&super::convert::occupancy_grid(ns, map), ns);
        rec.ch.clearance.log_with_time(
            &super::convert::clearance_grid(ns, map, nav.clearance(), 1.0),
            ns,
        );
        let mut me = Self {
            nav,
            rec,
            map,
            pacer,
            cycle: 0,
            last_waypoints: Vec::new(),
            last_goal_index: None,
            last_status: None,
            sensed_cells: Vec::new(),
            sensed_set: HashSet::new(),
        };
        me.log_global_path(0.0);
        let n = me.nav.waypoints().len();
        rec.log(
            0.0,
            Level::Info,
            format!(
                "start: goal ({:.2}, {:.2}), {n} waypoints",
                me.nav.goal().x,
                me.nav.goal().y
            ),
        );
        me
    }

    /// Control cycles recorded so far.
    pub fn cycles(&self) -> u64 {
        self.cycle
    }

    /// `/nav/global_path` and `/nav/key_nodes`, when the waypoints changed.
    fn log_global_path(&mut self, t_s: f64) {
        let waypoints = self.nav.waypoints();
        if waypoints == self.last_waypoints.as_slice() {
            return;
        }
        self.last_waypoints = waypoints.to_vec();
        let ns = log_time_ns(t_s);
        let ch = &self.rec.ch;
        ch.global_path
            .log_with_time(&poses_in_map(ns, polyline_poses(waypoints)), ns);
        let mut e = entity(ns, "global_path");
        e.lines
            .push(line_strip(waypoints, 0.02, rgba(0.1, 0.6, 0.2, 0.9)));
        for &p in waypoints {
            e.spheres.push(marker(p, 0.08, rgba(0.1, 0.6, 0.2, 1.0)));
        }
        ch.key_nodes.log_with_time(
            &SceneUpdate {
                deletions: Vec::new(),
                entities: vec![e],
            },
            ns,
        );
    }

    /// Events on `/log`: local goal passed, replan, evasion, no admissible command, errors.
    fn log_events(&mut self, t_s: f64, command: &ControlCommand) {
        let info = &command.info;
        if let (Some(prev), Some(now)) = (self.last_goal_index, info.local_goal_index)
            && now > prev
        {
            self.rec.log(
                t_s,
                Level::Info,
                format!("local goal {prev} passed, heading for {now}"),
            );
        }
        self.last_goal_index = info.local_goal_index.or(self.last_goal_index);
        let entered = self.last_status != Some(info.status);
        let note = info.note.as_deref().unwrap_or("");
        match info.status {
            NavStatus::Replanned => self.rec.log(t_s, Level::Info, format!("replan: {note}")),
            NavStatus::Blocked if entered => {
                self.rec
                    .log(t_s, Level::Warning, format!("blocked: {note}"))
            }
            NavStatus::Evading if entered => {
                self.rec
                    .log(t_s, Level::Warning, format!("evasion: {note}"))
            }
            NavStatus::NoAdmissibleCommand if entered => {
                self.rec.log(t_s, Level::Warning, note.to_string());
            }
            NavStatus::Recovering if !note.is_empty() => {
                self.rec.log(t_s, Level::Warning, note.to_string());
            }
            NavStatus::Stuck if entered => self.rec.log(t_s, Level::Error, note.to_string()),
            NavStatus::Stopped if entered => self.rec.log(t_s, Level::Error, note.to_string()),
            NavStatus::Arrived if entered => self.rec.log(t_s, Level::Info, "arrived at the goal"),
            _ => {}
        }
        self.last_status = Some(info.status);
    }

    /// Footprint, local goal, chosen trajectory, samples, moving obstacles, sensed cells.
    fn log_scene(&mut self, state: &RobotState, sensed: &Sensed<'_>, command: &ControlCommand) {
        let t_s = sensed.t_s;
        let ns = log_time_ns(t_s);
        let ch = &self.rec.ch;
        let radius = self.nav.params().limits.radius_m;
        let update = |e| SceneUpdate {
            deletions: Vec::new(),
            entities: vec![e],
        };

        let mut foot = entity(ns, "robot");
        foot.frame_id = BASE_FRAME.into();
        foot.frame_locked = true;
        foot.cylinders.push(disc(
            Point2::new(0.0, 0.0),
            radius,
            ROBOT_HEIGHT_M,
            rgba(0.2, 0.4, 1.0, 0.8),
        ));
        foot.arrows.push(ArrowPrimitive {
            pose: Some(position(Point2::new(0.0, 0.0), ROBOT_HEIGHT_M)),
            shaft_length: 1.5 * radius,
            shaft_diameter: 0.2 * radius,
            head_length: 0.5 * radius,
            head_diameter: 0.5 * radius,
            color: Some(rgba(1.0, 1.0, 1.0, 1.0)),
        });
        ch.footprint.log_with_time(&update(foot), ns);

        let mut goal = entity(ns, "local_goal");
        if let Some(g) = command.info.local_goal {
            goal.spheres.push(marker(g, 0.12, rgba(1.0, 0.5, 0.0, 1.0)));
            goal.texts.push(TextPrimitive {
                pose: Some(position(g, 0.15)),
                billboard: true,
                font_size: 12.0,
                scale_invariant: true,
                color: Some(rgba(1.0, 0.5, 0.0, 1.0)),
                text: format!("local goal {}", command.info.local_goal_index.unwrap_or(0)),
            });
        }
        ch.local_goal.log_with_time(&update(goal), ns);

        ch.trajectory.log_with_time(
            &poses_in_map(ns, command.info.predicted.iter().copied()),
            ns,
        );

        if let Some(samples) = &ch.samples {
            samples.log_with_time(&update(self.samples_entity(ns, state)), ns);
        }

        let horizon = self.nav.params().dwa.horizon_s;
        let mut moving = entity(ns, "moving");
        for o in sensed.moving {
            shape_at(
                &mut moving,
                o.shape,
                o.position,
                OBSTACLE_HEIGHT_M,
                rgba(0.9, 0.1, 0.1, 0.9),
            );
            let speed = o.velocity_m_s.x.hypot(o.velocity_m_s.y);
            if speed > 1e-9 {
                let yaw = o.velocity_m_s.y.atan2(o.velocity_m_s.x);
                let mut pose = super::convert::pose(Pose2::new(o.position.x, o.position.y, yaw));
                if let Some(p) = pose.position.as_mut() {
                    p.z = OBSTACLE_HEIGHT_M;
                }
                moving.arrows.push(ArrowPrimitive {
                    pose: Some(pose),
                    shaft_length: speed,
                    shaft_diameter: 0.02,
                    head_length: 0.06,
                    head_diameter: 0.06,
                    color: Some(rgba(0.9, 0.1, 0.1, 1.0)),
                });
            }
            let end = Point2::new(
                o.position.x + o.velocity_m_s.x * horizon,
                o.position.y + o.velocity_m_s.y * horizon,
            );
            moving.lines.push(line_strip(
                &[o.position, end],
                0.01,
                rgba(0.9, 0.1, 0.1, 0.6),
            ));
            for k in 1..=PREDICTION_GHOSTS {
                let f = k as f64 / PREDICTION_GHOSTS as f64 * horizon;
                let p = Point2::new(
                    o.position.x + o.velocity_m_s.x * f,
                    o.position.y + o.velocity_m_s.y * f,
                );
                shape_at(
                    &mut moving,
                    o.shape,
                    p,
                    0.3 * OBSTACLE_HEIGHT_M,
                    rgba(0.9, 0.1, 0.1, 0.25),
                );
            }
        }
        ch.moving.log_with_time(&update(moving), ns);

        for &c in sensed.new_static_cells {
            if self.map.state(c) != Some(CellState::Occupied) && self.sensed_set.insert(c) {
                self.sensed_cells.push(c);
            }
        }
        let r = self.map.resolution_m();
        let mut cells = entity(ns, "sensed");
        for &c in &self.sensed_cells {
            cells.cubes.push(square(
                self.map.world_from_cell(c),
                r,
                0.5 * r,
                rgba(0.6, 0.2, 0.8, 0.9),
            ));
        }
        ch.sensed.log_with_time(&update(cells), ns);
    }

    /// Every DWA sample's trajectory (eq 8 from the current state with the sample's constant
    /// (v, ω), the planner's dt and horizon), coloured by total score within the cycle.
    fn samples_entity(&self, ns: u64, state: &RobotState) -> foxglove::messages::SceneEntity {
        let samples = self.nav.last_samples();
        let dwa = &self.nav.params().dwa;
        let steps = dwa.steps().max(1);
        let stride = steps.div_ceil(SAMPLE_SEGMENTS).max(1);
        let (lo, hi) = samples
            .iter()
            .filter(|s| s.admissible && s.scores.total.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
                (lo.min(s.scores.total), hi.max(s.scores.total))
            });
        let mut e = entity(ns, "samples");
        let mut points = Vec::with_capacity(SAMPLE_SEGMENTS + 1);
        for s in samples {
            points.clear();
            let mut st = *state;
            points.push(st.pose.position());
            for k in 1..=steps {
                st = safenav::step(&st, s.v_m_s, s.omega_rad_s, dwa.dt_s);
                if k % stride == 0 || k == steps {
                    points.push(st.pose.position());
                }
            }
            let score = if hi > lo {
                (s.scores.total - lo) / (hi - lo)
            } else {
                1.0
            };
            e.lines.push(line_strip(
                &points,
                0.005,
                score_colour(s.admissible, score),
            ));
        }
        e
    }

    /// `/nav/cycle`.
    fn cycle_record(
        &self,
        state: &RobotState,
        sensed: &Sensed<'_>,
        command: &ControlCommand,
    ) -> CycleRecord {
        let info = &command.info;
        let samples = self.nav.last_samples();
        let chosen = chosen_sample(samples, command);
        let position = state.pose.position();
        let nearest_moving = sensed
            .moving
            .iter()
            .map(|o| o.shape.distance_to_point_m(o.position, position))
            .fold(None, |acc: Option<f64>, d| {
                Some(acc.map_or(d, |a| a.min(d)))
            });
        let cond = info.adaptive_conditions;
        CycleRecord {
            t_s: sensed.t_s,
            cycle: self.cycle,
            status: info.status.name(),
            v_m_s: command.v_m_s,
            omega_rad_s: command.omega_rad_s,
            state_v_m_s: state.v_m_s,
            state_omega_rad_s: state.omega_rad_s,
            weight_mode: info.weight_mode.as_deref().map(str::to_string),
            condition_1: cond.map(|c| c[0]),
            condition_2: cond.map(|c| c[1]),
            condition_3: cond.map(|c| c[2]),
            weight_heading: info.weights.map(|w| w.heading),
            weight_velocity: info.weights.map(|w| w.velocity),
            weight_obstacle: info.weights.map(|w| w.obstacle),
            weight_global: info.weights.map(|w| w.global),
            score_heading: chosen.map(|s| s.scores.normalised.heading),
            score_velocity: chosen.map(|s| s.scores.normalised.velocity),
            score_obstacle: chosen.map(|s| s.scores.normalised.obstacle),
            score_global: chosen.map(|s| s.scores.normalised.global),
            score_total: chosen.map(|s| s.scores.total),
            samples: samples.len() as u64,
            admissible_samples: samples.iter().filter(|s| s.admissible).count() as u64,
            local_goal_index: info.local_goal_index.map(|i| i as u64),
            clearance_walls_m: finite_or(self.nav.clearance().point_clearance_m(position), -1.0),
            clearance_moving_m: nearest_moving.filter(|d| d.is_finite()),
            moving_obstacles: sensed.moving.len() as u64,
            replans: info.replans as u64,
            compute_time_ms: if self.rec.options.compute_time {
                info.compute_time.as_secs_f64() * 1e3
            } else {
                0.0
            },
        }
    }

    /// After the run: the final pose (on `/tf` and `/robot/pose`), the outcome on `/log` and
    /// in the metadata. Call it whatever the outcome.
    pub fn finish(self, result: &SimResult) {
        if let Some(last) = result.trace.last() {
            self.rec.log_pose(last.t_s, last.pose);
        }
        let t = result.outcome.t_s();
        let level = match result.outcome {
            safenav::SimOutcome::Reached { .. } => Level::Info,
            safenav::SimOutcome::Collision { .. } => Level::Error,
            _ => Level::Warning,
        };
        self.rec.log(
            t,
            level,
            format!(
                "outcome: {} at {:.2} s, driven {:.2} m, DNO {:.3} m",
                result.outcome.name(),
                t,
                result.path_length_m,
                result.min_static_clearance_m
            ),
        );
    }
}

/// The sample the command came from: the one with the command's (v, ω), else the best
/// admissible one.
fn chosen_sample<'s>(
    samples: &'s [SampleEvaluation],
    command: &ControlCommand,
) -> Option<&'s SampleEvaluation> {
    samples
        .iter()
        .find(|s| s.admissible && s.v_m_s == command.v_m_s && s.omega_rad_s == command.omega_rad_s)
        .or_else(|| {
            samples
                .iter()
                .filter(|s| s.admissible)
                .max_by(|a, b| a.scores.total.total_cmp(&b.scores.total))
        })
}

fn finite_or(x: f64, fallback: f64) -> f64 {
    if x.is_finite() { x } else { fallback }
}

impl Controller for Recorder<'_> {
    fn control(&mut self, state: &RobotState, sensed: &Sensed<'_>, dt_s: f64) -> ControlCommand {
        let command = self.nav.control(state, sensed, dt_s);
        let t_s = sensed.t_s;
        self.log_global_path(t_s);
        self.rec.log_pose(t_s, state.pose);
        self.log_scene(state, sensed, &command);
        let record = self.cycle_record(state, sensed, &command);
        self.rec.log_cycle(t_s, &record);
        self.log_events(t_s, &command);
        self.cycle += 1;
        if let Some(p) = &self.pacer {
            p.wait_until(t_s);
        }
        command
    }

    fn between_cycles(&mut self) -> Option<BetweenCycles> {
        self.nav.between_cycles()
    }
}
