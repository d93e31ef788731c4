//! # safenav-io
//!
//! File formats and pictures for safenav: map loaders with typed errors that name the file and the
//! problem, scenario files, and SVG / PNG rendering.
#![deny(missing_docs)]

mod render;

pub use render::{
    AUTO_GRID_LINES_MIN_PX, AUTO_MAX_PIXELS_PER_CELL, AUTO_MIN_PIXELS_PER_CELL,
    AUTO_TARGET_WIDTH_PX, FigureMarker, FigurePath, MARKER_COLOUR, MAX_IMAGE_PIXELS, PALETTE,
    PIXELS_PER_CELL_RANGE, PlanFigure, RenderError, RenderOptions, Rgb, SVG_MAX_CELL_RECTS,
    auto_pixels_per_cell, pixel_from_world, render_panels_png, render_panels_svg, render_png,
    render_svg,
};
