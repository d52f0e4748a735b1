//! The runner is deterministic (same inputs, same bits), runs the controller at its own
//! rate holding its command in between, applies the controller's commands on top of the
//! driver's, and stops early on a spin.

use yawlab_sim::{
    run, ActuatorCommand, Controller, DriverRequest, Ending, Passive, RunSettings, Sensors,
};
use yawlab_vehicle::load_vehicle;

mod common;
use common::Weave;

/// Adds a fixed brake torque on the front-left wheel and counts its calls.
struct CountingBrake {
    calls: usize,
}

impl Controller for CountingBrake {
    fn name(&self) -> &str {
        "counting"
    }
    fn reset(&mut self) {
        self.calls = 0;
    }
    fn rate_hz(&self) -> f64 {
        50.0
    }
    fn update(&mut self, _s: &Sensors, _d: &DriverRequest) -> ActuatorCommand {
        self.calls += 1;
        ActuatorCommand {
            brake_torque_delta_nm: [300.0, 0.0, 0.0, 0.0],
            ..ActuatorCommand::default()
        }
    }
}

#[test]
fn two_runs_with_the_same_inputs_are_bit_identical() {
    let vehicle = load_vehicle("seed_car").unwrap();
    let m = Weave {
        amplitude_rad: 1.0,
        mu: 1.0,
    };
    let a = run(&vehicle, &m, &mut Passive, &RunSettings::default());
    let b = run(&vehicle, &m, &mut Passive, &RunSettings::default());
    assert_eq!(a.ending, Ending::Completed);
    assert_eq!(a.trace.len(), 3001, "0 to 3 s at 1 ms, both ends");
    assert_eq!(a.trace, b.trace);
    assert!(a.report.metrics[0].value > 2.0, "{:?}", a.report);
}

#[test]
fn the_controller_runs_at_its_rate_and_its_command_reaches_the_wheels() {
    let vehicle = load_vehicle("seed_car").unwrap();
    let m = Weave {
        amplitude_rad: 0.0,
        mu: 1.0,
    };
    let mut c = CountingBrake { calls: 0 };
    let r = run(&vehicle, &m, &mut c, &RunSettings::default());
    // 3 s at 50 Hz: calls at steps 0, 20, ..., 3000.
    assert_eq!(c.calls, 151);
    assert_eq!(r.controller.calls, 151);
    assert!(r.controller.mean_s >= 0.0 && r.controller.max_s >= r.controller.mean_s);
    // The extra front-left brake yaws the car to the left (the braked side).
    let yaw = *r.trace.channel("yaw_rad").last().unwrap();
    assert!(yaw > 1e-3, "yaw {yaw}");
    let brake = r.trace.channel("brake_torque_fl_nm");
    assert!(brake.iter().any(|b| b.abs() > 100.0));
}

/// Pulls the handbrake: locks the rear wheels.
struct Handbrake;

impl Controller for Handbrake {
    fn name(&self) -> &str {
        "handbrake"
    }
    fn reset(&mut self) {}
    fn update(&mut self, _s: &Sensors, _d: &DriverRequest) -> ActuatorCommand {
        ActuatorCommand {
            brake_torque_delta_nm: [0.0, 0.0, 5000.0, 5000.0],
            ..ActuatorCommand::default()
        }
    }
}

#[test]
fn a_spin_ends_the_run() {
    let vehicle = load_vehicle("seed_car").unwrap();
    // Steering with the rear wheels locked on a slippery road: the car spins.
    let m = Weave {
        amplitude_rad: 3.0,
        mu: 0.5,
    };
    let r = run(&vehicle, &m, &mut Handbrake, &RunSettings::default());
    assert_eq!(r.ending, Ending::Spun, "simulated {} s", r.simulated_s);
    assert!(r.simulated_s < 3.0);
}
