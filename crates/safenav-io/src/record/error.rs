//! Why a recording or a live view could not be made.

use std::path::PathBuf;

/// Errors of recordings and the live view; each names the file or address.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The recording file could not be created, written or moved into place.
    #[error("recording {0}")]
    Write(#[from] crate::write::WriteError),
    /// The recording's path is not a file name (a directory, an empty path).
    #[error("recording {}: {reason}", path.display())]
    BadPath {
        /// The recording's path.
        path: PathBuf,
        /// Why it is refused.
        reason: &'static str,
    },
    /// The MCAP writer failed.
    #[error("recording {}: {reason}", path.display())]
    Mcap {
        /// The recording's path.
        path: PathBuf,
        /// The writer's message.
        reason: String,
    },
    /// The live view's address is not `HOST:PORT`.
    #[error("--live address {addr:?}: {reason}")]
    BadAddress {
        /// What was given.
        addr: String,
        /// Why it is refused.
        reason: String,
    },
    /// The live view's address is taken by another program.
    #[error(
        "--live address {addr} is already in use (another safenav --live or Foxglove bridge?); pick another port"
    )]
    AddressInUse {
        /// The address.
        addr: String,
    },
    /// The live view's server could not start.
    #[error("--live {addr}: {reason}")]
    Live {
        /// The address.
        addr: String,
        /// The server's message.
        reason: String,
    },
    /// `--speed` is not a finite number > 0.
    #[error("--speed {value}: must be a finite number > 0")]
    BadSpeed {
        /// What was given.
        value: f64,
    },
}
