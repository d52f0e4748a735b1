//! `maneuver`: run a standard maneuver in closed loop. See `maneuver --help`.

use std::process::ExitCode;

use clap::Parser;
use yawlab_cli::maneuver_cmd::{run, Cli};

fn main() -> ExitCode {
    // Usage errors of the options: clap prints them and exits with 2 (`--help`: 0).
    let cli = Cli::parse();
    let stdout = std::io::stdout();
    match run(&cli, &mut stdout.lock()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
