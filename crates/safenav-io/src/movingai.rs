//! Moving AI Lab grid benchmarks (movingai.com/benchmarks/formats.html): `.map` grids and
//! `.scen` problem lists.
//!
//! A `.map` is a header (`type octile`, `height H`, `width W`, in any order), a `map` line, then
//! H rows of W characters. `.`, `G` (ground) and `S` (swamp) are passable; `@`, `O` (out of
//! bounds), `T` (trees) and `W` (water) are blocked. Row 0 of the file is the TOP row (Moving AI
//! cell `(x, y)` has y growing down); the loader flips it so that the grid's row 0 is at the
//! bottom. Convert Moving AI coordinates with [`movingai_cell`]. Both `\n` and `\r\n` line
//! endings work, as does a missing final newline.

use std::path::Path;

use safenav::{Cell, CellState, OccupancyGrid};

use crate::read::{FileKind, ReadLimits};
use crate::text::{numbered_lines, plain_usize, positive_usize, quote, read_file, utf8};
use crate::{GridFrame, MapError};

/// Loads a Moving AI `.map` file as a grid in `frame` (the format has no metric frame; the usual
/// choice is [`GridFrame::default`]: 1 m per cell, origin (0, 0)).
pub fn load_movingai_map(
    path: impl AsRef<Path>,
    frame: &GridFrame,
) -> Result<OccupancyGrid, MapError> {
    load_movingai_map_with_limits(path.as_ref(), frame, &ReadLimits::default())
}

/// [`load_movingai_map`] with the size caps `limits`.
pub fn load_movingai_map_with_limits(
    path: impl AsRef<Path>,
    frame: &GridFrame,
    limits: &ReadLimits,
) -> Result<OccupancyGrid, MapError> {
    let path = path.as_ref();
    let bytes = read_file(path, FileKind::Text, limits)?;
    let text = utf8(&bytes, path)?;
    parse_movingai_str(text, path, frame)
}

/// [`load_movingai_map`] on text in memory; `name` is the path used in error messages.
pub fn parse_movingai_str(
    text: &str,
    name: impl AsRef<Path>,
    frame: &GridFrame,
) -> Result<OccupancyGrid, MapError> {
    let path = name.as_ref();
    let perr = |line: usize, reason: String| MapError::Parse {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let mut lines = numbered_lines(text);
    let mut kind: Option<(usize, &str)> = None;
    let mut height: Option<(usize, usize)> = None;
    let mut width: Option<(usize, usize)> = None;
    let mut last_line = 0;
    let mut map_line = None;
    for (n, line) in lines.by_ref() {
        last_line = n;
        let mut words = line.split_whitespace();
        let Some(key) = words.next() else {
            continue; // blank header line
        };
        if key == "map" {
            if let Some(extra) = words.next() {
                return Err(perr(n, format!("unexpected {} after `map`", quote(extra))));
            }
            map_line = Some(n);
            break;
        }
        if !matches!(key, "type" | "height" | "width") {
            return Err(perr(
                n,
                format!(
                    "unknown header key {} (expected type, height, width, then map)",
                    quote(key)
                ),
            ));
        }
        let (Some(value), None) = (words.next(), words.next()) else {
            return Err(perr(
                n,
                format!("header line must be `{key} <value>`, got {}", quote(line)),
            ));
        };
        let slot_taken = if key == "type" {
            kind.replace((n, value)).is_some()
        } else {
            let v = positive_usize(value).ok_or_else(|| {
                perr(
                    n,
                    format!("{key} must be a positive integer, got {}", quote(value)),
                )
            })?;
            let slot = if key == "height" {
                &mut height
            } else {
                &mut width
            };
            slot.replace((n, v)).is_some()
        };
        if slot_taken {
            return Err(perr(n, format!("header key `{key}` given twice")));
        }
    }
    let Some(map_line) = map_line else {
        if kind.is_none() && height.is_none() && width.is_none() {
            return Err(MapError::Empty {
                path: path.to_path_buf(),
                expected: "a Moving AI map (type octile, height H, width W, map, then H rows)"
                    .into(),
            });
        }
        return Err(perr(
            last_line + 1,
            "file ends before the `map` line that starts the grid".into(),
        ));
    };
    let missing = |what: &str| perr(map_line, format!("header lacks `{what}` before `map`"));
    let (type_line, kind) = kind.ok_or_else(|| missing("type"))?;
    if kind != "octile" {
        return Err(perr(
            type_line,
            format!("unsupported map type {} (only octile)", quote(kind)),
        ));
    }
    let (_, height) = height.ok_or_else(|| missing("height"))?;
    let (_, width) = width.ok_or_else(|| missing("width"))?;
    OccupancyGrid::check_shape(width, height, frame.resolution_m, frame.origin).map_err(
        |source| MapError::Grid {
            path: path.to_path_buf(),
            source,
        },
    )?;

    // Rows top-down as in the file; the capacity is bounded by the text actually present.
    let mut top_down: Vec<CellState> = Vec::with_capacity((width * height).min(text.len()));
    let mut rows = 0;
    let mut line_no = map_line;
    while rows < height {
        let Some((n, line)) = lines.next() else {
            return Err(perr(
                line_no + 1,
                format!(
                    "file ends after {rows} of the {height} map rows (header says height {height})"
                ),
            ));
        };
        line_no = n;
        let len = line.chars().count();
        if len != width {
            return Err(perr(
                n,
                format!(
                    "map row {} has {len} characters, expected {width} (header width)",
                    rows + 1
                ),
            ));
        }
        for (col, ch) in line.chars().enumerate() {
            let state = match ch {
                '.' | 'G' | 'S' => CellState::Free,
                '@' | 'O' | 'T' | 'W' => CellState::Occupied,
                other => {
                    return Err(perr(
                        n,
                        format!(
                            "column {}: invalid map character {other:?} (passable: . G S; blocked: @ O T W)",
                            col + 1
                        ),
                    ));
                }
            };
            top_down.push(state);
        }
        rows += 1;
    }
    if let Some((n, _)) = lines.find(|(_, l)| !l.trim().is_empty()) {
        return Err(perr(
            n,
            format!("unexpected text after the {height} map rows (header says height {height})"),
        ));
    }
    let cells: Vec<CellState> = top_down
        .chunks_exact(width)
        .rev()
        .flatten()
        .copied()
        .collect();
    OccupancyGrid::from_cells(width, height, frame.resolution_m, frame.origin, cells).map_err(
        |source| MapError::Grid {
            path: path.to_path_buf(),
            source,
        },
    )
}

/// One problem of a Moving AI `.scen` file, in Moving AI's own coordinates: `(x, y)` with x
/// growing right and y growing DOWN from the top-left cell. Convert with [`movingai_cell`] or
/// [`ScenProblem::start_cell`] / [`ScenProblem::goal_cell`].
#[derive(Debug, Clone, PartialEq)]
pub struct ScenProblem {
    /// Difficulty bucket.
    pub bucket: u32,
    /// The map file the problem is for, as written (e.g. `maps/dao/arena.map`).
    pub map_name: String,
    /// The map's width in cells, as stated on the line.
    pub map_width: usize,
    /// The map's height in cells, as stated on the line.
    pub map_height: usize,
    /// Start cell `(x, y)`, y down.
    pub start: (usize, usize),
    /// Goal cell `(x, y)`, y down.
    pub goal: (usize, usize),
    /// Optimal path length in cells (8-connected, diagonal sqrt 2, no corner cutting). In the old
    /// GPPC files 0 with start != goal means "no path".
    pub optimal_length: f64,
}

impl ScenProblem {
    /// The start as a grid cell of `grid` (row 0 at the bottom), or `None` outside it.
    pub fn start_cell(&self, grid: &OccupancyGrid) -> Option<Cell> {
        movingai_cell(grid, self.start.0, self.start.1)
    }

    /// The goal as a grid cell of `grid` (row 0 at the bottom), or `None` outside it.
    pub fn goal_cell(&self, grid: &OccupancyGrid) -> Option<Cell> {
        movingai_cell(grid, self.goal.0, self.goal.1)
    }
}

/// The grid cell of Moving AI coordinate `(x, y)` (y down from the top row) in a grid loaded by
/// [`load_movingai_map`]: `Cell::new(x, height - 1 - y)`, or `None` when outside the grid.
pub fn movingai_cell(grid: &OccupancyGrid, x: usize, y: usize) -> Option<Cell> {
    if x >= grid.width() || y >= grid.height() {
        return None;
    }
    Some(Cell::new(x, grid.height() - 1 - y))
}

/// Loads a Moving AI `.scen` file: `version 1` (or `version 1.0`), then one problem a line,
/// fields separated by tabs (or, when a line has no tab, by whitespace): `bucket map width height
/// startx starty goalx goaly optimal_length`. Blank lines are skipped.
pub fn load_movingai_scen(path: impl AsRef<Path>) -> Result<Vec<ScenProblem>, MapError> {
    load_movingai_scen_with_limits(path, &ReadLimits::default())
}

/// [`load_movingai_scen`] with the size caps `limits` (a `.scen` is a text file).
pub fn load_movingai_scen_with_limits(
    path: impl AsRef<Path>,
    limits: &ReadLimits,
) -> Result<Vec<ScenProblem>, MapError> {
    let path = path.as_ref();
    let bytes = read_file(path, FileKind::Text, limits)?;
    let text = utf8(&bytes, path)?;
    parse_movingai_scen_str(text, path)
}

/// [`load_movingai_scen`] on text in memory; `name` is the path used in error messages.
///
/// Each line is checked: nine fields, integers where integers belong, a finite non-negative
/// optimal length, and start and goal inside the width x height the line states.
pub fn parse_movingai_scen_str(
    text: &str,
    name: impl AsRef<Path>,
) -> Result<Vec<ScenProblem>, MapError> {
    let path = name.as_ref();
    let perr = |line: usize, reason: String| MapError::Parse {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let mut lines = numbered_lines(text).filter(|(_, l)| !l.trim().is_empty());
    let Some((n, header)) = lines.next() else {
        return Err(MapError::Empty {
            path: path.to_path_buf(),
            expected: "a Moving AI scenario (version 1, then one problem a line)".into(),
        });
    };
    let words: Vec<&str> = header.split_whitespace().collect();
    match words.as_slice() {
        ["version", v] if v.parse::<f64>().ok() == Some(1.0) => {}
        ["version", v] => {
            return Err(perr(
                n,
                format!("unsupported scenario version {} (only version 1)", quote(v)),
            ));
        }
        _ => {
            return Err(perr(
                n,
                format!(
                    "expected the header `version 1`, got {}",
                    quote(header.trim())
                ),
            ));
        }
    }
    const NAMES: [&str; 9] = [
        "bucket",
        "map",
        "width",
        "height",
        "startx",
        "starty",
        "goalx",
        "goaly",
        "optimal_length",
    ];
    let mut problems = Vec::new();
    for (n, line) in lines {
        let line = line.trim();
        let fields: Vec<&str> = if line.contains('\t') {
            line.split('\t').map(str::trim).collect()
        } else {
            line.split_whitespace().collect()
        };
        let [bucket, map_name, w, h, sx, sy, gx, gy, len] = fields.as_slice() else {
            return Err(perr(
                n,
                format!(
                    "expected 9 fields ({}), found {}",
                    NAMES.join(" "),
                    fields.len()
                ),
            ));
        };
        let int = |i: usize, tok: &str| {
            plain_usize(tok).ok_or_else(|| {
                perr(
                    n,
                    format!(
                        "field `{}` must be a non-negative integer, got {}",
                        NAMES.get(i).copied().unwrap_or("?"),
                        quote(tok)
                    ),
                )
            })
        };
        let bucket = u32::try_from(int(0, bucket)?)
            .map_err(|_| perr(n, format!("field `bucket` {} is too large", quote(bucket))))?;
        let (map_width, map_height) = (int(2, w)?, int(3, h)?);
        let start = (int(4, sx)?, int(5, sy)?);
        let goal = (int(6, gx)?, int(7, gy)?);
        let optimal_length = len
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite() && *x >= 0.0)
            .ok_or_else(|| {
                perr(
                    n,
                    format!(
                        "field `optimal_length` must be a finite number >= 0, got {}",
                        quote(len)
                    ),
                )
            })?;
        for (what, (x, y)) in [("start", start), ("goal", goal)] {
            if x >= map_width || y >= map_height {
                return Err(perr(
                    n,
                    format!(
                        "{what} ({x}, {y}) is outside the {map_width} x {map_height} map the line states"
                    ),
                ));
            }
        }
        problems.push(ScenProblem {
            bucket,
            map_name: (*map_name).to_string(),
            map_width,
            map_height,
            start,
            goal,
            optimal_length,
        });
    }
    Ok(problems)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flips_rows_and_converts_coordinates() {
        let text = "type octile\nheight 2\nwidth 3\nmap\n@..\n..T\n";
        let g = parse_movingai_str(text, "t.map", &GridFrame::default()).unwrap();
        // File row 0 (top) "@.." is grid row 1.
        assert_eq!(g.state(Cell::new(0, 1)), Some(CellState::Occupied));
        assert_eq!(g.state(Cell::new(2, 0)), Some(CellState::Occupied));
        assert_eq!(g.state(Cell::new(0, 0)), Some(CellState::Free));
        assert_eq!(movingai_cell(&g, 0, 0), Some(Cell::new(0, 1)));
        assert_eq!(movingai_cell(&g, 2, 1), Some(Cell::new(2, 0)));
        assert_eq!(movingai_cell(&g, 3, 0), None);
        assert_eq!(movingai_cell(&g, 0, 2), None);
    }
}
