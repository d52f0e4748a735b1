//! FMVSS 126 / UN R140 sine with dwell: the ESC certification test, with its slowly
//! increasing steer calibration, amplitude series and stability and responsiveness criteria.
//!
//! # Description
//! - Calibration ([`SlowlyIncreasingSteer`]): at a held 80 km/h the steering-wheel angle is
//!   ramped at 13.5 deg/s until the lateral acceleration reaches about 0.5 g. `A` is the
//!   steering-wheel angle at 0.3 g, read from a least-squares line of the filtered
//!   steering-wheel angle against the filtered lateral acceleration over the samples
//!   between 0.2 g and 0.4 g (before the peak of a_y). The standard only says "linear
//!   regression"; the band around 0.3 g is our choice and a parameter
//!   (`SlowlyIncreasingSteer::band_mps2`). Run once to each side; `A` is the mean of the two
//!   magnitudes (the standard averages repeated runs, which are identical in simulation).
//! - Test run ([`SineWithDwell`]): from 80 km/h the throttle is released when the steering
//!   first reaches 5 deg (BOS); the steering wheel follows one 0.7 Hz sine of amplitude
//!   `delta`, dwelling 500 ms at its second peak: `delta sin(2 pi f t')` for
//!   `0 <= t' <= 3/(4f)`, `-delta` for the dwell, then `delta sin(2 pi f (t' - dwell))` until
//!   `t' = 1/f + dwell`, then 0.
//! - Series ([`SineWithDwell::run_series`]): amplitudes from 1.5 A in 0.5 A steps up to
//!   `max(6.5 A, 270 deg)`, with 300 deg instead when 6.5 A exceeds 300 deg; each to both
//!   sides.
//!
//! # Criteria (per run)
//! - lateral stability: the yaw rate 1.00 s after COS is at most 35 % of the first yaw-rate
//!   peak after the steering reversal, and 1.75 s after COS at most 20 %;
//! - responsiveness (amplitudes >= 5 A): the lateral displacement of the CG 1.07 s after BOS
//!   is at least 1.83 m (GVWR <= 3500 kg) or 1.52 m (heavier).
//!
//! A run that spun or ended before a criterion's instant has no value there: that metric is
//! left out of its report (no NaN), and its failed "run completed" check fails the run.
//!
//! BOS: the filtered steering-wheel angle first reaches 5 deg (in the first steer
//! direction). COS: it returns to zero after the dwell (first zero crossing after its most
//! negative value). The steering reversal is its first zero crossing after BOS; the first
//! yaw-rate peak is the first local peak of the yaw rate in the reversed direction after it
//! (refined by a parabola through the three samples around it).
//!
//! # Data processing
//! Steering-wheel angle filtered at 10 Hz, yaw rate and lateral acceleration at 6 Hz, each
//! with the "12-pole phaseless Butterworth" of the standard, which we read as a 6-pole
//! Butterworth low-pass run forward and backward
//! ([`Butterworth::filtfilt`](crate::filters::Butterworth::filtfilt)): 12 poles in
//! effect, zero phase, -6 dB at the cut-off. The filtered channels are zeroed by their mean
//! over the 0.5 s before the steering starts. The lateral displacement is the double
//! integral (trapezoid rule) of the filtered, zeroed body-frame lateral acceleration from
//! BOS, as the standard defines it; the world-frame displacement of the CG is reported
//! beside it.
//!
//! # Starting state and ending
//! Straight at 80 km/h from the origin; the run ends 2.25 s after COS (the last criterion is
//! at 1.75 s; the rest keeps the backward filter pass clear of the end).
//!
//! # Arguments
//! A single run (the `Maneuver`) uses one amplitude: `amplitude_factor` (6.5) times `A`,
//! with `A` from the calibration when it is given (`a_rad`) and otherwise estimated from the
//! single-track model as the steady-state steering-wheel angle for 0.3 g at the test speed
//! ([`SingleTrack::lateral_acceleration_gain`]); the estimate is lower than the plant's
//! calibrated `A` by the plant's extra understeer. The vehicle parameters carry no GVWR:
//! `gvwr_kg` defaults to the vehicle's mass.

use std::f64::consts::PI;

use yawlab_sim::signal::{first_crossing, interpolate, peak_abs};
use yawlab_sim::{
    run, Controller, Driver, Ending, Longitudinal, Maneuver, Metric, OpenLoop, Report, RunSettings,
    SampleContext, Start, Trace,
};
use yawlab_vehicle::bicycle::SingleTrack;
use yawlab_vehicle::{Road, Vehicle, VehicleOutputs, GRAVITY_MPS2};

use crate::filters::{
    cumulative_trapezoid, first_local_max, linear_fit, sample_rate_hz, zero_phase_low_pass,
};
use crate::ManeuverOptions;

/// The test speed, km/h.
pub const DEFAULT_SPEED_KMH: f64 = 80.0;

/// Yaw-rate ratio limit 1.00 s after COS.
pub const RATIO_LIMIT_1_00: f64 = 0.35;

/// Yaw-rate ratio limit 1.75 s after COS.
pub const RATIO_LIMIT_1_75: f64 = 0.20;

/// GVWR up to which the 1.83 m responsiveness limit applies, kg.
pub const GVWR_LIMIT_KG: f64 = 3500.0;

/// How the signals are filtered and zeroed (shared by the calibration and the test runs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Processing {
    /// Poles of the Butterworth run in each direction (default: 6, 12 in effect).
    pub filter_order: usize,
    /// Cut-off of the steering-wheel angle filter, Hz (default: 10).
    pub steering_cutoff_hz: f64,
    /// Cut-off of the yaw rate and lateral acceleration filters, Hz (default: 6).
    pub motion_cutoff_hz: f64,
    /// Window before the steering starts over which offsets are averaged, s (default: 0.5;
    /// counted in samples: the `round(window * rate)` samples before the first one past
    /// 0.1 deg).
    pub zero_window_s: f64,
}

impl Default for Processing {
    fn default() -> Self {
        Self {
            filter_order: 6,
            steering_cutoff_hz: 10.0,
            motion_cutoff_hz: 6.0,
            zero_window_s: 0.5,
        }
    }
}

/// The filtered, zeroed channels of a run, multiplied by the first steer direction.
#[derive(Clone, Debug, PartialEq)]
pub struct Processed {
    /// Sample times, s.
    pub time_s: Vec<f64>,
    /// +1 when the steering first went left, -1 right.
    pub direction: f64,
    /// Time the steering starts (first sample with |angle| > 0.1 deg), s.
    pub steer_start_s: f64,
    /// Steering-wheel angle, rad.
    pub steering_wheel_angle_rad: Vec<f64>,
    /// Yaw rate, rad/s.
    pub yaw_rate_radps: Vec<f64>,
    /// Lateral acceleration, m/s^2.
    pub ay_mps2: Vec<f64>,
}

impl Processing {
    /// Filter and zero a trace's steering-wheel angle, yaw rate and lateral acceleration, and
    /// multiply them by the first steer direction (`None` when the steering never moves).
    pub fn process(&self, trace: &Trace) -> Option<Processed> {
        let t = trace.time();
        let steer = trace.channel("steering_wheel_angle_rad");
        let start = steer.iter().position(|v| v.abs() > 0.1_f64.to_radians())?;
        let direction = steer[start].signum();
        let steer_start_s = t[start];
        // The window is counted in samples (no rounding at its edges).
        let window =
            sample_rate_hz(t).map_or(0, |rate| (self.zero_window_s * rate).round() as usize);
        let from = start.saturating_sub(window);
        let zeroed = |x: Vec<f64>| -> Vec<f64> {
            let offset = if start > from {
                x[from..start].iter().sum::<f64>() / (start - from) as f64
            } else {
                0.0
            };
            x.iter().map(|v| direction * (v - offset)).collect()
        };
        let order = self.filter_order;
        let filtered = |name: &str, cutoff: f64| {
            zeroed(zero_phase_low_pass(t, trace.channel(name), order, cutoff))
        };
        Some(Processed {
            time_s: t.to_vec(),
            direction,
            steer_start_s,
            steering_wheel_angle_rad: filtered("steering_wheel_angle_rad", self.steering_cutoff_hz),
            yaw_rate_radps: filtered("yaw_rate_radps", self.motion_cutoff_hz),
            ay_mps2: filtered("ay_mps2", self.motion_cutoff_hz),
        })
    }
}

/// First time at or after index `from` at which `x` falls to `level` or below, interpolated.
fn crossing_down(t: &[f64], x: &[f64], from: usize, level: f64) -> Option<(usize, f64)> {
    (from.max(1)..x.len()).find_map(|i| {
        (x[i] <= level && x[i - 1] > level).then(|| {
            let f = (level - x[i - 1]) / (x[i] - x[i - 1]);
            (i, t[i - 1] + f * (t[i] - t[i - 1]))
        })
    })
}

/// First time at or after index `from` at which `x` rises to `level` or above, interpolated.
fn crossing_up(t: &[f64], x: &[f64], from: usize, level: f64) -> Option<(usize, f64)> {
    (from.max(1)..x.len()).find_map(|i| {
        (x[i] >= level && x[i - 1] < level).then(|| {
            let f = (level - x[i - 1]) / (x[i] - x[i - 1]);
            (i, t[i - 1] + f * (t[i] - t[i - 1]))
        })
    })
}

/// The slowly increasing steer calibration of FMVSS 126 (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct SlowlyIncreasingSteer {
    /// Held speed, m/s (default: 80 km/h).
    pub speed_mps: f64,
    /// Steering-wheel rate, rad/s (default: 13.5 deg/s).
    pub rate_radps: f64,
    /// Time the ramp starts, s (default: 1.0).
    pub ramp_start_s: f64,
    /// |a_y| at which the run ends, m/s^2 (default: 0.5 g).
    pub end_ay_mps2: f64,
    /// Largest steering-wheel angle of the ramp, rad (default: 270 deg; sets the longest
    /// duration).
    pub max_angle_rad: f64,
    /// Lateral acceleration at which `A` is read, m/s^2 (default: 0.3 g).
    pub reference_ay_mps2: f64,
    /// Lateral-acceleration band of the regression, m/s^2 (default: 0.2 g to 0.4 g).
    pub band_mps2: (f64, f64),
    /// Filtering and zeroing.
    pub processing: Processing,
    side: f64,
    road: Road,
}

impl SlowlyIncreasingSteer {
    /// The calibration at the speed of `options` (default 80 km/h), to the left (right
    /// when mirrored).
    pub fn new(options: &ManeuverOptions) -> Self {
        Self {
            speed_mps: options.speed_mps(DEFAULT_SPEED_KMH),
            rate_radps: 13.5_f64.to_radians(),
            ramp_start_s: 1.0,
            end_ay_mps2: 0.5 * GRAVITY_MPS2,
            max_angle_rad: 270.0_f64.to_radians(),
            reference_ay_mps2: 0.3 * GRAVITY_MPS2,
            band_mps2: (0.2 * GRAVITY_MPS2, 0.4 * GRAVITY_MPS2),
            processing: Processing::default(),
            side: options.side(),
            road: options.road(),
        }
    }

    /// The same calibration to the other side, on the mirrored road.
    pub fn mirrored(&self) -> Self {
        Self {
            side: -self.side,
            road: self.road.mirrored(),
            ..self.clone()
        }
    }

    /// +1 steers left, -1 right.
    pub fn side(&self) -> f64 {
        self.side
    }

    /// The magnitude of the steering-wheel angle at `reference_ay_mps2` on a calibration
    /// trace, rad, with the peak |a_y| reached, m/s^2 (`None` for `A` when the band was not
    /// covered by at least two samples).
    pub fn angle_at_reference(&self, trace: &Trace) -> (Option<f64>, f64) {
        let Some(p) = self.processing.process(trace) else {
            return (None, 0.0);
        };
        let peak = p
            .ay_mps2
            .iter()
            .enumerate()
            .fold((0, f64::NEG_INFINITY), |best, (i, v)| {
                if *v > best.1 {
                    (i, *v)
                } else {
                    best
                }
            });
        let (lo, hi) = self.band_mps2;
        let (ay, steer): (Vec<f64>, Vec<f64>) = p.ay_mps2[..=peak.0]
            .iter()
            .zip(&p.steering_wheel_angle_rad)
            .filter(|(a, _)| **a >= lo && **a <= hi)
            .map(|(a, s)| (*a, *s))
            .unzip();
        let a = linear_fit(&ay, &steer).map(|(slope, c)| slope * self.reference_ay_mps2 + c);
        (a.filter(|_| peak.1 >= hi), peak.1)
    }
}

impl Maneuver for SlowlyIncreasingSteer {
    fn name(&self) -> &str {
        "slowly_increasing_steer"
    }

    fn description(&self) -> String {
        format!(
            "FMVSS 126 slowly increasing steer, {:.0} km/h held, {:.1} deg/s to the {} until {:.2} g",
            self.speed_mps * 3.6,
            self.rate_radps.to_degrees(),
            if self.side > 0.0 { "left" } else { "right" },
            self.end_ay_mps2 / GRAVITY_MPS2
        )
    }

    fn road(&self) -> Road {
        self.road.clone()
    }

    fn start(&self) -> Start {
        Start::at_origin(self.speed_mps)
    }

    fn duration_s(&self) -> f64 {
        self.ramp_start_s + self.max_angle_rad / self.rate_radps
    }

    fn driver(&self, vehicle: &Vehicle) -> Box<dyn Driver> {
        let (t0, rate, max, side) = (
            self.ramp_start_s,
            self.rate_radps,
            self.max_angle_rad,
            self.side,
        );
        Box::new(OpenLoop::new(
            vehicle,
            move |t| side * (rate * (t - t0)).clamp(0.0, max),
            Longitudinal::HoldSpeed(self.speed_mps),
        ))
    }

    fn check_end(&self, outputs: &VehicleOutputs, _: &SampleContext) -> Option<Ending> {
        (outputs.ay_mps2.abs() >= self.end_ay_mps2).then_some(Ending::Finished)
    }

    fn evaluate(&self, _vehicle: &Vehicle, trace: &Trace, _ending: Ending) -> Report {
        let (a, peak) = self.angle_at_reference(trace);
        let reached = a.is_some();
        Report {
            metrics: vec![
                Metric::check(
                    "steering-wheel angle at 0.3 g (A)",
                    a.map_or(f64::NAN, f64::to_degrees),
                    "deg",
                    "a_y covers the regression band",
                    reached,
                ),
                Metric::info("peak lateral acceleration", peak / GRAVITY_MPS2, "g"),
            ],
        }
    }
}

/// The amplitude series of FMVSS 126 S7.6 (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeriesPlan {
    /// First amplitude, times A (default: 1.5).
    pub start_factor: f64,
    /// Step, times A (default: 0.5).
    pub step_factor: f64,
    /// Final amplitude, times A, unless `final_min_rad` is larger (default: 6.5).
    pub final_factor: f64,
    /// Smallest final amplitude, rad (default: 270 deg).
    pub final_min_rad: f64,
    /// Cap, rad: when `final_factor * A` exceeds it, the final amplitude (default: 300 deg).
    pub cap_rad: f64,
    /// Run each amplitude to both sides (default: true); otherwise to the maneuver's side.
    pub both_directions: bool,
}

impl Default for SeriesPlan {
    fn default() -> Self {
        Self {
            start_factor: 1.5,
            step_factor: 0.5,
            final_factor: 6.5,
            final_min_rad: 270.0_f64.to_radians(),
            cap_rad: 300.0_f64.to_radians(),
            both_directions: true,
        }
    }
}

impl SeriesPlan {
    /// The amplitudes for a given A, rad: `start, start + step, ...` times A until the final
    /// amplitude, which ends the list.
    pub fn amplitudes_rad(&self, a_rad: f64) -> Vec<f64> {
        let a = a_rad.abs();
        if a <= 0.0 || !a.is_finite() || self.step_factor <= 0.0 {
            return Vec::new();
        }
        let last = if self.final_factor * a <= self.cap_rad {
            (self.final_factor * a).max(self.final_min_rad)
        } else {
            self.cap_rad
        };
        let mut out = Vec::new();
        let mut k = 0;
        loop {
            let amp = (self.start_factor + k as f64 * self.step_factor) * a;
            if amp >= last - 1e-9 {
                out.push(last);
                return out;
            }
            out.push(amp);
            k += 1;
        }
    }
}

/// The sine-with-dwell criteria of one run (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwdCriteria {
    /// Peak |steering-wheel angle| commanded, rad.
    pub amplitude_rad: f64,
    /// The A the run is judged with, rad.
    pub a_rad: f64,
    /// +1 when the first steer went left, -1 right.
    pub direction: f64,
    /// Beginning of steer, s.
    pub bos_s: f64,
    /// Steering reversal (first zero crossing after BOS), s.
    pub reversal_s: f64,
    /// Completion of steer, s.
    pub cos_s: f64,
    /// Time of the first yaw-rate peak after the reversal, s.
    pub first_peak_s: f64,
    /// First yaw-rate peak after the reversal (magnitude, in the reversed direction), rad/s.
    pub first_peak_radps: f64,
    /// Yaw rate 1.00 s after COS over the first peak (NaN when the trace ends before).
    pub ratio_1_00: f64,
    /// Yaw rate 1.75 s after COS over the first peak (NaN when the trace ends before).
    pub ratio_1_75: f64,
    /// Lateral displacement 1.07 s after BOS from the double integral of a_y, m (positive
    /// in the first steer direction; NaN when the trace ends before).
    pub lateral_displacement_m: f64,
    /// Lateral displacement of the CG in the world, across the heading at BOS, m.
    pub world_lateral_displacement_m: f64,
    /// Whether the responsiveness criterion applies (amplitude >= 5 A).
    pub responsiveness_applies: bool,
    /// The displacement limit for the vehicle's GVWR, m.
    pub displacement_limit_m: f64,
    /// How the run ended.
    pub ending: Ending,
}

impl SwdCriteria {
    /// Yaw rate 1.00 s after COS within 35 % of the first peak (and the car did not spin).
    pub fn stable_1_00(&self) -> bool {
        self.ending != Ending::Spun && self.ratio_1_00 <= RATIO_LIMIT_1_00
    }

    /// Yaw rate 1.75 s after COS within 20 % of the first peak (and the car did not spin).
    pub fn stable_1_75(&self) -> bool {
        self.ending != Ending::Spun && self.ratio_1_75 <= RATIO_LIMIT_1_75
    }

    /// The responsiveness verdict (`None` when it does not apply).
    pub fn responsive(&self) -> Option<bool> {
        self.responsiveness_applies
            .then_some(self.lateral_displacement_m >= self.displacement_limit_m)
    }

    /// The run's metrics, each name prefixed with `prefix`.
    fn metrics(&self, prefix: &str) -> Vec<Metric> {
        let name = |s: &str| format!("{prefix}{s}");
        let mut m = vec![
            // What the ratios divide by: a car that never answers the reversal (a peak near
            // 0) has ratios that compare nothing.
            Metric::info(
                &name("first yaw-rate peak after reversal"),
                self.first_peak_radps.to_degrees(),
                "deg/s",
            ),
            Metric::check(
                &name("yaw-rate ratio 1.00 s after COS"),
                100.0 * self.ratio_1_00,
                "%",
                "<= 35 % of the first peak",
                self.stable_1_00(),
            ),
            Metric::check(
                &name("yaw-rate ratio 1.75 s after COS"),
                100.0 * self.ratio_1_75,
                "%",
                "<= 20 % of the first peak",
                self.stable_1_75(),
            ),
        ];
        let displacement = name("lateral displacement 1.07 s after BOS");
        m.push(match self.responsive() {
            Some(pass) => Metric::check(
                &displacement,
                self.lateral_displacement_m,
                "m",
                &format!(">= {:.2} m (amplitude >= 5 A)", self.displacement_limit_m),
                pass,
            ),
            None => Metric::info(&displacement, self.lateral_displacement_m, "m"),
        });
        // A point in time the run never reached (it spun or ended first) has no value: left
        // out (no NaN in a report; the run's "run completed" check fails it).
        m.retain(|metric| metric.value.is_finite());
        m
    }
}

/// The calibration's result.
#[derive(Clone, Debug, PartialEq)]
pub struct Calibration {
    /// A, rad: the mean magnitude of the two sides' angles at 0.3 g (`None` when a side did
    /// not reach the band).
    pub a_rad: Option<f64>,
    /// Per side (+1 left, -1 right): the angle at 0.3 g (rad), the peak |a_y| (m/s^2) and how
    /// the run ended.
    pub sides: Vec<(f64, Option<f64>, f64, Ending)>,
}

/// One run of the series.
#[derive(Clone, Debug, PartialEq)]
pub struct SwdRun {
    /// Amplitude, rad.
    pub amplitude_rad: f64,
    /// Amplitude over A.
    pub factor: f64,
    /// +1 first steer left, -1 right.
    pub side: f64,
    /// The criteria (`None` when the trace held no usable steer).
    pub criteria: Option<SwdCriteria>,
    /// How the run ended.
    pub ending: Ending,
}

/// The result of [`SineWithDwell::run_series`].
#[derive(Clone, Debug, PartialEq)]
pub struct SineWithDwellSeries {
    /// The combined metrics: A, the worst ratios and displacement with their verdicts, then
    /// each run's criteria.
    pub report: Report,
    /// The calibration.
    pub calibration: Calibration,
    /// The runs, by amplitude, each amplitude's left run before its right one.
    pub runs: Vec<SwdRun>,
}

/// FMVSS 126 / UN R140 sine with dwell (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct SineWithDwell {
    /// Entry speed, m/s (default: 80 km/h).
    pub speed_mps: f64,
    /// Sine frequency, Hz (default: 0.7).
    pub frequency_hz: f64,
    /// Dwell at the second peak, s (default: 0.5).
    pub dwell_s: f64,
    /// Time the sine starts, s (default: 1.0).
    pub steer_start_s: f64,
    /// Steering-wheel amplitude, rad, overriding `amplitude_factor * A` (default: `None`).
    /// A magnitude: the side gives the sign.
    pub amplitude_rad: Option<f64>,
    /// Amplitude of a single run, times A (default: 6.5).
    pub amplitude_factor: f64,
    /// A, rad (default: `None`, the single-track estimate).
    pub a_rad: Option<f64>,
    /// Recorded time after COS, s (default: 2.25).
    pub after_cos_s: f64,
    /// Steering-wheel angle that marks BOS, rad (default: 5 deg).
    pub bos_threshold_rad: f64,
    /// Time after BOS of the lateral displacement, s (default: 1.07).
    pub displacement_time_s: f64,
    /// Gross vehicle weight rating, kg (default: `None`, the vehicle's mass).
    pub gvwr_kg: Option<f64>,
    /// Filtering and zeroing.
    pub processing: Processing,
    /// The amplitude series of [`Self::run_series`].
    pub plan: SeriesPlan,
    /// The calibration of [`Self::run_series`].
    pub calibration: SlowlyIncreasingSteer,
    side: f64,
    road: Road,
    duration_s: Option<f64>,
}

impl SineWithDwell {
    /// The FMVSS 126 sine with dwell at the speed of `options` (default 80 km/h), first
    /// steer to the left (right when mirrored).
    pub fn new(options: &ManeuverOptions) -> Self {
        Self {
            speed_mps: options.speed_mps(DEFAULT_SPEED_KMH),
            frequency_hz: 0.7,
            dwell_s: 0.5,
            steer_start_s: 1.0,
            amplitude_rad: None,
            amplitude_factor: 6.5,
            a_rad: None,
            after_cos_s: 2.25,
            bos_threshold_rad: 5.0_f64.to_radians(),
            displacement_time_s: 1.07,
            gvwr_kg: None,
            processing: Processing::default(),
            plan: SeriesPlan::default(),
            calibration: SlowlyIncreasingSteer::new(options),
            side: options.side(),
            road: options.road(),
            duration_s: options.duration_s,
        }
    }

    /// +1 for a first steer to the left, -1 to the right.
    pub fn side(&self) -> f64 {
        self.side
    }

    /// This test with the first steer to `side` (+1 left, -1 right), on the road mirrored
    /// when the side changes.
    pub fn to_side(&self, side: f64) -> Self {
        let side = if side < 0.0 { -1.0 } else { 1.0 };
        Self {
            side,
            road: if side == self.side {
                self.road.clone()
            } else {
                self.road.mirrored()
            },
            ..self.clone()
        }
    }

    /// A for `vehicle`, rad: `a_rad`, or the single-track steady-state steering-wheel angle
    /// for 0.3 g at the test speed.
    pub fn a_for(&self, vehicle: &Vehicle) -> f64 {
        self.a_rad.unwrap_or_else(|| {
            let model = SingleTrack::from_vehicle(vehicle);
            0.3 * GRAVITY_MPS2 / model.lateral_acceleration_gain(self.speed_mps)
                * model.steering_ratio
        })
    }

    /// The run's amplitude in `vehicle`, rad (magnitude).
    pub fn amplitude_for(&self, vehicle: &Vehicle) -> f64 {
        self.amplitude_rad
            .unwrap_or_else(|| self.amplitude_factor * self.a_for(vehicle))
    }

    /// Duration of the steer input, from its start to COS, s.
    pub fn steer_duration_s(&self) -> f64 {
        1.0 / self.frequency_hz + self.dwell_s
    }

    /// The steering-wheel profile of amplitude 1 (first lobe positive) at time `t` after
    /// the start of the sine, rad per rad of amplitude.
    pub fn profile(&self, t: f64) -> f64 {
        let w = 2.0 * PI * self.frequency_hz;
        let peak2 = 0.75 / self.frequency_hz;
        if t <= 0.0 {
            0.0
        } else if t <= peak2 {
            (w * t).sin()
        } else if t <= peak2 + self.dwell_s {
            -1.0
        } else if t <= self.steer_duration_s() {
            (w * (t - self.dwell_s)).sin()
        } else {
            0.0
        }
    }

    /// The displacement limit for `vehicle`, m: 1.83 m up to 3500 kg GVWR, 1.52 m above.
    pub fn displacement_limit_m(&self, vehicle: &Vehicle) -> f64 {
        let gvwr = self.gvwr_kg.unwrap_or(vehicle.params().mass.mass_kg);
        if gvwr <= GVWR_LIMIT_KG {
            1.83
        } else {
            1.52
        }
    }

    /// The criteria of a run (`None` when the trace holds no steer reaching BOS, reversal
    /// and COS).
    pub fn criteria(
        &self,
        vehicle: &Vehicle,
        trace: &Trace,
        ending: Ending,
    ) -> Option<SwdCriteria> {
        let p = self.processing.process(trace)?;
        let t = &p.time_s;
        let steer = &p.steering_wheel_angle_rad;
        let bos_s = first_crossing(t, steer, self.bos_threshold_rad)?;
        let bos_i = t.partition_point(|v| *v < bos_s);
        let (reversal_i, reversal_s) = crossing_down(t, steer, bos_i, 0.0)?;
        let lowest =
            (reversal_i..steer.len())
                .fold(reversal_i, |m, i| if steer[i] < steer[m] { i } else { m });
        let (_, cos_s) = crossing_up(t, steer, lowest, 0.0)?;
        let reversed: Vec<f64> = p.yaw_rate_radps.iter().map(|v| -v).collect();
        let (first_peak_s, first_peak) = first_local_max(t, &reversed, reversal_i, 0.0)?;
        let end = *t.last()?;
        let ratio = |after: f64| {
            let at = cos_s + after;
            if at <= end {
                interpolate(t, &reversed, at) / first_peak
            } else {
                f64::NAN
            }
        };
        let lateral_displacement_m =
            double_integral(t, &p.ay_mps2, bos_s, self.displacement_time_s);
        let world = {
            let (x, y) = (trace.channel("x_m"), trace.channel("y_m"));
            let heading = interpolate(t, trace.channel("yaw_rad"), bos_s);
            let at = bos_s + self.displacement_time_s;
            if at <= end {
                let dx = interpolate(t, x, at) - interpolate(t, x, bos_s);
                let dy = interpolate(t, y, at) - interpolate(t, y, bos_s);
                p.direction * (dy * heading.cos() - dx * heading.sin())
            } else {
                f64::NAN
            }
        };
        let a_rad = self.a_for(vehicle);
        let amplitude_rad = peak_abs(trace.channel("steering_wheel_angle_rad"));
        Some(SwdCriteria {
            amplitude_rad,
            a_rad,
            direction: p.direction,
            bos_s,
            reversal_s,
            cos_s,
            first_peak_s,
            first_peak_radps: first_peak,
            ratio_1_00: ratio(1.0),
            ratio_1_75: ratio(1.75),
            lateral_displacement_m,
            world_lateral_displacement_m: world,
            responsiveness_applies: amplitude_rad >= 5.0 * a_rad * (1.0 - 1e-9),
            displacement_limit_m: self.displacement_limit_m(vehicle),
            ending,
        })
    }

    /// Run the calibration to both sides with `controller` and `settings`.
    pub fn calibrate(
        &self,
        vehicle: &Vehicle,
        controller: &mut dyn Controller,
        settings: &RunSettings,
    ) -> Calibration {
        let mut sides = Vec::new();
        for sis in [self.calibration.clone(), self.calibration.mirrored()] {
            let result = run(vehicle, &sis, controller, settings);
            let (a, peak) = sis.angle_at_reference(&result.trace);
            sides.push((sis.side(), a, peak, result.ending));
        }
        let angles: Vec<f64> = sides.iter().filter_map(|s| s.1).collect();
        let a_rad =
            (angles.len() == sides.len()).then(|| angles.iter().sum::<f64>() / angles.len() as f64);
        Calibration { a_rad, sides }
    }

    /// The FMVSS 126 procedure: the calibration to both sides, then every amplitude of
    /// `plan` (to both sides unless `plan.both_directions` is false), each with
    /// `controller` and `settings` (the calibration too: FMVSS 126 runs it with the ESC
    /// enabled). The report holds A, the worst yaw-rate ratios and the smallest displacement
    /// with their verdicts, then every run's criteria. Traces are not kept (a full series is
    /// about 50 runs); rerun one amplitude with `amplitude_rad` and `a_rad` set to get its
    /// trace.
    pub fn run_series(
        &self,
        vehicle: &Vehicle,
        controller: &mut dyn Controller,
        settings: &RunSettings,
    ) -> SineWithDwellSeries {
        let calibration = self.calibrate(vehicle, controller, settings);
        let Some(a) = calibration.a_rad else {
            // No A: the series cannot be run. What the calibration reached instead.
            let reached = calibration
                .sides
                .iter()
                .map(|(_, _, peak, _)| *peak)
                .fold(f64::INFINITY, f64::min);
            return SineWithDwellSeries {
                report: Report {
                    metrics: vec![Metric::check(
                        "calibration: peak lateral acceleration, smaller side",
                        if reached.is_finite() {
                            reached / GRAVITY_MPS2
                        } else {
                            0.0
                        },
                        "g",
                        "reaches the band around 0.3 g to both sides (else there is no A)",
                        false,
                    )],
                },
                calibration,
                runs: Vec::new(),
            };
        };
        let sides: Vec<f64> = if self.plan.both_directions {
            vec![1.0, -1.0]
        } else {
            vec![self.side]
        };
        let mut runs = Vec::new();
        for amplitude in self.plan.amplitudes_rad(a) {
            for &side in &sides {
                let test = Self {
                    amplitude_rad: Some(amplitude),
                    a_rad: Some(a),
                    ..self.to_side(side)
                };
                let result = run(vehicle, &test, controller, settings);
                runs.push(SwdRun {
                    amplitude_rad: amplitude,
                    factor: amplitude / a,
                    side,
                    criteria: test.criteria(vehicle, &result.trace, result.ending),
                    ending: result.ending,
                });
            }
        }
        let report = series_report(a, &runs);
        SineWithDwellSeries {
            report,
            calibration,
            runs,
        }
    }
}

/// The combined report of a series.
fn series_report(a: f64, runs: &[SwdRun]) -> Report {
    let all: Vec<&SwdCriteria> = runs.iter().filter_map(|r| r.criteria.as_ref()).collect();
    let complete = all.len() == runs.len();
    // The largest over the runs that reached the instant (a run that spun first has no
    // value there, and fails the criterion through its verdict); 0 when none did.
    let worst = |f: fn(&SwdCriteria) -> f64| {
        let w = all
            .iter()
            .map(|c| f(c))
            .filter(|v| v.is_finite())
            .fold(f64::NEG_INFINITY, f64::max);
        if w.is_finite() {
            w
        } else {
            0.0
        }
    };
    let responsive: Vec<&&SwdCriteria> = all.iter().filter(|c| c.responsiveness_applies).collect();
    let min_displacement = responsive
        .iter()
        .map(|c| c.lateral_displacement_m)
        .fold(f64::INFINITY, f64::min);
    let limit = responsive.first().map_or(1.83, |c| c.displacement_limit_m);
    let mut metrics = vec![
        Metric::info("steering-wheel angle at 0.3 g (A)", a.to_degrees(), "deg"),
        Metric::info("runs", runs.len() as f64, ""),
        Metric::check(
            "worst yaw-rate ratio 1.00 s after COS",
            100.0 * worst(|c| c.ratio_1_00),
            "%",
            "<= 35 % in every run",
            complete && all.iter().all(|c| c.stable_1_00()),
        ),
        Metric::check(
            "worst yaw-rate ratio 1.75 s after COS",
            100.0 * worst(|c| c.ratio_1_75),
            "%",
            "<= 20 % in every run",
            complete && all.iter().all(|c| c.stable_1_75()),
        ),
    ];
    if !responsive.is_empty() {
        metrics.push(Metric::check(
            "smallest lateral displacement 1.07 s after BOS (>= 5 A)",
            min_displacement,
            "m",
            &format!(">= {limit:.2} m in every run of amplitude >= 5 A"),
            responsive.iter().all(|c| c.responsive() == Some(true)),
        ));
    }
    for r in runs {
        let prefix = format!(
            "{} {:.1} A ({:.1} deg): ",
            if r.side > 0.0 { "L" } else { "R" },
            r.factor,
            r.amplitude_rad.to_degrees()
        );
        match &r.criteria {
            Some(c) => metrics.extend(c.metrics(&prefix)),
            None => metrics.push(Metric::check(
                &format!("{prefix}steer found"),
                0.0,
                "",
                "BOS, reversal and COS found",
                false,
            )),
        }
    }
    Report { metrics }
}

/// Double integral of `x` over `t` from `from_s` for `span_s` (trapezoid rule, both
/// integrals starting at zero; the ends interpolated); NaN when the samples end before.
fn double_integral(t: &[f64], x: &[f64], from_s: f64, span_s: f64) -> f64 {
    let to_s = from_s + span_s;
    if t.is_empty() || to_s > t[t.len() - 1] || from_s < t[0] {
        return f64::NAN;
    }
    let mut ts = vec![from_s];
    let mut xs = vec![interpolate(t, x, from_s)];
    for (ti, xi) in t.iter().zip(x) {
        if *ti > from_s && *ti < to_s {
            ts.push(*ti);
            xs.push(*xi);
        }
    }
    ts.push(to_s);
    xs.push(interpolate(t, x, to_s));
    let velocity = cumulative_trapezoid(&ts, &xs);
    *cumulative_trapezoid(&ts, &velocity)
        .last()
        .expect("two samples at least")
}

impl Maneuver for SineWithDwell {
    fn series_report(
        &self,
        vehicle: &Vehicle,
        controller: &mut dyn Controller,
        settings: &RunSettings,
    ) -> Option<Report> {
        Some(SineWithDwell::run_series(self, vehicle, controller, settings).report)
    }

    fn name(&self) -> &str {
        "sine_with_dwell"
    }

    fn description(&self) -> String {
        format!(
            "FMVSS 126 sine with dwell, {:.0} km/h coasting from BOS, {} Hz, {} ms dwell, first steer {}, one amplitude ({})",
            self.speed_mps * 3.6,
            self.frequency_hz,
            (self.dwell_s * 1000.0).round(),
            if self.side > 0.0 { "left" } else { "right" },
            match (self.amplitude_rad, self.a_rad) {
                (Some(a), _) => format!("{:.1} deg", a.to_degrees()),
                (None, Some(_)) => format!("{} A, A calibrated", self.amplitude_factor),
                (None, None) => format!("{} A, A from the single-track model", self.amplitude_factor),
            }
        )
    }

    fn road(&self) -> Road {
        self.road.clone()
    }

    fn start(&self) -> Start {
        Start::at_origin(self.speed_mps)
    }

    fn duration_s(&self) -> f64 {
        self.duration_s
            .unwrap_or(self.steer_start_s + self.steer_duration_s() + self.after_cos_s)
    }

    fn driver(&self, vehicle: &Vehicle) -> Box<dyn Driver> {
        let amplitude = self.amplitude_for(vehicle);
        // Commanded BOS: the raw profile reaches the threshold (the throttle is released then).
        let w = 2.0 * PI * self.frequency_hz;
        let release_s =
            self.steer_start_s + (self.bos_threshold_rad / amplitude).clamp(0.0, 1.0).asin() / w;
        let this = self.clone();
        let scale = self.side * amplitude;
        Box::new(OpenLoop::new(
            vehicle,
            move |t| scale * this.profile(t - this.steer_start_s),
            Longitudinal::HoldThenCoast {
                speed_mps: self.speed_mps,
                release_s,
            },
        ))
    }

    fn evaluate(&self, vehicle: &Vehicle, trace: &Trace, ending: Ending) -> Report {
        let a = self.a_for(vehicle);
        let mut metrics = vec![Metric::info(
            if self.a_rad.is_some() {
                "A (calibrated)"
            } else {
                "A (single-track estimate)"
            },
            a.to_degrees(),
            "deg",
        )];
        match self.criteria(vehicle, trace, ending) {
            Some(c) => {
                metrics.push(Metric::info(
                    "amplitude",
                    c.amplitude_rad.to_degrees(),
                    "deg",
                ));
                metrics.push(Metric::info("amplitude / A", c.amplitude_rad / a, ""));
                metrics.push(Metric::info("BOS", c.bos_s, "s"));
                metrics.push(Metric::info("COS", c.cos_s, "s"));
                metrics.extend(c.metrics(""));
                metrics.push(Metric::info(
                    "world lateral displacement 1.07 s after BOS",
                    c.world_lateral_displacement_m,
                    "m",
                ));
            }
            None => metrics.push(Metric::check(
                "steer found",
                0.0,
                "",
                "BOS, reversal and COS found",
                false,
            )),
        }
        if ending != Ending::Completed {
            metrics.push(Metric::incomplete("the run lasts its full duration"));
        }
        Report { metrics }
    }
}
