//! `nav_msgs/Odometry` -> [`safenav::RobotState`], and `geometry_msgs/PoseStamped` goals.
//!
//! Odometry's pose is in its `header.frame_id` (usually `odom`); its twist in `child_frame_id`
//! (the robot's base), so `twist.linear.x` is the forward speed and `twist.angular.z` the turn
//! rate, exactly safenav's unicycle `(v, ω)`. The node maps the pose into the map frame with the
//! `map -> odom` transform ([`crate::tf`]).

use safenav::{Point2, Pose2, RobotState};

use crate::error::{InputError, finite};
use crate::geometry::{Quat, Transform2};
use crate::msgs::{geometry_msgs, nav_msgs};

/// Yaw of a `geometry_msgs/Quaternion`.
pub fn yaw_of(q: &geometry_msgs::Quaternion, topic: &'static str) -> Result<f64, InputError> {
    Quat {
        x: q.x,
        y: q.y,
        z: q.z,
        w: q.w,
    }
    .yaw_rad(topic)
}

/// The robot state in the odometry frame, or which field is not finite.
pub fn state_in_odom(msg: &nav_msgs::Odometry) -> Result<RobotState, InputError> {
    let p = &msg.pose.pose;
    let x = finite("odom", "pose.pose.position.x", p.position.x)?;
    let y = finite("odom", "pose.pose.position.y", p.position.y)?;
    let yaw = yaw_of(&p.orientation, "odom")?;
    let v = finite("odom", "twist.twist.linear.x", msg.twist.twist.linear.x)?;
    let w = finite("odom", "twist.twist.angular.z", msg.twist.twist.angular.z)?;
    Ok(RobotState::new(Pose2::new(x, y, yaw), v, w))
}

/// The state in the map frame, given `map_from_odom`.
pub fn state_in_map(
    msg: &nav_msgs::Odometry,
    map_from_odom: &Transform2,
) -> Result<RobotState, InputError> {
    let s = state_in_odom(msg)?;
    Ok(RobotState::new(
        map_from_odom.apply_pose(s.pose),
        s.v_m_s,
        s.omega_rad_s,
    ))
}

/// A goal's position in the map frame. The goal's frame must be the map's (`map`, or empty as
/// rviz's default), or the odometry frame, which is mapped with `map_from_odom`.
pub fn goal_in_map(
    msg: &geometry_msgs::PoseStamped,
    map_frame: &str,
    odom_frame: &str,
    map_from_odom: &Transform2,
) -> Result<Point2, InputError> {
    let x = finite("goal", "pose.position.x", msg.pose.position.x)?;
    let y = finite("goal", "pose.position.y", msg.pose.position.y)?;
    let frame = msg.header.frame_id.trim_start_matches('/');
    let p = Point2::new(x, y);
    if frame.is_empty() || frame == map_frame {
        Ok(p)
    } else if frame == odom_frame {
        Ok(map_from_odom.apply(p))
    } else {
        Err(InputError::Field {
            topic: "goal",
            field: "header.frame_id",
            reason: format!("frame {frame:?} is neither {map_frame:?} nor {odom_frame:?}"),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn odom(x: f64, y: f64, yaw: f64, v: f64, w: f64) -> nav_msgs::Odometry {
        let mut m = nav_msgs::Odometry::default();
        m.pose.pose.position.x = x;
        m.pose.pose.position.y = y;
        let q = Quat::from_yaw(yaw);
        m.pose.pose.orientation.z = q.z;
        m.pose.pose.orientation.w = q.w;
        m.twist.twist.linear.x = v;
        m.twist.twist.angular.z = w;
        m
    }

    #[test]
    fn odometry_becomes_a_map_frame_state() {
        let t = Transform2 {
            x: 1.0,
            y: 2.0,
            yaw: std::f64::consts::FRAC_PI_2,
        };
        let s = state_in_map(&odom(1.0, 0.0, 0.25, 0.3, -0.1), &t).unwrap();
        assert!(
            (s.pose.x - 1.0).abs() < 1e-12 && (s.pose.y - 3.0).abs() < 1e-12,
            "{s:?}"
        );
        assert!((s.pose.yaw - (0.25 + std::f64::consts::FRAC_PI_2)).abs() < 1e-12);
        assert_eq!((s.v_m_s, s.omega_rad_s), (0.3, -0.1));
    }

    #[test]
    fn nan_or_infinite_odometry_is_refused_naming_the_field() {
        let e = state_in_odom(&odom(f64::NAN, 0.0, 0.0, 0.0, 0.0)).unwrap_err();
        assert!(e.to_string().contains("pose.pose.position.x"), "{e}");
        let e = state_in_odom(&odom(0.0, 0.0, 0.0, f64::INFINITY, 0.0)).unwrap_err();
        assert!(e.to_string().contains("twist.twist.linear.x"), "{e}");
        let mut m = odom(0.0, 0.0, 0.0, 0.0, 0.0);
        m.pose.pose.orientation.w = f64::NAN;
        assert!(
            state_in_odom(&m)
                .unwrap_err()
                .to_string()
                .contains("orientation.w")
        );
    }

    #[test]
    fn goals_in_map_odom_and_unknown_frames() {
        let mut g = geometry_msgs::PoseStamped::default();
        g.pose.position.x = 2.0;
        g.pose.position.y = 1.0;
        let t = Transform2 {
            x: 0.5,
            y: 0.0,
            yaw: 0.0,
        };
        assert_eq!(
            goal_in_map(&g, "map", "odom", &t).unwrap(),
            Point2::new(2.0, 1.0)
        );
        g.header.frame_id = "/odom".into();
        assert_eq!(
            goal_in_map(&g, "map", "odom", &t).unwrap(),
            Point2::new(2.5, 1.0)
        );
        g.header.frame_id = "base_link".into();
        assert!(goal_in_map(&g, "map", "odom", &t).is_err());
        g.header.frame_id = "map".into();
        g.pose.position.y = f64::NAN;
        assert!(
            goal_in_map(&g, "map", "odom", &t)
                .unwrap_err()
                .to_string()
                .contains("position.y")
        );
    }
}
