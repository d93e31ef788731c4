//! Key turning node extraction (section 2.2): collinear removal, then line-of-sight pruning.

use serde::{Deserialize, Serialize};

use crate::clearance::ClearanceMap;
use crate::global::line_of_sight::line_of_sight;
use crate::grid::{Cell, OccupancyGrid};

/// When a shortcut `P[k-1] -> P[k+1]` may replace the sub-path through `P[k]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum KeyNodeRule {
    /// The paper: the shortcut's segment crosses no obstacle cell (exact supercover).
    Plain,
    /// safenav: additionally its exact clearance is at least `min(L, clearance of the sub-path it
    /// replaces)`. The guarantee is exactly `clearance(simplified) >= min(L, clearance(grid
    /// path))`: where the grid path keeps more than `L` from obstacles, the simplified one may
    /// come closer, down to `L` (clearance beyond the safety distance is not worth extra turns).
    ClearancePreserving,
}

/// Step 1-2: drops every node whose triangle with its neighbours has zero area (an exact integer
/// cross product, eq 3's area test), keeping start and goal. Also drops repeated cells.
pub fn remove_collinear(path: &[Cell]) -> Vec<usize> {
    let mut keep: Vec<usize> = Vec::with_capacity(path.len());
    remove_collinear_into(path, &mut keep);
    keep
}

/// [`remove_collinear`] into `keep` (cleared first), reusing its capacity.
fn remove_collinear_into(path: &[Cell], keep: &mut Vec<usize>) {
    keep.clear();
    for (i, &c) in path.iter().enumerate() {
        if let Some(&last) = keep.last()
            && path[last] == c
        {
            continue;
        }
        if keep.len() >= 2 {
            let a = path[keep[keep.len() - 2]];
            let b = path[keep[keep.len() - 1]];
            let cross = (b.x as i64 - a.x as i64) * (c.y as i64 - a.y as i64)
                - (b.y as i64 - a.y as i64) * (c.x as i64 - a.x as i64);
            // Same direction (not a reversal) and collinear: the middle node is redundant.
            let dot = (b.x as i64 - a.x as i64) * (c.x as i64 - b.x as i64)
                + (b.y as i64 - a.y as i64) * (c.y as i64 - b.y as i64);
            if cross == 0 && dot > 0 {
                keep.pop();
            }
        }
        keep.push(i);
    }
}

/// Key turning nodes of the grid path `path` (start to goal, consecutive cells adjacent):
/// indices into `path`, always including start and goal.
///
/// Step 3: with the last kept node as anchor, a turning node `P[k]` is dropped when the shortcut
/// from the anchor to `P[k+1]` is allowed by `rule`; otherwise it is a key node and becomes the
/// anchor. `safety_distance_m` is `L` (used by [`KeyNodeRule::ClearancePreserving`]).
/// O(path length x shortcut length) cell visits.
pub fn key_turning_nodes(
    path: &[Cell],
    grid: &OccupancyGrid,
    clearance: &ClearanceMap,
    rule: KeyNodeRule,
    safety_distance_m: f64,
) -> Vec<usize> {
    let mut buffers = TurningBuffers::default();
    let mut keep = Vec::new();
    key_turning_nodes_into(
        path,
        grid,
        Some(clearance),
        rule,
        safety_distance_m,
        &mut buffers,
        &mut keep,
    );
    keep
}

/// Scratch space of [`key_turning_nodes_into`], kept between queries so that a warm planner
/// does not allocate.
#[derive(Debug, Clone, Default)]
pub(crate) struct TurningBuffers {
    turning: Vec<usize>,
    leg_clearance: Vec<f64>,
}

/// [`key_turning_nodes`] into `keep` (cleared first), with reused scratch `buffers`.
pub(crate) fn key_turning_nodes_into(
    path: &[Cell],
    grid: &OccupancyGrid,
    clearance: Option<&ClearanceMap>,
    rule: KeyNodeRule,
    safety_distance_m: f64,
    buffers: &mut TurningBuffers,
    keep: &mut Vec<usize>,
) {
    keep.clear();
    let turning = &mut buffers.turning;
    remove_collinear_into(path, turning);
    if turning.len() <= 2 {
        keep.extend_from_slice(turning);
        return;
    }
    let blocked = |x: i64, y: i64| !grid.is_free_signed(x, y);
    let centre = |i: usize| grid.world_from_cell(path[i]);
    // Exact clearance of each straight leg between consecutive turning nodes.
    let leg_clearance = &mut buffers.leg_clearance;
    leg_clearance.clear();
    // The plain rule reads no clearance; the clearance-preserving one always gets one, and
    // without it would keep every turning node (an infinite requirement). Every clearance below
    // is compared with a requirement of at most `L`, so it is searched only up to the
    // requirement (`segment_clearance_within_m`: the same decisions, without searching the
    // whole clearance of a leg through open space): a leg's enters only `min(L, ...)`.
    let segment = |a, b, cap_m| {
        clearance.map_or(f64::NEG_INFINITY, |c| {
            c.segment_clearance_within_m(a, b, cap_m)
        })
    };
    if rule == KeyNodeRule::ClearancePreserving {
        leg_clearance.extend(
            turning
                .windows(2)
                .map(|w| segment(centre(w[0]), centre(w[1]), safety_distance_m)),
        );
    }

    keep.push(turning[0]);
    let mut anchor = 0usize; // position in `turning`
    let mut replaced_min = f64::INFINITY; // clearance of the sub-path anchor -> k
    for k in 1..turning.len() - 1 {
        let next = turning[k + 1];
        let from = turning[anchor];
        let mut allowed = line_of_sight(path[from], path[next], blocked);
        if allowed && rule == KeyNodeRule::ClearancePreserving {
            let sub = replaced_min.min(leg_clearance[k - 1]).min(leg_clearance[k]);
            let needed = safety_distance_m.min(sub);
            allowed = segment(centre(from), centre(next), needed) >= needed - 1e-12;
        }
        if allowed {
            if rule == KeyNodeRule::ClearancePreserving {
                replaced_min = replaced_min.min(leg_clearance[k - 1]);
            }
        } else {
            keep.push(turning[k]);
            anchor = k;
            replaced_min = f64::INFINITY;
        }
    }
    keep.push(turning[turning.len() - 1]);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn collinear_nodes_are_removed() {
        let p: Vec<Cell> = [(0, 0), (1, 0), (2, 0), (3, 1), (4, 2), (4, 3)]
            .iter()
            .map(|&(x, y)| Cell::new(x, y))
            .collect();
        assert_eq!(remove_collinear(&p), vec![0, 2, 4, 5]);
    }
}
