//! Cycle latency: the time from receiving the newest odometry to publishing the command based
//! on it, as p50 / p99 / max over a sliding window (the max is also kept over the whole run).

use std::collections::VecDeque;

/// Samples kept for the percentiles: at 5-20 Hz, the last one to three minutes.
pub const WINDOW: usize = 1000;

/// Latency statistics (ms).
#[derive(Debug, Clone, Default)]
pub struct Latency {
    window: VecDeque<f64>,
    count: u64,
    max_ms: f64,
}

/// A summary (ms).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LatencySummary {
    /// Cycles measured in total.
    pub count: u64,
    /// Median of the window.
    pub p50_ms: f64,
    /// 99th percentile of the window (nearest rank).
    pub p99_ms: f64,
    /// Largest over the whole run.
    pub max_ms: f64,
}

impl Latency {
    /// Records one cycle; non-finite or negative samples are ignored (a clock step).
    pub fn record(&mut self, ms: f64) {
        if !(ms.is_finite() && ms >= 0.0) {
            return;
        }
        if self.window.len() == WINDOW {
            self.window.pop_front();
        }
        self.window.push_back(ms);
        self.count += 1;
        self.max_ms = self.max_ms.max(ms);
    }

    /// The summary, `None` before the first sample.
    pub fn summary(&self) -> Option<LatencySummary> {
        if self.window.is_empty() {
            return None;
        }
        let mut v: Vec<f64> = self.window.iter().copied().collect();
        v.sort_by(f64::total_cmp);
        // Nearest-rank percentile: the smallest sample with at least q of the samples <= it.
        let rank = |q: f64| v[((q * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1];
        Some(LatencySummary {
            count: self.count,
            p50_ms: rank(0.5),
            p99_ms: rank(0.99),
            max_ms: self.max_ms,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_by_nearest_rank() {
        let mut l = Latency::default();
        assert!(l.summary().is_none());
        for k in 1..=100 {
            l.record(k as f64);
        }
        l.record(f64::NAN);
        let s = l.summary().unwrap();
        assert_eq!(
            (s.count, s.p50_ms, s.p99_ms, s.max_ms),
            (100, 50.0, 99.0, 100.0)
        );
    }

    #[test]
    fn the_window_slides_but_the_max_stays() {
        let mut l = Latency::default();
        l.record(500.0);
        for _ in 0..WINDOW {
            l.record(1.0);
        }
        let s = l.summary().unwrap();
        assert_eq!((s.p99_ms, s.max_ms), (1.0, 500.0));
    }
}
