//! Control-cycle times as the bench tables and JSON print them (milliseconds), shared by
//! `bench soak` and `bench clutter`.

use std::time::Duration;

/// `d` in milliseconds.
pub(super) fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// The larger of a running maximum (ms; `None` before the first value) and `d`.
pub(super) fn max_ms(running: Option<f64>, d: Duration) -> Option<f64> {
    Some(running.unwrap_or(0.0).max(ms(d)))
}

/// The 99th percentile (ms, nearest rank) of every cycle of a group of runs pooled: the
/// per-cycle figure over the whole bench (a short run's own p99 is nearly its maximum);
/// `None` for no cycles.
pub(super) fn pooled_p99_ms(all: &[Duration]) -> Option<f64> {
    (!all.is_empty()).then(|| ms(safenav::ComputeStats::of(all).p99))
}

/// An optional figure in ms for a table cell: three decimals, or `-` where there is none (no
/// per-thread CPU clock).
pub(super) fn optional_ms(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_owned(), |v| format!("{v:.3}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figures() {
        assert_eq!(ms(Duration::from_micros(1500)), 1.5);
        assert_eq!(max_ms(None, Duration::from_millis(2)), Some(2.0));
        assert_eq!(max_ms(Some(3.0), Duration::from_millis(2)), Some(3.0));
        assert_eq!(optional_ms(Some(0.25)), "0.250");
        assert_eq!(optional_ms(None), "-");
        let all: Vec<Duration> = (1..=200).map(Duration::from_micros).collect();
        // Nearest rank: the 198th of 200.
        assert!((pooled_p99_ms(&all).unwrap() - 0.198).abs() < 1e-12);
        assert_eq!(pooled_p99_ms(&[]), None);
    }
}
