//! The sensor model: what a stability controller measures, as opposed to what the plant is.
//!
//! A production ESC has a yaw-rate gyro and lateral / longitudinal accelerometers (one MEMS
//! cluster), four wheel-speed sensors, a steering-angle sensor and a vehicle reference speed
//! estimated from the wheel speeds. It never measures the sideslip angle.
//!
//! - [`SensorModel::production`] (the default): every signal with white noise, a bias drawn
//!   once per run and quantisation, from a seeded generator (ChaCha8), so a run is
//!   bit-identical to any other run with the same seed. No sideslip.
//! - [`SensorModel::ideal`]: the plant's true signals, and its true sideslip
//!   ([`crate::Sensors::true_sideslip_rad`]), for controller development and for measuring
//!   what the sensor errors cost.
//!
//! # The production figures ([`SensorSpec::production`])
//!
//! Typical of the sensors of a current ESC, from the sensor chapters of the Bosch
//! *Automotive Handbook* (yaw-rate and acceleration sensors of ESC clusters, active
//! wheel-speed sensors, steering-angle sensors) and van Zanten, *Bosch ESP Systems: 5 Years
//! of Experience* (SAE 2000-01-1633), which lists the ESP sensor set:
//!
//! | signal | noise (1 sigma, per sample) | bias (per run, uniform) | resolution |
//! |---|---|---|---|
//! | yaw rate | 0.1 deg/s | +-0.3 deg/s (offset left after standstill compensation) | 0.01 deg/s |
//! | a_x, a_y | 0.03 m/s^2 | +-0.1 m/s^2 (about 10 mg, offset and mounting tilt) | 0.005 m/s^2 |
//! | wheel speeds | 0.3 % (tone-wheel tooth-spacing error) | - | 0.02 rad/s |
//! | steering-wheel angle | - | - | 0.1 deg |
//! | reference speed | 0.2 % | +-1 % (rolling-radius uncertainty) | - |
//!
//! Noise is drawn independently at every controller call (the sensors are sampled at the
//! controller's rate).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

use crate::controller::Sensors;

/// Error figures of the sensor set (see the module documentation for the production
/// values and their sources). Every noise is one standard deviation per sample, every bias
/// the half-width of a uniform distribution drawn once per run, every resolution the
/// quantisation step (0: none).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorSpec {
    /// Yaw-rate noise, rad/s.
    pub yaw_rate_noise_radps: f64,
    /// Yaw-rate bias bound, rad/s.
    pub yaw_rate_bias_radps: f64,
    /// Yaw-rate resolution, rad/s.
    pub yaw_rate_resolution_radps: f64,
    /// Acceleration noise (a_x and a_y), m/s^2.
    pub acceleration_noise_mps2: f64,
    /// Acceleration bias bound, m/s^2.
    pub acceleration_bias_mps2: f64,
    /// Acceleration resolution, m/s^2.
    pub acceleration_resolution_mps2: f64,
    /// Wheel-speed noise, relative to the wheel speed, dimensionless.
    pub wheel_speed_noise_rel: f64,
    /// Wheel-speed resolution, rad/s.
    pub wheel_speed_resolution_radps: f64,
    /// Steering-wheel angle resolution, rad.
    pub steering_resolution_rad: f64,
    /// Reference-speed noise, relative, dimensionless.
    pub speed_noise_rel: f64,
    /// Reference-speed bias bound, relative, dimensionless.
    pub speed_bias_rel: f64,
}

impl SensorSpec {
    /// The production figures of the module documentation.
    pub fn production() -> Self {
        let deg = std::f64::consts::PI / 180.0;
        Self {
            yaw_rate_noise_radps: 0.1 * deg,
            yaw_rate_bias_radps: 0.3 * deg,
            yaw_rate_resolution_radps: 0.01 * deg,
            acceleration_noise_mps2: 0.03,
            acceleration_bias_mps2: 0.1,
            acceleration_resolution_mps2: 0.005,
            wheel_speed_noise_rel: 0.003,
            wheel_speed_resolution_radps: 0.02,
            steering_resolution_rad: 0.1 * deg,
            speed_noise_rel: 0.002,
            speed_bias_rel: 0.01,
        }
    }
}

/// Which sensors the controller gets.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SensorModel {
    /// Noisy, biased, quantised signals, no sideslip (`--sensors production`).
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

    /// The sensors of one run, with their biases drawn.
    pub fn start(&self) -> SensorSet {
        match *self {
            Self::Ideal => SensorSet {
                spec: None,
                rng: ChaCha8Rng::seed_from_u64(0),
                bias: Bias::default(),
            },
            Self::Production { spec, seed } => {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                let mut uniform = |half: f64| half * (2.0 * rng.random::<f64>() - 1.0);
                let bias = Bias {
                    yaw_rate_radps: uniform(spec.yaw_rate_bias_radps),
                    ax_mps2: uniform(spec.acceleration_bias_mps2),
                    ay_mps2: uniform(spec.acceleration_bias_mps2),
                    speed_rel: uniform(spec.speed_bias_rel),
                };
                SensorSet {
                    spec: Some(spec),
                    rng,
                    bias,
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
    /// Longitudinal acceleration, m/s^2.
    pub ax_mps2: f64,
    /// Lateral acceleration, m/s^2.
    pub ay_mps2: f64,
    /// Steering-wheel angle, rad.
    pub steering_wheel_angle_rad: f64,
    /// Wheel spin rates, rad/s (FL, FR, RL, RR).
    pub wheel_speed_radps: [f64; 4],
    /// Sideslip at the CG, rad.
    pub sideslip_rad: f64,
}

#[derive(Clone, Copy, Debug, Default)]
struct Bias {
    yaw_rate_radps: f64,
    ax_mps2: f64,
    ay_mps2: f64,
    speed_rel: f64,
}

/// The sensors of one run in progress (biases drawn, generator running).
#[derive(Clone, Debug)]
pub struct SensorSet {
    spec: Option<SensorSpec>,
    rng: ChaCha8Rng,
    bias: Bias,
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

    /// One reading of every sensor.
    pub fn measure(&mut self, t: &Truth) -> Sensors {
        let Some(s) = self.spec else {
            return Sensors {
                time_s: t.time_s,
                speed_mps: t.vx_mps,
                yaw_rate_radps: t.yaw_rate_radps,
                ax_mps2: t.ax_mps2,
                ay_mps2: t.ay_mps2,
                steering_wheel_angle_rad: t.steering_wheel_angle_rad,
                wheel_speed_radps: t.wheel_speed_radps,
                true_sideslip_rad: Some(t.sideslip_rad),
            };
        };
        let b = self.bias;
        let rng = &mut self.rng;
        let mut gauss = |sigma: f64| sigma * rng.sample::<f64, _>(StandardNormal);
        let yaw = t.yaw_rate_radps + b.yaw_rate_radps + gauss(s.yaw_rate_noise_radps);
        let ax = t.ax_mps2 + b.ax_mps2 + gauss(s.acceleration_noise_mps2);
        let ay = t.ay_mps2 + b.ay_mps2 + gauss(s.acceleration_noise_mps2);
        let speed = t.vx_mps * (1.0 + b.speed_rel + gauss(s.speed_noise_rel));
        let wheels = t
            .wheel_speed_radps
            .map(|w| w * (1.0 + gauss(s.wheel_speed_noise_rel)));
        Sensors {
            time_s: t.time_s,
            speed_mps: speed,
            yaw_rate_radps: quantise(yaw, s.yaw_rate_resolution_radps),
            ax_mps2: quantise(ax, s.acceleration_resolution_mps2),
            ay_mps2: quantise(ay, s.acceleration_resolution_mps2),
            steering_wheel_angle_rad: quantise(
                t.steering_wheel_angle_rad,
                s.steering_resolution_rad,
            ),
            wheel_speed_radps: wheels.map(|w| quantise(w, s.wheel_speed_resolution_radps)),
            true_sideslip_rad: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        }
    }

    #[test]
    fn ideal_sensors_are_the_truth() {
        let mut s = SensorModel::ideal().start();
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
            let mut s = SensorModel::production(seed).start();
            let m: Vec<Sensors> = (0..200).map(|k| s.measure(&truth(k))).collect();
            let mean = m.iter().map(|m| m.yaw_rate_radps - 0.3).sum::<f64>() / 200.0;
            biases.push(mean);
            assert!(m.iter().all(|m| m.true_sideslip_rad.is_none()));
        }
        let bound = spec.yaw_rate_bias_radps + 4.0 * spec.yaw_rate_noise_radps / 200f64.sqrt();
        assert!(biases.iter().all(|b| b.abs() <= bound), "{biases:?}");
        let spread = biases.iter().fold(0.0f64, |m, b| m.max(b.abs()));
        assert!(spread > 0.8 * spec.yaw_rate_bias_radps, "{spread}");

        let mut s = SensorModel::production(7).start();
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
            let mut s = SensorModel::production(seed).start();
            (0..50).map(|k| s.measure(&truth(k))).collect::<Vec<_>>()
        };
        assert_eq!(read(3), read(3));
        assert_ne!(read(3), read(4));
    }
}
