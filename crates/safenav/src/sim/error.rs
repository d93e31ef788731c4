//! Why a simulation, a world or a random obstacle set could not be built.

use crate::grid::Cell;

/// Why the simulator refused its input. Every variant names the offending parameter or field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A parameter (of [`SimConfig`](crate::SimConfig), [`RandomObstacleParams`](crate::RandomObstacleParams),
    /// a start pose, a goal, a moving obstacle built with [`MovingObstacle::new`](crate::MovingObstacle::new), ...)
    /// is out of range.
    #[error("parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter's name, as spelled in the API (`dt_s`, `sensor_range_m`, ...).
        name: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// A field of the moving obstacle at `index` of a [`World`](crate::World) is out of range.
    #[error("moving obstacle {index}: field `{field}`: {reason}")]
    InvalidObstacle {
        /// Index of the obstacle in the list given to [`World::new`](crate::World::new).
        index: usize,
        /// The field's name (`speed_m_s`, `shape.half_side_m`, ...).
        field: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// The planner's map and the true grid do not describe the same cells.
    #[error("the map and the true grid differ in `{field}`: map {map}, truth {truth}")]
    MapMismatch {
        /// Which property differs (`width`, `height`, `resolution_m`, `origin.x`, `origin.y`).
        field: &'static str,
        /// The map's value.
        map: f64,
        /// The true grid's value.
        truth: f64,
    },
    /// A cell given to [`with_unmapped_obstacles`](crate::with_unmapped_obstacles) is outside
    /// the grid.
    #[error("cell {cell} is outside the {width} x {height} grid")]
    CellOutOfBounds {
        /// The offending cell.
        cell: Cell,
        /// Grid width (cells).
        width: usize,
        /// Grid height (cells).
        height: usize,
    },
    /// `max_time_s / dt_s` asks for more steps than [`MAX_SIM_STEPS`](crate::MAX_SIM_STEPS).
    #[error(
        "`max_time_s` / `dt_s` = {steps} steps exceeds the limit of {max} steps (memory for the trace)"
    )]
    TooManySteps {
        /// Steps asked for.
        steps: f64,
        /// The limit.
        max: usize,
    },
    /// The global path is too short to place an obstacle away from its ends.
    #[error(
        "parameter `global_path`: length {length_m:.3} m leaves nothing after the end margins of {margin_m:.3} m on each side"
    )]
    PathTooShort {
        /// Length of the path (m).
        length_m: f64,
        /// `end_margin_m` at each end (m).
        margin_m: f64,
    },
    /// No admissible placement was found for one random obstacle.
    #[error(
        "random obstacle {index}: no placement in free space after {attempts} attempts (map too cluttered near the path?)"
    )]
    CannotPlaceObstacle {
        /// Index of the obstacle.
        index: usize,
        /// Attempts made (`max_attempts`).
        attempts: usize,
    },
}

/// Shorthand used by the validators: an [`SimError::InvalidParameter`].
pub(crate) fn invalid(name: &'static str, reason: impl Into<String>) -> SimError {
    SimError::InvalidParameter {
        name,
        reason: reason.into(),
    }
}

/// Checks that `value` is finite and `> 0`.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<(), SimError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(
            name,
            format!("must be a finite number > 0, got {value}"),
        ))
    }
}

/// Checks that `value` is finite and `>= 0`.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<(), SimError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(invalid(
            name,
            format!("must be a finite number >= 0, got {value}"),
        ))
    }
}
