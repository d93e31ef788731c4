//! Size caps of the files the CLI reads ([`safenav_io::ReadLimits`]), set once from the global
//! `--max-text-mib` option.

use std::sync::OnceLock;

use safenav_io::ReadLimits;

/// The name of the option that raises the text cap, as error messages print it.
pub const MAX_TEXT_OPTION: &str = "--max-text-mib";

static LIMITS: OnceLock<ReadLimits> = OnceLock::new();

/// Sets the caps from `--max-text-mib` (`None`: the default 16 MiB). Called once, by `main`.
pub fn set_max_text_mib(mib: Option<u64>) {
    let mut limits = ReadLimits {
        text_option: Some(MAX_TEXT_OPTION),
        ..ReadLimits::default()
    };
    if let Some(mib) = mib {
        limits.text_bytes = mib << 20;
    }
    let _ = LIMITS.set(limits);
}

/// The caps every loader call of the CLI uses.
pub fn read_limits() -> ReadLimits {
    LIMITS.get().copied().unwrap_or(ReadLimits {
        text_option: Some(MAX_TEXT_OPTION),
        ..ReadLimits::default()
    })
}
