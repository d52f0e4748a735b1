//! What the controller tests share: building cars, maneuvers and controllers by name, and
//! reading a run.
#![allow(dead_code)]

use yawlab_maneuvers::ManeuverOptions;
use yawlab_sim::{Maneuver, Report, RunResult, RunSettings, SensorModel};
use yawlab_vehicle::{load_vehicle, Vehicle};

/// The controllers of the crate that act (not `none`).
pub const ACTIVE: [&str; 3] = ["pid", "lqr", "mpc"];

/// A preset vehicle.
pub fn vehicle(name: &str) -> Vehicle {
    load_vehicle(name).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// A catalogue maneuver with options, sized for the vehicle.
pub fn maneuver(name: &str, vehicle: &Vehicle, options: ManeuverOptions) -> Box<dyn Maneuver> {
    let options = ManeuverOptions {
        body_width_m: Some(vehicle.params().geometry.body_width_m),
        ..options
    };
    yawlab_maneuvers::build(name, &options).unwrap_or_else(|| panic!("no maneuver {name}"))
}

/// One run of a maneuver with a controller (default parameters) and sensors.
pub fn run_with(
    vehicle: &Vehicle,
    maneuver: &dyn Maneuver,
    controller: &str,
    sensors: SensorModel,
) -> RunResult {
    let mut c = yawlab_controllers::build(controller, vehicle, &toml::Table::new())
        .unwrap_or_else(|e| panic!("{controller}: {e}"));
    let settings = RunSettings {
        sensors,
        ..RunSettings::default()
    };
    yawlab_sim::run(vehicle, maneuver, &mut *c, &settings)
}

/// One run with production sensors.
pub fn run(vehicle: &Vehicle, maneuver: &dyn Maneuver, controller: &str) -> RunResult {
    run_with(vehicle, maneuver, controller, SensorModel::default())
}

/// The full multi-run procedure of a maneuver with a controller, production sensors.
pub fn series(vehicle: &Vehicle, maneuver: &dyn Maneuver, controller: &str) -> Report {
    let mut c = yawlab_controllers::build(controller, vehicle, &toml::Table::new())
        .unwrap_or_else(|e| panic!("{controller}: {e}"));
    maneuver
        .series_report(vehicle, &mut *c, &RunSettings::default())
        .expect("the maneuver has a procedure")
}

/// A metric's value by name.
pub fn metric(report: &Report, name: &str) -> f64 {
    report
        .metrics
        .iter()
        .find(|m| m.name == name)
        .unwrap_or_else(|| panic!("no metric '{name}' in {:?}", report.metrics))
        .value
}

/// A metric's verdict by name.
pub fn verdict(report: &Report, name: &str) -> Option<bool> {
    report
        .metrics
        .iter()
        .find(|m| m.name == name)
        .unwrap_or_else(|| panic!("no metric '{name}'"))
        .pass
}

/// A controller statistic by name.
pub fn statistic(result: &RunResult, name: &str) -> f64 {
    result
        .controller_statistics
        .iter()
        .find(|m| m.name == name)
        .unwrap_or_else(|| {
            panic!(
                "no statistic '{name}' in {:?}",
                result.controller_statistics
            )
        })
        .value
}

/// Sum over the samples from `from_s` (s) of f(k) dt.
pub fn integral(r: &RunResult, from_s: f64, f: impl Fn(usize) -> f64) -> f64 {
    let t = r.trace.time();
    (1..t.len())
        .filter(|k| t[*k] >= from_s)
        .map(|k| f(k) * (t[k] - t[k - 1]))
        .sum()
}

/// Energy the brakes dissipated from `from_s` (s) on, J: the integral of |brake torque x
/// wheel speed| over the four wheels.
pub fn brake_energy_j(r: &RunResult, from_s: f64) -> f64 {
    ["fl", "fr", "rl", "rr"]
        .iter()
        .map(|w| {
            let torque = r.trace.channel(&format!("brake_torque_{w}_nm"));
            let speed = r.trace.channel(&format!("wheel_speed_{w}_radps"));
            integral(r, from_s, |k| (torque[k] * speed[k]).abs())
        })
        .sum()
}

/// Largest |x| of a channel.
pub fn peak_abs(result: &RunResult, channel: &str) -> f64 {
    yawlab_sim::signal::peak_abs(result.trace.channel(channel))
}
