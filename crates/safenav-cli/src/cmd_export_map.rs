//! `safenav export-map`: a map or built-in scenario as a ROS map_server map (YAML + PGM), and
//! for a scenario its task (start, goal, robot radius, safety distance) as JSON, for ROS tools
//! and the fake robot (`scripts/ros/fake_robot.py`).

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use safenav_io::write_ros_map;

use crate::map_arg::load_map_input;

#[derive(Debug, Args)]
pub struct ExportMapArgs {
    /// The map: `builtin:NAME`, a scenario `.toml`, or a map file.
    #[arg(long)]
    pub map: String,
    /// Output folder (created); files are named after the map.
    #[arg(long)]
    pub out: PathBuf,
    /// Cell size (m) for formats that carry none.
    #[arg(long)]
    pub resolution: Option<f64>,
}

pub fn run(args: &ExportMapArgs) -> Result<()> {
    let input = load_map_input(&args.map, args.resolution)?;
    let stem = match &input.scenario {
        Some(s) => s.name.clone(),
        None => input
            .map
            .source
            .file_stem()
            .map_or("map".into(), |s| s.to_string_lossy().into_owned()),
    };
    let yaml = write_ros_map(&input.map.grid, &args.out, &stem)
        .with_context(|| format!("export-map: writing {}", args.out.display()))?;
    outln!("{}", yaml.display())?;
    if let Some(s) = &input.scenario {
        let task = serde_json::json!({
            "name": s.name,
            "map_yaml": format!("{stem}.yaml"),
            "start": [s.start.x, s.start.y, s.start.yaw],
            "goal": [s.goal.x, s.goal.y],
            "robot_radius_m": s.robot_radius_m,
            "safety_distance_m": s.safety_distance_m,
        });
        let path = args.out.join(format!("{stem}-task.json"));
        std::fs::write(&path, format!("{task:#}\n"))
            .with_context(|| format!("export-map: writing {}", path.display()))?;
        outln!("{}", path.display())?;
    }
    Ok(())
}
