//! `safenav bench paper`: every experiment of the paper (Tables 1-4, Figs. 5-12) on the built-in
//! scenarios, in both profiles, each stochastic run `--runs` times; `report.md`, one CSV per
//! experiment (plus its timing CSV) and the figures.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Result, bail};
use clap::Args;
use safenav::{ClearanceMap, Point2, Profile};
use safenav_io::{RunOutput, Scenario, load_builtin_scenario};

use super::algorithms::{Algorithm, Kind};
use super::claims::{self, Claim, Relation};
use super::csv::write_csvs;
use super::execute::{Case, Detail, execute};
use super::figures::{plan_panels, run_panels};
use super::jobs::{default_jobs, run_parallel};
use super::record::{RunRecord, sort_records};
use super::report::{self, Metric};
use safenav::testing::run_seed;

#[derive(Debug, Args)]
#[command(after_help = "Example:\n  safenav bench paper --runs 10 --seed 1 --out out/bench-paper")]
pub struct PaperArgs {
    /// Runs of each stochastic experiment (random moving obstacle, random planners).
    #[arg(long, default_value_t = 10)]
    pub runs: usize,
    /// Base seed; run i uses a seed derived from (seed, i).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Worker threads [default: the available cores]. Results do not depend on it.
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Output directory (report.md, CSVs, figures).
    #[arg(long, value_name = "DIR", default_value = "out/bench-paper")]
    pub out: PathBuf,
}

/// One experiment of the paper.
struct Experiment {
    id: &'static str,
    /// File stem of its CSVs.
    stem: &'static str,
    title: &'static str,
    /// The paper's numbers and setting, quoted under the title.
    paper: &'static str,
    /// Built-in scenarios, each with the name of its figure in the paper.
    scenarios: &'static [(&'static str, &'static str)],
    algorithms: Vec<Algorithm>,
    /// Whether the scenarios' random moving obstacle is simulated.
    moving_obstacles: bool,
    claims: Vec<Claim>,
}

impl Experiment {
    /// Runs per algorithm: `runs` when anything in it is random, else one.
    fn runs_of(&self, algorithm: Algorithm, runs: usize) -> usize {
        let random_world = self.moving_obstacles && matches!(algorithm.kind(), Kind::Navigator(_));
        if algorithm.is_stochastic() || random_world {
            runs
        } else {
            1
        }
    }
}

fn experiments() -> Vec<Experiment> {
    use Algorithm::*;
    use Metric::*;
    use Relation::*;
    vec![
        Experiment {
            id: "e1",
            stem: "e1-table1",
            title: "E1 — Table 1 / Fig. 5: traditional vs improved A*, with the ablation",
            paper: "Paper (20 x 20 grid of 0.2 m): traditional A* 3.91 m, DNO 0 m, 3.63 s; improved A* \
                    5.18 m, DNO 0.20 m, 2.69 s. Fig. 5: (a) traditional, (b) + key turning nodes, \
                    (c) + safety distance matrix, (d) improved A*. Deterministic: one run each.",
            scenarios: &[("paper-20", "fig5")],
            algorithms: vec![
                TraditionalAstar,
                AstarKeyNodes,
                AstarSafetyMatrix,
                ImprovedAstar,
            ],
            moving_obstacles: false,
            claims: vec![
                Claim::compare(
                    "Improved A*'s path is longer than traditional A*'s (5.18 vs 3.91 m).",
                    PathLength,
                    ImprovedAstar,
                    Higher,
                    TraditionalAstar,
                ),
                Claim::compare(
                    "Improved A*'s path is farther from obstacles (DNO 0.20 vs 0 m).",
                    Dno,
                    ImprovedAstar,
                    Higher,
                    TraditionalAstar,
                ),
                Claim::compare(
                    "Improved A* searches faster than traditional A* (2.69 vs 3.63 s).",
                    PlanningTime,
                    ImprovedAstar,
                    Lower,
                    TraditionalAstar,
                ),
                Claim::compare(
                    "Key turning node extraction removes redundant turning nodes (Fig. 5b vs 5a).",
                    Turns,
                    AstarKeyNodes,
                    Lower,
                    TraditionalAstar,
                ),
                Claim::compare(
                    "The safety distance matrix moves the path away from obstacles (Fig. 5c vs 5a).",
                    Dno,
                    AstarSafetyMatrix,
                    Higher,
                    TraditionalAstar,
                ),
                Claim::compare(
                    "Improved A* has fewer turning nodes than traditional A* (Fig. 5d vs 5a).",
                    Turns,
                    ImprovedAstar,
                    Lower,
                    TraditionalAstar,
                ),
            ],
        },
        Experiment {
            id: "e2",
            stem: "e2-table2",
            title: "E2 — Table 2 / Figs. 6-7: RRT, ant colony and improved A*",
            paper: "Paper (30 x 30 grids of 0.2 m, 10 runs averaged). Scenario 1: RRT 11.48 m, DNO 0.1 m, \
                    4.26 s; ant colony 9.59 m, 0 m, 5.34 s; improved A* 9.37 m, 0.14 m, 5.09 s. Scenario \
                    2: RRT 10.64 m, 0.1 m, 2.52 s; ant colony 13.58 m, 0 m, 3.56 s; improved A* 9.75 m, \
                    0.13 m, 3.44 s. Here scenario 1 is paper-30a (Fig. 6), scenario 2 paper-30b (Fig. 7).",
            scenarios: &[("paper-30a", "fig6"), ("paper-30b", "fig7")],
            algorithms: vec![Rrt, AntColony, ImprovedAstar],
            moving_obstacles: false,
            claims: vec![
                Claim::all_succeed(
                    "Every planner finds a path from the start to the goal.",
                    &[Rrt, AntColony, ImprovedAstar],
                ),
                Claim::compare(
                    "RRT's path is longer than improved A*'s (11.48 vs 9.37, 10.64 vs 9.75 m).",
                    PathLength,
                    Rrt,
                    Higher,
                    ImprovedAstar,
                ),
                Claim::compare(
                    "Ant colony's path is longer than improved A*'s (9.59 vs 9.37, 13.58 vs 9.75 m).",
                    PathLength,
                    AntColony,
                    Higher,
                    ImprovedAstar,
                ),
                Claim::compare(
                    "Improved A*'s path is farther from obstacles than RRT's (DNO 0.14 vs 0.1, 0.13 vs 0.1 m).",
                    Dno,
                    ImprovedAstar,
                    Higher,
                    Rrt,
                ),
                Claim::compare(
                    "Improved A*'s path is farther from obstacles than ant colony's (DNO 0.14 vs 0, 0.13 vs 0 m).",
                    Dno,
                    ImprovedAstar,
                    Higher,
                    AntColony,
                ),
                Claim::compare(
                    "RRT searches faster than improved A* (4.26 vs 5.09, 2.52 vs 3.44 s).",
                    PlanningTime,
                    Rrt,
                    Lower,
                    ImprovedAstar,
                ),
                Claim::compare(
                    "RRT searches faster than ant colony (4.26 vs 5.34, 2.52 vs 3.56 s).",
                    PlanningTime,
                    Rrt,
                    Lower,
                    AntColony,
                ),
                Claim::compare(
                    "Improved A* searches faster than ant colony (5.09 vs 5.34, 3.44 vs 3.56 s).",
                    PlanningTime,
                    ImprovedAstar,
                    Lower,
                    AntColony,
                ),
                Claim::compare(
                    "RRT's path has more turning nodes than improved A*'s (Figs. 6-7).",
                    Turns,
                    Rrt,
                    Higher,
                    ImprovedAstar,
                ),
            ],
        },
        Experiment {
            id: "e3",
            stem: "e3-fig8",
            title: "E3 — Fig. 8: traditional DWA vs improved DWA",
            paper: "Paper (20 x 20 grid of 0.2 m, DWA straight at the goal, no moving obstacle): \
                    traditional DWA 6.25 m, improved DWA 5.37 m (0.88 m or 14.1% shorter); both reach \
                    the goal. Deterministic: one run each. Here on paper-20 (walls) and \
                    paper-20-open (blocks only).",
            // paper-20's walls leave a local planner alone in front of a wall; paper-20-open
            // has only blocks beside the direct line, as the paper's Fig. 8 needs.
            scenarios: &[("paper-20", "fig8"), ("paper-20-open", "fig8")],
            algorithms: vec![Dwa, ImprovedDwa],
            moving_obstacles: false,
            claims: vec![
                Claim::all_succeed(
                    "Both DWAs bring the robot to the goal.",
                    &[Dwa, ImprovedDwa],
                ),
                Claim::compare(
                    "Improved DWA's path is 14.1% shorter than DWA's (5.37 vs 6.25 m).",
                    PathLength,
                    ImprovedDwa,
                    Lower,
                    Dwa,
                ),
            ],
        },
        Experiment {
            id: "e4",
            stem: "e4-tables3-4",
            title: "E4 — Tables 3-4 / Figs. 10-12: A*-DWA, AC-APF and the fusion with a moving obstacle",
            paper: "Paper, Table 3 (paper-20 here, Fig. 10): A*-DWA 5.26 m, DNO 0.02 m, 3.16 s; AC-APF \
                    6.53 m, 0.05 m, 3.49 s; fusion 4.95 m, 0.07 m, 3.05 s. Table 4, scenario 3 \
                    (paper-30c, Fig. 11): A*-DWA 10.35 m, 0.04 m, 5.83 s; AC-APF 9.97 m, 0.01 m, 5.26 s; \
                    fusion 9.46 m, 0.08 m, 4.57 s. Scenario 4 (paper-40, Fig. 12): A*-DWA 15.37 m, 0 m, \
                    7.74 s; AC-APF 14.69 m, 0 m, 6.81 s; fusion 12.13 m, 0.09 m, 6.25 s. One moving \
                    obstacle placed at random across the path in each run (the same one for every \
                    algorithm of a run).",
            scenarios: &[
                ("paper-20", "fig10"),
                ("paper-30c", "fig11"),
                ("paper-40", "fig12"),
            ],
            algorithms: vec![AstarDwa, AcApf, Fusion],
            moving_obstacles: true,
            claims: vec![
                Claim::all_succeed(
                    "Every fused algorithm reaches the goal and avoids the moving obstacle.",
                    &[AstarDwa, AcApf, Fusion],
                ),
                Claim::compare(
                    "The fusion's path is shorter than A*-DWA's (4.95 vs 5.26, 9.46 vs 10.35, 12.13 vs 15.37 m).",
                    PathLength,
                    Fusion,
                    Lower,
                    AstarDwa,
                ),
                Claim::compare(
                    "The fusion's path is farther from obstacles than A*-DWA's (DNO 0.07 vs 0.02, 0.08 vs 0.04, 0.09 vs 0 m).",
                    Dno,
                    Fusion,
                    Higher,
                    AstarDwa,
                ),
                Claim::compare(
                    "The fusion plans faster than A*-DWA (3.05 vs 3.16, 4.57 vs 5.83, 6.25 vs 7.74 s).",
                    PlanningTime,
                    Fusion,
                    Lower,
                    AstarDwa,
                ),
                Claim::compare(
                    "The fusion's path is shorter than AC-APF's (4.95 vs 6.53, 9.46 vs 9.97, 12.13 vs 14.69 m).",
                    PathLength,
                    Fusion,
                    Lower,
                    AcApf,
                ),
                Claim::compare(
                    "The fusion's path is farther from obstacles than AC-APF's (DNO 0.07 vs 0.05, 0.08 vs 0.01, 0.09 vs 0 m).",
                    Dno,
                    Fusion,
                    Higher,
                    AcApf,
                ),
                Claim::compare(
                    "The fusion plans faster than AC-APF (3.05 vs 3.49, 4.57 vs 5.26, 6.25 vs 6.81 s).",
                    PlanningTime,
                    Fusion,
                    Lower,
                    AcApf,
                ),
            ],
        },
    ]
}

/// A loaded built-in scenario and the exact clearance of its map.
struct Loaded {
    scenario: Scenario,
    clearance: ClearanceMap,
}

pub fn run(args: &PaperArgs) -> Result<()> {
    if args.runs == 0 {
        bail!("--runs 0: must be at least 1");
    }
    let jobs = args.jobs.unwrap_or_else(default_jobs);
    if jobs == 0 {
        bail!("--jobs 0: must be at least 1");
    }
    let started = Instant::now();
    let experiments = experiments();
    let mut loaded: HashMap<&str, Loaded> = HashMap::new();
    for e in &experiments {
        for (name, _) in e.scenarios {
            if !loaded.contains_key(name) {
                let scenario = load_builtin_scenario(name)?;
                let clearance = ClearanceMap::new(&scenario.map.grid);
                loaded.insert(
                    name,
                    Loaded {
                        scenario,
                        clearance,
                    },
                );
            }
        }
    }
    let mut cases = Vec::new();
    for e in &experiments {
        for (index, (name, _)) in e.scenarios.iter().enumerate() {
            let l = &loaded[name];
            for profile in Profile::ALL {
                for &algorithm in &e.algorithms {
                    for run in 0..e.runs_of(algorithm, args.runs) {
                        cases.push(Case {
                            experiment: e.id,
                            scenario_index: index,
                            scenario: &l.scenario,
                            clearance: &l.clearance,
                            profile,
                            algorithm,
                            run,
                            seed: run_seed(args.seed, run as u64),
                            moving_obstacles: e.moving_obstacles,
                            keep_detail: run == 0,
                        });
                    }
                }
            }
        }
    }
    let finished = run_parallel(&cases, jobs, "bench paper", execute)?;
    let mut records: Vec<RunRecord> = Vec::with_capacity(finished.len());
    let mut details = HashMap::new();
    for f in finished {
        let r = &f.record;
        if let Some(d) = f.detail {
            details.insert((r.experiment, r.scenario_index, r.profile, r.algorithm), d);
        }
        records.push(f.record);
    }
    sort_records(&mut records);
    crate::output::create_out_dir(&args.out)?;

    let mut body = String::new();
    let mut verdicts = (0usize, 0usize, 0usize);
    for e in &experiments {
        let mine: Vec<RunRecord> = records
            .iter()
            .filter(|r| r.experiment == e.id)
            .cloned()
            .collect();
        let csvs = write_csvs(&args.out, e.stem, &mine)?;
        let rows = report::rows(&mine, &e.algorithms);
        let _ = writeln!(body, "## {}\n\n{}\n", e.title, e.paper);
        body += &report::table(&rows);
        body.push('\n');
        body += report::COLUMNS_NOTE;
        body += "\n\n";
        body += &claims::markdown(&e.claims, &rows);
        for claim in &e.claims {
            for f in claims::evaluate(claim, &rows) {
                match f.verdict {
                    claims::Verdict::Reproduced => verdicts.0 += 1,
                    claims::Verdict::NotReproduced => verdicts.1 += 1,
                    claims::Verdict::NotMeasurable => verdicts.2 += 1,
                }
            }
        }
        let _ = writeln!(
            body,
            "\nEvery run: [{}]({}); wall-clock times: [{}]({}).\n",
            file_name(&csvs[0]),
            file_name(&csvs[0]),
            file_name(&csvs[1]),
            file_name(&csvs[1])
        );
        let files = experiment_figures(e, &loaded, &details, &args.out)?;
        body += &report::figure_links(&args.out, &files);
        body.push('\n');
    }
    let elapsed_s = started.elapsed().as_secs_f64();
    let jobs_flag = args
        .jobs
        .map_or_else(String::new, |j| format!(" --jobs {j}"));
    let mut page = format!(
        "# safenav benchmark: the paper's experiments\n\n\
         - command: `safenav bench paper --runs {} --seed {}{jobs_flag} --out {}`\n\
         - date: {}\n\
         - machine: {} worker thread(s) on {} available core(s), {}/{}\n\
         - wall time: {elapsed_s:.1} s for {} runs\n\n",
        args.runs,
        args.seed,
        args.out.display(),
        report::utc_now(),
        jobs,
        default_jobs(),
        std::env::consts::OS,
        std::env::consts::ARCH,
        records.len(),
    );
    page += "Both profiles: `paper` (the paper read literally) and `safenav` (our reading, the \
             default); see docs/paper-notes.md. Run i of every algorithm uses the seed derived \
             from (base seed, i), so all algorithms of a run meet the same random moving \
             obstacle; a simulated row's `seed` replays it alone with `safenav simulate \
             --scenario builtin:NAME --algorithm ALG --profile P --seed SEED` (add \
             `--static-only` for E3). The CSVs `eN-*.csv` are byte-identical for a given `--runs` and `--seed`, \
             whatever `--jobs`; only the `*-timing.csv` files, the planning-time column and the \
             verdicts of claims about time change between invocations.\n\n";
    let _ = writeln!(
        page,
        "Verdicts over all experiments: {} reproduced, {} not reproduced, {} not measurable.\n",
        verdicts.0, verdicts.1, verdicts.2
    );
    page += &body;
    let report_path = args.out.join("report.md");
    crate::output::write_output(&report_path, page)?;
    outln!(
        "bench paper: {} runs in {elapsed_s:.1} s on {jobs} thread(s); claims: {} reproduced, {} not reproduced, {} not measurable",
        records.len(),
        verdicts.0,
        verdicts.1,
        verdicts.2
    )?;
    outln!("report: {}", report_path.display())?;
    Ok(())
}

fn file_name(p: &Path) -> String {
    p.file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
}

/// The figures of one experiment: per scenario and profile, one panel per algorithm (its first
/// run).
fn experiment_figures(
    e: &Experiment,
    loaded: &HashMap<&str, Loaded>,
    details: &HashMap<(&'static str, usize, Profile, Algorithm), Detail>,
    dir: &Path,
) -> Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    for (index, (name, figure)) in e.scenarios.iter().enumerate() {
        let scenario = &loaded[name].scenario;
        for profile in Profile::ALL {
            let stem = format!("{}-{figure}-{name}-{profile}", e.id);
            let title = format!("{name} ({profile})");
            let mut plans: Vec<(Algorithm, &[Point2])> = Vec::new();
            let mut runs: Vec<(Algorithm, &RunOutput)> = Vec::new();
            for &a in &e.algorithms {
                match details.get(&(e.id, index, profile, a)) {
                    Some(Detail::Plan(points)) => plans.push((a, points)),
                    Some(Detail::Run(out)) => runs.push((a, out)),
                    None => {}
                }
            }
            if !plans.is_empty() {
                files.extend(plan_panels(dir, &stem, scenario, &title, &plans)?);
            } else if !runs.is_empty() {
                files.extend(run_panels(dir, &stem, scenario, &title, &runs)?);
            }
        }
    }
    Ok(files)
}
