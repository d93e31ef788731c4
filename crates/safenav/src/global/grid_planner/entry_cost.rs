//! A cost of entering chosen cells, on top of the step costs (and the safety term): how a
//! navigator plans through space it has not seen as free but costed (a costmap's unknown
//! cells with `allow_unknown`), so that, of two routes of similar length, the one through seen
//! free space wins.

use crate::global::astar::PenaltyMode;
use crate::global::plan::PlanError;
use crate::grid::Cell;

use super::GridPlanner;

/// Largest entry cost (cells): far beyond any sensible weighting, and small enough that a path
/// of a million costed cells keeps an exact float sum.
pub const MAX_ENTRY_COST_CELLS: f64 = 1.0e3;

impl GridPlanner {
    /// Adds `cost_cells` (cells of path length) to the cost of entering every cell for which
    /// `costed` is true. The cost is carried into the path cost `G` (a traversal cost), so the
    /// search stays exact: the heuristic ignores it and remains admissible. A planner without a
    /// safety term switches from plain A* to the accumulated mode; calling this again adds
    /// again. [`GridPlanner::add_obstacle_cells`] keeps the added costs.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] (`entry_cost_cells`) for a cost that is not finite, is
    /// negative or exceeds [`MAX_ENTRY_COST_CELLS`], or for a planner whose safety term enters
    /// the priority only (the paper's eq 5): a priority-only term is not a path cost, and mixing
    /// a path cost into it has no meaning. The planner is then unchanged.
    pub fn add_entry_cost(
        &mut self,
        cost_cells: f64,
        costed: impl Fn(Cell) -> bool,
    ) -> Result<(), PlanError> {
        let invalid = |reason: String| PlanError::InvalidParameter {
            name: "entry_cost_cells",
            reason,
        };
        if !(cost_cells.is_finite() && (0.0..=MAX_ENTRY_COST_CELLS).contains(&cost_cells)) {
            return Err(invalid(format!(
                "must be finite and in [0, {MAX_ENTRY_COST_CELLS}], got {cost_cells}"
            )));
        }
        match self.graph.mode {
            PenaltyMode::Priority => {
                return Err(invalid(
                    "the safety term of this planner enters the priority only (eq 5); an entry \
                     cost needs an accumulated safety cost or none"
                        .into(),
                ));
            }
            PenaltyMode::None => self.graph.set_penalty_mode(PenaltyMode::Accumulated),
            PenaltyMode::Accumulated => {}
        }
        let (w, h) = (self.grid.width(), self.grid.height());
        if self.entry_cost.is_empty() {
            self.entry_cost = vec![0.0; w * h];
        }
        for y in 0..h {
            for x in 0..w {
                let cell = Cell::new(x, y);
                if costed(cell) {
                    self.entry_cost[y * w + x] += cost_cells;
                    let i = self.graph.padded_index(x, y);
                    self.graph.penalty[i] += cost_cells;
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use crate::geometry::Point2;
    use crate::global::grid_planner::{GridPlanner, GridPlannerParams};
    use crate::global::plan::GlobalPlanner as _;
    use crate::grid::{Cell, CellState, OccupancyGrid};
    use crate::profile::Profile;

    /// A 21 x 9 open field with a wall across the middle column, open at both ends: two routes
    /// of equal length around it (over the top, under the bottom).
    fn field() -> OccupancyGrid {
        let mut g = OccupancyGrid::new(21, 9, 1.0, Point2::new(0.0, 0.0)).unwrap();
        for y in 1..8 {
            g.set(Cell::new(10, y), CellState::Occupied).unwrap();
        }
        g
    }

    fn route_cells(planner: &mut GridPlanner) -> Vec<Cell> {
        let plan = planner.plan(Cell::new(2, 4), Cell::new(18, 4)).unwrap();
        assert!(plan.found());
        plan.cells
    }

    #[test]
    fn costed_cells_are_avoided_when_a_route_of_similar_length_is_free() {
        for profile in [Profile::Safenav, Profile::Paper] {
            let mut p = GridPlannerParams::traditional(profile);
            p.key_nodes = None;
            let g = field();
            let mut plain = GridPlanner::new("plain", &g, p).unwrap();
            let plain_cells = route_cells(&mut plain);
            // Cost the half of the field the plain route takes; the other half is then cheaper.
            let top = plain_cells.iter().any(|c| c.y > 4);
            let mut costed = GridPlanner::new("costed", &g, p).unwrap();
            costed
                .add_entry_cost(0.5, |c| if top { c.y > 4 } else { c.y < 4 })
                .unwrap();
            let cells = route_cells(&mut costed);
            assert!(
                cells.iter().all(|c| if top { c.y <= 4 } else { c.y >= 4 }),
                "{profile:?}: the costed route still enters the costed half: {cells:?}"
            );
            // Path length unchanged (the two sides are symmetric): the cost shapes, it does not
            // lengthen.
            assert_eq!(cells.len(), plain_cells.len());
        }
    }

    #[test]
    fn costs_are_kept_by_obstacle_updates_and_bad_costs_are_refused() {
        let g = field();
        let p = GridPlannerParams::improved(Profile::Safenav);
        let mut a = GridPlanner::new("a", &g, p).unwrap();
        a.add_entry_cost(0.7, |c| c.x > 12).unwrap();
        a.add_obstacle_cells(&[Cell::new(5, 6)]).unwrap();
        let mut g2 = g.clone();
        g2.set(Cell::new(5, 6), CellState::Occupied).unwrap();
        let mut b = GridPlanner::new("b", &g2, p).unwrap();
        b.add_entry_cost(0.7, |c| c.x > 12).unwrap();
        assert_eq!(a.graph.penalty, b.graph.penalty);
        for bad in [f64::NAN, -0.1, f64::INFINITY, 1e9] {
            let e = b.add_entry_cost(bad, |_| true).unwrap_err().to_string();
            assert!(e.contains("entry_cost_cells"), "{e}");
        }
        let mut paper =
            GridPlanner::new("paper", &g, GridPlannerParams::improved(Profile::Paper)).unwrap();
        let e = paper.add_entry_cost(0.5, |_| true).unwrap_err().to_string();
        assert!(e.contains("priority only"), "{e}");
    }
}
