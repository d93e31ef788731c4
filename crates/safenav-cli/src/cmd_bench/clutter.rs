//! `safenav bench clutter`: N seeded cluttered fields (`safenav::clutter_field`), each driven by
//! the fusion and A*-DWA with the map given and with no prior map (issue 15), counting outcomes
//! per (algorithm, mode), auditing every run, and writing one CSV row per run so that a stuck
//! run can be replayed: `safenav clutter --seed FIELD_SEED --out DIR` writes the scenario.
//!
//! Field i uses the seed `run_seed(base seed, i)`; runs go through a rayon pool and are
//! collected in job order, so the CSV is byte-identical whatever `--jobs` (cycle times, which
//! vary, are only in the printed summary).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{Result, bail};
use clap::Args;
use safenav::testing::{audit_result, audit_stuck, run_seed};
use safenav::{ClutterParams, NavAlgorithm, Profile, RecoveryCounts, SimOutcome, clutter_field};
use safenav_io::{RunOptions, run_scenario};
use serde::Serialize;

use super::cycle_ms::{
    BetweenCyclesStats, PooledCpu, max_ms, ms, optional_ms, pooled_p99_ms, print_between,
};

use super::execute::collision_note;
use super::jobs::{default_jobs, run_parallel};
use crate::clutter_scenario::{PriorMap, field_params, scenario_files};
use crate::cmd_simulate::AlgorithmArg;
use crate::planner_args::ProfileArg;

/// Largest `--fields`: a bound on the work one command line can ask for.
const MAX_FIELDS: usize = 100_000;

/// A stuck run that ended with its footprint at most this far from a block (m) is counted in
/// `stuck_within_20mm`.
const STUCK_GAP_M: f64 = 0.02;

/// How many error, violation and stuck-run messages the report keeps.
const FIRST_MESSAGES: usize = 10;

#[derive(Debug, Args)]
#[command(after_help = "Examples:\n  \
    safenav bench clutter --fields 200 --seed 1\n  \
    safenav bench clutter --fields 20 --mode no-map --algorithm fusion --json\n\
    Replay a run of the CSV (field_seed column):\n  \
    safenav clutter --seed FIELD_SEED --out out/field\n  \
    safenav simulate --scenario out/field/clutter-FIELD_SEED-no-map.toml --out out/field/run")]
pub struct ClutterArgs {
    /// How many fields.
    #[arg(long, default_value_t = 200, value_name = "N")]
    pub fields: usize,
    /// Base seed; field i uses a seed derived from (seed, i).
    #[arg(long, default_value_t = 1, value_name = "S")]
    pub seed: u64,
    /// Fraction of the field's cells that are occupied, in [0, 0.5].
    #[arg(long, default_value_t = safenav::ClutterParams::default().density, value_name = "D")]
    pub density: f64,
    /// Modes to run: `map` (the map shows every block) and/or `no-map` (no prior map: every
    /// block unmapped, sensed within 2.5 m) [default: both].
    #[arg(long = "mode", value_enum, value_name = "MODE")]
    pub modes: Vec<PriorMap>,
    /// Algorithms to run [default: fusion and astar-dwa].
    #[arg(long = "algorithm", value_enum, value_name = "ALG")]
    pub algorithms: Vec<AlgorithmArg>,
    /// Which reading of the paper.
    #[arg(long, value_enum, default_value = "safenav")]
    pub profile: ProfileArg,
    /// Worker threads [default: the available cores]. Results do not depend on it.
    #[arg(long, value_name = "T")]
    pub jobs: Option<usize>,
    /// Output directory of clutter-runs.csv (one row per run).
    #[arg(long, value_name = "DIR", default_value = "out/bench-clutter")]
    pub out: PathBuf,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// One run to do.
#[derive(Clone, Copy)]
struct Job {
    field: usize,
    field_seed: u64,
    mode: PriorMap,
    algorithm: NavAlgorithm,
}

/// What one run did.
struct Row {
    job: Job,
    /// Density and redraws of the field (0 when it could not be drawn).
    density: f64,
    rejected_fields: usize,
    outcome: String,
    outcome_time_s: f64,
    path_length_m: f64,
    min_clearance_m: f64,
    distance_to_goal_m: f64,
    /// Gap between the footprint and the nearest true obstacle where the run ended (m): a
    /// stuck run that stopped against a block shows 0-0.02.
    end_gap_m: f64,
    replans: usize,
    recoveries: RecoveryCounts,
    /// The navigator declared itself stuck after every recovery behaviour.
    gave_up: bool,
    violations: Vec<String>,
    note: String,
    cycle_p50: Duration,
    cycle_p99: Duration,
    cycle_max: Duration,
    /// Thread CPU time: 99th percentile and largest cycle.
    cpu_p99_max: Option<(Duration, Duration)>,
    /// Every cycle's wall-clock and thread CPU time (the latter empty where not measured).
    cycle_times: Vec<Duration>,
    cpu_times: Vec<Duration>,
    /// The CPU time of the work after each cycle (a replan between cycles; zero for none).
    between_times: Vec<Duration>,
}

/// The counts of one (algorithm, mode).
#[derive(Debug, Serialize)]
pub struct GroupCounts {
    pub algorithm: &'static str,
    pub mode: &'static str,
    pub runs: usize,
    pub reached: usize,
    pub collision: usize,
    pub stuck: usize,
    pub timeout: usize,
    pub aborted: usize,
    /// Of the `stuck` runs, those that ended with the footprint within 20 mm of a block (the
    /// symptom of issue 15).
    pub stuck_within_20mm: usize,
    /// Of the `stuck` runs, those the navigator itself ended after trying every recovery
    /// behaviour (the rest were ended by the simulator's no-motion rule: an audit violation for
    /// a navigator with recoveries).
    pub stuck_gave_up: usize,
    /// Recovery behaviours run over all runs of the group, and runs with at least one.
    pub recoveries: RecoveryCounts,
    pub runs_with_recoveries: usize,
    /// Runs that could not be set up (field, scenario or navigator; see `first_errors`).
    pub error: usize,
    /// `reached / runs`, in percent.
    pub reached_pct: f64,
    /// Median arrival time of the reached runs (s; 0 when none): a 12 m crossing takes 24 s
    /// at v_max.
    pub reached_time_s_median: f64,
    pub invariant_violations: usize,
    /// Median over runs of the per-run median control cycle (ms).
    pub cycle_ms_p50_median: f64,
    /// Largest per-run 99th percentile control cycle (ms).
    pub cycle_ms_p99_max: f64,
    /// Largest control cycle of all runs (ms).
    pub cycle_ms_max: f64,
    /// The same two of the cycles' thread CPU time (ms): the compute without the time a worker
    /// waited for a core, which the wall-clock figures include when the jobs share the cores;
    /// null where the platform has no per-thread CPU clock.
    pub cycle_cpu_ms_p99_max: Option<f64>,
    pub cycle_cpu_ms_max: Option<f64>,
    /// The 99th percentile of every cycle of every run pooled (ms), wall clock and thread CPU
    /// time.
    pub cycle_ms_p99_all: Option<f64>,
    pub cycle_cpu_ms_p99_all: Option<f64>,
    /// The replans run between cycles, and each period's cycle plus that work.
    pub between_cycles: BetweenCyclesStats,
    /// Field seeds of the first runs that did not reach the goal, for `safenav clutter --seed`.
    pub first_failed_field_seeds: Vec<u64>,
}

/// What `bench clutter --json` prints.
#[derive(Debug, Serialize)]
pub struct ClutterReport {
    pub fields: usize,
    pub seed: u64,
    pub density: f64,
    pub profile: Profile,
    pub params: ClutterParams,
    pub groups: Vec<GroupCounts>,
    pub first_errors: Vec<String>,
    pub first_violations: Vec<String>,
    /// Mean number of impassable fields redrawn per accepted field.
    pub mean_rejected_fields: f64,
    pub csv: PathBuf,
    pub elapsed_s: f64,
}

pub fn run(args: &ClutterArgs) -> Result<()> {
    if args.fields == 0 || args.fields > MAX_FIELDS {
        bail!("--fields must be in 1..={MAX_FIELDS}, got {}", args.fields);
    }
    if args.jobs == Some(0) {
        bail!("--jobs 0: must be at least 1");
    }
    let params = field_params(args.density);
    // Refuse bad field parameters once, naming the flag, rather than in every row.
    if let Err(e) = params.validate() {
        bail!("--density {}: {e}", args.density);
    }
    let modes = if args.modes.is_empty() {
        PriorMap::ALL.to_vec()
    } else {
        dedup(&args.modes)
    };
    let algorithms: Vec<NavAlgorithm> = if args.algorithms.is_empty() {
        vec![NavAlgorithm::Fusion, NavAlgorithm::AstarDwa]
    } else {
        dedup(&args.algorithms)
            .into_iter()
            .map(Into::into)
            .collect()
    };
    let profile: Profile = args.profile.into();
    let t0 = Instant::now();
    let mut jobs = Vec::new();
    for field in 0..args.fields {
        for &algorithm in &algorithms {
            for &mode in &modes {
                jobs.push(Job {
                    field,
                    field_seed: run_seed(args.seed, field as u64),
                    mode,
                    algorithm,
                });
            }
        }
    }
    let threads = args.jobs.unwrap_or_else(default_jobs);
    let rows = run_parallel(&jobs, threads, "bench clutter", |j| {
        one_run(j, &params, profile)
    })?;
    crate::output::create_out_dir(&args.out)?;
    let csv = args.out.join("clutter-runs.csv");
    crate::output::write_output(&csv, csv_text(&rows))?;
    let report = summarise(
        args,
        params,
        profile,
        &algorithms,
        &modes,
        &rows,
        csv,
        t0.elapsed(),
    );
    if args.json {
        outln!("{}", serde_json::to_string(&report)?)?;
    } else {
        print_table(&report)?;
    }
    Ok(())
}

fn dedup<T: Copy + PartialEq>(items: &[T]) -> Vec<T> {
    let mut out: Vec<T> = Vec::new();
    for &i in items {
        if !out.contains(&i) {
            out.push(i);
        }
    }
    out
}

fn one_run(job: &Job, params: &ClutterParams, profile: Profile) -> Row {
    let mut row = Row {
        job: *job,
        density: 0.0,
        rejected_fields: 0,
        outcome: "error".into(),
        outcome_time_s: 0.0,
        path_length_m: 0.0,
        min_clearance_m: 0.0,
        distance_to_goal_m: 0.0,
        end_gap_m: 0.0,
        replans: 0,
        recoveries: RecoveryCounts::default(),
        gave_up: false,
        violations: Vec::new(),
        note: String::new(),
        cycle_p50: Duration::ZERO,
        cycle_p99: Duration::ZERO,
        cycle_max: Duration::ZERO,
        cpu_p99_max: None,
        cycle_times: Vec::new(),
        cpu_times: Vec::new(),
        between_times: Vec::new(),
    };
    let field = match clutter_field(job.field_seed, params) {
        Ok(f) => f,
        Err(e) => {
            row.note = format!("field: {e}");
            return row;
        }
    };
    row.density = field.density;
    row.rejected_fields = field.rejected_fields;
    let files = scenario_files(&field, params, job.mode);
    let scenario = match files.scenario(Path::new(".")) {
        Ok(s) => s,
        Err(e) => {
            row.note = format!("{e:#}");
            return row;
        }
    };
    let options = RunOptions {
        algorithm: job.algorithm,
        profile,
        seed: job.field_seed,
        static_only: true,
    };
    let out = match run_scenario(&scenario, &options) {
        Ok(o) => o,
        Err(e) => {
            row.note = e.to_string();
            return row;
        }
    };
    let r = &out.result;
    row.outcome = r.outcome.name().into();
    row.outcome_time_s = r.outcome.t_s();
    row.path_length_m = r.path_length_m;
    row.min_clearance_m = r.min_static_clearance_m;
    if let Some(last) = r.trace.last() {
        row.distance_to_goal_m = last.pose.position().distance(scenario.goal);
        row.end_gap_m = last.clearance_m - scenario.robot_radius_m;
    } else {
        row.distance_to_goal_m = scenario.start.position().distance(scenario.goal);
    }
    row.replans = out.replans;
    row.recoveries = r.recoveries;
    row.gave_up = r.gave_up;
    row.violations = audit_result(r, &out.prepared.config, scenario.goal);
    row.violations
        .extend(audit_stuck(r, out.prepared.params.recovery.is_some()));
    if let SimOutcome::Collision { with, .. } = &r.outcome {
        row.note = collision_note(with);
    }
    row.cycle_p50 = r.compute.p50;
    row.cycle_p99 = r.compute.p99;
    row.cycle_max = r.compute.max;
    row.cpu_p99_max = r.compute_cpu.map(|c| (c.p99, c.max));
    row.cycle_times.clone_from(&r.compute_times);
    row.cpu_times.clone_from(&r.compute_cpu_times);
    row.between_times.clone_from(&r.between_cycles_cpu_times);
    row
}

/// The per-run CSV: deterministic (no wall-clock column), rows in job order.
fn csv_text(rows: &[Row]) -> String {
    let mut s = String::from(
        "field,field_seed,density,rejected_fields,mode,algorithm,outcome,outcome_time_s,\
         path_length_m,min_clearance_m,distance_to_goal_m,end_gap_m,replans,back_ups,rotations,\
         recovery_replans,gave_up,violations,note\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{:.4},{},{},{},{},{:.1},{:.3},{:.4},{:.3},{:.4},{},{},{},{},{},{},{}",
            r.job.field,
            r.job.field_seed,
            r.density,
            r.rejected_fields,
            r.job.mode.name(),
            r.job.algorithm.name(),
            r.outcome,
            r.outcome_time_s,
            r.path_length_m,
            r.min_clearance_m,
            r.distance_to_goal_m,
            r.end_gap_m,
            r.replans,
            r.recoveries.back_up,
            r.recoveries.rotate,
            r.recoveries.replan,
            r.gave_up,
            r.violations.len(),
            r.note.replace(", ", " ").replace([',', '\n', '"'], " ")
        );
    }
    s
}

#[allow(clippy::too_many_arguments)]
fn summarise(
    args: &ClutterArgs,
    params: ClutterParams,
    profile: Profile,
    algorithms: &[NavAlgorithm],
    modes: &[PriorMap],
    rows: &[Row],
    csv: PathBuf,
    elapsed: Duration,
) -> ClutterReport {
    let mut first_errors = Vec::new();
    let mut first_violations = Vec::new();
    let mut groups = Vec::new();
    for &algorithm in algorithms {
        for &mode in modes {
            let mut g = GroupCounts {
                algorithm: algorithm.name(),
                mode: mode.name(),
                runs: 0,
                reached: 0,
                collision: 0,
                stuck: 0,
                timeout: 0,
                aborted: 0,
                stuck_within_20mm: 0,
                stuck_gave_up: 0,
                recoveries: RecoveryCounts::default(),
                runs_with_recoveries: 0,
                error: 0,
                reached_pct: 0.0,
                reached_time_s_median: 0.0,
                invariant_violations: 0,
                cycle_ms_p50_median: 0.0,
                cycle_ms_p99_max: 0.0,
                cycle_ms_max: 0.0,
                cycle_cpu_ms_p99_max: None,
                cycle_cpu_ms_max: None,
                cycle_ms_p99_all: None,
                cycle_cpu_ms_p99_all: None,
                between_cycles: BetweenCyclesStats::default(),
                first_failed_field_seeds: Vec::new(),
            };
            let mut p50s = Vec::new();
            let (mut all_wall, mut all_cpu) = (Vec::new(), PooledCpu::default());
            let mut arrivals = Vec::new();
            for r in rows
                .iter()
                .filter(|r| r.job.algorithm == algorithm && r.job.mode == mode)
            {
                g.runs += 1;
                let label = format!(
                    "field {} (seed {}, {}, {})",
                    r.job.field,
                    r.job.field_seed,
                    algorithm.name(),
                    mode.name()
                );
                match r.outcome.as_str() {
                    "reached" => {
                        g.reached += 1;
                        arrivals.push(r.outcome_time_s);
                    }
                    "collision" => g.collision += 1,
                    "stuck" => {
                        g.stuck += 1;
                        g.stuck_within_20mm += usize::from(r.end_gap_m <= STUCK_GAP_M);
                        g.stuck_gave_up += usize::from(r.gave_up);
                    }
                    "timeout" => g.timeout += 1,
                    "aborted" => g.aborted += 1,
                    _ => {
                        g.error += 1;
                        if first_errors.len() < FIRST_MESSAGES {
                            first_errors.push(format!("{label}: {}", r.note));
                        }
                    }
                }
                if r.outcome != "reached" && g.first_failed_field_seeds.len() < FIRST_MESSAGES {
                    g.first_failed_field_seeds.push(r.job.field_seed);
                }
                g.recoveries.back_up += r.recoveries.back_up;
                g.recoveries.rotate += r.recoveries.rotate;
                g.recoveries.replan += r.recoveries.replan;
                g.runs_with_recoveries += usize::from(r.recoveries.total() > 0);
                g.invariant_violations += r.violations.len();
                for v in &r.violations {
                    if first_violations.len() < FIRST_MESSAGES {
                        first_violations.push(format!("{label}: {v}"));
                    }
                }
                if r.outcome != "error" {
                    p50s.push(r.cycle_p50);
                    all_wall.extend_from_slice(&r.cycle_times);
                    all_cpu.add(&r.cpu_times, &r.between_times);
                    g.cycle_ms_p99_max = g.cycle_ms_p99_max.max(ms(r.cycle_p99));
                    g.cycle_ms_max = g.cycle_ms_max.max(ms(r.cycle_max));
                    if let Some((p99, max)) = r.cpu_p99_max {
                        g.cycle_cpu_ms_p99_max = max_ms(g.cycle_cpu_ms_p99_max, p99);
                        g.cycle_cpu_ms_max = max_ms(g.cycle_cpu_ms_max, max);
                    }
                }
            }
            arrivals.sort_by(f64::total_cmp);
            g.reached_time_s_median = arrivals.get(arrivals.len() / 2).copied().unwrap_or(0.0);
            p50s.sort_unstable();
            g.cycle_ms_p50_median = p50s.get(p50s.len() / 2).map_or(0.0, |&d| ms(d));
            g.cycle_ms_p99_all = pooled_p99_ms(&all_wall);
            g.cycle_cpu_ms_p99_all = all_cpu.cycle_p99_ms();
            g.between_cycles = all_cpu.between_stats();
            g.reached_pct = if g.runs == 0 {
                0.0
            } else {
                100.0 * g.reached as f64 / g.runs as f64
            };
            groups.push(g);
        }
    }
    // Every field appears once per (algorithm, mode): average over one group's rows.
    let per_field: Vec<&Row> = rows
        .iter()
        .filter(|r| r.job.algorithm == algorithms[0] && r.job.mode == modes[0])
        .collect();
    let mean_rejected_fields = if per_field.is_empty() {
        0.0
    } else {
        per_field.iter().map(|r| r.rejected_fields).sum::<usize>() as f64 / per_field.len() as f64
    };
    ClutterReport {
        fields: args.fields,
        seed: args.seed,
        density: args.density,
        profile,
        params,
        groups,
        first_errors,
        first_violations,
        mean_rejected_fields,
        csv,
        elapsed_s: elapsed.as_secs_f64(),
    }
}

fn print_table(r: &ClutterReport) -> Result<()> {
    outln!(
        "clutter: {} fields (seed {}, density {}, {} x {} m, {} m cells, robot radius {} m), {} profile, {:.1} s",
        r.fields,
        r.seed,
        r.density,
        r.params.width_m,
        r.params.height_m,
        r.params.resolution_m,
        r.params.robot_radius_m,
        r.profile,
        r.elapsed_s
    )?;
    outln!(
        "{:<10} {:<7} {:>8} {:>7} {:>6} {:>9} {:>6} {:>7} {:>7} {:>8} {:>8} {:>6} {:>6} {:>9} {:>9} {:>9}",
        "algorithm",
        "mode",
        "reached",
        "%",
        "t50 s",
        "collision",
        "stuck",
        "<=20mm",
        "gave-up",
        "timeout",
        "aborted",
        "error",
        "viol",
        "p50 ms",
        "p99 max",
        "max ms"
    )?;
    for g in &r.groups {
        outln!(
            "{:<10} {:<7} {:>8} {:>7.1} {:>6.1} {:>9} {:>6} {:>7} {:>7} {:>8} {:>8} {:>6} {:>6} {:>9.3} {:>9.3} {:>9.3}",
            g.algorithm,
            g.mode,
            g.reached,
            g.reached_pct,
            g.reached_time_s_median,
            g.collision,
            g.stuck,
            g.stuck_within_20mm,
            g.stuck_gave_up,
            g.timeout,
            g.aborted,
            g.error,
            g.invariant_violations,
            g.cycle_ms_p50_median,
            g.cycle_ms_p99_max,
            g.cycle_ms_max
        )?;
    }
    for g in &r.groups {
        outln!(
            "cycles {} {} (ms, wall / thread CPU): p99 of all {} / {}, worst run's p99 {:.3} / {}, max {:.3} / {}",
            g.algorithm,
            g.mode,
            optional_ms(g.cycle_ms_p99_all),
            optional_ms(g.cycle_cpu_ms_p99_all),
            g.cycle_ms_p99_max,
            optional_ms(g.cycle_cpu_ms_p99_max),
            g.cycle_ms_max,
            optional_ms(g.cycle_cpu_ms_max)
        )?;
    }
    for g in &r.groups {
        print_between(&format!("{} {}", g.algorithm, g.mode), &g.between_cycles)?;
    }
    for g in &r.groups {
        let c = g.recoveries;
        outln!(
            "recoveries ({} {}): {} runs with any; back-up {}, rotate {}, replan {}",
            g.algorithm,
            g.mode,
            g.runs_with_recoveries,
            c.back_up,
            c.rotate,
            c.replan
        )?;
    }
    for g in &r.groups {
        if !g.first_failed_field_seeds.is_empty() {
            let seeds: Vec<String> = g
                .first_failed_field_seeds
                .iter()
                .map(u64::to_string)
                .collect();
            outln!(
                "not reached ({} {}): field seeds {}",
                g.algorithm,
                g.mode,
                seeds.join(" ")
            )?;
        }
    }
    if let Some(g) = r
        .groups
        .iter()
        .find(|g| !g.first_failed_field_seeds.is_empty())
    {
        let seed = g.first_failed_field_seeds[0];
        let density = if r.density == ClutterParams::default().density {
            String::new()
        } else {
            format!(" --density {}", r.density)
        };
        outln!(
            "replay: safenav clutter --seed {seed}{density} --out out/field-{seed} && safenav simulate --scenario out/field-{seed}/clutter-{seed}-{}.toml --algorithm {} --seed {seed} --out out/field-{seed}/run",
            g.mode,
            g.algorithm
        )?;
    }
    for v in &r.first_violations {
        outln!("  violation: {v}")?;
    }
    for e in &r.first_errors {
        outln!("  error: {e}")?;
    }
    outln!("runs: {}", r.csv.display())?;
    Ok(())
}
