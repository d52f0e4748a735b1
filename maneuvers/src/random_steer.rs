//! Random steering: a seeded, band-limited steering-wheel input at a held speed, for training
//! and testing controllers on inputs no standard prescribes (no criterion of a standard).
//!
//! # Input
//! The steering-wheel angle is a sum of [`RandomSteer::components`] sines with frequencies
//! drawn uniformly from [`RandomSteer::band_hz`] and phases uniformly from [0, 2 pi), each of
//! the same amplitude, scaled so that its largest magnitude over the run is the amplitude
//! (the envelope reaches it, at one instant of the run) and faded in over
//! [`RandomSteer::fade_in_s`] with a half cosine (the car starts straight). The amplitude is
//! `amplitude_factor` times A, the single-track model's steady-state steering-wheel angle
//! for 0.3 g at the speed (FMVSS 126's A, see [`crate::sine_with_dwell`]), so its severity
//! reads as the sine with dwell's; the default 3 A asks a linear car for about 0.9 g at the
//! peak, which a real one does not reach. The same seed gives the same input; mirroring
//! negates it. Speed held by the driver's PI speed controller
//! ([`Longitudinal::HoldSpeed`]).
//!
//! # Start, end
//! Straight at the speed (default 80 km/h) from the origin; completes after the duration
//! (default 10 s), or ends when the car spins (the runner). Open road: no course.
//!
//! # Metrics
//! Run completed (pass: did not spin), RMS and peak yaw-rate error to the single-track
//! reference (`yaw_rate_reference_radps`, limited by the road's friction), peak sideslip,
//! peak yaw rate, peak lateral acceleration, the amplitude, the seed.

use std::f64::consts::TAU;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use yawlab_sim::signal::peak_abs;
use yawlab_sim::{Driver, Ending, Longitudinal, Maneuver, Metric, OpenLoop, Report, Start, Trace};
use yawlab_vehicle::bicycle::SingleTrack;
use yawlab_vehicle::{Road, Vehicle, GRAVITY_MPS2};

use crate::ManeuverOptions;

/// Default speed, km/h.
pub const DEFAULT_SPEED_KMH: f64 = 80.0;

/// Time step at which the input's largest magnitude is found, s.
const PEAK_SEARCH_STEP_S: f64 = 0.002;

/// Random steering (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct RandomSteer {
    /// Held speed, m/s.
    pub speed_mps: f64,
    /// The seed of the input.
    pub seed: u64,
    /// Amplitude, times A (default: 3).
    pub amplitude_factor: f64,
    /// Amplitude, rad, overriding `amplitude_factor * A` (default: `None`).
    pub amplitude_rad: Option<f64>,
    /// Number of sines (default: 6).
    pub components: usize,
    /// Frequency band of the sines, Hz (default: 0.2 to 1.2, a driver's steering band up to
    /// an emergency swerve's).
    pub band_hz: (f64, f64),
    /// Fade-in time, s (default: 1).
    pub fade_in_s: f64,
    /// Duration, s (default: 10).
    pub duration_s: f64,
    side: f64,
    road: Road,
    mu_text: String,
}

impl RandomSteer {
    /// Random steering at the speed of `options` (default 80 km/h) on its road, with seed 0.
    pub fn new(options: &ManeuverOptions) -> Self {
        let mu_text = match options.split_mu {
            Some((l, r)) => format!("split mu {l}/{r}"),
            None => format!("mu {}", options.mu.unwrap_or(1.0)),
        };
        Self {
            speed_mps: options.speed_mps(DEFAULT_SPEED_KMH),
            seed: 0,
            amplitude_factor: 3.0,
            amplitude_rad: None,
            components: 6,
            band_hz: (0.2, 1.2),
            fade_in_s: 1.0,
            duration_s: options.duration_s.unwrap_or(10.0),
            side: options.side(),
            road: options.road(),
            mu_text,
        }
    }

    /// The same maneuver with another seed.
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// A for `vehicle`, rad: the single-track steady-state steering-wheel angle for 0.3 g at
    /// the speed.
    pub fn a_for(&self, vehicle: &Vehicle) -> f64 {
        let model = SingleTrack::from_vehicle(vehicle);
        0.3 * GRAVITY_MPS2 / model.lateral_acceleration_gain(self.speed_mps) * model.steering_ratio
    }

    /// The amplitude in `vehicle`, rad.
    pub fn amplitude_for(&self, vehicle: &Vehicle) -> f64 {
        self.amplitude_rad
            .unwrap_or_else(|| self.amplitude_factor * self.a_for(vehicle))
    }

    /// The input of `amplitude_rad`: steering-wheel angle (rad) as a function of time (s).
    pub fn input(&self, amplitude_rad: f64) -> SteeringInput {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let (lo, hi) = self.band_hz;
        let sines: Vec<(f64, f64)> = (0..self.components.max(1))
            .map(|_| (TAU * rng.random_range(lo..=hi), rng.random_range(0.0..TAU)))
            .collect();
        let mut input = SteeringInput {
            sines,
            scale: 1.0,
            fade_in_s: self.fade_in_s,
        };
        let n = (self.duration_s / PEAK_SEARCH_STEP_S).ceil() as usize;
        let peak = (0..=n)
            .map(|k| input.angle_rad(k as f64 * PEAK_SEARCH_STEP_S).abs())
            .fold(0.0, f64::max);
        input.scale = if peak > 0.0 {
            self.side * amplitude_rad / peak
        } else {
            0.0
        };
        input
    }
}

/// A random steering input (see [`RandomSteer::input`]).
#[derive(Clone, Debug, PartialEq)]
pub struct SteeringInput {
    /// Angular frequency (rad/s) and phase (rad) of each sine.
    sines: Vec<(f64, f64)>,
    /// Angle of a unit sum, rad.
    scale: f64,
    fade_in_s: f64,
}

impl SteeringInput {
    /// Steering-wheel angle at `time_s`, rad.
    pub fn angle_rad(&self, time_s: f64) -> f64 {
        let fade = if time_s >= self.fade_in_s {
            1.0
        } else if time_s <= 0.0 {
            0.0
        } else {
            0.5 - 0.5 * (std::f64::consts::PI * time_s / self.fade_in_s).cos()
        };
        let sum: f64 = self
            .sines
            .iter()
            .map(|(w, phase)| (w * time_s + phase).sin())
            .sum();
        self.scale * fade * sum
    }
}

impl Maneuver for RandomSteer {
    fn name(&self) -> &str {
        "random_steer"
    }

    fn description(&self) -> String {
        let amplitude = match self.amplitude_rad {
            Some(a) => format!("{:.0} deg", a.to_degrees()),
            None => format!("{} A", self.amplitude_factor),
        };
        format!(
            "random steering: {} sines in {}-{} Hz, amplitude {amplitude}, seed {}, {:.0} km/h, {} s, {}",
            self.components,
            self.band_hz.0,
            self.band_hz.1,
            self.seed,
            self.speed_mps * 3.6,
            self.duration_s,
            self.mu_text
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
    }

    fn driver(&self, vehicle: &Vehicle) -> Box<dyn Driver> {
        let input = self.input(self.amplitude_for(vehicle));
        Box::new(OpenLoop::new(
            vehicle,
            move |t| input.angle_rad(t),
            Longitudinal::HoldSpeed(self.speed_mps),
        ))
    }

    fn evaluate(&self, vehicle: &Vehicle, trace: &Trace, ending: Ending) -> Report {
        let (r, reference) = (
            trace.channel("yaw_rate_radps"),
            trace.channel("yaw_rate_reference_radps"),
        );
        let errors: Vec<f64> = r.iter().zip(reference).map(|(a, b)| a - b).collect();
        let rms = if errors.is_empty() {
            0.0
        } else {
            (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt()
        };
        let mut metrics = Vec::new();
        if ending == Ending::Spun {
            metrics.push(Metric::incomplete("did not spin"));
        } else {
            metrics.push(Metric::check(
                "run completed",
                1.0,
                "",
                "did not spin",
                true,
            ));
        }
        metrics.extend([
            Metric::info(
                "yaw-rate error to the reference, RMS",
                rms.to_degrees(),
                "deg/s",
            ),
            Metric::info(
                "yaw-rate error to the reference, peak",
                peak_abs(&errors).to_degrees(),
                "deg/s",
            ),
            Metric::info(
                "peak sideslip",
                peak_abs(trace.channel("sideslip_rad")).to_degrees(),
                "deg",
            ),
            Metric::info("peak yaw rate", peak_abs(r).to_degrees(), "deg/s"),
            Metric::info(
                "peak lateral acceleration",
                peak_abs(trace.channel("ay_mps2")),
                "m/s^2",
            ),
            Metric::info(
                "steering-wheel amplitude",
                self.amplitude_for(vehicle).to_degrees(),
                "deg",
            ),
            Metric::info("seed", self.seed as f64, ""),
        ]);
        Report { metrics }
    }
}
