//! The safety distance matrix (eqs 4-7): which nodes are risky, and how much that costs.

use serde::{Deserialize, Serialize};

use crate::clearance::ClearanceMap;
use crate::grid::{Cell, CellRect, OccupancyGrid};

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

/// The half-window of eq 7's `d`, capped: a half-window beyond the map's larger side puts every
/// corner off the map already, so the cap keeps `x + half` from overflowing for an absurd
/// `window_d` without changing S(n).
fn half_window(grid: &OccupancyGrid, window_d: usize) -> i64 {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    i64::try_from(window_d / 2)
        .unwrap_or(i64::MAX)
        .min(w.max(h) + 1)
}

/// `S(n)` of the in-map cell `(x, y)`: 1.0 where risky, else 0.0.
#[inline]
fn risk_at(
    grid: &OccupancyGrid,
    clearance: Option<&ClearanceMap>,
    check: SafetyCheck,
    half: i64,
    safety_distance_m: f64,
    x: i64,
    y: i64,
) -> f64 {
    let risky = match check {
        SafetyCheck::Corners => [(-half, -half), (half, -half), (-half, half), (half, half)]
            .iter()
            .any(|&(dx, dy)| !grid.is_free_signed(x + dx, y + dy)),
        // Without a clearance (callers pass one for this check) every node counts as risky.
        SafetyCheck::Clearance => clearance.is_none_or(|c| {
            c.values_m()[(y * grid.width() as i64 + x) as usize] < safety_distance_m
        }),
    };
    if risky { 1.0 } else { 0.0 }
}

/// `S(n)` for every cell, row-major: 1.0 where risky, else 0.0.
pub(crate) fn risk_map(
    grid: &OccupancyGrid,
    clearance: &ClearanceMap,
    check: SafetyCheck,
    window_d: usize,
    safety_distance_m: f64,
) -> Vec<f64> {
    risk_map_with(grid, Some(clearance), check, window_d, safety_distance_m)
}

/// [`risk_map`] where the clearance may be absent (the `corners` check does not read it).
fn risk_map_with(
    grid: &OccupancyGrid,
    clearance: Option<&ClearanceMap>,
    check: SafetyCheck,
    window_d: usize,
    safety_distance_m: f64,
) -> Vec<f64> {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let half = half_window(grid, window_d);
    let mut out = vec![0.0; grid.len()];
    for y in 0..h {
        for x in 0..w {
            out[(y * w + x) as usize] =
                risk_at(grid, clearance, check, half, safety_distance_m, x, y);
        }
    }
    out
}

/// The cells whose `S(n)` can change when `added` become occupied and the clearance changes
/// inside `clearance_changed` (as returned by [`ClearanceMap::add_obstacle_cells`]): the
/// clearance box for the `clearance` check; for `corners`, every cell that has an added cell as
/// one of its four window corners, i.e. the added cells' box grown by the half-window.
pub(crate) fn risk_region(
    grid: &OccupancyGrid,
    check: SafetyCheck,
    window_d: usize,
    added: &[Cell],
    clearance_changed: Option<CellRect>,
) -> Option<CellRect> {
    match check {
        SafetyCheck::Clearance => clearance_changed,
        SafetyCheck::Corners => {
            let half = usize::try_from(half_window(grid, window_d)).unwrap_or(usize::MAX);
            added
                .iter()
                .filter(|c| grid.contains(**c))
                .map(|&c| CellRect::of_cell(c))
                .reduce(CellRect::union)
                .map(|r| r.expanded(half, grid.width(), grid.height()))
        }
    }
}

/// Recomputes `S(n)` for every cell of `region` from the grid and clearance after a change and
/// hands each `(cell, S)` to `write` (e.g. into a map built by [`risk_map`] with the same
/// parameters, which then equals a rebuild). Cost O(area of `region`).
pub(crate) fn update_risk_map(
    grid: &OccupancyGrid,
    clearance: Option<&ClearanceMap>,
    check: SafetyCheck,
    window_d: usize,
    safety_distance_m: f64,
    region: CellRect,
    mut write: impl FnMut(Cell, f64),
) {
    let half = half_window(grid, window_d);
    let w = grid.width();
    let x1 = region.max.x.min(w.saturating_sub(1));
    let y1 = region.max.y.min(grid.height().saturating_sub(1));
    for y in region.min.y..=y1 {
        for x in region.min.x..=x1 {
            let s = risk_at(
                grid,
                clearance,
                check,
                half,
                safety_distance_m,
                x as i64,
                y as i64,
            );
            write(Cell::new(x, y), s);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Point2;
    use crate::grid::CellState;
    use proptest::prelude::*;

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

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(150))]
        /// The incremental risk update over `risk_region` equals a full rebuild, both checks.
        #[test]
        fn incremental_risk_equals_rebuild(
            w in 1usize..30,
            h in 1usize..30,
            density in 0.0f64..0.4,
            d in prop::sample::select(vec![3usize, 5, 7, 11, 41]),
            l in prop::sample::select(vec![0.05f64, 0.2, 0.35, 1.0]),
            seed in any::<u64>(),
            batch in prop::collection::vec((0usize..30, 0usize..30), 0..8),
        ) {
            let mut state = seed | 1;
            let mut next = move || {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1u64 << 53) as f64
            };
            let mut g = OccupancyGrid::new(w, h, 0.1, Point2::default()).unwrap();
            for i in 0..w * h {
                if next() < density {
                    g.set(g.cell_at(i), CellState::Occupied).unwrap();
                }
            }
            let mut c = ClearanceMap::new(&g);
            let before = g.clone();
            let added: Vec<Cell> = batch.iter().map(|&(x, y)| Cell::new(x % w, y % h)).collect();
            let mut risks: Vec<Vec<f64>> = [SafetyCheck::Corners, SafetyCheck::Clearance]
                .iter()
                .map(|&k| risk_map(&before, &c, k, d, l))
                .collect();
            for &a in &added {
                g.set(a, CellState::Occupied).unwrap();
            }
            let changed = c.add_obstacle_cells(&added).unwrap();
            for (risk, check) in risks.iter_mut().zip([SafetyCheck::Corners, SafetyCheck::Clearance]) {
                if let Some(r) = risk_region(&g, check, d, &added, changed) {
                    update_risk_map(&g, Some(&c), check, d, l, r, |cell, v| risk[cell.y * w + cell.x] = v);
                }
                prop_assert_eq!(&*risk, &risk_map(&g, &c, check, d, l));
            }
        }
    }
}
