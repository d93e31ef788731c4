//! Exact supercover traversal: every cell a segment between two cell centres touches.

use crate::grid::Cell;

/// Calls `visit` for every cell that the closed segment from the centre of `a` to the centre of
/// `b` touches, in order from `a` to `b`, including the cells it only touches at a corner (unlike
/// Bresenham, which skips them). Stops early and returns `false` as soon as `visit` does.
///
/// Integer arithmetic only; O(|dx| + |dy|) cells.
pub fn supercover(a: Cell, b: Cell, mut visit: impl FnMut(i64, i64) -> bool) -> bool {
    let (mut x, mut y) = (a.x as i64, a.y as i64);
    let (dx, dy) = (b.x as i64 - x, b.y as i64 - y);
    let (nx, ny) = (dx.abs(), dy.abs());
    let (sx, sy) = (dx.signum(), dy.signum());
    if !visit(x, y) {
        return false;
    }
    let (mut ix, mut iy) = (0i64, 0i64);
    while ix < nx || iy < ny {
        // Sign of the crossing order: next vertical grid line (x) vs next horizontal one (y),
        // compared exactly as (0.5 + ix) / nx vs (0.5 + iy) / ny.
        let decision = (1 + 2 * ix) * ny - (1 + 2 * iy) * nx;
        if decision == 0 {
            // Through a lattice corner: the two side cells are touched at one point.
            if !visit(x + sx, y) || !visit(x, y + sy) {
                return false;
            }
            x += sx;
            y += sy;
            ix += 1;
            iy += 1;
        } else if decision < 0 {
            x += sx;
            ix += 1;
        } else {
            y += sy;
            iy += 1;
        }
        if !visit(x, y) {
            return false;
        }
    }
    true
}

/// True when the segment between the centres of `a` and `b` touches no cell for which `blocked`
/// is true (cells outside the map must be reported blocked by `blocked`).
pub fn line_of_sight(a: Cell, b: Cell, blocked: impl Fn(i64, i64) -> bool) -> bool {
    supercover(a, b, |x, y| !blocked(x, y))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cells(a: Cell, b: Cell) -> Vec<(i64, i64)> {
        let mut v = Vec::new();
        supercover(a, b, |x, y| {
            v.push((x, y));
            true
        });
        v
    }

    #[test]
    fn diagonal_includes_corner_cells() {
        assert_eq!(
            cells(Cell::new(0, 0), Cell::new(1, 1)),
            vec![(0, 0), (1, 0), (0, 1), (1, 1)]
        );
    }

    #[test]
    fn shallow_line() {
        // From (0.5, 0.5) to (3.5, 1.5): y = 1 is crossed exactly at the lattice corner (2, 1).
        assert_eq!(
            cells(Cell::new(0, 0), Cell::new(3, 1)),
            vec![(0, 0), (1, 0), (2, 0), (1, 1), (2, 1), (3, 1)]
        );
        // From (0.5, 0.5) to (2.5, 1.5): crosses x = 1 at y = 0.75, y = 1 at x = 1.5, x = 2 at 1.25.
        assert_eq!(
            cells(Cell::new(0, 0), Cell::new(2, 1)),
            vec![(0, 0), (1, 0), (1, 1), (2, 1)]
        );
        // Reverse direction visits the same set.
        let mut r = cells(Cell::new(3, 1), Cell::new(0, 0));
        r.sort();
        let mut f = cells(Cell::new(0, 0), Cell::new(3, 1));
        f.sort();
        assert_eq!(r, f);
    }

    #[test]
    fn same_cell_and_straight() {
        assert_eq!(cells(Cell::new(2, 2), Cell::new(2, 2)), vec![(2, 2)]);
        assert_eq!(
            cells(Cell::new(2, 2), Cell::new(2, 0)),
            vec![(2, 2), (2, 1), (2, 0)]
        );
    }
}
