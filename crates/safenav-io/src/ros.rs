//! ROS map_server maps: a YAML file (`image`, `resolution`, `origin`, `negate`,
//! `occupied_thresh`, `free_thresh`, optional `mode`) naming a PGM or PNG image.
//!
//! The pixel semantics follow nav2's `map_io` (`loadMapFromFile`): a pixel's *shade* is the mean
//! of its colour channels scaled to `0..=1` (`p / maxval` for a PGM, so 16-bit PGMs work), and its
//! occupancy is `occ = 1 - shade`, or `occ = shade` with `negate`. See [`RosThresholds::classify`]
//! for the three modes. The YAML's `origin` is the world pose of the lower-left pixel's outer
//! corner: it becomes the grid's origin. The image's row 0 is the top row of the map: it becomes
//! the grid's top row (our row 0 is at the bottom).

use std::fmt;
use std::path::{Path, PathBuf};

use image::DynamicImage;
use safenav::{CellState, OccupancyGrid, Point2};
use serde::Deserialize;
use serde::de::{self, Deserializer, IgnoredAny, MapAccess, SeqAccess, Visitor};
use serde_saphyr::Spanned;

use crate::image_decode::{decode, is_wide};
use crate::num::num;
use crate::occupancy_rule::{RosMapMode, RosThresholds};
use crate::pgm::{decode_pgm, grid_from_pgm};
use crate::read::{FileKind, ReadError, ReadLimits, read_bounded};
use crate::text::{quote, read_file, utf8};
use crate::{GridFrame, MapError};

/// Tolerance below which a YAML yaw counts as zero (rad).
const YAW_EPS_RAD: f64 = 1e-9;

/// The metadata of a ROS map YAML.
#[derive(Debug, Clone, PartialEq)]
pub struct RosMapMeta {
    /// The `image` field exactly as the YAML writes it.
    pub image: PathBuf,
    /// The image's path: `image` resolved against the YAML's directory (unless absolute).
    pub image_path: PathBuf,
    /// `resolution`: side of one cell (m).
    pub resolution_m: f64,
    /// `origin` x, y: world position of the map's lower-left corner (m). The yaw is always 0:
    /// a non-zero yaw is refused.
    pub origin: Point2,
    /// `mode`, `negate`, `occupied_thresh`, `free_thresh`.
    pub thresholds: RosThresholds,
}

impl RosMapMeta {
    /// The grid frame (resolution and origin) of the map.
    pub fn frame(&self) -> GridFrame {
        GridFrame::new(self.resolution_m, self.origin)
    }
}

/// A loaded ROS map: the grid and the YAML's metadata.
#[derive(Debug, Clone, PartialEq)]
pub struct RosMap {
    /// The occupancy grid, row 0 at the bottom, origin from the YAML.
    pub grid: OccupancyGrid,
    /// What the YAML said.
    pub meta: RosMapMeta,
}

/// Loads a ROS map_server map from its YAML file and the image it names (PGM P5/P2, 8 or 16
/// bit, or PNG; a relative `image` is relative to the YAML's directory).
///
/// Errors: [`MapError::MissingImage`] when the image does not exist, [`MapError::Field`] for a
/// missing, mistyped or out-of-range field (including a non-zero yaw), [`MapError::Parse`] for
/// malformed YAML, and the PGM / PNG errors (naming the image file) for a bad image.
pub fn load_ros_map(yaml_path: impl AsRef<Path>) -> Result<RosMap, MapError> {
    load_ros_map_with_limits(yaml_path.as_ref(), &ReadLimits::default())
}

/// [`load_ros_map`] with the size caps `limits` (the YAML is a text file, its image an image).
pub(crate) fn load_ros_map_with_limits(
    yaml_path: &Path,
    limits: &ReadLimits,
) -> Result<RosMap, MapError> {
    let bytes = read_file(yaml_path, FileKind::Text, limits)?;
    let text = utf8(&bytes, yaml_path)?;
    let meta = parse_ros_yaml(text, yaml_path)?;
    let image_bytes = match read_bounded(&meta.image_path, FileKind::Image, limits) {
        Ok(b) => b,
        Err(ReadError::Io { source, .. }) if source.kind() == std::io::ErrorKind::NotFound => {
            return Err(MapError::MissingImage {
                path: yaml_path.to_path_buf(),
                image: meta.image.clone(),
                looked_for: std::path::absolute(&meta.image_path)
                    .unwrap_or_else(|_| meta.image_path.clone()),
            });
        }
        Err(e) => return Err(e.into()),
    };
    let grid = grid_from_image_bytes(&image_bytes, &meta, &meta.image_path)?;
    Ok(RosMap { grid, meta })
}

/// [`load_ros_map`] from memory: the YAML text and the image's bytes. `yaml_path` names the YAML
/// in error messages and resolves the image path recorded in the metadata.
pub fn parse_ros_map_bytes(
    yaml_text: &str,
    image_bytes: &[u8],
    yaml_path: impl AsRef<Path>,
) -> Result<RosMap, MapError> {
    let meta = parse_ros_yaml(yaml_text, yaml_path)?;
    let grid = grid_from_image_bytes(image_bytes, &meta, &meta.image_path)?;
    Ok(RosMap { grid, meta })
}

/// Parses and validates a ROS map YAML. `yaml_path` names the file in errors, and `image` is
/// resolved against its directory. Keys other than the seven known ones are ignored, as
/// map_server does.
///
/// Rules: `image` a non-empty string; `resolution` finite and > 0; `origin` a list of three
/// finite numbers whose third (yaw) is 0; `negate` 0, 1, true or false; `occupied_thresh` and
/// `free_thresh` in `[0, 1]` with `free_thresh <= occupied_thresh`; `mode` (optional) `trinary`,
/// `scale` or `raw`.
pub fn parse_ros_yaml(text: &str, yaml_path: impl AsRef<Path>) -> Result<RosMapMeta, MapError> {
    let path = yaml_path.as_ref();
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let meaningful = text
        .lines()
        .map(str::trim)
        .any(|l| !l.is_empty() && !l.starts_with('#') && l != "---" && l != "...");
    if !meaningful {
        return Err(MapError::Empty {
            path: path.to_path_buf(),
            expected:
                "a ROS map YAML (image, resolution, origin, negate, occupied_thresh, free_thresh)"
                    .into(),
        });
    }
    let mut options = serde_saphyr::Options::default();
    options.with_snippet = false;
    options.non_finite_float_policy = serde_saphyr::NonFiniteFloatPolicy::PassThrough;
    let raw: RawRosYaml = serde_saphyr::from_str_with_options(text, options).map_err(|e| {
        let line = e
            .location()
            .map(|l| l.line())
            .and_then(|l| usize::try_from(l).ok())
            .filter(|&l| l > 0)
            .unwrap_or(1);
        // The library's advice to programmers is no help to the user who wrote the file.
        let message = e
            .to_string()
            .replace(", set DuplicateKeyPolicy in Options if acceptable", "");
        MapError::Parse {
            path: path.to_path_buf(),
            line,
            reason: format!("invalid YAML: {message}"),
        }
    })?;
    let f = FieldCheck { path };

    let (image_v, image_line) = f.required(&raw.image, "image")?;
    let image = match image_v {
        Yv::Str(s) if !s.trim().is_empty() => PathBuf::from(s),
        other => {
            return Err(f.err(
                "image",
                image_line,
                format!("must be a non-empty file name, got {}", other.describe()),
            ));
        }
    };
    let image_path = if image.is_absolute() {
        image.clone()
    } else {
        path.parent().unwrap_or(Path::new("")).join(&image)
    };

    let (v, line) = f.required(&raw.resolution, "resolution")?;
    let resolution_m = f.number(v, line, "resolution")?;
    if !(resolution_m.is_finite() && resolution_m > 0.0) {
        return Err(f.err(
            "resolution",
            line,
            format!(
                "must be a finite number > 0 (metres per cell), got {}",
                num(resolution_m)
            ),
        ));
    }

    let (v, line) = f.required(&raw.origin, "origin")?;
    let origin = f.origin(v, line)?;

    let (v, line) = f.required(&raw.negate, "negate")?;
    let negate = match v {
        Yv::Bool(b) => *b,
        Yv::Int(0) => false,
        Yv::Int(1) => true,
        other => {
            return Err(f.err(
                "negate",
                line,
                format!("must be 0, 1, true or false, got {}", other.describe()),
            ));
        }
    };

    let (v, occ_line) = f.required(&raw.occupied_thresh, "occupied_thresh")?;
    let occupied_thresh = f.unit_interval(v, occ_line, "occupied_thresh")?;
    let (v, free_line) = f.required(&raw.free_thresh, "free_thresh")?;
    let free_thresh = f.unit_interval(v, free_line, "free_thresh")?;
    if free_thresh > occupied_thresh {
        return Err(f.err(
            "free_thresh",
            free_line,
            format!("free_thresh {free_thresh} is greater than occupied_thresh {occupied_thresh}"),
        ));
    }

    let mode = match &raw.mode {
        None => RosMapMode::Trinary,
        Some(s) => {
            let line = span_line(s);
            match &s.value {
                Yv::Str(m) if m.eq_ignore_ascii_case("trinary") => RosMapMode::Trinary,
                Yv::Str(m) if m.eq_ignore_ascii_case("scale") => RosMapMode::Scale,
                Yv::Str(m) if m.eq_ignore_ascii_case("raw") => RosMapMode::Raw,
                other => {
                    return Err(f.err(
                        "mode",
                        line,
                        format!(
                            "must be \"trinary\", \"scale\" or \"raw\", got {}",
                            other.describe()
                        ),
                    ));
                }
            }
        }
    };

    Ok(RosMapMeta {
        image,
        image_path,
        resolution_m,
        origin,
        thresholds: RosThresholds {
            mode,
            negate,
            occupied_thresh,
            free_thresh,
        },
    })
}

/// Decodes the image of a ROS map (PGM by its magic bytes, anything else through the `image`
/// crate) into a grid in the map's frame.
fn grid_from_image_bytes(
    bytes: &[u8],
    meta: &RosMapMeta,
    image_path: &Path,
) -> Result<OccupancyGrid, MapError> {
    if matches!(bytes.get(..2), Some(b"P5" | b"P2")) {
        let pgm = decode_pgm(bytes, image_path)?;
        grid_from_pgm(&pgm, &meta.frame(), &meta.thresholds, image_path)
    } else {
        let img = decode(bytes, None, image_path)?;
        grid_from_image(&img, &meta.frame(), &meta.thresholds, image_path)
    }
}

/// A decoded image classified by `thresholds`, rows flipped.
fn grid_from_image(
    img: &DynamicImage,
    frame: &GridFrame,
    thresholds: &RosThresholds,
    path: &Path,
) -> Result<OccupancyGrid, MapError> {
    let grid_err = |source| MapError::Grid {
        path: path.to_path_buf(),
        source,
    };
    let (w, h) = (img.width() as usize, img.height() as usize);
    OccupancyGrid::check_shape(w, h, frame.resolution_m, frame.origin).map_err(grid_err)?;
    let has_alpha = img.color().has_alpha();
    let cells = if is_wide(img) {
        classify_rgba(img.to_rgba16().as_raw(), w, 65535.0, has_alpha, thresholds)
    } else {
        classify_rgba(img.to_rgba8().as_raw(), w, 255.0, has_alpha, thresholds)
    };
    OccupancyGrid::from_cells(w, h, frame.resolution_m, frame.origin, cells).map_err(grid_err)
}

fn classify_rgba<T: Copy + Into<f64>>(
    raw: &[T],
    width: usize,
    max: f64,
    has_alpha: bool,
    thresholds: &RosThresholds,
) -> Vec<CellState> {
    let (pixels, _) = raw.as_chunks::<4>();
    pixels
        .chunks_exact(width)
        .rev()
        .flat_map(|row| {
            row.iter().map(|&[r, g, b, a]| {
                let shade = (r.into() + g.into() + b.into()) / (3.0 * max);
                let alpha = has_alpha.then(|| a.into() / max);
                thresholds.classify(shade, alpha)
            })
        })
        .collect()
}

/// The fields map_server reads; anything else in the YAML is ignored.
#[derive(Deserialize)]
struct RawRosYaml {
    image: Option<Spanned<Yv>>,
    resolution: Option<Spanned<Yv>>,
    origin: Option<Spanned<Yv>>,
    negate: Option<Spanned<Yv>>,
    occupied_thresh: Option<Spanned<Yv>>,
    free_thresh: Option<Spanned<Yv>>,
    mode: Option<Spanned<Yv>>,
}

fn span_line(s: &Spanned<Yv>) -> Option<usize> {
    usize::try_from(s.referenced.line()).ok().filter(|&l| l > 0)
}

struct FieldCheck<'a> {
    path: &'a Path,
}

impl FieldCheck<'_> {
    fn err(&self, field: &str, line: Option<usize>, reason: String) -> MapError {
        MapError::Field {
            path: self.path.to_path_buf(),
            field: field.to_string(),
            line,
            reason,
        }
    }

    fn required<'v>(
        &self,
        v: &'v Option<Spanned<Yv>>,
        field: &str,
    ) -> Result<(&'v Yv, Option<usize>), MapError> {
        match v {
            Some(s) if !matches!(s.value, Yv::Null) => Ok((&s.value, span_line(s))),
            Some(s) => Err(self.err(field, span_line(s), "is empty (null)".into())),
            None => Err(self.err(field, None, "is missing".into())),
        }
    }

    fn number(&self, v: &Yv, line: Option<usize>, field: &str) -> Result<f64, MapError> {
        v.as_f64().ok_or_else(|| {
            self.err(
                field,
                line,
                format!("must be a number, got {}", v.describe()),
            )
        })
    }

    fn unit_interval(&self, v: &Yv, line: Option<usize>, field: &str) -> Result<f64, MapError> {
        let x = self.number(v, line, field)?;
        if (0.0..=1.0).contains(&x) {
            Ok(x)
        } else {
            Err(self.err(
                field,
                line,
                format!("must be a number in [0, 1], got {}", num(x)),
            ))
        }
    }

    fn origin(&self, v: &Yv, line: Option<usize>) -> Result<Point2, MapError> {
        let items = match v {
            Yv::Seq(items) => items,
            other => {
                return Err(self.err(
                    "origin",
                    line,
                    format!(
                        "must be a list of 3 numbers [x, y, yaw], got {}",
                        other.describe()
                    ),
                ));
            }
        };
        let [x, y, yaw] = items.as_slice() else {
            return Err(self.err(
                "origin",
                line,
                format!(
                    "must have 3 elements [x, y, yaw], got {} element(s)",
                    items.len()
                ),
            ));
        };
        let mut values = [0.0; 3];
        for ((slot, item), name) in values.iter_mut().zip([x, y, yaw]).zip(["x", "y", "yaw"]) {
            *slot = match item.as_f64() {
                Some(n) if n.is_finite() => n,
                Some(n) => {
                    return Err(self.err(
                        "origin",
                        line,
                        format!("{name} must be a finite number, got {}", num(n)),
                    ));
                }
                None => {
                    return Err(self.err(
                        "origin",
                        line,
                        format!("{name} must be a number, got {}", item.describe()),
                    ));
                }
            };
        }
        let [x, y, yaw] = values;
        if yaw.abs() > YAW_EPS_RAD {
            return Err(self.err(
                "origin",
                line,
                format!(
                    "yaw is {} rad, but only yaw 0 is supported (a rotated map cannot be an axis-aligned grid)",
                    num(yaw)
                ),
            ));
        }
        Ok(Point2::new(x, y))
    }
}

/// A YAML value, as loosely typed as the YAML itself, so that each field's type is checked here
/// with a message that names the field.
#[derive(Debug, Clone, PartialEq)]
enum Yv {
    Null,
    Bool(bool),
    Int(i128),
    Float(f64),
    Str(String),
    Seq(Vec<Yv>),
    Map,
}

impl Yv {
    fn as_f64(&self) -> Option<f64> {
        match self {
            Yv::Int(i) => Some(*i as f64),
            Yv::Float(x) => Some(*x),
            _ => None,
        }
    }

    fn describe(&self) -> String {
        match self {
            Yv::Null => "null".into(),
            Yv::Bool(b) => format!("the boolean {b}"),
            Yv::Int(i) => format!("{i}"),
            Yv::Float(x) => num(*x).to_string(),
            Yv::Str(s) => format!("the string {}", quote(s)),
            Yv::Seq(items) => format!("a list of {} element(s)", items.len()),
            Yv::Map => "a mapping".into(),
        }
    }
}

impl<'de> Deserialize<'de> for Yv {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(YvVisitor)
    }
}

struct YvVisitor;

impl<'de> Visitor<'de> for YvVisitor {
    type Value = Yv;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("any YAML value")
    }

    fn visit_bool<E: de::Error>(self, v: bool) -> Result<Yv, E> {
        Ok(Yv::Bool(v))
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Yv, E> {
        Ok(Yv::Int(i128::from(v)))
    }
    fn visit_i128<E: de::Error>(self, v: i128) -> Result<Yv, E> {
        Ok(Yv::Int(v))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Yv, E> {
        Ok(Yv::Int(i128::from(v)))
    }
    fn visit_u128<E: de::Error>(self, v: u128) -> Result<Yv, E> {
        Ok(i128::try_from(v).map_or(Yv::Float(v as f64), Yv::Int))
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Yv, E> {
        Ok(Yv::Float(v))
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Yv, E> {
        Ok(Yv::Str(v.to_owned()))
    }
    fn visit_string<E: de::Error>(self, v: String) -> Result<Yv, E> {
        Ok(Yv::Str(v))
    }
    fn visit_bytes<E: de::Error>(self, v: &[u8]) -> Result<Yv, E> {
        Ok(Yv::Str(String::from_utf8_lossy(v).into_owned()))
    }
    fn visit_unit<E: de::Error>(self) -> Result<Yv, E> {
        Ok(Yv::Null)
    }
    fn visit_none<E: de::Error>(self) -> Result<Yv, E> {
        Ok(Yv::Null)
    }
    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Yv, D::Error> {
        Yv::deserialize(d)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Yv, A::Error> {
        let mut items = Vec::new();
        while let Some(item) = seq.next_element::<Yv>()? {
            items.push(item);
        }
        Ok(Yv::Seq(items))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Yv, A::Error> {
        while map.next_entry::<IgnoredAny, IgnoredAny>()?.is_some() {}
        Ok(Yv::Map)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classify_modes() {
        let t = RosThresholds::default();
        assert_eq!(t.classify(1.0, None), CellState::Free);
        assert_eq!(t.classify(0.0, None), CellState::Occupied);
        assert_eq!(t.classify(205.0 / 255.0, None), CellState::Unknown);
        let neg = RosThresholds { negate: true, ..t };
        assert_eq!(neg.classify(1.0, None), CellState::Occupied);
        let scale = RosThresholds {
            mode: RosMapMode::Scale,
            ..t
        };
        assert_eq!(scale.classify(1.0, Some(0.5)), CellState::Unknown);
        assert_eq!(scale.classify(1.0, Some(1.0)), CellState::Free);
        let raw = RosThresholds {
            mode: RosMapMode::Raw,
            ..t
        };
        assert_eq!(raw.classify(0.0, None), CellState::Free);
        assert_eq!(raw.classify(100.0 / 255.0, None), CellState::Occupied);
        assert_eq!(raw.classify(50.0 / 255.0, None), CellState::Unknown);
        assert_eq!(raw.classify(1.0, None), CellState::Unknown);
    }
}
