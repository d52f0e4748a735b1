//! `fmu`: write yawlab's plant, or one of its stability controllers, as a Functional
//! Mock-up Unit.
//!
//! `fmu export --vehicle sedan --out sedan.fmu [--fmi 2|3] [--controller pid
//! [--controller-config pid.toml]]`

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
use yawlab_fmu::export::library_beside_executable;
use yawlab_fmu::{export, ExportOptions, FmiVersion};

#[derive(Parser)]
#[command(
    name = "fmu",
    about = "yawlab's plant, or a stability controller, as a co-simulation FMU (FMI 2.0 or 3.0)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Write the plant (a vehicle on its tires and the road), or with --controller a
    /// stability controller for that vehicle, as a co-simulation FMU.
    Export {
        /// Vehicle preset (seed_car, sedan, ev_awd) or vehicle TOML file.
        #[arg(long, default_value = "sedan")]
        vehicle: String,
        /// The FMU to write.
        #[arg(long)]
        out: PathBuf,
        /// FMI version.
        #[arg(long, value_enum, default_value_t = Fmi::V2)]
        fmi: Fmi,
        /// The FMU binary to pack (default: libyawlab_fmu.so beside this command).
        #[arg(long)]
        library: Option<PathBuf>,
        /// Stop time of the default experiment, s.
        #[arg(long, default_value_t = 10.0)]
        stop_time: f64,
        /// Export this stability controller (none, pid, lqr) instead of the plant.
        #[arg(long)]
        controller: Option<String>,
        /// The controller's parameters, a TOML table (as `maneuver --controller-config`).
        #[arg(long, requires = "controller")]
        controller_config: Option<PathBuf>,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum Fmi {
    /// FMI 2.0 co-simulation.
    #[value(name = "2")]
    V2,
    /// FMI 3.0 co-simulation.
    #[value(name = "3")]
    V3,
}

fn main() -> ExitCode {
    let Command::Export {
        vehicle,
        out,
        fmi,
        library,
        stop_time,
        controller,
        controller_config,
    } = Cli::parse().command;
    let parameters = match &controller_config {
        None => toml::Table::new(),
        Some(path) => match std::fs::read_to_string(path)
            .map_err(|e| e.to_string())
            .and_then(|t| t.parse::<toml::Table>().map_err(|e| e.to_string()))
        {
            Ok(t) => t,
            Err(e) => {
                eprintln!("error: {}: {e}", path.display());
                return ExitCode::FAILURE;
            }
        },
    };
    let Some(library) = library.or_else(library_beside_executable) else {
        eprintln!(
            "error: libyawlab_fmu.so is not beside this command: build it with `cargo build \
             --release -p yawlab-fmu`, or give --library"
        );
        return ExitCode::FAILURE;
    };
    let version = match fmi {
        Fmi::V2 => FmiVersion::V2,
        Fmi::V3 => FmiVersion::V3,
    };
    let options = ExportOptions {
        vehicle,
        version,
        library,
        stop_time_s: stop_time,
        controller: controller.map(|c| (c, parameters)),
    };
    match export(&options, &out) {
        Ok(e) => {
            println!(
                "wrote {} (FMI {}, co-simulation): {} ({} files, token {})",
                out.display(),
                match version {
                    FmiVersion::V2 => "2.0",
                    FmiVersion::V3 => "3.0",
                },
                e.vehicle_name,
                e.files.len(),
                e.token
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
