//! Planar frames: yaw from a quaternion and 2-D rigid transforms (REP-103: yaw about +z).

use safenav::{Point2, Pose2, wrap_angle};

use crate::error::{InputError, finite};

/// A quaternion's components, as in `geometry_msgs/Quaternion`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quat {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

/// Quaternions shorter than this are refused: they carry no orientation (an all-zero
/// quaternion is a common "unset" value, and normalising it would give NaN).
const MIN_QUAT_NORM: f64 = 1e-6;

impl Quat {
    /// The rotation about +z by `yaw_rad`.
    pub fn from_yaw(yaw_rad: f64) -> Self {
        let h = 0.5 * yaw_rad;
        Self {
            x: 0.0,
            y: 0.0,
            z: h.sin(),
            w: h.cos(),
        }
    }

    /// The yaw (rad, in `(-π, π]`) of this rotation: the heading of its rotated +x axis projected
    /// on the ground plane. Refuses NaN components and a (near) zero quaternion, naming `topic`.
    pub fn yaw_rad(&self, topic: &'static str) -> Result<f64, InputError> {
        finite(topic, "orientation.x", self.x)?;
        finite(topic, "orientation.y", self.y)?;
        finite(topic, "orientation.z", self.z)?;
        finite(topic, "orientation.w", self.w)?;
        let n2 = self.x * self.x + self.y * self.y + self.z * self.z + self.w * self.w;
        if n2.sqrt() < MIN_QUAT_NORM {
            return Err(InputError::Field {
                topic,
                field: "orientation",
                reason: "quaternion has length 0".into(),
            });
        }
        // Standard ZYX yaw; dividing by the norm is unnecessary for atan2 of a scaled pair.
        let siny = 2.0 * (self.w * self.z + self.x * self.y);
        let cosy = n2 - 2.0 * (self.y * self.y + self.z * self.z);
        Ok(wrap_angle(siny.atan2(cosy)))
    }
}

/// A planar rigid transform `parent_from_child`: a point `p` in the child frame is
/// `R(yaw) p + t` in the parent frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform2 {
    /// Translation (m).
    pub x: f64,
    /// Translation (m).
    pub y: f64,
    /// Rotation (rad).
    pub yaw: f64,
}

impl Transform2 {
    /// No motion.
    pub const IDENTITY: Transform2 = Transform2 {
        x: 0.0,
        y: 0.0,
        yaw: 0.0,
    };

    /// A point of the child frame in the parent frame.
    pub fn apply(&self, p: Point2) -> Point2 {
        let (s, c) = self.yaw.sin_cos();
        Point2::new(self.x + c * p.x - s * p.y, self.y + s * p.x + c * p.y)
    }

    /// A pose of the child frame in the parent frame.
    pub fn apply_pose(&self, pose: Pose2) -> Pose2 {
        let p = self.apply(pose.position());
        Pose2::new(p.x, p.y, wrap_angle(pose.yaw + self.yaw))
    }

    /// A velocity vector of the child frame in the parent frame (rotation only).
    pub fn rotate(&self, v: Point2) -> Point2 {
        let (s, c) = self.yaw.sin_cos();
        Point2::new(c * v.x - s * v.y, s * v.x + c * v.y)
    }

    /// `child_from_parent`.
    pub fn inverse(&self) -> Transform2 {
        let (s, c) = self.yaw.sin_cos();
        Transform2 {
            x: -(c * self.x + s * self.y),
            y: -(-s * self.x + c * self.y),
            yaw: wrap_angle(-self.yaw),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn yaw_round_trips_through_a_quaternion() {
        for k in -7..=7 {
            let yaw = k as f64 * PI / 7.5;
            let got = Quat::from_yaw(yaw).yaw_rad("odom").unwrap();
            assert!(wrap_angle(got - yaw).abs() < 1e-12, "{yaw} -> {got}");
        }
    }

    #[test]
    fn unnormalised_quaternion_gives_the_same_yaw() {
        let q = Quat::from_yaw(1.0);
        let scaled = Quat {
            x: 0.0,
            y: 0.0,
            z: 3.0 * q.z,
            w: 3.0 * q.w,
        };
        assert!((scaled.yaw_rad("odom").unwrap() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn nan_and_zero_quaternions_are_refused_by_name() {
        let q = Quat {
            x: 0.0,
            y: 0.0,
            z: f64::NAN,
            w: 1.0,
        };
        let e = q.yaw_rad("odom").unwrap_err().to_string();
        assert!(e.contains("orientation.z"), "{e}");
        let zero = Quat {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 0.0,
        };
        assert!(
            zero.yaw_rad("goal")
                .unwrap_err()
                .to_string()
                .contains("length 0")
        );
    }

    #[test]
    fn transform_and_inverse_compose_to_identity() {
        let t = Transform2 {
            x: 1.5,
            y: -0.5,
            yaw: 0.7,
        };
        let p = Point2::new(0.3, 2.0);
        let back = t.inverse().apply(t.apply(p));
        assert!(back.distance(p) < 1e-12);
        let q = t.apply(Point2::new(1.0, 0.0));
        assert!((q.x - (1.5 + 0.7f64.cos())).abs() < 1e-12);
        assert!((q.y - (-0.5 + 0.7f64.sin())).abs() < 1e-12);
    }
}
