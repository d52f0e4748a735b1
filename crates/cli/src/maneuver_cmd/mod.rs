//! The `maneuver` command: run one maneuver of the catalogue with a vehicle and a stability
//! controller, print a summary table, write the trace and a JSON summary.
//!
//! - [`args`]: the command line (clap) and the controllers to choose from.
//! - [`yawlab_bench::summary`]: the [`Summary`] of a run and its table (shared with the
//!   `bench` command).
//! - [`output`]: the files of the output folder, one writer each.
//!
//! Exit status (see [`CmdError::exit_code`]): 0 when the run was simulated and its files
//! written, whatever the verdict (a car failing a criterion, spinning or leaving the course
//! is a result, not an error); 1 when a file cannot be read or written; 2 for a usage error
//! (an unknown maneuver, controller or vehicle preset, with the valid names listed).

pub mod args;
pub mod output;

use std::fmt;
use std::io::Write;
use std::path::{Path, PathBuf};

use yawlab_maneuvers::{ManeuverOptions, CATALOGUE};
use yawlab_sim::RunSettings;
use yawlab_tire::Tire;
use yawlab_vehicle::{load_vehicle_parts, preset_names, Vehicle, VehicleError};

pub use args::Cli;
use output::{writers, Run};
use yawlab_bench::summary::{self, run_full, summarise, RunContext};
use yawlab_controllers::{ConfigError, CONTROLLERS};

/// Why the command failed.
#[derive(Debug)]
pub enum CmdError {
    /// The command line asks for something there is not (exit 2).
    Usage(String),
    /// A file could not be read or written (exit 1).
    Failed(anyhow::Error),
}

impl CmdError {
    /// The process exit status: 2 for a usage error, 1 otherwise.
    pub fn exit_code(&self) -> u8 {
        match self {
            CmdError::Usage(_) => 2,
            CmdError::Failed(_) => 1,
        }
    }
}

impl fmt::Display for CmdError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CmdError::Usage(msg) => f.write_str(msg),
            CmdError::Failed(e) => f.write_str(&crate::error_message(e)),
        }
    }
}

impl From<anyhow::Error> for CmdError {
    fn from(e: anyhow::Error) -> Self {
        CmdError::Failed(e)
    }
}

/// Run a parsed command line, printing the list or the summary table to `out`.
pub fn run(cli: &Cli, out: &mut dyn Write) -> Result<(), CmdError> {
    if cli.list {
        return print(out, |out| write_list(out));
    }
    let Some(name) = cli.maneuver.as_deref() else {
        return Err(CmdError::Usage(format!(
            "no maneuver given; {}",
            known("maneuvers", &CATALOGUE)
        )));
    };
    if !CATALOGUE.iter().any(|(n, _)| *n == name) {
        return Err(CmdError::Usage(format!(
            "unknown maneuver '{name}'; {}",
            known("maneuvers", &CATALOGUE)
        )));
    }
    if !yawlab_controllers::is_known(&cli.controller) {
        return Err(CmdError::Usage(format!(
            "unknown controller '{}'; {}\n  fmu:PATH  a co-simulation FMU (FMI 2.0 or 3.0)",
            cli.controller,
            known("controllers", &CONTROLLERS)
        )));
    }
    let (config, config_path) = match &cli.controller_config {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| {
                CmdError::Failed(anyhow::anyhow!("{}: cannot read: {e}", path.display()))
            })?;
            let table: toml::Table = text
                .parse()
                .map_err(|e| CmdError::Failed(anyhow::anyhow!("{}: {e}", path.display())))?;
            (table, path.display().to_string())
        }
        None => (toml::Table::new(), String::new()),
    };
    let (vehicle, tires) = load(cli)?;
    let mut controller =
        yawlab_controllers::build(&cli.controller, &vehicle, &config).map_err(|e| match e {
            ConfigError::UnknownController { .. } => CmdError::Usage(e.to_string()),
            e if config_path.is_empty() => CmdError::Failed(anyhow::anyhow!("{e}")),
            e => CmdError::Failed(anyhow::anyhow!("{config_path}: {e}")),
        })?;

    let options = ManeuverOptions {
        speed_kmh: cli.speed,
        mu: cli.mu,
        split_mu: cli.split_mu,
        mirrored: cli.mirror,
        duration_s: cli.duration,
        body_width_m: Some(vehicle.params().geometry.body_width_m),
        road: None,
    };
    options.check().map_err(CmdError::Usage)?;
    let maneuver = yawlab_maneuvers::build(name, &options).ok_or_else(|| {
        CmdError::Usage(format!(
            "maneuver '{name}' is listed but cannot be built; {}",
            known("maneuvers", &CATALOGUE)
        ))
    })?;

    let folder = cli.out.clone().unwrap_or_else(|| default_folder(name));
    std::fs::create_dir_all(&folder).map_err(|e| {
        CmdError::Failed(anyhow::Error::new(e).context(format!(
            "{}: cannot create the output folder",
            folder.display()
        )))
    })?;

    let settings = RunSettings {
        dt_s: cli.step,
        record_every: usize::try_from(cli.record_every).unwrap_or(usize::MAX),
        duration_s: cli.duration,
        sensors: cli.sensors.model(cli.seed),
        pace: cli.realtime,
        ..RunSettings::default()
    };
    let result = run_full(
        &vehicle,
        &*maneuver,
        &mut *controller,
        &settings,
        cli.single,
    );

    let run = Run {
        maneuver: &*maneuver,
        vehicle: &vehicle,
        result: &result,
    };
    let writers = writers();
    let mut summary = summarise(&RunContext {
        name,
        options: &options,
        settings: &settings,
        maneuver: &*maneuver,
        vehicle: &vehicle,
        vehicle_spec: &cli.vehicle,
        tires,
        tire_override: cli.tire.is_some(),
        controller: &*controller,
        controller_config: cli
            .controller_config
            .as_ref()
            .map(|p| p.display().to_string()),
        result: &result,
        folder: &folder,
    });
    summary.files = writers
        .iter()
        .map(|w| summary::FileInfo {
            file: w.file_name().to_string(),
            contents: w.contents(&run),
        })
        .collect();
    output::write_all(&writers, &run, &summary, &folder)?;
    print(out, |out| summary::write_table(&summary, out))
}

/// Load the vehicle, with `--tire` on all four wheels if given; also the tire files' names
/// (front, rear).
fn load(cli: &Cli) -> Result<(Vehicle, (String, String)), CmdError> {
    let vehicle_error = |e: VehicleError| match e {
        VehicleError::UnknownPreset { .. } => CmdError::Usage(e.to_string()),
        e => CmdError::Failed(e.into()),
    };
    let (params, front, rear) = load_vehicle_parts(&cli.vehicle).map_err(vehicle_error)?;
    let (front, rear, names) = match &cli.tire {
        Some(path) => {
            let tire = Tire::from_file(path).map_err(|e| CmdError::Failed(e.into()))?;
            let name = path.display().to_string();
            (tire.clone(), tire, (name.clone(), name))
        }
        None => {
            let names = (params.tires.front.clone(), params.tires.rear.clone());
            (front, rear, names)
        }
    };
    let vehicle = Vehicle::new(params, front, rear).map_err(vehicle_error)?;
    Ok((vehicle, names))
}

/// `the maneuvers are:` and one `name  description` line each.
fn known(what: &str, list: &[(&str, &str)]) -> String {
    let width = list.iter().map(|(n, _)| n.len()).max().unwrap_or(0);
    let mut text = format!("the {what} are:");
    for (n, d) in list {
        text.push_str(&format!("\n  {n:<width$}  {d}"));
    }
    text
}

/// `--list`: the maneuvers, the controllers and the vehicle presets.
fn write_list(out: &mut dyn Write) -> std::io::Result<()> {
    let width = CATALOGUE
        .iter()
        .chain(CONTROLLERS.iter())
        .map(|(n, _)| n.len())
        .max()
        .unwrap_or(0);
    writeln!(out, "maneuvers:")?;
    for (n, d) in CATALOGUE {
        writeln!(out, "  {n:<width$}  {d}")?;
    }
    writeln!(out, "\ncontrollers (--controller):")?;
    for (n, d) in CONTROLLERS {
        writeln!(out, "  {n:<width$}  {d}")?;
    }
    writeln!(
        out,
        "  {:<width$}  a co-simulation FMU (FMI 2.0 or 3.0) fed by name (see the README)",
        "fmu:PATH"
    )?;
    writeln!(
        out,
        "\nvehicles (--vehicle): the presets {}, or a parameter file (.toml)",
        preset_names().join(", ")
    )
}

/// Print to `out`; a closed pipe (`maneuver ... | head`) is not an error.
fn print(
    out: &mut dyn Write,
    f: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), CmdError> {
    match f(out).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(CmdError::Failed(
            anyhow::Error::new(e).context("cannot write to standard output"),
        )),
    }
}

/// The default output folder of a maneuver: `out/<name>`.
pub fn default_folder(name: &str) -> PathBuf {
    Path::new("out").join(name)
}
