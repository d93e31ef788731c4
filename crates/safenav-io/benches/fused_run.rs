//! A whole simulated run's compute on paper-20 (issue 3's target: within 10 ms; the paper
//! reports 3.05 s in Python): global planning plus every DWA cycle until the run ends.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use safenav::{NavAlgorithm, Profile};
use safenav_io::{RunOptions, load_builtin_scenario, run_scenario};

fn fused_run(c: &mut Criterion) {
    let scenario = load_builtin_scenario("paper-20").expect("built-in scenario");
    let mut group = c.benchmark_group("fused_run");
    group.sample_size(20);
    for (name, algorithm) in [
        ("fusion", NavAlgorithm::Fusion),
        ("astar-dwa", NavAlgorithm::AstarDwa),
    ] {
        let options = RunOptions {
            algorithm,
            profile: Profile::Safenav,
            seed: 1,
            static_only: true,
        };
        // The simulated run includes the simulator's own work (collision checks, sensing);
        // the navigator's share is reported by `safenav simulate` as global + local compute.
        group.bench_function(format!("paper-20/{name}/static"), |b| {
            b.iter(|| {
                black_box(
                    run_scenario(&scenario, &options)
                        .expect("run")
                        .result
                        .travel_time_s,
                )
            })
        });
    }
    group.finish();
}

criterion_group!(benches, fused_run);
criterion_main!(benches);
