//! PGM (portable graymap) decoding: binary `P5` with 8-bit or 16-bit samples, ASCII `P2`, and `#`
//! comments anywhere in the header. Also the bare-PGM map loader (a PGM without a ROS YAML).

use std::path::Path;

use safenav::{CellState, OccupancyGrid, Point2};

use crate::occupancy_rule::RosThresholds;
use crate::read::{FileKind, ReadLimits};
use crate::text::{plain_usize, quote, read_file};
use crate::{GridFrame, MapError};

/// A decoded PGM image: samples row-major with row 0 at the TOP, as in the file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PgmImage {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// The largest sample value (1..=65535); a sample's brightness is `sample / maxval`.
    pub maxval: u16,
    /// `width * height` samples, top row first, each in `0..=maxval`.
    pub samples: Vec<u16>,
}

/// Decodes a PGM image from memory; `name` is the path used in error messages.
///
/// The header's width x height is checked against [`safenav::MAX_GRID_CELLS`] before anything is
/// allocated, and a short raster is a [`MapError::Truncated`] that says how many bytes (P5) or
/// samples (P2) were expected and found. Bytes after the first image are ignored (the format
/// allows several images in one stream).
pub fn decode_pgm(bytes: &[u8], name: impl AsRef<Path>) -> Result<PgmImage, MapError> {
    let path = name.as_ref();
    let pgm_err = |reason: String| MapError::Pgm {
        path: path.to_path_buf(),
        reason,
    };
    if bytes.is_empty() {
        return Err(MapError::Empty {
            path: path.to_path_buf(),
            expected: "a PGM image (magic number P5 or P2)".into(),
        });
    }
    let ascii = match bytes.get(..2) {
        Some(b"P5") => false,
        Some(b"P2") => true,
        Some(m @ [b'P', b'1'..=b'7']) => {
            return Err(MapError::UnsupportedFormat {
                path: path.to_path_buf(),
                reason: format!(
                    "netpbm magic number {} is not a graymap; only PGM (P5 binary, P2 ASCII) is read here",
                    String::from_utf8_lossy(m)
                ),
            });
        }
        _ => {
            return Err(pgm_err(format!(
                "bad magic number {}: expected P5 (binary) or P2 (ASCII)",
                describe_bytes(bytes.get(..2).unwrap_or(bytes))
            )));
        }
    };
    let mut header = Tokens::new(bytes, 2);
    let width = header.dimension("width", path)?;
    let height = header.dimension("height", path)?;
    OccupancyGrid::check_shape(width, height, 1.0, Point2::default()).map_err(|source| {
        MapError::Grid {
            path: path.to_path_buf(),
            source,
        }
    })?;
    let maxval_tok = header
        .next_token()
        .ok_or_else(|| pgm_err("header ends before the maxval".into()))?;
    let maxval = plain_usize(&maxval_tok.text)
        .filter(|&m| (1..=65535).contains(&m))
        .and_then(|m| u16::try_from(m).ok())
        .ok_or_else(|| {
            pgm_err(format!(
                "maxval {} on header line {} must be an integer in 1..=65535",
                quote(&maxval_tok.text),
                maxval_tok.line
            ))
        })?;
    let count = width * height; // cannot overflow: check_shape bounded it
    let samples = if ascii {
        ascii_samples(bytes, header.pos, count, maxval, width, path)?
    } else {
        binary_samples(bytes, header.pos, count, maxval, width, path)?
    };
    Ok(PgmImage {
        width,
        height,
        maxval,
        samples,
    })
}

/// Reads a PGM file as an occupancy grid with ROS map_server semantics `thresholds` (use
/// [`RosThresholds::default`] for trinary 0.65 / 0.196), in `frame`. PGM row 0 is the top row: it
/// becomes the grid's top row.
pub fn load_pgm_map(
    path: impl AsRef<Path>,
    frame: &GridFrame,
    thresholds: &RosThresholds,
) -> Result<OccupancyGrid, MapError> {
    load_pgm_map_with_limits(path.as_ref(), frame, thresholds, &ReadLimits::default())
}

/// [`load_pgm_map`] with the size caps `limits` (a PGM is an image, even in its ASCII form).
pub(crate) fn load_pgm_map_with_limits(
    path: &Path,
    frame: &GridFrame,
    thresholds: &RosThresholds,
    limits: &ReadLimits,
) -> Result<OccupancyGrid, MapError> {
    let bytes = read_file(path, FileKind::Image, limits)?;
    parse_pgm_bytes(&bytes, path, frame, thresholds)
}

/// [`load_pgm_map`] on bytes in memory; `name` is the path used in error messages.
pub fn parse_pgm_bytes(
    bytes: &[u8],
    name: impl AsRef<Path>,
    frame: &GridFrame,
    thresholds: &RosThresholds,
) -> Result<OccupancyGrid, MapError> {
    let path = name.as_ref();
    let pgm = decode_pgm(bytes, path)?;
    grid_from_pgm(&pgm, frame, thresholds, path)
}

fn binary_samples(
    bytes: &[u8],
    pos: usize,
    count: usize,
    maxval: u16,
    width: usize,
    path: &Path,
) -> Result<Vec<u16>, MapError> {
    // Exactly one whitespace byte separates maxval from the raster.
    match bytes.get(pos) {
        Some(b) if b.is_ascii_whitespace() => {}
        None => {
            return Err(MapError::Truncated {
                path: path.to_path_buf(),
                expected: count * if maxval > 255 { 2 } else { 1 },
                actual: 0,
                unit: "bytes",
            });
        }
        Some(&b) => {
            return Err(MapError::Pgm {
                path: path.to_path_buf(),
                reason: format!(
                    "expected one whitespace byte after the maxval, found {}",
                    describe_bytes(&[b])
                ),
            });
        }
    }
    let data = bytes.get(pos + 1..).unwrap_or_default();
    let wide = maxval > 255;
    let needed = if wide { count * 2 } else { count };
    let raster = data.get(..needed).ok_or(MapError::Truncated {
        path: path.to_path_buf(),
        expected: needed,
        actual: data.len(),
        unit: "bytes",
    })?;
    let samples: Vec<u16> = if wide {
        let (pairs, _) = raster.as_chunks::<2>();
        pairs.iter().map(|&p| u16::from_be_bytes(p)).collect()
    } else {
        raster.iter().map(|&b| u16::from(b)).collect()
    };
    check_range(&samples, maxval, width, path)?;
    Ok(samples)
}

fn ascii_samples(
    bytes: &[u8],
    pos: usize,
    count: usize,
    maxval: u16,
    width: usize,
    path: &Path,
) -> Result<Vec<u16>, MapError> {
    let mut tokens = Tokens::new(bytes, pos);
    // Every sample takes at least two bytes (a digit and a separator) but the last: the capacity
    // is bounded by the input, not by the header.
    let mut samples = Vec::with_capacity(count.min(bytes.len().saturating_sub(pos) / 2 + 1));
    while samples.len() < count {
        let Some(tok) = tokens.next_token() else {
            return Err(MapError::Truncated {
                path: path.to_path_buf(),
                expected: count,
                actual: samples.len(),
                unit: "samples",
            });
        };
        let i = samples.len();
        let value = plain_usize(&tok.text)
            .and_then(|v| u16::try_from(v).ok())
            .ok_or_else(|| MapError::Parse {
                path: path.to_path_buf(),
                line: tok.line,
                reason: format!(
                    "PGM sample {} (pixel column {}, row {} from the top) is not an integer in 0..={maxval}",
                    quote(&tok.text),
                    i % width + 1,
                    i / width + 1
                ),
            })?;
        samples.push(value);
    }
    check_range(&samples, maxval, width, path)?;
    Ok(samples)
}

fn check_range(samples: &[u16], maxval: u16, width: usize, path: &Path) -> Result<(), MapError> {
    match samples.iter().position(|&s| s > maxval) {
        None => Ok(()),
        Some(i) => Err(MapError::Pgm {
            path: path.to_path_buf(),
            reason: format!(
                "sample {} at pixel column {}, row {} from the top exceeds maxval {maxval}",
                samples.get(i).copied().unwrap_or_default(),
                i % width.max(1) + 1,
                i / width.max(1) + 1
            ),
        }),
    }
}

/// Bytes for an error message: printable ASCII as text, anything else in hex.
fn describe_bytes(b: &[u8]) -> String {
    if !b.is_empty() && b.iter().all(|c| c.is_ascii_graphic()) {
        format!("{:?}", String::from_utf8_lossy(b))
    } else {
        let hex: Vec<String> = b.iter().map(|c| format!("0x{c:02X}")).collect();
        format!("[{}]", hex.join(" "))
    }
}

struct Token {
    text: String,
    line: usize,
}

/// Whitespace-separated tokens of a netpbm header, skipping `#` comments.
struct Tokens<'a> {
    bytes: &'a [u8],
    pos: usize,
    line: usize,
}

impl<'a> Tokens<'a> {
    fn new(bytes: &'a [u8], pos: usize) -> Self {
        let line = 1 + bytes
            .get(..pos)
            .unwrap_or_default()
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        Self { bytes, pos, line }
    }

    fn peek(&self) -> Option<u8> {
        self.bytes.get(self.pos).copied()
    }

    fn next_token(&mut self) -> Option<Token> {
        // Skip whitespace and comments.
        loop {
            match self.peek()? {
                b'\n' => {
                    self.line += 1;
                    self.pos += 1;
                }
                b if b.is_ascii_whitespace() => self.pos += 1,
                b'#' => {
                    while let Some(b) = self.peek() {
                        if b == b'\n' || b == b'\r' {
                            break;
                        }
                        self.pos += 1;
                    }
                }
                _ => break,
            }
        }
        let start = self.pos;
        while let Some(b) = self.peek() {
            if b.is_ascii_whitespace() || b == b'#' {
                break;
            }
            self.pos += 1;
        }
        let raw = self.bytes.get(start..self.pos).unwrap_or_default();
        Some(Token {
            text: String::from_utf8_lossy(raw).into_owned(),
            line: self.line,
        })
    }

    fn dimension(&mut self, what: &str, path: &Path) -> Result<usize, MapError> {
        let tok = self.next_token().ok_or_else(|| MapError::Pgm {
            path: path.to_path_buf(),
            reason: format!("header ends before the {what}"),
        })?;
        match plain_usize(&tok.text) {
            Some(v) => Ok(v),
            None if !tok.text.is_empty() && tok.text.bytes().all(|b| b.is_ascii_digit()) => {
                // All digits but does not fit usize: certainly too large.
                Err(MapError::Pgm {
                    path: path.to_path_buf(),
                    reason: format!(
                        "{what} {} on header line {} is too large",
                        quote(&tok.text),
                        tok.line
                    ),
                })
            }
            None => Err(MapError::Pgm {
                path: path.to_path_buf(),
                reason: format!(
                    "{what} {} on header line {} is not a non-negative integer",
                    quote(&tok.text),
                    tok.line
                ),
            }),
        }
    }
}

/// A PGM's samples classified by `thresholds`, rows flipped so the top row ends on top.
pub(crate) fn grid_from_pgm(
    pgm: &PgmImage,
    frame: &GridFrame,
    thresholds: &RosThresholds,
    path: &Path,
) -> Result<OccupancyGrid, MapError> {
    let grid_err = |source| MapError::Grid {
        path: path.to_path_buf(),
        source,
    };
    OccupancyGrid::check_shape(pgm.width, pgm.height, frame.resolution_m, frame.origin)
        .map_err(grid_err)?;
    let maxval = f64::from(pgm.maxval.max(1));
    let cells: Vec<CellState> = pgm
        .samples
        .chunks_exact(pgm.width)
        .rev()
        .flat_map(|row| {
            row.iter()
                .map(|&s| thresholds.classify(f64::from(s) / maxval, None))
        })
        .collect();
    OccupancyGrid::from_cells(
        pgm.width,
        pgm.height,
        frame.resolution_m,
        frame.origin,
        cells,
    )
    .map_err(grid_err)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn p2_with_comments_and_16_bit_p5() {
        let p2 = b"P2\n# a comment\n3 2 # trailing\n# another\n100\n0 50 100\n100 # x\n 50 0\n";
        let img = decode_pgm(p2, "a.pgm").unwrap();
        assert_eq!((img.width, img.height, img.maxval), (3, 2, 100));
        assert_eq!(img.samples, vec![0, 50, 100, 100, 50, 0]);

        let mut p5 = b"P5 2 1 65535\n".to_vec();
        p5.extend_from_slice(&[0x12, 0x34, 0xFF, 0xFF]);
        let img = decode_pgm(&p5, "b.pgm").unwrap();
        assert_eq!(img.samples, vec![0x1234, 0xFFFF]);
    }

    #[test]
    fn sample_above_maxval_is_refused() {
        let err = decode_pgm(b"P2 2 1 10 3 11", "c.pgm").unwrap_err();
        let msg = err.to_string();
        assert!(matches!(err, MapError::Pgm { .. }), "{msg}");
        assert!(
            msg.contains("sample 11") && msg.contains("column 2"),
            "{msg}"
        );
    }
}
