//! `safenav bench`: the benchmark suite. `bench paper` runs every experiment of the paper on the
//! built-in scenarios (`paper.rs`); `bench maps` runs every planner on random start/goal pairs of
//! real maps (`maps.rs`). Both write `report.md`, one CSV per experiment and figures. `bench soak`
//! runs many random scenarios through the fusion with invariant checks (`soak.rs`); `bench
//! clutter` drives seeded cluttered fields with and without a prior map (`clutter.rs`).
//!
//! Determinism: every run is a pure function of (scenario, profile, algorithm, run index, base
//! seed); runs go through a local rayon pool whose `collect` keeps task order, and rows are then
//! sorted by their key, so every result CSV is byte-identical whatever `--jobs`. Wall-clock times
//! are the only values that change between invocations; they live in separate `*-timing.csv`
//! files (and in the report, which also carries the date).

mod algorithms;
mod claims;
mod clutter;
mod csv;
mod cycle_ms;
mod execute;
mod figures;
mod jobs;
mod maps;
mod pairs;
mod paper;
mod record;
mod report;
mod soak;
mod stats;

use anyhow::Result;
use clap::Subcommand;

#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// Every experiment of the paper (Tables 1-4, Figs. 5-12) on the built-in scenarios.
    Paper(paper::PaperArgs),
    /// Every planner on random start/goal pairs of real maps (ROS, Moving AI).
    Maps(maps::MapsArgs),
    /// Many random scenarios through the fusion in both profiles: outcome counts and invariant
    /// checks at every step.
    Soak(soak::SoakArgs),
    /// Seeded cluttered fields (small blocks, narrow gaps) driven by the fusion and A*-DWA with
    /// the map given and with no prior map: outcome counts per algorithm and mode, one CSV row
    /// per run.
    Clutter(clutter::ClutterArgs),
}

pub fn run(command: &BenchCommand) -> Result<()> {
    match command {
        BenchCommand::Paper(args) => paper::run(args),
        BenchCommand::Maps(args) => maps::run(args),
        BenchCommand::Soak(args) => soak::run(args),
        BenchCommand::Clutter(args) => clutter::run(args),
    }
}
