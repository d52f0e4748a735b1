//! The runner: steps plant, driver and controller deterministically and records the trace.

use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};
use yawlab_vehicle::bicycle::SingleTrack;
use yawlab_vehicle::{Road, Vehicle, VehicleInput, DEFAULT_STEP_S};

use crate::controller::{ActuatorCommand, Controller, ControllerTelemetry};
use crate::maneuver::{Ending, Maneuver, Metric, Report, SampleContext};
use crate::sensors::{SensorModel, Truth};
use crate::trace::{SampleExtras, Trace};

/// How to run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSettings {
    /// Plant step, s (default 1 ms).
    pub dt_s: f64,
    /// Record every n-th plant step (default 1: every step).
    pub record_every: usize,
    /// A run ends as spun when |sideslip| exceeds this, rad (default 1.0, ~57 deg).
    pub spin_sideslip_rad: f64,
    /// Run on this road instead of the maneuver's.
    pub road: Option<Road>,
    /// Run for this long instead of the maneuver's duration, s.
    pub duration_s: Option<f64>,
    /// What the controller's sensors report (default: production sensors, seed 0).
    pub sensors: SensorModel,
}

impl Default for RunSettings {
    fn default() -> Self {
        Self {
            dt_s: DEFAULT_STEP_S,
            record_every: 1,
            spin_sideslip_rad: 1.0,
            road: None,
            duration_s: None,
            sensors: SensorModel::default(),
        }
    }
}

/// How long the controller took.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ControllerTiming {
    /// Number of calls.
    pub calls: u64,
    /// Mean time per call, s.
    pub mean_s: f64,
    /// Longest call, s.
    pub max_s: f64,
}

/// Everything a run produces.
#[derive(Clone, Debug)]
pub struct RunResult {
    /// The recorded channels.
    pub trace: Trace,
    /// The maneuver's metrics and verdict.
    pub report: Report,
    /// Why the run ended.
    pub ending: Ending,
    /// Simulated time, s.
    pub simulated_s: f64,
    /// Wall-clock time of the run, s.
    pub wall_s: f64,
    /// Controller timing.
    pub controller: ControllerTiming,
    /// The controller's own figures over the run ([`Controller::statistics`]), followed, when
    /// it has any, by what its trace channels show ([`Trace::controller_figures`]).
    pub controller_statistics: Vec<Metric>,
}

impl RunResult {
    /// Simulated time over wall-clock time.
    pub fn realtime_factor(&self) -> f64 {
        if self.wall_s > 0.0 {
            self.simulated_s / self.wall_s
        } else {
            f64::INFINITY
        }
    }
}

/// Run a maneuver with a controller. Deterministic: the same vehicle, maneuver, controller
/// and settings give bit-identical traces (timing is measured but never fed back).
pub fn run(
    vehicle: &Vehicle,
    maneuver: &dyn Maneuver,
    controller: &mut dyn Controller,
    settings: &RunSettings,
) -> RunResult {
    let road = settings.road.clone().unwrap_or_else(|| maneuver.road());
    let duration = settings.duration_s.unwrap_or_else(|| maneuver.duration_s());
    let dt = settings.dt_s;
    let start = maneuver.start();
    let course = maneuver.course();
    let single_track = SingleTrack::from_vehicle(vehicle);
    let mut driver = maneuver.driver(vehicle);
    driver.reset();
    controller.reset();
    let control_every = ((1.0 / (controller.rate_hz() * dt)).round() as u64).max(1);
    let steps = (duration / dt).round() as u64;

    let mut state = vehicle.initial_state(start.speed_mps, start.x_m, start.y_m, start.yaw_rad);
    let mut sensors = settings.sensors.start();
    let mut path_hint = 0;
    let mut telemetry = ControllerTelemetry::default();
    let mut input = VehicleInput::default();
    let mut command = ActuatorCommand::default();
    let mut outputs = vehicle.outputs(&state, &input, &road);
    let mut trace =
        Trace::with_capacity((steps / settings.record_every.max(1) as u64) as usize + 1);
    let mut timing = ControllerTiming::default();
    let mut controller_time = Duration::ZERO;
    let mut ending = Ending::Completed;
    let wall = Instant::now();
    for k in 0..=steps {
        let request = driver.update(&state, &outputs);
        if k % control_every == 0 {
            let reading = sensors.measure(&Truth {
                time_s: state.time_s,
                vx_mps: state.vx_mps,
                yaw_rate_radps: state.yaw_rate_radps,
                ax_mps2: outputs.ax_mps2,
                ay_mps2: outputs.ay_mps2,
                steering_wheel_angle_rad: request.steering_wheel_angle_rad,
                wheel_speed_radps: state.wheel_speed_radps,
                sideslip_rad: state.sideslip_rad(),
            });
            let t0 = Instant::now();
            command = controller.update(&reading, &request);
            let took = t0.elapsed();
            telemetry = controller.telemetry();
            controller_time += took;
            timing.calls += 1;
            timing.max_s = timing.max_s.max(took.as_secs_f64());
        }
        input = VehicleInput {
            steering_wheel_angle_rad: request.steering_wheel_angle_rad,
            steer_addition_rad: command.steer_addition_rad,
            drive_torque_nm: std::array::from_fn(|i| {
                request.drive_torque_nm[i] + command.drive_torque_delta_nm[i]
            }),
            brake_torque_nm: std::array::from_fn(|i| {
                (request.brake_torque_nm[i] + command.brake_torque_delta_nm[i]).max(0.0)
            }),
        };
        // The signals at this sample's state, and (but after the last sample) the step to
        // the next one, in one call: the step's first stage evaluates this state anyway.
        let here = state;
        outputs = if k < steps {
            vehicle.step_with_outputs(&mut state, &input, &road, dt)
        } else {
            vehicle.outputs(&state, &input, &road)
        };
        // The distance from the course's path, for the trace and the end check.
        let sample = SampleContext {
            path_lateral_m: course.path.as_ref().map(|p| {
                let q = p.project_near(here.x_m, here.y_m, path_hint);
                path_hint = q.segment;
                q.lateral_m
            }),
        };
        if k % settings.record_every.max(1) as u64 == 0 {
            let mu = road.mu_at(here.x_m, here.y_m);
            let extras = SampleExtras {
                yaw_rate_reference_radps: if here.vx_mps > 1.0 {
                    single_track.yaw_rate_reference_radps(
                        here.vx_mps,
                        outputs.road_wheel_angle_rad,
                        mu,
                    )
                } else {
                    0.0
                },
                lateral_error_m: sample.path_lateral_m.unwrap_or(0.0),
                telemetry,
            };
            trace.push(&outputs, &input, &command, &extras);
        }
        if here.sideslip_rad().abs() > settings.spin_sideslip_rad && here.speed_mps() > 1.0 {
            ending = Ending::Spun;
            state = here;
            break;
        }
        if let Some(e) = maneuver.check_end(&outputs, &sample) {
            ending = e;
            state = here;
            break;
        }
    }
    let wall_s = wall.elapsed().as_secs_f64();
    if timing.calls > 0 {
        timing.mean_s = controller_time.as_secs_f64() / timing.calls as f64;
    }
    let report = maneuver.evaluate(vehicle, &trace, ending);
    let mut controller_statistics = controller.statistics();
    if !controller_statistics.is_empty() {
        controller_statistics.extend(trace.controller_figures());
    }
    RunResult {
        simulated_s: state.time_s,
        trace,
        report,
        ending,
        wall_s,
        controller: timing,
        controller_statistics,
    }
}
