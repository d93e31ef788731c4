//! `safenav demo`: traditional vs improved A* (both profiles) on the built-in paper-20, as in
//! the paper's Table 1 and Fig. 5; then the fusion vs A*-DWA with a moving obstacle (Table 3,
//! Fig. 10).

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use safenav::{GlobalPlanner, GridPlanner, GridPlannerParams, NavAlgorithm, Profile};
use safenav_io::{
    AnimationOptions, FigurePath, RenderOptions, RunFigure, RunOptions, RunTrack,
    load_builtin_scenario, render_run_gif, render_run_svg, run_scenario,
};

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
        outln!("{}", serde_json::to_string(&reports)?)?;
        return Ok(());
    }
    outln!("safenav demo: {} ({})", scenario.name, scenario.description)?;
    outln!()?;
    outln!("Table 1 (paper: traditional A* 3.91 m, DNO 0 m; improved A* 5.18 m, DNO 0.20 m)")?;
    out!("{}", table(&reports))?;
    outln!()?;
    outln!("figures: {} and {}", files[0].display(), files[1].display())?;
    outln!()?;
    table_three(&scenario, &args.out)
}

/// Table 3 / Fig. 10: the fusion and A*-DWA on paper-20 with a randomly placed moving obstacle
/// (seed 1, safenav profile): a comparison table, the fusion's GIF and both runs overlaid.
fn table_three(scenario: &safenav_io::Scenario, out: &std::path::Path) -> Result<()> {
    let mut runs = Vec::new();
    for algorithm in [NavAlgorithm::Fusion, NavAlgorithm::AstarDwa] {
        let options = RunOptions {
            algorithm,
            profile: Profile::Safenav,
            seed: 1,
            static_only: false,
        };
        let run = if algorithm == NavAlgorithm::Fusion {
            crate::record_args::record_to(scenario, &options, &out.join("run.mcap"))?
        } else {
            run_scenario(scenario, &options)?
        };
        runs.push((algorithm, run));
    }
    outln!(
        "Table 3 (paper: A*-DWA 5.26 m, DNO 0.02 m; fusion 4.95 m, DNO 0.07 m), one moving obstacle, seed 1"
    )?;
    outln!(
        "{:<20} {:>10} {:>11} {:>8} {:>13} {:>10} {:>13}",
        "algorithm",
        "outcome",
        "driven (m)",
        "DNO (m)",
        "moving (m)",
        "time (s)",
        "compute (ms)"
    )?;
    for (algorithm, run) in &runs {
        let r = &run.result;
        outln!(
            "{:<20} {:>10} {:>11.3} {:>8.3} {:>13} {:>10.1} {:>13.2}",
            format!("{} (safenav)", algorithm.name()),
            r.outcome.name(),
            r.path_length_m,
            r.min_static_clearance_m,
            r.min_dynamic_distance_m
                .map_or_else(|| "-".to_string(), |d| format!("{d:.3}")),
            r.travel_time_s,
            run.global_planning_ms + r.compute.total.as_secs_f64() * 1e3,
        )?;
    }
    let (_, fusion) = &runs[0];
    let mut figure = RunFigure::new(&scenario.map.grid, scenario.start, scenario.goal);
    figure.set_world(&fusion.prepared.world);
    figure.title = Some("paper-20: fusion vs A*-DWA, one moving obstacle".into());
    let mut path = FigurePath::new("fusion global path", fusion.waypoints.clone());
    path.key_nodes = fusion.waypoints.clone();
    path.dashed = true;
    figure.global_path = Some(path);
    for (algorithm, run) in &runs {
        figure
            .runs
            .push(RunTrack::new(algorithm.name(), &run.result));
    }
    let svg = out.join("run.svg");
    crate::output::write_output(&svg, render_run_svg(&figure, &RenderOptions::default()))?;
    let animation = AnimationOptions {
        robot_radius_m: scenario.robot_radius_m,
        ..AnimationOptions::default()
    };
    let gif = out.join("run.gif");
    crate::output::write_output(&gif, render_run_gif(&figure, 0, &animation)?)?;
    outln!()?;
    outln!(
        "figures: {} (both runs) and {} (the fusion)",
        svg.display(),
        gif.display()
    )?;
    outln!(
        "recording: {} (the fusion; open it in Foxglove with docs/foxglove-layout.json)",
        out.join("run.mcap").display()
    )?;
    Ok(())
}
