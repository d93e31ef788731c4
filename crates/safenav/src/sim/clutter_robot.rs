//! The robot the cluttered-field benches drive (issue 15: `bench clutter`, the clutter
//! scenarios, the clutter benchmark of the DWA cycle): the paper's simulated robot with a 0.2 m
//! disc, 0.5 m/s, 90°/s, 0.5 m/s² both ways and 180°/s². One source for the scenario writer,
//! the benchmarks and the tests.

use crate::local::robot::RobotLimits;
use crate::profile::Profile;

/// The clutter robot's disc radius (m): the generator's
/// [`ClutterParams::robot_radius_m`](crate::ClutterParams::robot_radius_m) default.
pub const CLUTTER_ROBOT_RADIUS_M: f64 = 0.2;
/// Its top speed (m/s).
pub const CLUTTER_ROBOT_MAX_SPEED_M_S: f64 = 0.5;
/// Its top turn rate (°/s).
pub const CLUTTER_ROBOT_MAX_OMEGA_DEG_S: f64 = 90.0;
/// Its linear acceleration and braking (m/s²).
pub const CLUTTER_ROBOT_ACCEL_M_S2: f64 = 0.5;
/// Its angular acceleration (°/s²).
pub const CLUTTER_ROBOT_OMEGA_ACCEL_DEG_S2: f64 = 180.0;

/// The clutter robot's limits in `profile`, as a clutter scenario builds them (the paper
/// simulation's limits, these overrides, then the profile's reverse speed and margin, which
/// follow the overridden top speed).
pub fn clutter_robot_limits(profile: Profile) -> RobotLimits {
    let mut limits = RobotLimits::paper_simulation();
    limits.radius_m = CLUTTER_ROBOT_RADIUS_M;
    limits.max_speed_m_s = CLUTTER_ROBOT_MAX_SPEED_M_S;
    limits.max_angular_speed_rad_s = CLUTTER_ROBOT_MAX_OMEGA_DEG_S.to_radians();
    limits.linear_accel_m_s2 = CLUTTER_ROBOT_ACCEL_M_S2;
    limits.linear_decel_m_s2 = CLUTTER_ROBOT_ACCEL_M_S2;
    limits.angular_accel_rad_s2 = CLUTTER_ROBOT_OMEGA_ACCEL_DEG_S2.to_radians();
    limits.with_profile(profile)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_clutter_robot_is_the_generators_disc_and_valid() {
        assert_eq!(
            CLUTTER_ROBOT_RADIUS_M,
            crate::ClutterParams::default().robot_radius_m
        );
        for profile in Profile::ALL {
            let l = clutter_robot_limits(profile);
            l.validate().unwrap();
            assert_eq!(l.max_speed_m_s, 0.5);
        }
        // The safenav profile's reverse speed follows the overridden top speed.
        let s = clutter_robot_limits(Profile::Safenav);
        assert!(s.min_speed_m_s < 0.0 && s.min_speed_m_s > -0.5);
    }
}
