//! Shared helpers for the text formats: reading files, UTF-8 with a located error, numbered lines.

use std::path::Path;

use crate::MapError;
use crate::read::{FileKind, ReadLimits, read_bounded};

/// Reads a whole regular file of `kind`, bounded by `limits` (see [`read_bounded`]).
pub(crate) fn read_file(
    path: &Path,
    kind: FileKind,
    limits: &ReadLimits,
) -> Result<Vec<u8>, MapError> {
    read_bounded(path, kind, limits).map_err(MapError::from)
}

/// The bytes as UTF-8 text (a leading byte-order mark removed), or a [`MapError::Parse`] naming
/// the line and column of the first invalid byte.
pub(crate) fn utf8<'a>(bytes: &'a [u8], path: &Path) -> Result<&'a str, MapError> {
    match std::str::from_utf8(bytes) {
        Ok(text) => Ok(text.strip_prefix('\u{feff}').unwrap_or(text)),
        Err(e) => {
            let valid = bytes.get(..e.valid_up_to()).unwrap_or_default();
            let line = 1 + valid.iter().filter(|&&b| b == b'\n').count();
            let line_start = valid.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
            let column = e.valid_up_to() - line_start + 1;
            let byte = bytes.get(e.valid_up_to()).copied().unwrap_or_default();
            Err(MapError::Parse {
                path: path.to_path_buf(),
                line,
                reason: format!(
                    "not valid UTF-8 text: byte 0x{byte:02X} at column {column} (is this a binary file?)"
                ),
            })
        }
    }
}

/// The lines of `text` with 1-based line numbers; `\n` and `\r\n` endings are both removed, and
/// a missing final newline is fine.
pub(crate) fn numbered_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines().enumerate().map(|(i, l)| (i + 1, l))
}

/// Parses a strictly positive decimal integer (digits only: no sign, no spaces).
pub(crate) fn positive_usize(token: &str) -> Option<usize> {
    if token.is_empty() || !token.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    token.parse::<usize>().ok().filter(|&n| n > 0)
}

/// Parses a non-negative decimal integer (digits only).
pub(crate) fn plain_usize(token: &str) -> Option<usize> {
    if token.is_empty() || !token.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    token.parse::<usize>().ok()
}

/// A short, quoted rendering of a token for error messages (long tokens are cut).
pub(crate) fn quote(token: &str) -> String {
    const MAX: usize = 40;
    if token.chars().count() <= MAX {
        format!("{token:?}")
    } else {
        let cut: String = token.chars().take(MAX).collect();
        format!("{cut:?}...")
    }
}
