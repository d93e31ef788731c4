//! Eq 21's global path term: `G'(p) = F(p) = |p - P_prev| + |p - P_next| + a S(p)` in cells,
//! with `P_prev`, `P_next` the waypoints around the current local goal and `S` the safety
//! distance matrix of the known map. The DWA scores it (weight η), smaller is better.

use crate::clearance::ClearanceMap;
use crate::geometry::{Point2, norm};
use crate::global::line_of_sight::supercover;
use crate::global::safety::{SafetyCheck, risk_map, risk_region, update_risk_map};
use crate::grid::{Cell, CellRect, OccupancyGrid};

/// How `S(p)` is computed: what the global planner resolved for its map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RiskSpec {
    /// `a` (cells of cost); 0 leaves the risk term out.
    pub(crate) weight_a: f64,
    /// The window size `d` (cells) of the corner check.
    pub(crate) window_d: usize,
    /// Which cells count as risky.
    pub(crate) check: SafetyCheck,
    /// `L` (m).
    pub(crate) safety_distance_m: f64,
}

/// The path term's state: `a`, `S` per cell of the known map, and the cells of the path.
#[derive(Debug, Clone, Default)]
pub(crate) struct PathTerm {
    spec: Option<RiskSpec>,
    /// `S` per cell (row-major), empty without a risk term.
    risk: Vec<f64>,
    /// Cells the global path's legs pass through (indices into the known map), whose risk the
    /// global plan accepted.
    path_cells: Vec<usize>,
    /// Charge `a S` on the path's own cells too (the paper, literally).
    charge_accepted_risk: bool,
}

impl PathTerm {
    /// No risk term (A*-DWA, or no global planner).
    pub(crate) fn new(charge_accepted_risk: bool) -> Self {
        Self {
            charge_accepted_risk,
            ..Self::default()
        }
    }

    /// `a`, or 0 without a risk term.
    pub(crate) fn weight_a(&self) -> f64 {
        self.spec.map_or(0.0, |s| s.weight_a)
    }

    /// After a global plan: the spec the planner resolved (`None` without a safety matrix), the
    /// path's waypoint cells; recomputes `S` on `known`.
    pub(crate) fn set_plan(
        &mut self,
        spec: Option<RiskSpec>,
        waypoint_cells: &[Cell],
        known: &OccupancyGrid,
        clearance: &ClearanceMap,
    ) {
        self.spec = spec.filter(|s| s.weight_a > 0.0);
        self.path_cells = leg_cells(known, waypoint_cells);
        self.rebuild(known, clearance);
    }

    /// Recomputes `S` after the known map changed.
    pub(crate) fn rebuild(&mut self, known: &OccupancyGrid, clearance: &ClearanceMap) {
        let Some(s) = self.spec else {
            return;
        };
        self.risk = risk_map(known, clearance, s.check, s.window_d, s.safety_distance_m);
        self.forgive_accepted_risk();
    }

    /// Updates `S` after `added` cells became occupied in `known` and the clearance changed over
    /// `clearance_changed`: only the region whose risk can change is recomputed (the same values
    /// as [`PathTerm::rebuild`]).
    pub(crate) fn update(
        &mut self,
        known: &OccupancyGrid,
        clearance: &ClearanceMap,
        added: &[Cell],
        clearance_changed: Option<CellRect>,
    ) {
        let Some(s) = self.spec else {
            return;
        };
        let Some(region) = risk_region(known, s.check, s.window_d, added, clearance_changed) else {
            return;
        };
        let w = known.width();
        let forgive = !self.charge_accepted_risk;
        let (path_cells, risk) = (&self.path_cells, &mut self.risk);
        update_risk_map(
            known,
            Some(clearance),
            s.check,
            s.window_d,
            s.safety_distance_m,
            region,
            |c, value| {
                let i = c.y * w + c.x;
                if let Some(r) = risk.get_mut(i) {
                    let accepted = forgive && path_cells.binary_search(&i).is_ok();
                    *r = if accepted { 0.0 } else { value };
                }
            },
        );
    }

    /// `F(p)` on the leg from `prev` to `next` (cells).
    pub(crate) fn cost(&self, known: &OccupancyGrid, prev: Point2, next: Point2, p: Point2) -> f64 {
        let r = known.resolution_m();
        // Norms, not `Point2::distance`'s libm `hypot` (within an ulp or two of it): this runs
        // for every admissible sample of every cycle, and `hypot` was 3-4% of a clutter cycle.
        let mut f = (norm(p.x - prev.x, p.y - prev.y) + norm(p.x - next.x, p.y - next.y)) / r;
        let a = self.weight_a();
        if a > 0.0
            && let Some(c) = known.cell_from_world(p)
            && let Some(&s) = self.risk.get(known.index(c))
        {
            f += a * s;
        }
        f
    }

    /// Unless the paper's literal `F` is asked for, the risk of cells the global path passes
    /// through is not charged again: the planner already weighed it against the alternatives,
    /// and charging it would make the DWA refuse to follow a path through a narrow passage.
    fn forgive_accepted_risk(&mut self) {
        if self.charge_accepted_risk {
            return;
        }
        for &i in &self.path_cells {
            if let Some(s) = self.risk.get_mut(i) {
                *s = 0.0;
            }
        }
    }
}

/// Every cell the straight legs between consecutive waypoint cells touch (exact supercover),
/// as sorted indices into `known`.
fn leg_cells(known: &OccupancyGrid, waypoint_cells: &[Cell]) -> Vec<usize> {
    let mut out = Vec::new();
    for pair in waypoint_cells.windows(2) {
        supercover(pair[0], pair[1], |x, y| {
            if x >= 0 && y >= 0 {
                let c = Cell::new(x as usize, y as usize);
                if known.contains(c) {
                    out.push(known.index(c));
                }
            }
            true
        });
    }
    out.sort_unstable();
    out.dedup();
    out
}
