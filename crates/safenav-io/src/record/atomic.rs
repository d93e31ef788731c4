//! A file that appears under its name only when complete: written to a temporary file in the
//! same folder, renamed over the target at the end (a rename within one file system is atomic,
//! so a reader never sees half a recording, and a failed run leaves no file behind).

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use super::error::RecordError;

/// The temporary file of a recording under way.
#[derive(Debug)]
pub struct AtomicFile {
    target: PathBuf,
    temp: PathBuf,
    committed: bool,
}

impl AtomicFile {
    /// Creates the temporary file next to `target` (so an unwritable folder fails here, before
    /// any work). The parent folder must exist.
    pub fn create(target: &Path) -> Result<(Self, BufWriter<File>), RecordError> {
        let io_err = |source| RecordError::Io {
            path: target.to_path_buf(),
            source,
        };
        let name = target.file_name().ok_or_else(|| {
            io_err(io::Error::new(
                io::ErrorKind::InvalidInput,
                "not a file name",
            ))
        })?;
        if target.is_dir() {
            return Err(io_err(io::Error::new(
                io::ErrorKind::IsADirectory,
                "is a directory",
            )));
        }
        let mut temp_name = std::ffi::OsString::from(".");
        temp_name.push(name);
        temp_name.push(format!(".tmp-{}", std::process::id()));
        let temp = target.with_file_name(temp_name);
        let file = File::create(&temp).map_err(io_err)?;
        Ok((
            Self {
                target: target.to_path_buf(),
                temp,
                committed: false,
            },
            BufWriter::new(file),
        ))
    }

    /// The final path.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Flushes and syncs `writer` (the temporary file) and renames it to the target.
    pub fn commit(mut self, writer: BufWriter<File>) -> Result<PathBuf, RecordError> {
        let io_err = |source| RecordError::Io {
            path: self.target.clone(),
            source,
        };
        let file = writer.into_inner().map_err(|e| io_err(e.into_error()))?;
        file.sync_all().map_err(io_err)?;
        drop(file);
        std::fs::rename(&self.temp, &self.target).map_err(io_err)?;
        self.committed = true;
        Ok(self.target.clone())
    }
}

impl Drop for AtomicFile {
    /// A recording that was never committed leaves no temporary file behind.
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}

/// Writes `bytes` to `path` atomically (temporary file + rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<PathBuf, RecordError> {
    let (file, mut writer) = AtomicFile::create(path)?;
    writer.write_all(bytes).map_err(|source| RecordError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    file.commit(writer)
}
