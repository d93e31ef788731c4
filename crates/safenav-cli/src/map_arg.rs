//! Resolving `--map PATH | builtin:NAME` (a map file or a scenario) and start / goal arguments.

use std::path::Path;

use anyhow::{Context, Result, anyhow, bail};
use safenav::{Cell, Point2};
use safenav_io::{
    LoadedMap, MapLoadOptions, Scenario, load_builtin_scenario, load_map, load_scenario,
};

/// A map with the start, goal and robot parameters a scenario may carry.
pub struct MapInput {
    /// The map.
    pub map: LoadedMap,
    /// The scenario, when `--map` named one.
    pub scenario: Option<Scenario>,
    /// How the user named it.
    pub label: String,
}

/// Loads `--map`: `builtin:NAME`, a scenario `.toml`, or a map file.
pub fn load_map_input(spec: &str, resolution_m: Option<f64>) -> Result<MapInput> {
    if let Some(name) = spec.strip_prefix("builtin:") {
        let s = load_builtin_scenario(name)?;
        return Ok(MapInput {
            map: s.map.clone(),
            scenario: Some(s),
            label: spec.to_string(),
        });
    }
    let path = Path::new(spec);
    if path.extension().is_some_and(|e| e == "toml") {
        let s = load_scenario(path)?;
        return Ok(MapInput {
            map: s.map.clone(),
            scenario: Some(s),
            label: spec.to_string(),
        });
    }
    let options = MapLoadOptions {
        resolution_m,
        ..MapLoadOptions::default()
    };
    let map = load_map(path, &options)?;
    Ok(MapInput {
        map,
        scenario: None,
        label: spec.to_string(),
    })
}

/// Parses `X,Y` into two numbers, naming `flag` in errors.
pub fn parse_pair<T: std::str::FromStr>(flag: &str, text: &str) -> Result<(T, T)> {
    let (a, b) = text.split_once(',').ok_or_else(|| {
        anyhow!("{flag}: expected two comma-separated numbers like 1.5,2.0, got {text:?}")
    })?;
    let parse = |s: &str| {
        s.trim()
            .parse::<T>()
            .map_err(|_| anyhow!("{flag}: {s:?} is not a valid number"))
    };
    Ok((parse(a)?, parse(b)?))
}

/// Resolves a start or goal from `--NAME X,Y` (world metres) or `--NAME-cell C,R` (file
/// convention), falling back to `default` (the scenario's or the map's marker).
pub fn resolve_endpoint(
    name: &str,
    map: &LoadedMap,
    world: Option<&str>,
    cell: Option<&str>,
    default: Option<Cell>,
) -> Result<Cell> {
    match (world, cell) {
        (Some(_), Some(_)) => bail!("give either --{name} or --{name}-cell, not both"),
        (Some(w), None) => {
            let (x, y): (f64, f64) = parse_pair(&format!("--{name}"), w)?;
            if !(x.is_finite() && y.is_finite()) {
                bail!("--{name}: coordinates must be finite, got {w:?}");
            }
            map.grid
                .cell_from_world(Point2::new(x, y))
                .with_context(|| {
                    let b = map.grid.bounds();
                    format!(
                        "--{name} {x},{y} m is outside the map (x {}..{} m, y {}..{} m)",
                        b.min.x, b.max.x, b.min.y, b.max.y
                    )
                })
        }
        (None, Some(c)) => {
            let (col, row): (i64, i64) = parse_pair(&format!("--{name}-cell"), c)?;
            (col >= 0 && row >= 0)
                .then(|| map.cell_from_file_coords(col as usize, row as usize))
                .flatten()
                .with_context(|| {
                    format!(
                        "--{name}-cell {col},{row} is outside the {} x {} map",
                        map.grid.width(),
                        map.grid.height()
                    )
                })
        }
        (None, None) => default.ok_or_else(|| {
            anyhow!("no {name} given: use --{name} X,Y (metres) or --{name}-cell C,R")
        }),
    }
}

/// The file-convention (column, row) of a grid cell (row 0 = top of the file).
pub fn file_coords(map: &LoadedMap, cell: Cell) -> [usize; 2] {
    [cell.x, map.grid.height() - 1 - cell.y]
}
