//! The per-run CSV files: `<stem>.csv` with every deterministic column, and `<stem>-timing.csv`
//! with the wall-clock times under the same key columns (join on experiment, scenario, profile,
//! algorithm, run). Keeping the times apart is what lets the main file be byte-identical across
//! invocations and `--jobs`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::Result;

use super::record::RunRecord;
use crate::output::write_output;

pub const COLUMNS: &[&str] = &[
    "experiment",
    "scenario",
    "profile",
    "algorithm",
    "run",
    "seed",
    "outcome",
    "success",
    "path_length_m",
    "dno_m",
    "turns",
    "travel_time_s",
    "min_dynamic_distance_m",
    "expansions",
    "replans",
    "note",
    // Safety measures (issue 10), appended so the columns before them keep their places.
    "min_wall_gap_m",
    "min_dynamic_gap_m",
    "collision_kind",
    "near_misses",
];

pub const TIMING_COLUMNS: &[&str] = &[
    "experiment",
    "scenario",
    "profile",
    "algorithm",
    "run",
    "planning_time_ms",
    "global_planning_ms",
    "local_planning_ms",
];

/// A CSV field, quoted when it holds a comma, a quote or a line break.
fn field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// Fixed decimals (metres to the micrometre), empty when absent: the same bits always print the
/// same text.
fn num(v: Option<f64>) -> String {
    v.map_or_else(String::new, |v| format!("{v:.6}"))
}

fn count(v: Option<usize>) -> String {
    v.map_or_else(String::new, |v| v.to_string())
}

fn key(r: &RunRecord) -> String {
    [
        r.experiment.to_string(),
        field(&r.scenario),
        r.profile.name().to_string(),
        r.algorithm.name().to_string(),
        r.run.to_string(),
    ]
    .join(",")
}

/// The main CSV's text (rows as given: callers sort them).
pub fn results_csv(records: &[RunRecord]) -> String {
    let mut out = COLUMNS.join(",") + "\n";
    for r in records {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            key(r),
            r.seed,
            r.outcome,
            r.success,
            num(r.path_length_m),
            num(r.dno_m),
            count(r.turns),
            num(r.travel_time_s),
            num(r.min_dynamic_distance_m),
            count(r.expansions),
            count(r.replans),
            field(&r.note),
            num(r.min_wall_gap_m),
            num(r.min_dynamic_gap_m),
            r.collision_kind.unwrap_or(""),
            count(r.near_misses),
        );
    }
    out
}

/// The timing CSV's text.
pub fn timing_csv(records: &[RunRecord]) -> String {
    let mut out = TIMING_COLUMNS.join(",") + "\n";
    for r in records {
        let t = r.timing;
        let _ = writeln!(
            out,
            "{},{:.4},{:.4},{:.4}",
            key(r),
            t.planning_ms,
            t.global_planning_ms,
            t.local_planning_ms
        );
    }
    out
}

/// Writes `<stem>.csv` and `<stem>-timing.csv` into `dir`; returns both paths.
pub fn write_csvs(dir: &Path, stem: &str, records: &[RunRecord]) -> Result<[PathBuf; 2]> {
    let main = dir.join(format!("{stem}.csv"));
    let timing = dir.join(format!("{stem}-timing.csv"));
    write_output(&main, results_csv(records))?;
    write_output(&timing, timing_csv(records))?;
    Ok([main, timing])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_are_quoted_only_when_needed() {
        assert_eq!(field("plain"), "plain");
        assert_eq!(field("a,b"), "\"a,b\"");
        assert_eq!(field("say \"x\""), "\"say \"\"x\"\"\"");
        assert_eq!(num(None), "");
        assert_eq!(num(Some(1.0)), "1.000000");
    }
}
