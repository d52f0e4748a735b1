//! A run in progress: the closed loop advanced one control period at a time, with the
//! controller's command given from outside (by [`crate::run`] from a [`crate::Controller`],
//! or by an environment from a learning agent).
//!
//! Each plant step: the driver updates its request; at a control instant the sensors measure
//! and the loop waits for a command ([`Episode::observation`], then [`Episode::step`]); the
//! driver's request and the held command make the vehicle's input; the plant steps (returning
//! the signals at the state it started from); that sample is recorded; the run ends when the
//! car spins, when the maneuver says so ([`crate::Maneuver::check_end`]), or after the
//! maneuver's duration. Deterministic: the same vehicle, maneuver, settings and commands give
//! bit-identical traces.

use std::borrow::Borrow;
use std::sync::Arc;

use yawlab_vehicle::bicycle::SingleTrack;
use yawlab_vehicle::{Road, Vehicle, VehicleInput, VehicleOutputs, VehicleState, GRAVITY_MPS2};

use crate::controller::{ActuatorCommand, ControllerTelemetry, DriverRequest, Sensors};
use crate::driver::Driver;
use crate::maneuver::{Course, Ending, Maneuver, Report, SampleContext};
use crate::pacing::{Pacer, PacingReport};
use crate::runner::RunSettings;
use crate::sensors::{SensorSet, Truth};
use crate::trace::{SampleExtras, Trace};

/// What a controller gets at a control instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observation {
    /// What the sensors measured.
    pub reading: Sensors,
    /// What the driver asks for at this instant.
    pub request: DriverRequest,
}

/// What an [`Episode`] runs: a maneuver borrowed (`&dyn Maneuver`, as [`crate::run`] has
/// it, or `&` a concrete one) or owned (`Box<dyn Maneuver>`, `Arc<dyn Maneuver>`, as an
/// environment keeps it).
pub trait ManeuverRef {
    /// The maneuver.
    fn maneuver(&self) -> &dyn Maneuver;
}

impl<'m> ManeuverRef for &'m (dyn Maneuver + 'm) {
    fn maneuver(&self) -> &dyn Maneuver {
        *self
    }
}

impl<T: Maneuver> ManeuverRef for &T {
    fn maneuver(&self) -> &dyn Maneuver {
        *self
    }
}

impl ManeuverRef for Box<dyn Maneuver> {
    fn maneuver(&self) -> &dyn Maneuver {
        self.as_ref()
    }
}

impl ManeuverRef for Arc<dyn Maneuver> {
    fn maneuver(&self) -> &dyn Maneuver {
        self.as_ref()
    }
}

/// A run in progress (see the module doc), of the vehicle `V` (`&Vehicle`, `Vehicle` or
/// `Arc<Vehicle>`) on the maneuver `M` ([`ManeuverRef`]).
pub struct Episode<V: Borrow<Vehicle>, M: ManeuverRef> {
    vehicle: V,
    maneuver: M,
    settings: RunSettings,
    road: Road,
    course: Course,
    single_track: SingleTrack,
    driver: Box<dyn Driver>,
    sensors: SensorSet,
    /// Plant steps per control period.
    control_every: u64,
    /// Plant steps of the whole run (samples: one more).
    steps: u64,
    /// The current plant step.
    k: u64,
    state: VehicleState,
    /// The signals at `state` (or at the previous state before the first step).
    outputs: VehicleOutputs,
    /// The driver's request for step `k`.
    request: DriverRequest,
    /// The reading at the last control instant.
    reading: Sensors,
    command: ActuatorCommand,
    telemetry: ControllerTelemetry,
    path_hint: usize,
    trace: Trace,
    ending: Option<Ending>,
    /// The steering from outside, once [`Episode::steer`] took it from the driver.
    outside_steering: Option<OutsideSteering>,
    /// With [`RunSettings::pace`]: the wall clock the plant steps are released against.
    pacer: Option<Pacer>,
}

/// Steering given from outside the loop ([`Episode::steer`]): a steering robot turning the
/// wheel toward a target angle at a bounded rate.
#[derive(Clone, Copy, Debug, PartialEq)]
struct OutsideSteering {
    /// The angle asked for, rad.
    target_rad: f64,
    /// Largest steering-wheel rate, rad/s.
    rate_limit_radps: f64,
    /// The angle applied at the step before the current one, rad.
    previous_rad: f64,
    /// The angle applied at the current step, rad.
    angle_rad: f64,
}

impl OutsideSteering {
    /// The current step's angle for steps of `dt_s` (s): one rate-limited move from the
    /// previous step's angle toward the target.
    fn current(&mut self, dt_s: f64) -> f64 {
        let most = self.rate_limit_radps * dt_s;
        self.angle_rad =
            self.previous_rad + (self.target_rad - self.previous_rad).clamp(-most, most);
        self.angle_rad
    }

    /// Move on to the next step and return its angle.
    fn advance(&mut self, dt_s: f64) -> f64 {
        self.previous_rad = self.angle_rad;
        self.current(dt_s)
    }
}

impl<V: Borrow<Vehicle>, M: ManeuverRef> Episode<V, M> {
    /// Start `maneuver` with `vehicle`, a controller running at `control_rate_hz` (Hz; its
    /// commands come through [`Episode::step`]), and `settings`. The episode stands at its
    /// first control instant: [`Episode::observation`] is what the controller sees there.
    pub fn new(vehicle: V, maneuver: M, control_rate_hz: f64, settings: RunSettings) -> Self {
        let (course, road, duration, start, driver, single_track) = {
            let (v, m) = (vehicle.borrow(), maneuver.maneuver());
            (
                m.course(),
                settings.road.clone().unwrap_or_else(|| m.road()),
                settings.duration_s.unwrap_or_else(|| m.duration_s()),
                m.start(),
                m.driver(v),
                SingleTrack::from_vehicle(v),
            )
        };
        let dt = settings.dt_s;
        let settings_pace = settings.pace;
        let mut driver = driver;
        driver.reset();
        let control_every = ((1.0 / (control_rate_hz * dt)).round() as u64).max(1);
        let steps = (duration / dt).round() as u64;
        let v = vehicle.borrow();
        let state = v.initial_state(start.speed_mps, start.x_m, start.y_m, start.yaw_rad);
        let outputs = v.outputs(&state, &VehicleInput::default(), &road);
        let trace =
            Trace::with_capacity((steps / settings.record_every.max(1) as u64) as usize + 1);
        let mut episode = Self {
            sensors: settings
                .sensors
                .start(crate::reference_speed::WheelGeometry::of(vehicle.borrow())),
            vehicle,
            maneuver,
            settings,
            course,
            single_track,
            driver,
            control_every,
            steps,
            k: 0,
            state,
            outputs,
            request: DriverRequest::default(),
            reading: Sensors::default(),
            command: ActuatorCommand::default(),
            telemetry: ControllerTelemetry::default(),
            path_hint: 0,
            trace,
            ending: None,
            outside_steering: None,
            pacer: settings_pace.map(|speed| Pacer::new(dt, speed)),
            road,
        };
        episode.advance_to_control_instant();
        episode
    }

    /// How a paced run kept to the wall clock so far (`None` unless [`RunSettings::pace`]).
    pub fn pacing(&self) -> Option<PacingReport> {
        self.pacer.as_ref().map(Pacer::report)
    }

    /// What the controller sees at the current control instant (the last one when the
    /// episode is done).
    pub fn observation(&self) -> Observation {
        Observation {
            reading: self.reading,
            request: self.request,
        }
    }

    /// Apply `command` (and record `telemetry`, what the controller reports of it) for one
    /// control period, or until the run ends; the episode then stands at the next control
    /// instant. Does nothing once the episode is done.
    pub fn step(&mut self, command: ActuatorCommand, telemetry: ControllerTelemetry) {
        if self.ending.is_some() {
            return;
        }
        self.command = command;
        self.telemetry = telemetry;
        loop {
            self.plant_step();
            if self.ending.is_some() {
                return;
            }
            if self.driver_update() {
                return;
            }
        }
    }

    /// Take the steering wheel from the driver (who keeps the pedals) for the rest of the
    /// run: from the current step on, the wheel turns toward `steering_wheel_angle_rad`
    /// (rad) at most at `rate_limit_radps` (rad/s, > 0), as a steering robot does, starting
    /// from the angle the driver had. Call again at any control instant for a new target; the
    /// sensors read the wheel's angle. For an agent that drives the maneuver itself.
    pub fn steer(&mut self, steering_wheel_angle_rad: f64, rate_limit_radps: f64) {
        let from = self.request.steering_wheel_angle_rad;
        let s = self.outside_steering.get_or_insert(OutsideSteering {
            target_rad: from,
            rate_limit_radps,
            previous_rad: from,
            angle_rad: from,
        });
        s.target_rad = steering_wheel_angle_rad;
        s.rate_limit_radps = rate_limit_radps;
        // The current step's angle again, toward the new target (not a second move).
        self.request.steering_wheel_angle_rad = s.current(self.settings.dt_s);
    }

    /// How the run ended, once it has.
    pub fn ending(&self) -> Option<Ending> {
        self.ending
    }

    /// True once the run has ended.
    pub fn done(&self) -> bool {
        self.ending.is_some()
    }

    /// The vehicle's state now (at the current control instant), and the signals there.
    pub fn state(&self) -> (&VehicleState, &VehicleOutputs) {
        (&self.state, &self.outputs)
    }

    /// What is laid out on the ground.
    pub fn course(&self) -> &Course {
        &self.course
    }

    /// The trace so far.
    pub fn trace(&self) -> &Trace {
        &self.trace
    }

    /// The run's longest duration (the maneuver's, or the settings'), s.
    pub fn duration_s(&self) -> f64 {
        self.steps as f64 * self.settings.dt_s
    }

    /// Simulated time so far, s.
    pub fn simulated_s(&self) -> f64 {
        self.state.time_s
    }

    /// The maneuver's metrics and verdict on the trace so far, with how the run ended
    /// ([`Ending::Completed`] while it runs on).
    pub fn report(&self) -> Report {
        let ending = self.ending.unwrap_or(Ending::Completed);
        self.maneuver
            .maneuver()
            .evaluate(self.vehicle.borrow(), &self.trace, ending)
    }

    /// The trace, how the run ended ([`Ending::Completed`] while it runs on), and the
    /// simulated time, s.
    pub fn finish(self) -> (Trace, Ending, f64) {
        let t = self.state.time_s;
        let mut trace = self.trace;
        trace.flush();
        (trace, self.ending.unwrap_or(Ending::Completed), t)
    }

    /// The driver's request for the current step; at a control instant also the sensors'
    /// reading. Returns whether this step is a control instant (the episode then waits for
    /// a command).
    fn driver_update(&mut self) -> bool {
        self.request = self.driver.update(&self.state, &self.outputs);
        if let Some(s) = self.outside_steering.as_mut() {
            self.request.steering_wheel_angle_rad = s.advance(self.settings.dt_s);
        }
        let instant = self.k.is_multiple_of(self.control_every);
        if !instant && !self.sensors.delayed() {
            return false;
        }
        let (state, outputs) = (&self.state, &self.outputs);
        let (sin_grade, _) = self.road.grade_rad.sin_cos();
        let (sin_yaw, cos_yaw) = state.yaw_rad.sin_cos();
        let truth = Truth {
            time_s: state.time_s,
            vx_mps: state.vx_mps,
            yaw_rate_radps: state.yaw_rate_radps,
            ax_mps2: outputs.ax_mps2,
            ay_mps2: outputs.ay_mps2,
            steering_wheel_angle_rad: self.request.steering_wheel_angle_rad,
            wheel_speed_radps: state.wheel_speed_radps,
            sideslip_rad: state.sideslip_rad(),
            roll_rad: state.roll_rad,
            pitch_rad: state.pitch_rad,
            // The plant's grade force along world x, in the body's axes.
            gravity_xy_mps2: (
                -GRAVITY_MPS2 * sin_grade * cos_yaw,
                GRAVITY_MPS2 * sin_grade * sin_yaw,
            ),
            // What the plant is asked for this step: the driver's request with the held
            // command.
            drive_torque_nm: std::array::from_fn(|i| {
                self.request.drive_torque_nm[i] + self.command.drive_torque_delta_nm[i]
            }),
            brake_torque_nm: std::array::from_fn(|i| {
                (self.request.brake_torque_nm[i] + self.command.brake_torque_delta_nm[i]).max(0.0)
            }),
        };
        if !instant {
            self.sensors.record(&truth);
            return false;
        }
        self.reading = self.sensors.measure(&truth);
        true
    }

    /// The first step's driver request and reading (step 0 is a control instant).
    fn advance_to_control_instant(&mut self) {
        let at_instant = self.driver_update();
        debug_assert!(at_instant, "step 0 is a control instant");
    }

    /// One plant step with the driver's request and the held command, recorded; ends the
    /// run on a spin, on the maneuver's end check, or after the last sample.
    /// One plant step, released at its wall-clock instant when the run is paced.
    fn plant_step(&mut self) {
        let k = self.k;
        if let Some(p) = self.pacer.as_mut() {
            p.release(k);
        }
        self.plant_step_unpaced();
        if let Some(p) = self.pacer.as_mut() {
            p.ended(k);
        }
    }

    fn plant_step_unpaced(&mut self) {
        let (request, command) = (&self.request, &self.command);
        let input = VehicleInput {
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
        let here = self.state;
        let (vehicle, road) = (self.vehicle.borrow(), &self.road);
        self.outputs = if self.k < self.steps {
            vehicle.step_with_outputs(&mut self.state, &input, road, self.settings.dt_s)
        } else {
            vehicle.outputs(&self.state, &input, road)
        };
        // The distance from the course's path, for the trace and the end check.
        let sample = SampleContext {
            path_lateral_m: self.course.path.as_ref().map(|p| {
                let q = p.project_near(here.x_m, here.y_m, self.path_hint);
                self.path_hint = q.segment;
                q.lateral_m
            }),
        };
        if self
            .k
            .is_multiple_of(self.settings.record_every.max(1) as u64)
        {
            let mu = road.mu_at(here.x_m, here.y_m);
            let extras = SampleExtras {
                yaw_rate_reference_radps: if here.vx_mps > 1.0 {
                    self.single_track.yaw_rate_reference_radps(
                        here.vx_mps,
                        self.outputs.road_wheel_angle_rad,
                        mu,
                    )
                } else {
                    0.0
                },
                lateral_error_m: sample.path_lateral_m.unwrap_or(0.0),
                telemetry: self.telemetry,
            };
            self.trace
                .push(&self.outputs, &input, &self.command, &extras);
        }
        if here.sideslip_rad().abs() > self.settings.spin_sideslip_rad && here.speed_mps() > 1.0 {
            self.ending = Some(Ending::Spun);
            self.state = here;
            return;
        }
        if let Some(e) = self.maneuver.maneuver().check_end(&self.outputs, &sample) {
            self.ending = Some(e);
            self.state = here;
            return;
        }
        if self.k == self.steps {
            self.ending = Some(Ending::Completed);
            return;
        }
        self.k += 1;
    }
}
