//! A moving obstacle as the robot's tracker reports it: what the navigator is told each cycle
//! (by the simulator's perfect tracker, or by a driver's own tracker on a real robot).

use serde::{Deserialize, Serialize};

use crate::geometry::Point2;
use crate::shape::ObstacleShape;

/// A tracked moving obstacle at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrackedObstacle {
    /// The track identity: the same obstacle keeps the same id from cycle to cycle (the
    /// navigator remembers where each track turned back).
    pub id: usize,
    /// Its footprint.
    pub shape: ObstacleShape,
    /// Its centre now (world m).
    pub position: Point2,
    /// Its velocity now, as a vector `(vx, vy)` in m/s.
    pub velocity_m_s: Point2,
}

impl TrackedObstacle {
    /// True when every number is finite and the shape is valid.
    pub fn is_finite(&self) -> bool {
        self.position.is_finite() && self.velocity_m_s.is_finite()
    }
}
