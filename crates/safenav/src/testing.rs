//! Helpers for benchmarks, soak runs and property tests: random scenarios, the per-run seed
//! derivation and the result audit. Not needed to plan or drive a robot.

pub use crate::rng::run_seed;
pub use crate::sim::{
    MAX_NOTES, MAX_VIOLATIONS, MapLayout, RandomScenario, RandomScenarioParams, Sensor,
    audit_result, audit_stuck, random_scenario, sweep_is_free,
};
