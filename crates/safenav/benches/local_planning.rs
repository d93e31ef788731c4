//! Speed of one DWA cycle (targets: paper parameters <= 20 µs, 20 x 20 samples <= 50 µs, issue 13):
//! - `paper_parameters`: section 5.1's robot and sampling (55 samples, 30 steps) on a 20 x 20
//!   map of 0.2 m cells with a few obstacles and one moving cell-sized square;
//! - `samples_20x20`: the same scene with 20 x 20 counted samples and a 3 s horizon;
//! - both for the safenav and the paper profile, and from two states: `approach` (0.3 m/s, the
//!   trajectories end at the wall ahead, so most of them need exact clearance near their end) and
//!   `cruise` (0.6 m/s, 10° to the left: fewer trajectories admissible in the paper profile);
//! - `clutter_gaps/safenav`: issue 15's clutter robot (407 samples) threading the gaps of a
//!   cluttered field along its blocks, nearly every sample admissible and close to one: the
//!   slow cycles of the no-prior-map runs; one iteration is the scene's eight cycles.
//!
//! The scene is `common/dwa_scene.rs`, shared with `examples/dwa_loop.rs` (profiling and the
//! record digest that checks a speed change for identical results).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use safenav::{Dwa, LocalPlanner, ObstacleView, Profile, RobotLimits};

#[path = "common/dwa_scene.rs"]
mod dwa_scene;

fn bench(c: &mut Criterion) {
    let (g, cl, dynamic) = dwa_scene::scene();
    let view = ObstacleView::new(&g, &cl, &dynamic).unwrap();
    let limits = RobotLimits::paper_simulation();
    for profile in Profile::ALL {
        for (name, params) in dwa_scene::param_sets(profile) {
            let mut dwa = Dwa::new(limits, params).unwrap();
            for (state_name, state) in dwa_scene::states() {
                c.bench_function(&format!("dwa_cycle/{name}/{profile}/{state_name}"), |b| {
                    b.iter(|| {
                        let request =
                            dwa_scene::request(*black_box(&state), view, params.control_period_s);
                        let d = dwa.command(&request).unwrap();
                        black_box((d.v_m_s, d.omega_rad_s, dwa.last_cycle().admissible_count))
                    })
                });
            }
        }
    }
}

fn bench_clutter(c: &mut Criterion) {
    let (g, cl, cycles) = dwa_scene::clutter_scene();
    let view = ObstacleView::new(&g, &cl, &[]).unwrap();
    let (limits, params) = dwa_scene::clutter_robot();
    let mut dwa = Dwa::new(limits, params).unwrap();
    c.bench_function("dwa_cycle/clutter_gaps/safenav", |b| {
        b.iter(|| {
            let mut admissible = 0;
            for cycle in &cycles {
                let goal = cycle.1;
                let global = move |p: safenav::Point2| {
                    ((p.x - goal.x).powi(2) + (p.y - goal.y).powi(2)).sqrt()
                };
                let request = dwa_scene::clutter_request(
                    black_box(cycle),
                    view,
                    &global,
                    limits.clearance_margin_m,
                    params.control_period_s,
                );
                dwa.command(&request).unwrap();
                admissible += dwa.last_cycle().admissible_count;
            }
            black_box(admissible)
        })
    });
}

criterion_group!(benches, bench, bench_clutter);
criterion_main!(benches);
