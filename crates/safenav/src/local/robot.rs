//! The robot: its limits, its state, the unicycle model (eq 8), the velocity limits `V_m` (eq 9)
//! and the dynamic window `V_d` (eq 10).

use serde::{Deserialize, Serialize};

use crate::geometry::{Pose2, wrap_angle};
use crate::local::LocalError;

/// The safenav profile's clearance margin (m): 5 cm, a typical localisation error of an indoor
/// robot.
pub const SAFENAV_CLEARANCE_MARGIN_M: f64 = 0.05;

/// The safenav profile's reverse speed, as a fraction of the top speed.
pub const SAFENAV_REVERSE_FRACTION: f64 = 0.25;

/// What the robot can do: speed and acceleration limits and its footprint (a disc).
///
/// Angular deceleration equals `angular_accel_rad_s2` (the paper gives one angular value).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RobotLimits {
    /// Largest linear velocity `v_max` (m/s, >= 0). Paper simulation: 1.0.
    pub max_speed_m_s: f64,
    /// Smallest linear velocity `v_min` (m/s): 0 for a robot that never reverses (the paper's
    /// `[0, v_max]`), negative to allow reversing. Must not exceed `max_speed_m_s`.
    pub min_speed_m_s: f64,
    /// Largest angular speed `ω_max` (rad/s, >= 0); `ω` ranges over `[-ω_max, ω_max]`.
    /// Paper simulation: 20°/s.
    pub max_angular_speed_rad_s: f64,
    /// Linear acceleration `v̇_a` (m/s², > 0): how fast |v| can grow. Paper simulation: 0.2.
    pub linear_accel_m_s2: f64,
    /// Linear deceleration `v̇_b` (m/s², > 0): how fast |v| can shrink (braking). Used by the
    /// dynamic window (eq 10), the braking constraint (eq 11) and the stop-at-goal cap.
    /// Paper simulation: 0.2 (the paper gives one value).
    pub linear_decel_m_s2: f64,
    /// Angular acceleration and deceleration `ω̇_a = ω̇_b` (rad/s², > 0). Paper simulation: 50°/s².
    pub angular_accel_rad_s2: f64,
    /// Radius of the robot's disc footprint (m, > 0). The paper scenarios use 0.05 m (the paper's
    /// robot is a point protected by the safety distance L). Zero is refused:
    /// contact is "clearance < radius", which a point would never meet even inside an obstacle.
    pub radius_m: f64,
    /// The clearance the robot keeps between its footprint and every known obstacle, static or
    /// moving, wherever the map leaves room for it (m, finite, >= 0): the local planner prefers
    /// trajectories that stay this far away and gives the margin up only where no trajectory
    /// keeps it (a gap narrower than the footprint plus two margins). The paper profile uses 0
    /// (the paper has no such margin); the safenav profile 0.05 ([`RobotLimits::with_profile`]).
    #[serde(default)]
    pub clearance_margin_m: f64,
}

impl RobotLimits {
    /// The simulated robot of section 5.1: v in [0, 1] m/s, |ω| <= 20°/s, 0.2 m/s² (accel and
    /// decel), 50°/s², radius 0.05 m.
    pub fn paper_simulation() -> Self {
        Self {
            max_speed_m_s: 1.0,
            min_speed_m_s: 0.0,
            max_angular_speed_rad_s: 20f64.to_radians(),
            linear_accel_m_s2: 0.2,
            linear_decel_m_s2: 0.2,
            angular_accel_rad_s2: 50f64.to_radians(),
            radius_m: 0.05,
            clearance_margin_m: 0.0,
        }
    }

    /// The ROS robot of section 5.2: v in [0, 0.6] m/s, |ω| <= 0.3 rad/s.
    ///
    /// The paper gives neither accelerations nor a footprint for it; these are our choices:
    /// 0.5 m/s² linear (accel and decel: full speed in 1.2 s, a 0.36 m stop from 0.6 m/s),
    /// 1.0 rad/s² angular, and a 0.2 m radius (the paper's safety distance L, taken as the
    /// radius of a round robot).
    pub fn paper_ros_experiment() -> Self {
        Self {
            max_speed_m_s: 0.6,
            min_speed_m_s: 0.0,
            max_angular_speed_rad_s: 0.3,
            linear_accel_m_s2: 0.5,
            linear_decel_m_s2: 0.5,
            angular_accel_rad_s2: 1.0,
            radius_m: 0.2,
            clearance_margin_m: 0.0,
        }
    }

    /// These limits with the profile's defaults for the fields the paper leaves open: the paper
    /// profile keeps `min_speed_m_s` and `clearance_margin_m` as they are; the safenav profile
    /// keeps a 5 cm margin and lets a robot that was set never to
    /// reverse back up at a quarter of its top speed (`SAFENAV_REVERSE_FRACTION`), which a
    /// differential-drive robot can do and which is its way out when a moving obstacle comes at
    /// it or a sensed obstacle closes the way ahead.
    pub fn with_profile(mut self, profile: crate::profile::Profile) -> Self {
        if profile == crate::profile::Profile::Safenav {
            self.clearance_margin_m = SAFENAV_CLEARANCE_MARGIN_M;
            if self.min_speed_m_s == 0.0 {
                self.min_speed_m_s = -SAFENAV_REVERSE_FRACTION * self.max_speed_m_s;
            }
        }
        self
    }

    /// Checks every field, naming the first bad one: NaN or infinite values, negative speeds,
    /// non-positive accelerations or radius, `min_speed_m_s > max_speed_m_s`.
    pub fn validate(&self) -> Result<(), LocalError> {
        finite("min_speed_m_s", self.min_speed_m_s)?;
        non_negative("max_speed_m_s", self.max_speed_m_s)?;
        non_negative("max_angular_speed_rad_s", self.max_angular_speed_rad_s)?;
        positive("linear_accel_m_s2", self.linear_accel_m_s2)?;
        positive("linear_decel_m_s2", self.linear_decel_m_s2)?;
        positive("angular_accel_rad_s2", self.angular_accel_rad_s2)?;
        positive("radius_m", self.radius_m)?;
        non_negative("clearance_margin_m", self.clearance_margin_m)?;
        if self.min_speed_m_s > self.max_speed_m_s {
            return Err(LocalError::MinAboveMax {
                min_name: "min_speed_m_s",
                min: self.min_speed_m_s,
                max_name: "max_speed_m_s",
                max: self.max_speed_m_s,
            });
        }
        Ok(())
    }

    /// `V_m` (eq 9): `[v_min, v_max] x [-ω_max, ω_max]`.
    pub fn velocity_limits(&self) -> VelocityWindow {
        VelocityWindow {
            v_min_m_s: self.min_speed_m_s,
            v_max_m_s: self.max_speed_m_s,
            omega_min_rad_s: -self.max_angular_speed_rad_s,
            omega_max_rad_s: self.max_angular_speed_rad_s,
        }
    }

    /// `V_d` (eq 10): the velocities reachable from `(v, ω)` within one control period
    /// `period_s`, not yet clipped to `V_m`.
    ///
    /// Linear: |v| grows at most at `linear_accel_m_s2` and shrinks at most at
    /// `linear_decel_m_s2`, so for `v > 0` the window is `[v - v̇_b T, v + v̇_a T]` (eq 10 as
    /// written), for `v < 0` it is `[v - v̇_a T, v + v̇_b T]`, and for `v = 0` it is
    /// `[-v̇_a T, v̇_a T]`. Angular: `[ω - ω̇ T, ω + ω̇ T]`.
    pub fn dynamic_window(&self, v_m_s: f64, omega_rad_s: f64, period_s: f64) -> VelocityWindow {
        let (up, down) = if v_m_s > 0.0 {
            (self.linear_accel_m_s2, self.linear_decel_m_s2)
        } else if v_m_s < 0.0 {
            (self.linear_decel_m_s2, self.linear_accel_m_s2)
        } else {
            (self.linear_accel_m_s2, self.linear_accel_m_s2)
        };
        let dw = self.angular_accel_rad_s2 * period_s;
        VelocityWindow {
            v_min_m_s: v_m_s - down * period_s,
            v_max_m_s: v_m_s + up * period_s,
            omega_min_rad_s: omega_rad_s - dw,
            omega_max_rad_s: omega_rad_s + dw,
        }
    }

    /// `V_m ∩ V_d`: the velocities the robot may be commanded next (eqs 9-10).
    ///
    /// When the intersection is empty on an axis (the current velocity lies outside `V_m` by
    /// more than one period of acceleration), that axis collapses to the single value of `V_d`
    /// nearest to `V_m`: the robot brakes as hard as it can toward its limits.
    pub fn reachable_window(&self, state: &RobotState, period_s: f64) -> VelocityWindow {
        let m = self.velocity_limits();
        let d = self.dynamic_window(state.v_m_s, state.omega_rad_s, period_s);
        let (v_lo, v_hi) = intersect(m.v_min_m_s, m.v_max_m_s, d.v_min_m_s, d.v_max_m_s);
        let (w_lo, w_hi) = intersect(
            m.omega_min_rad_s,
            m.omega_max_rad_s,
            d.omega_min_rad_s,
            d.omega_max_rad_s,
        );
        VelocityWindow {
            v_min_m_s: v_lo,
            v_max_m_s: v_hi,
            omega_min_rad_s: w_lo,
            omega_max_rad_s: w_hi,
        }
    }
}

impl Default for RobotLimits {
    fn default() -> Self {
        Self::paper_simulation()
    }
}

/// `[a, b] ∩ [c, d]`, or the point of `[c, d]` nearest to `[a, b]` when they are disjoint.
fn intersect(a: f64, b: f64, c: f64, d: f64) -> (f64, f64) {
    let lo = a.max(c);
    let hi = b.min(d);
    if lo <= hi {
        (lo, hi)
    } else if d < a {
        (d, d)
    } else {
        (c, c)
    }
}

pub(crate) fn finite(name: &'static str, value: f64) -> Result<(), LocalError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(LocalError::InvalidParameter {
            name,
            value,
            reason: "must be finite",
        })
    }
}

pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<(), LocalError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(LocalError::InvalidParameter {
            name,
            value,
            reason: "must be finite and >= 0",
        })
    }
}

pub(crate) fn positive(name: &'static str, value: f64) -> Result<(), LocalError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(LocalError::InvalidParameter {
            name,
            value,
            reason: "must be finite and > 0",
        })
    }
}

/// A rectangle of velocities `[v_min, v_max] x [ω_min, ω_max]` (`V_m`, `V_d` or their
/// intersection).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct VelocityWindow {
    /// Lowest linear velocity (m/s).
    pub v_min_m_s: f64,
    /// Highest linear velocity (m/s).
    pub v_max_m_s: f64,
    /// Lowest angular velocity (rad/s).
    pub omega_min_rad_s: f64,
    /// Highest angular velocity (rad/s).
    pub omega_max_rad_s: f64,
}

impl VelocityWindow {
    /// True when `(v, ω)` lies in the window, each bound widened by `tolerance`.
    pub fn contains(&self, v_m_s: f64, omega_rad_s: f64, tolerance: f64) -> bool {
        v_m_s >= self.v_min_m_s - tolerance
            && v_m_s <= self.v_max_m_s + tolerance
            && omega_rad_s >= self.omega_min_rad_s - tolerance
            && omega_rad_s <= self.omega_max_rad_s + tolerance
    }
}

/// The robot's pose and the velocity it is currently moving with.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct RobotState {
    /// Pose in the world frame (m, rad).
    pub pose: Pose2,
    /// Current linear velocity `v_c` (m/s).
    pub v_m_s: f64,
    /// Current angular velocity `ω_c` (rad/s).
    pub omega_rad_s: f64,
}

impl RobotState {
    /// A state from a pose and velocities.
    pub const fn new(pose: Pose2, v_m_s: f64, omega_rad_s: f64) -> Self {
        Self {
            pose,
            v_m_s,
            omega_rad_s,
        }
    }

    /// True when every field is finite.
    pub fn is_finite(&self) -> bool {
        self.pose.x.is_finite()
            && self.pose.y.is_finite()
            && self.pose.yaw.is_finite()
            && self.v_m_s.is_finite()
            && self.omega_rad_s.is_finite()
    }
}

/// One step of the unicycle model, eq 8 read with `cos θ`, `sin θ` (the paper's `cos Δθ` is a
/// typo): explicit Euler with the heading at the START of the step,
///
/// `x += v dt cos θ`, `y += v dt sin θ`, `θ += ω dt` (then wrapped to `(-π, π]`),
///
/// so the robot moves along a straight segment during the step and turns at its end. The new
/// state carries the commanded `(v, ω)`.
pub fn step(state: &RobotState, v_m_s: f64, omega_rad_s: f64, dt_s: f64) -> RobotState {
    let (s, c) = state.pose.yaw.sin_cos();
    RobotState {
        pose: Pose2::new(
            state.pose.x + v_m_s * dt_s * c,
            state.pose.y + v_m_s * dt_s * s,
            wrap_angle(state.pose.yaw + omega_rad_s * dt_s),
        ),
        v_m_s,
        omega_rad_s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_are_valid() {
        RobotLimits::paper_simulation().validate().unwrap();
        RobotLimits::paper_ros_experiment().validate().unwrap();
    }

    #[test]
    fn validate_names_the_bad_field() {
        let mut l = RobotLimits::paper_simulation();
        l.linear_decel_m_s2 = f64::NAN;
        assert!(matches!(
            l.validate(),
            Err(LocalError::InvalidParameter {
                name: "linear_decel_m_s2",
                ..
            })
        ));
        let mut l = RobotLimits::paper_simulation();
        l.radius_m = -0.1;
        assert!(matches!(
            l.validate(),
            Err(LocalError::InvalidParameter {
                name: "radius_m",
                ..
            })
        ));
        let mut l = RobotLimits::paper_simulation();
        l.max_angular_speed_rad_s = f64::INFINITY;
        assert!(matches!(
            l.validate(),
            Err(LocalError::InvalidParameter {
                name: "max_angular_speed_rad_s",
                ..
            })
        ));
        let mut l = RobotLimits::paper_simulation();
        l.min_speed_m_s = 2.0;
        assert!(matches!(
            l.validate(),
            Err(LocalError::MinAboveMax {
                min_name: "min_speed_m_s",
                ..
            })
        ));
        let mut l = RobotLimits::paper_simulation();
        l.min_speed_m_s = -0.5;
        l.validate().unwrap();
    }

    #[test]
    fn dynamic_window_follows_eq_10() {
        let l = RobotLimits::paper_simulation();
        let s = RobotState::new(Pose2::default(), 0.5, 0.1);
        let w = l.reachable_window(&s, 0.1);
        assert!((w.v_min_m_s - 0.48).abs() < 1e-12);
        assert!((w.v_max_m_s - 0.52).abs() < 1e-12);
        let dw = 5f64.to_radians();
        assert!((w.omega_min_rad_s - (0.1 - dw)).abs() < 1e-12);
        assert!((w.omega_max_rad_s - (0.1 + dw)).abs() < 1e-12);
        // Clipped by V_m at rest: v in [0, 0.02].
        let w = l.reachable_window(&RobotState::default(), 0.1);
        assert_eq!(w.v_min_m_s, 0.0);
        assert!((w.v_max_m_s - 0.02).abs() < 1e-12);
        // Beyond the limits: brake as hard as possible.
        let s = RobotState::new(Pose2::default(), 2.0, 0.0);
        let w = l.reachable_window(&s, 0.1);
        assert!((w.v_min_m_s - 1.98).abs() < 1e-12 && w.v_min_m_s == w.v_max_m_s);
    }

    #[test]
    fn step_is_eq_8_with_the_start_heading() {
        let s = RobotState::new(Pose2::new(1.0, 2.0, std::f64::consts::FRAC_PI_2), 0.0, 0.0);
        let n = step(&s, 1.0, 1.0, 0.1);
        assert!((n.pose.x - 1.0).abs() < 1e-12);
        assert!((n.pose.y - 2.1).abs() < 1e-12);
        assert!((n.pose.yaw - (std::f64::consts::FRAC_PI_2 + 0.1)).abs() < 1e-12);
        assert_eq!((n.v_m_s, n.omega_rad_s), (1.0, 1.0));
    }
}
