//! The node without ROS: message handlers that update the state and say what to publish.
//!
//! [`crate::node`] receives messages and publishes; everything it decides is here, so that
//! every bad-input rule is unit-tested without a roscore. Times are seconds of one monotonic
//! clock (`now_s`), supplied by the caller.

use safenav::{Cell, OccupancyGrid, Point2, Pose2, RobotState};

use crate::config::NodeConfig;
use crate::drive::{Drive, DriveCommand, DriveError, DriveSettings};
use crate::geometry::Transform2;
use crate::map_msg::grid_from_msg;
use crate::msgs::{geometry_msgs, nav_msgs, sensor_msgs, tf2_msgs};
use crate::odom_msg::{goal_in_map, state_in_map};
use crate::scan::{cells_of, scan_points};
use crate::state::{GoalState, NodeState, Phase, StopReason};
use crate::tf::find_transform;
use crate::timing::Latency;
use crate::tracker::{TrackedObstacle, Tracker};

/// What to publish after an event.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Outputs {
    /// A velocity command `(v, ω)`.
    pub cmd: Option<(f64, f64)>,
    /// New key turning nodes for `/plan`.
    pub plan: Option<Vec<Point2>>,
    /// New grid path for `/plan_grid`.
    pub grid_plan: Option<Vec<Point2>>,
    /// New predicted trajectory for `/local_plan`.
    pub local_plan: Option<Vec<Pose2>>,
    /// Publish the status line now.
    pub status: bool,
}

/// The node's logic and state.
pub struct NodeCore {
    cfg: NodeConfig,
    settings: DriveSettings,
    state: NodeState,
    map: Option<OccupancyGrid>,
    goal: Option<Point2>,
    drive: Option<Drive>,
    map_from_odom: Transform2,
    tf_seen: bool,
    robot: Option<RobotState>,
    tracker: Tracker,
    tracked: Vec<TrackedObstacle>,
    tracked_at_s: f64,
    /// The free disc of the last full-turn scan (m), not yet handed to the navigator.
    scan_clear_m: Option<f64>,
    /// The beams of the last scan as free segments, not yet handed to the navigator.
    scan_free: Vec<(Point2, Point2)>,
    pending_cells: Vec<Cell>,
    last: DriveCommand,
    last_cycle_s: Option<f64>,
    map_replans: usize,
    latency: Latency,
    last_error: Option<String>,
    log: Vec<String>,
}

impl NodeCore {
    /// A node with `cfg` (already validated).
    pub fn new(cfg: NodeConfig) -> Self {
        let settings = DriveSettings::from_config(&cfg);
        Self {
            state: NodeState::new(cfg.odom_watchdog_s),
            tracker: Tracker::new(cfg.tracker),
            settings,
            cfg,
            map: None,
            goal: None,
            drive: None,
            map_from_odom: Transform2::IDENTITY,
            tf_seen: false,
            robot: None,
            tracked: Vec::new(),
            tracked_at_s: f64::NEG_INFINITY,
            scan_clear_m: None,
            scan_free: Vec::new(),
            pending_cells: Vec::new(),
            last: DriveCommand::default(),
            last_cycle_s: None,
            map_replans: 0,
            latency: Latency::default(),
            last_error: None,
            log: vec![
                "no map -> odom transform on /tf yet: using the identity until one arrives".into(),
            ],
        }
    }

    /// Log lines produced since the last call.
    pub fn take_log(&mut self) -> Vec<String> {
        std::mem::take(&mut self.log)
    }

    /// The phase at `now_s`.
    pub fn phase(&self, now_s: f64) -> Phase {
        self.state.phase(now_s)
    }

    /// The driver, when a goal is being driven to.
    pub fn drive(&self) -> Option<&Drive> {
        self.drive.as_ref()
    }

    /// Records one cycle's odometry-to-command latency.
    pub fn record_latency_ms(&mut self, ms: f64) {
        self.latency.record(ms);
    }

    fn refuse(&mut self, what: String) {
        self.log.push(format!("refused: {what}"));
        self.last_error = Some(what);
    }

    /// A `/map` message.
    pub fn on_map(&mut self, now_s: f64, msg: &nav_msgs::OccupancyGrid) -> Outputs {
        match grid_from_msg(msg, &self.cfg.map_thresholds) {
            Err(e) => {
                let reason = e.to_string();
                self.state.map_refused(reason.clone());
                self.refuse(reason);
                let mut out = self.hold(now_s);
                out.status = true;
                out
            }
            Ok(grid) => {
                self.log.push(format!(
                    "map: {} x {} cells of {} m, origin ({}, {})",
                    grid.width(),
                    grid.height(),
                    grid.resolution_m(),
                    grid.origin().x,
                    grid.origin().y
                ));
                let replan = self.drive.is_some();
                self.map = Some(grid);
                self.state.map_accepted();
                self.tracker.clear();
                self.drive = None;
                let mut out = Outputs {
                    status: true,
                    ..Outputs::default()
                };
                if self.goal.is_some() {
                    if replan {
                        self.map_replans += 1;
                        self.log
                            .push("the map changed while driving: replanning".into());
                    }
                    self.state.goal_pending();
                    self.try_plan(&mut out);
                }
                out
            }
        }
    }

    /// A goal message.
    pub fn on_goal(&mut self, now_s: f64, msg: &geometry_msgs::PoseStamped) -> Outputs {
        let mut out = Outputs {
            status: true,
            ..Outputs::default()
        };
        match goal_in_map(
            msg,
            &self.cfg.map_frame,
            &self.cfg.odom_frame,
            &self.map_from_odom,
        ) {
            Err(e) => {
                let reason = e.to_string();
                self.goal = None;
                self.drive = None;
                self.state
                    .goal_refused(StopReason::InvalidInput(reason.clone()));
                self.refuse(reason);
                out.cmd = Some((0.0, 0.0));
            }
            Ok(goal) => {
                self.log
                    .push(format!("goal ({:.3}, {:.3})", goal.x, goal.y));
                self.goal = Some(goal);
                self.drive = None;
                self.state.goal_pending();
                self.try_plan(&mut out);
                if !self.state.phase(now_s).may_drive() {
                    out.cmd = Some((0.0, 0.0));
                }
            }
        }
        out
    }

    /// Builds the driver when a goal, a map and a pose are all here.
    fn try_plan(&mut self, out: &mut Outputs) {
        let (Some(map), Some(goal), Some(robot)) = (&self.map, self.goal, self.robot) else {
            return;
        };
        match Drive::new(map, robot.pose, goal, &self.settings) {
            Ok(d) => {
                out.plan = Some(d.key_nodes().to_vec());
                out.grid_plan = Some(d.grid_path().to_vec());
                self.log.push(format!(
                    "planned: {} key nodes, {} grid cells",
                    d.key_nodes().len(),
                    d.grid_path().len()
                ));
                self.drive = Some(d);
                self.last = DriveCommand::default();
                self.state.goal_accepted();
            }
            Err(e) => {
                let reason = e.to_string();
                self.state.goal_refused(match e {
                    DriveError::NoPath(_) => StopReason::NoPath(reason.clone()),
                    DriveError::InvalidGoal(_) => StopReason::InvalidInput(reason.clone()),
                    DriveError::Navigator(_) => StopReason::Navigator(reason.clone()),
                });
                self.refuse(format!("goal: {reason}"));
                self.goal = None;
            }
        }
    }

    /// A `/tf` message.
    pub fn on_tf(&mut self, msg: &tf2_msgs::TFMessage) {
        match find_transform(msg, &self.cfg.map_frame, &self.cfg.odom_frame) {
            Ok(Some(t)) => {
                if !self.tf_seen {
                    self.log.push(format!(
                        "{} -> {} transform from /tf: ({:.3}, {:.3}, {:.3} rad)",
                        self.cfg.map_frame, self.cfg.odom_frame, t.x, t.y, t.yaw
                    ));
                    self.tf_seen = true;
                }
                self.map_from_odom = t;
            }
            Ok(None) => {}
            Err(e) => self.refuse(e.to_string()),
        }
    }

    /// A `/scan` message at `now_s`.
    pub fn on_scan(&mut self, now_s: f64, msg: &sensor_msgs::LaserScan) {
        let (Some(robot), Some(map)) = (self.robot, &self.map) else {
            return;
        };
        let known = self.drive.as_ref().map_or(map, |d| d.known_map());
        let half_cell = 0.5 * known.resolution_m();
        match scan_points(msg, robot.pose, self.cfg.scan_offset_x_m, known) {
            Err(e) => self.refuse(e.to_string()),
            Ok(points) => {
                let out = self.tracker.update(now_s, &points.new, half_cell);
                for c in cells_of(known, &out.static_points) {
                    if !self.pending_cells.contains(&c) {
                        self.pending_cells.push(c);
                    }
                }
                self.tracked = out.obstacles;
                self.tracked_at_s = now_s;
                self.scan_clear_m = points.clear_within_m;
                self.scan_free = points.free_segments;
            }
        }
    }

    /// An `/odom` message at `now_s`: runs a control cycle when one is due.
    pub fn on_odom(&mut self, now_s: f64, msg: &nav_msgs::Odometry) -> Outputs {
        match state_in_map(msg, &self.map_from_odom) {
            Err(e) => {
                let reason = e.to_string();
                self.state.odom_refused(reason.clone());
                self.refuse(reason);
                let mut out = self.hold(now_s);
                out.status = true;
                out
            }
            Ok(s) => {
                self.robot = Some(s);
                self.state.odom_ok(now_s);
                let mut out = Outputs::default();
                if self.state.goal() == &GoalState::Pending {
                    self.try_plan(&mut out);
                    out.status = true;
                }
                let due = self
                    .last_cycle_s
                    .is_none_or(|t| now_s - t >= 0.9 * self.cfg.control_period_s);
                if due {
                    let c = self.cycle(now_s);
                    out.cmd = c.cmd;
                    out.local_plan = c.local_plan;
                    out.status = true;
                    if c.plan.is_some() {
                        out.plan = c.plan;
                    }
                }
                out
            }
        }
    }

    /// A timer tick at `now_s`: while the robot may not drive, keep commanding zero at the
    /// control period (a robot base times out on silence differently; zero is unambiguous).
    pub fn on_tick(&mut self, now_s: f64) -> Outputs {
        let stale = self
            .last_cycle_s
            .is_none_or(|t| now_s - t >= 1.5 * self.cfg.control_period_s);
        if self.state.phase(now_s).may_drive() && !stale {
            return Outputs::default();
        }
        let mut out = self.hold(now_s);
        out.status = true;
        out
    }

    /// Zero velocity unless driving.
    fn hold(&mut self, now_s: f64) -> Outputs {
        let mut out = Outputs::default();
        if !self.state.phase(now_s).may_drive() {
            out.cmd = Some((0.0, 0.0));
            self.last.v_m_s = 0.0;
            self.last.omega_rad_s = 0.0;
            self.last_cycle_s = Some(now_s);
        }
        out
    }

    fn cycle(&mut self, now_s: f64) -> Outputs {
        self.last_cycle_s = Some(now_s);
        let mut out = Outputs::default();
        let phase = self.state.phase(now_s);
        let (Some(drive), Some(robot), true) = (self.drive.as_mut(), self.robot, phase.may_drive())
        else {
            out.cmd = Some((0.0, 0.0));
            return out;
        };
        // Obstacles seen at the last scan, moved on to now with their velocity; forgotten
        // when scans stopped (the tracker would have dropped them).
        let age = now_s - self.tracked_at_s;
        let tracked: Vec<TrackedObstacle> = if age <= self.cfg.tracker.forget_after_s {
            self.tracked
                .iter()
                .map(|o| TrackedObstacle {
                    position: Point2::new(
                        o.position.x + o.velocity_m_s.x * age,
                        o.position.y + o.velocity_m_s.y * age,
                    ),
                    ..*o
                })
                .collect()
        } else {
            Vec::new()
        };
        let cells = std::mem::take(&mut self.pending_cells);
        let replans = drive.replans();
        // The free disc of the last scan, while it is fresh, once (clearing twice adds nothing).
        let fresh = age <= self.cfg.tracker.forget_after_s;
        let clear = self.scan_clear_m.take().filter(|_| fresh);
        let free = std::mem::take(&mut self.scan_free);
        let free: &[(Point2, Point2)] = if fresh { &free } else { &[] };
        let c = drive.step(now_s, &robot, &cells, &tracked, (clear, free));
        if c.replans != replans {
            out.plan = Some(drive.key_nodes().to_vec());
            self.log
                .push(format!("replanned: {} key nodes", drive.key_nodes().len()));
        }
        if c.arrived {
            self.state.goal_reached();
            self.log.push("arrived at the goal".into());
        }
        self.state.set_nav_error(c.error.clone());
        if let Some(e) = &c.error {
            self.refuse(format!("navigator: {e}"));
        }
        out.cmd = Some((c.v_m_s, c.omega_rad_s));
        out.local_plan = Some(c.local_plan.clone());
        self.last = c;
        out
    }

    /// After a cycle's command was published: the replan the cycle asked for, and the new plan
    /// to publish when it changed.
    pub fn between_cycles(&mut self) -> Outputs {
        let mut out = Outputs::default();
        let Some(drive) = self.drive.as_mut() else {
            return out;
        };
        let replans = drive.replans();
        if let Some(note) = drive.between_cycles() {
            if drive.replans() != replans {
                out.plan = Some(drive.key_nodes().to_vec());
                self.log
                    .push(format!("replanned: {} key nodes", drive.key_nodes().len()));
            } else {
                self.log.push(note);
            }
        }
        out
    }

    /// The status line: `key=value` pairs, then `detail=` and free text to the end of the line.
    pub fn status_line(&self, now_s: f64) -> String {
        let phase = self.state.phase(now_s);
        let (reason, detail) = match &phase {
            Phase::Stopped(r) => (r.code(), r.detail()),
            _ => ("-", self.last_error.clone().unwrap_or_default()),
        };
        let pt =
            |p: Option<Point2>| p.map_or("-".to_string(), |p| format!("{:.3},{:.3}", p.x, p.y));
        let (p50, p99, max, cycles) = self
            .latency
            .summary()
            .map_or((f64::NAN, f64::NAN, f64::NAN, 0), |s| {
                (s.p50_ms, s.p99_ms, s.max_ms, s.count)
            });
        let replans = self.drive.as_ref().map_or(0, Drive::replans) + self.map_replans;
        let learned = self.drive.as_ref().map_or(0, |d| {
            self.map.as_ref().map_or(0, |m| {
                d.known_map().count(safenav::CellState::Occupied)
                    - m.count(safenav::CellState::Occupied)
            })
        });
        let moving = self
            .tracked
            .iter()
            .filter(|o| o.class == crate::tracker::TrackClass::Moving)
            .count();
        let dist = match (self.robot, self.goal) {
            (Some(r), Some(g)) => format!("{:.3}", r.pose.position().distance(g)),
            _ => "-".into(),
        };
        format!(
            "outcome={} reason={} algorithm={} profile={} weight_mode={} local_goal={} goal={} \
             goal_distance_m={} replans={} learned_cells={} moving_obstacles={} v_m_s={:.3} \
             omega_rad_s={:.3} cycles={} latency_ms_p50={:.3} latency_ms_p99={:.3} \
             latency_ms_max={:.3} nav_status={} recovery={} recoveries={}/{}/{} note={} detail={}",
            phase.name(),
            reason,
            self.settings.algorithm.name(),
            self.settings.profile.name(),
            self.last.weight_mode.as_deref().unwrap_or("-"),
            pt(self.last.local_goal),
            pt(self.goal),
            dist,
            replans,
            learned,
            moving,
            self.last.v_m_s,
            self.last.omega_rad_s,
            cycles,
            p50,
            p99,
            max,
            self.last.status.map_or("-", |s| s.name()),
            self.last.recovery.map_or("-", |r| r.name()),
            self.last.recoveries.back_up,
            self.last.recoveries.rotate,
            self.last.recoveries.replan,
            self.last
                .note
                .as_deref()
                .map_or("-".to_string(), |n| n.replace(' ', "_")),
            detail
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Quat;

    /// A 4 m x 3 m room of 0.1 m cells with border walls.
    fn map_msg() -> nav_msgs::OccupancyGrid {
        let (w, h) = (40u32, 30u32);
        let mut m = nav_msgs::OccupancyGrid::default();
        m.info.width = w;
        m.info.height = h;
        m.info.resolution = 0.1;
        m.info.origin.orientation.w = 1.0;
        m.data = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                if x == 0 || y == 0 || x == w - 1 || y == h - 1 {
                    100
                } else {
                    0
                }
            })
            .collect();
        m
    }

    fn odom(x: f64, y: f64) -> nav_msgs::Odometry {
        let mut o = nav_msgs::Odometry::default();
        o.pose.pose.position.x = x;
        o.pose.pose.position.y = y;
        let q = Quat::from_yaw(0.0);
        o.pose.pose.orientation.w = q.w;
        o
    }

    fn goal(x: f64, y: f64) -> geometry_msgs::PoseStamped {
        let mut g = geometry_msgs::PoseStamped::default();
        g.header.frame_id = "map".into();
        g.pose.position.x = x;
        g.pose.position.y = y;
        g.pose.orientation.w = 1.0;
        g
    }

    fn field<'a>(line: &'a str, key: &str) -> &'a str {
        line.split(' ')
            .find_map(|kv| kv.strip_prefix(key).and_then(|r| r.strip_prefix('=')))
            .unwrap_or("")
    }

    #[test]
    fn no_map_yet_never_drives() {
        let mut n = NodeCore::new(NodeConfig::default());
        let out = n.on_goal(0.0, &goal(3.0, 1.5));
        assert_eq!(out.cmd, Some((0.0, 0.0)));
        let out = n.on_odom(0.1, &odom(0.5, 1.5));
        assert_eq!(out.cmd, Some((0.0, 0.0)));
        assert_eq!(field(&n.status_line(0.1), "outcome"), "no-map");
        // The goal was kept: the map makes it drive.
        n.on_map(0.2, &map_msg());
        let out = n.on_odom(0.4, &odom(0.5, 1.5));
        assert_eq!(field(&n.status_line(0.4), "outcome"), "driving");
        assert!(out.cmd.is_some_and(|(v, _)| v >= 0.0));
    }

    #[test]
    fn a_map_with_the_wrong_data_length_is_refused_and_the_robot_held() {
        let mut n = NodeCore::new(NodeConfig::default());
        let mut m = map_msg();
        m.data.pop();
        let out = n.on_map(0.0, &m);
        assert_eq!(out.cmd, Some((0.0, 0.0)));
        let line = n.status_line(0.0);
        assert_eq!(field(&line, "outcome"), "stopped");
        assert_eq!(field(&line, "reason"), "invalid-input");
        assert!(line.contains("1199 cells"), "{line}");
    }

    #[test]
    fn nan_odometry_stops_then_good_odometry_resumes() {
        let mut n = NodeCore::new(NodeConfig::default());
        n.on_map(0.0, &map_msg());
        n.on_odom(0.0, &odom(0.5, 1.5));
        n.on_goal(0.0, &goal(3.0, 1.5));
        assert!(n.phase(0.1).may_drive());
        let out = n.on_odom(0.3, &odom(f64::NAN, 1.5));
        assert_eq!(out.cmd, Some((0.0, 0.0)));
        let line = n.status_line(0.3);
        assert_eq!(field(&line, "reason"), "invalid-input");
        assert!(line.contains("pose.pose.position.x"), "{line}");
        n.on_odom(0.5, &odom(0.5, 1.5));
        assert!(n.phase(0.5).may_drive());
    }

    #[test]
    fn goals_outside_the_map_or_in_a_wall_are_refused() {
        let mut n = NodeCore::new(NodeConfig::default());
        n.on_map(0.0, &map_msg());
        n.on_odom(0.0, &odom(0.5, 1.5));
        for (g, words) in [((9.0, 1.0), "outside"), ((0.05, 1.5), "inside an obstacle")] {
            let out = n.on_goal(0.1, &goal(g.0, g.1));
            assert_eq!(out.cmd, Some((0.0, 0.0)));
            let line = n.status_line(0.1);
            assert_eq!(field(&line, "outcome"), "stopped", "{line}");
            assert!(line.contains(words), "{line}");
        }
        let mut g = goal(1.0, 1.0);
        g.pose.position.x = f64::INFINITY;
        n.on_goal(0.1, &g);
        assert!(n.status_line(0.1).contains("pose.position.x"));
    }

    #[test]
    fn the_watchdog_commands_zero_when_odometry_stops() {
        let mut n = NodeCore::new(NodeConfig::default());
        n.on_map(0.0, &map_msg());
        n.on_odom(0.0, &odom(0.5, 1.5));
        n.on_goal(0.0, &goal(3.0, 1.5));
        n.on_odom(0.2, &odom(0.5, 1.5));
        let out = n.on_tick(0.9);
        assert_eq!(out.cmd, Some((0.0, 0.0)));
        let line = n.status_line(0.9);
        assert_eq!(field(&line, "reason"), "odom-watchdog", "{line}");
    }

    #[test]
    fn a_new_map_while_driving_replans() {
        let mut n = NodeCore::new(NodeConfig::default());
        n.on_map(0.0, &map_msg());
        n.on_odom(0.0, &odom(0.5, 1.5));
        let out = n.on_goal(0.0, &goal(3.0, 1.5));
        assert_eq!(
            out.plan.as_ref().map(Vec::len),
            Some(2),
            "straight line: start and goal"
        );
        // A wall across the room with a gap at the top.
        let mut m = map_msg();
        for y in 1..20 {
            m.data[y * 40 + 20] = 100;
        }
        let out = n.on_map(0.2, &m);
        let plan = out.plan.expect("replanned");
        assert!(plan.len() > 2, "{plan:?}");
        assert_eq!(field(&n.status_line(0.2), "replans"), "1");
        // The recovery behaviours are on the status line (none run yet), with the navigator's
        // own status once it has driven a cycle.
        let line = n.status_line(0.2);
        assert_eq!(field(&line, "recoveries"), "0/0/0", "{line}");
        assert_eq!(field(&line, "recovery"), "-", "{line}");
        n.on_odom(0.3, &odom(0.5, 1.5));
        n.on_tick(0.3);
        let line = n.status_line(0.3);
        assert_ne!(field(&line, "nav_status"), "-", "{line}");
    }

    #[test]
    fn a_sensed_block_is_replanned_after_the_command_and_its_plan_published_then() {
        let mut n = NodeCore::new(NodeConfig::default());
        n.on_map(0.0, &map_msg());
        n.on_odom(0.0, &odom(0.5, 1.5));
        let out = n.on_goal(0.0, &goal(3.0, 1.5));
        assert_eq!(out.plan.as_ref().map(Vec::len), Some(2), "straight line");
        // A wall the map lacks, 1 m ahead, y 0.9-2.1 m; every other beam returns nothing.
        let ranges: Vec<f32> = (0..720)
            .map(|k| {
                let a = std::f64::consts::TAU * f64::from(k) / 720.0;
                let r = 1.0 / a.cos();
                let y = 1.5 + r * a.sin();
                if a.cos() > 0.1 && (0.9..=2.1).contains(&y) {
                    r as f32
                } else {
                    f32::INFINITY
                }
            })
            .collect();
        let scan = sensor_msgs::LaserScan {
            angle_min: 0.0,
            angle_max: std::f32::consts::TAU * 719.0 / 720.0,
            angle_increment: std::f32::consts::TAU / 720.0,
            range_min: 0.05,
            range_max: 3.5,
            ranges,
            ..Default::default()
        };
        // Still for enough scans to be static cells, then a control cycle learns them.
        let mut t = 0.0;
        let mut asked = None;
        for _ in 0..40 {
            t += 0.1;
            n.on_scan(t, &scan);
            let replans = n.drive().map_or(0, Drive::replans);
            let out = n.on_odom(t, &odom(0.5, 1.5));
            if out.local_plan.is_some()
                && n.last
                    .note
                    .as_deref()
                    .is_some_and(|s| s.contains("between cycles"))
            {
                // The cycle's command went out on the old route; no plan yet.
                assert!(out.plan.is_none());
                assert_eq!(n.drive().map(Drive::replans), Some(replans));
                asked = Some(replans);
                break;
            }
            n.between_cycles();
        }
        let replans = asked.expect("the sensed wall blocked the route");
        let out = n.between_cycles();
        let plan = out
            .plan
            .expect("the replan's plan, published after the command");
        assert!(plan.len() > 2, "around the wall: {plan:?}");
        assert_eq!(n.drive().map(Drive::replans), Some(replans + 1));
        assert!(n.between_cycles().plan.is_none(), "once");
    }

    #[test]
    fn a_new_goal_replaces_the_current_one_and_arrival_stops() {
        let mut n = NodeCore::new(NodeConfig::default());
        n.on_map(0.0, &map_msg());
        n.on_odom(0.0, &odom(0.5, 1.5));
        n.on_goal(0.0, &goal(3.0, 1.5));
        let out = n.on_goal(0.1, &goal(0.6, 1.5));
        assert_eq!(
            out.plan.as_ref().and_then(|p| p.last().copied()),
            Some(Point2::new(0.6, 1.5))
        );
        let out = n.on_odom(0.3, &odom(0.5, 1.5));
        assert_eq!(out.cmd, Some((0.0, 0.0)));
        let line = n.status_line(0.3);
        assert_eq!(field(&line, "outcome"), "arrived", "{line}");
        assert_eq!(n.on_tick(0.6).cmd, Some((0.0, 0.0)), "held at the goal");
    }

    #[test]
    fn the_map_to_odom_transform_moves_the_robot() {
        let mut n = NodeCore::new(NodeConfig::default());
        assert!(n.take_log()[0].contains("identity"));
        n.on_map(0.0, &map_msg());
        let mut tf = tf2_msgs::TFMessage::default();
        let mut t = geometry_msgs::TransformStamped::default();
        t.header.frame_id = "map".into();
        t.child_frame_id = "odom".into();
        t.transform.translation.x = 1.0;
        t.transform.rotation.w = 1.0;
        tf.transforms.push(t);
        n.on_tf(&tf);
        n.on_odom(0.0, &odom(0.5, 1.5));
        n.on_goal(0.0, &goal(3.0, 1.5));
        let line = n.status_line(0.0);
        assert_eq!(field(&line, "goal_distance_m"), "1.500", "{line}");
    }
}
