//! The safety distance matrix (eqs 4-7): which nodes are risky, and how much that costs.

use serde::{Deserialize, Serialize};

use crate::clearance::ClearanceMap;
use crate::grid::OccupancyGrid;

/// How the safety term `a·S(n)` enters the search.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SafetyCost {
    /// The paper's eq 5, `F' = G + H + a·S`: changes the order of expansion, not carried in `G`.
    Priority,
    /// `a·S` is a cost of entering the node, carried in `G`: the result is optimal for
    /// length + a·(number of risky nodes).
    Accumulated,
}

/// Which nodes count as risky (`S(n) = 1`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SafetyCheck {
    /// The paper: any of the four corner cells of the `d x d` window centred on the node is
    /// occupied or off the map.
    Corners,
    /// safenav: the node's exact clearance is below the safety distance `L` (catches the
    /// obstacles the four corners miss; O(1) per node from the distance transform).
    Clearance,
}

/// Parameters of the safety distance matrix. `a` and `d` are derived from eqs 6-7 unless set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SafetyMatrixParams {
    /// Weight `a` of the term (cells of cost); `None` = eq 6.
    pub weight_a: Option<f64>,
    /// Window size `d` (odd, >= 3 cells); `None` = eq 7.
    pub window_d: Option<usize>,
    /// How the term enters the search.
    pub cost: SafetyCost,
    /// Which nodes are risky.
    pub check: SafetyCheck,
}

/// Eq 6: `a = ceil(sqrt((M/L)^2 + (N/L)^2))`, with `M`, `N` the map's width and height in metres
/// and `L` the safety distance in metres.
pub fn derived_weight_a(grid: &OccupancyGrid, safety_distance_m: f64) -> f64 {
    let m = grid.width_m() / safety_distance_m;
    let n = grid.height_m() / safety_distance_m;
    m.hypot(n).ceil()
}

/// Eq 7, read with `b` as cells per metre: `d = 2·ceil(L / r) + 1`, at least 3.
pub fn derived_window_d(resolution_m: f64, safety_distance_m: f64) -> usize {
    // Capped so that `2 half + 1` cannot overflow for an absurd L / r (a window that large
    // already reaches off any map, so the cap changes no result); NaN gives the minimum, 3.
    let half = (safety_distance_m / resolution_m - 1e-9)
        .ceil()
        .max(1.0)
        .min((usize::MAX / 4) as f64);
    2 * (half as usize) + 1
}

/// `S(n)` for every cell, row-major: 1.0 where risky, else 0.0.
pub(crate) fn risk_map(
    grid: &OccupancyGrid,
    clearance: &ClearanceMap,
    check: SafetyCheck,
    window_d: usize,
    safety_distance_m: f64,
) -> Vec<f64> {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    // A half-window beyond the map's larger side puts every corner off the map already: the
    // cap keeps `x + half` from overflowing for an absurd `window_d` without changing S(n).
    let half = i64::try_from(window_d / 2)
        .unwrap_or(i64::MAX)
        .min(w.max(h) + 1);
    let mut out = vec![0.0; grid.len()];
    for y in 0..h {
        for x in 0..w {
            let risky = match check {
                SafetyCheck::Corners => {
                    [(-half, -half), (half, -half), (-half, half), (half, half)]
                        .iter()
                        .any(|&(dx, dy)| !grid.is_free_signed(x + dx, y + dy))
                }
                SafetyCheck::Clearance => {
                    clearance.values_m()[(y * w + x) as usize] < safety_distance_m
                }
            };
            if risky {
                out[(y * w + x) as usize] = 1.0;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Point2;
    use crate::grid::{Cell, CellState};

    #[test]
    fn absurd_window_and_safety_distance_do_not_overflow() {
        // Regression: `2 * half + 1` and `x + half` overflowed (a panic with overflow checks).
        assert_eq!(derived_window_d(0.2, 1e308) % 2, 1);
        assert_eq!(derived_window_d(0.2, f64::NAN), 3);
        let grid = OccupancyGrid::new(4, 3, 1.0, Point2::default()).unwrap();
        let c = ClearanceMap::new(&grid);
        let s = risk_map(&grid, &c, SafetyCheck::Corners, usize::MAX, 0.2);
        assert!(s.iter().all(|&v| v == 1.0), "every corner is off the map");
    }

    #[test]
    fn derived_parameters() {
        let g = OccupancyGrid::new(20, 20, 0.2, Point2::default()).unwrap();
        // 4 m x 4 m map, L = 0.2 m: sqrt(20^2 + 20^2) = 28.28 -> 29.
        assert_eq!(derived_weight_a(&g, 0.2), 29.0);
        assert_eq!(derived_window_d(0.2, 0.2), 3);
        assert_eq!(derived_window_d(0.05, 0.2), 9);
        assert_eq!(derived_window_d(0.5, 0.2), 3);
    }

    #[test]
    fn corners_miss_what_clearance_catches() {
        let mut g = OccupancyGrid::new(7, 7, 0.2, Point2::default()).unwrap();
        g.set(Cell::new(4, 3), CellState::Occupied).unwrap();
        let c = ClearanceMap::new(&g);
        let corners = risk_map(&g, &c, SafetyCheck::Corners, 3, 0.2);
        let clear = risk_map(&g, &c, SafetyCheck::Clearance, 3, 0.2);
        // (3, 3) has the obstacle straight to its right: not a corner of its 3x3 window.
        assert_eq!(corners[3 * 7 + 3], 0.0);
        assert_eq!(clear[3 * 7 + 3], 1.0);
        // (3, 2) has it at its upper-right corner.
        assert_eq!(corners[2 * 7 + 3], 1.0);
    }
}
