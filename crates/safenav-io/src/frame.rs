//! [`GridFrame`]: the metric frame given to loaders of formats that carry none.

use safenav::Point2;

/// Resolution and origin for a map file that does not define them itself (Moving AI, ASCII, PNG,
/// bare PGM). The default is 1 m per cell with the lower-left corner at the world origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridFrame {
    /// Side of one cell (m); must be finite and > 0.
    pub resolution_m: f64,
    /// World position of the map's lower-left corner (m).
    pub origin: Point2,
}

impl GridFrame {
    /// A frame from a resolution (m per cell) and the world position of the lower-left corner.
    pub const fn new(resolution_m: f64, origin: Point2) -> Self {
        Self {
            resolution_m,
            origin,
        }
    }
}

impl Default for GridFrame {
    fn default() -> Self {
        Self::new(1.0, Point2::new(0.0, 0.0))
    }
}
