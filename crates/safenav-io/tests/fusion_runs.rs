//! The fusion on the built-in scenarios (issue 3's acceptance runs), plus surveys and probes
//! for diagnosis (run those with `--ignored --nocapture`).
//!
//! Issue 3 asks that the fusion reach the goal without collision on every built-in scenario,
//! with and without moving obstacles, for seeds 1..10. In the safenav profile it does on every
//! scenario without moving obstacles and in 58 of the 60 runs with one: the two failures are
//! listed in `KNOWN_FAILURES` and docs/paper-notes.md, so that a regression and an improvement
//! both make this test fail until the list is updated.

use safenav::{NavAlgorithm, Profile};
use safenav_io::{RunOptions, builtin_scenario_names, load_builtin_scenario, run_scenario};

fn outcome(
    name: &str,
    algorithm: NavAlgorithm,
    profile: Profile,
    seed: u64,
    static_only: bool,
) -> String {
    let s = load_builtin_scenario(name).unwrap();
    let options = RunOptions {
        algorithm,
        profile,
        seed,
        static_only,
    };
    match run_scenario(&s, &options) {
        Ok(out) => format!(
            "{} t={:.1} len={:.2} dno={:.3} dyn={:?} replans={} viol={}",
            out.result.outcome.name(),
            out.result.travel_time_s,
            out.result.path_length_m,
            out.result.min_static_clearance_m,
            out.result
                .min_dynamic_distance_m
                .map(|d| (d * 1000.0).round() / 1000.0),
            out.replans,
            out.result.invariant_violation_count
        ),
        Err(e) => format!("error: {e}"),
    }
}

/// (scenario, seed) runs with a random moving obstacle that the safenav fusion does not finish:
/// the outcome, or for a collision its kind (`moving_into` / `hit_at_rest`, issue 10).
const KNOWN_FAILURES: [(&str, u64, &str); 1] = [("paper-20-open", 8, "hit_at_rest")];

/// paper-30b, seeds 45 and 71: the obstacle patrols the one gap of the route and on up to the
/// next wall, so every way on crosses its sweep; the route ran up the sweep's line. The robot
/// backed off each time the obstacle came down (until the time limit); crossing the line
/// straight, through the other gap, it reaches the goal.
#[test]
fn a_patrol_gating_every_way_is_crossed_not_followed() {
    let s = load_builtin_scenario("paper-30b").unwrap();
    for seed in [45, 71] {
        let options = RunOptions {
            algorithm: NavAlgorithm::Fusion,
            profile: Profile::Safenav,
            seed,
            static_only: false,
        };
        let r = run_scenario(&s, &options).unwrap().result;
        assert!(
            r.notes.iter().any(|n| n.note.starts_with("crossing")),
            "seed {seed}: {:?}",
            r.notes
        );
        assert_eq!(r.outcome.name(), "reached", "seed {seed}: {:?}", r.notes);
    }
}

#[test]
fn safenav_fusion_reaches_every_builtin_goal_for_seeds_1_to_10() {
    let mut failures = Vec::new();
    let mut reached = 0;
    for name in builtin_scenario_names() {
        let s = load_builtin_scenario(name).unwrap();
        for (seed, static_only) in std::iter::once((1, true)).chain((1..=10).map(|k| (k, false))) {
            let options = RunOptions {
                algorithm: NavAlgorithm::Fusion,
                profile: Profile::Safenav,
                seed,
                static_only,
            };
            let out = run_scenario(&s, &options).unwrap();
            let r = &out.result;
            assert_eq!(
                r.invariant_violation_count, 0,
                "{name} seed {seed}: {:?}",
                r.invariant_violations
            );
            assert!(
                !matches!(
                    r.outcome,
                    safenav::SimOutcome::Collision {
                        with: safenav::CollisionWith::Static { .. },
                        ..
                    }
                ),
                "{name} seed {seed}: hit a wall: {:?}",
                r.outcome
            );
            if static_only {
                // Issue 10: the driven path keeps the margin wherever the plan has room for it.
                let clearance = safenav::ClearanceMap::new(&s.map.grid);
                let planned_gap = safenav::PathMetrics::of_polyline(&out.waypoints, &clearance)
                    .dno_m
                    - s.robot_radius_m;
                let margin = out.prepared.config.clearance_margin_m;
                assert!(
                    r.min_wall_gap_m >= margin.min(planned_gap) - 0.005,
                    "{name}: wall gap {} below min(margin {margin}, planned {planned_gap}) - 5 mm",
                    r.min_wall_gap_m
                );
            }
            if r.outcome.is_reached() {
                reached += 1;
                assert!(r.travel_time_s > 0.0 && r.path_length_m > 0.0);
            } else {
                assert!(
                    !static_only,
                    "{name} without moving obstacles: {:?}",
                    r.outcome
                );
                let kind = r.collision.map_or(r.outcome.name(), |c| c.kind.name());
                failures.push((name, seed, kind));
            }
        }
    }
    let runs = 11 * builtin_scenario_names().len();
    assert_eq!(failures, KNOWN_FAILURES, "reached {reached} of {runs}");
}

#[test]
#[ignore = "survey, run with --ignored --nocapture"]
fn survey() {
    for name in builtin_scenario_names() {
        for profile in Profile::ALL {
            for algorithm in NavAlgorithm::ALL {
                for (seed, st) in [(1, true), (1, false), (2, false), (3, false)] {
                    println!(
                        "{name} {profile} {} seed {seed} static {st}: {}",
                        algorithm.name(),
                        outcome(name, algorithm, profile, seed, st)
                    );
                }
            }
        }
    }
}

#[test]
#[ignore = "diagnosis, run with --ignored --nocapture"]
fn diagnose() {
    let mut s = load_builtin_scenario("paper-20").unwrap();
    let d_max: f64 = std::env::var("DMAX")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1.0);
    s.dwa.d_max_m = Some(d_max);
    let options = RunOptions {
        algorithm: NavAlgorithm::Fusion,
        profile: Profile::Safenav,
        seed: 1,
        static_only: true,
    };
    let out = run_scenario(&s, &options).unwrap();
    println!("waypoints {:?}", out.waypoints);
    println!(
        "outcome {:?} len {:.2}",
        out.result.outcome, out.result.path_length_m
    );
    for row in out.result.trace.iter().step_by(20) {
        println!(
            "t {:.1} pose ({:.2},{:.2},{:.0}deg) v {:.2} w {:.2} lg {:?} clr {:.3} mode {:?}",
            row.t_s,
            row.pose.x,
            row.pose.y,
            row.pose.yaw.to_degrees(),
            row.v_m_s,
            row.omega_rad_s,
            row.local_goal_index,
            row.clearance_m,
            row.weight_mode
        );
    }
    for n in out.result.notes.iter().take(10) {
        println!("note {:?}", n);
    }
}

/// Dumps the best DWA samples at times `AT` (comma-separated seconds) of a run.
/// `SCEN=paper-30a AT=28.3 cargo test --release -p safenav-io --test fusion_runs probe -- --ignored --nocapture`
#[test]
#[ignore = "diagnosis, run with --ignored --nocapture"]
fn probe() {
    use safenav::{Controller, Navigator, RobotState, Sensed, simulate};
    let name = std::env::var("SCEN").unwrap_or_else(|_| "paper-30a".into());
    let seed: u64 = std::env::var("SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1);
    let at: Vec<f64> = std::env::var("AT")
        .unwrap_or_else(|_| "10".into())
        .split(',')
        .filter_map(|t| t.parse().ok())
        .collect();
    let s = load_builtin_scenario(&name).unwrap();
    let algorithm = match std::env::var("ALG").as_deref() {
        Ok("dwa") => NavAlgorithm::Dwa,
        Ok("improved-dwa") => NavAlgorithm::ImprovedDwa,
        Ok("astar-dwa") => NavAlgorithm::AstarDwa,
        _ => NavAlgorithm::Fusion,
    };
    let options = RunOptions {
        algorithm,
        profile: Profile::Safenav,
        seed,
        static_only: std::env::var("STATIC").is_ok(),
    };
    let prepared = safenav_io::prepare_run(&s, &options).unwrap();
    struct Probe {
        nav: Navigator,
        at: Vec<f64>,
    }
    impl Controller for Probe {
        fn control(
            &mut self,
            state: &RobotState,
            sensed: &Sensed<'_>,
            dt_s: f64,
        ) -> safenav::ControlCommand {
            let t_s = sensed.t_s;
            let c = self.nav.control(state, sensed, dt_s);
            if self.at.iter().any(|&a| (a - t_s).abs() < 0.05) {
                println!(
                    "t {t_s:.1} pose ({:.3},{:.3},{:.1}deg) v {:.3} w {:.3} lg {:?} -> ({:.3},{:.3}) mode {:?}",
                    state.pose.x,
                    state.pose.y,
                    state.pose.yaw.to_degrees(),
                    state.v_m_s,
                    state.omega_rad_s,
                    c.info.local_goal_index,
                    c.v_m_s,
                    c.omega_rad_s,
                    c.info.weight_mode
                );
                let all = self.nav.last_samples();
                let any_admissible = all.iter().any(|s| s.admissible);
                let mut samples: Vec<_> = all
                    .iter()
                    .filter(|s| s.admissible || !any_admissible)
                    .copied()
                    .collect();
                samples.sort_by(|a, b| {
                    b.scores
                        .total
                        .total_cmp(&a.scores.total)
                        .then(b.first_contact_step.cmp(&a.first_contact_step))
                });
                let n = samples.len();
                for s in samples
                    .iter()
                    .take(8)
                    .chain(samples.iter().skip(n.saturating_sub(3)))
                {
                    let (r, q) = (s.scores.raw, s.scores.normalised);
                    println!(
                        "  v {:.3} w {:+.3} k {:?} tot {:.5} | H {:.3}/{:.4} S {:.3}/{:.4} D {:.3}/{:.4} G {:.2}/{:.4}",
                        s.v_m_s,
                        s.omega_rad_s,
                        s.first_contact_step,
                        s.scores.total,
                        r.heading,
                        q.heading,
                        r.velocity,
                        q.velocity,
                        r.obstacle,
                        q.obstacle,
                        r.global,
                        q.global
                    );
                }
                println!("  note {:?} admissible {}", c.info.note, any_admissible);
            }
            c
        }
    }
    let nav = Navigator::new(&s.map.grid, s.start, s.goal, prepared.params).unwrap();
    let mut probe = Probe { nav, at };
    let r = simulate(
        &prepared.world,
        &s.map.grid,
        s.start,
        s.goal,
        &prepared.config,
        &mut probe,
    )
    .unwrap();
    println!("outcome {:?}", r.outcome);
}
