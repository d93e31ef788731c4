//! Every file the CLI writes goes through here: atomically (a temporary file beside the final
//! one, renamed into place when complete, see [`safenav_io::write_atomic`]), into an output
//! folder created first.

use std::path::Path;

use anyhow::{Context, Result};

/// Creates the output folder `dir` (and its parents) if it does not exist.
pub fn create_out_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("{}: cannot create the output folder", dir.display()))
}

/// Writes `bytes` to `path` atomically: the final name never holds a partial file. The error
/// names the path and why.
pub fn write_output(path: &Path, bytes: impl AsRef<[u8]>) -> Result<()> {
    Ok(safenav_io::write_file_atomic(path, bytes)?)
}
