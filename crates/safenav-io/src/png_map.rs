//! PNG pictures as occupancy grids: dark pixels are obstacles.

use std::path::Path;

use image::ImageFormat;
use safenav::{CellState, OccupancyGrid};

use crate::image_decode::decode;
use crate::read::{FileKind, ReadLimits};
use crate::text::read_file;
use crate::{GridFrame, MapError};

/// How a PNG becomes a grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PngOptions {
    /// Resolution and origin (a PNG has none).
    pub frame: GridFrame,
    /// A pixel whose 8-bit luma is below this is occupied, otherwise free. Default 128.
    pub threshold: u8,
}

impl Default for PngOptions {
    fn default() -> Self {
        Self {
            frame: GridFrame::default(),
            threshold: 128,
        }
    }
}

/// Loads a PNG of any colour type as a grid: each pixel is converted to 8-bit luma (Rec. 709
/// weights, the `image` crate's conversion); a fully transparent pixel (alpha 0) is unknown, a
/// pixel with luma `< threshold` is occupied, any other is free. The top pixel row becomes the
/// top grid row (rows are flipped: grid row 0 is at the bottom). The size is checked against
/// [`safenav::MAX_GRID_CELLS`] before the pixels are decoded.
pub fn load_png_map(
    path: impl AsRef<Path>,
    options: &PngOptions,
) -> Result<OccupancyGrid, MapError> {
    load_png_map_with_limits(path.as_ref(), options, &ReadLimits::default())
}

/// [`load_png_map`] with the size caps `limits`.
pub(crate) fn load_png_map_with_limits(
    path: &Path,
    options: &PngOptions,
    limits: &ReadLimits,
) -> Result<OccupancyGrid, MapError> {
    let bytes = read_file(path, FileKind::Image, limits)?;
    parse_png_bytes(&bytes, path, options)
}

/// [`load_png_map`] on bytes in memory; `name` is the path used in error messages.
pub fn parse_png_bytes(
    bytes: &[u8],
    name: impl AsRef<Path>,
    options: &PngOptions,
) -> Result<OccupancyGrid, MapError> {
    let path = name.as_ref();
    let frame = options.frame;
    let grid_err = |source| MapError::Grid {
        path: path.to_path_buf(),
        source,
    };
    let img = decode(bytes, Some(ImageFormat::Png), path)?;
    let (w, h) = (img.width() as usize, img.height() as usize);
    OccupancyGrid::check_shape(w, h, frame.resolution_m, frame.origin).map_err(grid_err)?;
    let luma = img.to_luma_alpha8();
    let (pixels, _) = luma.as_raw().as_chunks::<2>();
    let cells: Vec<CellState> = pixels
        .chunks_exact(w)
        .rev()
        .flat_map(|row| {
            row.iter().map(|&[l, a]| {
                if a == 0 {
                    CellState::Unknown
                } else if l < options.threshold {
                    CellState::Occupied
                } else {
                    CellState::Free
                }
            })
        })
        .collect();
    OccupancyGrid::from_cells(w, h, frame.resolution_m, frame.origin, cells).map_err(grid_err)
}
