//! `report.md`: per-(scenario, profile, algorithm) summaries over runs, as Markdown tables in the
//! paper's columns (path length, DNO, planning time) plus success rate, turns and travel time.

use std::fmt::Write as _;
use std::path::Path;

use safenav::Profile;

use super::algorithms::Algorithm;
use super::record::RunRecord;
use super::stats::Summary;

/// One line of a table: every run of one algorithm on one scenario in one profile.
#[derive(Debug, Clone)]
pub struct Row {
    pub scenario_index: usize,
    pub scenario: String,
    pub profile: Profile,
    pub algorithm: Algorithm,
    pub runs: usize,
    pub successes: usize,
    /// How the runs ended, e.g. `7 reached, 3 stuck`, in first-seen order.
    pub outcomes: String,
    /// Path metrics: over the successful runs only (like every metric of a row).
    pub length_m: Option<Summary>,
    pub dno_m: Option<Summary>,
    pub turns: Option<Summary>,
    pub travel_time_s: Option<Summary>,
    /// Wall-clock planning time, also over the successful runs: a run that collides early
    /// spends less, which says nothing about the planner's speed.
    pub planning_ms: Option<Summary>,
}

/// What a claim can compare.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Metric {
    PathLength,
    Dno,
    PlanningTime,
    Turns,
}

impl Metric {
    pub fn unit(self) -> &'static str {
        match self {
            Metric::PathLength | Metric::Dno => " m",
            Metric::PlanningTime => " ms",
            Metric::Turns => " turns",
        }
    }

    pub fn digits(self) -> usize {
        match self {
            Metric::PathLength | Metric::Dno | Metric::PlanningTime => 3,
            Metric::Turns => 1,
        }
    }

    /// Differences up to this much count as equal in claims: a millimetre for lengths (DNO
    /// values of different paths often agree to float noise, e.g. both r/4 from a wall), a
    /// tenth of a turn; none for times.
    pub fn tolerance(self) -> f64 {
        match self {
            Metric::PathLength | Metric::Dno => 1e-3,
            Metric::Turns => 0.1,
            Metric::PlanningTime => 0.0,
        }
    }

    /// Whether the value depends on wall-clock time (and so may change between invocations).
    pub fn is_wall_clock(self) -> bool {
        self == Metric::PlanningTime
    }
}

impl Row {
    pub fn success_rate(&self) -> f64 {
        if self.runs == 0 {
            0.0
        } else {
            self.successes as f64 / self.runs as f64
        }
    }

    /// The mean of `metric`, `None` when no run measured it.
    pub fn mean(&self, metric: Metric) -> Option<f64> {
        match metric {
            Metric::PathLength => self.length_m.map(|s| s.mean),
            Metric::Dno => self.dno_m.map(|s| s.mean),
            Metric::PlanningTime => self.planning_ms.map(|s| s.mean),
            Metric::Turns => self.turns.map(|s| s.mean),
        }
    }
}

/// Groups `records` into rows, in the order scenario, profile (paper first), then `algorithms`'
/// order; algorithms without records are left out.
pub fn rows(records: &[RunRecord], algorithms: &[Algorithm]) -> Vec<Row> {
    let mut keys: Vec<(usize, String)> = records
        .iter()
        .map(|r| (r.scenario_index, r.scenario.clone()))
        .collect();
    keys.sort();
    keys.dedup();
    let mut out = Vec::new();
    for (scenario_index, scenario) in keys {
        for profile in Profile::ALL {
            for &algorithm in algorithms {
                let runs: Vec<&RunRecord> = records
                    .iter()
                    .filter(|r| {
                        r.scenario_index == scenario_index
                            && r.profile == profile
                            && r.algorithm == algorithm
                    })
                    .collect();
                if runs.is_empty() {
                    continue;
                }
                let ok: Vec<&&RunRecord> = runs.iter().filter(|r| r.success).collect();
                let over_ok = |f: &dyn Fn(&RunRecord) -> Option<f64>| {
                    Summary::of(&ok.iter().filter_map(|r| f(r)).collect::<Vec<_>>())
                };
                let mut counts: Vec<(&str, usize)> = Vec::new();
                for r in &runs {
                    match counts.iter_mut().find(|(o, _)| *o == r.outcome) {
                        Some((_, n)) => *n += 1,
                        None => counts.push((&r.outcome, 1)),
                    }
                }
                let outcomes = counts
                    .iter()
                    .map(|(o, n)| format!("{n} {o}"))
                    .collect::<Vec<_>>()
                    .join(", ");
                out.push(Row {
                    outcomes,
                    scenario_index,
                    scenario: scenario.clone(),
                    profile,
                    algorithm,
                    runs: runs.len(),
                    successes: ok.len(),
                    length_m: over_ok(&|r| r.path_length_m),
                    dno_m: over_ok(&|r| r.dno_m),
                    turns: over_ok(&|r| r.turns.map(|t| t as f64)),
                    travel_time_s: over_ok(&|r| r.travel_time_s),
                    planning_ms: over_ok(&|r| Some(r.timing.planning_ms)),
                });
            }
        }
    }
    out
}

fn cell(s: Option<Summary>, digits: usize) -> String {
    s.map_or_else(|| "-".to_string(), |s| s.format(digits))
}

/// A Markdown table of `rows`.
pub fn table(rows: &[Row]) -> String {
    let mut out = String::from(
        "| scenario | profile | algorithm | runs | success | outcomes | path length (m) | DNO (m) | planning time (ms) | turns | travel time (s) |\n\
         |---|---|---|---:|---:|---|---:|---:|---:|---:|---:|\n",
    );
    for r in rows {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {}/{} ({:.0}%) | {} | {} | {} | {} | {} | {} |",
            r.scenario,
            r.profile,
            r.algorithm.label(),
            r.runs,
            r.successes,
            r.runs,
            100.0 * r.success_rate(),
            r.outcomes,
            cell(r.length_m, 3),
            cell(r.dno_m, 3),
            cell(r.planning_ms, 3),
            cell(r.turns, 1),
            cell(r.travel_time_s, 1),
        );
    }
    out
}

/// The note under every table: what the columns mean.
pub const COLUMNS_NOTE: &str = "Mean ± standard deviation over runs (a single value: one run). Every metric is over the \
successful runs only (a path found / the goal reached; `-` when none succeeded): a run that \
ends early in a collision is shorter and cheaper, which says nothing of the algorithm. Planning \
time is wall clock: global planning, plus every local planning cycle for navigators. \
DNO is the exact distance from the planned or driven centre path to the nearest static obstacle. \
Turns: of the planned path (key turning nodes for improved A*), and for navigators of the global \
path they followed.";

/// Markdown links to figure files, relative to the report's directory `dir`.
pub fn figure_links(dir: &Path, files: &[std::path::PathBuf]) -> String {
    let mut out = String::new();
    for f in files {
        let rel = f.strip_prefix(dir).unwrap_or(f);
        let name = rel.display().to_string();
        if name.ends_with(".png") {
            let _ = writeln!(out, "![{name}]({name})");
            out.push('\n');
        }
    }
    let svgs: Vec<String> = files
        .iter()
        .map(|f| f.strip_prefix(dir).unwrap_or(f).display().to_string())
        .filter(|n| n.ends_with(".svg"))
        .map(|n| format!("[{n}]({n})"))
        .collect();
    if !svgs.is_empty() {
        let _ = writeln!(out, "SVG: {}", svgs.join(", "));
    }
    out
}

/// Today's date (UTC) as YYYY-MM-DD and the time as HH:MM, from the system clock.
pub fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let days = (secs / 86_400) as i64;
    let (y, m, d) = civil_from_days(days);
    let rem = secs % 86_400;
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02} UTC",
        rem / 3600,
        rem / 60 % 60
    )
}

/// Days since 1970-01-01 to a proleptic Gregorian (year, month, day) (Howard Hinnant's
/// algorithm).
fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let y = yoe + era * 400 + i64::from(m <= 2);
    (y, m, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn civil_dates() {
        assert_eq!(civil_from_days(0), (1970, 1, 1));
        assert_eq!(civil_from_days(19_723), (2024, 1, 1));
        assert_eq!(civil_from_days(11_016), (2000, 2, 29));
    }
}
