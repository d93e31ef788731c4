//! The paper's metrics (path length, DNO, search time) plus turns.

use serde::{Deserialize, Serialize};

use crate::clearance::ClearanceMap;
use crate::geometry::Point2;

/// Geometric metrics of a polyline on a map.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PathMetrics {
    /// Length of the polyline (m).
    pub path_length_m: f64,
    /// Distance to the nearest obstacle: the exact minimum over the whole continuous polyline of
    /// the distance to the nearest occupied square or the map's outside (m).
    pub dno_m: f64,
    /// Interior vertices where the heading changes.
    pub turns: usize,
}

impl PathMetrics {
    /// Metrics of `points` (world metres) against `clearance`.
    pub fn of_polyline(points: &[Point2], clearance: &ClearanceMap) -> Self {
        Self {
            path_length_m: path_length_m(points),
            dno_m: clearance.polyline_clearance_m(points),
            turns: turns(points),
        }
    }
}

/// Length of a polyline (m).
pub fn path_length_m(points: &[Point2]) -> f64 {
    points.windows(2).map(|w| w[0].distance(w[1])).sum()
}

/// Interior vertices where the heading changes (repeated points are skipped).
pub fn turns(points: &[Point2]) -> usize {
    let mut dirs: Vec<(f64, f64)> = Vec::with_capacity(points.len());
    for w in points.windows(2) {
        let (dx, dy) = (w[1].x - w[0].x, w[1].y - w[0].y);
        let len = dx.hypot(dy);
        if len > 1e-12 {
            dirs.push((dx / len, dy / len));
        }
    }
    dirs.windows(2)
        .filter(|d| {
            let cross = d[0].0 * d[1].1 - d[0].1 * d[1].0;
            let dot = d[0].0 * d[1].0 + d[0].1 * d[1].1;
            cross.abs() > 1e-9 || dot < 0.0
        })
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turns_and_length() {
        let p = [
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 0.0),
            Point2::new(2.0, 0.0),
            Point2::new(2.0, 1.0),
            Point2::new(2.0, 1.0),
            Point2::new(3.0, 2.0),
        ];
        assert_eq!(turns(&p), 2);
        assert!((path_length_m(&p) - (3.0 + 2f64.sqrt())).abs() < 1e-12);
    }
}
