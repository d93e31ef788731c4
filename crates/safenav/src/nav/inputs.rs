//! The navigator's input checks: every number it is handed is finite before it is used, and a
//! bad one is named in the error (the robot must stop, never drive on it).

use crate::geometry::Point2;
use crate::local::robot::RobotState;
use crate::nav::controller::Sensed;
use crate::nav::error::NavError;

/// A finite point, or [`NavError::InvalidInput`] naming it.
pub(crate) fn check_point(name: &'static str, p: Point2) -> Result<(), NavError> {
    for (axis, v) in [("x", p.x), ("y", p.y)] {
        if !v.is_finite() {
            return Err(NavError::InvalidInput {
                name: format!("{name}.{axis}"),
                value: v,
                reason: "must be a finite number",
            });
        }
    }
    Ok(())
}

/// Every per-cycle number finite, `dt_s` positive.
pub(crate) fn check_inputs(
    state: &RobotState,
    sensed: &Sensed<'_>,
    dt_s: f64,
) -> Result<(), NavError> {
    let invalid = |name: String, value: f64, reason| NavError::InvalidInput {
        name,
        value,
        reason,
    };
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return Err(invalid("dt_s".into(), dt_s, "must be a finite number > 0"));
    }
    for (name, v) in [
        ("t_s", sensed.t_s),
        ("state.pose.x", state.pose.x),
        ("state.pose.y", state.pose.y),
        ("state.pose.yaw", state.pose.yaw),
        ("state.v_m_s", state.v_m_s),
        ("state.omega_rad_s", state.omega_rad_s),
    ] {
        if !v.is_finite() {
            return Err(invalid(name.into(), v, "must be a finite number"));
        }
    }
    for (i, (a, b)) in sensed.free_segments.iter().enumerate() {
        for (end, p) in [("0", a), ("1", b)] {
            for (axis, v) in [("x", p.x), ("y", p.y)] {
                if !v.is_finite() {
                    return Err(invalid(
                        format!("free_segments[{i}].{end}.{axis}"),
                        v,
                        "must be a finite number",
                    ));
                }
            }
        }
    }
    if let Some(r) = sensed.clear_within_m
        && (r.is_nan() || r < 0.0)
    {
        return Err(invalid(
            "clear_within_m".into(),
            r,
            "must be a number >= 0 (or +inf)",
        ));
    }
    for (i, o) in sensed.moving.iter().enumerate() {
        for (field, v) in [
            ("position_m.x", o.position.x),
            ("position_m.y", o.position.y),
            ("velocity_m_s.x", o.velocity_m_s.x),
            ("velocity_m_s.y", o.velocity_m_s.y),
        ] {
            if !v.is_finite() {
                return Err(invalid(
                    format!("moving[{i}].{field}"),
                    v,
                    "must be a finite number",
                ));
            }
        }
    }
    Ok(())
}
