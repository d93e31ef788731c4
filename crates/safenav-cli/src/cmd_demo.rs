//! `safenav demo`: traditional vs improved A* (both profiles) on the built-in paper-20, as in
//! the paper's Table 1 and Fig. 5.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use safenav::{GlobalPlanner, GridPlanner, GridPlannerParams, Profile};
use safenav_io::load_builtin_scenario;

use crate::figures::{DrawnPath, write_plan_figure};
use crate::report::{PlanReport, table};

#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Where to write the figures.
    #[arg(long, value_name = "DIR", default_value = "out/demo")]
    pub out: PathBuf,
    /// Print one JSON array of the plan reports instead of the table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &DemoArgs) -> Result<()> {
    let scenario = load_builtin_scenario("paper-20")?;
    let grid = &scenario.map.grid;
    let variants: [(&str, Profile, GridPlannerParams); 4] = [
        (
            "traditional A*",
            Profile::Paper,
            GridPlannerParams::traditional(Profile::Paper),
        ),
        (
            "traditional A*",
            Profile::Safenav,
            GridPlannerParams::traditional(Profile::Safenav),
        ),
        (
            "improved A*",
            Profile::Paper,
            GridPlannerParams::improved(Profile::Paper),
        ),
        (
            "improved A*",
            Profile::Safenav,
            GridPlannerParams::improved(Profile::Safenav),
        ),
    ];
    let mut reports = Vec::new();
    let mut drawn = Vec::new();
    for (label, profile, mut params) in variants {
        params.safety_distance_m = scenario.safety_distance_m;
        params.robot_radius_m = scenario.robot_radius_m;
        let mut planner = GridPlanner::new(label, grid, params)?;
        let plan = planner.plan(scenario.start_cell, scenario.goal_cell)?;
        reports.push(PlanReport::new(
            &planner,
            label,
            profile,
            &scenario.map,
            "builtin:paper-20",
            scenario.start_cell,
            scenario.goal_cell,
            &plan,
        ));
        // The traditional path is the same in both profiles (both heuristics are exact); draw it once.
        if label.starts_with("improved") || profile == Profile::Paper {
            drawn.push(DrawnPath {
                label: if label.starts_with("improved") {
                    format!("{label} ({profile})")
                } else {
                    label.to_string()
                },
                key_nodes: if label.starts_with("improved") {
                    plan.waypoints.clone()
                } else {
                    Vec::new()
                },
                points: plan.waypoints,
            });
        }
    }
    let files = write_plan_figure(
        &args.out,
        "plan",
        grid,
        "paper-20: traditional vs improved A*",
        scenario.start.position(),
        scenario.goal,
        &drawn,
    )?;
    if args.json {
        println!("{}", serde_json::to_string(&reports)?);
        return Ok(());
    }
    println!("safenav demo: {} ({})", scenario.name, scenario.description);
    println!();
    println!("Table 1 (paper: traditional A* 3.91 m, DNO 0 m; improved A* 5.18 m, DNO 0.20 m)");
    print!("{}", table(&reports));
    println!();
    println!("figures: {} and {}", files[0].display(), files[1].display());
    Ok(())
}
