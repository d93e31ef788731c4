//! A recording session: one Foxglove context with every channel of [`super::topics::TOPICS`],
//! and its sinks: an MCAP file (written atomically) and/or a live WebSocket server. Messages
//! are stamped with simulated time from [`RECORDING_EPOCH_S`], never the wall clock, so two
//! runs of the same scenario and seed give byte-identical files (with compute times left out).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use foxglove::messages::{
    FrameTransform, Grid, Log, PoseInFrame, PosesInFrame, SceneUpdate, Vector3,
};
use foxglove::{Channel, Context, McapWriteOptions, McapWriterHandle, RawChannel, Schema};
use safenav::Pose2;

use super::convert::{BASE_FRAME, MAP_FRAME, timestamp, yaw_quaternion};
use super::cycle::{CYCLE_SCHEMA_NAME, CycleRecord, cycle_json_schema};
use super::error::RecordError;
use super::live::LiveServer;
use super::topics;
use crate::write::AtomicFile;

/// Simulated time 0 is this Unix time (2023-01-01T00:00:00Z, the paper's year): a fixed epoch,
/// so timestamps depend on the run only.
pub const RECORDING_EPOCH_S: u64 = 1_672_531_200;

/// What goes into a recording.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RecordOptions {
    /// Write `/nav/samples` (every DWA sample's trajectory; the largest channel).
    pub samples: bool,
    /// Write each cycle's wall-clock compute time into `/nav/cycle`. The only field that
    /// differs between two runs of the same scenario and seed: leave it out for byte-identical
    /// files.
    pub compute_time: bool,
}

impl Default for RecordOptions {
    fn default() -> Self {
        Self {
            samples: true,
            compute_time: true,
        }
    }
}

/// Nanoseconds since the Unix epoch of simulated time `t_s` (negative or non-finite times
/// count as 0).
pub fn log_time_ns(t_s: f64) -> u64 {
    let t = if t_s.is_finite() && t_s > 0.0 {
        t_s
    } else {
        0.0
    };
    RECORDING_EPOCH_S * 1_000_000_000 + (t * 1e9).round() as u64
}

/// The typed channels.
pub(crate) struct Channels {
    pub map: Channel<Grid>,
    pub clearance: Channel<Grid>,
    pub global_path: Channel<PosesInFrame>,
    pub key_nodes: Channel<SceneUpdate>,
    pub log: Channel<Log>,
    pub tf: Channel<FrameTransform>,
    pub pose: Channel<PoseInFrame>,
    pub footprint: Channel<SceneUpdate>,
    pub local_goal: Channel<SceneUpdate>,
    pub trajectory: Channel<PosesInFrame>,
    pub samples: Option<Channel<SceneUpdate>>,
    pub moving: Channel<SceneUpdate>,
    pub sensed: Channel<SceneUpdate>,
    pub cycle: Arc<RawChannel>,
}

/// An open recording: channels plus an MCAP file and/or a live server.
pub struct Recording {
    // Kept alive: the channels and sinks are bound to it.
    _ctx: Arc<Context>,
    pub(crate) ch: Channels,
    pub(crate) options: RecordOptions,
    file: Option<McapWriterHandle<AtomicFile>>,
    path: Option<PathBuf>,
    live: Option<LiveServer>,
    metadata: BTreeMap<String, String>,
}

impl std::fmt::Debug for Recording {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recording")
            .field("options", &self.options)
            .field("path", &self.path)
            .field("live", &self.live.as_ref().map(LiveServer::addr))
            .finish()
    }
}

impl Recording {
    /// A recording to `file` (created now, in its folder, so an unwritable path fails before
    /// the run) and/or served live at `live` (`HOST:PORT`). Neither: channels with no sink.
    pub fn open(
        file_path: Option<&Path>,
        live: Option<&str>,
        options: RecordOptions,
    ) -> Result<Self, RecordError> {
        let ctx = Context::new();
        // Bind the live server first: an address in use fails before any file is created.
        let live = live.map(|addr| LiveServer::start(addr, &ctx)).transpose()?;
        let file = match file_path {
            Some(path) => {
                // A directory would only fail at the final rename, after the whole run.
                if path.is_dir() || path.file_name().is_none() {
                    return Err(RecordError::BadPath {
                        path: path.to_path_buf(),
                        reason: "is a directory, not a file name",
                    });
                }
                let writer = AtomicFile::create(path)?;
                // No compression: the MCAP crate's lz4 and zstd are C libraries (see README).
                let write_options = McapWriteOptions::default().compression(None);
                let handle = foxglove::McapWriter::with_options(write_options)
                    .context(&ctx)
                    .create(writer)
                    .map_err(|e| RecordError::Mcap {
                        path: path.to_path_buf(),
                        reason: e.to_string(),
                    })?;
                Some(handle)
            }
            None => None,
        };
        let path = file.as_ref().and(file_path.map(Path::to_path_buf));
        let ch = build_channels(&ctx, options.samples).map_err(|e| RecordError::Mcap {
            path: path.clone().unwrap_or_default(),
            reason: e,
        })?;
        Ok(Self {
            _ctx: ctx,
            ch,
            options,
            file,
            path,
            live,
            metadata: BTreeMap::new(),
        })
    }

    /// The live server, when serving.
    pub fn live(&self) -> Option<&LiveServer> {
        self.live.as_ref()
    }

    /// The recording's final path, when writing a file.
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// A key of the `safenav.run` metadata record written when the file is finished
    /// (scenario, seed, outcome, ...).
    pub fn set_metadata(&mut self, key: &str, value: impl Into<String>) {
        self.metadata.insert(key.into(), value.into());
    }

    /// A `/log` message at simulated time `t_s`.
    pub fn log(&self, t_s: f64, level: foxglove::messages::log::Level, message: impl Into<String>) {
        let ns = log_time_ns(t_s);
        self.ch.log.log_with_time(
            &Log {
                timestamp: Some(timestamp(ns)),
                level: level as i32,
                message: message.into(),
                name: "safenav".into(),
                file: String::new(),
                line: 0,
            },
            ns,
        );
    }

    /// The robot's pose on `/tf` and `/robot/pose` at `t_s`.
    pub fn log_pose(&self, t_s: f64, pose: Pose2) {
        let ns = log_time_ns(t_s);
        self.ch.tf.log_with_time(
            &FrameTransform {
                timestamp: Some(timestamp(ns)),
                parent_frame_id: MAP_FRAME.into(),
                child_frame_id: BASE_FRAME.into(),
                translation: Some(Vector3 {
                    x: pose.x,
                    y: pose.y,
                    z: 0.0,
                }),
                rotation: Some(yaw_quaternion(pose.yaw)),
            },
            ns,
        );
        self.ch
            .pose
            .log_with_time(&super::convert::pose_in_map(ns, pose), ns);
    }

    /// `/nav/cycle` at `t_s`.
    pub(crate) fn log_cycle(&self, t_s: f64, record: &CycleRecord) {
        // A struct of numbers, options and static strings always serialises.
        if let Ok(bytes) = serde_json::to_vec(record) {
            self.ch.cycle.log_with_meta(
                &bytes,
                foxglove::PartialMetadata::with_log_time(log_time_ns(t_s)),
            );
        }
    }

    /// Writes the metadata record, finalises the MCAP file and renames it into place; the live
    /// server (if any) is returned still serving, for the caller to keep or stop.
    pub fn finish(mut self) -> Result<(Option<PathBuf>, Option<LiveServer>), RecordError> {
        let live = self.live.take();
        let (Some(handle), Some(path)) = (self.file.take(), self.path.clone()) else {
            return Ok((None, live));
        };
        let mcap_err = |e: foxglove::FoxgloveError| RecordError::Mcap {
            path: path.clone(),
            reason: e.to_string(),
        };
        let metadata = std::mem::take(&mut self.metadata);
        handle
            .write_metadata("safenav.run", metadata)
            .map_err(mcap_err)?;
        let writer = handle.close().map_err(mcap_err)?;
        writer.commit()?;
        Ok((Some(path), live))
    }
}

fn build_channels(ctx: &Arc<Context>, samples: bool) -> Result<Channels, String> {
    let cycle = ctx
        .channel_builder(topics::CYCLE)
        .message_encoding("json")
        .schema(Schema::new(
            CYCLE_SCHEMA_NAME,
            "jsonschema",
            cycle_json_schema().into_bytes(),
        ))
        .build_raw()
        .map_err(|e| e.to_string())?;
    Ok(Channels {
        map: ctx.channel_builder(topics::MAP).build(),
        clearance: ctx.channel_builder(topics::CLEARANCE).build(),
        global_path: ctx.channel_builder(topics::GLOBAL_PATH).build(),
        key_nodes: ctx.channel_builder(topics::KEY_NODES).build(),
        log: ctx.channel_builder(topics::LOG).build(),
        tf: ctx.channel_builder(topics::TF).build(),
        pose: ctx.channel_builder(topics::POSE).build(),
        footprint: ctx.channel_builder(topics::FOOTPRINT).build(),
        local_goal: ctx.channel_builder(topics::LOCAL_GOAL).build(),
        trajectory: ctx.channel_builder(topics::TRAJECTORY).build(),
        samples: samples.then(|| ctx.channel_builder(topics::SAMPLES).build()),
        moving: ctx.channel_builder(topics::MOVING).build(),
        sensed: ctx.channel_builder(topics::SENSED).build(),
        cycle,
    })
}
