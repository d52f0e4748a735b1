//! The sensor model: what a stability controller measures, as opposed to what the plant is.
//!
//! A production ESC has a yaw-rate gyro and lateral / longitudinal accelerometers (one MEMS
//! cluster on the body), four wheel-speed sensors, a steering-angle sensor and a vehicle
//! reference speed estimated from the wheel speeds. It never measures the sideslip angle.
//!
//! - [`SensorModel::production`] (the default): every signal with white noise, offsets drawn
//!   once per run, a gyro bias that drifts, quantisation and a delay, from a seeded
//!   generator (ChaCha8), so a run is bit-identical to any other run with the same seed.
//!   The accelerometers read the specific force in the axes of the rolled and pitched body
//!   (gravity's components included); the speed is the reference speed of
//!   [`crate::reference_speed`], estimated from the measured wheel speeds and `a_x`. No
//!   sideslip.
//! - [`SensorModel::ideal`]: the plant's true signals now (the accelerations in the ground
//!   plane, the true forward speed) and its true sideslip
//!   ([`crate::Sensors::true_sideslip_rad`]), for controller development and for measuring
//!   what the sensor errors cost.
//!
//! # The production figures ([`SensorSpec::production`])
//!
//! | signal | noise (1 sigma, per sample) | offset (per run, uniform) | drift | resolution |
//! |---|---|---|---|---|
//! | yaw rate | 0.1 deg/s [1] | +-0.3 deg/s [2] | random walk 0.01 deg/s/sqrt(s) [3] | 0.01 deg/s |
//! | a_x, a_y | 0.03 m/s^2 [1] | +-0.1 m/s^2 [4] | - | 0.005 m/s^2 |
//! | wheel speeds | 0.3 % [5] | rolling radius +-1 % (all wheels) [6] | - | 0.02 rad/s |
//! | steering-wheel angle | - | +-1.5 deg [7] | - | 0.1 deg [7] |
//!
//! The inertial cluster's signals (yaw rate, accelerations) and the steering angle reach
//! the controller [`SensorSpec::delay_s`] = 10 ms late [8]; the wheel speeds, wired to the
//! brake-control unit itself, do not.
//!
//! 1. Typical of the yaw-rate and acceleration sensors of ESC clusters (Bosch *Automotive
//!    Handbook*, the sensor chapter).
//! 2. An ESC cluster's raw offset is specified within life and temperature at a few deg/s
//!    (3.75 deg/s for the yaw-rate and lateral-acceleration sensor of a current production
//!    ESC, Hyundai shop manual); the unit compensates it at standstill and while driving
//!    straight (van Zanten, *Bosch ESP Systems: 5 Years of Experience*, SAE 2000-01-1633),
//!    which leaves the +-0.3 deg/s taken here.
//! 3. Drift of the offset over a drive (temperature), as a rate random walk: 0.01
//!    deg/s/sqrt(s) = 0.6 deg/s/sqrt(h), within what the compensation of [2] tracks.
//! 4. About 10 mg: offset and mounting tilt after compensation; raw offsets are specified
//!    at +-0.09 g (the shop manual of [2]) and "better than 100 mg over temperature and
//!    life time" (VTI Technologies, automotive low-g accelerometers).
//! 5. Tooth-spacing error of active wheel-speed sensors' tone wheels (Bosch *Automotive
//!    Handbook*, wheel-speed sensors).
//! 6. Rolling-radius uncertainty (wear, pressure, load) of the speed the unit computes
//!    from a wheel's spin rate.
//! 7. Steering-angle sensors of ESC: the unit learns the sensor's centring offset while
//!    the car drives straight and keeps it between drives; what is left is a residual of
//!    the order of a degree at the steering wheel (+-1.5 deg taken here), which biases
//!    the yaw-rate reference by up to 0.1 deg of road-wheel angle. Resolution 0.1 deg
//!    (Bosch *Automotive Handbook*, steering-angle sensors).
//! 8. Sampling and transport: the cluster and the steering-angle sensor are sampled at the
//!    control rate (100 Hz, up to 10 ms old) and their values cross the vehicle bus (a few
//!    ms); 10-20 ms in all is typical of ESC sensor data on CAN. Configurable; 0 turns it
//!    off. The wheel-speed sensors are wired to the ESC unit (Bosch *Automotive Handbook*,
//!    the ESP chapter) and read at the instant.
//!
//! Noise is drawn independently at every controller call (the sensors are sampled at the
//! controller's rate). The gyro's sensitivity to roll and pitch (its axis tilts with the
//! body, a second-order effect) is not modelled.

use std::collections::VecDeque;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};
use yawlab_vehicle::GRAVITY_MPS2;

use crate::controller::Sensors;
use crate::reference_speed::{ReferenceSpeed, WheelGeometry};

/// Error figures of the sensor set (see the module documentation for the production
/// values and their sources). Every noise is one standard deviation per sample, every
/// offset the half-width of a uniform distribution drawn once per run, every resolution
/// the quantisation step (0: none).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorSpec {
    /// Yaw-rate noise, rad/s.
    pub yaw_rate_noise_radps: f64,
    /// Yaw-rate offset bound, rad/s.
    pub yaw_rate_bias_radps: f64,
    /// Yaw-rate offset drift: the random walk's standard deviation after one second,
    /// rad/s/sqrt(s).
    #[serde(default)]
    pub yaw_rate_bias_walk_radps_per_sqrt_s: f64,
    /// Yaw-rate resolution, rad/s.
    pub yaw_rate_resolution_radps: f64,
    /// Acceleration noise (a_x and a_y), m/s^2.
    pub acceleration_noise_mps2: f64,
    /// Acceleration offset bound, m/s^2.
    pub acceleration_bias_mps2: f64,
    /// Acceleration resolution, m/s^2.
    pub acceleration_resolution_mps2: f64,
    /// Wheel-speed noise, relative to the wheel speed, dimensionless.
    pub wheel_speed_noise_rel: f64,
    /// Wheel-speed resolution, rad/s.
    pub wheel_speed_resolution_radps: f64,
    /// Steering-wheel angle offset bound, rad.
    #[serde(default)]
    pub steering_offset_rad: f64,
    /// Steering-wheel angle resolution, rad.
    pub steering_resolution_rad: f64,
    /// Bound of the error of the rolling radius the reference speed is computed with
    /// (one error for all four wheels), relative, dimensionless.
    #[serde(alias = "speed_bias_rel")]
    pub rolling_radius_error_rel: f64,
    /// Delay from the plant to the controller of the inertial cluster and the steering
    /// angle (sampling and transport), s.
    #[serde(default)]
    pub delay_s: f64,
}

impl SensorSpec {
    /// The production figures of the module documentation.
    pub fn production() -> Self {
        let deg = std::f64::consts::PI / 180.0;
        Self {
            yaw_rate_noise_radps: 0.1 * deg,
            yaw_rate_bias_radps: 0.3 * deg,
            yaw_rate_bias_walk_radps_per_sqrt_s: 0.01 * deg,
            yaw_rate_resolution_radps: 0.01 * deg,
            acceleration_noise_mps2: 0.03,
            acceleration_bias_mps2: 0.1,
            acceleration_resolution_mps2: 0.005,
            wheel_speed_noise_rel: 0.003,
            wheel_speed_resolution_radps: 0.02,
            steering_offset_rad: 1.5 * deg,
            steering_resolution_rad: 0.1 * deg,
            rolling_radius_error_rel: 0.01,
            delay_s: 0.01,
        }
    }
}

/// Which sensors the controller gets.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SensorModel {
    /// Noisy, biased, delayed signals, the speed estimated, no sideslip (`--sensors
    /// production`).
    Production {
        /// The error figures.
        spec: SensorSpec,
        /// Seed of the noise generator.
        seed: u64,
    },
    /// The plant's true signals and its true sideslip (`--sensors ideal`).
    Ideal,
}

impl Default for SensorModel {
    /// Production sensors with seed 0.
    fn default() -> Self {
        Self::production(0)
    }
}

impl SensorModel {
    /// Production sensors ([`SensorSpec::production`]) with a noise seed.
    pub fn production(seed: u64) -> Self {
        Self::Production {
            spec: SensorSpec::production(),
            seed,
        }
    }

    /// Ideal sensors.
    pub fn ideal() -> Self {
        Self::Ideal
    }

    /// `"production"` or `"ideal"`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Production { .. } => "production",
            Self::Ideal => "ideal",
        }
    }

    /// The sensors of one run on a car of this wheel geometry, with their offsets drawn.
    pub fn start(&self, geometry: WheelGeometry) -> SensorSet {
        match *self {
            Self::Ideal => SensorSet {
                spec: None,
                rng: ChaCha8Rng::seed_from_u64(0),
                bias: Bias::default(),
                history: VecDeque::new(),
                last_time_s: None,
                reference: ReferenceSpeed::new(geometry),
            },
            Self::Production { spec, seed } => {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                let mut uniform = |half: f64| half * (2.0 * rng.random::<f64>() - 1.0);
                let bias = Bias {
                    yaw_rate_radps: uniform(spec.yaw_rate_bias_radps),
                    ax_mps2: uniform(spec.acceleration_bias_mps2),
                    ay_mps2: uniform(spec.acceleration_bias_mps2),
                    radius_rel: uniform(spec.rolling_radius_error_rel),
                    steering_rad: uniform(spec.steering_offset_rad),
                };
                let mut geometry = geometry;
                // The unit computes speeds with a radius that is off by the drawn error.
                geometry.rolling_radius_m = geometry
                    .rolling_radius_m
                    .map(|r| r * (1.0 + bias.radius_rel));
                SensorSet {
                    spec: Some(spec),
                    rng,
                    bias,
                    // Room for a delay of 0.5 s at the plant's 1 ms step without growing.
                    history: VecDeque::with_capacity(512),
                    last_time_s: None,
                    reference: ReferenceSpeed::new(geometry),
                }
            }
        }
    }
}

/// The plant's true signals at one instant, which the sensors measure.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Truth {
    /// Time, s.
    pub time_s: f64,
    /// Forward speed at the CG, m/s.
    pub vx_mps: f64,
    /// Yaw rate, rad/s.
    pub yaw_rate_radps: f64,
    /// Longitudinal acceleration of the CG in the ground plane, m/s^2.
    pub ax_mps2: f64,
    /// Lateral acceleration of the CG in the ground plane, m/s^2.
    pub ay_mps2: f64,
    /// Steering-wheel angle, rad.
    pub steering_wheel_angle_rad: f64,
    /// Wheel spin rates, rad/s (FL, FR, RL, RR).
    pub wheel_speed_radps: [f64; 4],
    /// Sideslip at the CG, rad.
    pub sideslip_rad: f64,
    /// Roll of the sprung mass (which carries the sensors), rad (positive: left side up).
    pub roll_rad: f64,
    /// Pitch of the sprung mass, rad (positive: nose down).
    pub pitch_rad: f64,
    /// Gravity's components along the body's x and y axes of the road plane (a grade), m/s^2.
    pub gravity_xy_mps2: (f64, f64),
    /// Drive torque commanded at each wheel, N*m (the brake-control unit knows it).
    pub drive_torque_nm: [f64; 4],
    /// Brake torque commanded at each wheel, N*m (the brake-control unit sets it).
    pub brake_torque_nm: [f64; 4],
}

impl Truth {
    /// What an ideal accelerometer on the body reads, (x, y), m/s^2: the specific force
    /// (acceleration less gravity) in the axes of the rolled and pitched body,
    /// `f_x = (a_x - g_x) cos(theta) - g_z sin(theta)` and `f_y = (a_y - g_y) cos(phi) + g_z
    /// sin(phi)`, with `g_x`, `g_y` gravity's components in the road plane and `g_z` its
    /// normal component.
    pub fn specific_force_mps2(&self) -> (f64, f64) {
        let (gx, gy) = self.gravity_xy_mps2;
        let gz = (GRAVITY_MPS2 * GRAVITY_MPS2 - gx * gx - gy * gy)
            .max(0.0)
            .sqrt();
        let (sin_p, cos_p) = self.pitch_rad.sin_cos();
        let (sin_r, cos_r) = self.roll_rad.sin_cos();
        (
            (self.ax_mps2 - gx) * cos_p - gz * sin_p,
            (self.ay_mps2 - gy) * cos_r + gz * sin_r,
        )
    }
}

#[derive(Clone, Copy, Debug, Default)]
struct Bias {
    yaw_rate_radps: f64,
    ax_mps2: f64,
    ay_mps2: f64,
    radius_rel: f64,
    steering_rad: f64,
}

/// The sensors of one run in progress (offsets drawn, generator running).
#[derive(Clone, Debug)]
pub struct SensorSet {
    spec: Option<SensorSpec>,
    rng: ChaCha8Rng,
    bias: Bias,
    /// The plant's recent truths, oldest first, for the delay.
    history: VecDeque<Truth>,
    last_time_s: Option<f64>,
    reference: ReferenceSpeed,
}

fn quantise(value: f64, step: f64) -> f64 {
    if step > 0.0 {
        (value / step).round() * step
    } else {
        value
    }
}

impl SensorSet {
    /// True when the sensors are ideal (the true sideslip is given).
    pub fn is_ideal(&self) -> bool {
        self.spec.is_none()
    }

    /// True when the sensors report with a delay, so they need every plant step's truth
    /// ([`SensorSet::record`]).
    pub fn delayed(&self) -> bool {
        self.spec.is_some_and(|s| s.delay_s > 0.0)
    }

    /// Keep the plant's truth of one step for the delay (every plant step, before any
    /// [`SensorSet::measure`] at that step; a truth no later than the last is ignored).
    pub fn record(&mut self, t: &Truth) {
        let Some(spec) = self.spec else { return };
        if self.history.back().is_some_and(|b| b.time_s >= t.time_s) {
            return;
        }
        self.history.push_back(*t);
        // Keep the newest truth at least the delay old, and everything after it.
        let due = t.time_s - spec.delay_s + 1e-9;
        while self.history.len() >= 2 && self.history[1].time_s <= due {
            self.history.pop_front();
        }
    }

    /// One reading of every sensor at the instant of `t` (production sensors report the
    /// truth of [`SensorSpec::delay_s`] earlier, or the earliest recorded).
    pub fn measure(&mut self, now: &Truth) -> Sensors {
        let Some(s) = self.spec else {
            return Sensors {
                time_s: now.time_s,
                speed_mps: now.vx_mps,
                yaw_rate_radps: now.yaw_rate_radps,
                ax_mps2: now.ax_mps2,
                ay_mps2: now.ay_mps2,
                steering_wheel_angle_rad: now.steering_wheel_angle_rad,
                wheel_speed_radps: now.wheel_speed_radps,
                true_sideslip_rad: Some(now.sideslip_rad),
            };
        };
        self.record(now);
        let t = self.history.front().copied().unwrap_or(*now);
        let dt = self
            .last_time_s
            .map_or(0.0, |last| (now.time_s - last).max(0.0));
        self.last_time_s = Some(now.time_s);
        let rng = &mut self.rng;
        let mut gauss = |sigma: f64| sigma * rng.sample::<f64, _>(StandardNormal);
        self.bias.yaw_rate_radps += gauss(s.yaw_rate_bias_walk_radps_per_sqrt_s * dt.sqrt());
        let b = self.bias;
        let (fx, fy) = t.specific_force_mps2();
        let yaw = t.yaw_rate_radps + b.yaw_rate_radps + gauss(s.yaw_rate_noise_radps);
        let ax = fx + b.ax_mps2 + gauss(s.acceleration_noise_mps2);
        let ay = fy + b.ay_mps2 + gauss(s.acceleration_noise_mps2);
        // The wheel-speed sensors are wired to the brake-control unit itself: no bus delay.
        let wheels = now
            .wheel_speed_radps
            .map(|w| w * (1.0 + gauss(s.wheel_speed_noise_rel)));
        let wheels = wheels.map(|w| quantise(w, s.wheel_speed_resolution_radps));
        let yaw = quantise(yaw, s.yaw_rate_resolution_radps);
        let ax = quantise(ax, s.acceleration_resolution_mps2);
        let ay = quantise(ay, s.acceleration_resolution_mps2);
        let steering = quantise(
            t.steering_wheel_angle_rad + b.steering_rad,
            s.steering_resolution_rad,
        );
        let speed = self.reference.update(
            now.time_s,
            &wheels,
            yaw,
            steering,
            ax,
            &now.drive_torque_nm,
            &now.brake_torque_nm,
        );
        Sensors {
            time_s: now.time_s,
            speed_mps: speed,
            yaw_rate_radps: yaw,
            ax_mps2: ax,
            ay_mps2: ay,
            steering_wheel_angle_rad: steering,
            wheel_speed_radps: wheels,
            true_sideslip_rad: None,
        }
    }
}
#[cfg(test)]
mod tests {
    use super::*;

    fn geometry() -> WheelGeometry {
        WheelGeometry {
            rolling_radius_m: [0.33; 4],
            position_m: [(1.2, 0.8), (1.2, -0.8), (-1.4, 0.8), (-1.4, -0.8)],
            steering_ratio: 16.0,
        }
    }

    fn truth(k: usize) -> Truth {
        Truth {
            time_s: k as f64 * 0.01,
            vx_mps: 20.0,
            yaw_rate_radps: 0.3,
            ax_mps2: -1.0,
            ay_mps2: 6.0,
            steering_wheel_angle_rad: 0.5,
            wheel_speed_radps: [60.0, 61.0, 59.0, 60.5],
            sideslip_rad: -0.02,
            ..Truth::default()
        }
    }

    #[test]
    fn the_accelerometers_read_gravity_in_the_tilted_body() {
        let deg = std::f64::consts::PI / 180.0;
        // 4 deg of roll in a left turn at 6 m/s^2: g sin(4 deg) = 0.68 m/s^2 more.
        let t = Truth {
            roll_rad: 4.0 * deg,
            pitch_rad: 1.0 * deg,
            ..truth(0)
        };
        let (fx, fy) = t.specific_force_mps2();
        let g = GRAVITY_MPS2;
        assert!((fy - (6.0 * (4.0 * deg).cos() + g * (4.0 * deg).sin())).abs() < 1e-12);
        assert!((fy - 6.0 - 0.684).abs() < 0.02, "{fy}");
        // Nose down while braking: the reading is more negative by g sin(pitch).
        assert!((fx - (-deg.cos() - g * deg.sin())).abs() < 1e-12, "{fx}");
        // Parked on a 10 % grade facing uphill: a_x = 0, the sensor reads g sin(grade).
        let grade = 0.1f64.atan();
        let parked = Truth {
            gravity_xy_mps2: (-g * grade.sin(), 0.0),
            ..Truth::default()
        };
        let (fx, fy) = parked.specific_force_mps2();
        assert!(
            (fx - g * grade.sin()).abs() < 1e-12 && fy.abs() < 1e-12,
            "{fx} {fy}"
        );
    }

    #[test]
    fn production_readings_come_late_with_offsets_and_drift() {
        let spec = SensorSpec::production();
        // A step in the yaw rate at 0.1 s reaches the controller delay_s later.
        let mut s = SensorModel::production(1).start(geometry());
        let dt = 1e-3;
        let mut first = None;
        for k in 0..300 {
            let t = Truth {
                time_s: k as f64 * dt,
                yaw_rate_radps: if k >= 100 { 1.0 } else { 0.0 },
                ..truth(0)
            };
            s.record(&t);
            if k % 10 == 0 {
                let m = s.measure(&t);
                if first.is_none() && m.yaw_rate_radps > 0.5 {
                    first = Some(t.time_s);
                }
            }
        }
        let seen = first.expect("the step is seen");
        assert!((seen - (0.1 + spec.delay_s)).abs() < 1e-9, "{seen}");
        // The steering offset is within its bound and differs between runs; the drift
        // spreads the gyro's offset like a random walk (sd after 100 s: walk * 10).
        let mut offsets = Vec::new();
        let mut drift = Vec::new();
        for seed in 0..100 {
            let mut s = SensorModel::Production {
                spec: SensorSpec {
                    yaw_rate_noise_radps: 0.0,
                    yaw_rate_resolution_radps: 0.0,
                    ..spec
                },
                seed,
            }
            .start(geometry());
            let m0 = s.measure(&truth(0));
            offsets.push(m0.steering_wheel_angle_rad - 0.5);
            let mut last = m0;
            for k in 1..=10_000 {
                last = s.measure(&truth(k));
            }
            drift.push(last.yaw_rate_radps - m0.yaw_rate_radps);
        }
        let bound = spec.steering_offset_rad + spec.steering_resolution_rad;
        assert!(offsets.iter().all(|o| o.abs() <= bound), "{offsets:?}");
        assert!(offsets
            .iter()
            .any(|o| o.abs() > 0.5 * spec.steering_offset_rad));
        let sd = (drift.iter().map(|d| d * d).sum::<f64>() / drift.len() as f64).sqrt();
        let expected = spec.yaw_rate_bias_walk_radps_per_sqrt_s * 100f64.sqrt();
        assert!((sd / expected - 1.0).abs() < 0.3, "{sd} vs {expected}");
    }

    #[test]
    fn the_speed_is_the_wheels_reference_speed_not_the_truth() {
        // Free-rolling wheels at 20 m/s: the estimate is within the rolling-radius error
        // and the wheel-speed noise, whatever the truth's own field says.
        for seed in 0..20 {
            let mut s = SensorModel::production(seed).start(geometry());
            let mut v = 0.0;
            for k in 0..100 {
                let t = Truth {
                    time_s: k as f64 * 0.01,
                    vx_mps: 99.0,
                    wheel_speed_radps: [20.0 / 0.33; 4],
                    steering_wheel_angle_rad: 0.0,
                    yaw_rate_radps: 0.0,
                    ax_mps2: 0.0,
                    ay_mps2: 0.0,
                    ..Truth::default()
                };
                v = s.measure(&t).speed_mps;
            }
            assert!((v / 20.0 - 1.0).abs() < 0.0125, "seed {seed}: {v}");
        }
    }

    #[test]
    fn ideal_sensors_are_the_truth() {
        let mut s = SensorModel::ideal().start(geometry());
        let m = s.measure(&truth(3));
        assert_eq!(m.yaw_rate_radps, 0.3);
        assert_eq!(m.wheel_speed_radps, [60.0, 61.0, 59.0, 60.5]);
        assert_eq!(m.true_sideslip_rad, Some(-0.02));
        assert!(s.is_ideal());
    }

    #[test]
    fn production_errors_have_the_specified_statistics() {
        let spec = SensorSpec::production();
        let n = 20_000;
        // Over many seeds the bias is uniform within its bound; within one run the noise
        // has the specified standard deviation around the biased value.
        let mut biases = Vec::new();
        for seed in 0..200 {
            let mut s = SensorModel::production(seed).start(geometry());
            let m: Vec<Sensors> = (0..200).map(|k| s.measure(&truth(k))).collect();
            let mean = m.iter().map(|m| m.yaw_rate_radps - 0.3).sum::<f64>() / 200.0;
            biases.push(mean);
            assert!(m.iter().all(|m| m.true_sideslip_rad.is_none()));
        }
        // The offset, the noise's mean over 200 samples and the drift over their 2 s.
        let bound = spec.yaw_rate_bias_radps
            + 4.0 * spec.yaw_rate_noise_radps / 200f64.sqrt()
            + 4.0 * spec.yaw_rate_bias_walk_radps_per_sqrt_s * 2f64.sqrt();
        assert!(biases.iter().all(|b| b.abs() <= bound), "{biases:?}");
        let spread = biases.iter().fold(0.0f64, |m, b| m.max(b.abs()));
        assert!(spread > 0.8 * spec.yaw_rate_bias_radps, "{spread}");

        // The noise alone (no drift over the 200 s of samples).
        let still = SensorModel::Production {
            spec: SensorSpec {
                yaw_rate_bias_walk_radps_per_sqrt_s: 0.0,
                ..spec
            },
            seed: 7,
        };
        let mut s = still.start(geometry());
        let m: Vec<Sensors> = (0..n).map(|k| s.measure(&truth(k))).collect();
        let stats = |f: &dyn Fn(&Sensors) -> f64| {
            let mean = m.iter().map(f).sum::<f64>() / n as f64;
            let var = m.iter().map(|x| (f(x) - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
            (mean, var.sqrt())
        };
        let (_, sd) = stats(&|x| x.yaw_rate_radps);
        assert!((sd / spec.yaw_rate_noise_radps - 1.0).abs() < 0.05, "{sd}");
        let (_, sd) = stats(&|x| x.ay_mps2);
        assert!(
            (sd / spec.acceleration_noise_mps2 - 1.0).abs() < 0.05,
            "{sd}"
        );
        let (_, sd) = stats(&|x| x.wheel_speed_radps[0]);
        assert!(
            (sd / (60.0 * spec.wheel_speed_noise_rel) - 1.0).abs() < 0.05,
            "{sd}"
        );
        // Quantisation: every yaw-rate reading is a multiple of the resolution.
        for x in &m[..100] {
            let steps = x.yaw_rate_radps / spec.yaw_rate_resolution_radps;
            assert!((steps - steps.round()).abs() < 1e-6, "{steps}");
            let steps = x.steering_wheel_angle_rad / spec.steering_resolution_rad;
            assert!((steps - steps.round()).abs() < 1e-6, "{steps}");
        }
    }

    #[test]
    fn the_same_seed_gives_the_same_readings() {
        let read = |seed| {
            let mut s = SensorModel::production(seed).start(geometry());
            (0..50).map(|k| s.measure(&truth(k))).collect::<Vec<_>>()
        };
        assert_eq!(read(3), read(3));
        assert_ne!(read(3), read(4));
    }
}
