//! map_server's pixel-to-cell rule (the YAML's `mode`, `negate` and thresholds), shared by the
//! ROS loader and the PGM reader.

use safenav::CellState;
use std::fmt;

/// How map_server turns pixel occupancy into cell states (the YAML's `mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum RosMapMode {
    /// `trinary` (the default): occupied above `occupied_thresh`, free below `free_thresh`,
    /// unknown in between.
    #[default]
    Trinary,
    /// `scale`: like trinary, but a not fully opaque pixel is unknown; ROS would give the
    /// in-between pixels a graded cost (0..100): our three-state grid makes them unknown.
    Scale,
    /// `raw`: the pixel value itself is the ROS occupancy value (0..=100; larger is unknown).
    Raw,
}

impl RosMapMode {
    /// The YAML spelling: `trinary`, `scale` or `raw`.
    pub fn as_str(self) -> &'static str {
        match self {
            RosMapMode::Trinary => "trinary",
            RosMapMode::Scale => "scale",
            RosMapMode::Raw => "raw",
        }
    }
}

impl fmt::Display for RosMapMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The pixel-to-cell rule of a ROS map: `mode`, `negate` and the two thresholds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RosThresholds {
    /// How occupancy becomes a cell state.
    pub mode: RosMapMode,
    /// When true, dark pixels are free and light ones occupied (ignored in `raw` mode, as in nav2).
    pub negate: bool,
    /// Occupancy (0..=1) above which a cell is occupied. Default 0.65.
    pub occupied_thresh: f64,
    /// Occupancy (0..=1) below which a cell is free. Default 0.196.
    pub free_thresh: f64,
}

impl Default for RosThresholds {
    /// map_server's usual values: trinary, not negated, 0.65 / 0.196.
    fn default() -> Self {
        Self {
            mode: RosMapMode::Trinary,
            negate: false,
            occupied_thresh: 0.65,
            free_thresh: 0.196,
        }
    }
}

impl RosThresholds {
    /// The cell state of one pixel. `shade` is the mean of its colour channels in `0..=1`
    /// (0 black, 1 white); `alpha` its opacity in `0..=1` when the image has an alpha channel.
    ///
    /// With `occ = 1 - shade` (or `shade` when `negate`), as nav2 does:
    /// - `trinary`: `occ > occupied_thresh` is occupied, `occ < free_thresh` free, anything else
    ///   unknown. An alpha channel is averaged into the shade like a fourth colour channel, as
    ///   nav2 does: an opaque grey 205 (ROS "unknown") then reads as free, and with `negate` an
    ///   opaque black pixel as unknown. Save trinary maps without alpha (map_saver does).
    /// - `scale`: a pixel that is not fully opaque is unknown; otherwise as trinary. ROS maps the
    ///   in-between range to a graded cost 1..99; our three-state grid cannot hold it, so it is
    ///   unknown (the graded cost is lost).
    /// - `raw`: `v = round(255 * shade)` is the ROS occupancy value itself (nav2 ignores `negate`
    ///   here); values above 100 are unknown (nav2: -1). For a three-state grid, `v / 100` is read
    ///   as an occupancy probability with the same thresholds: with the defaults, 0..=19 is free,
    ///   66..=100 occupied, 20..=65 unknown.
    pub fn classify(&self, shade: f64, alpha: Option<f64>) -> CellState {
        let occupancy = |s: f64| if self.negate { s } else { 1.0 - s };
        match self.mode {
            RosMapMode::Trinary => {
                let s = match alpha {
                    Some(a) => (3.0 * shade + a) / 4.0,
                    None => shade,
                };
                self.threshold(occupancy(s))
            }
            RosMapMode::Scale => {
                if alpha.is_some_and(|a| a < 1.0) {
                    CellState::Unknown
                } else {
                    self.threshold(occupancy(shade))
                }
            }
            RosMapMode::Raw => {
                let v = (shade * 255.0).round();
                if (0.0..=100.0).contains(&v) {
                    self.threshold(v / 100.0)
                } else {
                    CellState::Unknown
                }
            }
        }
    }

    fn threshold(&self, occ: f64) -> CellState {
        if occ > self.occupied_thresh {
            CellState::Occupied
        } else if occ < self.free_thresh {
            CellState::Free
        } else {
            CellState::Unknown
        }
    }
}
