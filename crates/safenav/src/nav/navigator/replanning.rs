//! Replanning when learned obstacles block the route, in the cycle or between cycles.
//!
//! A replan costs as much as a heavy DWA cycle again (about a million instructions on a
//! cluttered field: the improved A* search, its graph and safety matrix, key nodes). Done inside
//! the cycle it delays that cycle's command; with [`NavigatorParams::replan_between_cycles`] the
//! cycle that finds the route blocked only asks for the replan and drives on the current route
//! (its local planner already avoids what was sensed), and the replan runs after the command
//! was sent ([`Navigator::between_cycles`]), as Nav2's planner server runs beside its controller.
//! The next cycle drives on the new route and reports it.
//!
//! [`NavigatorParams::replan_between_cycles`]: crate::NavigatorParams::replan_between_cycles

use std::time::Instant;

use crate::geometry::Point2;
use crate::nav::controller::{BetweenCycles, NavStatus};
use crate::nav::cpu_clock;
use crate::nav::params::GlobalChoice;

use super::Navigator;

/// A replan asked for by a cycle, to run between cycles.
#[derive(Debug, Clone, Copy)]
pub(super) struct PendingReplan {
    /// Where the robot was when the cycle asked (the plan starts there).
    from: Point2,
}

impl Navigator {
    /// Progress bookkeeping, and a replan from `position` when obstacles the map did not show
    /// block the route and the robot made no progress for [`NavigatorParams::replan_after_s`]
    /// (at once with [`NavigatorParams::replan_when_blocked`]); asked for, not run, with
    /// [`NavigatorParams::replan_between_cycles`]. A replan run between cycles is reported here,
    /// by the first cycle that drives on its route.
    ///
    /// [`NavigatorParams::replan_after_s`]: crate::NavigatorParams::replan_after_s
    /// [`NavigatorParams::replan_when_blocked`]: crate::NavigatorParams::replan_when_blocked
    /// [`NavigatorParams::replan_between_cycles`]: crate::NavigatorParams::replan_between_cycles
    pub(super) fn replan_if_blocked(
        &mut self,
        t_s: f64,
        position: Point2,
        goal_distance_m: f64,
    ) -> (NavStatus, Option<String>) {
        let done = self.replan_done.take();
        let asked = self.replan_check(t_s, position, goal_distance_m);
        match (done, asked) {
            (Some((status, note)), (NavStatus::Driving, asked)) => {
                let note = match asked {
                    Some(a) => format!("{note}; {a}"),
                    None => note,
                };
                (status, Some(note))
            }
            (_, asked) => asked,
        }
    }

    /// [`Navigator::replan_if_blocked`] without the report of a replan run between cycles.
    fn replan_check(
        &mut self,
        t_s: f64,
        position: Point2,
        goal_distance_m: f64,
    ) -> (NavStatus, Option<String>) {
        if goal_distance_m < self.best_goal_distance_m - 0.05 {
            self.best_goal_distance_m = goal_distance_m;
            self.last_progress_t_s = t_s;
        }
        let Some(after) = self.params.replan_after_s else {
            return (NavStatus::Driving, None);
        };
        if matches!(self.params.global, GlobalChoice::None)
            || !self.learned_since_plan
            || (t_s - self.last_progress_t_s < after && !self.params.replan_when_blocked)
            || !self
                .route
                .blocked_on_known(&self.clearance, position, self.params.limits.radius_m)
        {
            return (NavStatus::Driving, None);
        }
        self.last_progress_t_s = t_s;
        if self.params.replan_between_cycles {
            self.pending_replan = Some(PendingReplan { from: position });
            return (
                NavStatus::Driving,
                Some("route blocked: replanning between cycles".into()),
            );
        }
        self.replan_from(position)
    }

    /// Replans from `from` on the known map; the status and note that report it.
    fn replan_from(&mut self, from: Point2) -> (NavStatus, Option<String>) {
        match self.plan_global(from) {
            Ok(()) => {
                self.replans += 1;
                let n = self.route.waypoints().len();
                (
                    NavStatus::Replanned,
                    Some(format!("replanned ({n} waypoints)")),
                )
            }
            Err(e) => {
                // Retried when something new is learned (or by a recovery), not every cycle:
                // the same map gives the same answer.
                self.learned_since_plan = false;
                (NavStatus::Blocked, Some(format!("replanning failed: {e}")))
            }
        }
    }

    /// The work a cycle left for after its command was sent: the replan it asked for with
    /// [`NavigatorParams::replan_between_cycles`](crate::NavigatorParams::replan_between_cycles),
    /// on the map as that cycle knew it (nothing is learned between cycles). What was done and
    /// its compute time, or `None` when nothing was pending. A host that never calls it gets the replan at the start
    /// of the next [`Navigator::step`], before anything drives on the old route.
    pub fn between_cycles(&mut self) -> Option<BetweenCycles> {
        let pending = self.pending_replan.take()?;
        // The CPU interval nested inside the wall-clock one, as for a cycle.
        let t0 = Instant::now();
        let cpu0 = cpu_clock::thread_cpu_time();
        let (status, note) = self.replan_from(pending.from);
        let note = note.unwrap_or_default();
        self.replan_done = Some((status, note.clone()));
        Some(BetweenCycles {
            compute_cpu_time: cpu_clock::cpu_elapsed(cpu0, cpu_clock::thread_cpu_time()),
            compute_time: t0.elapsed(),
            note,
        })
    }

    /// Forgets a replan asked for and a report not yet given (a new goal or map replans anyway).
    pub(super) fn forget_pending_replan(&mut self) {
        self.pending_replan = None;
        self.replan_done = None;
    }
}
