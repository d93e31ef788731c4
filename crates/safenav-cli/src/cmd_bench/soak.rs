//! `safenav bench soak`: N random scenarios (seeded maps, start / goal, moving obstacles)
//! through the fusion in both profiles, counting outcomes and auditing every run's invariants.
//!
//! Run `i` uses the seed `run_seed(base seed, i)`; runs are spread over threads with rayon and
//! collected in index order, so the counts do not depend on the thread count.

use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use clap::Args;
use rayon::prelude::*;
use safenav::testing::{
    RandomScenario, RandomScenarioParams, audit_result, audit_stuck, random_scenario, run_seed,
};
use safenav::{
    CollisionKind, CollisionReport, NavAlgorithm, Navigator, NavigatorParams, OccupancyGrid,
    Profile, SimConfig, World, simulate,
};
use serde::Serialize;

use super::cycle_ms::{
    BetweenCyclesStats, PooledCpu, max_ms, ms, optional_ms, pooled_p99_ms, print_between,
};

/// Largest `--runs`: a bound on the work one command line can ask for.
const MAX_RUNS: usize = 1_000_000;

/// Largest `--threads`: thread pools of thousands of spinning workers take minutes to start and
/// stop (found by the argument fuzz: `--threads 2147483647` never returned).
const MAX_THREADS: usize = 256;

/// How many violation and error messages the report keeps.
const FIRST_MESSAGES: usize = 5;

#[derive(Debug, Args)]
#[command(
    allow_negative_numbers = true,
    after_help = "Examples:\n  \
    safenav bench soak --runs 10 --json\n  \
    safenav bench soak --runs 1000 --seed 7\n  \
    safenav bench soak --runs 200 --no-prior-map"
)]
pub struct SoakArgs {
    /// How many random scenarios (each run in both profiles).
    #[arg(long, default_value_t = 100, value_name = "N")]
    pub runs: usize,
    /// Base seed; run i uses a seed derived from (seed, i).
    #[arg(long, default_value_t = 1, value_name = "S")]
    pub seed: u64,
    /// Worker threads, at most 256 [default: all cores]. The results do not depend on it.
    #[arg(long, value_name = "T")]
    pub threads: Option<usize>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Hand the navigator an empty map of the same size: every obstacle of the scenario is
    /// unmapped, learnt only by sensing (within the simulator's 2 m sensor range).
    #[arg(long)]
    pub no_prior_map: bool,
}

/// What one profile did over all runs.
#[derive(Debug, Default, Clone, Serialize)]
pub struct ProfileCounts {
    pub reached: usize,
    pub collision: usize,
    pub stuck: usize,
    pub timeout: usize,
    pub aborted: usize,
    /// Runs whose navigator or simulation could not be set up (see `first_errors`).
    pub error: usize,
    /// Collisions by kind: the robot drove into the obstacle (approach speed above
    /// `MOVING_INTO_THRESHOLD_M_S`), or it was at rest and the obstacle drove into it.
    pub moving_into: usize,
    pub hit_at_rest: usize,
    /// Control cycles over all runs that started with the footprint closer than the profile's
    /// clearance margin to an obstacle, and how many runs had at least one.
    pub near_misses: usize,
    pub runs_with_near_misses: usize,
    /// Smallest footprint gap to a wall and to a moving obstacle over the runs without a
    /// collision (m; a collision's gap is 0); null when there was no such run.
    pub min_wall_gap_m: Option<f64>,
    pub min_dynamic_gap_m: Option<f64>,
    /// Of the `stuck` runs, those the navigator ended itself after every recovery behaviour
    /// (any other stuck run is an audit violation for a profile with recoveries).
    pub stuck_gave_up: usize,
    /// Recovery behaviours run over all runs, and runs with at least one.
    pub recoveries: safenav::RecoveryCounts,
    pub runs_with_recoveries: usize,
    /// The first few `moving_into` collisions: run, seed, what, speeds.
    pub first_moving_into: Vec<String>,
    /// Median over runs of the per-run median control cycle (ms).
    pub cycle_ms_p50_median: f64,
    /// Largest per-run 99th percentile control cycle (ms).
    pub cycle_ms_p99_max: f64,
    /// Largest control cycle of all runs (ms).
    pub cycle_ms_max: f64,
    /// The same two of the cycles' thread CPU time (ms): the compute without the time a worker
    /// waited for a core, which the wall-clock figures include; null where the platform has no
    /// per-thread CPU clock.
    pub cycle_cpu_ms_p99_max: Option<f64>,
    pub cycle_cpu_ms_max: Option<f64>,
    /// The 99th percentile of every cycle of every run pooled (ms), wall clock and thread CPU
    /// time: the per-cycle figure of the whole soak.
    pub cycle_ms_p99_all: Option<f64>,
    pub cycle_cpu_ms_p99_all: Option<f64>,
    /// The replans run between cycles, and each period's cycle plus that work.
    pub between_cycles: BetweenCyclesStats,
}

#[derive(Debug, Serialize)]
pub struct Violations {
    /// Broken invariants over all runs and profiles.
    pub count: usize,
    /// The first few, each naming its run, seed and profile.
    pub first: Vec<String>,
}

/// What `bench soak --json` prints.
#[derive(Debug, Serialize)]
pub struct SoakReport {
    pub runs: usize,
    pub seed: u64,
    pub algorithm: &'static str,
    /// `false` with `--no-prior-map`: the navigator started from an empty map.
    pub prior_map: bool,
    pub safenav: ProfileCounts,
    pub paper: ProfileCounts,
    pub invariant_violations: Violations,
    pub first_errors: Vec<String>,
    /// Maps per layout (rooms, walls, blocks), and runs with moving obstacles.
    pub layouts: [usize; 3],
    pub with_moving_obstacles: usize,
    pub elapsed_s: f64,
}

/// One profile's run of one scenario.
struct ProfileRun {
    outcome: Result<&'static str, String>,
    violations: Vec<String>,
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
    collision: Option<CollisionReport>,
    near_misses: usize,
    min_wall_gap_m: f64,
    min_dynamic_gap_m: Option<f64>,
    recoveries: safenav::RecoveryCounts,
    gave_up: bool,
}

struct RunRecord {
    index: usize,
    seed: u64,
    scenario: Result<RandomScenario, String>,
    /// `Profile::ALL` order.
    profiles: Vec<ProfileRun>,
}

pub fn run(args: &SoakArgs) -> Result<()> {
    if args.runs == 0 || args.runs > MAX_RUNS {
        bail!("--runs must be in 1..={MAX_RUNS}, got {}", args.runs);
    }
    let t0 = Instant::now();
    let work = || -> Vec<RunRecord> {
        (0..args.runs)
            .into_par_iter()
            .map(|i| one_run(i, run_seed(args.seed, i as u64), args.no_prior_map))
            .collect()
    };
    let records = match args.threads {
        None => work(),
        Some(t) if t == 0 || t > MAX_THREADS => {
            bail!("--threads must be in 1..={MAX_THREADS}, got {t}")
        }
        Some(t) => rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .context("cannot start the worker threads")?
            .install(work),
    };
    let report = summarise(args, &records, t0.elapsed());
    if args.json {
        outln!("{}", serde_json::to_string(&report)?)?;
    } else {
        print_table(&report)?;
    }
    Ok(())
}

fn one_run(index: usize, seed: u64, no_prior_map: bool) -> RunRecord {
    let scenario =
        random_scenario(seed, &RandomScenarioParams::default()).map_err(|e| e.to_string());
    let profiles = match &scenario {
        Ok(s) => Profile::ALL
            .iter()
            .map(|&p| run_profile(s, p, no_prior_map))
            .collect(),
        Err(_) => Vec::new(),
    };
    RunRecord {
        index,
        seed,
        scenario,
        profiles,
    }
}

fn run_profile(s: &RandomScenario, profile: Profile, no_prior_map: bool) -> ProfileRun {
    let failed = |e: String| ProfileRun {
        outcome: Err(e),
        violations: Vec::new(),
        cycle_p50: Duration::ZERO,
        cycle_p99: Duration::ZERO,
        cycle_max: Duration::ZERO,
        cpu_p99_max: None,
        cycle_times: Vec::new(),
        cpu_times: Vec::new(),
        between_times: Vec::new(),
        collision: None,
        near_misses: 0,
        min_wall_gap_m: f64::INFINITY,
        min_dynamic_gap_m: None,
        recoveries: safenav::RecoveryCounts::default(),
        gave_up: false,
    };
    let params = NavigatorParams::paper_simulation(NavAlgorithm::Fusion, profile);
    let config = SimConfig {
        robot_radius_m: params.limits.radius_m,
        max_speed_m_s: params.limits.max_speed_m_s,
        max_omega_rad_s: params.limits.max_angular_speed_rad_s,
        control_period_s: params.dwa.control_period_s,
        // The soak only needs outcomes and checks: no animation data.
        max_recorded_predicted_poses: 0,
        // Near misses against the profile's margin, whether or not the navigator keeps it yet.
        clearance_margin_m: params.limits.clearance_margin_m,
        ..SimConfig::default()
    };
    let world = match World::new(s.grid.clone(), s.moving.clone()) {
        Ok(w) => w,
        Err(e) => return failed(format!("world: {e}")),
    };
    // --no-prior-map: the same grid with every cell free; the world keeps the obstacles.
    let empty;
    let map = if no_prior_map {
        let g = &s.grid;
        empty = match OccupancyGrid::new(g.width(), g.height(), g.resolution_m(), g.origin()) {
            Ok(m) => m,
            Err(e) => return failed(format!("empty map: {e}")),
        };
        &empty
    } else {
        &s.grid
    };
    let mut params = params;
    if let Some(u) = &mut params.unknown_space {
        u.blank_map = no_prior_map;
    }
    let mut nav = match Navigator::new(map, s.start, s.goal, params) {
        Ok(n) => n,
        Err(e) => return failed(format!("navigator: {e}")),
    };
    match simulate(&world, map, s.start, s.goal, &config, &mut nav) {
        Ok(r) => ProfileRun {
            outcome: Ok(r.outcome.name()),
            violations: audit_result(&r, &config, s.goal)
                .into_iter()
                .chain(audit_stuck(&r, params.recovery.is_some()))
                .collect(),
            recoveries: r.recoveries,
            gave_up: r.gave_up,
            cycle_p50: r.compute.p50,
            cycle_p99: r.compute.p99,
            cycle_max: r.compute.max,
            cpu_p99_max: r.compute_cpu.map(|c| (c.p99, c.max)),
            cycle_times: r.compute_times,
            cpu_times: r.compute_cpu_times,
            between_times: r.between_cycles_cpu_times,
            collision: r.collision,
            near_misses: r.near_misses,
            min_wall_gap_m: r.min_wall_gap_m,
            min_dynamic_gap_m: r.min_dynamic_gap_m,
        },
        Err(e) => failed(format!("simulate: {e}")),
    }
}

fn summarise(args: &SoakArgs, records: &[RunRecord], elapsed: Duration) -> SoakReport {
    let mut counts = [ProfileCounts::default(), ProfileCounts::default()];
    let mut p50s: [Vec<Duration>; 2] = [Vec::new(), Vec::new()];
    let mut all_wall: [Vec<Duration>; 2] = [Vec::new(), Vec::new()];
    let mut all_cpu: [PooledCpu; 2] = Default::default();
    let mut violations = Violations {
        count: 0,
        first: Vec::new(),
    };
    let mut first_errors = Vec::new();
    let mut layouts = [0usize; 3];
    let mut with_moving = 0;
    for rec in records {
        let s = match &rec.scenario {
            Ok(s) => s,
            Err(e) => {
                for c in &mut counts {
                    c.error += 1;
                }
                if first_errors.len() < FIRST_MESSAGES {
                    first_errors.push(format!("run {} (seed {}): {e}", rec.index, rec.seed));
                }
                continue;
            }
        };
        if let Some(k) = safenav::testing::MapLayout::ALL
            .iter()
            .position(|&l| l == s.layout)
        {
            layouts[k] += 1;
        }
        with_moving += usize::from(!s.moving.is_empty());
        for (k, (profile, pr)) in Profile::ALL.iter().zip(&rec.profiles).enumerate() {
            let c = &mut counts[k];
            let label = format!("run {} (seed {}, {profile})", rec.index, rec.seed);
            match &pr.outcome {
                Ok("reached") => c.reached += 1,
                Ok("collision") => c.collision += 1,
                Ok("stuck") => {
                    c.stuck += 1;
                    c.stuck_gave_up += usize::from(pr.gave_up);
                }
                Ok("timeout") => c.timeout += 1,
                Ok(_) => c.aborted += 1,
                Err(e) => {
                    c.error += 1;
                    if first_errors.len() < FIRST_MESSAGES {
                        first_errors.push(format!("{label}: {e}"));
                    }
                }
            }
            if let Some(col) = &pr.collision {
                match col.kind {
                    CollisionKind::MovingInto => {
                        c.moving_into += 1;
                        if c.first_moving_into.len() < FIRST_MESSAGES {
                            c.first_moving_into.push(format!(
                                "{label}: {:?} at {:.1} s, robot {:.2} m/s, obstacle {:.2} m/s",
                                col.with, col.t_s, col.robot_speed_m_s, col.obstacle_speed_m_s
                            ));
                        }
                    }
                    CollisionKind::HitAtRest => c.hit_at_rest += 1,
                }
            } else if pr.outcome.is_ok() {
                c.min_wall_gap_m = Some(
                    c.min_wall_gap_m
                        .map_or(pr.min_wall_gap_m, |m| m.min(pr.min_wall_gap_m)),
                );
                if let Some(g) = pr.min_dynamic_gap_m {
                    c.min_dynamic_gap_m = Some(c.min_dynamic_gap_m.map_or(g, |m| m.min(g)));
                }
            }
            c.near_misses += pr.near_misses;
            c.runs_with_near_misses += usize::from(pr.near_misses > 0);
            c.recoveries.back_up += pr.recoveries.back_up;
            c.recoveries.rotate += pr.recoveries.rotate;
            c.recoveries.replan += pr.recoveries.replan;
            c.runs_with_recoveries += usize::from(pr.recoveries.total() > 0);
            violations.count += pr.violations.len();
            for v in &pr.violations {
                if violations.first.len() < FIRST_MESSAGES {
                    violations.first.push(format!("{label}: {v}"));
                }
            }
            if pr.outcome.is_ok() {
                p50s[k].push(pr.cycle_p50);
                all_wall[k].extend_from_slice(&pr.cycle_times);
                all_cpu[k].add(&pr.cpu_times, &pr.between_times);
                c.cycle_ms_p99_max = c.cycle_ms_p99_max.max(ms(pr.cycle_p99));
                c.cycle_ms_max = c.cycle_ms_max.max(ms(pr.cycle_max));
                if let Some((p99, max)) = pr.cpu_p99_max {
                    c.cycle_cpu_ms_p99_max = max_ms(c.cycle_cpu_ms_p99_max, p99);
                    c.cycle_cpu_ms_max = max_ms(c.cycle_cpu_ms_max, max);
                }
            }
        }
    }
    for (k, (c, p)) in counts.iter_mut().zip(&mut p50s).enumerate() {
        p.sort_unstable();
        c.cycle_ms_p50_median = p.get(p.len() / 2).map_or(0.0, |&d| ms(d));
        c.cycle_ms_p99_all = pooled_p99_ms(&all_wall[k]);
        c.cycle_cpu_ms_p99_all = all_cpu[k].cycle_p99_ms();
        c.between_cycles = all_cpu[k].between_stats();
    }
    let [first, second] = counts;
    let (safenav, paper) = if Profile::ALL[0] == Profile::Safenav {
        (first, second)
    } else {
        (second, first)
    };
    SoakReport {
        runs: args.runs,
        seed: args.seed,
        algorithm: NavAlgorithm::Fusion.name(),
        prior_map: !args.no_prior_map,
        safenav,
        paper,
        invariant_violations: violations,
        first_errors,
        layouts,
        with_moving_obstacles: with_moving,
        elapsed_s: elapsed.as_secs_f64(),
    }
}

/// One profile's cycle times: pooled over every cycle, the worst run's p99, the largest; wall
/// clock and thread CPU time.
fn print_cycles(name: &str, c: &ProfileCounts) -> Result<()> {
    outln!(
        "cycles {name} (ms, wall / thread CPU): p99 of all {} / {}, worst run's p99 {:.3} / {}, max {:.3} / {}",
        optional_ms(c.cycle_ms_p99_all),
        optional_ms(c.cycle_cpu_ms_p99_all),
        c.cycle_ms_p99_max,
        optional_ms(c.cycle_cpu_ms_p99_max),
        c.cycle_ms_max,
        optional_ms(c.cycle_cpu_ms_max)
    )?;
    print_between(name, &c.between_cycles)
}

fn print_table(r: &SoakReport) -> Result<()> {
    outln!(
        "soak: {} random scenarios (seed {}){}, fusion in both profiles, {:.1} s",
        r.runs,
        r.seed,
        if r.prior_map {
            ""
        } else {
            ", no prior map (every obstacle unmapped)"
        },
        r.elapsed_s
    )?;
    outln!(
        "maps: {} rooms, {} walls, {} blocks; {} with moving obstacles",
        r.layouts[0],
        r.layouts[1],
        r.layouts[2],
        r.with_moving_obstacles
    )?;
    outln!(
        "{:<8} {:>8} {:>9} {:>6} {:>8} {:>8} {:>6} {:>10} {:>10} {:>10}",
        "profile",
        "reached",
        "collision",
        "stuck",
        "timeout",
        "aborted",
        "error",
        "p50 ms",
        "p99 max",
        "max ms"
    )?;
    for (name, c) in [("safenav", &r.safenav), ("paper", &r.paper)] {
        outln!(
            "{:<8} {:>8} {:>9} {:>6} {:>8} {:>8} {:>6} {:>10.3} {:>10.3} {:>10.3}",
            name,
            c.reached,
            c.collision,
            c.stuck,
            c.timeout,
            c.aborted,
            c.error,
            c.cycle_ms_p50_median,
            c.cycle_ms_p99_max,
            c.cycle_ms_max
        )?;
    }
    for (name, c) in [("safenav", &r.safenav), ("paper", &r.paper)] {
        print_cycles(name, c)?;
    }
    outln!(
        "{:<8} {:>11} {:>11} {:>11} {:>14} {:>12} {:>12}",
        "profile",
        "moving_into",
        "hit_at_rest",
        "near_misses",
        "runs w/ misses",
        "min wall gap",
        "min dyn gap"
    )?;
    let gap = |g: Option<f64>| g.map_or_else(|| "-".to_string(), |g| format!("{g:.3}"));
    for (name, c) in [("safenav", &r.safenav), ("paper", &r.paper)] {
        outln!(
            "{:<8} {:>11} {:>11} {:>11} {:>14} {:>12} {:>12}",
            name,
            c.moving_into,
            c.hit_at_rest,
            c.near_misses,
            c.runs_with_near_misses,
            gap(c.min_wall_gap_m),
            gap(c.min_dynamic_gap_m)
        )?;
        for m in &c.first_moving_into {
            outln!("  moving_into: {m}")?;
        }
    }
    for (name, c) in [("safenav", &r.safenav), ("paper", &r.paper)] {
        let k = c.recoveries;
        if c.stuck > 0 || k.total() > 0 {
            outln!(
                "{name}: stuck {} (navigator gave up after every recovery: {}); recoveries in {} runs: back-up {}, rotate {}, replan {}",
                c.stuck,
                c.stuck_gave_up,
                c.runs_with_recoveries,
                k.back_up,
                k.rotate,
                k.replan
            )?;
        }
    }
    outln!("invariant violations: {}", r.invariant_violations.count)?;
    for v in &r.invariant_violations.first {
        outln!("  {v}")?;
    }
    for e in &r.first_errors {
        outln!("  error: {e}")?;
    }
    Ok(())
}
