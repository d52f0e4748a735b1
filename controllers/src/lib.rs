//! yawlab's stability controllers, on the [`yawlab_sim::Controller`] interface.
//!
//! | name | what it is |
//! |---|---|
//! | `none` | no stability controller: the passive car |
//! | `pid` | yaw-rate PID ESC with a sideslip override ([`pid`]) |
//! | `lqr` | gain-scheduled LQR on the single-track model ([`lqr`]) |
//! | `mpc` | torque-vectoring linear time-varying MPC solved by clarabel ([`mpc`]) |
//! | `fmu:PATH` | a co-simulation FMU (FMI 2.0 or 3.0) run as the controller ([`fmu`]) |
//!
//! A controller is built from the vehicle it drives and a TOML table of parameters
//! ([`build`]): every parameter has a default, a unit and a valid range ([`params`]); a
//! wrong key or value is refused naming the key ([`ConfigError`]).
//!
//! Shared pieces: what the controller knows of the car ([`car`]), the sideslip and
//! friction estimator ([`estimator`]), the yaw-rate reference, sideslip bound and
//! statistics ([`core`]), and the yaw-moment allocation with its wheel-slip limiter
//! ([`allocation`]).
#![warn(missing_docs)]

pub mod allocation;
pub mod car;
pub mod config;
pub mod core;
pub mod estimator;
pub mod fmu;
pub mod lqr;
pub mod mpc;
pub mod pid;

pub use config::{ConfigError, ParamKind, ParamSpec, Params};

use yawlab_sim::{Controller, Passive};
use yawlab_vehicle::Vehicle;

/// The controllers by name, with one line on what each is.
pub const CONTROLLERS: [(&str, &str); 4] = [
    ("none", "no stability controller: the passive car"),
    (
        "pid",
        "yaw-rate PID ESC: sideslip override, speed-scheduled gains, differential braking / torque vectoring",
    ),
    (
        "lqr",
        "LQR on the single-track model (sideslip and yaw-rate error, yaw moment), gain-scheduled with speed",
    ),
    (
        "mpc",
        "torque-vectoring LTV MPC: single-track motion with each wheel's force at combined slip from the car's tires, actuator lags and the sensors' delay, optional integrated steering; one clarabel QP per step",
    ),
];

/// Names of the controllers, in [`CONTROLLERS`] order.
pub fn names() -> Vec<&'static str> {
    CONTROLLERS.iter().map(|(n, _)| *n).collect()
}

/// The controllers' names for an error message: the registry's and `fmu:PATH`.
pub fn known_names() -> String {
    format!("{}, fmu:PATH", names().join(", "))
}

/// Whether `name` names a controller: one of [`CONTROLLERS`] or `fmu:PATH` (the file is
/// read when the controller is built).
pub fn is_known(name: &str) -> bool {
    names().contains(&name) || is_fmu(name)
}

fn is_fmu(name: &str) -> bool {
    name.strip_prefix(fmu::PREFIX)
        .is_some_and(|p| !p.is_empty())
}

/// The parameters of a controller (the common ones first), or `None` for an unknown name.
/// An FMU controller takes its own (and `[inputs]`, `[outputs]` tables: [`fmu`]).
pub fn params(name: &str) -> Option<Vec<ParamSpec>> {
    if is_fmu(name) {
        return Some(fmu::PARAMS.to_vec());
    }
    let own: &[ParamSpec] = match name {
        "none" => return Some(Vec::new()),
        "pid" => &pid::PARAMS,
        "lqr" => &lqr::PARAMS,
        "mpc" => &mpc::PARAMS,
        _ => return None,
    };
    Some(core::COMMON_PARAMS.iter().chain(own).copied().collect())
}

/// Build the controller `name` for `vehicle`, with the parameters of `config` (a TOML
/// table; missing keys take their defaults, an optional `controller = "NAME"` must match).
/// Every controller is `Send`: it may run on another thread than the one that built it (an
/// environment's parallel episodes, a grid's workers).
pub fn build(
    name: &str,
    vehicle: &Vehicle,
    config: &toml::Table,
) -> Result<Box<dyn Controller + Send>, ConfigError> {
    if let Some(path) = name.strip_prefix(fmu::PREFIX).filter(|p| !p.is_empty()) {
        return Ok(Box::new(fmu::FmuController::load(
            std::path::Path::new(path),
            config,
        )?));
    }
    let specs = params(name).ok_or_else(|| ConfigError::UnknownController {
        name: name.into(),
        known: known_names(),
    })?;
    // The MPC's fallback PID takes its own keys from a [fallback_pid] table.
    let mut config = config.clone();
    let fallback_table = if name == "mpc" {
        match config.remove("fallback_pid") {
            None => Some(toml::Table::new()),
            Some(toml::Value::Table(t)) => Some(t),
            Some(v) => {
                return Err(ConfigError::Invalid {
                    key: "fallback_pid".into(),
                    value: v.to_string(),
                    why: "a table of the PID's parameters ([fallback_pid])".into(),
                })
            }
        }
    } else {
        None
    };
    if name != "mpc" {
        let copyable: Box<dyn Controller + Send> = build_copyable(name, vehicle, &config)?;
        return Ok(copyable);
    }
    let p = Params::read(name, &specs, &config)?;
    let core = core::Core::new(car::Car::of(vehicle), &p);
    let fallback = match (p.word("fallback"), fallback_table) {
        ("pid", Some(own)) => Some(fallback_pid(&config, own, core.clone())?),
        _ => None,
    };
    Ok(Box::new(mpc::Mpc::new(core, &p, fallback).map_err(
        |why| ConfigError::Vehicle {
            controller: name.into(),
            why,
        },
    )?))
}

/// A controller whose whole state can be copied: what a controller FMU needs to answer its
/// outputs at a communication point without taking the step (a copy is updated, and kept
/// when the step is taken).
pub trait CopyableController: Controller + Send {
    /// A copy, state and all.
    fn boxed_copy(&self) -> Box<dyn CopyableController>;
}

impl<T: Controller + Send + Clone + 'static> CopyableController for T {
    fn boxed_copy(&self) -> Box<dyn CopyableController> {
        Box::new(self.clone())
    }
}

/// [`build`] for the controllers whose state can be copied (`none`, `pid`, `lqr`); the MPC
/// (its solver's workspace is not copied) and FMU controllers are refused saying so.
pub fn build_copyable(
    name: &str,
    vehicle: &Vehicle,
    config: &toml::Table,
) -> Result<Box<dyn CopyableController>, ConfigError> {
    if name == "mpc" || is_fmu(name) {
        return Err(ConfigError::Load {
            controller: name.into(),
            why: "its state cannot be copied (the MPC's solver workspace, an FMU's instance): \
                  only none, pid and lqr can be exported as FMUs"
                .into(),
        });
    }
    let specs = params(name).ok_or_else(|| ConfigError::UnknownController {
        name: name.into(),
        known: known_names(),
    })?;
    let p = Params::read(name, &specs, config)?;
    if name == "none" {
        return Ok(Box::new(Passive));
    }
    let core = core::Core::new(car::Car::of(vehicle), &p);
    Ok(match name {
        "pid" => Box::new(pid::Pid::new(core, &p)),
        "lqr" => Box::new(lqr::Lqr::new(core, &p).map_err(|why| ConfigError::Vehicle {
            controller: name.into(),
            why,
        })?),
        _ => unreachable!("params() knows only none, pid, lqr and mpc"),
    })
}

/// The MPC's fallback PID: the MPC's common parameters with the PID's own from `own` (the
/// `[fallback_pid]` table; a common key there is refused: it is the MPC's to set).
fn fallback_pid(
    mpc_config: &toml::Table,
    own: toml::Table,
    core: core::Core,
) -> Result<pid::Pid, ConfigError> {
    let mut table = toml::Table::new();
    for spec in &core::COMMON_PARAMS {
        if let Some(v) = mpc_config.get(spec.key) {
            table.insert(spec.key.into(), v.clone());
        }
    }
    for (key, value) in own {
        if core::COMMON_PARAMS.iter().any(|s| s.key == key) {
            return Err(ConfigError::Invalid {
                key: format!("fallback_pid.{key}"),
                value: value.to_string(),
                why: "a parameter the MPC and its fallback share: set it at the top level".into(),
            });
        }
        table.insert(key, value);
    }
    let specs = params("pid").unwrap_or_default();
    let p = Params::read("pid", &specs, &table).map_err(|e| match e {
        ConfigError::UnknownKey { key, known, .. } => ConfigError::UnknownKey {
            controller: "mpc".into(),
            key: format!("fallback_pid.{key}"),
            known: format!("the PID's own keys: {known}"),
        },
        ConfigError::Invalid { key, value, why } => ConfigError::Invalid {
            key: format!("fallback_pid.{key}"),
            value,
            why,
        },
        e => e,
    })?;
    Ok(pid::Pid::new(core, &p))
}
