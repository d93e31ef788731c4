//! The built-in scenarios, compiled in from `scenarios/` at the workspace root.

use std::path::PathBuf;

use safenav::Pose2;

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

/// The safe-driving scenarios (issue 10): fixed moving obstacles in corridors and doorways.
/// Each also exists reversed, as `NAME-reverse` (start and goal swapped).
const SAFETY_BUILTINS: &[Builtin] = &[
    builtin!("corridor-head-on"),
    builtin!("doorway-patrol"),
    builtin!("overtaking"),
    builtin!("two-crossers"),
];

/// The suffix of a safety scenario run the other way.
const REVERSE_SUFFIX: &str = "-reverse";

/// Names of the paper's built-in scenarios (the maps of its figures and tables), in a fixed
/// order. The safe-driving scenarios are apart ([`safety_scenario_names`]) so that the pinned
/// paper results and their tests keep their scope.
pub fn builtin_scenario_names() -> Vec<&'static str> {
    BUILTINS.iter().map(|b| b.name).collect()
}

/// Names of the safe-driving scenarios with fixed moving obstacles, each followed by its
/// `-reverse` variant.
pub fn safety_scenario_names() -> Vec<String> {
    SAFETY_BUILTINS
        .iter()
        .flat_map(|b| [b.name.to_string(), format!("{}{REVERSE_SUFFIX}", b.name)])
        .collect()
}

/// Every built-in name: the paper's, then the safe-driving ones (with their reverses).
pub fn all_builtin_scenario_names() -> Vec<String> {
    builtin_scenario_names()
        .into_iter()
        .map(str::to_string)
        .chain(safety_scenario_names())
        .collect()
}

/// Loads the built-in scenario `name` (without the `builtin:` prefix).
pub fn load_builtin_scenario(name: &str) -> Result<Scenario, ScenarioError> {
    if let Some(base) = name.strip_suffix(REVERSE_SUFFIX)
        && SAFETY_BUILTINS.iter().any(|b| b.name == base)
    {
        return load_embedded(base).map(|s| reversed(s, name));
    }
    load_embedded(name)
}

/// `s` with start and goal swapped, facing the old start (the way back).
fn reversed(mut s: Scenario, name: &str) -> Scenario {
    let old_start = s.start;
    let yaw = (old_start.y - s.goal.y).atan2(old_start.x - s.goal.x);
    s.start = Pose2::new(s.goal.x, s.goal.y, yaw);
    s.goal = old_start.position();
    std::mem::swap(&mut s.start_cell, &mut s.goal_cell);
    s.description = format!(
        "{} reversed (start and goal swapped). {}",
        s.name, s.description
    );
    s.name = name.to_string();
    s.source = PathBuf::from(format!("builtin:{name}"));
    s
}

fn load_embedded(name: &str) -> Result<Scenario, ScenarioError> {
    let source = PathBuf::from(format!("builtin:{name}"));
    let b = BUILTINS
        .iter()
        .chain(SAFETY_BUILTINS)
        .find(|b| b.name == name)
        .ok_or_else(|| ScenarioError::Field {
            path: source.clone(),
            field: "name".into(),
            reason: format!(
                "no built-in scenario {name:?} (built-ins: {})",
                all_builtin_scenario_names().join(", ")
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

/// Every built-in scenario (the paper's, then the safe-driving ones with their reverses),
/// loaded, by name.
pub fn builtin_scenarios() -> Vec<(String, Result<Scenario, ScenarioError>)> {
    all_builtin_scenario_names()
        .into_iter()
        .map(|n| {
            let s = load_builtin_scenario(&n);
            (n, s)
        })
        .collect()
}
