//! The `safenav` command-line tool.

mod cmd_bench;
mod cmd_demo;
mod cmd_movingai;
mod cmd_plan;
mod cmd_scenarios;
mod cmd_simulate;
mod figures;
mod map_arg;
mod planner_args;
mod report;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// safenav: safe path planning for mobile robots on occupancy grids (improved A*, adaptive DWA
/// and their fusion, after Zhai, Tian & Li 2023).
#[derive(Debug, Parser)]
#[command(name = "safenav", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Plan a global path on a map (traditional or improved A*).
    Plan(cmd_plan::PlanArgs),
    /// Solve a Moving AI benchmark (.map + .scen) and compare with the optimal lengths.
    Movingai(cmd_movingai::MovingaiArgs),
    /// Run the built-in demonstration: traditional vs improved A* on paper-20.
    Demo(cmd_demo::DemoArgs),
    /// Simulate a navigator (fusion, A*-DWA, DWA, improved DWA) on a scenario.
    Simulate(cmd_simulate::SimulateArgs),
    /// List the built-in scenarios.
    Scenarios,
    /// Benchmark suites: the paper's experiments, or every planner on real maps.
    #[command(subcommand)]
    Bench(cmd_bench::BenchCommand),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Plan(args) => cmd_plan::run(&args),
        Command::Movingai(args) => cmd_movingai::run(&args),
        Command::Demo(args) => cmd_demo::run(&args),
        Command::Simulate(args) => cmd_simulate::run(&args),
        Command::Scenarios => cmd_scenarios::run(),
        Command::Bench(command) => cmd_bench::run(&command),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // One line: the error and its causes.
            eprintln!("safenav: error: {}", format!("{e:#}").replace('\n', " "));
            ExitCode::FAILURE
        }
    }
}
