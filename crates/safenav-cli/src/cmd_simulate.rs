//! `safenav simulate`: one simulated run of a navigator on a scenario.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::{Args, ValueEnum};
use safenav::{GlobalChoice, NavAlgorithm, Recovery, SimOutcome};
use safenav_io::{
    AnimationOptions, FigurePath, RenderOptions, RunFigure, RunOptions, RunOutput, RunTrack,
    Scenario, TimeLimit, apply_time_limit, load_builtin_scenario, load_scenario_with_limits,
    remaining_along_route_m, render_run_gif, render_run_png, render_run_svg,
};
use serde::Serialize;

use crate::output::{create_out_dir, write_output};
use crate::planner_args::ProfileArg;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum AlgorithmArg {
    /// Improved A* + improved DWA with the global path term (the paper's method).
    Fusion,
    /// Traditional A* + traditional DWA (ref [15]).
    AstarDwa,
    /// Traditional DWA straight at the goal.
    Dwa,
    /// Adaptive-weight DWA straight at the goal.
    ImprovedDwa,
    /// Ant colony global path + artificial potential field (ref [20]); --seed also seeds the
    /// ant colony.
    AcApf,
}

impl From<AlgorithmArg> for NavAlgorithm {
    fn from(a: AlgorithmArg) -> Self {
        match a {
            AlgorithmArg::Fusion => NavAlgorithm::Fusion,
            AlgorithmArg::AstarDwa => NavAlgorithm::AstarDwa,
            AlgorithmArg::Dwa => NavAlgorithm::Dwa,
            AlgorithmArg::ImprovedDwa => NavAlgorithm::ImprovedDwa,
            AlgorithmArg::AcApf => NavAlgorithm::AcApf,
        }
    }
}

#[derive(Debug, Args)]
#[command(
    allow_negative_numbers = true,
    after_help = "Example:\n  safenav simulate --scenario builtin:paper-20 --algorithm fusion --seed 3 --json"
)]
pub struct SimulateArgs {
    /// A scenario .toml, or builtin:NAME (see `safenav scenarios`).
    #[arg(long)]
    pub scenario: String,
    /// The navigation algorithm.
    #[arg(long, value_enum, default_value = "fusion")]
    pub algorithm: AlgorithmArg,
    /// Which reading of the paper.
    #[arg(long, value_enum, default_value = "safenav")]
    pub profile: ProfileArg,
    /// Seed of the random moving obstacles (and of the ant colony for ac-apf).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Leave out every moving obstacle.
    #[arg(long)]
    pub static_only: bool,
    /// Write run.gif (animation), run.svg and run.png (final state) and trace.csv (one row per
    /// step) into this directory.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print one JSON object instead of the summary.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub record: crate::record_args::RecordArgs,
}

/// What `simulate --json` prints.
#[derive(Debug, Serialize)]
pub struct SimReport {
    pub scenario: String,
    pub algorithm: &'static str,
    pub profile: safenav::Profile,
    pub seed: u64,
    pub outcome: &'static str,
    pub outcome_time_s: f64,
    pub collision_with: Option<String>,
    pub path_length_m: f64,
    pub dno_m: f64,
    /// DNO of the global path the run followed (its last plan), and that minus the radius: the
    /// gap the plan leaves between the footprint and the walls (null without a global path).
    pub planned_dno_m: Option<f64>,
    pub planned_wall_gap_m: Option<f64>,
    pub min_dynamic_distance_m: Option<f64>,
    /// Smallest gap between the robot's disc and a static obstacle over the continuous run (m):
    /// `dno_m` minus the radius, 0 at contact.
    pub min_wall_gap_m: f64,
    /// Likewise for the moving obstacles (m); null without them.
    pub min_dynamic_gap_m: Option<f64>,
    /// `moving_into` or `hit_at_rest` for a collision, else null.
    pub collision_kind: Option<&'static str>,
    /// The collision's details (kind, what, time, the robot's and the obstacle's speeds and
    /// approach speeds at contact), else null.
    pub collision: Option<safenav::CollisionReport>,
    /// The safety margin near misses are counted against (m): the robot's clearance_margin_m.
    pub clearance_margin_m: f64,
    /// Control cycles that started with the footprint closer than the margin to an obstacle
    /// (either kind), to a static one, and to a moving one.
    pub near_misses: usize,
    pub near_misses_static: usize,
    pub near_misses_dynamic: usize,
    pub travel_time_s: f64,
    pub global_planning_ms: f64,
    pub local_planning_ms_total: f64,
    pub cycle_ms_p50: f64,
    pub cycle_ms_p99: f64,
    pub cycle_ms_max: f64,
    /// The cycles' thread CPU time (ms): the compute without the time the thread waited for a
    /// core; null where the platform has no per-thread CPU clock.
    pub cycle_cpu_ms_p50: Option<f64>,
    pub cycle_cpu_ms_p99: Option<f64>,
    pub cycle_cpu_ms_max: Option<f64>,
    pub control_cycles: usize,
    pub replans: usize,
    /// Of those, the replans run between cycles (after a cycle's command,
    /// `NavigatorParams::replan_between_cycles`), and the largest one's thread CPU time (ms;
    /// null for none): outside the cycle times above.
    pub replans_between_cycles: usize,
    pub between_cycles_cpu_ms_max: Option<f64>,
    /// How many times each recovery behaviour ran (rotate, back_up, replan), and whether the
    /// run ended because the navigator gave up after all of them (a `stuck` outcome with
    /// `gave_up` false is the simulator's own no-motion rule).
    pub recoveries: safenav::RecoveryCounts,
    pub gave_up: bool,
    pub moving_obstacles: usize,
    pub invariant_violations: usize,
    /// The time limit (s) and where it came from (the scenario, or derived from the route).
    pub time_limit: TimeLimit,
    /// The simulator's stuck window (s) and sensor range (m) of this run.
    pub stuck_after_s: f64,
    pub sensor_range_m: f64,
    /// Distance the robot needs to stop from v_max (m): an unmapped obstacle first seen nearer
    /// than this may be unavoidable, so a sensor range below it is flagged in the summary.
    pub braking_distance_m: f64,
    /// Straight-line distance from where the robot ended to the goal (m).
    pub distance_to_goal_m: f64,
    /// What was still to drive along the global path from where the robot ended (m).
    pub remaining_route_m: f64,
    /// The navigator's notes with their times (replans, detours, recoveries, failed plans).
    pub notes: Vec<safenav::ControlNote>,
}

fn ms(d: std::time::Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

pub fn run(args: &SimulateArgs) -> Result<()> {
    let mut scenario = match args.scenario.strip_prefix("builtin:") {
        Some(name) => load_builtin_scenario(name)?,
        None => load_scenario_with_limits(&args.scenario, &crate::input::read_limits())?,
    };
    let options = RunOptions {
        algorithm: args.algorithm.into(),
        profile: args.profile.into(),
        seed: args.seed,
        static_only: args.static_only,
    };
    // A long route on a big map must not be cut off by a fixed default time limit.
    let time_limit = apply_time_limit(&mut scenario, options.profile);
    let (out, live) = crate::record_args::run(&scenario, &options, &args.record)?;
    let r = &out.result;
    let end = r
        .trace
        .last()
        .map_or(scenario.start.position(), |row| row.pose.position());
    let route: Vec<_> = if out.waypoints.len() >= 2 {
        out.waypoints.clone()
    } else {
        vec![scenario.start.position(), scenario.goal]
    };
    let planned_dno_m = (out.waypoints.len() >= 2).then(|| {
        let clearance = safenav::ClearanceMap::new(&scenario.map.grid);
        safenav::PathMetrics::of_polyline(&out.waypoints, &clearance).dno_m
    });
    let report = SimReport {
        scenario: args.scenario.clone(),
        algorithm: options.algorithm.name(),
        profile: options.profile,
        seed: args.seed,
        outcome: r.outcome.name(),
        outcome_time_s: r.outcome.t_s(),
        collision_with: match &r.outcome {
            SimOutcome::Collision { with, .. } => Some(format!("{with:?}")),
            _ => None,
        },
        path_length_m: r.path_length_m,
        dno_m: r.min_static_clearance_m,
        planned_dno_m,
        planned_wall_gap_m: planned_dno_m.map(|d| d - out.prepared.config.robot_radius_m),
        min_dynamic_distance_m: r.min_dynamic_distance_m,
        min_wall_gap_m: r.min_wall_gap_m,
        min_dynamic_gap_m: r.min_dynamic_gap_m,
        collision_kind: r.collision.map(|c| c.kind.name()),
        collision: r.collision,
        clearance_margin_m: out.prepared.config.clearance_margin_m,
        near_misses: r.near_misses,
        near_misses_static: r.near_misses_static,
        near_misses_dynamic: r.near_misses_dynamic,
        travel_time_s: r.travel_time_s,
        global_planning_ms: out.global_planning_ms,
        local_planning_ms_total: ms(r.compute.total),
        cycle_ms_p50: ms(r.compute.p50),
        cycle_ms_p99: ms(r.compute.p99),
        cycle_ms_max: ms(r.compute.max),
        cycle_cpu_ms_p50: r.compute_cpu.map(|c| ms(c.p50)),
        cycle_cpu_ms_p99: r.compute_cpu.map(|c| ms(c.p99)),
        cycle_cpu_ms_max: r.compute_cpu.map(|c| ms(c.max)),
        control_cycles: r.compute.cycles,
        replans: out.replans,
        replans_between_cycles: r.between_cycles_work,
        between_cycles_cpu_ms_max: r
            .between_cycles_cpu_times
            .iter()
            .max()
            .filter(|d| !d.is_zero())
            .map(|&d| ms(d)),
        recoveries: r.recoveries,
        gave_up: r.gave_up,
        moving_obstacles: out.prepared.moving.len(),
        invariant_violations: r.invariant_violation_count,
        time_limit,
        stuck_after_s: out.prepared.config.stuck_after_s,
        sensor_range_m: out.prepared.config.sensor_range_m,
        braking_distance_m: braking_distance_m(&out.prepared.params.limits),
        distance_to_goal_m: end.distance(scenario.goal),
        remaining_route_m: remaining_along_route_m(&route, end),
        notes: r.notes.clone(),
    };
    if let Some(dir) = &args.out {
        let label = format!("{} ({})", options.algorithm.name(), options.profile);
        let mut paths = vec![write_trace(dir, &out)?];
        paths.extend(write_run_pictures(dir, &scenario, &out, &label)?);
        if !args.json {
            for p in &paths {
                outln!("wrote {}", p.display())?;
            }
        }
    }
    if args.json {
        outln!("{}", serde_json::to_string(&report)?)?;
    } else {
        outln!(
            "{} ({}) on {}, seed {}: {} at {:.1} s",
            report.algorithm,
            report.profile,
            report.scenario,
            report.seed,
            report.outcome,
            report.outcome_time_s
        )?;
        if !matches!(r.outcome, SimOutcome::Reached { .. }) {
            outln!(
                "  {:.2} m still to go along the global path ({:.2} m straight to the goal); time limit {:.1} s ({})",
                report.remaining_route_m,
                report.distance_to_goal_m,
                time_limit.max_time_s,
                match time_limit.route_length_m {
                    Some(l) => format!("derived from the {l:.1} m route"),
                    None => "from the scenario".into(),
                }
            )?;
        }
        outln!(
            "  driven {:.2} m, DNO {:.3} m, nearest moving obstacle {}, replans {}",
            report.path_length_m,
            report.dno_m,
            report
                .min_dynamic_distance_m
                .map_or_else(|| "-".to_string(), |d| format!("{d:.3} m")),
            report.replans
        )?;
        let rc = report.recoveries;
        if rc.total() > 0 || report.gave_up {
            outln!(
                "  recoveries: back-up {}, rotate {}, replan {}{}",
                rc.back_up,
                rc.rotate,
                rc.replan,
                if report.gave_up {
                    "; gave up after all of them"
                } else {
                    ""
                }
            )?;
        }
        outln!(
            "  gaps (footprint): wall {:.3} m, moving {}; near misses (< {:.3} m) {} ({} static, {} moving)",
            report.min_wall_gap_m,
            report
                .min_dynamic_gap_m
                .map_or_else(|| "-".to_string(), |d| format!("{d:.3} m")),
            report.clearance_margin_m,
            report.near_misses,
            report.near_misses_static,
            report.near_misses_dynamic
        )?;
        if let Some(c) = &report.collision {
            outln!(
                "  collision {}: robot {:.3} m/s ({:.3} m/s toward it), obstacle {:.3} m/s ({:.3} m/s toward the robot)",
                c.kind.name(),
                c.robot_speed_m_s,
                c.robot_approach_speed_m_s,
                c.obstacle_speed_m_s,
                c.obstacle_approach_speed_m_s
            )?;
        }
        outln!(
            "  compute: global {:.2} ms, local {:.1} ms total, cycle p50 {:.3} / p99 {:.3} / max {:.3} ms",
            report.global_planning_ms,
            report.local_planning_ms_total,
            report.cycle_ms_p50,
            report.cycle_ms_p99,
            report.cycle_ms_max
        )?;
        if let (Some(p50), Some(p99), Some(max)) = (
            report.cycle_cpu_ms_p50,
            report.cycle_cpu_ms_p99,
            report.cycle_cpu_ms_max,
        ) {
            outln!("  thread CPU time per cycle: p50 {p50:.3} / p99 {p99:.3} / max {max:.3} ms")?;
        }
        if let Some(max) = report.between_cycles_cpu_ms_max {
            outln!(
                "  replans between cycles: {} (after the cycle's command; thread CPU max {max:.3} ms)",
                report.replans_between_cycles
            )?;
        }
        if !scenario.unmapped_cells.is_empty() && report.sensor_range_m < report.braking_distance_m
        {
            outln!(
                "  note: the sensor range {:.2} m is shorter than the robot's braking distance {:.2} m from v_max: an unmapped obstacle may be seen too late to stop (set simulation.sensor_range_m)",
                report.sensor_range_m,
                report.braking_distance_m
            )?;
        }
    }
    crate::record_args::linger(live)
}

/// `v_max² / (2 a_decel)`, the stopping distance from full speed (m).
fn braking_distance_m(limits: &safenav::RobotLimits) -> f64 {
    let v = limits.max_speed_m_s.max(-limits.min_speed_m_s);
    v * v / (2.0 * limits.linear_decel_m_s2)
}

/// trace.csv: t, x, y, yaw, v, ω, local goal index, clearance (centre), weight mode, then the
/// footprint's gap to the static and to the moving obstacles (empty without moving ones), the
/// recovery behaviour in force (empty while driving).
fn write_trace(dir: &Path, out: &RunOutput) -> Result<PathBuf> {
    create_out_dir(dir)?;
    let radius = out.prepared.config.robot_radius_m;
    let mut csv = String::from(
        "t_s,x_m,y_m,yaw_rad,v_m_s,omega_rad_s,local_goal_index,clearance_m,weight_mode,wall_gap_m,dynamic_gap_m,recovery\n",
    );
    for row in &out.result.trace {
        let _ = writeln!(
            csv,
            "{:.3},{:.4},{:.4},{:.4},{:.4},{:.4},{},{:.4},{},{:.4},{},{}",
            row.t_s,
            row.pose.x,
            row.pose.y,
            row.pose.yaw,
            row.v_m_s,
            row.omega_rad_s,
            row.local_goal_index
                .map_or_else(String::new, |i| i.to_string()),
            row.clearance_m,
            row.weight_mode.as_deref().unwrap_or(""),
            (row.clearance_m - radius).max(0.0),
            row.min_dynamic_distance_m
                .map_or_else(String::new, |d| format!("{:.4}", (d - radius).max(0.0))),
            row.recovery.map_or("", Recovery::name)
        );
    }
    let path = dir.join("trace.csv");
    write_output(&path, csv)?;
    Ok(path)
}

/// run.gif, run.svg and run.png of one run.
pub fn write_run_pictures(
    dir: &Path,
    scenario: &Scenario,
    out: &RunOutput,
    label: &str,
) -> Result<Vec<PathBuf>> {
    let mut figure = RunFigure::new(&scenario.map.grid, scenario.start, scenario.goal);
    figure.set_world(&out.prepared.world);
    figure.title = Some(format!("{}: {label}", scenario.name));
    if !matches!(out.prepared.params.global, GlobalChoice::None) {
        let mut path = FigurePath::new("global path", out.waypoints.clone());
        path.key_nodes = out.waypoints.clone();
        path.dashed = true;
        figure.global_path = Some(path);
    }
    figure.runs.push(RunTrack::new(label, &out.result));
    let mut written = Vec::new();
    let svg = dir.join("run.svg");
    write_output(&svg, render_run_svg(&figure, &RenderOptions::default()))?;
    written.push(svg);
    let png = dir.join("run.png");
    write_output(&png, render_run_png(&figure, &RenderOptions::default())?)?;
    written.push(png);
    let animation = AnimationOptions {
        robot_radius_m: scenario.robot_radius_m,
        ..AnimationOptions::default()
    };
    let gif = dir.join("run.gif");
    write_output(&gif, render_run_gif(&figure, 0, &animation)?)?;
    written.push(gif);
    Ok(written)
}
