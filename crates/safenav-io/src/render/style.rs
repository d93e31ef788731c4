//! Rendering options and the fixed visual style (colours, sizes) shared by SVG and PNG output.

use safenav::{CellState, OccupancyGrid};

use super::figure::Rgb;

/// Path colours, used in turn by paths that do not give their own (Tableau 10, reordered so the
/// first colours stay clear of the start's green and the goal's red, without its grey).
pub const PALETTE: [Rgb; 9] = [
    Rgb(0x1f, 0x77, 0xb4), // blue
    Rgb(0xff, 0x7f, 0x0e), // orange
    Rgb(0x94, 0x67, 0xbd), // purple
    Rgb(0x17, 0xbe, 0xcf), // cyan
    Rgb(0xe3, 0x77, 0xc2), // pink
    Rgb(0x8c, 0x56, 0x4b), // brown
    Rgb(0xbc, 0xbd, 0x22), // olive
    Rgb(0x2c, 0xa0, 0x2c), // green
    Rgb(0xd6, 0x27, 0x28), // red
];

/// Default colour of a [`FigureMarker`](crate::FigureMarker).
pub const MARKER_COLOUR: Rgb = Rgb(0x9b, 0x1d, 0x9b);

/// Fill of a free cell (and of the figure's background).
pub(crate) const FREE: Rgb = Rgb(255, 255, 255);
/// Fill of an occupied cell.
pub(crate) const OCCUPIED: Rgb = Rgb(0x1e, 0x1e, 0x1e);
/// Fill of an unknown cell.
pub(crate) const UNKNOWN: Rgb = Rgb(0xa0, 0xa0, 0xa0);
/// Grid lines.
pub(crate) const GRID_LINE: Rgb = Rgb(0xc8, 0xc8, 0xc8);
/// Text, outlines, the scale bar.
pub(crate) const INK: Rgb = Rgb(0x1a, 0x1a, 0x1a);
/// The start disc.
pub(crate) const START: Rgb = Rgb(0x1a, 0xa3, 0x1a);
/// The goal star.
pub(crate) const GOAL: Rgb = Rgb(0xe0, 0x1b, 0x1b);
/// The frame of the legend box.
pub(crate) const LEGEND_FRAME: Rgb = Rgb(0x99, 0x99, 0x99);

/// Cells free on the planner's map but blocked in the true world (run figures).
pub const UNMAPPED_COLOUR: Rgb = Rgb(0x8b, 0x1a, 0x1a);
/// Moving obstacles (run figures and animations): the paper's red squares.
pub const OBSTACLE_COLOUR: Rgb = Rgb(0xe8, 0x10, 0x10);
/// The light band a moving obstacle swept during a run (run figures).
pub const SWEEP_COLOUR: Rgb = Rgb(0xf7, 0xc9, 0xc9);
/// The robot's footprint disc (animations).
pub const ROBOT_COLOUR: Rgb = Rgb(0xf2, 0xb7, 0x01);
/// The global path of a run figure when it gives no colour of its own.
pub const GLOBAL_PATH_COLOUR: Rgb = Rgb(0x55, 0x55, 0x55);

/// The colour of a cell in `state` (`None`: outside the grid, drawn as unknown).
pub(crate) fn cell_state_colour(state: Option<CellState>) -> Rgb {
    match state {
        Some(CellState::Free) => FREE,
        Some(CellState::Occupied) => OCCUPIED,
        Some(CellState::Unknown) | None => UNKNOWN,
    }
}

/// Path stroke width (px).
pub(crate) const PATH_WIDTH: f64 = 2.0;
/// Dash pattern of dashed paths: on, off (px).
pub(crate) const DASH: [f64; 2] = [8.0, 5.0];
/// Radius of a key-node circle (px) and its stroke width.
pub(crate) const KEY_NODE_RADIUS: f64 = 4.0;
pub(crate) const KEY_NODE_WIDTH: f64 = 1.5;
/// Radius of the start disc, outer and inner radius of the goal star, half-diagonal of a
/// marker diamond (px).
pub(crate) const START_RADIUS: f64 = 6.0;
pub(crate) const GOAL_OUTER: f64 = 8.5;
pub(crate) const GOAL_INNER: f64 = 3.6;
pub(crate) const MARKER_RADIUS: f64 = 6.0;
/// Outline width of start, goal and markers (px).
pub(crate) const OUTLINE_WIDTH: f64 = 1.0;
/// Reach from the centre and half thickness of a collision cross's bars (px).
pub(crate) const CROSS_RADIUS: f64 = 7.0;
pub(crate) const CROSS_HALF_WIDTH: f64 = 1.8;
/// Stroke width of a run figure's global path (px): thinner than the driven trajectories.
pub(crate) const GLOBAL_PATH_WIDTH: f64 = 1.5;
/// Stroke width of an animation's predicted trajectory (px).
pub(crate) const PREDICTED_WIDTH: f64 = 1.5;
/// Stroke width of the robot's heading tick (px), and how far it reaches past the disc.
pub(crate) const HEADING_WIDTH: f64 = 1.5;
pub(crate) const HEADING_REACH: f64 = 4.0;
/// Radius and stroke width of the ring that highlights an animation's current local goal (px).
pub(crate) const RING_RADIUS: f64 = 8.0;
/// Radius of the ring swatch in a legend (px), small enough for a legend row.
pub(crate) const LEGEND_RING_RADIUS: f64 = 5.5;
pub(crate) const RING_WIDTH: f64 = 2.5;
/// Smallest radius at which the robot's disc is drawn (px), so that it stays visible.
pub(crate) const MIN_ROBOT_RADIUS: f64 = 2.5;
/// Smallest half size at which a moving obstacle is drawn (px).
pub(crate) const MIN_OBSTACLE_HALF: f64 = 1.0;

/// Target map width of the automatic scale (px).
pub const AUTO_TARGET_WIDTH_PX: f64 = 800.0;
/// Smallest automatic scale (px per cell).
pub const AUTO_MIN_PIXELS_PER_CELL: f64 = 2.0;
/// Largest automatic scale (px per cell).
pub const AUTO_MAX_PIXELS_PER_CELL: f64 = 40.0;
/// Range an explicit [`RenderOptions::pixels_per_cell`] is clamped into.
pub const PIXELS_PER_CELL_RANGE: (f64, f64) = (0.01, 400.0);
/// Cells at least this many pixels wide get grid lines when [`RenderOptions::grid_lines`] is `None`.
pub const AUTO_GRID_LINES_MIN_PX: f64 = 8.0;

/// How to render a [`PlanFigure`](crate::PlanFigure). `Default` chooses everything automatically.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RenderOptions {
    /// Scale in pixels per grid cell. `None` (default): [`auto_pixels_per_cell`], a whole number
    /// chosen so the map is about 800 px wide. Explicit values are clamped into
    /// [`PIXELS_PER_CELL_RANGE`]; a value that is not finite counts as `None`.
    pub pixels_per_cell: Option<f64>,
    /// Draw thin lines between cells. `None` (default): on when cells are at least
    /// [`AUTO_GRID_LINES_MIN_PX`] pixels wide.
    pub grid_lines: Option<bool>,
    /// Size of text as a multiple of the 5 x 7 pixel font (1, 2, ...; clamped to 1..=8).
    /// `None` (default): one step per 400 px of map width, rounded, from 1 to 4 (2 for an
    /// 800 px map).
    pub text_scale: Option<u32>,
    /// Leave out the legend box.
    pub hide_legend: bool,
    /// Leave out the scale bar.
    pub hide_scale_bar: bool,
}

impl RenderOptions {
    /// The scale used for `grid` (px per cell), after resolving `None` and clamping.
    pub fn resolved_pixels_per_cell(&self, grid: &OccupancyGrid) -> f64 {
        match self.pixels_per_cell {
            Some(p) if p.is_finite() => p.clamp(PIXELS_PER_CELL_RANGE.0, PIXELS_PER_CELL_RANGE.1),
            _ => auto_pixels_per_cell(grid),
        }
    }
}

/// The automatic scale for `grid` (px per cell): the whole number that makes the map about
/// [`AUTO_TARGET_WIDTH_PX`] wide (and at most twice that tall), clamped to
/// [`AUTO_MIN_PIXELS_PER_CELL`]..=[`AUTO_MAX_PIXELS_PER_CELL`].
pub fn auto_pixels_per_cell(grid: &OccupancyGrid) -> f64 {
    let by_width = AUTO_TARGET_WIDTH_PX / grid.width().max(1) as f64;
    let by_height = 2.0 * AUTO_TARGET_WIDTH_PX / grid.height().max(1) as f64;
    by_width
        .min(by_height)
        .floor()
        .clamp(AUTO_MIN_PIXELS_PER_CELL, AUTO_MAX_PIXELS_PER_CELL)
}

#[cfg(test)]
mod tests {
    use super::*;
    use safenav::Point2;

    fn grid(w: usize, h: usize) -> OccupancyGrid {
        OccupancyGrid::new(w, h, 0.1, Point2::default()).unwrap()
    }

    #[test]
    fn auto_scale_targets_800_px_within_limits() {
        assert_eq!(auto_pixels_per_cell(&grid(20, 20)), 40.0);
        assert_eq!(auto_pixels_per_cell(&grid(1, 1)), 40.0);
        assert_eq!(auto_pixels_per_cell(&grid(100, 100)), 8.0);
        assert_eq!(auto_pixels_per_cell(&grid(384, 384)), 2.0);
        assert_eq!(auto_pixels_per_cell(&grid(2000, 2000)), 2.0);
        // Tall and thin: bounded by the height.
        assert_eq!(auto_pixels_per_cell(&grid(10, 400)), 4.0);
    }

    #[test]
    fn explicit_scale_is_clamped_and_nan_is_auto() {
        let g = grid(20, 20);
        let o = |p| RenderOptions {
            pixels_per_cell: Some(p),
            ..RenderOptions::default()
        };
        assert_eq!(o(3.5).resolved_pixels_per_cell(&g), 3.5);
        assert_eq!(o(-1.0).resolved_pixels_per_cell(&g), 0.01);
        assert_eq!(o(1e9).resolved_pixels_per_cell(&g), 400.0);
        assert_eq!(o(f64::NAN).resolved_pixels_per_cell(&g), 40.0);
    }
}
