//! Incremental clearance: adding obstacle cells without recomputing the whole transform.
//!
//! Adding an occupied square can only lower clearances, and only in its Voronoi region: the
//! points nearer to it than to any old obstacle. Each added cell is applied alone, by growing
//! square rings around it; a ring cell takes `min(old, distance to the new square)`, and the
//! growth stops at the first ring on which no cell could belong to the region (the test below).
//! The cost is proportional to the area of the region the cell changes, not to the map.
//!
//! Bit-identity with [`ClearanceMap::new`]: the full transform writes `scale * sqrt(d2)` with
//! `d2` the exact squared half-cell distance to the nearest occupied square. Here the distance to
//! the new square is written the same way, and since `sqrt` (correctly rounded) and the product
//! by `scale > 0` are monotone, `min(scale * sqrt(a), scale * sqrt(b)) == scale * sqrt(min(a,
//! b))` exactly: the result equals a rebuild bit for bit (property-tested).
//!
//! Stopping rule (why it is exact): let p be a cell centre in the region of the new square Q,
//! on ring j, and q its nearest point of Q. Every point z of the segment p-q is in the region too
//! (`d(z, Q) = d(p, Q) - |p - z| < d(p, old) - |p - z| <= d(z, old)`). For each ring k < j the
//! segment crosses ring k's outline at some z; the nearest ring-k cell centre z' is within half
//! a cell of z, so `d(z', Q) < clearance(z') + r`. Hence a ring with no cell satisfying that
//! inequality has no changed cell beyond it.

use super::ClearanceMap;
use crate::grid::{Cell, CellRect, GridError};

impl ClearanceMap {
    /// Marks `cells` as occupied and lowers the clearance where that changes it, so that the map
    /// equals `ClearanceMap::new` of the grid with those cells occupied, bit for bit.
    ///
    /// Returns the bounding box of every cell whose clearance changed (the added cells included),
    /// or `None` if nothing changed (every cell was already blocked, or `cells` is empty).
    /// Duplicates and already blocked cells are fine. The caller updates its own
    /// [`crate::OccupancyGrid`] to match (this map keeps only the blocked mask).
    ///
    /// Cost: for each newly blocked cell, O(R²) with R the radius (cells) of the region whose
    /// clearance it changes; never O(map) unless the region is the map.
    ///
    /// # Errors
    /// [`GridError::OutOfBounds`] naming the first cell outside the map; the map is then left
    /// unchanged.
    pub fn add_obstacle_cells(&mut self, cells: &[Cell]) -> Result<Option<CellRect>, GridError> {
        if let Some(&cell) = cells
            .iter()
            .find(|c| c.x >= self.width || c.y >= self.height)
        {
            return Err(GridError::OutOfBounds {
                cell,
                width: self.width,
                height: self.height,
            });
        }
        let mut changed: Option<CellRect> = None;
        for &cell in cells {
            if let Some(r) = self.add_one(cell) {
                changed = Some(changed.map_or(r, |c| c.union(r)));
            }
        }
        Ok(changed)
    }

    /// Adds one in-map cell; the box of changed cells, if any.
    fn add_one(&mut self, cell: Cell) -> Option<CellRect> {
        let (w, h) = (self.width, self.height);
        let i = cell.y * w + cell.x;
        if self.blocked[i] {
            return None;
        }
        self.blocked[i] = true;
        // The exact same expression as the full transform for d2 = 0 (a blocked cell).
        let scale = 0.5 * self.resolution_m;
        self.clearance_m[i] = scale * 0.0f64.sqrt();
        let mut changed = CellRect::of_cell(cell);
        // Slack of the stopping test: one cell (see the module docs), plus rounding noise.
        let slack = self.resolution_m * (1.0 + 1e-9);
        let (cx, cy) = (cell.x as i64, cell.y as i64);
        let mut k = 1i64;
        loop {
            let (x0, x1) = (cx - k, cx + k);
            let (y0, y1) = (cy - k, cy + k);
            if x0 < 0 && y0 < 0 && x1 >= w as i64 && y1 >= h as i64 {
                break;
            }
            let mut may_continue = false;
            // Ring cells: the bottom and top rows, then the left and right columns between them.
            let mut visit = |x: i64, y: i64, this: &mut Self| {
                let j = y as usize * w + x as usize;
                let old = this.clearance_m[j];
                let dx = (2 * (x - cx).abs() - 1) as f64;
                let dy = (2 * (y - cy).abs() - 1).max(0) as f64;
                let dx = dx.max(0.0);
                let cand = scale * (dx * dx + dy * dy).sqrt();
                if cand < old {
                    this.clearance_m[j] = cand;
                    changed = changed.including(Cell::new(x as usize, y as usize));
                }
                if cand < old + slack {
                    may_continue = true;
                }
            };
            let xs = x0.max(0)..=x1.min(w as i64 - 1);
            for y in [y0, y1] {
                if (0..h as i64).contains(&y) {
                    for x in xs.clone() {
                        visit(x, y, self);
                    }
                }
            }
            let ys = (y0 + 1).max(0)..=(y1 - 1).min(h as i64 - 1);
            for x in [x0, x1] {
                if (0..w as i64).contains(&x) {
                    for y in ys.clone() {
                        visit(x, y, self);
                    }
                }
            }
            if !may_continue {
                break;
            }
            k += 1;
        }
        Some(changed)
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::geometry::Point2;
    use crate::grid::{CellState, OccupancyGrid};

    fn grid_from(w: usize, h: usize, res: f64, occ: &[bool]) -> OccupancyGrid {
        let cells = occ
            .iter()
            .map(|&o| {
                if o {
                    CellState::Occupied
                } else {
                    CellState::Free
                }
            })
            .collect();
        OccupancyGrid::from_cells(w, h, res, Point2::new(-1.0, 2.0), cells).unwrap()
    }

    fn bits(c: &ClearanceMap) -> Vec<u64> {
        c.values_m().iter().map(|v| v.to_bits()).collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]
        /// Random grids (sparse to dense), random batches with duplicates and occupied cells:
        /// the incremental result equals the rebuild bit for bit, and the returned box holds
        /// every changed cell.
        #[test]
        fn equals_rebuild(
            w in 1usize..40,
            h in 1usize..40,
            density in 0.0f64..0.5,
            res in prop::sample::select(vec![0.05, 0.1, 0.2, 1.0, 0.03]),
            seed in any::<u64>(),
            batches in prop::collection::vec(prop::collection::vec((0usize..40, 0usize..40), 0..6), 1..4),
        ) {
            let mut state = seed | 1;
            let mut next = move || {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1u64 << 53) as f64
            };
            let mut occ: Vec<bool> = (0..w * h).map(|_| next() < density).collect();
            let mut inc = ClearanceMap::new(&grid_from(w, h, res, &occ));
            for batch in batches {
                let mut cells: Vec<Cell> = batch.iter().map(|&(x, y)| Cell::new(x % w, y % h)).collect();
                if let Some(&c) = cells.first() {
                    cells.push(c); // a duplicate
                }
                let before = inc.clone();
                let changed = inc.add_obstacle_cells(&cells).unwrap();
                for c in &cells {
                    occ[c.y * w + c.x] = true;
                }
                let full = ClearanceMap::new(&grid_from(w, h, res, &occ));
                prop_assert_eq!(bits(&inc), bits(&full));
                prop_assert_eq!(inc.blocked(), full.blocked());
                for y in 0..h {
                    for x in 0..w {
                        let i = y * w + x;
                        if before.values_m()[i].to_bits() != full.values_m()[i].to_bits() {
                            let r = changed.expect("a change was reported");
                            prop_assert!(r.contains(Cell::new(x, y)), "({x}, {y}) outside {r:?}");
                        }
                    }
                }
                if changed.is_none() {
                    prop_assert_eq!(bits(&before), bits(&full));
                }
            }
        }
    }

    #[test]
    fn out_of_bounds_is_an_error_and_changes_nothing() {
        let g = OccupancyGrid::new(5, 4, 0.1, Point2::default()).unwrap();
        let mut c = ClearanceMap::new(&g);
        let before = c.clone();
        let err = c
            .add_obstacle_cells(&[Cell::new(1, 1), Cell::new(5, 0)])
            .unwrap_err();
        assert!(matches!(err, GridError::OutOfBounds { cell, .. } if cell == Cell::new(5, 0)));
        assert_eq!(c, before);
        assert_eq!(c.add_obstacle_cells(&[]).unwrap(), None);
    }

    #[test]
    fn region_is_local_on_a_large_map() {
        // A wall every 10 columns: one new cell between two walls changes only its corridor.
        let (w, h) = (200, 200);
        let occ: Vec<bool> = (0..w * h).map(|i| (i % w) % 10 == 0).collect();
        let mut c = ClearanceMap::new(&grid_from(w, h, 0.05, &occ));
        let r = c
            .add_obstacle_cells(&[Cell::new(105, 100)])
            .unwrap()
            .unwrap();
        assert!(r.area() <= 11 * 11, "{r:?}");
    }
}
