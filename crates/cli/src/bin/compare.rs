//! `compare`: agreement of two traces, channel by channel. See `compare --help`.

use std::process::ExitCode;

use clap::{CommandFactory, Parser};
use yawlab_cli::compare::{run, Cli};

fn main() -> ExitCode {
    // Usage errors: clap prints them and exits with 2 (`--help`, `--version`: 0).
    let cli = Cli::parse();
    if let Err(msg) = cli.validate() {
        Cli::command()
            .error(clap::error::ErrorKind::ArgumentConflict, msg)
            .exit();
    }
    let stdout = std::io::stdout();
    yawlab_cli::finish(run(&cli, &mut stdout.lock()))
}
