//! The paper's baselines on the built-in scenarios: RRT and ant colony plans (Table 2) and
//! AC-APF runs (Tables 3-4).

use safenav::{
    AntColony, AntColonyParams, GlobalPlanner, NavAlgorithm, Navigator, PathMetrics, Profile, Rrt,
    RrtParams, SimOutcome, simulate,
};
use safenav_io::{
    RunOptions, builtin_scenario_names, load_builtin_scenario, prepare_run, run_scenario,
};

fn ac_apf(seed: u64, static_only: bool) -> RunOptions {
    RunOptions {
        algorithm: NavAlgorithm::AcApf,
        profile: Profile::Safenav,
        seed,
        static_only,
    }
}

#[test]
fn ac_apf_on_paper_20_is_deterministic_per_seed_and_honest() {
    let s = load_builtin_scenario("paper-20").unwrap();
    for seed in [1, 2] {
        let a = run_scenario(&s, &ac_apf(seed, false)).unwrap();
        let b = run_scenario(&s, &ac_apf(seed, false)).unwrap();
        assert_eq!(a.result.outcome, b.result.outcome);
        assert_eq!(a.result.trace.len(), b.result.trace.len());
        for (x, y) in a.result.trace.iter().zip(&b.result.trace) {
            assert_eq!(
                (x.pose, x.v_m_s, x.omega_rad_s),
                (y.pose, y.v_m_s, y.omega_rad_s)
            );
        }
        assert_eq!(a.waypoints, b.waypoints);
        // The plan runs from the exact start to the exact goal.
        assert_eq!(a.waypoints.first(), Some(&s.start.position()));
        assert_eq!(a.waypoints.last(), Some(&s.goal));
        // The reported outcome agrees with where the robot ended.
        let last = a.result.trace.last().unwrap().pose.position();
        let tolerance = a.prepared.config.goal_tolerance_m;
        match a.result.outcome {
            SimOutcome::Reached { .. } => assert!(last.distance(s.goal) <= tolerance + 1e-9),
            _ => assert!(a.result.outcome.name() != "reached"),
        }
        assert!(a.result.path_length_m.is_finite());
        assert_eq!(a.result.invariant_violation_count, 0);
        assert_eq!(a.replans, 0);
        assert!(a.global_planning_ms > 0.0);
    }
}

#[test]
fn ac_apf_seed_drives_the_ant_colony() {
    // Without moving obstacles the seed only reaches the ant colony: the global path of a seed
    // is reproducible, and the run with it too.
    let s = load_builtin_scenario("paper-20").unwrap();
    let a = run_scenario(&s, &ac_apf(4, true)).unwrap();
    let b = run_scenario(&s, &ac_apf(4, true)).unwrap();
    assert_eq!(a.waypoints, b.waypoints);
    assert_eq!(a.result.outcome, b.result.outcome);
}

#[test]
fn baselines_plan_valid_paths_on_every_builtin_map() {
    for name in builtin_scenario_names() {
        let s = load_builtin_scenario(name).unwrap();
        let grid = &s.map.grid;
        let r = s.robot_radius_m;
        let mut rrt = Rrt::new(grid, RrtParams::default(), r).unwrap();
        let plan = rrt.plan(s.start_cell, s.goal_cell).unwrap();
        assert!(plan.found(), "{name}: rrt {:?}", plan.status);
        for w in plan.waypoints.windows(2) {
            assert!(rrt.segment_valid(w[0], w[1]), "{name}: rrt segment {w:?}");
        }
        let mut aco = AntColony::new(grid, AntColonyParams::default(), r).unwrap();
        let plan = aco.plan(s.start_cell, s.goal_cell).unwrap();
        assert!(plan.found(), "{name}: ant colony {:?}", plan.status);
        assert!(plan.cells.iter().all(|&c| !grid.is_blocked(c)));
        let best = aco.best_length_per_iteration_m();
        assert!(best.windows(2).all(|w| w[1] <= w[0]), "{name}");
    }
}

#[test]
#[ignore = "survey, run with --release --ignored --nocapture"]
fn survey_global_baselines() {
    for name in builtin_scenario_names() {
        let s = load_builtin_scenario(name).unwrap();
        let grid = &s.map.grid;
        let r = s.robot_radius_m;
        for seed in 1..=5 {
            let mut rrt = Rrt::new(
                grid,
                RrtParams {
                    seed,
                    ..RrtParams::default()
                },
                r,
            )
            .unwrap();
            let p = rrt.plan(s.start_cell, s.goal_cell).unwrap();
            let m = PathMetrics::of_polyline(&p.waypoints, rrt.clearance());
            println!(
                "{name} seed {seed} rrt: {:?} len {:.3} dno {:.3} turns {} iters {} nodes {} {:.2} ms",
                p.status,
                m.path_length_m,
                m.dno_m,
                m.turns,
                p.expansions,
                rrt.tree_size(),
                p.planning_time_ms()
            );
            let env = |k: &str, d: f64| {
                std::env::var(k)
                    .ok()
                    .and_then(|v| v.parse().ok())
                    .unwrap_or(d)
            };
            let d = AntColonyParams::default();
            let params = AntColonyParams {
                seed,
                beta: env("BETA", d.beta),
                elitist_weight: env("ELITE", d.elitist_weight),
                deposit: env("Q", d.deposit),
                evaporation: env("RHO", d.evaporation),
                remove_detours: env("DETOURS", 1.0) > 0.0,
                ..d
            };
            let mut aco = AntColony::new(grid, params, r).unwrap();
            let p = aco.plan(s.start_cell, s.goal_cell).unwrap();
            let m = PathMetrics::of_polyline(&p.waypoints, aco.clearance());
            let best = aco.best_length_per_iteration_m();
            println!(
                "{name} seed {seed} aco: {:?} grid len {:.3} key-node len {:.3} dno {:.3} turns {} steps {} {:.2} ms; best at rounds 1/10/50: {:.2} {:.2} {:.2}",
                p.status,
                p.cost * grid.resolution_m(),
                m.path_length_m,
                m.dno_m,
                m.turns,
                p.expansions,
                p.planning_time_ms(),
                best[0],
                best[9.min(best.len() - 1)],
                best[best.len() - 1]
            );
        }
    }
}

#[test]
#[ignore = "survey, run with --release --ignored --nocapture"]
fn survey_ac_apf() {
    for name in builtin_scenario_names() {
        let s = load_builtin_scenario(name).unwrap();
        let mut line = format!("{name}:");
        for (seed, st) in [
            (1, true),
            (1, false),
            (2, false),
            (3, false),
            (4, false),
            (5, false),
        ] {
            let o = match run_scenario(&s, &ac_apf(seed, st)) {
                Ok(out) => format!(
                    "{}@{:.1}s/{:.2}m{}",
                    out.result.outcome.name(),
                    out.result.travel_time_s,
                    out.result.path_length_m,
                    match out.result.outcome {
                        SimOutcome::Collision { with, .. } => format!("({with:?})"),
                        _ => String::new(),
                    }
                ),
                Err(e) => format!("error: {e}"),
            };
            line += &format!(" [{seed}{}] {o}", if st { " static" } else { "" });
        }
        println!("{line}");
    }
}

fn env(k: &str, d: f64) -> f64 {
    std::env::var(k)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(d)
}

#[test]
#[ignore = "experiment: APF gains from the environment, run with --release --ignored --nocapture"]
fn experiment_ac_apf_gains() {
    let mut counts = std::collections::BTreeMap::new();
    for name in builtin_scenario_names() {
        let s = load_builtin_scenario(name).unwrap();
        let mut line = format!("{name}:");
        for (seed, st) in [
            (1, true),
            (1, false),
            (2, false),
            (3, false),
            (4, false),
            (5, false),
        ] {
            let options = ac_apf(seed, st);
            let prepared = prepare_run(&s, &options).unwrap();
            let mut p = prepared.params;
            let a = &mut p.apf;
            a.attractive_gain = env("KATT", a.attractive_gain);
            a.attractive_saturation_m = env("SAT", a.attractive_saturation_m);
            a.repulsive_gain = env("KREP", a.repulsive_gain);
            a.influence_distance_m = env("D0", a.influence_distance_m);
            a.heading_gain = env("KW", a.heading_gain);
            a.brake_to_clearance = env("BRAKE", 1.0) > 0.0;
            let o = match Navigator::new(&s.map.grid, s.start, s.goal, p) {
                Ok(mut nav) => {
                    let r = simulate(
                        &prepared.world,
                        &s.map.grid,
                        s.start,
                        s.goal,
                        &prepared.config,
                        &mut nav,
                    )
                    .unwrap();
                    *counts.entry(r.outcome.name()).or_insert(0) += 1;
                    format!("{}@{:.1}s", r.outcome.name(), r.travel_time_s)
                }
                Err(e) => format!("error: {e}"),
            };
            line += &format!(" {o}");
        }
        println!("{line}");
    }
    println!("{counts:?}");
}
