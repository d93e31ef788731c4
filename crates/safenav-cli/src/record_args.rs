//! `--record`, `--live`, `--speed`, `--no-samples`, `--record-no-timing` of `simulate`: a run
//! with an MCAP recording and/or a Foxglove live view.

use std::path::PathBuf;
use std::time::Duration;

use anyhow::{Context, Result, bail};
use clap::Args;
use safenav_io::{
    DEFAULT_LIVE_ADDR, LiveServer, Pacer, RecordOptions, Recording, RunOptions, RunOutput,
    Scenario, record_scenario, run_scenario,
};

#[derive(Debug, Clone, Args)]
pub struct RecordArgs {
    /// Write an MCAP recording of the run (map, paths, robot, trajectories, obstacles,
    /// per-cycle numbers, log) for Foxglove; see docs/foxglove-layout.json.
    #[arg(long, value_name = "FILE.mcap")]
    pub record: Option<PathBuf>,
    /// Serve the run live over the Foxglove WebSocket protocol at ADDR (default
    /// 127.0.0.1:8765, loopback only). WARNING: any other address (0.0.0.0, a LAN address)
    /// exposes the run to the network, without authentication. Waits for a client to
    /// subscribe (unless --no-wait), paces the run at --speed, and keeps serving after the run
    /// until interrupted (Ctrl-C).
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = DEFAULT_LIVE_ADDR)]
    pub live: Option<String>,
    /// With --live: simulated seconds per wall-clock second (1 = real time).
    #[arg(long, value_name = "X", default_value_t = 1.0, requires = "live")]
    pub speed: f64,
    /// With --live: start the run at once instead of waiting for a client to subscribe.
    #[arg(long, requires = "live")]
    pub no_wait: bool,
    /// Leave out /nav/samples (every DWA sample's trajectory: the largest channel).
    #[arg(long, alias = "no-record-samples")]
    pub no_samples: bool,
    /// Record 0 for the per-cycle compute time, the only wall-clock number in a recording:
    /// two runs of the same scenario and seed then give byte-identical files.
    #[arg(long, requires = "record")]
    pub record_no_timing: bool,
}

impl RecordArgs {
    fn wanted(&self) -> bool {
        self.record.is_some() || self.live.is_some()
    }
}

/// Runs `scenario`, recorded and/or served live when asked. The recording file is created
/// before the run (an unwritable path fails first) and finalised whatever the outcome.
pub fn run(
    scenario: &Scenario,
    options: &RunOptions,
    args: &RecordArgs,
) -> Result<(RunOutput, Option<LiveServer>)> {
    if !args.wanted() {
        return Ok((run_scenario(scenario, options)?, None));
    }
    if !(args.speed.is_finite() && args.speed > 0.0) {
        bail!("--speed {}: must be a finite number > 0", args.speed);
    }
    let record_options = RecordOptions {
        samples: !args.no_samples,
        compute_time: !args.record_no_timing,
    };
    let mut rec = Recording::open(args.record.as_deref(), args.live.as_deref(), record_options)?;
    let mut pacer = None;
    if let Some(live) = rec.live() {
        let addr = live.addr();
        eprintln!(
            "safenav: live view on ws://{addr} (Foxglove: Open connection > Foxglove WebSocket)"
        );
        if !args.no_wait {
            eprintln!("safenav: waiting for a client to subscribe...");
            live.wait_for_subscriber(None);
        }
        pacer = Some(Pacer::new(args.speed)?);
    }
    let out = record_scenario(scenario, options, &mut rec, pacer);
    let (path, live) = rec.finish()?;
    if let Some(p) = &path {
        eprintln!("safenav: wrote {}", p.display());
    }
    let out = out?;
    if let Some(live) = &live {
        eprintln!(
            "safenav: run finished ({}) at {}; the live view stays up until interrupted (Ctrl-C)",
            out.result.outcome.name(),
            live.addr()
        );
    }
    Ok((out, live))
}

/// After the report of a `--live` run: serve until the process is interrupted (the Foxglove
/// app keeps what it received only while connected). Returns at once without a live server.
pub fn linger(live: Option<LiveServer>) -> Result<()> {
    let Some(_live) = live else {
        return Ok(());
    };
    use std::io::Write as _;
    std::io::stdout().flush().context("cannot flush stdout")?;
    loop {
        std::thread::sleep(Duration::from_secs(3600));
    }
}

/// One run recorded to `path` with the default channels (the demo's `run.mcap`).
pub fn record_to(
    scenario: &Scenario,
    options: &RunOptions,
    path: &std::path::Path,
) -> Result<RunOutput> {
    let mut rec = Recording::open(Some(path), None, RecordOptions::default())?;
    let out = record_scenario(scenario, options, &mut rec, None);
    rec.finish()?;
    Ok(out?)
}
