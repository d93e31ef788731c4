//! Resolving `--map PATH | builtin:NAME` (a map file or a scenario) and start / goal arguments.

use std::path::Path;

use anyhow::{Context, Result, anyhow, bail};
use safenav::{Cell, Point2};
use safenav_io::{
    LoadedMap, MapFormat, MapLoadOptions, Scenario, load_builtin_scenario, load_map,
    load_scenario_with_limits, num,
};

use crate::input::read_limits;

/// A map with the start, goal and robot parameters a scenario may carry.
pub struct MapInput {
    /// The map.
    pub map: LoadedMap,
    /// The scenario, when `--map` named one.
    pub scenario: Option<Scenario>,
    /// How the user named it.
    pub label: String,
}

/// Loads `--map`: `builtin:NAME`, a scenario `.toml`, or a map file. `--resolution` is for the
/// map formats without a resolution of their own: given with a scenario (whose `[map]` section
/// or map file sets the frame) or a ROS map YAML, it is an error rather than silently ignored or
/// silently overriding the file.
pub fn load_map_input(spec: &str, resolution_m: Option<f64>) -> Result<MapInput> {
    let refuse_resolution = |what: &str| -> Result<()> {
        match resolution_m {
            Some(r) => bail!(
                "--resolution {} cannot be used with {spec}: {what}; remove --resolution",
                num(r)
            ),
            None => Ok(()),
        }
    };
    if let Some(name) = spec.strip_prefix("builtin:") {
        let s = load_builtin_scenario(name)?;
        refuse_resolution("a scenario sets its map's resolution itself")?;
        return Ok(MapInput {
            map: s.map.clone(),
            scenario: Some(s),
            label: spec.to_string(),
        });
    }
    let path = Path::new(spec);
    if path.extension().is_some_and(|e| e == "toml") {
        refuse_resolution(
            "a scenario sets its map's resolution itself (`[map] resolution_m`, or the map file's own)",
        )?;
        let s = load_scenario_with_limits(path, &read_limits())?;
        return Ok(MapInput {
            map: s.map.clone(),
            scenario: Some(s),
            label: spec.to_string(),
        });
    }
    if MapFormat::from_path(path) == Some(MapFormat::Ros) {
        refuse_resolution("a ROS map YAML has its own `resolution`")?;
    }
    let options = MapLoadOptions {
        resolution_m,
        read_limits: read_limits(),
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
                let what = if x.is_nan() || y.is_nan() {
                    "not a number"
                } else {
                    "not finite"
                };
                bail!("--{name}: {w:?} is {what}");
            }
            map.grid
                .cell_from_world(Point2::new(x, y))
                .with_context(|| {
                    let b = map.grid.bounds();
                    format!(
                        "--{name} {},{} m is outside the map (x {}..{} m, y {}..{} m)",
                        num(x),
                        num(y),
                        num(b.min.x),
                        num(b.max.x),
                        num(b.min.y),
                        num(b.max.y)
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
