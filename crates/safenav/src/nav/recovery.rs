//! Recovery behaviours: what the navigator does when the local planner makes no progress, as
//! mature stacks have them (move_base's rotate/clear recoveries, Nav2's spin / back up / wait
//! behaviour tree). After [`RecoveryParams::after_s`] without progress along the route, the next
//! behaviour of a named, ordered list runs; when the list is used up and there is still no
//! progress, the navigator declares itself stuck ([`crate::NavStatus::Stuck`]). Progress resets
//! the list.
//!
//! The behaviours only command what is safe for the robot's disc: turning in place (the
//! footprint does not move), backing up along the robot's own trail where the known map and the
//! tracked obstacles leave room for it, and replanning.

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use crate::clearance::ClearanceMap;
use crate::geometry::{Point2, wrap_angle};
use crate::local::robot::{RobotLimits, RobotState};
use crate::local::tracked::TrackedObstacle;
use crate::nav::error::NavError;

/// One recovery behaviour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Recovery {
    /// Turn in place, at the robot's full turn rate, toward the most open heading nearest the
    /// local goal's direction (skipped when the robot already faces it).
    Rotate,
    /// Reverse along the robot's own trail by [`RecoveryParams::back_up_m`], as far as the known
    /// map and the tracked obstacles leave room (skipped for a robot that cannot reverse).
    BackUp,
    /// Plan again from here on what has been sensed; if that fails, without the safety
    /// distance's cost (the improved A*'s risk term), down to the bare footprint clearance.
    Replan,
}

impl Recovery {
    /// Every behaviour, in safenav's default order: backing up first (a robot that stalled
    /// against an obstacle gets room to approach again), then turning, then replanning.
    pub const ALL: [Recovery; 3] = [Recovery::BackUp, Recovery::Rotate, Recovery::Replan];

    /// The kebab-case name used in traces, JSON and status topics.
    pub fn name(self) -> &'static str {
        match self {
            Recovery::Rotate => "rotate",
            Recovery::BackUp => "back-up",
            Recovery::Replan => "replan",
        }
    }
}

/// An ordered list of recovery behaviours (each at most once), stored inline so that
/// [`crate::NavigatorParams`] stays `Copy`. Serialised as a list of names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RecoveryList {
    items: [Recovery; 3],
    len: u8,
}

impl RecoveryList {
    /// The list `order`; errors name the duplicate.
    pub fn new(order: &[Recovery]) -> Result<Self, NavError> {
        let mut items = [Recovery::Rotate; 3];
        for (i, &r) in order.iter().enumerate() {
            if order[..i].contains(&r) {
                return Err(NavError::InvalidParameter {
                    name: "recovery.order",
                    reason: format!("lists `{}` twice", r.name()),
                });
            }
            items[i] = r;
        }
        Ok(Self {
            items,
            len: order.len() as u8,
        })
    }

    /// The behaviours in order.
    pub fn as_slice(&self) -> &[Recovery] {
        &self.items[..self.len as usize]
    }
}

impl Default for RecoveryList {
    fn default() -> Self {
        Self {
            items: Recovery::ALL,
            len: 3,
        }
    }
}

impl Serialize for RecoveryList {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.as_slice().serialize(s)
    }
}

impl<'de> Deserialize<'de> for RecoveryList {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Vec::<Recovery>::deserialize(d)?;
        RecoveryList::new(&v).map_err(serde::de::Error::custom)
    }
}

/// When and how the navigator recovers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RecoveryParams {
    /// No progress for this long (s) starts the next behaviour. safenav: 5 s (a robot that
    /// crawls at 2 cm/s through a tight spot is still getting there).
    pub after_s: f64,
    /// The robot is making no progress while its centre stays within twice this (m) of where
    /// it was (turning 20° counts as motion for at most `after_s` after the last move); the list of behaviours starts over once the remaining route is this much
    /// shorter than it ever was. Default 0.05.
    pub progress_m: f64,
    /// The behaviours, in order.
    pub order: RecoveryList,
    /// How far [`Recovery::BackUp`] reverses at most (m). Default 0.3.
    pub back_up_m: f64,
    /// While a tracked moving obstacle comes this close to the robot's footprint (m), the robot
    /// is waiting for it, not stuck: the no-progress clock is held, for at most
    /// `max_wait_s`. Default 1.0.
    pub wait_for_moving_m: f64,
    /// The longest wait (s) for moving obstacles since the robot last moved: a walker that
    /// lingers beside a robot standing against a wall must not hold it there for ever (the
    /// behaviours then run: backing away, turning may free it). Default 15.
    #[serde(default = "default_max_wait_s")]
    pub max_wait_s: f64,
}

fn default_max_wait_s() -> f64 {
    15.0
}

impl Default for RecoveryParams {
    fn default() -> Self {
        Self {
            after_s: 5.0,
            progress_m: 0.05,
            order: RecoveryList::default(),
            back_up_m: 0.3,
            wait_for_moving_m: 1.0,
            max_wait_s: default_max_wait_s(),
        }
    }
}

impl RecoveryParams {
    pub(crate) fn validate(&self) -> Result<(), NavError> {
        for (name, v) in [
            ("recovery.after_s", self.after_s),
            ("recovery.progress_m", self.progress_m),
            ("recovery.back_up_m", self.back_up_m),
            ("recovery.max_wait_s", self.max_wait_s),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(NavError::InvalidParameter {
                    name,
                    reason: format!("must be a finite number > 0, got {v}"),
                });
            }
        }
        let w = self.wait_for_moving_m;
        if !(w.is_finite() && w >= 0.0) {
            return Err(NavError::InvalidParameter {
                name: "recovery.wait_for_moving_m",
                reason: format!("must be a finite number >= 0, got {w}"),
            });
        }
        Ok(())
    }
}

/// How many times each behaviour ran.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct RecoveryCounts {
    /// [`Recovery::Rotate`] runs.
    pub rotate: usize,
    /// [`Recovery::BackUp`] runs.
    pub back_up: usize,
    /// [`Recovery::Replan`] runs.
    pub replan: usize,
}

impl RecoveryCounts {
    /// Counts one run of `r`.
    pub fn add(&mut self, r: Recovery) {
        match r {
            Recovery::Rotate => self.rotate += 1,
            Recovery::BackUp => self.back_up += 1,
            Recovery::Replan => self.replan += 1,
        }
    }

    /// All runs.
    pub fn total(&self) -> usize {
        self.rotate + self.back_up + self.replan
    }
}

/// What the navigator does this cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Decision {
    /// Drive with the local planner.
    Drive,
    /// Command this (a running rotation or back-up).
    Command {
        recovery: Recovery,
        /// True on the behaviour's first cycle.
        started: bool,
        v_m_s: f64,
        omega_rad_s: f64,
    },
    /// Replan now (then drive).
    Replan,
    /// Every behaviour was tried without progress: stop.
    GiveUp,
}

/// What the recoveries need to know of the world this cycle.
pub(crate) struct Situation<'a> {
    pub t_s: f64,
    pub state: &'a RobotState,
    pub dt_s: f64,
    /// The remaining route length from the robot (m).
    pub remaining_m: f64,
    /// Where the robot should head (the local goal).
    pub toward: Point2,
    pub clearance: &'a ClearanceMap,
    pub limits: &'a RobotLimits,
    pub moving: &'a [TrackedObstacle],
}

#[derive(Debug, Clone, Copy)]
enum Active {
    Rotate { target_yaw: f64, until_t_s: f64 },
    BackUp { target: Point2, until_t_s: f64 },
}

/// The recovery state of one navigator.
#[derive(Debug, Clone)]
pub(crate) struct Recoveries {
    params: RecoveryParams,
    /// Positions the robot passed, about [`TRAIL_STEP_M`] apart, newest last.
    trail: VecDeque<Point2>,
    best_remaining_m: f64,
    /// Where (and facing where) the robot last moved or turned by the progress amounts.
    /// Where the robot was when it last moved, the heading it last turned 20° from (rad), and
    /// when it moved (s).
    anchor: Option<(Point2, f64, f64)>,
    last_progress_t_s: f64,
    /// Index into the list of the next behaviour.
    next: usize,
    active: Option<Active>,
    gave_up: bool,
    counts: RecoveryCounts,
}

/// Spacing of the remembered trail (m).
const TRAIL_STEP_M: f64 = 0.02;
/// Headings the rotation considers (every 5°).
const HEADINGS: usize = 72;
/// A heading is "open" when the disc can drive this far along it, in radii (at least 0.3 m).
const OPEN_RADII: f64 = 3.0;
/// Turning this far (rad, 20°) counts as motion, for at most `after_s` after the robot last
/// moved: a slow turner facing about after a replan is not stuck.
const TURN_PROGRESS_RAD: f64 = 0.35;
/// The rotation is done within this of its target (rad, 5°).
const ROTATE_TOLERANCE_RAD: f64 = 0.087;

impl Recoveries {
    pub(crate) fn new(params: RecoveryParams) -> Self {
        Self {
            params,
            trail: VecDeque::new(),
            best_remaining_m: f64::INFINITY,
            anchor: None,
            // Set from the first cycle's clock (a robot's clock may start anywhere).
            last_progress_t_s: f64::NAN,
            next: 0,
            active: None,
            gave_up: false,
            counts: RecoveryCounts::default(),
        }
    }

    /// How many times each behaviour ran.
    pub(crate) fn counts(&self) -> RecoveryCounts {
        self.counts
    }

    /// A new goal or map: start over (the counts are kept).
    pub(crate) fn reset(&mut self) {
        self.best_remaining_m = f64::INFINITY;
        self.anchor = None;
        self.last_progress_t_s = f64::NAN;
        self.next = 0;
        self.active = None;
        self.gave_up = false;
    }

    /// The route changed because the world did (obstacles learned, a patrol to go around): its
    /// length is measured afresh, without counting as progress. A replan of the recoveries' own
    /// does not call this: the robot must then get nearer the goal than it ever was for the list
    /// to start over (else back up, replan, drive to the same spot would loop forever).
    pub(crate) fn route_changed(&mut self) {
        self.best_remaining_m = f64::INFINITY;
    }

    /// This cycle's decision.
    pub(crate) fn decide(&mut self, s: &Situation<'_>) -> Decision {
        let position = s.state.pose.position();
        let backing = matches!(self.active, Some(Active::BackUp { .. }));
        if !backing {
            self.record_trail(position);
        }
        if self.last_progress_t_s.is_nan() {
            self.last_progress_t_s = s.t_s;
        }
        // Motion holds the clock; only progress along the route resets the list (a robot
        // shuttling back and forth moves, but must not get every behaviour again each time).
        // Turning in place earns at most one more `after_s` beyond the last move: a robot that
        // stands still for twice that is stuck however it turns (or dithers).
        let yaw = s.state.pose.yaw;
        match &mut self.anchor {
            Some((q, turned_from, moved_t_s))
                if q.distance(position) < 2.0 * self.params.progress_m =>
            {
                if wrap_angle(yaw - *turned_from).abs() >= TURN_PROGRESS_RAD
                    && s.t_s - *moved_t_s <= self.params.after_s
                {
                    *turned_from = yaw;
                    self.last_progress_t_s = s.t_s;
                }
            }
            _ => {
                self.anchor = Some((position, yaw, s.t_s));
                self.last_progress_t_s = s.t_s;
            }
        }
        if !self.best_remaining_m.is_finite() {
            self.best_remaining_m = s.remaining_m;
        } else if s.remaining_m < self.best_remaining_m - self.params.progress_m {
            self.best_remaining_m = s.remaining_m;
            self.next = 0;
            self.gave_up = false;
        }
        if self.gave_up {
            return Decision::GiveUp;
        }
        if let Some(active) = self.active {
            if let Some(d) = self.continue_active(active, s, false) {
                return d;
            }
            self.active = None;
            // The local planner gets a full period to make progress from here.
            self.last_progress_t_s = s.t_s;
            return Decision::Drive;
        }
        if self.waiting_for_moving(s)
            && self
                .anchor
                .is_some_and(|(_, _, moved_t_s)| s.t_s - moved_t_s <= self.params.max_wait_s)
        {
            self.last_progress_t_s = s.t_s;
        }
        if s.t_s - self.last_progress_t_s < self.params.after_s {
            return Decision::Drive;
        }
        let order = self.params.order;
        while let Some(&r) = order.as_slice().get(self.next) {
            self.next += 1;
            self.last_progress_t_s = s.t_s;
            match r {
                Recovery::Replan => {
                    self.counts.add(r);
                    return Decision::Replan;
                }
                Recovery::Rotate => {
                    let Some(target_yaw) = open_heading(s) else {
                        continue;
                    };
                    let turn = wrap_angle(target_yaw - s.state.pose.yaw).abs();
                    let until_t_s = s.t_s + turn / s.limits.max_angular_speed_rad_s + 2.0;
                    self.start(
                        r,
                        Active::Rotate {
                            target_yaw,
                            until_t_s,
                        },
                    );
                }
                Recovery::BackUp => {
                    if s.limits.min_speed_m_s >= 0.0 {
                        continue;
                    }
                    let target = self.back_up_target(s);
                    let until_t_s =
                        s.t_s + 2.0 * self.params.back_up_m / -s.limits.min_speed_m_s + 2.0;
                    self.start(r, Active::BackUp { target, until_t_s });
                }
            }
            if let Some(d) = self.active.and_then(|a| self.continue_active(a, s, true)) {
                return d;
            }
            // Nothing to do (already facing the open heading, no room behind): the next one.
            self.active = None;
        }
        self.gave_up = true;
        Decision::GiveUp
    }

    /// The replanning behaviour found no path. When it was the last behaviour of the list,
    /// nothing is left to try: give up now rather than after another wait.
    pub(crate) fn replan_failed(&mut self) -> bool {
        if self.next >= self.params.order.as_slice().len() {
            self.gave_up = true;
        }
        self.gave_up
    }

    fn start(&mut self, r: Recovery, a: Active) {
        self.counts.add(r);
        self.active = Some(a);
    }

    fn record_trail(&mut self, p: Point2) {
        if self
            .trail
            .back()
            .is_none_or(|&last| last.distance(p) >= TRAIL_STEP_M)
        {
            self.trail.push_back(p);
        }
        let keep = (2.0 * self.params.back_up_m / TRAIL_STEP_M) as usize + 2;
        while self.trail.len() > keep {
            self.trail.pop_front();
        }
    }

    /// The trail point `back_up_m` behind the robot along its trail (or straight behind it when
    /// it has no trail yet).
    fn back_up_target(&self, s: &Situation<'_>) -> Point2 {
        let p = s.state.pose.position();
        let mut along = 0.0;
        let mut prev = p;
        let mut target = None;
        for &q in self.trail.iter().rev() {
            along += prev.distance(q);
            prev = q;
            target = Some(q);
            if along >= self.params.back_up_m {
                break;
            }
        }
        match target {
            Some(q) if along >= 0.25 * self.params.back_up_m => q,
            _ => {
                let yaw = s.state.pose.yaw;
                Point2::new(
                    p.x - self.params.back_up_m * yaw.cos(),
                    p.y - self.params.back_up_m * yaw.sin(),
                )
            }
        }
    }

    fn waiting_for_moving(&self, s: &Situation<'_>) -> bool {
        let p = s.state.pose.position();
        s.moving.iter().any(|o| {
            o.shape.distance_to_point_m(o.position, p) - s.limits.radius_m
                < self.params.wait_for_moving_m
        })
    }

    /// The command of a running behaviour, or `None` when it is over.
    fn continue_active(&self, a: Active, s: &Situation<'_>, started: bool) -> Option<Decision> {
        let st = s.state;
        let l = s.limits;
        match a {
            Active::Rotate {
                target_yaw,
                until_t_s,
            } => {
                let err = wrap_angle(target_yaw - st.pose.yaw);
                if s.t_s >= until_t_s || (err.abs() < ROTATE_TOLERANCE_RAD && st.v_m_s == 0.0) {
                    return None;
                }
                let v = toward(st.v_m_s, 0.0, l.linear_decel_m_s2 * s.dt_s);
                let omega = turn_rate(err, st.omega_rad_s, l, s.dt_s);
                Some(Decision::Command {
                    recovery: Recovery::Rotate,
                    started,
                    v_m_s: v,
                    omega_rad_s: omega,
                })
            }
            Active::BackUp { target, until_t_s } => {
                let p = st.pose.position();
                let dist = p.distance(target);
                let brake = l.linear_decel_m_s2 * s.dt_s;
                if s.t_s >= until_t_s || dist < 0.02 || !room_behind(s) {
                    // Over: brake to rest first, so the local planner starts from a stop (a
                    // robot handed over while reversing would be offered only reversing).
                    if st.v_m_s == 0.0 {
                        return None;
                    }
                    return Some(Decision::Command {
                        recovery: Recovery::BackUp,
                        started,
                        v_m_s: toward(st.v_m_s, 0.0, brake),
                        omega_rad_s: toward(st.omega_rad_s, 0.0, l.angular_accel_rad_s2 * s.dt_s),
                    });
                }
                // Drive the robot's back toward the target: the travel heading is yaw + π.
                let bearing = (target.y - p.y).atan2(target.x - p.x);
                let err = wrap_angle(bearing - (st.pose.yaw + std::f64::consts::PI));
                let omega = turn_rate(err, st.omega_rad_s, l, s.dt_s);
                let v_back = if err.abs() < 0.5 {
                    // Slow enough to stop at the target.
                    -((-l.min_speed_m_s).min((2.0 * l.linear_decel_m_s2 * dist).sqrt()))
                } else {
                    0.0
                };
                let step = if v_back < st.v_m_s {
                    l.linear_accel_m_s2
                } else {
                    l.linear_decel_m_s2
                } * s.dt_s;
                Some(Decision::Command {
                    recovery: Recovery::BackUp,
                    started,
                    v_m_s: toward(st.v_m_s, v_back, step),
                    omega_rad_s: omega,
                })
            }
        }
    }
}

/// `x` moved toward `target` by at most `step`.
pub(crate) fn toward(x: f64, target: f64, step: f64) -> f64 {
    if (target - x).abs() <= step {
        target
    } else {
        x + step * (target - x).signum()
    }
}

/// The turn rate that closes a heading error `err` as fast as the limits allow and comes to rest
/// on it: `sqrt(2 α |err|)` capped at ω_max, changed by at most `α dt` from `omega_now`.
fn turn_rate(err: f64, omega_now: f64, l: &RobotLimits, dt_s: f64) -> f64 {
    let a = l.angular_accel_rad_s2;
    let want = err.signum() * (2.0 * a * err.abs()).sqrt().min(l.max_angular_speed_rad_s);
    // Within one step of the target, aim to land on it.
    let want = if err.abs() < want.abs() * dt_s {
        err / dt_s
    } else {
        want
    };
    toward(omega_now, want, a * dt_s)
}

/// The free run (m, up to `max_m`) of the disc along heading `yaw` from `p`, keeping at least
/// `keep_m` clearance: sphere tracing on the exact clearance (a point at clearance c lets the
/// centre move `c - keep` before it can get closer than `keep`).
fn free_run_m(clearance: &ClearanceMap, p: Point2, yaw: f64, keep_m: f64, max_m: f64) -> f64 {
    let (c, s) = (yaw.cos(), yaw.sin());
    let min_step = 0.25 * clearance.resolution_m().min(0.02);
    let mut t = 0.0;
    while t < max_m {
        let q = Point2::new(p.x + t * c, p.y + t * s);
        let room = clearance.point_clearance_m(q) - keep_m;
        if room < 0.0 {
            return t;
        }
        t += room.max(min_step);
    }
    max_m
}

/// The heading to turn to: among the headings the disc can drive [`OPEN_RADII`] radii along
/// (keeping the clearance margin, or at least the clearance it has now), the one nearest the
/// direction of `toward`; with none open, the most open. `None` when the robot already faces it.
fn open_heading(s: &Situation<'_>) -> Option<f64> {
    let p = s.state.pose.position();
    let l = s.limits;
    let now = s.clearance.point_clearance_m(p);
    let keep = (l.radius_m + l.clearance_margin_m).min(now).max(l.radius_m);
    let open = (OPEN_RADII * l.radius_m).max(0.3);
    let goal_dir = (s.toward.y - p.y).atan2(s.toward.x - p.x);
    let mut best_open: Option<(f64, f64)> = None; // (|offset from goal|, yaw)
    let mut most: (f64, f64) = (-1.0, goal_dir); // (run, yaw)
    for k in 0..HEADINGS {
        let yaw = wrap_angle(goal_dir + std::f64::consts::TAU * k as f64 / HEADINGS as f64);
        let run = free_run_m(s.clearance, p, yaw, keep, open);
        let off = wrap_angle(yaw - goal_dir).abs();
        if run >= open && best_open.is_none_or(|(o, _)| off < o) {
            best_open = Some((off, yaw));
        }
        if run > most.0 {
            most = (run, yaw);
        }
    }
    let target = best_open.map_or(most.1, |(_, y)| y);
    (wrap_angle(target - s.state.pose.yaw).abs() >= ROTATE_TOLERANCE_RAD).then_some(target)
}

/// True when the robot can reverse one more period and still brake without its disc coming
/// closer to a known obstacle than it is now (nor than the radius), with no tracked obstacle
/// within the margin of that stretch now or a second from now.
fn room_behind(s: &Situation<'_>) -> bool {
    let st = s.state;
    let l = s.limits;
    let p = st.pose.position();
    let speed = -l.min_speed_m_s;
    let reach = speed * s.dt_s + speed * speed / (2.0 * l.linear_decel_m_s2) + 0.02;
    let back = Point2::new(
        p.x - reach * st.pose.yaw.cos(),
        p.y - reach * st.pose.yaw.sin(),
    );
    let now = s.clearance.point_clearance_m(p);
    let keep = (l.radius_m + l.clearance_margin_m).min(now).max(l.radius_m);
    // Back the way it faces; the trail steering turns it only slowly, so the straight stretch
    // behind is the one it enters.
    if s.clearance.segment_clearance_within_m(p, back, keep - 1e-9) < keep - 1e-9 {
        return false;
    }
    let gap = l.radius_m + l.clearance_margin_m;
    s.moving.iter().all(|o| {
        let later = Point2::new(
            o.position.x + o.velocity_m_s.x,
            o.position.y + o.velocity_m_s.y,
        );
        o.shape.distance_to_segment_m(o.position, p, back) > gap
            && o.shape.distance_to_segment_m(later, p, back) > gap
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn list_rejects_duplicates_and_round_trips() {
        assert!(RecoveryList::new(&[Recovery::Rotate, Recovery::Rotate]).is_err());
        let l = RecoveryList::new(&[Recovery::Replan, Recovery::Rotate]).unwrap();
        assert_eq!(l.as_slice(), &[Recovery::Replan, Recovery::Rotate]);
        let json = serde_json::to_string(&l).unwrap();
        assert_eq!(json, r#"["replan","rotate"]"#);
        let back: RecoveryList = serde_json::from_str(&json).unwrap();
        assert_eq!(back, l);
        assert!(serde_json::from_str::<RecoveryList>(r#"["back-up","back-up"]"#).is_err());
    }

    #[test]
    fn turn_rate_respects_limits_and_lands() {
        let l = RobotLimits::paper_simulation();
        let dt = 0.1;
        let mut yaw = 0.0f64;
        let mut w = 0.0;
        for _ in 0..400 {
            let nw = turn_rate(wrap_angle(2.0 - yaw), w, &l, dt);
            assert!((nw - w).abs() <= l.angular_accel_rad_s2 * dt + 1e-12);
            assert!(nw.abs() <= l.max_angular_speed_rad_s + 1e-12);
            w = nw;
            yaw += w * dt;
        }
        assert!((yaw - 2.0).abs() < 0.02, "{yaw}");
    }
}
