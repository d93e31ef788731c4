//! After-the-fact checks of a finished run, for soak tests: everything [`simulate`] promises,
//! re-derived from what it recorded, so a bug in the loop's own bookkeeping shows up too.
//!
//! [`simulate`]: crate::simulate

use crate::geometry::Point2;
use crate::sim::config::SimConfig;
use crate::sim::outcome::SimOutcome;
use crate::sim::result::SimResult;

/// For a controller with recovery behaviours (`recovers`): a `Stuck` outcome must be the
/// controller's own, after every behaviour was tried ([`SimResult::gave_up`]); a stuck run of
/// the simulator's no-motion rule means the robot stood still while a behaviour that might have
/// freed it (turning in place, backing up) was never tried. The message, or `None`.
pub fn audit_stuck(result: &SimResult, recovers: bool) -> Option<String> {
    match result.outcome {
        SimOutcome::Stuck { t_s } if recovers && !result.gave_up => Some(format!(
            "t = {t_s:.3} s: stuck by the no-motion rule with recoveries left untried \
             (back-up {}, rotate {}, replan {} so far)",
            result.recoveries.back_up, result.recoveries.rotate, result.recoveries.replan
        )),
        _ => None,
    }
}

/// Slack for float comparisons against limits (relative) and distances (m).
const EPS: f64 = 1e-9;

/// Every broken invariant of `result`, a run of `config` towards `goal`, as messages (the
/// simulator's own recorded violations first). Empty for a sound run. Checks:
/// - the simulator recorded no violation (commands finite and within limits, pose finite, the
///   centre never through a wall);
/// - every trace row is finite and its command within `config`'s limits; time never decreases;
/// - a run not ending in a collision kept the robot disc off every static obstacle
///   (`min_static_clearance_m >= robot_radius_m`) and off every moving one;
/// - `Reached` only within `goal_tolerance_m` of the goal, at the last trace row;
/// - the metrics are finite and non-negative, compute percentiles ordered.
pub fn audit_result(result: &SimResult, config: &SimConfig, goal: Point2) -> Vec<String> {
    let mut out: Vec<String> = result.invariant_violations.clone();
    if result.invariant_violation_count > result.invariant_violations.len() {
        out.push(format!(
            "{} more violations recorded by the simulator",
            result.invariant_violation_count - result.invariant_violations.len()
        ));
    }
    let within = |v: f64, max: f64| v.abs() <= max * (1.0 + EPS);
    let mut last_t = f64::NEG_INFINITY;
    for row in &result.trace {
        let finite = row.t_s.is_finite()
            && row.pose.x.is_finite()
            && row.pose.y.is_finite()
            && row.pose.yaw.is_finite()
            && row.v_m_s.is_finite()
            && row.omega_rad_s.is_finite()
            && !row.clearance_m.is_nan()
            && row.min_dynamic_distance_m.is_none_or(|d| !d.is_nan());
        if !finite {
            out.push(format!(
                "t = {:.3} s: non-finite trace row {row:?}",
                row.t_s
            ));
            break;
        }
        if !within(row.v_m_s, config.max_speed_m_s)
            || !within(row.omega_rad_s, config.max_omega_rad_s)
        {
            out.push(format!(
                "t = {:.3} s: command v {} m/s, omega {} rad/s beyond the limits {} / {}",
                row.t_s, row.v_m_s, row.omega_rad_s, config.max_speed_m_s, config.max_omega_rad_s
            ));
            break;
        }
        if row.t_s < last_t - EPS {
            out.push(format!(
                "t = {:.3} s: time went back from {last_t}",
                row.t_s
            ));
            break;
        }
        last_t = row.t_s;
    }
    let collided = matches!(result.outcome, SimOutcome::Collision { .. });
    if !collided {
        if result.min_static_clearance_m < config.robot_radius_m - EPS {
            out.push(format!(
                "{}: the centre came within {:.4} m of a wall (radius {} m) without a collision",
                result.outcome.name(),
                result.min_static_clearance_m,
                config.robot_radius_m
            ));
        }
        if let Some(d) = result.min_dynamic_distance_m
            && d < config.robot_radius_m - EPS
        {
            out.push(format!(
                "{}: the centre came within {d:.4} m of a moving obstacle without a collision",
                result.outcome.name()
            ));
        }
    }
    if let SimOutcome::Reached { .. } = result.outcome {
        match result.trace.last() {
            Some(last) if last.pose.position().distance(goal) <= config.goal_tolerance_m + 1e-6 => {
            }
            Some(last) => out.push(format!(
                "reached, but the last pose is {:.4} m from the goal (tolerance {} m)",
                last.pose.position().distance(goal),
                config.goal_tolerance_m
            )),
            None => out.push("reached with an empty trace".into()),
        }
    }
    for (name, v) in [
        ("path_length_m", result.path_length_m),
        ("travel_time_s", result.travel_time_s),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            out.push(format!("{name} = {v}"));
        }
    }
    if result.min_static_clearance_m.is_nan() {
        out.push("min_static_clearance_m is NaN".into());
    }
    let c = &result.compute;
    if !(c.p50 <= c.p99 && c.p99 <= c.max) || c.cycles != result.compute_times.len() {
        out.push(format!("compute stats out of order: {c:?}"));
    }
    if let Some(c) = &result.compute_cpu
        && (!(c.p50 <= c.p99 && c.p99 <= c.max)
            || c.cycles != result.compute_times.len()
            || c.cycles != result.compute_cpu_times.len())
    {
        out.push(format!("CPU compute stats out of order: {c:?}"));
    }
    out
}
