//! `safenav bench maps`: random start/goal pairs on real maps (ROS map_server, Moving AI), every
//! global planner and every fused navigator in both profiles; the same report, CSVs and figures
//! as `bench paper`. Each map is one table row group; the pairs are its runs.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, anyhow, bail};
use clap::Args;
use safenav::{Cell, ClearanceMap, Point2, Pose2, Profile};
use safenav_io::{
    DwaOverrides, LoadedMap, MapFormat, MapLoadOptions, RobotSpec, RunOutput, Scenario,
    SimulationSpec, load_map,
};

use super::algorithms::Algorithm;
use super::claims::{self, Check, Claim, Relation};
use super::csv::write_csvs;
use super::execute::{Case, Detail, execute};
use super::figures::{plan_panels, run_panels};
use super::jobs::{default_jobs, run_parallel};
use super::pairs::{PairBounds, draw_pair};
use super::record::sort_records;
use super::report::{self, Metric};
use safenav::testing::run_seed;

#[derive(Debug, Args)]
#[command(
    after_help = "Example:\n  safenav bench maps --map ../shared/data/ros/TenByTen.yaml --pairs 10 --out out/bench-maps"
)]
pub struct MapsArgs {
    /// Map files (ROS .yaml, Moving AI .map, .png, .pgm, ASCII); one or more.
    #[arg(long = "map", value_name = "FILE", num_args = 1.., required = true)]
    pub maps: Vec<PathBuf>,
    /// Random start/goal pairs per map.
    #[arg(long, default_value_t = 10)]
    pub pairs: usize,
    /// Base seed; pair i of map m uses a seed derived from (seed, m, i).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Worker threads [default: the available cores]. Results do not depend on it.
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Output directory (report.md, maps.csv, maps-timing.csv, figures).
    #[arg(long, value_name = "DIR", default_value = "out/bench-maps")]
    pub out: PathBuf,
    /// Cell size (m) of maps that do not give their own (Moving AI, PNG, ASCII): the paper's
    /// 0.2 m by default, so the paper's robot and DWA fit the grid.
    #[arg(long, value_name = "M", default_value_t = 0.2)]
    pub resolution: f64,
    /// Robot disc radius (m); start and goal keep at least this clearance.
    #[arg(long, value_name = "M", default_value_t = 0.1)]
    pub robot_radius: f64,
    /// Safety distance L (m).
    #[arg(long, value_name = "M", default_value_t = 0.2)]
    pub safety_distance: f64,
    /// Smallest straight-line start-goal distance (m).
    #[arg(long, value_name = "M", default_value_t = 2.0)]
    pub min_distance: f64,
    /// Largest straight-line start-goal distance (m): keeps a simulated run short.
    #[arg(long, value_name = "M", default_value_t = 10.0)]
    pub max_distance: f64,
    /// Simulated time limit of a navigator run (s); past it the run is a timeout.
    #[arg(long, value_name = "S", default_value_t = 60.0)]
    pub max_sim_time: f64,
    /// Hand the navigators an empty map of the same size: every occupied or unknown cell of
    /// the map is an unmapped obstacle, learnt only by sensing (2 m sensor range). Only the
    /// navigators run (a global planner alone has nothing to plan around).
    #[arg(long)]
    pub no_prior_map: bool,
}

/// The algorithms of `bench maps`, in table order: the navigators only with no prior map.
fn algorithms(no_prior_map: bool) -> Vec<Algorithm> {
    use Algorithm::*;
    if no_prior_map {
        return vec![AstarDwa, AcApf, Fusion];
    }
    vec![
        TraditionalAstar,
        ImprovedAstar,
        Rrt,
        AntColony,
        AstarDwa,
        AcApf,
        Fusion,
    ]
}

/// The paper's general claims, carried over to real maps.
fn map_claims() -> Vec<Claim> {
    use Algorithm::*;
    use Metric::*;
    use Relation::*;
    vec![
        Claim::compare(
            "Improved A*'s path is farther from obstacles than traditional A*'s (Table 1).",
            Dno,
            ImprovedAstar,
            Higher,
            TraditionalAstar,
        ),
        Claim::compare(
            "Improved A* has fewer turning nodes than traditional A* (Fig. 5).",
            Turns,
            ImprovedAstar,
            Lower,
            TraditionalAstar,
        ),
        Claim::all_succeed(
            "Every fused algorithm reaches the goal (Tables 3-4).",
            &[AstarDwa, AcApf, Fusion],
        ),
        Claim::compare(
            "The fusion's path is farther from obstacles than A*-DWA's (Tables 3-4).",
            Dno,
            Fusion,
            Higher,
            AstarDwa,
        ),
        Claim::compare(
            "The fusion's path is farther from obstacles than AC-APF's (Tables 3-4).",
            Dno,
            Fusion,
            Higher,
            AcApf,
        ),
    ]
}

fn check_positive(flag: &str, v: f64) -> Result<()> {
    if !(v.is_finite() && v > 0.0) {
        bail!("{flag} {v}: must be a finite number > 0");
    }
    Ok(())
}

fn validate(args: &MapsArgs) -> Result<()> {
    if args.pairs == 0 {
        bail!("--pairs 0: must be at least 1");
    }
    if args.jobs == Some(0) {
        bail!("--jobs 0: must be at least 1");
    }
    check_positive("--resolution", args.resolution)?;
    check_positive("--robot-radius", args.robot_radius)?;
    check_positive("--safety-distance", args.safety_distance)?;
    check_positive("--max-distance", args.max_distance)?;
    check_positive("--max-sim-time", args.max_sim_time)?;
    if !(args.min_distance.is_finite() && args.min_distance >= 0.0) {
        bail!(
            "--min-distance {}: must be a finite number >= 0",
            args.min_distance
        );
    }
    if args.min_distance > args.max_distance {
        bail!(
            "--min-distance {} is larger than --max-distance {}",
            args.min_distance,
            args.max_distance
        );
    }
    Ok(())
}

/// A map's label: its file name.
fn label(path: &Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

fn load(path: &Path, resolution_m: f64) -> Result<LoadedMap> {
    if !path.exists() {
        bail!("--map {}: no such file", path.display());
    }
    // A ROS map carries its own resolution; --resolution is for the formats that do not.
    let own = MapFormat::from_path(path) == Some(MapFormat::Ros);
    let options = MapLoadOptions {
        resolution_m: (!own).then_some(resolution_m),
        read_limits: crate::input::read_limits(),
        ..MapLoadOptions::default()
    };
    load_map(path, &options).with_context(|| format!("--map {}", path.display()))
}

/// A scenario of one pair: the map as the world, no moving obstacle, the paper's robot.
fn pair_scenario(
    map: &LoadedMap,
    name: &str,
    start: Cell,
    goal: Cell,
    args: &MapsArgs,
) -> Scenario {
    let grid = &map.grid;
    let s = grid.world_from_cell(start);
    let g = grid.world_from_cell(goal);
    // --no-prior-map: the navigator's map is all free; the world is the map's obstacles.
    let (prior, unmapped_cells) = if args.no_prior_map {
        let mut empty = map.clone();
        let blocked: Vec<Cell> = (0..grid.len())
            .map(|i| grid.cell_at(i))
            .filter(|&c| grid.is_blocked(c))
            .collect();
        for &c in &blocked {
            // In bounds: the cells come from this grid.
            let _ = empty.grid.set(c, safenav::CellState::Free);
        }
        (empty, blocked)
    } else {
        (map.clone(), Vec::new())
    };
    Scenario {
        name: name.to_string(),
        description: format!("random pair on {name}"),
        map: prior,
        map_blank: args.no_prior_map,
        // Facing the goal: the benchmark measures planning, not an initial turn on the spot.
        start: Pose2::new(s.x, s.y, (g.y - s.y).atan2(g.x - s.x)),
        start_cell: start,
        goal: g,
        goal_cell: goal,
        robot_radius_m: args.robot_radius,
        safety_distance_m: args.safety_distance,
        robot: RobotSpec::default(),
        dwa: DwaOverrides::default(),
        simulation: SimulationSpec {
            max_time_s: Some(args.max_sim_time),
            ..SimulationSpec::default()
        },
        moving_obstacles: Vec::new(),
        random_moving_obstacles: 0,
        unmapped_cells,
        source: map.source.clone(),
    }
}

struct MapData {
    label: String,
    clearance: ClearanceMap,
    pairs: Vec<Scenario>,
}

pub fn run(args: &MapsArgs) -> Result<()> {
    validate(args)?;
    let jobs = args.jobs.unwrap_or_else(default_jobs);
    let started = Instant::now();
    let bounds = PairBounds {
        robot_radius_m: args.robot_radius,
        min_distance_m: args.min_distance,
        max_distance_m: args.max_distance,
    };
    let mut maps = Vec::new();
    for (m, path) in args.maps.iter().enumerate() {
        let map = load(path, args.resolution)?;
        let clearance = ClearanceMap::new(&map.grid);
        let name = label(path);
        let mut pairs = Vec::new();
        for i in 0..args.pairs {
            let (s, g) = draw_pair(&map.grid, &clearance, bounds, run_seed(args.seed, m as u64), i as u64)
                .ok_or_else(|| {
                    anyhow!(
                        "--map {}: no two connected cells with clearance >= {} m between {} and {} m apart",
                        path.display(),
                        args.robot_radius,
                        args.min_distance,
                        args.max_distance
                    )
                })?;
            pairs.push(pair_scenario(&map, &name, s, g, args));
        }
        maps.push(MapData {
            label: name,
            clearance,
            pairs,
        });
    }
    let algorithms = algorithms(args.no_prior_map);
    let mut cases = Vec::new();
    for (m, data) in maps.iter().enumerate() {
        for profile in Profile::ALL {
            for &algorithm in &algorithms {
                for (i, scenario) in data.pairs.iter().enumerate() {
                    cases.push(Case {
                        experiment: "maps",
                        scenario_index: m,
                        scenario,
                        clearance: &data.clearance,
                        profile,
                        algorithm,
                        run: i,
                        seed: run_seed(run_seed(args.seed, m as u64), i as u64),
                        moving_obstacles: false,
                        keep_detail: i == 0,
                    });
                }
            }
        }
    }
    let finished = run_parallel(&cases, jobs, "bench maps", execute)?;
    let mut records = Vec::with_capacity(finished.len());
    let mut details = HashMap::new();
    for f in finished {
        let r = &f.record;
        if let Some(d) = f.detail {
            details.insert((r.scenario_index, r.profile, r.algorithm), d);
        }
        records.push(f.record);
    }
    sort_records(&mut records);
    crate::output::create_out_dir(&args.out)?;
    let csvs = write_csvs(&args.out, "maps", &records)?;
    let rows = report::rows(&records, &algorithms);

    let mut figures = Vec::new();
    for (m, data) in maps.iter().enumerate() {
        let scenario = &data.pairs[0];
        for profile in Profile::ALL {
            let title = format!("{} pair 0 ({profile})", data.label);
            let mut plans: Vec<(Algorithm, &[Point2])> = Vec::new();
            let mut runs: Vec<(Algorithm, &RunOutput)> = Vec::new();
            for &a in &algorithms {
                match details.get(&(m, profile, a)) {
                    Some(Detail::Plan(points)) => plans.push((a, points)),
                    Some(Detail::Run(out)) => runs.push((a, out)),
                    None => {}
                }
            }
            let stem = format!("maps-{}-{profile}", stem_of(&data.label));
            figures.extend(plan_panels(
                &args.out,
                &format!("{stem}-plans"),
                scenario,
                &title,
                &plans,
            )?);
            figures.extend(run_panels(
                &args.out,
                &format!("{stem}-runs"),
                scenario,
                &title,
                &runs,
            )?);
        }
    }

    let elapsed_s = started.elapsed().as_secs_f64();
    let map_flags: String = args
        .maps
        .iter()
        .map(|p| format!(" --map {}", p.display()))
        .collect();
    let jobs_flag = args
        .jobs
        .map_or_else(String::new, |j| format!(" --jobs {j}"));
    let mut page = format!(
        "# safenav benchmark: real maps\n\n\
         - command: `safenav bench maps{map_flags} --pairs {} --seed {}{jobs_flag}{} --out {}`\n\
         - date: {}\n\
         - machine: {jobs} worker thread(s) on {} available core(s), {}/{}\n\
         - wall time: {elapsed_s:.1} s for {} runs\n\n\
         Each map gets {} random start/goal pairs (connected free cells with clearance >= {} m, \
         {}-{} m apart, seeded); every algorithm in both profiles plans or drives each pair. \
         Navigators drive on the map as the world, without moving obstacles, for at most {} s \
         of simulated time{}; robot radius {} m, safety distance {} m, cells of {} m where the \
         map gives none. `maps.csv` is byte-identical whatever `--jobs`; times are in \
         `maps-timing.csv`.\n\n",
        args.pairs,
        args.seed,
        if args.no_prior_map {
            " --no-prior-map"
        } else {
            ""
        },
        args.out.display(),
        report::utc_now(),
        default_jobs(),
        std::env::consts::OS,
        std::env::consts::ARCH,
        records.len(),
        args.pairs,
        args.robot_radius,
        args.min_distance,
        args.max_distance,
        args.max_sim_time,
        if args.no_prior_map {
            " (`--no-prior-map`: the navigators start from an empty map and learn every \
             obstacle by sensing; only navigators run)"
        } else {
            ""
        },
        args.robot_radius,
        args.safety_distance,
        args.resolution,
    );
    page += &report::table(&rows);
    page.push('\n');
    page += report::COLUMNS_NOTE;
    page += "\n\n";
    // Only the claims whose algorithms ran (the navigators, with no prior map).
    let claims: Vec<Claim> = map_claims()
        .into_iter()
        .filter(|c| match &c.check {
            Check::Compare { a, b, .. } => algorithms.contains(a) && algorithms.contains(b),
            Check::AllSucceed(list) => list.iter().all(|x| algorithms.contains(x)),
        })
        .collect();
    page += &claims::markdown(&claims, &rows);
    let _ = writeln!(
        page,
        "\nEvery run: [maps.csv](maps.csv); wall-clock times: [maps-timing.csv](maps-timing.csv).\n"
    );
    page += &report::figure_links(&args.out, &figures);
    let report_path = args.out.join("report.md");
    crate::output::write_output(&report_path, page)?;
    outln!(
        "bench maps: {} runs on {} map(s) in {elapsed_s:.1} s on {jobs} thread(s)",
        records.len(),
        maps.len()
    )?;
    outln!("report: {}", report_path.display())?;
    outln!("runs: {}", csvs[0].display())?;
    Ok(())
}

/// A file-name-safe stem of a map label.
fn stem_of(label: &str) -> String {
    label
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}
