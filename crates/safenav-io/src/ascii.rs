//! Plain ASCII grids: one text line per row, the top line is the top row.
//!
//! `.` free, `#` occupied, `?` unknown, `S` the start and `G` the goal (both free cells, at most
//! one of each). Lines starting with `;` are comments, wherever they are. Blank lines before the
//! first row and after the last are ignored; `\r\n` line endings work. All rows must have the same
//! length.

use std::path::Path;

use safenav::{Cell, CellState, OccupancyGrid};

use crate::read::{FileKind, ReadLimits};
use crate::text::{numbered_lines, read_file, utf8};
use crate::{GridFrame, MapError};

/// An ASCII map: the grid (row 0 at the bottom) and its start / goal markers, if any.
#[derive(Debug, Clone, PartialEq)]
pub struct AsciiMap {
    /// The occupancy grid.
    pub grid: OccupancyGrid,
    /// The `S` cell, in grid coordinates (row 0 at the bottom).
    pub start: Option<Cell>,
    /// The `G` cell, in grid coordinates (row 0 at the bottom).
    pub goal: Option<Cell>,
}

impl AsciiMap {
    /// Writes the map back as text, markers included (see [`to_ascii`]).
    pub fn to_ascii(&self) -> String {
        write_ascii(&self.grid, self.start, self.goal)
    }
}

/// Loads an ASCII grid file in `frame` (resolution and origin are not part of the format).
pub fn load_ascii_map(path: impl AsRef<Path>, frame: &GridFrame) -> Result<AsciiMap, MapError> {
    load_ascii_map_with_limits(path.as_ref(), frame, &ReadLimits::default())
}

/// [`load_ascii_map`] with the size caps `limits`.
pub(crate) fn load_ascii_map_with_limits(
    path: &Path,
    frame: &GridFrame,
    limits: &ReadLimits,
) -> Result<AsciiMap, MapError> {
    let bytes = read_file(path, FileKind::Text, limits)?;
    let text = utf8(&bytes, path)?;
    parse_ascii_str(text, path, frame)
}

/// [`load_ascii_map`] on text in memory; `name` is the path used in error messages.
pub fn parse_ascii_str(
    text: &str,
    name: impl AsRef<Path>,
    frame: &GridFrame,
) -> Result<AsciiMap, MapError> {
    let path = name.as_ref();
    let perr = |line: usize, reason: String| MapError::Parse {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let mut rows: Vec<(usize, &str)> = numbered_lines(text)
        .filter(|(_, l)| !l.starts_with(';'))
        .skip_while(|(_, l)| l.trim().is_empty())
        .collect();
    while rows.last().is_some_and(|(_, l)| l.trim().is_empty()) {
        rows.pop();
    }
    let Some(&(first_line, first)) = rows.first() else {
        return Err(MapError::Empty {
            path: path.to_path_buf(),
            expected: "rows of . # ? S G".into(),
        });
    };
    let width = first.chars().count();
    let height = rows.len();
    OccupancyGrid::check_shape(width, height, frame.resolution_m, frame.origin).map_err(
        |source| MapError::Grid {
            path: path.to_path_buf(),
            source,
        },
    )?;
    let mut top_down = Vec::with_capacity(width * height);
    let mut start: Option<(usize, usize, usize)> = None; // (line, column, row index from top)
    let mut goal: Option<(usize, usize, usize)> = None;
    for (row, &(n, line)) in rows.iter().enumerate() {
        let len = line.chars().count();
        if len != width {
            return Err(perr(
                n,
                format!(
                    "row has {len} cells, expected {width} (the length of the first row, line {first_line})"
                ),
            ));
        }
        for (col, ch) in line.chars().enumerate() {
            let state = match ch {
                '.' => CellState::Free,
                '#' => CellState::Occupied,
                '?' => CellState::Unknown,
                'S' | 'G' => {
                    let (slot, what) = if ch == 'S' {
                        (&mut start, "start")
                    } else {
                        (&mut goal, "goal")
                    };
                    if let Some((l, c, _)) = *slot {
                        return Err(perr(
                            n,
                            format!(
                                "column {}: second {what} marker '{ch}' (the first is at line {l}, column {c})",
                                col + 1
                            ),
                        ));
                    }
                    *slot = Some((n, col + 1, row));
                    CellState::Free
                }
                other => {
                    return Err(perr(
                        n,
                        format!(
                            "column {}: invalid character {other:?} (expected . # ? S G)",
                            col + 1
                        ),
                    ));
                }
            };
            top_down.push(state);
        }
    }
    let to_cell = |m: Option<(usize, usize, usize)>| {
        m.map(|(_, col, row)| Cell::new(col - 1, height - 1 - row))
    };
    let cells: Vec<CellState> = top_down
        .chunks_exact(width)
        .rev()
        .flatten()
        .copied()
        .collect();
    let grid = OccupancyGrid::from_cells(width, height, frame.resolution_m, frame.origin, cells)
        .map_err(|source| MapError::Grid {
            path: path.to_path_buf(),
            source,
        })?;
    Ok(AsciiMap {
        grid,
        start: to_cell(start),
        goal: to_cell(goal),
    })
}

/// Writes a grid as ASCII (`.` free, `#` occupied, `?` unknown), top row first, each line ending
/// in `\n`. [`parse_ascii_str`] reads it back to the same cells.
pub fn to_ascii(grid: &OccupancyGrid) -> String {
    write_ascii(grid, None, None)
}

fn write_ascii(grid: &OccupancyGrid, start: Option<Cell>, goal: Option<Cell>) -> String {
    let w = grid.width().max(1);
    let mut out = String::with_capacity((grid.width() + 1) * grid.height());
    for (row_from_bottom, row) in grid.cells().chunks(w).enumerate().rev() {
        for (x, state) in row.iter().enumerate() {
            let here = Some(Cell::new(x, row_from_bottom));
            out.push(if here == start {
                'S'
            } else if here == goal {
                'G'
            } else {
                match state {
                    CellState::Free => '.',
                    CellState::Occupied => '#',
                    CellState::Unknown => '?',
                }
            });
        }
        out.push('\n');
    }
    out
}
