//! The navigator's side of the recovery behaviours ([`crate::nav::recovery`]): asking them what
//! to do each cycle, and carrying it out (a command, a replan, giving up).

use std::time::Instant;

use crate::geometry::Point2;
use crate::local::robot::RobotState;
use crate::nav::controller::{ControlCommand, NavStatus, Sensed};
use crate::nav::global_plan;
use crate::nav::params::{GlobalChoice, NavigatorParams};
use crate::nav::recovery::{Decision, Recovery, Situation};

use super::Navigator;

impl Navigator {
    /// What the recovery behaviours decide this cycle ([`Decision::Drive`] without them).
    pub(super) fn recovery_decision(
        &mut self,
        state: &RobotState,
        sensed: &Sensed<'_>,
        dt_s: f64,
        position: Point2,
    ) -> Decision {
        let Some(rec) = &mut self.recoveries else {
            return Decision::Drive;
        };
        rec.decide(&Situation {
            t_s: sensed.t_s,
            state,
            dt_s,
            remaining_m: self.route.remaining_m(position),
            toward: self.route.local_goal(),
            clearance: &self.clearance,
            limits: &self.params.limits,
            moving: sensed.moving,
        })
    }

    /// A running rotation or back-up's command.
    pub(super) fn recovery_command(
        &self,
        r: Recovery,
        started: bool,
        v_m_s: f64,
        omega_rad_s: f64,
    ) -> ControlCommand {
        let mut c = ControlCommand::new(v_m_s, omega_rad_s);
        c.info.status = NavStatus::Recovering;
        c.info.recovery = Some(r);
        c.info.local_goal_index = Some(self.route.goal_index());
        c.info.local_goal = Some(self.route.local_goal());
        c.info.replans = self.replans;
        if started {
            c.info.note = Some(format!("recovery: {}", r.name()));
        }
        c
    }

    /// The replanning recovery: plan again from `position` on what was sensed, with a grid
    /// planner always for the robot's disc (a planner for a point robot, traditional A*, may
    /// have led it into a gap it cannot pass); if that fails, without the safety distance's
    /// cost: the clearance asked is relaxed down to the radius, never below. Whether a route was
    /// adopted, and a note saying what happened.
    pub(super) fn recovery_replan(&mut self, position: Point2) -> (bool, String) {
        let t0 = Instant::now();
        let mut params = self.params;
        if let GlobalChoice::Grid(g) = &mut params.global {
            g.radius_limit = true;
        }
        let planned = global_plan::plan(
            &params,
            &self.known,
            &self.clearance,
            self.seen.as_ref(),
            &mut self.plan_buffers,
            position,
            self.goal,
        );
        let result = match planned {
            Ok(None) => (false, "recovery: replan: no global planner".into()),
            Ok(Some(path)) => {
                self.adopt_as(path, false);
                self.learned_since_plan = false;
                self.replans += 1;
                let n = self.route.waypoints().len();
                (true, format!("recovery: replan ({n} waypoints)"))
            }
            Err(e) => self.relaxed_replan(&params, position, &e.to_string()),
        };
        self.global_planning_time += t0.elapsed();
        result
    }

    /// The replan of the grid planners without the safety cost (the clearance the path keeps
    /// relaxed to the radius), after `first_error` with it.
    fn relaxed_replan(
        &mut self,
        params: &NavigatorParams,
        position: Point2,
        first_error: &str,
    ) -> (bool, String) {
        let GlobalChoice::Grid(mut g) = params.global else {
            return (false, format!("recovery: replan failed: {first_error}"));
        };
        g.safety_matrix = None;
        let mut relaxed = *params;
        relaxed.global = GlobalChoice::Grid(g);
        match global_plan::plan(
            &relaxed,
            &self.known,
            &self.clearance,
            self.seen.as_ref(),
            &mut self.plan_buffers,
            position,
            self.goal,
        ) {
            Ok(Some(path)) => {
                self.adopt_as(path, false);
                self.learned_since_plan = false;
                self.replans += 1;
                let n = self.route.waypoints().len();
                (
                    true,
                    format!(
                        "recovery: replan without the safety cost ({n} waypoints; {first_error} with it)"
                    ),
                )
            }
            Ok(None) => (false, format!("recovery: replan failed: {first_error}")),
            Err(e2) => (
                false,
                format!("recovery: replan failed: {first_error}; without the safety cost: {e2}"),
            ),
        }
    }

    /// Every recovery was tried without progress: brake to rest and report [`NavStatus::Stuck`].
    pub(super) fn give_up(&self, state: &RobotState, dt_s: f64) -> ControlCommand {
        let mut c = self.arrived(state, dt_s);
        c.info.status = NavStatus::Stuck;
        c.info.local_goal = Some(self.route.local_goal());
        c.info.note = Some("stuck: no progress after every recovery behaviour".into());
        c
    }
}
