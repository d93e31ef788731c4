//! Decoding of PNG (and other netpbm) images through the `image` crate, with the size checked
//! against the grid limit before the pixels are decoded.

use std::io::Cursor;
use std::path::Path;

use image::{DynamicImage, ImageError, ImageFormat, ImageReader};
use safenav::{OccupancyGrid, Point2};

use crate::MapError;

/// Decodes `bytes` as `format` (or the format their magic bytes name, when `None`).
pub(crate) fn decode(
    bytes: &[u8],
    format: Option<ImageFormat>,
    path: &Path,
) -> Result<DynamicImage, MapError> {
    if bytes.is_empty() {
        return Err(MapError::Empty {
            path: path.to_path_buf(),
            expected: "an image".into(),
        });
    }
    let format = match format {
        Some(f) => f,
        None => image::guess_format(bytes).map_err(|_| MapError::UnsupportedFormat {
            path: path.to_path_buf(),
            reason: "not a PGM or PNG image (unrecognised magic bytes)".into(),
        })?,
    };
    let reader = || ImageReader::with_format(Cursor::new(bytes), format);
    let (width, height) = reader()
        .into_dimensions()
        .map_err(|e| image_error(e, path))?;
    let (width, height) = (width as usize, height as usize);
    OccupancyGrid::check_shape(width, height, 1.0, Point2::default()).map_err(|source| {
        MapError::Grid {
            path: path.to_path_buf(),
            source,
        }
    })?;
    reader().decode().map_err(|e| image_error(e, path))
}

fn image_error(e: ImageError, path: &Path) -> MapError {
    match e {
        ImageError::Unsupported(u) => MapError::UnsupportedFormat {
            path: path.to_path_buf(),
            reason: u.to_string(),
        },
        ImageError::IoError(io) if io.kind() == std::io::ErrorKind::UnexpectedEof => {
            MapError::Png {
                path: path.to_path_buf(),
                reason: format!("image data truncated ({io})"),
            }
        }
        other => MapError::Png {
            path: path.to_path_buf(),
            reason: other.to_string(),
        },
    }
}

/// True when the image stores more than 8 bits per channel.
pub(crate) fn is_wide(img: &DynamicImage) -> bool {
    let c = img.color();
    c.bytes_per_pixel() > c.channel_count()
}
