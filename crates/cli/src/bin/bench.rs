//! `bench`: every controller on every maneuver under each condition, as a report
//! (see [`yawlab_cli::bench_cmd`]).

use clap::Parser;
use yawlab_cli::bench_cmd::{run, Cli};

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    match run(&cli, &mut std::io::stderr()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", e.message);
            std::process::ExitCode::from(e.code)
        }
    }
}
