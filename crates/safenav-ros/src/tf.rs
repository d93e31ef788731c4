//! The `map -> odom` transform from `/tf` (`tf2_msgs/TFMessage`).
//!
//! A localisation node (amcl, a SLAM node) publishes `map -> odom`; without one, the odometry
//! frame IS the map frame (a fake robot, a robot started at the map's origin), and the node uses
//! the identity and says so once in its log. Only a direct `map -> odom` edge is read: chains
//! through other frames are not composed (documented limit).

use crate::error::{InputError, finite};
use crate::geometry::{Quat, Transform2};
use crate::msgs::tf2_msgs;

/// The newest `parent -> child` transform in `msg`, if it has one (frame names compared without
/// a leading `/`). A present but non-finite transform is an error.
pub fn find_transform(
    msg: &tf2_msgs::TFMessage,
    parent: &str,
    child: &str,
) -> Result<Option<Transform2>, InputError> {
    let strip = |s: &str| s.trim_start_matches('/').to_string();
    let (parent, child) = (strip(parent), strip(child));
    let mut found = None;
    for t in &msg.transforms {
        if strip(&t.header.frame_id) == parent && strip(&t.child_frame_id) == child {
            let tr = &t.transform.translation;
            let r = &t.transform.rotation;
            let x = finite("tf", "transform.translation.x", tr.x)?;
            let y = finite("tf", "transform.translation.y", tr.y)?;
            let yaw = Quat {
                x: r.x,
                y: r.y,
                z: r.z,
                w: r.w,
            }
            .yaw_rad("tf")?;
            found = Some(Transform2 { x, y, yaw });
        }
    }
    Ok(found)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::msgs::geometry_msgs;

    fn edge(parent: &str, child: &str, x: f64, yaw: f64) -> geometry_msgs::TransformStamped {
        let mut t = geometry_msgs::TransformStamped::default();
        t.header.frame_id = parent.into();
        t.child_frame_id = child.into();
        t.transform.translation.x = x;
        let q = Quat::from_yaw(yaw);
        t.transform.rotation.z = q.z;
        t.transform.rotation.w = q.w;
        t
    }

    #[test]
    fn finds_the_map_to_odom_edge_among_others() {
        let msg = tf2_msgs::TFMessage {
            transforms: vec![
                edge("odom", "base_link", 5.0, 0.0),
                edge("/map", "odom", 1.5, 0.3),
            ],
        };
        let t = find_transform(&msg, "map", "odom").unwrap().unwrap();
        assert!((t.x - 1.5).abs() < 1e-12 && (t.yaw - 0.3).abs() < 1e-12);
        assert!(find_transform(&msg, "map", "laser").unwrap().is_none());
    }

    #[test]
    fn non_finite_transform_is_refused() {
        let msg = tf2_msgs::TFMessage {
            transforms: vec![edge("map", "odom", f64::NAN, 0.0)],
        };
        assert!(find_transform(&msg, "map", "odom").is_err());
    }
}
