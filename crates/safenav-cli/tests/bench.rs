//! `safenav bench paper` and `safenav bench maps` as a user runs them: the files, their rows and
//! columns, one-line errors, and byte-identical result CSVs whatever `--jobs`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn safenav(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_safenav"))
        .args(args)
        .output()
        .expect("run safenav")
}

fn data(rel: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data")
        .join(rel)
        .display()
        .to_string()
}

fn ok(args: &[&str]) {
    let out = safenav(args);
    assert!(
        out.status.success(),
        "safenav {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn fails_with(args: &[&str], needles: &[&str]) {
    let out = safenav(args);
    assert!(!out.status.success(), "safenav {args:?} should fail");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "one line expected: {err}"
    );
    for n in needles {
        assert!(err.contains(n), "{err:?} should mention {n:?}");
    }
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The fields of one CSV line (RFC 4180 quoting; the bench writes no line breaks in fields).
fn fields(line: &str) -> Vec<String> {
    let mut out = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                chars.next();
                out.last_mut().unwrap().push('"');
            }
            ('"', _) => quoted = !quoted,
            (',', false) => out.push(String::new()),
            (c, _) => out.last_mut().unwrap().push(c),
        }
    }
    out
}

/// The rows of a CSV, header first.
fn rows(path: &Path) -> Vec<Vec<String>> {
    read(path).lines().map(fields).collect()
}

const COLUMNS: &str = "experiment,scenario,profile,algorithm,run,seed,outcome,success,path_length_m,dno_m,turns,travel_time_s,min_dynamic_distance_m,expansions,replans,note,min_wall_gap_m,min_dynamic_gap_m,collision_kind,near_misses";
const TIMING_COLUMNS: &str = "experiment,scenario,profile,algorithm,run,planning_time_ms,global_planning_ms,local_planning_ms";

fn bench_paper(dir: &Path, jobs: &str) {
    ok(&[
        "bench",
        "paper",
        "--runs",
        "1",
        "--seed",
        "3",
        "--jobs",
        jobs,
        "--out",
        dir.to_str().unwrap(),
    ]);
}

/// (stem, expected rows without header, algorithms) of each experiment with `--runs 1`.
fn paper_experiments() -> Vec<(&'static str, usize, Vec<&'static str>)> {
    vec![
        (
            "e1-table1",
            8,
            vec![
                "traditional-astar",
                "astar-key-nodes",
                "astar-safety-matrix",
                "improved-astar",
            ],
        ),
        ("e2-table2", 12, vec!["rrt", "ant-colony", "improved-astar"]),
        ("e3-fig8", 8, vec!["dwa", "improved-dwa"]),
        ("e4-tables3-4", 18, vec!["astar-dwa", "ac-apf", "fusion"]),
    ]
}

#[test]
fn bench_paper_writes_every_table_and_is_identical_whatever_jobs() {
    let tmp = tempfile::tempdir().unwrap();
    let one = tmp.path().join("jobs1");
    let two = tmp.path().join("jobs2");
    bench_paper(&one, "1");
    bench_paper(&two, "2");
    let report = read(&one.join("report.md"));
    for heading in ["## E1", "## E2", "## E3", "## E4", "Claims of the paper"] {
        assert!(report.contains(heading), "report.md lacks {heading:?}");
    }
    assert!(report.contains("reproduced"), "verdicts are computed");
    for (stem, expected_rows, algorithms) in paper_experiments() {
        let main = one.join(format!("{stem}.csv"));
        let table = rows(&main);
        assert_eq!(table[0].join(","), COLUMNS, "{stem}.csv header");
        assert_eq!(table.len() - 1, expected_rows, "{stem}.csv rows");
        for row in &table[1..] {
            assert_eq!(row.len(), table[0].len(), "{stem}.csv: {row:?}");
            assert!(algorithms.contains(&row[3].as_str()), "{stem}: {}", row[3]);
            assert!(["paper", "safenav"].contains(&row[2].as_str()));
        }
        for a in &algorithms {
            assert!(table[1..].iter().any(|r| r[3] == *a), "{stem} lacks {a}");
        }
        let timing = rows(&one.join(format!("{stem}-timing.csv")));
        assert_eq!(timing[0].join(","), TIMING_COLUMNS);
        assert_eq!(timing.len(), table.len(), "{stem}: one timing row per run");
        // The result CSVs do not depend on the number of threads, byte for byte.
        assert_eq!(
            std::fs::read(&main).unwrap(),
            std::fs::read(two.join(format!("{stem}.csv"))).unwrap(),
            "{stem}.csv differs between --jobs 1 and --jobs 2"
        );
    }
    for fig in [
        "e1-fig5-paper-20-paper",
        "e1-fig5-paper-20-safenav",
        "e2-fig6-paper-30a-safenav",
        "e2-fig7-paper-30b-safenav",
        "e3-fig8-paper-20-safenav",
        "e3-fig8-paper-20-open-safenav",
        "e4-fig10-paper-20-safenav",
        "e4-fig11-paper-30c-safenav",
        "e4-fig12-paper-40-paper",
    ] {
        for ext in ["svg", "png"] {
            let f: PathBuf = one.join(format!("{fig}.{ext}"));
            assert!(f.is_file(), "{} missing", f.display());
            assert!(
                report.contains(&format!("{fig}.{ext}")),
                "report links {fig}.{ext}"
            );
        }
    }
}

#[test]
fn bench_maps_writes_one_row_per_pair_and_is_identical_whatever_jobs() {
    let tmp = tempfile::tempdir().unwrap();
    let map = data("movingai/dao/arena.map");
    let run = |jobs: &str, dir: &Path| {
        ok(&[
            "bench",
            "maps",
            "--map",
            &map,
            "--pairs",
            "3",
            "--seed",
            "2",
            "--jobs",
            jobs,
            "--out",
            dir.to_str().unwrap(),
        ]);
    };
    let one = tmp.path().join("jobs1");
    let two = tmp.path().join("jobs2");
    run("1", &one);
    run("2", &two);
    let table = rows(&one.join("maps.csv"));
    assert_eq!(table[0].join(","), COLUMNS);
    let algorithms = [
        "traditional-astar",
        "improved-astar",
        "rrt",
        "ant-colony",
        "astar-dwa",
        "ac-apf",
        "fusion",
    ];
    // 3 pairs x 2 profiles x every algorithm.
    assert_eq!(table.len() - 1, 3 * 2 * algorithms.len());
    for row in &table[1..] {
        assert_eq!(row.len(), table[0].len(), "{row:?}");
        assert_eq!(row[1], "arena.map");
        assert!(algorithms.contains(&row[3].as_str()), "{}", row[3]);
        // Every pair is connected, so every global planner finds a path.
        if row[3].ends_with("astar") || row[3] == "ant-colony" {
            assert_eq!(row[6], "found", "{row:?}");
        }
    }
    assert_eq!(
        std::fs::read(one.join("maps.csv")).unwrap(),
        std::fs::read(two.join("maps.csv")).unwrap(),
        "maps.csv differs between --jobs 1 and --jobs 2"
    );
    assert_eq!(rows(&one.join("maps-timing.csv")).len(), table.len());
    let report = read(&one.join("report.md"));
    assert!(report.contains("| arena.map |"));
    for f in [
        "maps-arena_map-safenav-plans",
        "maps-arena_map-safenav-runs",
    ] {
        assert!(one.join(format!("{f}.png")).is_file(), "{f}.png");
        assert!(one.join(format!("{f}.svg")).is_file(), "{f}.svg");
    }
}

#[test]
fn bench_errors_are_one_line_naming_the_flag_or_file() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    fails_with(
        &["bench", "paper", "--runs", "0", "--out", out],
        &["--runs 0"],
    );
    fails_with(
        &["bench", "paper", "--jobs", "0", "--out", out],
        &["--jobs 0"],
    );
    fails_with(
        &["bench", "maps", "--map", "no/such/map.yaml", "--out", out],
        &["no/such/map.yaml", "no such file"],
    );
    let map = data("movingai/dao/arena.map");
    fails_with(
        &["bench", "maps", "--map", &map, "--pairs", "0", "--out", out],
        &["--pairs 0"],
    );
    fails_with(
        &[
            "bench",
            "maps",
            "--map",
            &map,
            "--min-distance",
            "50",
            "--max-distance",
            "60",
            "--out",
            out,
        ],
        &["arena.map", "no two connected cells"],
    );
}
