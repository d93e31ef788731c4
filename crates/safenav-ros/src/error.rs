//! Why an incoming message was refused: one variant per input, naming the topic's field.

/// A message the node cannot use. The node never drives on such input: it keeps the robot
/// stopped (or keeps the previous good value) and says why on its status topic.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InputError {
    /// A field is NaN or infinite.
    #[error("{topic}: field `{field}` is not finite ({value})")]
    NotFinite {
        /// The message kind (`map`, `odom`, `goal`, `tf`, `scan`).
        topic: &'static str,
        /// The field, ROS spelling (`pose.pose.position.x`).
        field: &'static str,
        /// The bad value.
        value: f64,
    },
    /// `data.len()` of an occupancy grid does not equal `width * height`.
    #[error(
        "map: data has {actual} cells, info.width x info.height = {width} x {height} = {expected}"
    )]
    MapSize {
        /// `info.width`.
        width: u32,
        /// `info.height`.
        height: u32,
        /// `width * height`.
        expected: u64,
        /// `data.len()`.
        actual: usize,
    },
    /// An occupancy value outside `-1..=100`.
    #[error("map: data[{index}] = {value} is outside -1 (unknown) ..= 100")]
    MapValue {
        /// Index into `data`.
        index: usize,
        /// The value.
        value: i8,
    },
    /// A field is out of its range (a rotated map, a zero resolution, a quaternion of length 0).
    #[error("{topic}: field `{field}`: {reason}")]
    Field {
        /// The message kind.
        topic: &'static str,
        /// The field.
        field: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// The grid itself was refused by safenav.
    #[error("map: {0}")]
    Grid(#[from] safenav::GridError),
}

/// `Ok(value)` when finite, else [`InputError::NotFinite`].
pub fn finite(topic: &'static str, field: &'static str, value: f64) -> Result<f64, InputError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(InputError::NotFinite {
            topic,
            field,
            value,
        })
    }
}
