//! Atomic output: the one way this project writes a file (figures, animations, CSVs, reports,
//! JSON, exported maps, recordings).
//!
//! Writing in place leaves a truncated file under the final name when the run is killed or a
//! write fails half-way, and a reader (a browser refreshing an SVG, a script reading a CSV) can
//! see a half-written file. So the bytes go to a temporary file in the same folder (same file
//! system, so the final rename is atomic), which is flushed, synced and renamed over the final
//! name only when complete. Until then an existing file keeps its old contents; on any failure
//! the temporary file is removed (a process killed outright can leave a `.NAME.*.tmp` behind,
//! never a partial file under NAME).
//!
//! Two forms: [`write_atomic`] runs a closure that writes to an `impl Write`, and [`AtomicFile`]
//! is a guard (`Write + Seek`, for writers such as an MCAP recorder that keep the file open for
//! a whole run) that replaces the final file on [`AtomicFile::commit`] and discards everything
//! when dropped without it.

use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use tempfile::NamedTempFile;

/// Why an output file could not be written. The final path holds its previous contents (or
/// nothing), never a partial file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WriteError {
    /// The temporary file could not be created in the final file's folder (it does not exist,
    /// is not writable, is not a folder, ...).
    #[error("{}: cannot write: cannot create a temporary file in {}: {source}", path.display(), dir.display())]
    Create {
        /// The file that was to be written.
        path: PathBuf,
        /// Its folder.
        dir: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// Writing, flushing or syncing the contents failed (disk full, I/O error, or the writer's
    /// own error).
    #[error("{}: cannot write: {source}", path.display())]
    Write {
        /// The file that was to be written.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The complete temporary file could not be renamed over the final name (the folder
    /// vanished, the final name is a directory, ...).
    #[error("{}: cannot write: cannot move the finished file into place: {source}", path.display())]
    Commit {
        /// The file that was to be written.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
}

impl WriteError {
    /// The file that could not be written.
    pub fn path(&self) -> &Path {
        match self {
            WriteError::Create { path, .. }
            | WriteError::Write { path, .. }
            | WriteError::Commit { path, .. } => path,
        }
    }
}

/// A file being written atomically: write to it (it is buffered), then [`commit`](Self::commit).
/// Dropped without committing, it removes its temporary file and leaves the final path as it was.
#[derive(Debug)]
pub struct AtomicFile {
    out: BufWriter<NamedTempFile>,
    path: PathBuf,
}

impl AtomicFile {
    /// Starts writing `path`: creates the temporary file beside it (named `.NAME.XXXXXX.tmp`).
    /// The folder must exist.
    pub fn create(path: impl AsRef<Path>) -> Result<Self, WriteError> {
        let path = path.as_ref().to_path_buf();
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name = path
            .file_name()
            .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
        let prefix = format!(".{name}.");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".tmp");
        // What `File::create` gives (0666 less the umask), not tempfile's private 0600: the
        // outputs are figures and tables meant to be shared.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt as _;
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        let temp = builder
            .tempfile_in(&dir)
            .map_err(|source| WriteError::Create {
                path: path.clone(),
                dir,
                source,
            })?;
        Ok(Self {
            out: BufWriter::new(temp),
            path,
        })
    }

    /// The final path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Flushes, syncs to disk and renames the temporary file over the final path. On failure
    /// the temporary file is removed and the final path is untouched.
    pub fn commit(self) -> Result<(), WriteError> {
        let path = self.path;
        let write_err = |source| WriteError::Write {
            path: path.clone(),
            source,
        };
        let temp = self
            .out
            .into_inner()
            .map_err(|e| write_err(e.into_error()))?;
        // Synced before the rename, so that after a crash the final name holds either the old
        // or the new contents, never an empty file.
        temp.as_file().sync_all().map_err(write_err)?;
        temp.persist(&path).map_err(|e| WriteError::Commit {
            path: path.clone(),
            source: e.error,
        })?;
        Ok(())
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.out.write(buf)
    }

    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        self.out.write_all(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.out.flush()
    }
}

impl Seek for AtomicFile {
    fn seek(&mut self, pos: SeekFrom) -> std::io::Result<u64> {
        self.out.seek(pos)
    }
}

/// Writes `path` atomically with `write`, which gets a buffered `impl Write`: the final path is
/// replaced only when `write` returns `Ok` and the file is complete on disk; when `write` fails
/// its error is returned (naming `path`) and nothing is left behind.
pub fn write_atomic<F>(path: impl AsRef<Path>, write: F) -> Result<(), WriteError>
where
    F: FnOnce(&mut AtomicFile) -> std::io::Result<()>,
{
    let mut file = AtomicFile::create(path)?;
    if let Err(source) = write(&mut file) {
        return Err(WriteError::Write {
            path: file.path.clone(),
            source,
        });
    }
    file.commit()
}

/// Writes `bytes` to `path` atomically (see [`write_atomic`]).
pub fn write_file_atomic(
    path: impl AsRef<Path>,
    bytes: impl AsRef<[u8]>,
) -> Result<(), WriteError> {
    write_atomic(path, |w| w.write_all(bytes.as_ref()))
}
