//! Why a picture could not be made.

/// The largest raster image produced, in pixels (256 MiB of RGBA).
pub const MAX_IMAGE_PIXELS: u64 = 1 << 26;

/// Why rendering a PNG or GIF failed. (SVG rendering cannot fail.)
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum RenderError {
    /// The image would exceed [`MAX_IMAGE_PIXELS`]; choose a smaller `pixels_per_cell`.
    #[error(
        "image of {width} x {height} px exceeds the limit of {max} pixels; use a smaller pixels_per_cell",
        max = MAX_IMAGE_PIXELS
    )]
    ImageTooLarge {
        /// Width the image would have (px).
        width: u64,
        /// Height the image would have (px).
        height: u64,
    },
    /// A multi-panel figure was asked for with no panels.
    #[error("no figures to render")]
    NoFigures,
    /// The PNG encoder failed.
    #[error("PNG encoding failed: {0}")]
    Encode(String),
    /// An animation was asked for a run the figure does not have.
    #[error("no run {index} to animate: the figure has {runs} run(s)")]
    NoSuchRun {
        /// The run index asked for.
        index: usize,
        /// How many runs the figure has.
        runs: usize,
    },
    /// The GIF encoder failed.
    #[error("GIF encoding failed: {0}")]
    GifEncode(String),
}
