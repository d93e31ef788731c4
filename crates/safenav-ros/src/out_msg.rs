//! safenav -> ROS messages: `nav_msgs/Path` for plans, `geometry_msgs/Twist` for commands.

use safenav::{Point2, Pose2};

use crate::geometry::Quat;
use crate::msgs::{geometry_msgs, nav_msgs, std_msgs};

/// The ROS time of now (the wall clock; zero if it is before 1970 or after 2038).
pub fn now_stamp() -> roslibrust::codegen::integral_types::Time {
    std::time::SystemTime::now().try_into().unwrap_or_default()
}

/// A header in `frame_id` stamped now.
pub fn header(frame_id: &str) -> std_msgs::Header {
    std_msgs::Header {
        seq: 0,
        stamp: now_stamp(),
        frame_id: frame_id.to_string(),
    }
}

/// A pose message.
pub fn pose_msg(p: Pose2) -> geometry_msgs::Pose {
    let q = Quat::from_yaw(p.yaw);
    geometry_msgs::Pose {
        position: geometry_msgs::Point {
            x: p.x,
            y: p.y,
            z: 0.0,
        },
        orientation: geometry_msgs::Quaternion {
            x: q.x,
            y: q.y,
            z: q.z,
            w: q.w,
        },
    }
}

/// A path through `poses` in `frame_id`.
pub fn path_of_poses(frame_id: &str, poses: &[Pose2]) -> nav_msgs::Path {
    let h = header(frame_id);
    nav_msgs::Path {
        poses: poses
            .iter()
            .map(|&p| geometry_msgs::PoseStamped {
                header: h.clone(),
                pose: pose_msg(p),
            })
            .collect(),
        header: h,
    }
}

/// A path through `points`, each pose heading for the next point (the last keeps the
/// previous heading), as rviz draws a plan.
pub fn path_of_points(frame_id: &str, points: &[Point2]) -> nav_msgs::Path {
    let mut yaw = 0.0;
    let poses: Vec<Pose2> = points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            if let Some(n) = points.get(i + 1)
                && n.distance(*p) > 0.0
            {
                yaw = (n.y - p.y).atan2(n.x - p.x);
            }
            Pose2::new(p.x, p.y, yaw)
        })
        .collect();
    path_of_poses(frame_id, &poses)
}

/// A planar velocity command.
pub fn twist(v_m_s: f64, omega_rad_s: f64) -> geometry_msgs::Twist {
    geometry_msgs::Twist {
        linear: geometry_msgs::Vector3 {
            x: v_m_s,
            y: 0.0,
            z: 0.0,
        },
        angular: geometry_msgs::Vector3 {
            x: 0.0,
            y: 0.0,
            z: omega_rad_s,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plan_poses_head_for_the_next_point() {
        let p = path_of_points(
            "map",
            &[
                Point2::new(0.0, 0.0),
                Point2::new(0.0, 1.0),
                Point2::new(1.0, 1.0),
            ],
        );
        assert_eq!(p.poses.len(), 3);
        assert_eq!(p.header.frame_id, "map");
        let yaw = |i: usize| {
            let q = &p.poses[i].pose.orientation;
            Quat {
                x: q.x,
                y: q.y,
                z: q.z,
                w: q.w,
            }
            .yaw_rad("plan")
            .unwrap()
        };
        assert!((yaw(0) - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!(yaw(1).abs() < 1e-12 && yaw(2).abs() < 1e-12);
        assert_eq!(p.poses[2].pose.position.x, 1.0);
    }
}
