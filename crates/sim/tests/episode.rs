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
