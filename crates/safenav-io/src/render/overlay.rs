//! What run figures draw beyond a plan figure, resolved to pixels and shared by the SVG, PNG and
//! GIF writers: unmapped cells (blocked in the true world, free on the planner's map), the bands
//! the moving obstacles swept, and the obstacles themselves.

use safenav::{CellState, ObstacleShape, OccupancyGrid, Point2};

use super::figure::Rgb;
use super::layout::Layout;
use super::style::{MIN_OBSTACLE_HALF, UNMAPPED_COLOUR};

/// Extra layers of a figure. `Default` is none (a plan figure).
#[derive(Debug, Clone, Default)]
pub(crate) struct Overlay<'a> {
    /// The true grid: cells free on the map but not free in it are drawn as unmapped.
    pub truth: Option<&'a OccupancyGrid>,
    /// Bands swept by moving obstacles, drawn under the paths.
    pub sweeps: Vec<Sweep>,
    /// Moving obstacles, drawn over the paths.
    pub obstacles: Vec<ObstacleMark>,
}

/// A band of `width` px along a pixel polyline (square ends for square obstacles).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Sweep {
    pub points: Vec<(f64, f64)>,
    pub width: f64,
    pub square: bool,
}

/// A moving obstacle in pixels: centre and half side (square) or radius (disc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ObstacleMark {
    pub x: f64,
    pub y: f64,
    pub half: f64,
    pub square: bool,
}

/// Whether a cell is drawn as unmapped: free on the map and not free in the truth.
pub(crate) fn is_unmapped(map: Option<CellState>, truth: Option<CellState>) -> bool {
    map == Some(CellState::Free) && matches!(truth, Some(s) if s != CellState::Free)
}

/// The colour a cell is drawn in: the map's, or [`UNMAPPED_COLOUR`] for an unmapped cell.
pub(crate) fn cell_colour(map: Option<CellState>, truth: Option<CellState>) -> Rgb {
    if is_unmapped(map, truth) {
        return UNMAPPED_COLOUR;
    }
    super::style::cell_state_colour(map)
}

/// The state of cell (`x`, `y`) (row 0 at the bottom) in `grid`, `None` outside it. Grids are
/// matched cell by cell by index, so a truth of another size is compared where both have cells.
pub(crate) fn state_at(grid: &OccupancyGrid, x: usize, y: usize) -> Option<CellState> {
    if x >= grid.width() || y >= grid.height() {
        return None;
    }
    grid.cells().get(y * grid.width() + x).copied()
}

/// Whether any cell of `map` is unmapped in `truth`.
pub(crate) fn any_unmapped(map: &OccupancyGrid, truth: &OccupancyGrid) -> bool {
    (0..map.height())
        .any(|y| (0..map.width()).any(|x| is_unmapped(state_at(map, x, y), state_at(truth, x, y))))
}

/// The half size of `shape` in pixels (half side of a square, radius of a disc; at least
/// `MIN_OBSTACLE_HALF`), and whether it is a square.
pub(crate) fn obstacle_half_px(layout: &Layout, shape: &ObstacleShape) -> (f64, bool) {
    let (size_m, square) = match *shape {
        ObstacleShape::Square { half_side_m } => (half_side_m, true),
        ObstacleShape::Disc { radius_m } => (radius_m, false),
    };
    let half = size_m * layout.ppm;
    let half = if half.is_finite() {
        half.clamp(MIN_OBSTACLE_HALF, 1.0e6)
    } else {
        MIN_OBSTACLE_HALF
    };
    (half, square)
}

/// The obstacle of `shape` centred at `at`, in pixels; `None` when `at` is not finite.
pub(crate) fn obstacle_mark(
    layout: &Layout,
    shape: &ObstacleShape,
    at: Point2,
) -> Option<ObstacleMark> {
    let (x, y) = layout.to_px(at)?;
    let (half, square) = obstacle_half_px(layout, shape);
    Some(ObstacleMark { x, y, half, square })
}

/// `points` without the vertices that add nothing at pixel scale: repeats within half a pixel,
/// and middle vertices of straight runs that keep their direction. A back-and-forth motion
/// along one segment keeps only its turning points.
pub(crate) fn simplify(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    for &p in points {
        if let Some(&last) = out.last()
            && (p.0 - last.0).hypot(p.1 - last.1) < 0.5
        {
            continue;
        }
        if let [.., a, b] = out.as_slice() {
            let (ux, uy) = (b.0 - a.0, b.1 - a.1);
            let (vx, vy) = (p.0 - b.0, p.1 - b.1);
            let cross = ux * vy - uy * vx;
            let dot = ux * vx + uy * vy;
            // Within a hundredth of a pixel of the line, and going on in the same direction.
            if dot > 0.0 && cross.abs() <= 0.01 * ux.hypot(uy).max(vx.hypot(vy)) {
                out.pop();
            }
        }
        out.push(p);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simplify_keeps_turning_points() {
        let back_and_forth: Vec<(f64, f64)> = (0..=10)
            .chain((0..10).rev())
            .map(|i| (f64::from(i), 2.0 * f64::from(i)))
            .collect();
        assert_eq!(
            simplify(&back_and_forth),
            vec![(0.0, 0.0), (10.0, 20.0), (0.0, 0.0)]
        );
        assert_eq!(simplify(&[(1.0, 1.0), (1.2, 1.0)]), vec![(1.0, 1.0)]);
        assert!(simplify(&[]).is_empty());
        let corner = [(0.0, 0.0), (5.0, 0.0), (5.0, 5.0)];
        assert_eq!(simplify(&corner), corner.to_vec());
    }

    #[test]
    fn unmapped_needs_free_map_and_blocked_truth() {
        use CellState::*;
        assert!(is_unmapped(Some(Free), Some(Occupied)));
        assert!(is_unmapped(Some(Free), Some(Unknown)));
        assert!(!is_unmapped(Some(Occupied), Some(Occupied)));
        assert!(!is_unmapped(Some(Unknown), Some(Occupied)));
        assert!(!is_unmapped(Some(Free), Some(Free)));
        assert!(!is_unmapped(Some(Free), None));
    }
}
