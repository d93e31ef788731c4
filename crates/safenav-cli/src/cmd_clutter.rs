//! `safenav clutter`: one seeded cluttered field written as two scenarios, the map given
//! (`clutter-SEED-map.toml`) and no prior map (`clutter-SEED-no-map.toml`, an empty map with
//! every block as an unmapped obstacle), for `safenav simulate --scenario`. The seed is a
//! `field_seed` of `bench clutter`'s CSV, so any benchmark run can be replayed and inspected.

use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::Args;
use safenav::clutter_field;

use crate::clutter_scenario::{PriorMap, field_params, scenario_files};

#[derive(Debug, Args)]
#[command(after_help = "Example:\n  \
    safenav clutter --seed 42 --out out/field-42\n  \
    safenav simulate --scenario out/field-42/clutter-42-no-map.toml --out out/field-42/run")]
pub struct ClutterArgs {
    /// The field's seed (the `field_seed` column of `bench clutter`'s CSV).
    #[arg(long, value_name = "S")]
    pub seed: u64,
    /// Fraction of the field's cells that are occupied, in [0, 0.5] (as given to `bench
    /// clutter`).
    #[arg(long, default_value_t = safenav::ClutterParams::default().density, value_name = "D")]
    pub density: f64,
    /// Output directory: the ASCII maps and both scenario TOMLs.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

pub fn run(args: &ClutterArgs) -> Result<()> {
    let params = field_params(args.density);
    if let Err(e) = params.validate() {
        bail!("--density {}: {e}", args.density);
    }
    let field = clutter_field(args.seed, &params)?;
    for mode in PriorMap::ALL {
        let files = scenario_files(&field, &params, mode);
        // Parsed before writing: what is written is a scenario the reader accepts.
        files.scenario(&args.out)?;
        for p in files.write(&args.out)? {
            outln!("wrote {}", p.display())?;
        }
    }
    outln!(
        "field seed {}: {} x {} cells, density {:.4}, start cell ({}, {}), goal cell ({}, {})",
        field.seed,
        field.grid.width(),
        field.grid.height(),
        field.density,
        field.start_cell.x,
        field.start_cell.y,
        field.goal_cell.x,
        field.goal_cell.y
    )?;
    Ok(())
}
