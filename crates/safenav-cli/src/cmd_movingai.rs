//! `safenav movingai`: solve a Moving AI benchmark and compare with its optimal lengths.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::Args;
use safenav::{GlobalPlanner, GridPlanner, SearchStatus};
use safenav_io::{
    GridFrame, ScenProblem, load_movingai_map_with_limits, load_movingai_scen_with_limits,
};
use serde::Serialize;

use crate::planner_args::{PlannerArgs, PlannerKind};

#[derive(Debug, Args)]
#[command(
    allow_negative_numbers = true,
    after_help = "Example:\n  \
    safenav movingai --map ../shared/data/movingai/dao/arena.map \
    --scen ../shared/data/movingai/dao/arena.map.scen --planner astar --json"
)]
pub struct MovingaiArgs {
    /// The Moving AI .map file.
    #[arg(long)]
    pub map: PathBuf,
    /// The Moving AI .scen file.
    #[arg(long)]
    pub scen: PathBuf,
    /// Solve only the first N problems.
    #[arg(long, value_name = "N")]
    pub limit: Option<usize>,
    /// Relative tolerance when comparing with the optimal length (the GPPC files print 5-6
    /// significant digits).
    #[arg(long, default_value_t = 1e-5)]
    pub tolerance: f64,
    #[command(flatten)]
    pub planner: PlannerArgs,
    /// Print one JSON object instead of the summary.
    #[arg(long)]
    pub json: bool,
}

/// The summary `movingai --json` prints.
#[derive(Debug, Serialize)]
pub struct MovingaiReport {
    pub map: String,
    pub planner: String,
    pub problems: usize,
    pub solved: usize,
    pub mismatches: usize,
    pub max_abs_error: f64,
    pub mean_search_us: f64,
    pub mean_expansions: f64,
    /// The first few mismatches, described.
    pub first_mismatches: Vec<String>,
}

pub fn run(args: &MovingaiArgs) -> Result<()> {
    if !(args.tolerance.is_finite() && args.tolerance >= 0.0) {
        bail!(
            "--tolerance must be a finite number >= 0, got {}",
            safenav_io::num(args.tolerance)
        );
    }
    let limits = crate::input::read_limits();
    let grid = load_movingai_map_with_limits(&args.map, &GridFrame::default(), &limits)?;
    let mut problems = load_movingai_scen_with_limits(&args.scen, &limits)?;
    if let Some(n) = args.limit {
        problems.truncate(n);
    }
    // Lengths are in cells, so plan on 1 m cells with a point robot (the benchmark's model).
    let kind = args.planner.kind(PlannerKind::Astar);
    let params = args.planner.params(kind, 1.0, 0.0)?;
    let name = kind.name();
    let mut planner = GridPlanner::new(name, &grid, params)?;
    let mut report = MovingaiReport {
        map: args.map.display().to_string(),
        planner: name.to_string(),
        problems: problems.len(),
        solved: 0,
        mismatches: 0,
        max_abs_error: 0.0,
        mean_search_us: 0.0,
        mean_expansions: 0.0,
        first_mismatches: Vec::new(),
    };
    let mut total_us = 0.0;
    let mut total_expansions = 0usize;
    for (line, p) in problems.iter().enumerate() {
        let (s, g) = cells(&grid, p).with_context(|| {
            format!(
                "{}: problem {} has a start or goal outside the map",
                args.scen.display(),
                line + 1
            )
        })?;
        let plan = planner
            .plan(s, g)
            .with_context(|| format!("{}: problem {}", args.scen.display(), line + 1))?;
        total_us += plan.search_time.as_secs_f64() * 1e6;
        total_expansions += plan.expansions;
        let expect_path = p.optimal_length > 0.0 || p.start == p.goal;
        let mismatch = match plan.status {
            SearchStatus::Found => {
                report.solved += 1;
                // The map is searched at 1 m per cell, so the length is in cells.
                let len = safenav::path_length_m(&plan.waypoints);
                let err = (len - p.optimal_length).abs();
                if expect_path {
                    report.max_abs_error = report.max_abs_error.max(err);
                }
                if !expect_path {
                    Some(format!("found a path of {len:.6} where the scen says none"))
                } else if err > args.tolerance * p.optimal_length.max(1.0) {
                    Some(format!(
                        "length {len:.6} vs optimal {:.6}",
                        p.optimal_length
                    ))
                } else {
                    None
                }
            }
            SearchStatus::NoPath if !expect_path => None,
            other => Some(format!(
                "{other:?} where the optimal length is {}",
                p.optimal_length
            )),
        };
        if let Some(m) = mismatch {
            report.mismatches += 1;
            if report.first_mismatches.len() < 5 {
                report.first_mismatches.push(format!(
                    "problem {} ({},{} -> {},{}): {m}",
                    line + 1,
                    p.start.0,
                    p.start.1,
                    p.goal.0,
                    p.goal.1
                ));
            }
        }
    }
    let n = problems.len().max(1) as f64;
    report.mean_search_us = total_us / n;
    report.mean_expansions = total_expansions as f64 / n;
    if args.json {
        outln!("{}", serde_json::to_string(&report)?)?;
    } else {
        outln!("map            {}", report.map)?;
        outln!(
            "planner        {} ({})",
            report.planner,
            args.planner.profile()
        )?;
        outln!("problems       {}", report.problems)?;
        outln!("solved         {}", report.solved)?;
        outln!("mismatches     {}", report.mismatches)?;
        outln!("max abs error  {:.3e}", report.max_abs_error)?;
        outln!("mean search    {:.1} us", report.mean_search_us)?;
        outln!("mean expanded  {:.1}", report.mean_expansions)?;
        for m in &report.first_mismatches {
            outln!("  mismatch: {m}")?;
        }
    }
    Ok(())
}

fn cells(grid: &safenav::OccupancyGrid, p: &ScenProblem) -> Option<(safenav::Cell, safenav::Cell)> {
    Some((p.start_cell(grid)?, p.goal_cell(grid)?))
}
