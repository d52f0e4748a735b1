//! A stability controller from a co-simulation FMU (FMI 2.0 or 3.0): `--controller
//! fmu:PATH`. The FMU is unpacked into a temporary folder, its binary for this platform
//! loaded and instantiated; at each control instant the harness advances it to the
//! instant, sets its inputs from the sensors and the driver's request, and reads the
//! per-wheel commands back ([`signals`] has the names). Inputs are set before outputs are
//! read at the same communication point, so an FMU with direct feed-through answers the
//! instant's inputs (as the harness's own controllers do), and one without it answers with
//! what it computed over the step before.
//!
//! The controller's configuration takes `rate_hz` (0: the FMU's default experiment step,
//! or 100 Hz without one) and two tables naming the FMU's own variables where they differ
//! from the convention: `[inputs]` (`fmu_variable = "harness_signal"`) and `[outputs]`
//! (`fmu_variable = "harness_output"`). Every FMU input must be fed (one left at its start
//! value would be a silent default) and at least one command output must be read: either
//! is refused at build time, naming the variable.
//!
//! An FMU that fails during a run (an error status, a non-finite output) is logged once
//! with the FMU's own messages; from that instant the controller commands nothing (the car
//! runs passive, as with an ECU that has shut down) and its statistics report when it
//! failed.

pub mod binary;
pub mod description;
pub mod signals;

use std::io::Read;
use std::path::{Path, PathBuf};

use yawlab_sim::{
    ActuatorCommand, Controller, ControllerTelemetry, DriverRequest, Metric, Sensors,
};

use crate::config::{ConfigError, ParamSpec, Params};
use binary::Slave;
use description::{Causality, Description, Version};
use signals::{Output, Signal};

/// The prefix of an FMU controller's name.
pub const PREFIX: &str = "fmu:";

/// The FMU controller's parameters (besides the `[inputs]` and `[outputs]` tables).
pub const PARAMS: [ParamSpec; 1] = [ParamSpec::number(
    "rate_hz",
    "Hz",
    0.0,
    0.0,
    10_000.0,
    "Update rate; 0: 1 / the FMU's default-experiment step size, or 100 Hz when it has none",
)];

/// The platform folder of FMI 2.0 binaries for this machine.
fn platform(version: Version) -> Result<&'static str, String> {
    let (os, arch) = (std::env::consts::OS, std::env::consts::ARCH);
    Ok(match (version, os, arch) {
        (Version::V2, "linux", "x86_64") => "linux64",
        (Version::V2, "linux", "x86") => "linux32",
        (Version::V2, "macos", _) => "darwin64",
        (Version::V2, "windows", "x86_64") => "win64",
        (Version::V3, "linux", "x86_64") => "x86_64-linux",
        (Version::V3, "linux", "aarch64") => "aarch64-linux",
        (Version::V3, "macos", "x86_64") => "x86_64-darwin",
        (Version::V3, "macos", "aarch64") => "aarch64-darwin",
        (Version::V3, "windows", "x86_64") => "x86_64-windows",
        _ => return Err(format!("no FMI platform folder known for {arch}-{os}")),
    })
}

fn library_file(identifier: &str) -> String {
    format!(
        "{}{identifier}{}",
        std::env::consts::DLL_PREFIX.replace("lib", ""),
        std::env::consts::DLL_SUFFIX
    )
}

/// An FMU unpacked into a temporary folder (removed on drop).
struct Unpacked {
    dir: tempfile::TempDir,
    description: Description,
}

fn unpack(path: &Path) -> Result<Unpacked, String> {
    let file =
        std::fs::File::open(path).map_err(|e| format!("cannot open {}: {e}", path.display()))?;
    let mut archive = zip::ZipArchive::new(file)
        .map_err(|e| format!("{} is not an FMU (a zip archive): {e}", path.display()))?;
    let dir = tempfile::Builder::new()
        .prefix("yawlab-fmu-")
        .tempdir()
        .map_err(|e| format!("cannot make a folder to unpack {}: {e}", path.display()))?;
    archive
        .extract(dir.path())
        .map_err(|e| format!("cannot unpack {}: {e}", path.display()))?;
    let md = dir.path().join("modelDescription.xml");
    let mut text = String::new();
    std::fs::File::open(&md)
        .and_then(|mut f| f.read_to_string(&mut text))
        .map_err(|e| format!("{}: no modelDescription.xml ({e})", path.display()))?;
    let description =
        description::parse(&text, &format!("{}/modelDescription.xml", path.display()))?;
    Ok(Unpacked { dir, description })
}

/// Where a run stands.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Phase {
    /// Instantiated, not initialized: the first update initializes at its time.
    Fresh,
    /// Initialized; the last communication point, s.
    Running(f64),
    /// Failed at this time, s: commands nothing until reset.
    Failed(f64),
}

/// A controller running an FMU.
pub struct FmuController {
    name: String,
    rate_hz: f64,
    slave: Slave,
    input_vr: Vec<u32>,
    input_signals: Vec<Signal>,
    input_values: Vec<f64>,
    output_vr: Vec<u32>,
    output_targets: Vec<(String, Output)>,
    output_values: Vec<f64>,
    phase: Phase,
    telemetry: ControllerTelemetry,
    command: ActuatorCommand,
    // The unpacked FMU: removed when the controller is dropped (after the slave: fields
    // drop in order).
    _unpacked: tempfile::TempDir,
}

fn invalid(key: &str, value: &str, why: String) -> ConfigError {
    ConfigError::Invalid {
        key: key.into(),
        value: value.into(),
        why,
    }
}

/// Take the `[inputs]` or `[outputs]` mapping out of `config`: FMU variable name to
/// harness name.
fn mapping(config: &mut toml::Table, key: &str) -> Result<Vec<(String, String)>, ConfigError> {
    match config.remove(key) {
        None => Ok(Vec::new()),
        Some(toml::Value::Table(t)) => t
            .into_iter()
            .map(|(fmu_name, v)| match v {
                toml::Value::String(s) => Ok((fmu_name, s)),
                v => Err(invalid(
                    &format!("{key}.{fmu_name}"),
                    &v.to_string(),
                    "the harness's name for this FMU variable, a string".into(),
                )),
            })
            .collect(),
        Some(v) => Err(invalid(
            key,
            &v.to_string(),
            format!("a table of FMU variable = harness name ([{key}])"),
        )),
    }
}

/// Each entry of the mapping `key` must name a variable of `causality` the FMU has and one
/// of the harness's `names`.
fn check_mapping(
    map: &[(String, String)],
    key: &str,
    causality: Causality,
    names: &[&str],
    d: &Description,
    path: &Path,
) -> Result<(), ConfigError> {
    let what = if causality == Causality::Input {
        "input"
    } else {
        "output"
    };
    for (fmu_name, harness) in map {
        let entry = || format!("{key}.{fmu_name}");
        if !d
            .reals
            .iter()
            .any(|v| v.name == *fmu_name && v.causality == causality)
        {
            return Err(invalid(
                &entry(),
                &format!("{harness:?}"),
                format!("{} has no Real {what} named {fmu_name:?}", path.display()),
            ));
        }
        if !names.contains(&harness.as_str()) {
            let kind = if causality == Causality::Input {
                "signal"
            } else {
                "output"
            };
            return Err(invalid(
                &entry(),
                &format!("{harness:?}"),
                format!(
                    "not a harness {kind}; the {kind}s are: {}",
                    names.join(", ")
                ),
            ));
        }
    }
    Ok(())
}

impl FmuController {
    /// Load the FMU at `path` with `config` (see the module documentation).
    pub fn load(path: &Path, config: &toml::Table) -> Result<Self, ConfigError> {
        let name = format!("{PREFIX}{}", path.display());
        let load_error = |why: String| ConfigError::Load {
            controller: name.clone(),
            why,
        };
        let mut config = config.clone();
        let input_map = mapping(&mut config, "inputs")?;
        let output_map = mapping(&mut config, "outputs")?;
        let p = Params::read(&name, &PARAMS, &config)?;
        let unpacked = unpack(path).map_err(load_error)?;
        let d = &unpacked.description;
        let signals = signals::signals();
        let outputs = signals::outputs();
        let signal_names: Vec<&str> = signals.iter().map(|(n, _)| n.as_str()).collect();
        let output_names: Vec<&str> = outputs.iter().map(|(n, _)| n.as_str()).collect();
        check_mapping(
            &input_map,
            "inputs",
            Causality::Input,
            &signal_names,
            d,
            path,
        )?;
        check_mapping(
            &output_map,
            "outputs",
            Causality::Output,
            &output_names,
            d,
            path,
        )?;
        if let Some(other) = d.other_io.first() {
            return Err(load_error(format!(
                "its input or output {other:?} is not a scalar Real (Float64): the harness \
                 exchanges only those"
            )));
        }
        let harness_name = |fmu_name: &str, map: &[(String, String)]| {
            map.iter()
                .find(|(f, _)| f == fmu_name)
                .map_or_else(|| fmu_name.to_string(), |(_, h)| h.clone())
        };
        let (mut input_vr, mut input_signals) = (Vec::new(), Vec::new());
        let (mut output_vr, mut output_targets) = (Vec::new(), Vec::new());
        for v in &d.reals {
            match v.causality {
                Causality::Input => {
                    let h = harness_name(&v.name, &input_map);
                    let signal = signals.iter().find(|(n, _)| *n == h).ok_or_else(|| {
                        load_error(format!(
                            "its input {:?} is no harness signal: name it in [inputs] \
                             ({:?} = \"yaw_rate_radps\", say); the signals are: {}",
                            v.name,
                            v.name,
                            signals
                                .iter()
                                .map(|(n, _)| n.as_str())
                                .collect::<Vec<_>>()
                                .join(", ")
                        ))
                    })?;
                    input_vr.push(v.vr);
                    input_signals.push(signal.1);
                }
                Causality::Output => {
                    let h = harness_name(&v.name, &output_map);
                    if let Some((n, o)) = outputs.iter().find(|(n, _)| *n == h) {
                        output_vr.push(v.vr);
                        output_targets.push((n.clone(), *o));
                    }
                }
                Causality::Other => {}
            }
        }
        if !output_targets
            .iter()
            .any(|(_, o)| !matches!(o, Output::Telemetry(_)))
        {
            return Err(load_error(format!(
                "none of its outputs ({}) is a command the harness reads \
                 (drive_delta_fl_nm, brake_delta_fl_nm, ..., steer_addition_rad): name them \
                 in [outputs]",
                d.reals
                    .iter()
                    .filter(|v| v.causality == Causality::Output)
                    .map(|v| v.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
        let rate_hz = match p.number("rate_hz") {
            r if r > 0.0 => r,
            _ => d.step_s.map_or(100.0, |s| 1.0 / s),
        };
        let folder = platform(d.version).map_err(load_error)?;
        let binary: PathBuf = unpacked
            .dir
            .path()
            .join("binaries")
            .join(folder)
            .join(library_file(&d.model_identifier));
        if !binary.is_file() {
            return Err(load_error(format!(
                "it has no binary for this platform ({} in the archive)",
                binary
                    .strip_prefix(unpacked.dir.path())
                    .unwrap_or(&binary)
                    .display()
            )));
        }
        let resources = unpacked.dir.path().join("resources");
        let slave = Slave::instantiate(d.version, &binary, &resources, &d.token, &d.model_name)
            .map_err(load_error)?;
        let n_in = input_vr.len();
        let n_out = output_vr.len();
        Ok(Self {
            name,
            rate_hz,
            slave,
            input_vr,
            input_signals,
            input_values: vec![0.0; n_in],
            output_vr,
            output_targets,
            output_values: vec![0.0; n_out],
            phase: Phase::Fresh,
            telemetry: ControllerTelemetry::default(),
            command: ActuatorCommand::default(),
            _unpacked: unpacked.dir,
        })
    }

    fn exchange(&mut self, s: &Sensors, d: &DriverRequest) -> Result<(), String> {
        match self.phase {
            Phase::Fresh => self.slave.initialize(s.time_s)?,
            Phase::Running(last) => {
                if s.time_s > last {
                    self.slave.do_step(last, s.time_s - last)?;
                }
            }
            Phase::Failed(_) => return Ok(()),
        }
        self.phase = Phase::Running(s.time_s);
        for (v, g) in self.input_values.iter_mut().zip(&self.input_signals) {
            *v = g.value(s, d);
        }
        self.slave.set(&self.input_vr, &self.input_values)?;
        self.slave.get(&self.output_vr, &mut self.output_values)?;
        let mut command = ActuatorCommand::default();
        let mut telemetry = ControllerTelemetry::default();
        for ((name, o), &x) in self.output_targets.iter().zip(&self.output_values) {
            if !x.is_finite() {
                return Err(format!("its output {name} is {x} at {} s", s.time_s));
            }
            o.apply(x, &mut command, &mut telemetry);
        }
        self.command = command;
        self.telemetry = telemetry;
        Ok(())
    }
}

impl Controller for FmuController {
    fn name(&self) -> &str {
        &self.name
    }

    fn reset(&mut self) {
        if self.phase != Phase::Fresh {
            match self.slave.reset() {
                Ok(()) => self.phase = Phase::Fresh,
                Err(why) => {
                    eprintln!("controller {}: cannot reset: {why}", self.name);
                    self.phase = Phase::Failed(0.0);
                }
            }
        }
        self.command = ActuatorCommand::default();
        self.telemetry = ControllerTelemetry::default();
    }

    fn rate_hz(&self) -> f64 {
        self.rate_hz
    }

    fn update(&mut self, sensors: &Sensors, driver: &DriverRequest) -> ActuatorCommand {
        if let Err(why) = self.exchange(sensors, driver) {
            eprintln!(
                "controller {} failed at {} s: {why}; it commands nothing from here",
                self.name, sensors.time_s
            );
            self.phase = Phase::Failed(sensors.time_s);
            self.command = ActuatorCommand::default();
            self.telemetry = ControllerTelemetry::default();
        }
        self.command
    }

    fn telemetry(&self) -> ControllerTelemetry {
        self.telemetry
    }

    fn statistics(&self) -> Vec<Metric> {
        let failed = match self.phase {
            Phase::Failed(t) => t,
            _ => -1.0,
        };
        vec![
            Metric::info("FMU update rate", self.rate_hz, "Hz"),
            Metric::info("FMU failed at (-1: it did not)", failed, "s"),
        ]
    }
}
