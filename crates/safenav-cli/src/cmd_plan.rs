//! `safenav plan`: one global plan on a map or scenario.

use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::Args;
use safenav::{AntColony, ClearanceMap, GlobalPlanner, GridPlanner, Plan, Rrt};
use safenav_io::num;

use crate::figures::{DrawnPath, write_plan_figure};
use crate::map_arg::{load_map_input, resolve_endpoint};
use crate::planner_args::{PlannerArgs, PlannerKind};
use crate::report::{PlanReport, PlannerFacts, table};

#[derive(Debug, Args)]
#[command(
    allow_negative_numbers = true,
    after_help = "Examples:\n  \
    safenav plan --map builtin:paper-20 --planner improved-astar\n  \
    safenav plan --map ../shared/data/ros/turtlebot3_world.yaml --start -1.5,-0.5 --goal 1.8,0.5 --json\n  \
    safenav plan --map arena.map --resolution 1 --start-cell 3,4 --goal-cell 40,40 --planner astar\n  \
    safenav plan --map builtin:paper-30a --planner rrt --seed 3 --json\n  \
    safenav plan --map builtin:paper-30b --planner ant-colony --ants 20 --iterations 50 --seed 1"
)]
pub struct PlanArgs {
    /// The map: a map file (.yaml ROS, .map Moving AI, .png, .pgm, .txt ASCII), a scenario
    /// .toml, or builtin:NAME (see `safenav scenarios`).
    #[arg(long)]
    pub map: String,
    /// Start in world metres, X,Y.
    #[arg(long, value_name = "X,Y", allow_hyphen_values = true)]
    pub start: Option<String>,
    /// Goal in world metres, X,Y.
    #[arg(long, value_name = "X,Y", allow_hyphen_values = true)]
    pub goal: Option<String>,
    /// Start cell C,R in the map file's own convention (row 0 = top line / top pixel row).
    #[arg(long, value_name = "C,R", allow_hyphen_values = true)]
    pub start_cell: Option<String>,
    /// Goal cell C,R in the map file's own convention.
    #[arg(long, value_name = "C,R", allow_hyphen_values = true)]
    pub goal_cell: Option<String>,
    /// Cell size in metres for formats without their own (ASCII, Moving AI, PNG, PGM) [default: 1].
    /// An error with a scenario or a ROS map YAML, which set their own.
    #[arg(long, value_name = "M")]
    pub resolution: Option<f64>,
    #[command(flatten)]
    pub planner: PlannerArgs,
    /// Write plan.svg and plan.png into this directory.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &PlanArgs) -> Result<()> {
    if let Some(r) = args.resolution
        && !(r.is_finite() && r > 0.0)
    {
        bail!("--resolution must be a finite number > 0, got {}", num(r));
    }
    let input = load_map_input(&args.map, args.resolution)?;
    let map = &input.map;
    let scenario = input.scenario.as_ref();
    let start = resolve_endpoint(
        "start",
        map,
        args.start.as_deref(),
        args.start_cell.as_deref(),
        scenario.map(|s| s.start_cell).or(map.start),
    )?;
    let goal = resolve_endpoint(
        "goal",
        map,
        args.goal.as_deref(),
        args.goal_cell.as_deref(),
        scenario.map(|s| s.goal_cell).or(map.goal),
    )?;
    let kind = args.planner.kind(PlannerKind::ImprovedAstar);
    let default_l = scenario.map_or(0.2, |s| s.safety_distance_m);
    let default_radius = scenario.map_or(0.05, |s| s.robot_radius_m);
    let name = kind.name();
    let profile = args.planner.profile();
    let report_of = |facts: PlannerFacts<'_>, plan: &Plan| {
        PlanReport::from_facts(facts, name, profile, map, &input.label, start, goal, plan)
    };
    let (plan, report) = match kind {
        PlannerKind::Astar | PlannerKind::ImprovedAstar => {
            let params = args.planner.params(kind, default_l, default_radius)?;
            let mut planner = GridPlanner::new(name, &map.grid, params)?;
            let plan = planner.plan(start, goal)?;
            let report = report_of(PlannerFacts::of_grid_planner(&planner), &plan);
            (plan, report)
        }
        PlannerKind::Rrt | PlannerKind::AntColony => {
            let radius = args.planner.robot_radius.unwrap_or(default_radius);
            let clearance = ClearanceMap::new(&map.grid);
            let plan = if kind == PlannerKind::Rrt {
                let params = args.planner.rrt_params();
                Rrt::with_clearance(&map.grid, clearance.clone(), params, radius)?
                    .plan(start, goal)?
            } else {
                let params = args.planner.ant_colony_params();
                AntColony::with_clearance(&map.grid, clearance.clone(), params, radius)?
                    .plan(start, goal)?
            };
            let facts = PlannerFacts {
                clearance: &clearance,
                safety: None,
                safety_distance_m: args.planner.safety_distance.unwrap_or(default_l),
                robot_radius_m: radius,
            };
            let report = report_of(facts, &plan);
            (plan, report)
        }
    };
    if let Some(dir) = &args.out {
        let key_nodes = if matches!(kind, PlannerKind::ImprovedAstar | PlannerKind::AntColony) {
            plan.waypoints.clone()
        } else {
            Vec::new()
        };
        let files = write_plan_figure(
            dir,
            "plan",
            &map.grid,
            &format!("{name} ({profile}) on {}", input.label),
            map.grid.world_from_cell(start),
            map.grid.world_from_cell(goal),
            &[DrawnPath {
                label: format!("{name} ({profile})"),
                points: plan.waypoints.clone(),
                key_nodes,
            }],
        )?;
        if !args.json {
            outln!("wrote {} and {}", files[0].display(), files[1].display())?;
        }
    }
    if args.json {
        outln!("{}", serde_json::to_string(&report)?)?;
    } else {
        out!("{}", table(std::slice::from_ref(&report)))?;
    }
    Ok(())
}
