//! ISO 7401 pulse steer: the yaw-rate and lateral-acceleration frequency response from one
//! triangular steering pulse.
//!
//! # Description
//! The car drives straight at a held speed; at `pulse_start_s` the steering wheel follows
//! one triangular pulse of `width_s` (base; ISO 7401 asks for 0.3-0.5 s, default 0.4 s)
//! and returns to zero. The pulse height is sized, when the driver is built, for a peak
//! lateral acceleration of 4 m/s^2 in the linear single-track model of the vehicle
//! ([`SingleTrack::discrete`], simulated at 1 ms with the same pulse).
//!
//! # Inputs
//! Open loop: steering-wheel angle `side * h * (1 - |2 (t - t_0) / w - 1|)` for
//! `t_0 <= t <= t_0 + w`, 0 otherwise; speed held ([`Longitudinal::HoldSpeed`]).
//!
//! # Metrics
//! The frequency response is the ratio of the Fourier transforms of output and input,
//! `H(f) = Y(f) / X(f)`, each computed by a direct sum over the whole trace
//! ([`fourier_at`]) after removing the value before the pulse, evaluated on a 0.01 Hz grid
//! from 0 Hz to `max_frequency_hz` (5 Hz), but at most 0.8 of the input's first spectral
//! zero `2 / w` (a triangle of base w has the spectrum `(w/2) sinc^2(f w / 2)`; near its zero
//! the ratio has no input to divide by). Input: steering-wheel angle; outputs: yaw rate and
//! lateral acceleration.
//! - steady-state yaw-rate gain: `H_r(0)`, the ratio of the time integrals, 1/s;
//! - yaw resonance frequency: frequency of the largest `|H_r|`, Hz (0 when the gain only
//!   falls);
//! - peak / steady ratio: `max |H_r| / H_r(0)`;
//! - yaw-rate bandwidth: the lowest frequency where `|H_r|` falls to `H_r(0) / sqrt 2`
//!   (-3 dB), interpolated linearly between grid points, Hz (reported as "above" the
//!   analysed range when the gain stays higher up to its end);
//! - phase lag of yaw rate and of lateral acceleration at 1 Hz: `-arg H(1 Hz)`, deg, with
//!   the phase unwrapped along the grid from 0 Hz.
//!
//! Signals are multiplied by the side (a mirrored run reports the same numbers). No
//! criterion: ISO 7401 only measures.
//!
//! # Starting state and ending
//! Straight at the test speed from the origin; ends `after_s` after the pulse, long enough
//! for the response to die out (the transforms assume it has).
//!
//! # Arguments
//! Test speed 80 km/h. \[verify\] The figures we have give 80-100 km/h
//! (docs/maneuvers.md, "ISO 7401 lateral transient response"); we follow 80 km/h, as the
//! step steer, and take other speeds through `ManeuverOptions::speed_kmh`.

use std::f64::consts::PI;

use yawlab_sim::signal::peak_abs;
use yawlab_sim::{Driver, Ending, Longitudinal, Maneuver, Metric, OpenLoop, Report, Start, Trace};
use yawlab_vehicle::bicycle::SingleTrack;
use yawlab_vehicle::{Road, Vehicle};

use crate::filters::{fourier_at, mean_between};
use crate::ManeuverOptions;

/// The test speed this module follows, km/h.
pub const DEFAULT_SPEED_KMH: f64 = 80.0;

/// Spacing of the frequency grid, Hz.
pub const FREQUENCY_STEP_HZ: f64 = 0.01;

/// ISO 7401 pulse steer (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct PulseSteer {
    /// Entry and held speed, m/s (default: 80 km/h).
    pub speed_mps: f64,
    /// Base width of the triangular pulse, s (default: 0.4; ISO 7401: 0.3-0.5).
    pub width_s: f64,
    /// Peak lateral acceleration the pulse height is sized for, m/s^2 (default: 4.0).
    pub target_peak_ay_mps2: f64,
    /// Pulse height (steering-wheel angle), rad, overriding the sizing (default: `None`).
    /// A magnitude: the side gives the sign.
    pub steering_wheel_angle_rad: Option<f64>,
    /// Time the pulse starts, s (default: 1.0).
    pub pulse_start_s: f64,
    /// Time recorded after the end of the pulse, s (default: 4.0).
    pub after_s: f64,
    /// Upper end of the analysed frequency range, Hz (default: 5.0).
    pub max_frequency_hz: f64,
    /// Frequency of the phase-lag metrics, Hz (default: 1.0).
    pub phase_frequency_hz: f64,
    side: f64,
    road: Road,
    duration_s: Option<f64>,
}

/// One point of a measured frequency response.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FrequencyPoint {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// |yaw rate / steering-wheel angle|, 1/s.
    pub yaw_rate_gain: f64,
    /// Phase of yaw rate relative to steering-wheel angle (unwrapped from 0 Hz), rad.
    pub yaw_rate_phase_rad: f64,
    /// |lateral acceleration / steering-wheel angle|, (m/s^2)/rad.
    pub lateral_acceleration_gain: f64,
    /// Phase of lateral acceleration relative to steering-wheel angle (unwrapped), rad.
    pub lateral_acceleration_phase_rad: f64,
}

/// What a pulse-steer run measured.
#[derive(Clone, Debug, PartialEq)]
pub struct PulseResponse {
    /// The response on the grid, from 0 Hz.
    pub points: Vec<FrequencyPoint>,
    /// Steady-state (0 Hz) yaw-rate gain, 1/s.
    pub steady_yaw_rate_gain: f64,
    /// Steady-state (0 Hz) lateral acceleration gain, (m/s^2)/rad.
    pub steady_lateral_acceleration_gain: f64,
    /// Frequency of the largest yaw-rate gain, Hz.
    pub yaw_resonance_hz: f64,
    /// Largest yaw-rate gain over the steady-state one.
    pub peak_to_steady_ratio: f64,
    /// Lowest frequency where the yaw-rate gain is down 3 dB from its steady state, Hz
    /// (`None`: not within the analysed range).
    pub yaw_rate_bandwidth_hz: Option<f64>,
    /// Yaw-rate phase lag at the phase frequency, deg.
    pub yaw_rate_phase_lag_deg: f64,
    /// Lateral acceleration phase lag at the phase frequency, deg.
    pub lateral_acceleration_phase_lag_deg: f64,
    /// Yaw-rate gain at the phase frequency, 1/s.
    pub yaw_rate_gain_at_phase_frequency: f64,
    /// Peak steering-wheel angle, rad.
    pub pulse_height_rad: f64,
    /// Peak lateral acceleration, m/s^2.
    pub peak_ay_mps2: f64,
    /// Upper end of the grid, Hz.
    pub max_frequency_hz: f64,
}

/// Ratio of two complex numbers given as (re, im).
fn divide(y: (f64, f64), x: (f64, f64)) -> (f64, f64) {
    let d = x.0 * x.0 + x.1 * x.1;
    ((y.0 * x.0 + y.1 * x.1) / d, (y.1 * x.0 - y.0 * x.1) / d)
}

/// The triangular pulse of base `width` starting at `start`, height 1.
fn triangle(t: f64, start: f64, width: f64) -> f64 {
    let u = (t - start) / width;
    if (0.0..=1.0).contains(&u) {
        1.0 - (2.0 * u - 1.0).abs()
    } else {
        0.0
    }
}

impl PulseSteer {
    /// The ISO 7401 pulse steer at the speed of `options` (default 80 km/h), on its road,
    /// mirrored (pulse to the right) if asked.
    pub fn new(options: &ManeuverOptions) -> Self {
        Self {
            speed_mps: options.speed_mps(DEFAULT_SPEED_KMH),
            width_s: 0.4,
            target_peak_ay_mps2: 4.0,
            steering_wheel_angle_rad: None,
            pulse_start_s: 1.0,
            after_s: 4.0,
            max_frequency_hz: 5.0,
            phase_frequency_hz: 1.0,
            side: options.side(),
            road: options.road(),
            duration_s: options.duration_s,
        }
    }

    /// +1 for a pulse to the left, -1 to the right (mirrored).
    pub fn side(&self) -> f64 {
        self.side
    }

    /// Magnitude of the pulse height in `vehicle`, rad: the override, or the height that
    /// gives `target_peak_ay_mps2` in the single-track model (simulated with the discrete
    /// model at 1 ms; `a_y = v_y' + v_x r`).
    pub fn steering_wheel_amplitude_rad(&self, vehicle: &Vehicle) -> f64 {
        if let Some(a) = self.steering_wheel_angle_rad {
            return a;
        }
        let model = SingleTrack::from_vehicle(vehicle);
        let dt = 1e-3;
        let v = self.speed_mps;
        let (a, b) = model.continuous(v);
        let (ad, bd) = model.discrete(v, dt);
        let (mut vy, mut r) = (0.0, 0.0);
        let mut peak: f64 = 0.0;
        let steps = ((self.width_s + 3.0) / dt).round() as usize;
        for k in 0..=steps {
            let delta = triangle(k as f64 * dt, 0.0, self.width_s);
            let vy_dot = a[(0, 0)] * vy + a[(0, 1)] * r + b[(0, 0)] * delta;
            peak = peak.max((vy_dot + v * r).abs());
            let next_vy = ad[(0, 0)] * vy + ad[(0, 1)] * r + bd[(0, 0)] * delta;
            r = ad[(1, 0)] * vy + ad[(1, 1)] * r + bd[(1, 0)] * delta;
            vy = next_vy;
        }
        self.target_peak_ay_mps2 / peak * model.steering_ratio
    }

    /// Upper end of the analysed range, Hz: `max_frequency_hz`, at most 0.8 of the pulse
    /// spectrum's first zero `2 / width_s`.
    pub fn analysed_max_hz(&self) -> f64 {
        self.max_frequency_hz.min(0.8 * 2.0 / self.width_s)
    }

    /// Frequency response `output / steering-wheel angle` of a trace at `f_hz`, as
    /// (gain, phase in (-pi, pi] rad); `output` is a trace channel name. The values before
    /// the pulse (their mean) are removed from both signals first.
    pub fn transfer(&self, trace: &Trace, output: &str, f_hz: f64) -> (f64, f64) {
        let (x, y) = self.prepared(trace, output);
        let h = divide(
            fourier_at(trace.time(), &y, f_hz),
            fourier_at(trace.time(), &x, f_hz),
        );
        (h.0.hypot(h.1), h.1.atan2(h.0))
    }

    /// Input and output with the pre-pulse mean removed, multiplied by the side.
    fn prepared(&self, trace: &Trace, output: &str) -> (Vec<f64>, Vec<f64>) {
        let t = trace.time();
        let before = |x: &[f64]| {
            let m = mean_between(t, x, 0.0, self.pulse_start_s - 1e-9);
            if m.is_finite() {
                m
            } else {
                0.0
            }
        };
        let steer = trace.channel("steering_wheel_angle_rad");
        let out = trace.channel(output);
        let (s0, y0) = (before(steer), before(out));
        (
            steer.iter().map(|v| self.side * (v - s0)).collect(),
            out.iter().map(|v| self.side * (v - y0)).collect(),
        )
    }

    /// The frequency response measured on a trace (`None` without a steering pulse).
    pub fn response(&self, trace: &Trace) -> Option<PulseResponse> {
        let t = trace.time();
        let (steer, yaw) = self.prepared(trace, "yaw_rate_radps");
        let (_, ay) = self.prepared(trace, "ay_mps2");
        let height = peak_abs(&steer);
        if t.len() < 3 || height == 0.0 {
            return None;
        }
        let f_max = self.analysed_max_hz();
        let n = (f_max / FREQUENCY_STEP_HZ).floor() as usize;
        let mut points = Vec::with_capacity(n + 2);
        let mut frequencies: Vec<f64> = (0..=n).map(|k| k as f64 * FREQUENCY_STEP_HZ).collect();
        let f1 = self.phase_frequency_hz;
        if f1 <= f_max && !frequencies.iter().any(|f| (f - f1).abs() < 1e-12) {
            let at = frequencies.partition_point(|f| *f < f1);
            frequencies.insert(at, f1);
        }
        let (mut yaw_phase, mut ay_phase) = (0.0_f64, 0.0_f64);
        for (k, &f) in frequencies.iter().enumerate() {
            let x = fourier_at(t, &steer, f);
            let hr = divide(fourier_at(t, &yaw, f), x);
            let ha = divide(fourier_at(t, &ay, f), x);
            let unwrap = |previous: f64, raw: f64| {
                if k == 0 {
                    raw
                } else {
                    raw + (2.0 * PI) * ((previous - raw) / (2.0 * PI)).round()
                }
            };
            yaw_phase = unwrap(yaw_phase, hr.1.atan2(hr.0));
            ay_phase = unwrap(ay_phase, ha.1.atan2(ha.0));
            points.push(FrequencyPoint {
                frequency_hz: f,
                yaw_rate_gain: hr.0.hypot(hr.1),
                yaw_rate_phase_rad: yaw_phase,
                lateral_acceleration_gain: ha.0.hypot(ha.1),
                lateral_acceleration_phase_rad: ay_phase,
            });
        }
        let steady = points[0];
        let resonance = points.iter().copied().fold(steady, |best, p| {
            if p.yaw_rate_gain > best.yaw_rate_gain {
                p
            } else {
                best
            }
        });
        let at_f1 = points
            .iter()
            .copied()
            .find(|p| (p.frequency_hz - f1).abs() < 1e-12);
        let half_power = steady.yaw_rate_gain / 2f64.sqrt();
        let bandwidth = points.windows(2).find_map(|w| {
            let (a, b) = (w[0], w[1]);
            (a.yaw_rate_gain >= half_power && b.yaw_rate_gain < half_power).then(|| {
                let u = (a.yaw_rate_gain - half_power) / (a.yaw_rate_gain - b.yaw_rate_gain);
                a.frequency_hz + u * (b.frequency_hz - a.frequency_hz)
            })
        });
        Some(PulseResponse {
            steady_yaw_rate_gain: steady.yaw_rate_gain,
            steady_lateral_acceleration_gain: steady.lateral_acceleration_gain,
            yaw_resonance_hz: resonance.frequency_hz,
            peak_to_steady_ratio: resonance.yaw_rate_gain / steady.yaw_rate_gain,
            yaw_rate_bandwidth_hz: bandwidth,
            yaw_rate_phase_lag_deg: at_f1.map_or(f64::NAN, |p| -p.yaw_rate_phase_rad.to_degrees()),
            lateral_acceleration_phase_lag_deg: at_f1
                .map_or(f64::NAN, |p| -p.lateral_acceleration_phase_rad.to_degrees()),
            yaw_rate_gain_at_phase_frequency: at_f1.map_or(f64::NAN, |p| p.yaw_rate_gain),
            pulse_height_rad: height,
            peak_ay_mps2: peak_abs(&ay),
            max_frequency_hz: f_max,
            points,
        })
    }
}

impl Maneuver for PulseSteer {
    fn name(&self) -> &str {
        "pulse_steer"
    }

    fn description(&self) -> String {
        format!(
            "ISO 7401 pulse steer, {:.0} km/h, {} triangular pulse {:.2} s wide sized for a {} m/s^2 peak, speed held",
            self.speed_mps * 3.6,
            if self.side > 0.0 { "left" } else { "right" },
            self.width_s,
            self.target_peak_ay_mps2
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
            .unwrap_or(self.pulse_start_s + self.width_s + self.after_s)
    }

    fn driver(&self, vehicle: &Vehicle) -> Box<dyn Driver> {
        let height = self.side * self.steering_wheel_amplitude_rad(vehicle);
        let (start, width) = (self.pulse_start_s, self.width_s);
        Box::new(OpenLoop::new(
            vehicle,
            move |t| height * triangle(t, start, width),
            Longitudinal::HoldSpeed(self.speed_mps),
        ))
    }

    fn evaluate(&self, _vehicle: &Vehicle, trace: &Trace, ending: Ending) -> Report {
        let Some(r) = self.response(trace) else {
            return Report {
                metrics: vec![Metric::check(
                    "steering pulse found",
                    0.0,
                    "",
                    "the trace holds a steering pulse",
                    false,
                )],
            };
        };
        let f1 = self.phase_frequency_hz;
        let mut metrics = vec![
            Metric::info("pulse height", r.pulse_height_rad.to_degrees(), "deg"),
            Metric::info("peak lateral acceleration", r.peak_ay_mps2, "m/s^2"),
            Metric::info("analysed range up to", r.max_frequency_hz, "Hz"),
            Metric::info("steady-state yaw-rate gain", r.steady_yaw_rate_gain, "1/s"),
            Metric::info(
                "steady-state lateral acceleration gain",
                r.steady_lateral_acceleration_gain.to_radians(),
                "(m/s^2)/deg",
            ),
            Metric::info("yaw resonance frequency", r.yaw_resonance_hz, "Hz"),
            Metric::info("yaw-rate gain peak / steady", r.peak_to_steady_ratio, ""),
            match r.yaw_rate_bandwidth_hz {
                Some(f) => Metric::info("yaw-rate bandwidth (-3 dB)", f, "Hz"),
                None => Metric::info("yaw-rate bandwidth (-3 dB) above", r.max_frequency_hz, "Hz"),
            },
            Metric::info(
                &format!("yaw-rate gain at {f1} Hz"),
                r.yaw_rate_gain_at_phase_frequency,
                "1/s",
            ),
            Metric::info(
                &format!("yaw-rate phase lag at {f1} Hz"),
                r.yaw_rate_phase_lag_deg,
                "deg",
            ),
            Metric::info(
                &format!("lateral acceleration phase lag at {f1} Hz"),
                r.lateral_acceleration_phase_lag_deg,
                "deg",
            ),
        ];
        if ending != Ending::Completed {
            metrics.push(Metric::incomplete("the run lasts its full duration"));
        }
        Report { metrics }
    }
}
