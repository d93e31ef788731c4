//! Pictures of plans: a [`PlanFigure`] (a grid with paths, start, goal and markers) rendered as
//! SVG ([`render_svg`]) or PNG ([`render_png`]), alone or as side-by-side panels
//! ([`render_panels_svg`], [`render_panels_png`]). Pictures of simulated runs: a [`RunFigure`]
//! (the map, the true world's unmapped cells, the global path, driven runs, moving obstacles)
//! rendered as the runs' final state ([`render_run_svg`], [`render_run_png`], like the paper's
//! Fig. 10) or as an animated GIF of one run ([`render_run_gif`]).
//!
//! All of them share one layout (title, map, footer with scale bar and legend), one bitmap font
//! for raster text, one palette and one world -> pixel transform.
//!
//! Free cells are white, occupied near-black, unknown mid grey. Each path is a 2 px polyline in
//! its own colour with its key nodes as hollow circles; the start is a green disc, the goal a red
//! star; a legend lists the paths and a scale bar shows a round length in metres. World y up
//! becomes image y down: the world point (x, y) is drawn at
//! `(map_left + (x - origin.x) * ppm, map_top + (height_m - (y - origin.y)) * ppm)` with
//! `ppm = pixels_per_cell / resolution_m` ([`pixel_from_world`]).
//!
//! ```
//! use safenav::{Cell, CellState, OccupancyGrid, Point2};
//! use safenav_io::{FigurePath, PlanFigure, RenderOptions, render_svg};
//!
//! let mut grid = OccupancyGrid::new(20, 20, 0.2, Point2::new(0.0, 0.0)).unwrap();
//! grid.set(Cell::new(10, 10), CellState::Occupied).unwrap();
//! let mut figure = PlanFigure::new(&grid);
//! figure.title = Some("improved A*".into());
//! figure.start = Some(Point2::new(0.5, 0.5));
//! figure.goal = Some(Point2::new(3.5, 3.5));
//! figure.paths.push(FigurePath::new("A*", vec![Point2::new(0.5, 0.5), Point2::new(3.5, 3.5)]));
//! let svg = render_svg(&figure, &RenderOptions::default());
//! assert!(svg.contains("<polyline"));
//! ```

mod animation;
mod error;
mod figure;
mod font;
mod layout;
mod overlay;
mod quantise;
mod raster;
mod run_figure;
mod style;
mod svg;

pub use animation::{
    ANIMATION_FINAL_HOLD_S, ANIMATION_MAX_PIXELS_PER_CELL, ANIMATION_TARGET_WIDTH_PX,
    AnimationOptions, animation_pixel_from_world, auto_animation_pixels_per_cell, render_run_gif,
};
pub use error::{MAX_IMAGE_PIXELS, RenderError};
pub use figure::{FigureMarker, FigurePath, PlanFigure, Rgb};
pub use layout::pixel_from_world;
pub use raster::{render_panels_png, render_png};
pub use run_figure::{RunFigure, RunTrack, outcome_text, render_run_png, render_run_svg};
pub use style::{
    AUTO_GRID_LINES_MIN_PX, AUTO_MAX_PIXELS_PER_CELL, AUTO_MIN_PIXELS_PER_CELL,
    AUTO_TARGET_WIDTH_PX, GLOBAL_PATH_COLOUR, MARKER_COLOUR, OBSTACLE_COLOUR, PALETTE,
    PIXELS_PER_CELL_RANGE, ROBOT_COLOUR, RenderOptions, SWEEP_COLOUR, UNMAPPED_COLOUR,
    auto_pixels_per_cell,
};
pub use svg::{SVG_MAX_CELL_RECTS, render_panels_svg, render_svg};
