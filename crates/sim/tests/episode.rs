//! An [`Episode`] stepped from outside is the runner's closed loop: the same commands give
//! the same trace as [`run`] with a controller that gives them; each step is one control
//! period; the run ends when the maneuver's duration is over (or the car spins) and further
//! steps do nothing.

mod common;
use common::Weave;

use yawlab_sim::{
    run, ActuatorCommand, Controller, ControllerTelemetry, DriverRequest, Ending, Episode,
    Maneuver, Observation, RunSettings, Sensors,
};
use yawlab_vehicle::load_vehicle;

/// Brakes the inside rear wheel in proportion to the yaw rate (a crude yaw damper), and
/// reports its request as telemetry: its commands depend on what it is shown.
#[derive(Default)]
struct YawDamper {
    last: ControllerTelemetry,
}

impl YawDamper {
    fn command(s: &Sensors) -> ActuatorCommand {
        let mut brake = [0.0; 4];
        let i = if s.yaw_rate_radps > 0.0 { 2 } else { 3 };
        brake[i] = 800.0 * s.yaw_rate_radps.abs();
        ActuatorCommand {
            brake_torque_delta_nm: brake,
            ..ActuatorCommand::default()
        }
    }

    fn telemetry_for(s: &Sensors) -> ControllerTelemetry {
        ControllerTelemetry {
            yaw_moment_request_nm: 1000.0 * s.yaw_rate_radps,
            ..ControllerTelemetry::default()
        }
    }
}

impl Controller for YawDamper {
    fn name(&self) -> &str {
        "yaw damper"
    }
    fn reset(&mut self) {
        self.last = ControllerTelemetry::default();
    }
    fn rate_hz(&self) -> f64 {
        100.0
    }
    fn update(&mut self, s: &Sensors, _d: &DriverRequest) -> ActuatorCommand {
        self.last = Self::telemetry_for(s);
        Self::command(s)
    }
    fn telemetry(&self) -> ControllerTelemetry {
        self.last
    }
}

#[test]
fn an_episode_stepped_from_outside_is_the_runners_loop() {
    let vehicle = load_vehicle("seed_car").unwrap();
    let m = Weave {
        amplitude_rad: 2.0,
        mu: 0.8,
    };
    let settings = RunSettings::default();
    let by_run = run(&vehicle, &m, &mut YawDamper::default(), &settings);

    let mut episode = Episode::new(&vehicle, &m, 100.0, settings.clone());
    let mut calls = 0;
    while !episode.done() {
        let Observation { reading, .. } = episode.observation();
        episode.step(
            YawDamper::command(&reading),
            YawDamper::telemetry_for(&reading),
        );
        calls += 1;
    }
    assert_eq!(calls, by_run.controller.calls);
    assert_eq!(episode.ending(), Some(by_run.ending));
    assert_eq!(episode.simulated_s(), by_run.simulated_s);
    assert_eq!(episode.report(), by_run.report);
    let (trace, ending, simulated_s) = episode.finish();
    assert_eq!(trace, by_run.trace);
    assert_eq!((ending, simulated_s), (by_run.ending, by_run.simulated_s));
    // The controller's commands are in the trace: the damper really braked.
    assert!(trace
        .channel("brake_delta_rl_nm")
        .iter()
        .any(|&b| b > 100.0));
    assert!(trace
        .channel("yaw_moment_request_nm")
        .iter()
        .any(|&t| t != 0.0));
}

#[test]
fn each_step_is_one_control_period_until_the_end() {
    let vehicle = load_vehicle("seed_car").unwrap();
    let m = Weave {
        amplitude_rad: 0.5,
        mu: 1.0,
    };
    let settings = RunSettings::default();
    let mut episode = Episode::new(
        vehicle.clone(),
        Box::new(m) as Box<dyn Maneuver>,
        50.0,
        settings,
    );
    let first = episode.observation();
    assert_eq!(first.reading.time_s, 0.0);
    assert_eq!(episode.trace().len(), 0);
    episode.step(ActuatorCommand::default(), ControllerTelemetry::default());
    // 50 Hz at 1 ms: 20 plant steps, 20 samples, the next instant at 20 ms.
    assert_eq!(episode.trace().len(), 20);
    let second = episode.observation();
    assert!(
        (second.reading.time_s - 0.020).abs() < 1e-12,
        "{}",
        second.reading.time_s
    );
    assert_eq!(episode.state().0.time_s, second.reading.time_s);
    let mut steps = 1;
    while !episode.done() {
        episode.step(ActuatorCommand::default(), ControllerTelemetry::default());
        steps += 1;
    }
    // 3 s: 3001 samples (0 to 3 s), the last control period holding one.
    assert_eq!(episode.ending(), Some(Ending::Completed));
    assert_eq!(episode.trace().len(), 3001);
    assert_eq!(steps, 151);
    assert!((episode.simulated_s() - 3.0).abs() < 1e-9);
    // Done: stepping again changes nothing.
    let before = episode.trace().clone();
    episode.step(ActuatorCommand::default(), ControllerTelemetry::default());
    assert_eq!(episode.trace(), &before);
}

/// An episode that owns its vehicle and maneuver moves to another thread (as a vector
/// environment's episodes do, stepped in parallel) and runs there as it runs here.
#[test]
fn an_owned_episode_runs_on_another_thread() {
    let vehicle = load_vehicle("seed_car").unwrap();
    let owned = |amplitude_rad| {
        let m: Box<dyn Maneuver> = Box::new(Weave {
            amplitude_rad,
            mu: 1.0,
        });
        Episode::new(vehicle.clone(), m, 100.0, RunSettings::default())
    };
    let run_out = |mut e: Episode<_, Box<dyn Maneuver>>| {
        while !e.done() {
            e.step(ActuatorCommand::default(), ControllerTelemetry::default());
        }
        e.finish().0
    };
    let there = std::thread::spawn({
        let e = owned(1.5);
        move || run_out(e)
    })
    .join()
    .unwrap();
    assert_eq!(there, run_out(owned(1.5)));
    assert_ne!(there, run_out(owned(1.0)));
}

/// Steering from outside: the wheel leaves the driver's angle, turns toward each target at
/// the rate limit and holds it; the driver keeps the pedals (the speed stays held), the
/// sensors read the wheel, and the trace records it.
#[test]
fn steering_from_outside_is_rate_limited_and_leaves_the_pedals_to_the_driver() {
    let vehicle = load_vehicle("seed_car").unwrap();
    let m = Weave {
        amplitude_rad: 0.5,
        mu: 1.0,
    };
    let mut episode = Episode::new(
        &vehicle,
        Box::new(m) as Box<dyn Maneuver>,
        100.0,
        RunSettings::default(),
    );
    // 0.2 s of the driver's weave (at 0.5 sin(0.2 pi) = 0.294 rad by then), then the wheel
    // taken to 0.3 rad at 2 rad/s for 0.5 s, then to -0.1 rad.
    for _ in 0..20 {
        episode.step(ActuatorCommand::default(), ControllerTelemetry::default());
    }
    let from = episode.observation().request.steering_wheel_angle_rad;
    assert!(
        (from - 0.5 * (0.2 * std::f64::consts::PI).sin()).abs() < 0.01,
        "{from}"
    );
    for k in 0..100 {
        let target = if k < 50 { 0.3 } else { -0.1 };
        episode.steer(target, 2.0);
        episode.step(ActuatorCommand::default(), ControllerTelemetry::default());
    }
    let trace = episode.trace();
    let (t, swa, speed) = (
        trace.time(),
        trace.channel("steering_wheel_angle_rad"),
        trace.channel("speed_mps"),
    );
    // Up to 0.2 s the driver's; from then on at most 2 rad/s * 1 ms per step.
    for k in 1..t.len() {
        if t[k] > 0.2 + 1e-9 {
            assert!(
                (swa[k] - swa[k - 1]).abs() <= 2.0e-3 + 1e-12,
                "t = {}",
                t[k]
            );
        }
    }
    let at = |time: f64| swa[t.partition_point(|v| *v < time - 1e-9)];
    // Just before 0.7 s (0.5 s after taking the wheel): 0.3 rad reached (it was 0.006 rad
    // away at 0.2 s).
    assert!((at(0.699) - 0.3).abs() < 1e-12, "{}", at(0.699));
    // The new target from the 0.7 s step on: 0.4 rad away, 0.2 s at 2 rad/s; at 0.8 s 101
    // steps of 2 mrad done.
    assert!((at(0.8) - (0.3 - 0.202)).abs() < 1e-9, "{}", at(0.8));
    assert!((at(1.0) + 0.1).abs() < 1e-12, "{}", at(1.0));
    // The sensors read the wheel (the default production sensors: within their offset and
    // quantisation; the wheel has stood still for longer than their delay).
    let seen = episode.observation().reading.steering_wheel_angle_rad;
    let spec = yawlab_sim::SensorSpec::production();
    let within = spec.steering_offset_rad + spec.steering_resolution_rad;
    assert!((seen + 0.1).abs() <= within, "{seen}");
    // The driver still holds 20 m/s.
    assert!(speed.iter().all(|v| (v - 20.0).abs() < 0.3));
}
