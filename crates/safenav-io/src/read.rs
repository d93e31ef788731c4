//! Bounded reading: the one place every loader of this crate reads a file.
//!
//! A map or scenario path can name anything: a FIFO nobody writes to (an unguarded `open` blocks
//! forever), `/dev/zero` (an unguarded `read_to_end` grows until the machine runs out of memory),
//! a directory, a socket, a file that another process keeps appending to. So:
//!
//! - only regular files are read: the metadata is checked before opening, and the file is opened
//!   non-blocking (so that a file swapped for a FIFO between the check and the `open` cannot block
//!   either) and checked again on the open handle, so the checks apply to what is actually read;
//! - symbolic links are resolved by that one `open` (a loop is [`ReadError::SymlinkLoop`]);
//! - each kind of file has a size cap ([`ReadLimits`]), checked from the metadata before reading
//!   and enforced while reading (`take(cap + 1)`), so a file that grows cannot get past it.

use std::io::Read;
use std::path::{Path, PathBuf};

use safenav::MAX_GRID_CELLS;

/// Default cap of a text file (YAML, TOML, `.scen`, ASCII grid, Moving AI `.map`): 16 MiB, far
/// above any real one (the largest Moving AI maps are 1024 x 1024, about 1 MiB).
pub const MAX_TEXT_FILE_BYTES: u64 = 16 << 20;

/// Cap of an image file (PGM, PNG): the most an image with [`MAX_GRID_CELLS`] pixels can take.
/// The widest pixel a loader accepts is 16-bit RGBA (8 bytes); a PNG stored without compression
/// adds one filter byte per row (one per pixel for a one-pixel-wide image) and a little zlib and
/// chunk framing, and an ASCII (P2) sample is at most 6 bytes, so 9 bytes per cell plus 1 MiB
/// of headers covers every image that can become an allowed grid. About 2.25 GiB.
pub const MAX_IMAGE_FILE_BYTES: u64 = 9 * MAX_GRID_CELLS as u64 + (1 << 20);

/// What a file is read as; picks its cap in [`ReadLimits`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// YAML, TOML, `.scen`, ASCII grids, Moving AI maps.
    Text,
    /// PGM and PNG images.
    Image,
}

impl FileKind {
    /// How messages name the kind: "a text file", "an image".
    pub fn name(self) -> &'static str {
        match self {
            FileKind::Text => "a text file",
            FileKind::Image => "an image",
        }
    }
}

/// Size caps of the files a loader reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReadLimits {
    /// Cap of a text file (bytes). Default [`MAX_TEXT_FILE_BYTES`].
    pub text_bytes: u64,
    /// Cap of an image file (bytes). Default [`MAX_IMAGE_FILE_BYTES`]; raising it gains nothing,
    /// since a larger image cannot become a grid.
    pub image_bytes: u64,
    /// The option that raises `text_bytes`, named in the error when a text file is too large
    /// (the CLI sets `--max-text-mib`). `None`: the message names no option.
    pub text_option: Option<&'static str>,
}

impl Default for ReadLimits {
    fn default() -> Self {
        Self {
            text_bytes: MAX_TEXT_FILE_BYTES,
            image_bytes: MAX_IMAGE_FILE_BYTES,
            text_option: None,
        }
    }
}

impl ReadLimits {
    /// The cap of `kind` (bytes).
    pub fn cap(&self, kind: FileKind) -> u64 {
        match kind {
            FileKind::Text => self.text_bytes,
            FileKind::Image => self.image_bytes,
        }
    }

    fn raise_hint(&self, kind: FileKind) -> String {
        match (kind, self.text_option) {
            (FileKind::Text, Some(option)) => format!("; {option} raises it"),
            (FileKind::Text, None) => "; ReadLimits::text_bytes raises it".into(),
            (FileKind::Image, _) => format!(
                " (the largest image a grid of at most {MAX_GRID_CELLS} cells can come from)"
            ),
        }
    }
}

/// Why a file could not be read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReadError {
    /// The operating system refused (no such file, permission denied, ...).
    #[error("{}: cannot read file: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The path names something other than a regular file.
    #[error("{}: is {what}, not a regular file", path.display())]
    NotRegularFile {
        /// The path.
        path: PathBuf,
        /// What it is: "a directory", "a FIFO (named pipe)", "a character device", ...
        what: &'static str,
    },
    /// Following the path's symbolic links never ends.
    #[error("{}: cannot read file: symbolic link loop (too many levels of symbolic links)", path.display())]
    SymlinkLoop {
        /// The path.
        path: PathBuf,
    },
    /// The file's metadata gives a size above its kind's cap.
    #[error(
        "{}: file of {size} bytes is larger than the {} cap for {}{hint}",
        path.display(),
        bytes_text(*cap),
        kind.name()
    )]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size (bytes), from the metadata.
        size: u64,
        /// The cap (bytes).
        cap: u64,
        /// The kind of file.
        kind: FileKind,
        /// What raises the cap, or why it cannot be raised, ready to append.
        hint: String,
    },
    /// More than the cap came out of the file while reading it, although its metadata said less
    /// (it grew while being read, or misreports its size).
    #[error(
        "{}: more than the {} cap for {} was read (the file grew while being read){hint}",
        path.display(),
        bytes_text(*cap),
        kind.name()
    )]
    Grew {
        /// The file.
        path: PathBuf,
        /// The cap (bytes).
        cap: u64,
        /// The kind of file.
        kind: FileKind,
        /// What raises the cap, or why it cannot be raised, ready to append.
        hint: String,
    },
}

impl ReadError {
    /// The file the error is about.
    pub fn path(&self) -> &Path {
        match self {
            ReadError::Io { path, .. }
            | ReadError::NotRegularFile { path, .. }
            | ReadError::SymlinkLoop { path }
            | ReadError::TooLarge { path, .. }
            | ReadError::Grew { path, .. } => path,
        }
    }
}

/// `16 MiB (16777216 bytes)`, or plain bytes below 1 MiB.
fn bytes_text(bytes: u64) -> String {
    const MIB: u64 = 1 << 20;
    if bytes >= MIB && bytes.is_multiple_of(MIB) {
        format!("{} MiB ({bytes} bytes)", bytes / MIB)
    } else if bytes >= MIB {
        format!("{:.1} MiB ({bytes} bytes)", bytes as f64 / MIB as f64)
    } else {
        format!("{bytes} bytes")
    }
}

/// Reads the whole regular file at `path`, at most the cap of `kind` in `limits`.
pub fn read_bounded(
    path: &Path,
    kind: FileKind,
    limits: &ReadLimits,
) -> Result<Vec<u8>, ReadError> {
    let io_err = |source: std::io::Error| classify_io(path, source);
    // Before opening: a FIFO without a writer would block a plain `open`.
    let meta = std::fs::metadata(path).map_err(io_err)?;
    check_metadata(path, &meta, kind, limits)?;
    let file = open_nonblocking(path).map_err(io_err)?;
    // On the handle: the file opened is the file checked, even if the path changed meanwhile.
    let meta = file.metadata().map_err(io_err)?;
    check_metadata(path, &meta, kind, limits)?;
    read_capped(file, meta.len(), path, kind, limits)
}

/// Reads `reader` to its end, refusing more than the cap of `kind`: at most `cap + 1` bytes are
/// ever read, so a source that never ends (or grows while read) costs at most the cap in
/// memory. `expected_len` (the metadata's size) only sizes the first allocation.
pub fn read_capped(
    reader: impl Read,
    expected_len: u64,
    path: &Path,
    kind: FileKind,
    limits: &ReadLimits,
) -> Result<Vec<u8>, ReadError> {
    let cap = limits.cap(kind);
    // Sized from the metadata, so an honest file is read without reallocating; never beyond
    // the cap, whatever the metadata says.
    let initial = usize::try_from(expected_len.min(cap).saturating_add(1)).unwrap_or(0);
    let mut bytes = Vec::new();
    bytes
        .try_reserve_exact(initial)
        .map_err(|_| classify_io(path, std::io::Error::from(std::io::ErrorKind::OutOfMemory)))?;
    reader
        .take(cap.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| classify_io(path, e))?;
    if bytes.len() as u64 > cap {
        return Err(ReadError::Grew {
            path: path.to_path_buf(),
            cap,
            kind,
            hint: limits.raise_hint(kind),
        });
    }
    Ok(bytes)
}

fn check_metadata(
    path: &Path,
    meta: &std::fs::Metadata,
    kind: FileKind,
    limits: &ReadLimits,
) -> Result<(), ReadError> {
    let file_type = meta.file_type();
    if !file_type.is_file() {
        return Err(ReadError::NotRegularFile {
            path: path.to_path_buf(),
            what: describe(file_type),
        });
    }
    let cap = limits.cap(kind);
    if meta.len() > cap {
        return Err(ReadError::TooLarge {
            path: path.to_path_buf(),
            size: meta.len(),
            cap,
            kind,
            hint: limits.raise_hint(kind),
        });
    }
    Ok(())
}

/// What a file that is not a regular file is, in words.
fn describe(t: std::fs::FileType) -> &'static str {
    if t.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a file"
}

#[cfg(unix)]
fn open_nonblocking(path: &Path) -> std::io::Result<std::fs::File> {
    use std::os::unix::fs::OpenOptionsExt as _;
    // Non-blocking: opening a FIFO for reading returns at once instead of waiting for a writer
    // (the handle check then refuses it). No effect on a regular file.
    std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)
}

#[cfg(not(unix))]
fn open_nonblocking(path: &Path) -> std::io::Result<std::fs::File> {
    std::fs::File::open(path)
}

fn classify_io(path: &Path, source: std::io::Error) -> ReadError {
    #[cfg(unix)]
    if source.raw_os_error() == Some(libc::ELOOP) {
        return ReadError::SymlinkLoop {
            path: path.to_path_buf(),
        };
    }
    ReadError::Io {
        path: path.to_path_buf(),
        source,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_print_in_mib_and_bytes() {
        assert_eq!(bytes_text(16 << 20), "16 MiB (16777216 bytes)");
        assert_eq!(bytes_text(1000), "1000 bytes");
        assert_eq!(bytes_text(3 << 19), "1.5 MiB (1572864 bytes)");
    }

    #[test]
    fn image_cap_covers_the_widest_allowed_image() {
        // 16-bit RGBA pixels plus a filter byte each, for the largest allowed grid.
        assert!(MAX_IMAGE_FILE_BYTES >= 9 * MAX_GRID_CELLS as u64);
    }
}
