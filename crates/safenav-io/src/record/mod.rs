//! Recordings of simulated runs in MCAP (the format Foxglove and rosbag2 read) and a live view
//! over the Foxglove WebSocket protocol, with the official `foxglove` crate.
//!
//! - `topics.rs`: the channel list (topic, schema, cadence), the documented contract;
//! - `convert.rs`: safenav types as `foxglove.*` messages;
//! - `cycle.rs`: the per-cycle JSON numbers of `/nav/cycle`;
//! - `session.rs`: a [`Recording`] (context, channels, MCAP sink on an atomically written
//!   file, live server), stamped with simulated time from a fixed epoch;
//! - `recorder.rs`: the [`Recorder`] controller that wraps a navigator and records each cycle;
//! - `live.rs`: the WebSocket server and the real-time [`Pacer`];
//! - `run.rs`: [`record_scenario`], a scenario run with a recording.
//!
//! ```no_run
//! use safenav_io::{RecordOptions, Recording, RunOptions, load_builtin_scenario, record_scenario};
//!
//! let scenario = load_builtin_scenario("paper-20").unwrap();
//! let mut rec = Recording::open(Some("run.mcap".as_ref()), None, RecordOptions::default()).unwrap();
//! let options = RunOptions {
//!     algorithm: safenav::NavAlgorithm::Fusion,
//!     profile: safenav::Profile::Safenav,
//!     seed: 1,
//!     static_only: false,
//! };
//! let out = record_scenario(&scenario, &options, &mut rec, None);
//! rec.finish().unwrap();
//! println!("{}", out.unwrap().result.outcome.name());
//! ```

mod convert;
mod cycle;
mod error;
mod live;
mod recorder;
mod run;
mod session;
mod topics;

pub use convert::{BASE_FRAME, MAP_FRAME};
pub use cycle::{CYCLE_SCHEMA_NAME, CycleRecord, cycle_json_schema};
pub use error::RecordError;
pub use live::{DEFAULT_LIVE_ADDR, LiveServer, Pacer, parse_live_addr};
pub use recorder::Recorder;
pub use run::record_scenario;
pub use session::{RECORDING_EPOCH_S, RecordOptions, Recording, log_time_ns};
pub use topics::{Cadence, TOPICS, Topic};
