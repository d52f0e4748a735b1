//! `tire`: evaluate and inspect tire property files. See `tire --help`.

use std::process::ExitCode;

use clap::Parser;
use yawlab_cli::tire_cmd::{run, Cli};

fn main() -> ExitCode {
    // Usage errors: clap prints them and exits with 2 (`--help`, `--version`: 0).
    let cli = Cli::parse();
    let stdout = std::io::stdout();
    yawlab_cli::finish(run(&cli, &mut stdout.lock()))
}
