//! `safenav-ros`: the safenav navigator as a ROS 1 node. See the README's "Run on a robot".

use std::path::PathBuf;
use std::process::ExitCode;

use safenav_ros::config::NodeConfig;

const USAGE: &str = "usage: safenav-ros [--config FILE.toml] [--print-config]

Runs the safenav navigator as a ROS 1 node (ROS_MASTER_URI, default http://localhost:11311).
With no arguments: fusion, safenav profile, the paper's section 5.2 robot with a 0.1 m radius,
move_base's topic names. --print-config prints the effective config as TOML and exits.";

fn main() -> ExitCode {
    let mut config: Option<PathBuf> = None;
    let mut print = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--config" => match args.next() {
                Some(p) => config = Some(p.into()),
                None => return usage("--config needs a file"),
            },
            "--print-config" => print = true,
            "-h" | "--help" => {
                println!("{USAGE}");
                return ExitCode::SUCCESS;
            }
            // roslaunch appends remappings and private names; they are not ours to refuse.
            s if s.starts_with("__") || s.contains(":=") => {}
            other => return usage(&format!("unknown argument {other:?}")),
        }
    }
    let cfg = match &config {
        Some(p) => match NodeConfig::load(p) {
            Ok(c) => c,
            Err(e) => {
                eprintln!("safenav-ros: {e}");
                return ExitCode::from(2);
            }
        },
        None => NodeConfig::default(),
    };
    let effective = toml::to_string(&cfg).unwrap_or_else(|e| format!("(not printable: {e})"));
    if print {
        print!("{effective}");
        return ExitCode::SUCCESS;
    }
    let source = config.map_or("defaults (no --config)".to_string(), |p| {
        p.display().to_string()
    });
    eprintln!("[safenav-ros] config from {source}:\n{effective}");
    let master =
        std::env::var("ROS_MASTER_URI").unwrap_or_else(|_| "http://localhost:11311".into());
    let rt = match tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
    {
        Ok(rt) => rt,
        Err(e) => {
            eprintln!("safenav-ros: cannot start the async runtime: {e}");
            return ExitCode::FAILURE;
        }
    };
    match rt.block_on(safenav_ros::node::run(cfg, &master)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("safenav-ros: {e}");
            ExitCode::FAILURE
        }
    }
}

fn usage(msg: &str) -> ExitCode {
    eprintln!("safenav-ros: {msg}\n{USAGE}");
    ExitCode::from(2)
}
