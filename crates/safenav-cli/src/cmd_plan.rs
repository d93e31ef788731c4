//! `safenav plan`: one global plan on a map or scenario.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Result, bail};
use clap::Args;
use safenav::{AntColony, ClearanceMap, GlobalPlanner, GridPlanner, JumpPointSearch, Plan, Rrt};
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
    safenav plan --map ../shared/data/ros/warehouse.yaml --start-cell 100,100 --goal-cell 900,1500 --planner jps --json\n  \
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
    /// Skip the exact clearance metrics of the path (DNO): then a planner that needs no
    /// clearance (astar without --radius-limit, jps) never computes the distance transform.
    #[arg(long)]
    pub no_metrics: bool,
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
    let metrics = !args.no_metrics;
    // Setup = map -> planner ready (everything before the query), timed apart from the search.
    let t_setup = Instant::now();
    let (plan, mut report, setup) = match kind {
        PlannerKind::Astar | PlannerKind::ImprovedAstar => {
            let params = args.planner.params(kind, default_l, default_radius)?;
            let mut planner = GridPlanner::new(name, &map.grid, params)?;
            let setup = t_setup.elapsed();
            let plan = planner.plan(start, goal)?;
            let mut facts = PlannerFacts::of_grid_planner(&planner);
            if !metrics {
                facts.clearance = None;
            }
            let report = report_of(facts, &plan);
            (plan, report, setup)
        }
        PlannerKind::Jps => {
            let budget = args.planner.jps_budget()?;
            let mut planner = JumpPointSearch::new(name, &map.grid).with_budget(budget)?;
            let setup = t_setup.elapsed();
            let plan = planner.plan(start, goal)?;
            let clearance = metrics.then(|| ClearanceMap::new(&map.grid));
            let facts = PlannerFacts {
                clearance: clearance.as_ref(),
                safety: None,
                safety_distance_m: args.planner.safety_distance.unwrap_or(default_l),
                robot_radius_m: args.planner.robot_radius.unwrap_or(default_radius),
            };
            let report = report_of(facts, &plan);
            (plan, report, setup)
        }
        PlannerKind::Rrt | PlannerKind::AntColony => {
            let radius = args.planner.robot_radius.unwrap_or(default_radius);
            let clearance = ClearanceMap::new(&map.grid);
            let (plan, setup) = if kind == PlannerKind::Rrt {
                let params = args.planner.rrt_params();
                let mut p = Rrt::with_clearance(&map.grid, clearance.clone(), params, radius)?;
                let setup = t_setup.elapsed();
                (p.plan(start, goal)?, setup)
            } else {
                let params = args.planner.ant_colony_params();
                let mut p =
                    AntColony::with_clearance(&map.grid, clearance.clone(), params, radius)?;
                let setup = t_setup.elapsed();
                (p.plan(start, goal)?, setup)
            };
            let facts = PlannerFacts {
                clearance: metrics.then_some(&clearance),
                safety: None,
                safety_distance_m: args.planner.safety_distance.unwrap_or(default_l),
                robot_radius_m: radius,
            };
            let report = report_of(facts, &plan);
            (plan, report, setup)
        }
    };
    report.setup_ms = Some(setup.as_secs_f64() * 1e3);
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
