//! [`MapError`]: the one error type of every map loader in this crate.
//!
//! Every variant carries the path of the file at fault (for in-memory parsers, the name the caller
//! gave for error messages), and its message starts with that path, then says what is wrong.
//! Line and column numbers are 1-based.

use std::path::PathBuf;

use safenav::GridError;

use crate::read::ReadError;

/// Why a map could not be loaded.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MapError {
    /// The file could not be read (it does not exist, permission denied, ...).
    #[error("{}: cannot read file: {source}", path.display())]
    Io {
        /// The file that could not be read.
        path: PathBuf,
        /// The underlying I/O error.
        source: std::io::Error,
    },
    /// The file is empty (or holds only whitespace / comments).
    #[error("{}: file is empty{}", path.display(), expected_suffix(expected))]
    Empty {
        /// The empty file.
        path: PathBuf,
        /// What the file should have contained, e.g. "a Moving AI header (type, height, width, map)".
        expected: String,
    },
    /// A text file (or the text part of a file) is malformed at a given line.
    #[error("{}:{line}: {reason}", path.display())]
    Parse {
        /// The malformed file.
        path: PathBuf,
        /// 1-based line number of the problem.
        line: usize,
        /// What is wrong, in words (columns, when relevant, are named here, 1-based).
        reason: String,
    },
    /// A YAML field is missing, has the wrong type or is out of range.
    #[error("{}: field `{field}`{}: {reason}", path.display(), line_suffix(line))]
    Field {
        /// The YAML file.
        path: PathBuf,
        /// The field's name, e.g. `resolution`.
        field: String,
        /// 1-based line of the field's value, when the field is present.
        line: Option<usize>,
        /// What is wrong, in words.
        reason: String,
    },
    /// The image named by a ROS map YAML does not exist.
    #[error("{}: image \"{}\" not found (looked for {})", path.display(), image.display(), looked_for.display())]
    MissingImage {
        /// The YAML file that names the image.
        path: PathBuf,
        /// The image path exactly as the YAML writes it.
        image: PathBuf,
        /// Where it was looked for (resolved against the YAML's directory).
        looked_for: PathBuf,
    },
    /// A PGM image is malformed (bad magic, header, maxval or sample).
    #[error("{}: invalid PGM: {reason}", path.display())]
    Pgm {
        /// The PGM file.
        path: PathBuf,
        /// What is wrong, in words.
        reason: String,
    },
    /// The pixel data of an image is shorter than its header says.
    #[error("{}: pixel data truncated: expected {expected} {unit}, got {actual}", path.display())]
    Truncated {
        /// The image file.
        path: PathBuf,
        /// How many units the header promises.
        expected: usize,
        /// How many the file holds.
        actual: usize,
        /// The unit: "bytes" for binary data, "samples" for ASCII data.
        unit: &'static str,
    },
    /// A PNG (or other image decoded by the `image` crate) could not be decoded.
    #[error("{}: invalid image: {reason}", path.display())]
    Png {
        /// The image file.
        path: PathBuf,
        /// The decoder's explanation.
        reason: String,
    },
    /// The map's shape or frame is not a valid grid (zero size, too many cells, bad resolution).
    #[error("{}: {source}", path.display())]
    Grid {
        /// The map file.
        path: PathBuf,
        /// What the grid constructor refused.
        source: GridError,
    },
    /// The file's format (extension, magic bytes or a header value) is not one this crate reads.
    #[error("{}: unsupported format: {reason}", path.display())]
    UnsupportedFormat {
        /// The file.
        path: PathBuf,
        /// Why it is not supported, and what is.
        reason: String,
    },
    /// The path is not a regular file, is too large, or loops (see [`ReadError`]).
    #[error(transparent)]
    Read(ReadError),
}

impl From<ReadError> for MapError {
    /// A plain I/O failure stays [`MapError::Io`]; the bounded reader's own refusals are
    /// [`MapError::Read`].
    fn from(e: ReadError) -> Self {
        match e {
            ReadError::Io { path, source } => MapError::Io { path, source },
            other => MapError::Read(other),
        }
    }
}

impl MapError {
    /// The file the error is about.
    pub fn path(&self) -> &std::path::Path {
        match self {
            MapError::Io { path, .. }
            | MapError::Empty { path, .. }
            | MapError::Parse { path, .. }
            | MapError::Field { path, .. }
            | MapError::MissingImage { path, .. }
            | MapError::Pgm { path, .. }
            | MapError::Truncated { path, .. }
            | MapError::Png { path, .. }
            | MapError::Grid { path, .. }
            | MapError::UnsupportedFormat { path, .. } => path,
            MapError::Read(e) => e.path(),
        }
    }
}

fn line_suffix(line: &Option<usize>) -> String {
    match line {
        Some(l) => format!(" (line {l})"),
        None => String::new(),
    }
}

fn expected_suffix(expected: &str) -> String {
    if expected.is_empty() {
        String::new()
    } else {
        format!(": expected {expected}")
    }
}
