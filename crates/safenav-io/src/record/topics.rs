//! The channels of a recording: topic names, their schemas and how often each is written.
//! This table is the documentation (README "Recordings and Foxglove") and what the Python
//! reader test checks against; change them together.

/// How often a channel gets a message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cadence {
    /// Once, at the start of the run (t = 0).
    Once,
    /// Exactly once per control cycle.
    PerCycle,
    /// Once per control cycle, plus once for the final state after the outcome.
    PerCyclePlusFinal,
    /// At the start and whenever it changes (the global path: on every replan).
    OnChange,
    /// On events (start, local goal passed, replan, evasion, errors, outcome).
    Events,
}

/// One channel of a recording.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Topic {
    /// Topic name.
    pub name: &'static str,
    /// Schema name (`foxglove.*` protobuf, or `safenav.Cycle` JSON).
    pub schema: &'static str,
    /// How often it is written.
    pub cadence: Cadence,
    /// What it shows.
    pub what: &'static str,
}

/// The map (occupancy grid).
pub const MAP: &str = "/map";
/// The clearance field of the map.
pub const CLEARANCE: &str = "/map/clearance";
/// Cells the map lacked, once sensed.
pub const SENSED: &str = "/map/sensed";
/// The global path's waypoints.
pub const GLOBAL_PATH: &str = "/nav/global_path";
/// The key turning nodes.
pub const KEY_NODES: &str = "/nav/key_nodes";
/// The current local goal.
pub const LOCAL_GOAL: &str = "/nav/local_goal";
/// The chosen predicted trajectory.
pub const TRAJECTORY: &str = "/nav/trajectory";
/// Every sampled trajectory, coloured by score.
pub const SAMPLES: &str = "/nav/samples";
/// Per-cycle numbers for the Plot panel.
pub const CYCLE: &str = "/nav/cycle";
/// The robot's pose.
pub const POSE: &str = "/robot/pose";
/// The robot's footprint.
pub const FOOTPRINT: &str = "/robot/footprint";
/// Moving obstacles as the robot tracks them, with predictions.
pub const MOVING: &str = "/obstacles/moving";
/// The map -> base_link transform.
pub const TF: &str = "/tf";
/// Events.
pub const LOG: &str = "/log";

/// Every channel, in the order they are first written. `SAMPLES` is left out with
/// `--no-samples`.
pub const TOPICS: [Topic; 14] = [
    Topic {
        name: MAP,
        schema: "foxglove.Grid",
        cadence: Cadence::Once,
        what: "the map: uint8 occupancy 0 free / 100 occupied / 255 unknown, resolution and origin of the map",
    },
    Topic {
        name: CLEARANCE,
        schema: "foxglove.Grid",
        cadence: Cadence::Once,
        what: "exact clearance of each cell centre (float32 m, capped at 1 m)",
    },
    Topic {
        name: GLOBAL_PATH,
        schema: "foxglove.PosesInFrame",
        cadence: Cadence::OnChange,
        what: "the global path's waypoints (the local goals), start first",
    },
    Topic {
        name: KEY_NODES,
        schema: "foxglove.SceneUpdate",
        cadence: Cadence::OnChange,
        what: "the global path as a line and its key turning nodes as spheres",
    },
    Topic {
        name: LOG,
        schema: "foxglove.Log",
        cadence: Cadence::Events,
        what: "start, local goal passed, replan, evasion, no admissible command, errors, outcome",
    },
    Topic {
        name: TF,
        schema: "foxglove.FrameTransform",
        cadence: Cadence::PerCyclePlusFinal,
        what: "map -> base_link, so the 3D panel can follow the robot",
    },
    Topic {
        name: POSE,
        schema: "foxglove.PoseInFrame",
        cadence: Cadence::PerCyclePlusFinal,
        what: "the robot's pose in map",
    },
    Topic {
        name: FOOTPRINT,
        schema: "foxglove.SceneUpdate",
        cadence: Cadence::PerCycle,
        what: "the robot's disc and heading arrow, in base_link",
    },
    Topic {
        name: LOCAL_GOAL,
        schema: "foxglove.SceneUpdate",
        cadence: Cadence::PerCycle,
        what: "the current local goal",
    },
    Topic {
        name: TRAJECTORY,
        schema: "foxglove.PosesInFrame",
        cadence: Cadence::PerCycle,
        what: "the chosen predicted trajectory",
    },
    Topic {
        name: SAMPLES,
        schema: "foxglove.SceneUpdate",
        cadence: Cadence::PerCycle,
        what: "every DWA sample's trajectory, blue (worst) to yellow (best), inadmissible ones dim red",
    },
    Topic {
        name: MOVING,
        schema: "foxglove.SceneUpdate",
        cadence: Cadence::PerCycle,
        what: "tracked moving obstacles: shape, velocity arrow, constant-velocity predictions over the DWA horizon",
    },
    Topic {
        name: SENSED,
        schema: "foxglove.SceneUpdate",
        cadence: Cadence::PerCycle,
        what: "obstacle cells the map lacked, once sensed",
    },
    Topic {
        name: CYCLE,
        schema: "safenav.Cycle",
        cadence: Cadence::PerCycle,
        what: "JSON: v, omega, scores and weights, weight mode, adaptive conditions, clearances, compute time",
    },
];
