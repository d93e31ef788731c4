//! The built-in scenarios, compiled in from `scenarios/` at the workspace root.

use std::path::PathBuf;

use crate::ascii::parse_ascii_str;
use crate::error::MapError;
use crate::frame::GridFrame;
use crate::load::{LoadedMap, MapFormat};
use crate::scenario::{Scenario, ScenarioError, parse_scenario_str};

/// One built-in scenario: its name, TOML text, and the ASCII maps it may reference.
struct Builtin {
    name: &'static str,
    toml: &'static str,
    maps: &'static [(&'static str, &'static str)],
}

macro_rules! builtin {
    ($name:literal) => {
        Builtin {
            name: $name,
            toml: include_str!(concat!("../../../scenarios/", $name, ".toml")),
            maps: &[(
                concat!($name, ".txt"),
                include_str!(concat!("../../../scenarios/", $name, ".txt")),
            )],
        }
    };
}

const BUILTINS: &[Builtin] = &[
    builtin!("paper-20"),
    builtin!("paper-20-open"),
    builtin!("paper-30a"),
    builtin!("paper-30b"),
    builtin!("paper-30c"),
    builtin!("paper-40"),
];

/// Names of the built-in scenarios, in a fixed order.
pub fn builtin_scenario_names() -> Vec<&'static str> {
    BUILTINS.iter().map(|b| b.name).collect()
}

/// Loads the built-in scenario `name` (without the `builtin:` prefix).
pub fn load_builtin_scenario(name: &str) -> Result<Scenario, ScenarioError> {
    let source = PathBuf::from(format!("builtin:{name}"));
    let b = BUILTINS
        .iter()
        .find(|b| b.name == name)
        .ok_or_else(|| ScenarioError::Field {
            path: source.clone(),
            field: "name".into(),
            reason: format!(
                "no built-in scenario {name:?} (built-ins: {})",
                builtin_scenario_names().join(", ")
            ),
        })?;
    parse_scenario_str(b.toml, &source, |file, options| {
        let map_path = PathBuf::from(format!("builtin:{file}"));
        let text = b
            .maps
            .iter()
            .find(|(f, _)| *f == file)
            .map(|(_, t)| *t)
            .ok_or_else(|| MapError::UnsupportedFormat {
                path: map_path.clone(),
                reason: "built-in scenarios can only use their own embedded ASCII maps".into(),
            })?;
        let frame = GridFrame::new(
            options.resolution_m.unwrap_or(1.0),
            options.origin.unwrap_or_default(),
        );
        let ascii = parse_ascii_str(text, &map_path, &frame)?;
        Ok(LoadedMap {
            grid: ascii.grid,
            format: MapFormat::Ascii,
            start: ascii.start,
            goal: ascii.goal,
            source: map_path,
            ros: None,
        })
    })
}

/// The one-line description of each built-in scenario.
pub fn builtin_scenarios() -> Vec<(&'static str, Result<Scenario, ScenarioError>)> {
    BUILTINS
        .iter()
        .map(|b| (b.name, load_builtin_scenario(b.name)))
        .collect()
}
