//! Control-cycle times as the bench tables and JSON print them (milliseconds), shared by
//! `bench soak` and `bench clutter`.

use std::time::Duration;

use serde::Serialize;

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

/// The work controllers did between cycles (replans; [`safenav::Controller::between_cycles`]),
/// pooled over a group of runs: outside each cycle's latency, inside its period.
#[derive(Debug, Default, Clone, Serialize)]
pub struct BetweenCyclesStats {
    /// How many times there was work.
    pub work: usize,
    /// Its thread CPU time (ms): median and largest (null for no work).
    pub cpu_ms_p50: Option<f64>,
    pub cpu_ms_max: Option<f64>,
    /// The 99th percentile over every cycle of the cycle's CPU time plus the work after it
    /// (ms): the compute of a whole control period, as if the work were done in the cycle.
    pub period_cpu_ms_p99_all: Option<f64>,
}

/// The table's line for the work between cycles of group `name`.
pub(super) fn print_between(name: &str, b: &BetweenCyclesStats) -> anyhow::Result<()> {
    outln!(
        "between cycles {name} (thread CPU, ms): {} replans, median {}, max {}; cycle + replan \
         after it: p99 of all {}",
        b.work,
        optional_ms(b.cpu_ms_p50),
        optional_ms(b.cpu_ms_max),
        optional_ms(b.period_cpu_ms_p99_all)
    )?;
    Ok(())
}

/// Every cycle's thread CPU time and the work after it, pooled over the runs of a group.
#[derive(Debug, Default)]
pub(super) struct PooledCpu {
    cycles: Vec<Duration>,
    between: Vec<Duration>,
}

impl PooledCpu {
    /// One run's cycles (`cpu`, empty where not measured) and the work after each (`between`,
    /// aligned with the cycles).
    pub(super) fn add(&mut self, cpu: &[Duration], between: &[Duration]) {
        self.cycles.extend_from_slice(cpu);
        if cpu.len() == between.len() {
            self.between.extend_from_slice(between);
        } else {
            // No CPU clock: the work's figures are missing, not zero.
            self.between
                .extend(std::iter::repeat_n(Duration::ZERO, cpu.len()));
        }
    }

    /// The cycles' pooled 99th percentile (ms).
    pub(super) fn cycle_p99_ms(&self) -> Option<f64> {
        pooled_p99_ms(&self.cycles)
    }

    pub(super) fn between_stats(&self) -> BetweenCyclesStats {
        let mut work: Vec<Duration> = self
            .between
            .iter()
            .copied()
            .filter(|d| !d.is_zero())
            .collect();
        work.sort_unstable();
        let period: Vec<Duration> = self
            .cycles
            .iter()
            .zip(&self.between)
            .map(|(a, b)| *a + *b)
            .collect();
        BetweenCyclesStats {
            work: work.len(),
            cpu_ms_p50: work.get(work.len() / 2).map(|&d| ms(d)),
            cpu_ms_max: work.last().map(|&d| ms(d)),
            period_cpu_ms_p99_all: pooled_p99_ms(&period),
        }
    }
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

    #[test]
    fn work_between_cycles_is_pooled_apart_and_added_per_period() {
        let us = Duration::from_micros;
        let mut p = PooledCpu::default();
        // 100 cycles of 100 us; after two of them, 900 us and 300 us of work.
        let cycles = vec![us(100); 100];
        let mut between = vec![Duration::ZERO; 100];
        between[3] = us(900);
        between[50] = us(300);
        p.add(&cycles, &between);
        assert!((p.cycle_p99_ms().unwrap() - 0.1).abs() < 1e-12);
        let s = p.between_stats();
        assert_eq!(s.work, 2);
        assert_eq!((s.cpu_ms_p50, s.cpu_ms_max), (Some(0.9), Some(0.9)));
        // Nearest rank 99 of 100: the second largest period, 100 + 300 us.
        assert!((s.period_cpu_ms_p99_all.unwrap() - 0.4).abs() < 1e-12);
        // A run without a CPU clock adds no work.
        p.add(&[], &between);
        assert_eq!(p.between_stats().work, 2);
    }
}
