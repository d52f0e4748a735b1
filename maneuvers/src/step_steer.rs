//! ISO 7401 step steer: the lateral transient response to a steering-wheel step.
//!
//! # Description
//! The car drives straight at a held speed; at `step_start_s` the steering wheel is ramped
//! linearly to a fixed angle within `ramp_s` and held there. ISO 7401 asks for a 10-90 %
//! steer rise within 0.15 s; a linear ramp's 10-90 % time is 0.8 of its 0-100 % time, so the
//! default ramp of 0.18 s rises 10-90 % in 0.144 s. The angle is sized for a steady-state
//! lateral acceleration of 4 m/s^2 from the linear single-track model
//! ([`SingleTrack::lateral_acceleration_gain`]) of the vehicle at the test speed, computed
//! when the driver is built; [`StepSteer::run_calibrated`] corrects it once on the plant.
//!
//! # Inputs
//! Open loop: steering-wheel angle `side * delta_H * clamp((t - t_step) / ramp, 0, 1)`;
//! speed held by the driver's PI speed controller ([`Longitudinal::HoldSpeed`]).
//!
//! # Metrics (ISO 7401 definitions)
//! Times are taken from `t50`, when the steering wheel reaches 50 % of its final angle.
//! Steady-state values are the means over the last `steady_window_s` of the run.
//! - response time: from `t50` until the response first reaches 90 % of its steady state
//!   (yaw rate and lateral acceleration);
//! - peak response time: from `t50` to the first peak above the steady state (refined by a
//!   parabola through the three samples around it); none when the response does not
//!   overshoot before the steady-state window (the metric, and the TB factor, are then
//!   left out of the report);
//! - overshoot: (peak - steady) / steady, %;
//! - steady-state yaw-rate gain: yaw rate over steering-wheel angle, 1/s ((deg/s)/deg);
//! - TB factor: yaw-rate peak response time times the magnitude of the steady-state
//!   sideslip angle at the CG, s*deg.
//!
//! Signals are multiplied by the maneuver's side, so a mirrored (right-hand) run reports the
//! same positive numbers. No criterion: ISO 7401 only measures.
//!
//! # Starting state and ending
//! Straight at the test speed from the origin; ends after `step_start_s + hold_s`.
//!
//! # Arguments
//! Test speed 80 km/h. \[verify\] The figures we have disagree between about 80 km/h and
//! 100 km/h (docs/maneuvers.md, "ISO 7401 lateral transient response"); we follow 80 km/h,
//! the speed the pulse steer and sine with dwell also use, and take 100 km/h
//! ([`ALTERNATIVE_SPEED_KMH`]) through `ManeuverOptions::speed_kmh` (or `speed_mps`).

use yawlab_sim::signal::first_crossing;
use yawlab_sim::{
    run, Controller, Driver, Ending, Longitudinal, Maneuver, Metric, OpenLoop, Report, RunResult,
    RunSettings, Start, Trace,
};
use yawlab_vehicle::bicycle::SingleTrack;
use yawlab_vehicle::{Road, Vehicle};

use crate::filters::{first_local_max, mean_between};
use crate::ManeuverOptions;

/// The test speed this module follows, km/h.
pub const DEFAULT_SPEED_KMH: f64 = 80.0;

/// The other test speed the sources give, km/h (\[verify\], see the module documentation).
pub const ALTERNATIVE_SPEED_KMH: f64 = 100.0;

/// ISO 7401 step steer (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct StepSteer {
    /// Entry and held speed, m/s (default: 80 km/h).
    pub speed_mps: f64,
    /// Steady-state lateral acceleration the steering-wheel angle is sized for, m/s^2
    /// (default: 4.0).
    pub target_ay_mps2: f64,
    /// Steering-wheel angle of the step, rad, overriding the sizing from
    /// `target_ay_mps2` (default: `None`). A magnitude: the side gives the sign.
    pub steering_wheel_angle_rad: Option<f64>,
    /// Time the steering ramp starts, s (default: 1.0).
    pub step_start_s: f64,
    /// Duration of the linear ramp 0-100 %, s (default: 0.18, 10-90 % in 0.144 s).
    pub ramp_s: f64,
    /// Time from the start of the ramp to the end of the run, s (default: 4.0).
    pub hold_s: f64,
    /// Window at the end of the run over which steady-state values are averaged, s
    /// (default: 1.0).
    pub steady_window_s: f64,
    /// +1 steers left, -1 right (mirrored).
    side: f64,
    road: Road,
    duration_s: Option<f64>,
}

/// One channel's step response.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChannelResponse {
    /// Steady-state value (sign-adjusted), in the channel's unit.
    pub steady: f64,
    /// From 50 % steer to 90 % of the steady state, s (`None`: never reached).
    pub response_time_s: Option<f64>,
    /// From 50 % steer to the first peak above the steady state, s (`None`: no overshoot).
    pub peak_response_time_s: Option<f64>,
    /// Peak value (the steady state when there is no overshoot).
    pub peak: f64,
    /// (peak - steady) / steady, dimensionless (0 without overshoot).
    pub overshoot: f64,
}

/// What a step-steer run measured (sign-adjusted: a right-hand run reports positive values).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepResponse {
    /// Time the steering wheel reached 50 % of its final angle, s.
    pub steer_50_s: f64,
    /// Steer rise time, 10 % to 90 % of the final angle, s.
    pub steer_rise_10_90_s: f64,
    /// Final steering-wheel angle, rad.
    pub steering_wheel_angle_rad: f64,
    /// Yaw rate, rad/s.
    pub yaw_rate: ChannelResponse,
    /// Lateral acceleration, m/s^2.
    pub lateral_acceleration: ChannelResponse,
    /// Steady-state sideslip angle at the CG, rad.
    pub sideslip_rad: f64,
    /// Mean speed over the steady-state window, m/s.
    pub speed_mps: f64,
}

impl StepResponse {
    /// Steady-state yaw rate over steering-wheel angle, 1/s.
    pub fn yaw_rate_gain_per_s(&self) -> f64 {
        self.yaw_rate.steady / self.steering_wheel_angle_rad
    }

    /// TB factor: yaw-rate peak response time times |steady-state sideslip|, s*deg (NaN
    /// without a yaw-rate peak).
    pub fn tb_factor_s_deg(&self) -> f64 {
        self.yaw_rate
            .peak_response_time_s
            .map_or(f64::NAN, |t| t * self.sideslip_rad.abs().to_degrees())
    }
}

/// The result of [`StepSteer::run_calibrated`]: the run with the corrected angle.
#[derive(Clone, Debug)]
pub struct CalibratedStepSteer {
    /// The corrected run's report (with the calibration figures first).
    pub report: Report,
    /// Steering-wheel angle of the corrected run, rad (magnitude).
    pub steering_wheel_angle_rad: f64,
    /// Steady-state lateral acceleration the model-sized first run reached, m/s^2.
    pub first_run_ay_mps2: f64,
    /// The corrected run.
    pub run: RunResult,
}

impl StepSteer {
    /// The ISO 7401 step steer at the speed of `options` (default 80 km/h), on its road,
    /// mirrored (steering right) if asked.
    pub fn new(options: &ManeuverOptions) -> Self {
        Self {
            speed_mps: options.speed_mps(DEFAULT_SPEED_KMH),
            target_ay_mps2: 4.0,
            steering_wheel_angle_rad: None,
            step_start_s: 1.0,
            ramp_s: 0.18,
            hold_s: 4.0,
            steady_window_s: 1.0,
            side: options.side(),
            road: options.road(),
            duration_s: options.duration_s,
        }
    }

    /// +1 for a left step, -1 for a right (mirrored) one.
    pub fn side(&self) -> f64 {
        self.side
    }

    /// Magnitude of the step's steering-wheel angle in `vehicle`, rad: the override, or the
    /// single-track angle for `target_ay_mps2` in steady state at `speed_mps`.
    pub fn steering_wheel_amplitude_rad(&self, vehicle: &Vehicle) -> f64 {
        self.steering_wheel_angle_rad.unwrap_or_else(|| {
            let model = SingleTrack::from_vehicle(vehicle);
            self.target_ay_mps2 / model.lateral_acceleration_gain(self.speed_mps)
                * model.steering_ratio
        })
    }

    /// The step response measured on a trace (`None` when the trace holds no steer step).
    pub fn response(&self, trace: &Trace) -> Option<StepResponse> {
        let t = trace.time();
        let end = *t.last()?;
        let side = self.side;
        let adjust =
            |name: &str| -> Vec<f64> { trace.channel(name).iter().map(|v| side * v).collect() };
        let steer = adjust("steering_wheel_angle_rad");
        let yaw = adjust("yaw_rate_radps");
        let ay = adjust("ay_mps2");
        let beta = adjust("sideslip_rad");
        let from = end - self.steady_window_s;
        let steer_ss = mean_between(t, &steer, from, end);
        if steer_ss.is_nan() || steer_ss <= 0.0 {
            return None;
        }
        let t50 = first_crossing(t, &steer, 0.5 * steer_ss)?;
        let t10 = first_crossing(t, &steer, 0.1 * steer_ss)?;
        let t90 = first_crossing(t, &steer, 0.9 * steer_ss)?;
        let start = t.partition_point(|v| *v < t50);
        let channel = |x: &[f64]| -> ChannelResponse {
            let steady = mean_between(t, x, from, end);
            let response_time_s =
                first_crossing(&t[start..], &x[start..], 0.9 * steady).map(|at| at - t50);
            match first_local_max(t, x, start, steady) {
                Some((at, peak)) if at < from && steady > 0.0 => ChannelResponse {
                    steady,
                    response_time_s,
                    peak_response_time_s: Some(at - t50),
                    peak,
                    overshoot: (peak - steady) / steady,
                },
                _ => ChannelResponse {
                    steady,
                    response_time_s,
                    peak_response_time_s: None,
                    peak: steady,
                    overshoot: 0.0,
                },
            }
        };
        Some(StepResponse {
            steer_50_s: t50,
            steer_rise_10_90_s: t90 - t10,
            steering_wheel_angle_rad: steer_ss,
            yaw_rate: channel(&yaw),
            lateral_acceleration: channel(&ay),
            sideslip_rad: mean_between(t, &beta, from, end),
            speed_mps: mean_between(t, trace.channel("vx_mps"), from, end),
        })
    }

    /// Run the step twice: once with the model-sized angle, then with that angle scaled by
    /// `target_ay_mps2` over the steady-state lateral acceleration the first run reached
    /// (one secant step on the plant; the residual error is the plant's nonlinearity over
    /// that correction, typically well under 1 %). Both runs use `controller` and
    /// `settings`.
    pub fn run_calibrated(
        &self,
        vehicle: &Vehicle,
        controller: &mut dyn Controller,
        settings: &RunSettings,
    ) -> CalibratedStepSteer {
        let first_angle = self.steering_wheel_amplitude_rad(vehicle);
        let first = run(vehicle, self, controller, settings);
        let first_ay = self
            .response(&first.trace)
            .map_or(f64::NAN, |r| r.lateral_acceleration.steady);
        let angle = if first_ay.is_finite() && first_ay > 0.0 {
            first_angle * self.target_ay_mps2 / first_ay
        } else {
            first_angle
        };
        let corrected = Self {
            steering_wheel_angle_rad: Some(angle),
            ..self.clone()
        };
        let second = run(vehicle, &corrected, controller, settings);
        let mut metrics = vec![
            Metric::info(
                "model-sized steering-wheel angle",
                first_angle.to_degrees(),
                "deg",
            ),
            Metric::info(
                "lateral acceleration of the model-sized run",
                first_ay,
                "m/s^2",
            ),
        ];
        metrics.extend(second.report.metrics.iter().cloned());
        CalibratedStepSteer {
            report: Report { metrics },
            steering_wheel_angle_rad: angle,
            first_run_ay_mps2: first_ay,
            run: second,
        }
    }
}

impl Maneuver for StepSteer {
    fn name(&self) -> &str {
        "step_steer"
    }

    fn description(&self) -> String {
        format!(
            "ISO 7401 step steer, {:.0} km/h, {} step sized for {} m/s^2, ramp {:.2} s, speed held",
            self.speed_mps * 3.6,
            if self.side > 0.0 { "left" } else { "right" },
            self.target_ay_mps2,
            self.ramp_s
        )
    }

    fn road(&self) -> Road {
        self.road.clone()
    }

    fn start(&self) -> Start {
        Start::at_origin(self.speed_mps)
    }

    fn duration_s(&self) -> f64 {
        self.duration_s.unwrap_or(self.step_start_s + self.hold_s)
    }

    fn driver(&self, vehicle: &Vehicle) -> Box<dyn Driver> {
        let angle = self.side * self.steering_wheel_amplitude_rad(vehicle);
        let (t0, ramp) = (self.step_start_s, self.ramp_s.max(1e-9));
        Box::new(OpenLoop::new(
            vehicle,
            move |t| angle * ((t - t0) / ramp).clamp(0.0, 1.0),
            Longitudinal::HoldSpeed(self.speed_mps),
        ))
    }

    fn evaluate(&self, vehicle: &Vehicle, trace: &Trace, ending: Ending) -> Report {
        let Some(r) = self.response(trace) else {
            return Report {
                metrics: vec![Metric::check(
                    "steer step found",
                    0.0,
                    "",
                    "the trace holds a steering step",
                    false,
                )],
            };
        };
        let model = SingleTrack::from_vehicle(vehicle);
        let model_gain = model.yaw_rate_gain(r.speed_mps) / model.steering_ratio;
        let opt = |v: Option<f64>| v.unwrap_or(f64::NAN);
        let mut metrics = vec![
            Metric::info("speed", r.speed_mps * 3.6, "km/h"),
            Metric::info(
                "steering-wheel angle",
                r.steering_wheel_angle_rad.to_degrees(),
                "deg",
            ),
            Metric::check(
                "steer rise time (10-90 %)",
                r.steer_rise_10_90_s,
                "s",
                "<= 0.15 s",
                r.steer_rise_10_90_s <= 0.15 + 1e-9,
            ),
            Metric::info(
                "steady-state lateral acceleration",
                r.lateral_acceleration.steady,
                "m/s^2",
            ),
            Metric::info(
                "yaw-rate response time",
                opt(r.yaw_rate.response_time_s),
                "s",
            ),
            Metric::info(
                "yaw-rate peak response time",
                opt(r.yaw_rate.peak_response_time_s),
                "s",
            ),
            Metric::info("yaw-rate overshoot", 100.0 * r.yaw_rate.overshoot, "%"),
            Metric::info(
                "lateral acceleration response time",
                opt(r.lateral_acceleration.response_time_s),
                "s",
            ),
            Metric::info(
                "lateral acceleration peak response time",
                opt(r.lateral_acceleration.peak_response_time_s),
                "s",
            ),
            Metric::info(
                "lateral acceleration overshoot",
                100.0 * r.lateral_acceleration.overshoot,
                "%",
            ),
            Metric::info("steady-state yaw-rate gain", r.yaw_rate_gain_per_s(), "1/s"),
            Metric::info("single-track yaw-rate gain", model_gain, "1/s"),
            Metric::info("steady-state sideslip", r.sideslip_rad.to_degrees(), "deg"),
            Metric::info("TB factor", r.tb_factor_s_deg(), "s*deg"),
        ];
        if ending != Ending::Completed {
            metrics.push(Metric::incomplete("the run lasts its full duration"));
        }
        // A response that does not overshoot has no peak time and no TB factor: left out
        // (no NaN in a report).
        metrics.retain(|m| m.value.is_finite());
        Report { metrics }
    }
}
