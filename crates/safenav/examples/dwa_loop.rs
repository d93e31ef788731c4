//! The DWA cycle outside criterion, two modes:
//!
//! - `cargo run --release -p safenav --example dwa_loop -- loop PARAMS PROFILE STATE SECONDS`
//!   runs one benchmark case (`benches/local_planning.rs`: PARAMS `samples_20x20` or
//!   `paper_parameters`, PROFILE `paper` or `safenav`, STATE `approach` or `cruise`) in a loop,
//!   for `perf record`, and prints the time per cycle;
//! - `... -- paced PARAMS PROFILE STATE CYCLES PERIOD_MS` runs the case as a robot's control loop
//!   does, one cycle every PERIOD_MS, and prints the distribution of the cycle times;
//! - `... -- clutter SECONDS` runs the eight cycles of the clutter scene (the slow cycles of the
//!   no-prior-map clutter runs: the robot threading gaps, nearly every sample admissible) in a
//!   loop and prints the time per cycle and each cycle's admissible count;
//! - `cargo run --release -p safenav --example dwa_loop -- digest [CYCLES]` runs thousands of
//!   random cycles (several maps, both profiles, both samplings, robots that may reverse and keep
//!   a margin, moving obstacles that appear, vanish or are hypothetical) and prints one line per
//!   case with a digest of every output: the command, the cycle summary, the predicted
//!   trajectory and every sample record, bit for bit (`{:?}` of an `f64` round-trips). A speed
//!   change is exact when the outputs before and after are identical (`diff`).

#[path = "../benches/common/dwa_scene.rs"]
mod dwa_scene;

use std::fmt::Write as _;
use std::time::Instant;

use safenav::{
    Cell, CellState, ClearanceMap, Dwa, DwaParams, DynamicObstacle, LocalPlanner, LocalRequest,
    ObstacleShape, ObstacleView, OccupancyGrid, Point2, Pose2, Profile, RobotLimits, RobotState,
    Weights,
};

/// FNV-1a over bytes.
struct Digest(u64);

impl Digest {
    fn add(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= b as u64;
            self.0 = self.0.wrapping_mul(0x100_0000_01b3);
        }
    }
}

/// xorshift64*: a fixed, portable sequence.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    match args.get(1).map(String::as_str) {
        Some("loop") => run_loop(&args[2..]),
        Some("paced") => run_paced(&args[2..]),
        Some("clutter") => run_clutter(&args[2..]),
        Some("digest") => digest(args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1000)),
        _ => eprintln!(
            "usage: dwa_loop loop PARAMS PROFILE STATE SECONDS | paced PARAMS PROFILE STATE \
             CYCLES PERIOD_MS | clutter SECONDS | digest [CYCLES]"
        ),
    }
}

/// The benchmark case named by `PARAMS PROFILE STATE` (the first three of `args`).
fn case(args: &[String]) -> (String, Profile, DwaParams, RobotState) {
    let arg = |i: usize, d: &'static str| args.get(i).map(String::as_str).unwrap_or(d).to_owned();
    let (which, profile_name, state_name) =
        (arg(0, "samples_20x20"), arg(1, "safenav"), arg(2, "cruise"));
    let profile = if profile_name == "paper" {
        Profile::Paper
    } else {
        Profile::Safenav
    };
    let params = dwa_scene::param_sets(profile)
        .into_iter()
        .find(|(n, _)| *n == which)
        .map(|(_, p)| p)
        .expect("PARAMS: samples_20x20 or paper_parameters");
    let state = dwa_scene::states()
        .into_iter()
        .find(|(n, _)| *n == state_name)
        .map(|(_, s)| s)
        .expect("STATE: approach or cruise");
    (
        format!("{which}/{profile_name}/{state_name}"),
        profile,
        params,
        state,
    )
}

fn run_loop(args: &[String]) {
    let (name, _, params, state) = case(args);
    // "5": seconds; "2000x": exactly that many cycles (for callgrind).
    let limit = args.get(3).map(String::as_str).unwrap_or("5");
    let (seconds, max_cycles) = match limit.strip_suffix('x') {
        Some(n) => (f64::INFINITY, n.parse().unwrap_or(1000u64)),
        None => (limit.parse().unwrap_or(5.0), u64::MAX),
    };
    let (g, cl, dynamic) = dwa_scene::scene();
    let view = ObstacleView::new(&g, &cl, &dynamic).unwrap();
    let mut dwa = Dwa::new(RobotLimits::paper_simulation(), params).unwrap();
    let t0 = Instant::now();
    let mut cycles = 0u64;
    let mut sink = 0.0;
    while t0.elapsed().as_secs_f64() < seconds && cycles < max_cycles {
        for _ in 0..100 {
            let request =
                dwa_scene::request(std::hint::black_box(state), view, params.control_period_s);
            let c = dwa.command(&request).unwrap();
            sink += c.v_m_s + c.omega_rad_s;
        }
        cycles += 100;
    }
    let us = t0.elapsed().as_secs_f64() * 1e6 / cycles as f64;
    println!(
        "{name}: {us:.2} us per cycle over {cycles} cycles \
         (admissible {}, tier {:?}; {sink:.3})",
        dwa.last_cycle().admissible_count,
        dwa.last_cycle().tier
    );
}

/// The clutter scene's cycles in a loop ("5": seconds; "200x": that many rounds of its cycles).
fn run_clutter(args: &[String]) {
    let limit = args.first().map(String::as_str).unwrap_or("5");
    let (seconds, max_rounds) = match limit.strip_suffix('x') {
        Some(n) => (f64::INFINITY, n.parse().unwrap_or(100u64)),
        None => (limit.parse().unwrap_or(5.0), u64::MAX),
    };
    let (g, cl, cycles) = dwa_scene::clutter_scene();
    let view = ObstacleView::new(&g, &cl, &[]).unwrap();
    let (limits, params) = dwa_scene::clutter_robot();
    let mut dwa = Dwa::new(limits, params).unwrap();
    let mut admissible = vec![0usize; cycles.len()];
    let t0 = Instant::now();
    let mut rounds = 0u64;
    let mut sink = 0.0;
    while t0.elapsed().as_secs_f64() < seconds && rounds < max_rounds {
        for (i, cycle) in cycles.iter().enumerate() {
            let goal = cycle.1;
            let global = move |p: Point2| ((p.x - goal.x).powi(2) + (p.y - goal.y).powi(2)).sqrt();
            let request = dwa_scene::clutter_request(
                std::hint::black_box(cycle),
                view,
                &global,
                limits.clearance_margin_m,
                params.control_period_s,
            );
            let c = dwa.command(&request).unwrap();
            sink += c.v_m_s + c.omega_rad_s;
            admissible[i] = dwa.last_cycle().admissible_count;
        }
        rounds += 1;
    }
    let n = rounds * cycles.len() as u64;
    let us = t0.elapsed().as_secs_f64() * 1e6 / n as f64;
    println!(
        "clutter: {us:.2} us per cycle over {n} cycles ({} samples; admissible per cycle {admissible:?}; {sink:.3})",
        dwa.last_samples().len()
    );
}

/// One benchmark case paced like a robot's control loop: `CYCLES` cycles with `PERIOD_MS` of
/// sleep between them (thread pools and caches go cold as they would on a robot), each cycle
/// timed on its own; prints the median, p90, p99 and maximum.
fn run_paced(args: &[String]) {
    let (name, _, params, state) = case(args);
    let cycles: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(200);
    let period_ms: u64 = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(100);
    let (g, cl, dynamic) = dwa_scene::scene();
    let view = ObstacleView::new(&g, &cl, &dynamic).unwrap();
    let mut dwa = Dwa::new(RobotLimits::paper_simulation(), params).unwrap();
    let mut us = Vec::with_capacity(cycles);
    for _ in 0..cycles.max(1) {
        std::thread::sleep(std::time::Duration::from_millis(period_ms));
        let t = Instant::now();
        let request =
            dwa_scene::request(std::hint::black_box(state), view, params.control_period_s);
        std::hint::black_box(dwa.command(&request).unwrap());
        us.push(t.elapsed().as_secs_f64() * 1e6);
    }
    us.sort_by(f64::total_cmp);
    let at = |q: f64| us[((us.len() - 1) as f64 * q).round() as usize];
    println!(
        "{name} every {period_ms} ms: median {:.1} us, p90 {:.1}, p99 {:.1}, max {:.1} over {} cycles",
        at(0.5),
        at(0.9),
        at(0.99),
        at(1.0),
        us.len()
    );
}

/// A map for the digest: `name`, grid, its moving obstacles.
type Map = (&'static str, OccupancyGrid, Vec<DynamicObstacle>);

fn maps() -> Vec<Map> {
    let (bench, _, bench_dynamic) = dwa_scene::scene();
    let mut out = vec![("bench", bench.clone(), bench_dynamic.clone())];
    // The bench map with every kind of moving obstacle: a disc, a future mirror image, one that
    // vanishes at its turn, a hypothetical turn, and an unmapped static square.
    let mut many = bench_dynamic;
    many.push(DynamicObstacle::new(
        ObstacleShape::Disc { radius_m: 0.15 },
        Point2::new(1.6, 2.2),
        Point2::new(0.1, -0.25),
    ));
    many.push(DynamicObstacle {
        appears_at_s: 1.3,
        ..DynamicObstacle::new(
            ObstacleShape::Square { half_side_m: 0.1 },
            Point2::new(0.6, 2.9),
            Point2::new(0.3, -0.2),
        )
    });
    many.push(DynamicObstacle {
        vanishes_at_s: 1.7,
        ..DynamicObstacle::new(
            ObstacleShape::Square { half_side_m: 0.1 },
            Point2::new(2.2, 2.0),
            Point2::new(-0.3, 0.0),
        )
    });
    many.push(DynamicObstacle {
        hypothetical: true,
        ..DynamicObstacle::new(
            ObstacleShape::Disc { radius_m: 0.1 },
            Point2::new(1.2, 3.0),
            Point2::new(0.0, -0.4),
        )
    });
    many.push(DynamicObstacle::new(
        ObstacleShape::Square { half_side_m: 0.1 },
        Point2::new(3.0, 1.0),
        Point2::new(0.0, 0.0),
    ));
    out.push(("bench-many", bench, many));
    // A finer map whose origin is not 0, random blocks and a corridor.
    let mut g = OccupancyGrid::new(90, 70, 0.05, Point2::new(-1.3, 2.7)).unwrap();
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for _ in 0..60 {
        let (x, y) = ((rng.unit() * 90.0) as usize, (rng.unit() * 70.0) as usize);
        for dx in 0..3 {
            for dy in 0..2 {
                let _ = g.set(Cell::new(x + dx, y + dy), CellState::Occupied);
            }
        }
    }
    for x in 10..80 {
        let _ = g.set(Cell::new(x, 30), CellState::Occupied);
        let _ = g.set(Cell::new(x, 52), CellState::Occupied);
    }
    let fine_dynamic = vec![
        DynamicObstacle::new(
            ObstacleShape::Disc { radius_m: 0.2 },
            Point2::new(0.8, 4.8),
            Point2::new(-0.4, 0.05),
        ),
        DynamicObstacle {
            appears_at_s: 0.8,
            vanishes_at_s: 2.6,
            ..DynamicObstacle::new(
                ObstacleShape::Square { half_side_m: 0.025 },
                Point2::new(2.0, 4.4),
                Point2::new(0.0, 0.3),
            )
        },
    ];
    out.push(("fine-offset", g, fine_dynamic));
    out
}

fn digest(cycles: usize) {
    let weights = [
        Weights::paper(),
        Weights {
            heading: 0.4,
            velocity: 0.1,
            obstacle: 0.3,
            global: 0.2,
        },
    ];
    for (map_name, grid, dynamic) in maps() {
        let clearance = ClearanceMap::new(&grid);
        let view = ObstacleView::new(&grid, &clearance, &dynamic).unwrap();
        let (ox, oy) = (grid.origin().x, grid.origin().y);
        let (w_m, h_m) = (
            grid.width() as f64 * grid.resolution_m(),
            grid.height() as f64 * grid.resolution_m(),
        );
        for profile in Profile::ALL {
            let robots = [
                ("sim", RobotLimits::paper_simulation()),
                (
                    "sim-profile",
                    RobotLimits::paper_simulation().with_profile(profile),
                ),
                (
                    "ros-profile",
                    RobotLimits::paper_ros_experiment().with_profile(profile),
                ),
            ];
            let param_sets = [
                dwa_scene::param_sets(profile)[0],
                dwa_scene::param_sets(profile)[1],
                (
                    "ros",
                    DwaParams::paper_ros_experiment().with_profile(profile),
                ),
            ];
            for (robot_name, limits) in robots {
                if profile == Profile::Paper && robot_name == "sim-profile" {
                    continue; // the paper profile leaves the limits as they are
                }
                for (params_name, params) in param_sets {
                    let mut dwa = Dwa::new(limits, params).unwrap();
                    let mut rng = Rng(0x1234_5678 ^ cycles as u64);
                    let mut d = Digest(0xcbf2_9ce4_8422_2325);
                    let mut text = String::new();
                    let mut outcomes = [0usize; 3];
                    for i in 0..cycles {
                        let v = rng.range(limits.min_speed_m_s, limits.max_speed_m_s);
                        let w = rng.range(
                            -limits.max_angular_speed_rad_s,
                            limits.max_angular_speed_rad_s,
                        );
                        // A pose the robot can be at (mostly free: a random pose is
                        // often inside a wall, where nothing is admissible).
                        let mut pose = Pose2::new(0.0, 0.0, 0.0);
                        for _ in 0..20 {
                            pose = Pose2::new(
                                ox + rng.range(0.1, w_m - 0.1),
                                oy + rng.range(0.1, h_m - 0.1),
                                rng.range(-4.0, 4.0),
                            );
                            if clearance.point_clearance_m(pose.position()) > limits.radius_m + 0.01
                            {
                                break;
                            }
                        }
                        let state = RobotState::new(pose, if i % 7 == 0 { 0.0 } else { v }, w);
                        let goal = Point2::new(ox + rng.range(0.0, w_m), oy + rng.range(0.0, h_m));
                        let prev = Point2::new(ox + rng.range(0.0, w_m), oy + rng.range(0.0, h_m));
                        let global = move |p: Point2| p.distance(prev) + p.distance(goal);
                        let margin = match i % 4 {
                            0 => None,
                            1 => Some(0.05),
                            2 => Some(rng.range(0.0, 0.1)),
                            _ => Some(0.0),
                        };
                        let request = LocalRequest {
                            state,
                            local_goal: goal,
                            view,
                            weights: if i % 3 == 0 {
                                None
                            } else {
                                Some(weights[i % 2])
                            },
                            global_cost: if i % 5 == 1 { None } else { Some(&global) },
                            braking_room_m: if i % 6 == 2 {
                                None
                            } else {
                                Some(rng.range(0.0, 3.0))
                            },
                            dt_s: params.control_period_s,
                            clearance_margin_m: margin,
                        };
                        text.clear();
                        match dwa.command(&request) {
                            Ok(c) => {
                                outcomes[c.outcome as usize] += 1;
                                let _ = write!(
                                    text,
                                    "{c:?}{:?}{:?}{:?}",
                                    dwa.last_cycle(),
                                    dwa.predicted_trajectory(),
                                    scored_records(dwa.last_samples())
                                );
                            }
                            Err(e) => {
                                let _ = write!(text, "error {e}");
                            }
                        }
                        d.add(text.as_bytes());
                    }
                    println!(
                        "{map_name} {profile} {robot_name} {params_name}: {:016x} \
                         (selected {}, no-admissible {}, evading {})",
                        d.0, outcomes[0], outcomes[1], outcomes[2]
                    );
                }
            }
        }
    }
}

/// The records as the digest hashes them: the heading of a sample outside the class the cycle
/// scored (its normalised terms and total all 0) is not computed, so it is left out.
fn scored_records(records: &[safenav::SampleEvaluation]) -> Vec<safenav::SampleEvaluation> {
    records
        .iter()
        .map(|s| {
            let mut s = *s;
            if s.scores.total == 0.0 && s.scores.normalised == safenav::ScoreTerms::default() {
                s.scores.raw.heading = 0.0;
            }
            s
        })
        .collect()
}
