//! A scenario run with a recording: the same as [`crate::run_scenario`], with the navigator
//! wrapped in a [`Recorder`]. The file is finalised whatever the outcome (collision, timeout,
//! a simulator error); the caller finishes the [`Recording`].

use safenav::{Navigator, SimOutcome, simulate};

use super::live::Pacer;
use super::recorder::Recorder;
use super::session::Recording;
use crate::run_setup::{RunError, RunOptions, RunOutput, prepare_run};
use crate::scenario::Scenario;

/// Runs `s` with `options` and writes every control cycle to `rec` (paced by `pacer` for a
/// live view). Fills the recording's metadata (scenario, algorithm, profile, seed, goal,
/// tolerance, outcome, control cycles). On an error the error is logged to `/log` too.
pub fn record_scenario(
    s: &Scenario,
    options: &RunOptions,
    rec: &mut Recording,
    pacer: Option<Pacer>,
) -> Result<RunOutput, RunError> {
    rec.set_metadata("scenario", s.name.clone());
    rec.set_metadata("algorithm", options.algorithm.name());
    rec.set_metadata("profile", options.profile.to_string());
    rec.set_metadata("seed", options.seed.to_string());
    rec.set_metadata("static_only", options.static_only.to_string());
    rec.set_metadata("goal_x_m", s.goal.x.to_string());
    rec.set_metadata("goal_y_m", s.goal.y.to_string());
    let result = run(s, options, rec, pacer);
    match &result {
        Ok((out, cycles)) => {
            rec.set_metadata("outcome", out.result.outcome.name());
            rec.set_metadata("outcome_time_s", out.result.outcome.t_s().to_string());
            rec.set_metadata("control_cycles", cycles.to_string());
            rec.set_metadata(
                "goal_tolerance_m",
                out.prepared.config.goal_tolerance_m.to_string(),
            );
        }
        Err(e) => {
            rec.set_metadata("outcome", "error");
            rec.set_metadata("error", e.to_string());
            rec.log(
                0.0,
                foxglove::messages::log::Level::Error,
                format!("error: {e}"),
            );
        }
    }
    result.map(|(out, _)| out)
}

fn run(
    s: &Scenario,
    options: &RunOptions,
    rec: &Recording,
    pacer: Option<Pacer>,
) -> Result<(RunOutput, u64), RunError> {
    let prepared = prepare_run(s, options)?;
    let mut nav =
        Navigator::new(&s.map.grid, s.start, s.goal, prepared.params).map_err(|source| {
            RunError::Nav {
                scenario: s.name.clone(),
                source,
            }
        })?;
    let mut recorder = Recorder::new(&mut nav, rec, &s.map.grid, pacer);
    let result = simulate(
        &prepared.world,
        &s.map.grid,
        s.start,
        s.goal,
        &prepared.config,
        &mut recorder,
    );
    let cycles = recorder.cycles();
    let result = match result {
        Ok(r) => {
            recorder.finish(&r);
            r
        }
        Err(source) => {
            drop(recorder);
            return Err(RunError::Sim {
                scenario: s.name.clone(),
                source,
            });
        }
    };
    debug_assert!(!matches!(result.outcome, SimOutcome::Reached { .. }) || cycles > 0);
    Ok((
        RunOutput {
            result,
            waypoints: nav.waypoints().to_vec(),
            global_planning_ms: nav.global_planning_time().as_secs_f64() * 1e3,
            replans: nav.replans(),
            prepared,
        },
        cycles,
    ))
}
