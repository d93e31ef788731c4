//! Surveys of the navigators on the built-in scenarios (run with `--ignored --nocapture`).
//!
//! Issue 3 asks that the fusion reach the goal without collision on every built-in scenario,
//! with and without moving obstacles, for seeds 1..10. It does not yet: the DWA stalls near walls
//! (see docs/paper-notes.md, "Local planning: open problem"), so these stay surveys, not
//! assertions, until it does.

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
