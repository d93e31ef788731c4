//! `safenav bench ...`: benchmarks and long runs. Each subcommand lives in its own file.

mod soak;

use anyhow::Result;
use clap::Subcommand;

#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// Many random scenarios through the fusion in both profiles: outcome counts and invariant
    /// checks at every step.
    Soak(soak::SoakArgs),
}

pub fn run(command: &BenchCommand) -> Result<()> {
    match command {
        BenchCommand::Soak(args) => soak::run(args),
    }
}
