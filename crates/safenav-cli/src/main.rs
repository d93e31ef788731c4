//! The `safenav` command-line tool.

/// `println!` that returns the write's `io::Result` instead of panicking when stdout is closed
/// (`safenav ... | head -1`); `main` turns a broken pipe into a clean exit.
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*)
    }};
}

/// `print!` that returns the write's `io::Result`, like [`outln!`].
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        write!(std::io::stdout().lock(), $($arg)*)
    }};
}

mod clutter_scenario;
mod cmd_bench;
mod cmd_clutter;
mod cmd_demo;
mod cmd_export_map;
mod cmd_movingai;
mod cmd_plan;
mod cmd_scenarios;
mod cmd_simulate;
mod figures;
mod huge_pages;
mod input;
mod map_arg;
mod message;
mod output;
mod planner_args;
mod record_args;
mod report;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Large buffers on transparent huge pages ([`huge_pages`]).
#[global_allocator]
static ALLOCATOR: huge_pages::HugePageAlloc = huge_pages::HugePageAlloc;

/// safenav: safe path planning for mobile robots on occupancy grids (improved A*, adaptive DWA
/// and their fusion, after Zhai, Tian & Li 2023).
#[derive(Debug, Parser)]
#[command(name = "safenav", version, about, long_about = None)]
struct Cli {
    /// Largest text file read (scenario TOML, map YAML, ASCII grid, Moving AI .map/.scen), in
    /// MiB [default: 16]. Images are capped by the largest allowed grid instead.
    #[arg(long, global = true, value_name = "MIB", value_parser = clap::value_parser!(u64).range(1..=4096))]
    max_text_mib: Option<u64>,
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
    /// Benchmark suites: the paper's experiments, every planner on real maps, and soak runs
    /// (many random scenarios through the fusion).
    #[command(subcommand)]
    Bench(cmd_bench::BenchCommand),
    /// Write a map or built-in scenario as a ROS map_server map (YAML + PGM) and its task (JSON).
    ExportMap(cmd_export_map::ExportMapArgs),
    /// Write a seeded cluttered field as scenarios (map given, and no prior map) that
    /// `simulate --scenario` runs: replays a `bench clutter` run.
    Clutter(cmd_clutter::ClutterArgs),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return usage_error(&e),
    };
    input::set_max_text_mib(cli.max_text_mib);
    let result = match cli.command {
        Command::Plan(args) => cmd_plan::run(&args),
        Command::Movingai(args) => cmd_movingai::run(&args),
        Command::Demo(args) => cmd_demo::run(&args),
        Command::Simulate(args) => cmd_simulate::run(&args),
        Command::Scenarios => cmd_scenarios::run(),
        Command::Bench(command) => cmd_bench::run(&command),
        Command::ExportMap(args) => cmd_export_map::run(&args),
        Command::Clutter(args) => cmd_clutter::run(&args),
    };
    let result = result.and_then(|()| {
        use std::io::Write as _;
        std::io::stdout().flush().map_err(anyhow::Error::from)
    });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // The reader went away (`| head`): what it wanted it has; not an error.
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            // One line: the error and its causes.
            eprintln!("safenav: error: {}", error_line(&e));
            ExitCode::FAILURE
        }
    }
}

fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|cause| {
        cause
            .downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// The error and its causes on one line. A cause whose text its parent's message already
/// contains (library errors that print their source, like `"{scenario}: {source}"`) is not
/// repeated.
fn error_line(e: &anyhow::Error) -> String {
    let mut line = e.to_string();
    for cause in e.chain().skip(1) {
        let text = cause.to_string();
        if !line.contains(&text) {
            line.push_str(": ");
            line.push_str(&text);
        }
    }
    message::shorten_long_numbers(&one_line(&line))
}

fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// `--help` and `--version` print as usual; any other command-line error is one line on stderr
/// and exit code 1, like every other error (clap's own would be several lines and code 2).
fn usage_error(e: &clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    match e.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
            let _ = e.print();
            ExitCode::SUCCESS
        }
        ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            eprintln!("safenav: error: a subcommand is required (try --help)");
            ExitCode::FAILURE
        }
        _ => {
            // clap's message up to its usage hint, e.g. "the following required arguments
            // were not provided: --map <MAP>".
            let rendered = e.render().to_string();
            let message: Vec<&str> = rendered
                .lines()
                .take_while(|l| !(l.starts_with("Usage:") || l.starts_with("For more information")))
                .collect();
            let message = one_line(&message.join(" "));
            let reason = message.strip_prefix("error: ").unwrap_or(&message);
            eprintln!("safenav: error: {reason} (try --help)");
            ExitCode::FAILURE
        }
    }
}
